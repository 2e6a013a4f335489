//! `meha-explore size DESIGN.toml [--json] [--temperature-c T] [--supply-voltage-v U]`.

use clap::Args;
use std::path::PathBuf;

/// Size one design and print the report.
#[derive(Debug, Args)]
pub struct SizeArgs {
    /// Design file (any subset of keys; the rest are the prototype's).
    pub design: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// The operating condition.
    #[command(flatten)]
    pub condition: super::condition::ConditionArgs,
}

/// Run the subcommand.
pub fn run(args: &SizeArgs) -> anyhow::Result<()> {
    let spec = args
        .condition
        .apply(&meha_explore::load_spec(&args.design)?)?;
    let sizing = meha_core::size(&spec)?;
    let out = if args.json {
        serde_json::to_string_pretty(&meha_explore::sizing_report::sizing_json(&sizing))? + "\n"
    } else {
        meha_explore::sizing_report::sizing_table(&sizing)
    };
    super::print(&out)
}

//! `meha-explore merge DIR... --out DIR`: combine `--shard` outputs.

use clap::Args;
use std::path::PathBuf;

/// Combine the directories of `--shard 1/N … N/N` into the files of a single run.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard directories (any order).
    #[arg(required = true, value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Overwrite an output directory that holds a different run.
    #[arg(long)]
    pub force: bool,
    /// Do not write report.html.
    #[arg(long)]
    pub no_report: bool,
    /// The grid file, when the path in the shards' summary.json does not resolve from here
    /// (for report.html).
    #[arg(long, value_name = "GRID.toml")]
    pub grid: Option<PathBuf>,
    /// No report on stdout.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Run the subcommand.
pub fn run(args: &MergeArgs) -> anyhow::Result<()> {
    let report = meha_explore::report::ReportOptions {
        grid: args.grid.clone(),
        threads: 0,
    };
    let s = meha_explore::merge::merge_with(
        &args.shards,
        &args.out,
        args.force,
        (!args.no_report).then_some(&report),
    )?;
    if !args.quiet {
        super::print(&format!(
            "merged {} shards: {} designs, Pareto front {} designs\nwrote {}: {}\n",
            s.run.merged_shards,
            s.counts.total(),
            s.pareto_size,
            args.out.display(),
            s.files.join(", ")
        ))?;
    }
    Ok(())
}

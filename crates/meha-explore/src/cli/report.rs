//! `meha-explore report OUT_DIR [--grid GRID.toml]`: regenerate report.html from a run's
//! files (summary.json, the grid file it names, pareto.csv, designs.csv).

use clap::Args;
use std::path::PathBuf;

/// Regenerate report.html from the files of a run.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The run's output directory.
    #[arg(value_name = "OUT_DIR")]
    pub dir: PathBuf,
    /// The grid file (default: the path summary.json names; it must have the same SHA-256).
    #[arg(long, value_name = "GRID.toml")]
    pub grid: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Nothing on stdout.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Run the subcommand.
pub fn run(args: &ReportArgs) -> anyhow::Result<()> {
    let r = meha_explore::report::write(
        &args.dir,
        &meha_explore::report::ReportOptions {
            grid: args.grid.clone(),
            threads: args.threads,
        },
    )?;
    if !args.quiet {
        super::print(&format!(
            "wrote {} ({:.1} MB) in {:.2} s (designs.csv {:.2} s, front analysis {:.2} s)\n",
            r.path.display(),
            r.bytes as f64 / 1e6,
            r.seconds,
            r.scan_s,
            r.front_analysis_s
        ))?;
    }
    Ok(())
}

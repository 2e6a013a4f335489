//! `meha-explore robust OUT_DIR [--designs FILE.csv | --index I,J,…] [--samples N] [--seed S]`:
//! the Monte Carlo of `[uncertainty]` over a finished run's front (or the designs given),
//! written to `OUT_DIR/robust.csv` and the `robust` object of `OUT_DIR/summary.json`.

use clap::Args;
use meha_explore::robust::dir::{Designs, DirOptions, run_dir};
use meha_explore::robust::{Overrides, Robust};
use std::path::{Path, PathBuf};

/// Monte Carlo robustness of a run's designs: yield and objective percentiles.
#[derive(Debug, Args)]
pub struct RobustArgs {
    /// Output directory of a finished run (its summary.json names the grid file).
    #[arg(value_name = "OUT_DIR")]
    pub dir: PathBuf,
    /// The file whose `[uncertainty]`, conditions and constraints judge the samples
    /// (default: the run's, from summary.json).
    #[arg(long, value_name = "FILE.toml")]
    pub grid: Option<PathBuf>,
    /// Sample the designs of this CSV (a column per variable; e.g. rows of designs.csv)
    /// instead of the run's pareto.csv.
    #[arg(long, value_name = "FILE.csv", conflicts_with = "index")]
    pub designs: Option<PathBuf>,
    /// Sample these grid indices instead of the run's pareto.csv.
    #[arg(long, value_name = "I,J,…", value_delimiter = ',')]
    pub index: Option<Vec<u64>>,
    /// Samples per design (default: `[uncertainty] samples`).
    #[arg(long, value_name = "N")]
    pub samples: Option<u64>,
    /// Seed (default: `[uncertainty] seed`).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Worker threads (default: one per core). The results do not depend on it.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// No report on stdout.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A few lines on what a Monte Carlo run found.
pub fn report(dir: &Path, r: &Robust) -> String {
    let s = &r.summary;
    let pct = |y: Option<f64>| y.map_or_else(|| "-".to_owned(), |y| format!("{:.1} %", 100.0 * y));
    format!(
        "robust: {} designs × {} samples (seed {}, {} parameters): yield {} … {} (median {}), \
         {} designs with every sample ok\n{:.1} s, {:.0} samples/s ({:.0} simulations/s) on {} \
         threads\nwrote {}: robust.csv, summary.json{}\n",
        s.designs,
        s.samples,
        s.seed,
        s.parameters.len(),
        pct(s.yield_min),
        pct(s.yield_max),
        pct(s.yield_median),
        s.designs_all_ok,
        s.run.wall_time_s,
        s.run.samples_per_s,
        s.run.simulations_per_s,
        s.run.threads.unwrap_or(0),
        dir.display(),
        if dir.join(meha_explore::output::REPORT_HTML).is_file() {
            ", report.html"
        } else {
            ""
        }
    )
}

/// Run the subcommand.
pub fn run(args: &RobustArgs) -> anyhow::Result<()> {
    let designs = match (&args.designs, &args.index) {
        (Some(p), _) => Designs::Csv(p.clone()),
        (None, Some(ix)) => Designs::Indices(ix.clone()),
        (None, None) => Designs::Pareto,
    };
    let opts = DirOptions {
        grid: args.grid.clone(),
        designs,
        overrides: Overrides {
            samples: args.samples,
            seed: args.seed,
        },
        threads: args.threads,
    };
    let r = run_dir(&args.dir, &opts)?;
    if !args.quiet {
        super::print(&report(&args.dir, &r))?;
    }
    Ok(())
}

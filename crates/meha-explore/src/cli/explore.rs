//! `meha-explore GRID.toml [--out DIR] [--threads N] [--pareto-only] [--shard K/N] …`: the
//! default command.

use clap::Args;
use meha_explore::robust::Overrides;
use meha_explore::robust::dir::{Designs, DirOptions, run_dir};
use meha_explore::run::{self, RunOptions};
use meha_explore::schema::{Method, Schema};
use meha_explore::{ExploreError, Grid};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Evaluate every design of a grid and write designs.csv, pareto.csv, summary.json, pareto.svg
/// and report.html.
#[derive(Debug, Args)]
#[allow(clippy::struct_excessive_bools)] // independent CLI flags
pub struct ExploreArgs {
    /// Grid file (see examples/grid.toml).
    #[arg(value_name = "GRID.toml")]
    pub grid: Option<PathBuf>,
    /// Output directory (default: `[output] directory`, else meha-out/<grid name>/; for a
    /// shard, its shard-K-of-N/ subdirectory).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads (default: one per core). The output does not depend on it.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Write only pareto.csv, summary.json and pareto.svg (no designs.csv).
    #[arg(long)]
    pub pareto_only: bool,
    /// Evaluate only the K-th (1-based) of N contiguous index ranges, for cluster arrays;
    /// combine the shard directories with `meha-explore merge`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// No progress bar and no report on stdout.
    #[arg(long, short)]
    pub quiet: bool,
    /// Overwrite an output directory that holds a different run.
    #[arg(long)]
    pub force: bool,
    /// Continue an interrupted run in its output directory (same grid file and flags) from
    /// its last checkpoint; the final files equal an uninterrupted run's.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Run grids larger than --max-designs.
    #[arg(long)]
    pub yes: bool,
    /// Do not write report.html (regenerate it later with `meha-explore report DIR`).
    #[arg(long)]
    pub no_report: bool,
    /// Largest number of designs run without --yes.
    #[arg(long, value_name = "N", default_value_t = run::DEFAULT_MAX_DESIGNS)]
    pub max_designs: u64,
    /// After the run, the Monte Carlo of the file's `[uncertainty]` over the front
    /// (`meha-explore robust OUT_DIR`): robust.csv.
    #[arg(long, conflicts_with = "shard")]
    pub robust: bool,
}

fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let err = || format!("`{s}`: expected K/N with 1 <= K <= N, e.g. 3/8");
    let (k, n) = s.split_once('/').ok_or_else(err)?;
    let (k, n): (u64, u64) = (
        k.trim().parse().map_err(|_| err())?,
        n.trim().parse().map_err(|_| err())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(err());
    }
    Ok((k, n))
}

/// Run the command.
pub fn run(args: &ExploreArgs) -> anyhow::Result<()> {
    let Some(path) = &args.grid else {
        anyhow::bail!(ExploreError::Refused(
            "no grid file given: usage `meha-explore GRID.toml [OPTIONS]` (see --help)".into()
        ));
    };
    let schema = Schema::from_path(path)?;
    if args.robust && schema.uncertainty().is_none() {
        anyhow::bail!(ExploreError::Refused(format!(
            "{}: --robust needs an [uncertainty] section in the file (docs/MODEL.md, \
             \"Uncertainty\")",
            path.display()
        )));
    }
    let search = schema.search().method != Method::Grid;
    let grid = if search {
        None
    } else {
        Some(Grid::from_schema(schema.clone())?)
    };
    let out = args.out.clone().unwrap_or_else(|| match &grid {
        Some(g) => run::default_out_dir(g, args.shard),
        None => schema
            .output()
            .directory
            .clone()
            .unwrap_or_else(|| std::path::Path::new("meha-out").join(schema.name())),
    });
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = cancel.clone();
        // A second Ctrl-C stops at once; the first lets the batch in flight finish.
        let _ = ctrlc::set_handler(move || {
            if cancel.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\ninterrupted: finishing the designs in flight (Ctrl-C again to abort)");
        });
    }
    let opts = RunOptions {
        out_dir: out.clone(),
        threads: args.threads,
        designs_csv: !args.pareto_only,
        progress: !args.quiet && std::io::stderr().is_terminal(),
        force: args.force,
        max_designs: args.max_designs,
        yes: args.yes,
        shard: args.shard,
        cancel: Some(cancel),
        resume: args.resume,
        batch_designs: run::DEFAULT_BATCH_DESIGNS,
        stop_after_batches: None,
        report: !args.no_report,
    };
    let s = match &grid {
        Some(g) => run::run(g, &opts)?,
        None => meha_explore::search_run::disk::run(&schema, &opts)?,
    };
    if !args.quiet {
        let c = s.counts;
        let text = format!(
            "{} designs{}: {} ok, {} infeasible, {} rejected, {} diverged, {} error\n\
             Pareto front: {} designs ({}){}\n\
             {:.1} s, {:.0} designs/s ({:.0} simulated designs/s, {:.0} simulations/s) on {} threads{}\n\
             wrote {}: {}\n",
            c.total(),
            match (&s.search, s.shard) {
                (Some(x), _) => format!(" ({} generations of {})", x.generations, x.population),
                (None, Some((k, n))) => format!(" (shard {k}/{n})"),
                (None, None) => String::new(),
            },
            c.ok,
            c.infeasible,
            c.rejected,
            c.diverged,
            c.error,
            s.pareto_size,
            s.objectives
                .iter()
                .map(|o| format!("{} {}", o.direction, o.name))
                .collect::<Vec<_>>()
                .join(", "),
            s.search.as_ref().map_or_else(String::new, |x| {
                let hv = &x.hypervolume;
                let reach = meha_explore::output::convergence::evaluations_to_reach(x, 0.99);
                match (hv.value, reach) {
                    (Some(v), Some(at)) => format!(
                        "; hypervolume {v:.4} (normalised by this front's ideal and nadir, \
                         reference 1.1), 99 % of it after {at} evaluations"
                    ),
                    _ => "; hypervolume undefined (a front of fewer than two distinct \
                          points)"
                        .to_owned(),
                }
            }),
            s.run.wall_time_s,
            s.run.designs_per_s,
            s.run.simulated_designs_per_s,
            s.run.simulations_per_s,
            s.run.threads.unwrap_or(0),
            if s.run.report_s > 0.0 {
                format!("; report {:.1} s", s.run.report_s)
            } else {
                String::new()
            },
            out.display(),
            s.files.join(", "),
        );
        super::print(&text)?;
    }
    if args.robust {
        let opts = DirOptions {
            grid: Some(path.clone()),
            designs: Designs::Pareto,
            overrides: Overrides::default(),
            threads: args.threads,
        };
        let r = run_dir(&out, &opts)?;
        if !args.quiet {
            super::print(&super::robust::report(&out, &r))?;
        }
    }
    Ok(())
}

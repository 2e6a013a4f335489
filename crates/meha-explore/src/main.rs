//! `meha-explore`: size, simulate and explore MEHA designs.

mod cli;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Design-space explorer for Miniature Electro-Hydrostatic Actuators.
#[derive(Debug, Parser)]
#[command(
    name = "meha-explore",
    version,
    about,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Default command: explore a grid.
    #[command(flatten)]
    explore: cli::explore::ExploreArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Size one design: every derived quantity of the thesis chapters 3–4 and its feasibility.
    Size(cli::size::SizeArgs),
    /// Combine `--shard K/N` output directories into the files of a single run.
    Merge(cli::merge::MergeArgs),
    /// Regenerate report.html of an output directory from its files (no re-evaluation).
    Report(cli::report::ReportArgs),
    /// Simulate one design in closed loop (step or sine): metrics and an optional trace CSV.
    Simulate(cli::simulate::SimulateArgs),
    /// Frequency response of one design: linear model and nonlinear runs, the three
    /// bandwidths, margins and gains; table, JSON, CSV and a Bode plot (SVG).
    Response(cli::response::ResponseArgs),
    /// Monte Carlo of `[uncertainty]` over a run's front (or given designs): robust.csv.
    Robust(cli::robust::RobustArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Size(a)) => cli::size::run(a),
        Some(Command::Merge(a)) => cli::merge::run(a),
        Some(Command::Simulate(a)) => cli::simulate::run(a),
        Some(Command::Report(a)) => cli::report::run(a),
        Some(Command::Response(a)) => cli::response::run(a),
        Some(Command::Robust(a)) => cli::robust::run(a),
        None => cli::explore::run(&cli.explore),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            // Bad input (config, parameter ranges, refused runs) is exit code 2; a failure
            // while running (I/O) is 1; an interrupted run 130.
            match e.downcast_ref::<meha_explore::ExploreError>() {
                Some(meha_explore::ExploreError::Interrupted { .. }) => ExitCode::from(130),
                Some(x) if !x.is_bad_input() => ExitCode::from(1),
                _ => ExitCode::from(2),
            }
        }
    }
}

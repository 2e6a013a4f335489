//! `meha-explore`: size, simulate and explore MEHA designs.

mod cli;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Design-space explorer for Miniature Electro-Hydrostatic Actuators.
#[derive(Debug, Parser)]
#[command(name = "meha-explore", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Size one design: every derived quantity of the thesis chapters 3–4 and its feasibility.
    Size(cli::size::SizeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Size(a) => cli::size::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            // Bad input (config, parameter ranges) is exit code 2.
            ExitCode::from(2)
        }
    }
}

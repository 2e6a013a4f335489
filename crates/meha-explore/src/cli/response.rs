//! `meha-explore response DESIGN.toml [...]`: the frequency response of one design — the
//! linearised loop and crest-started sine runs of the nonlinear plant at each frequency —
//! with its three bandwidths, the margins and the gains; as a table, JSON, a CSV and a
//! two-panel Bode plot (SVG).

use super::simulate::{ModeArg, parse_gains};
use anyhow::Context as _;
use clap::Args;
use meha_core::params::Mode;
use meha_core::scenario::response::{self, ResponseRequest};
use meha_explore::output::bode::render;
use meha_explore::response::{bode_data, log_space, table, to_json, write_csv};
use std::path::PathBuf;

/// Frequency response and bandwidths of one design.
#[derive(Debug, Args)]
pub struct ResponseArgs {
    /// Design file (any subset of keys; the rest are the prototype's).
    pub design: PathBuf,
    /// Amplitude of the nonlinear runs at the output (deg; default `[requirement]
    /// amplitude_deg`).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_deg: Option<f64>,
    /// Lowest frequency of the table (Hz).
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    pub from_hz: f64,
    /// Highest frequency of the table (Hz).
    #[arg(long, default_value_t = 50.0, allow_hyphen_values = true)]
    pub to_hz: f64,
    /// Frequencies of the table, log-spaced from --from-hz to --to-hz (both included).
    #[arg(long, default_value_t = 21)]
    pub points: usize,
    /// Redundancy mode (default single).
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// `KP_POS,KP_W,KI_W` (1/s, V·s/rad, V/rad) or `auto` (default: `[controller]`).
    #[arg(long)]
    pub gains: Option<String>,
    /// The linear model only: no nonlinear runs, no small/large-signal bandwidths.
    #[arg(long)]
    pub linear_only: bool,
    /// Write the Bode table as CSV here.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the two-panel Bode plot (SVG) here.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// The operating condition.
    #[command(flatten)]
    pub condition: super::condition::ConditionArgs,
}

/// Run the subcommand.
pub fn run(args: &ResponseArgs) -> anyhow::Result<()> {
    let spec = args
        .condition
        .apply(&meha_explore::load_spec(&args.design)?)?;
    let sizing = meha_core::size(&spec)?;
    let frequencies_hz = log_space(args.from_hz, args.to_hz, args.points)?;
    let mode = args.mode.map_or(Mode::Single, Mode::from);
    let req = ResponseRequest {
        mode,
        amplitude_deg: args.amplitude_deg.unwrap_or(spec.requirement.amplitude_deg),
        frequencies_hz,
        gains: args.gains.as_deref().map(parse_gains).transpose()?,
        nonlinear: !args.linear_only,
    };
    let r = response::frequency_response(&spec, &sizing, &req)?;
    let f_req = spec.requirement.frequency_hz;
    if let Some(path) = &args.csv {
        write_csv(path, &r)?;
    }
    if let Some(path) = &args.svg {
        let title = format!(
            "Bode plot: {} — {}, δ/δ_cmd",
            args.design.display(),
            mode.name()
        );
        let data = bode_data(&spec, &sizing, &r, title, args.from_hz, args.to_hz)?;
        let svg = render(&data).context("nothing to plot")?;
        std::fs::write(path, svg).with_context(|| format!("cannot write {}", path.display()))?;
    }
    let out = if args.json {
        serde_json::to_string_pretty(&to_json(&r, f_req))? + "\n"
    } else {
        table(&r, f_req)
    };
    super::print(&out)
}

//! `meha-explore simulate DESIGN.toml --scenario step|sine [...]`: one closed-loop run of
//! the nonlinear plant, its metrics (table or JSON) and an optional trace CSV.

use anyhow::{Context as _, bail};
use clap::{Args, ValueEnum};
use meha_core::params::Mode;
use meha_core::plant::Gains;
use meha_core::scenario::{self, GainsChoice, Metrics, Trace};
use meha_explore::single::{self, SimulateRequest};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

/// Which scenario to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScenarioKind {
    /// A step from neutral at t = 0.
    Step,
    /// A sine, scored over whole periods after the transient.
    Sine,
}

/// Redundancy mode (as in the `[simulation] modes` key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// One MEHA alone.
    Single,
    /// Two identical MEHAs on one lever.
    ActiveActive,
    /// One active MEHA and one with its bypass open.
    ActiveDamped,
}

impl From<ModeArg> for Mode {
    fn from(m: ModeArg) -> Self {
        match m {
            ModeArg::Single => Mode::Single,
            ModeArg::ActiveActive => Mode::ActiveActive,
            ModeArg::ActiveDamped => Mode::ActiveDamped,
        }
    }
}

/// Simulate one design in closed loop.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Design file (any subset of keys; the rest are the prototype's).
    pub design: PathBuf,
    /// Scenario.
    #[arg(long, value_enum)]
    pub scenario: ScenarioKind,
    /// Command amplitude at the output (deg; default `[requirement] amplitude_deg`).
    #[arg(
        long,
        conflicts_with = "amplitude_increments",
        allow_hyphen_values = true
    )]
    pub amplitude_deg: Option<f64>,
    /// Command amplitude at the motor (encoder increments, 3000 per revolution).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_increments: Option<f64>,
    /// Sine frequency (Hz; default `[requirement] frequency_hz`).
    #[arg(long, allow_hyphen_values = true)]
    pub frequency_hz: Option<f64>,
    /// Simulated duration (s; default `[simulation] duration_s`, else step 0.5 s, sine
    /// transient + one period).
    #[arg(long, allow_hyphen_values = true)]
    pub duration_s: Option<f64>,
    /// Redundancy mode (default single; active-active when --fault-at is given).
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
    /// Active-active only: the second MEHA's bypass opens at this time (s).
    #[arg(long, allow_hyphen_values = true)]
    pub fault_at: Option<f64>,
    /// Fixed step (s; default `[simulation] dt_s`, else chosen per design).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// `KP_POS,KP_W,KI_W` (1/s, V·s/rad, V/rad) or `auto` (default: `[controller]`).
    #[arg(long)]
    pub gains: Option<String>,
    /// Write a trace CSV here.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// The operating condition.
    #[command(flatten)]
    pub condition: super::condition::ConditionArgs,
}

/// Parse `--gains`.
pub fn parse_gains(s: &str) -> anyhow::Result<GainsChoice> {
    if s.trim() == "auto" {
        return Ok(GainsChoice::Auto);
    }
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("--gains {s:?}: expected `auto` or KP_POS,KP_W,KI_W"))?;
    let [kp_position, kp_speed, ki_speed] = v[..] else {
        bail!(
            "--gains {s:?}: expected three numbers KP_POS,KP_W,KI_W (1/s, V·s/rad, V/rad) or `auto`"
        );
    };
    for (name, x) in [
        ("KP_POS", kp_position),
        ("KP_W", kp_speed),
        ("KI_W", ki_speed),
    ] {
        if !(x.is_finite() && (0.0..=1e6).contains(&x)) {
            bail!("--gains {name} = {x}: outside the allowed range [0, 1e6]");
        }
    }
    Ok(GainsChoice::Explicit(Gains {
        kp_position,
        ki_position: 0.0,
        kp_speed,
        ki_speed,
    }))
}

/// The request of these arguments (the defaults are the library's,
/// [`meha_explore::single`], shared with `meha.simulate`).
pub fn request(args: &SimulateArgs) -> anyhow::Result<SimulateRequest> {
    let mut r = SimulateRequest::new(match args.scenario {
        ScenarioKind::Step => single::ScenarioKind::Step,
        ScenarioKind::Sine => single::ScenarioKind::Sine,
    });
    r.amplitude_deg = args.amplitude_deg;
    r.amplitude_increments = args.amplitude_increments;
    r.frequency_hz = args.frequency_hz;
    r.duration_s = args.duration_s;
    r.mode = args.mode.map(Mode::from);
    r.fault_at_s = args.fault_at;
    r.dt_s = args.dt;
    r.gains = args.gains.as_deref().map(parse_gains).transpose()?;
    Ok(r)
}

/// The metrics as an aligned table.
pub fn metrics_table(m: &Metrics) -> String {
    let mut out = String::new();
    let opt = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.6}"));
    let rows: [(&str, String); 23] = [
        ("rise_time_s", opt(m.rise_time_s)),
        ("overshoot_deg", opt(m.overshoot_deg)),
        ("overshoot_increments", opt(m.overshoot_increments)),
        ("settling_time_s", opt(m.settling_time_s)),
        ("steady_error_deg", opt(m.steady_error_deg)),
        ("amplitude_ratio", opt(m.amplitude_ratio)),
        ("phase_lag_deg", opt(m.phase_lag_deg)),
        ("rms_error_deg", format!("{:.6}", m.rms_error_deg)),
        ("max_error_deg", format!("{:.6}", m.max_error_deg)),
        ("peak_current_a", format!("{:.6}", m.peak_current_a)),
        ("peak_voltage_v", format!("{:.6}", m.peak_voltage_v)),
        ("saturated_fraction", format!("{:.6}", m.saturated_fraction)),
        ("peak_pressure_pa", format!("{:.1}", m.peak_pressure_pa)),
        ("min_pressure_pa", format!("{:.1}", m.min_pressure_pa)),
        (
            "input_peak_pressure_pa",
            format!("{:.1}", m.input_peak_pressure_pa),
        ),
        (
            "input_min_pressure_pa",
            format!("{:.1}", m.input_min_pressure_pa),
        ),
        ("energy_per_period_j", opt(m.energy_per_period_j)),
        ("fault_deviation_deg", opt(m.fault_deviation_deg)),
        ("dt_s", format!("{:e}", m.dt_s)),
        // The gains of the run: explicit, or what `auto` chose.
        ("kp_position_per_s", format!("{:.6}", m.kp_position_per_s)),
        ("ki_position_per_s2", format!("{:.6}", m.ki_position_per_s2)),
        (
            "kp_speed_v_s_per_rad",
            format!("{:.6}", m.kp_speed_v_s_per_rad),
        ),
        ("ki_speed_v_per_rad", format!("{:.6}", m.ki_speed_v_per_rad)),
    ];
    for (k, v) in rows {
        let _ = writeln!(out, "{k:<22} {v}");
    }
    out
}

/// Write a trace as CSV with the unit-carrying header.
pub fn write_trace(path: &std::path::Path, tr: &Trace) -> anyhow::Result<()> {
    let f = std::fs::File::create(path)
        .with_context(|| format!("cannot create trace file {}", path.display()))?;
    let mut w = std::io::BufWriter::new(f);
    writeln!(w, "{}", scenario::trace::HEADER.join(","))?;
    for row in tr.rows() {
        let line: Vec<String> = row.iter().map(ToString::to_string).collect();
        writeln!(w, "{}", line.join(","))?;
    }
    w.flush()
        .with_context(|| format!("cannot write trace file {}", path.display()))?;
    Ok(())
}

/// Run the subcommand.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let spec = args
        .condition
        .apply(&meha_explore::load_spec(&args.design)?)?;
    let sizing = meha_core::size(&spec)?;
    let run = request(args)?.run(&spec)?;
    let mut trace = args.trace.as_ref().map(|_| Trace::with_max_points(20_000));
    let m = scenario::simulate(&spec, &sizing, &run, trace.as_mut())?;
    if let (Some(path), Some(tr)) = (&args.trace, &trace) {
        write_trace(path, tr)?;
    }
    let out = if args.json {
        serde_json::to_string_pretty(&m)? + "\n"
    } else {
        metrics_table(&m)
    };
    super::print(&out)
}

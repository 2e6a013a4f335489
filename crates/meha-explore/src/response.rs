//! The frequency response of one design as the CLI (`meha-explore response`) and Python
//! (`meha.frequency_response`) report it: the frequencies of the table, the aligned table,
//! the JSON object, the CSV columns and the Bode plot's data, from
//! [`meha_core::scenario::response::frequency_response`].

use crate::output::bode::BodeData;
use anyhow::{Context as _, bail};
use meha_core::scenario::response::{
    self, FrequencyResponse, ResponsePoint, SMALL_SIGNAL_AMPLITUDE_DEG,
};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::io::Write as _;

/// Header of the Bode table (CSV and the printed table).
pub const HEADER: [&str; 7] = [
    "frequency_hz",
    "linear_amplitude_ratio",
    "linear_gain_db",
    "linear_phase_deg",
    "nonlinear_amplitude_ratio",
    "nonlinear_gain_db",
    "nonlinear_phase_deg",
];

/// `points` log-spaced frequencies from `lo` to `hi` (Hz), both included.
pub fn log_space(lo: f64, hi: f64, points: usize) -> anyhow::Result<Vec<f64>> {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi <= 1000.0 && lo <= hi) {
        bail!("from_hz = {lo}, to_hz = {hi}: need 0 < from_hz ≤ to_hz ≤ 1000 Hz");
    }
    if !(1..=10_000).contains(&points) || (points == 1 && lo < hi) {
        bail!("points = {points}: need 1 to 10000 (2 or more when from_hz < to_hz)");
    }
    if points == 1 {
        return Ok(vec![lo]);
    }
    let r = (hi / lo).ln() / (points - 1) as f64;
    Ok((0..points)
        .map(|i| {
            if i + 1 == points {
                hi
            } else {
                lo * (r * i as f64).exp()
            }
        })
        .collect())
}

/// Phase in Bode convention (deg, negative = lag).
fn phase(p: &ResponsePoint) -> f64 {
    -p.phase_lag_deg
}

/// One table row's seven cells (empty nonlinear cells when not simulated or failed).
fn cells(lin: &ResponsePoint, nl: Option<&Result<ResponsePoint, String>>) -> [String; 7] {
    let (a, g, p) = match nl {
        Some(Ok(n)) => (
            format!("{:.6}", n.amplitude_ratio),
            format!("{:.3}", n.gain_db()),
            format!("{:.2}", phase(n)),
        ),
        _ => (String::new(), String::new(), String::new()),
    };
    [
        format!("{}", lin.frequency_hz),
        format!("{:.6}", lin.amplitude_ratio),
        format!("{:.3}", lin.gain_db()),
        format!("{:.2}", phase(lin)),
        a,
        g,
        p,
    ]
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_owned(), |x| format!("{x:.3}"))
}

/// The report as an aligned table.
pub fn table(r: &FrequencyResponse, requirement_hz: f64) -> String {
    let mut out = String::new();
    let b = &r.bandwidths;
    let g = &r.gains;
    let m = &r.margins;
    let _ = writeln!(
        out,
        "mode {}, nonlinear runs at ±{}°",
        r.mode.name(),
        r.amplitude_deg
    );
    let _ = writeln!(
        out,
        "gains                      kp_position_per_s {:.4}, kp_speed_v_s_per_rad {:.5}, ki_speed_v_per_rad {:.4}, ki_position_per_s2 {}",
        g.kp_position, g.kp_speed, g.ki_speed, g.ki_position
    );
    let _ = writeln!(
        out,
        "margins                    phase {:.1}° at {:.2} Hz, gain {:.1} dB at {:.2} Hz",
        m.phase_margin_deg, m.crossover_hz, m.gain_margin_db, m.phase_crossover_hz
    );
    let _ = writeln!(
        out,
        "bandwidth_linear_hz        {:.3}   (−3 dB at {:.3} Hz, −45° at {:.3} Hz)",
        b.linear.bandwidth_hz, b.linear.gain_hz, b.linear.phase_hz
    );
    let small = b.small_signal.map(|s| s.bandwidth_hz);
    let large = b.large_signal.map(|s| s.bandwidth_hz);
    let _ = writeln!(
        out,
        "bandwidth_small_signal_hz  {}   (±{SMALL_SIGNAL_AMPLITUDE_DEG}°)",
        opt(small)
    );
    let _ = writeln!(
        out,
        "bandwidth_large_signal_hz  {}   (± requirement amplitude)",
        opt(large)
    );
    let _ = writeln!(
        out,
        "tracking_margin            {}   (large-signal bandwidth / {requirement_hz} Hz)",
        opt(large.map(|l| l / requirement_hz))
    );
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{:>12} {:>23} {:>15} {:>17} {:>26} {:>18} {:>20}",
        HEADER[0], HEADER[1], HEADER[2], HEADER[3], HEADER[4], HEADER[5], HEADER[6]
    );
    for (i, lin) in r.linear.iter().enumerate() {
        let nl = r.nonlinear.get(i);
        let c = cells(lin, nl);
        let _ = write!(
            out,
            "{:>12.4} {:>23} {:>15} {:>17} {:>26} {:>18} {:>20}",
            lin.frequency_hz, c[1], c[2], c[3], c[4], c[5], c[6]
        );
        if let Some(Err(e)) = nl {
            let _ = write!(out, "   nonlinear run failed: {e}");
        }
        let _ = writeln!(out);
    }
    out
}

/// The report as JSON: the three bandwidths (Hz, `null` when not searched) and their
/// details, the gains, the margins and the `points`.
pub fn to_json(r: &FrequencyResponse, requirement_hz: f64) -> Value {
    let b = &r.bandwidths;
    let large = b.large_signal.map(|s| s.bandwidth_hz);
    let point = |p: &ResponsePoint| {
        json!({
            "amplitude_ratio": p.amplitude_ratio,
            "gain_db": p.gain_db(),
            "phase_deg": phase(p),
        })
    };
    let points: Vec<Value> = r
        .linear
        .iter()
        .enumerate()
        .map(|(i, lin)| {
            let nl = match r.nonlinear.get(i) {
                Some(Ok(p)) => point(p),
                Some(Err(e)) => json!({ "error": e }),
                None => Value::Null,
            };
            json!({ "frequency_hz": lin.frequency_hz, "linear": point(lin), "nonlinear": nl })
        })
        .collect();
    json!({
        "mode": r.mode.name(),
        "amplitude_deg": r.amplitude_deg,
        "bandwidth_linear_hz": b.linear.bandwidth_hz,
        "bandwidth_linear_gain_hz": b.linear.gain_hz,
        "bandwidth_linear_phase_hz": b.linear.phase_hz,
        "bandwidth_small_signal_hz": b.small_signal.map(|s| s.bandwidth_hz),
        "bandwidth_large_signal_hz": large,
        "tracking_margin": large.map(|l| l / requirement_hz),
        "small_signal_search": b.small_signal,
        "large_signal_search": b.large_signal,
        "gains": {
            "kp_position_per_s": r.gains.kp_position,
            "ki_position_per_s2": r.gains.ki_position,
            "kp_speed_v_s_per_rad": r.gains.kp_speed,
            "ki_speed_v_per_rad": r.gains.ki_speed,
        },
        "margins": r.margins,
        "points": points,
    })
}

/// Write the Bode table as CSV.
pub fn write_csv(path: &std::path::Path, r: &FrequencyResponse) -> anyhow::Result<()> {
    let f =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(f);
    writeln!(w, "{}", HEADER.join(","))?;
    for (i, lin) in r.linear.iter().enumerate() {
        writeln!(w, "{}", cells(lin, r.nonlinear.get(i)).join(","))?;
    }
    w.flush()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// The Bode plot's data: the linear model densely (400 points) over the table's range.
pub fn bode_data(
    spec: &meha_core::Spec,
    sizing: &meha_core::Sizing,
    r: &FrequencyResponse,
    title: String,
    lo: f64,
    hi: f64,
) -> anyhow::Result<BodeData> {
    let lin = response::linear_model(spec, sizing, r.mode, r.gains)?;
    let dense = log_space(lo, hi, if lo < hi { 400 } else { 1 })?;
    let linear = response::linear_response(&lin.closed_loop(), &dense)
        .iter()
        .map(|p| (p.frequency_hz, p.gain_db(), phase(p)))
        .collect();
    let nonlinear = r
        .nonlinear
        .iter()
        .filter_map(|p| p.as_ref().ok())
        .map(|p| (p.frequency_hz, p.gain_db(), phase(p)))
        .collect();
    let b = &r.bandwidths;
    let mut bandwidths = vec![("linear bandwidth".to_owned(), b.linear.bandwidth_hz)];
    if let Some(s) = b.small_signal {
        bandwidths.push((
            format!("small-signal (±{SMALL_SIGNAL_AMPLITUDE_DEG}°) bandwidth"),
            s.bandwidth_hz,
        ));
    }
    if let Some(s) = b.large_signal {
        bandwidths.push((
            format!(
                "large-signal (±{}°) bandwidth",
                spec.requirement.amplitude_deg
            ),
            s.bandwidth_hz,
        ));
    }
    Ok(BodeData {
        title,
        linear,
        nonlinear,
        nonlinear_label: format!("nonlinear plant, ±{}°", r.amplitude_deg),
        requirement_hz: spec.requirement.frequency_hz,
        bandwidths,
    })
}

/// The Bode table's columns by name ([`HEADER`]), for numpy: NaN where a nonlinear point
/// was not simulated or failed.
pub fn columns(r: &FrequencyResponse) -> Vec<(&'static str, Vec<f64>)> {
    let nl = |i: usize, f: fn(&ResponsePoint) -> f64| match r.nonlinear.get(i) {
        Some(Ok(p)) => f(p),
        _ => f64::NAN,
    };
    let n = r.linear.len();
    let lin = |f: fn(&ResponsePoint) -> f64| r.linear.iter().map(f).collect::<Vec<f64>>();
    vec![
        (HEADER[0], lin(|p| p.frequency_hz)),
        (HEADER[1], lin(|p| p.amplitude_ratio)),
        (HEADER[2], lin(ResponsePoint::gain_db)),
        (HEADER[3], lin(phase)),
        (
            HEADER[4],
            (0..n).map(|i| nl(i, |p| p.amplitude_ratio)).collect(),
        ),
        (
            HEADER[5],
            (0..n).map(|i| nl(i, ResponsePoint::gain_db)).collect(),
        ),
        (HEADER[6], (0..n).map(|i| nl(i, phase)).collect()),
    ]
}

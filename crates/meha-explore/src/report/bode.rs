//! The Bode plot of each analysed front design, in every simulated mode: the linearised
//! closed loop δ/δ_cmd ([`meha_core::scenario::response::frequency_response`] with the
//! linear model only, the gains of the design's tracking run — the `[controller]` rule of
//! `meha-explore response`) over a frequency range around the design's bandwidths, and the
//! three bandwidths of its row (linear, small-signal ±4°, large-signal ± the requirement's
//! amplitude) to mark on it.
//!
//! **Range.** From a tenth of the smallest to ten times the largest of the row's bandwidths
//! in every mode and the requirement's frequency, within [[`MIN_HZ`], [`MAX_HZ`]], log-spaced
//! at [`PER_DECADE`] points a decade (at most [`MAX_POINTS`]); one range per design, shared
//! by its modes. The nonlinear runs of `meha-explore response` are not repeated: the small-
//! and large-signal bandwidths are the row's, found by the run's searches.

use super::space::Space;
use super::table::Table;
use crate::error::ExploreError;
use crate::response::log_space;
use crate::units::sig;
use meha_core::params::Mode;
use meha_core::scenario::response::{
    self, ResponseRequest, SMALL_SIGNAL_AMPLITUDE_DEG, frequency_response,
};
use meha_core::sizing::size_unchecked;
use rayon::prelude::*;
use serde_json::{Value, json};

/// Lowest frequency plotted (Hz).
pub const MIN_HZ: f64 = 0.01;
/// Highest frequency plotted (Hz; the response's own limit is 1000 Hz).
pub const MAX_HZ: f64 = 1000.0;
/// Points per decade.
pub const PER_DECADE: f64 = 40.0;
/// Points per curve, at most.
pub const MAX_POINTS: usize = 160;

/// One mode's curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModeBode {
    /// Mode name (`active-damped`).
    pub mode: &'static str,
    /// Gain (dB) at each frequency of the design's range.
    pub gain_db: Vec<f64>,
    /// Phase (deg, negative = lag) at each frequency.
    pub phase_deg: Vec<f64>,
    /// The row's bandwidths: (column, label, Hz or `None` when the row has none).
    pub bandwidths: Vec<(String, String, Option<f64>)>,
    /// Phase margin (deg) and crossover (Hz) of the linearised position loop.
    pub margin: Option<(f64, f64)>,
    /// Why there is no curve (the plant cannot be built, …).
    pub error: Option<String>,
}

/// One design's frequency responses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DesignBode {
    /// The frequencies (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// One per simulated mode.
    pub modes: Vec<ModeBode>,
    /// The requirement's frequency (Hz).
    pub requirement_hz: f64,
}

/// The row's three bandwidths in `mode`: (column, label, value).
fn row_bandwidths(
    front: &Table,
    r: usize,
    mode: Mode,
    amplitude_deg: f64,
) -> Vec<(String, String, Option<f64>)> {
    [
        ("bandwidth_linear_hz", "linear bandwidth".to_owned()),
        (
            "bandwidth_small_signal_hz",
            format!("small-signal (±{SMALL_SIGNAL_AMPLITUDE_DEG}°) bandwidth"),
        ),
        (
            "bandwidth_large_signal_hz",
            format!("large-signal (±{amplitude_deg}°) bandwidth"),
        ),
    ]
    .into_iter()
    .map(|(c, label)| {
        let col = format!("{}_{c}", mode.column());
        let v = front.num(r, &col).filter(|v| *v > 0.0);
        (col, label, v)
    })
    .collect()
}

/// The frequencies of a design whose bandwidths (every mode) and requirement are `marks`.
pub fn range(marks: &[f64]) -> Vec<f64> {
    let (lo, hi) = marks
        .iter()
        .filter(|v| v.is_finite() && **v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let (mut lo, hi) = if hi > 0.0 {
        ((lo / 10.0).max(MIN_HZ), (hi * 10.0).min(MAX_HZ))
    } else {
        (0.5, 50.0)
    };
    if lo >= hi {
        lo = (hi / 100.0).max(MIN_HZ);
    }
    let n = ((PER_DECADE * (hi / lo).log10()).ceil() as usize + 1).clamp(2, MAX_POINTS);
    log_space(lo, hi, n).unwrap_or_default()
}

fn one(
    grid: &Space<'_>,
    front: &Table,
    r: usize,
    index: u64,
    values: &[f64],
) -> Result<DesignBode, ExploreError> {
    let spec = grid.spec(index, values)?;
    let sizing = size_unchecked(&spec);
    let amp = spec.requirement.amplitude_deg;
    let req_hz = spec.requirement.frequency_hz;
    let marks: Vec<Vec<(String, String, Option<f64>)>> = grid
        .modes()
        .iter()
        .map(|&m| row_bandwidths(front, r, m, amp))
        .collect();
    let mut all: Vec<f64> = marks.iter().flatten().filter_map(|(_, _, v)| *v).collect();
    all.push(req_hz);
    let frequencies_hz = range(&all);
    let modes = grid
        .modes()
        .iter()
        .zip(marks)
        .map(|(&mode, bandwidths)| {
            let req = ResponseRequest {
                mode,
                amplitude_deg: amp,
                frequencies_hz: frequencies_hz.clone(),
                gains: None,
                nonlinear: false,
            };
            match frequency_response(&spec, &sizing, &req) {
                Ok(fr) => ModeBode {
                    mode: mode.name(),
                    gain_db: fr
                        .linear
                        .iter()
                        .map(response::ResponsePoint::gain_db)
                        .collect(),
                    phase_deg: fr.linear.iter().map(|p| -p.phase_lag_deg).collect(),
                    bandwidths,
                    margin: Some((fr.margins.phase_margin_deg, fr.margins.crossover_hz)),
                    error: None,
                },
                Err(e) => ModeBode {
                    mode: mode.name(),
                    bandwidths,
                    error: Some(crate::evaluate::finite_text(&e.to_string())),
                    ..ModeBode::default()
                },
            }
        })
        .collect();
    Ok(DesignBode {
        frequencies_hz,
        modes,
        requirement_hz: req_hz,
    })
}

/// The responses of the front designs `rows` of `front` (`indices[k]`, `values[k]`: the
/// design of row `rows[k]`) on `threads` threads, in order.
pub fn analyse(
    grid: &Space<'_>,
    front: &Table,
    rows: &[usize],
    indices: &[u64],
    values: &[Vec<f64>],
    threads: usize,
) -> Result<Vec<DesignBode>, ExploreError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ExploreError::Refused(format!("cannot start {threads} threads: {e}")))?;
    pool.install(|| {
        rows.par_iter()
            .zip(indices)
            .zip(values)
            .map(|((&r, &i), v)| one(grid, front, r, i, v))
            .collect()
    })
}

/// A design's responses as the page's script draws them (4 significant digits).
pub fn to_json(b: &DesignBode) -> Value {
    let s = |v: &[f64]| v.iter().map(|x| sig(*x, 4)).collect::<Vec<f64>>();
    json!({
        "f": s(&b.frequencies_hz),
        "requirement_hz": b.requirement_hz,
        "modes": b.modes.iter().map(|m| json!({
            "mode": m.mode,
            "gain_db": s(&m.gain_db),
            "phase_deg": s(&m.phase_deg),
            "bandwidths": m.bandwidths.iter().map(|(c, l, v)| json!({"column": c, "label": l, "hz": v})).collect::<Vec<_>>(),
            "phase_margin_deg": m.margin.map(|x| sig(x.0, 4)),
            "crossover_hz": m.margin.map(|x| sig(x.1, 4)),
            "error": m.error,
        })).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::Status;
    use crate::grid::Grid;
    use std::path::Path;

    /// The range spans a decade either side of the marks, within [0.01, 1000] Hz, log-spaced.
    #[test]
    fn range_brackets_the_bandwidths() {
        let f = range(&[3.0, 12.0, 8.0]);
        assert!((f[0] - 0.3).abs() < 1e-12 && (f[f.len() - 1] - 120.0).abs() < 1e-9);
        // 40 a decade over 2.6 decades: ⌈104.1⌉ + 1 = 106 points; consecutive ratios equal (log-spaced).
        assert_eq!(f.len(), 106);
        let r0 = f[1] / f[0];
        assert!(f.windows(2).all(|w| (w[1] / w[0] - r0).abs() < 1e-9));
        let g = range(&[0.0, f64::NAN]);
        assert_eq!((g[0], g[g.len() - 1]), (0.5, 50.0));
        let h = range(&[500.0]);
        assert!(h[0] >= 50.0 - 1e-9 && h[h.len() - 1] <= MAX_HZ);
    }

    /// The curve agrees with the row: at the row's linear bandwidth (found by the run's
    /// own search, `linear_bandwidth`: regula falsi to 1e-9) the plotted curve, interpolated
    /// in log f between its points (40 a decade), meets the criterion's boundary — gain
    /// −3.01 dB (1/√2) within 0.05 dB or phase −45° within 0.5° (the interpolation error of
    /// a smooth curve over a 6 % frequency step) — and every plotted point below 0.97 × that
    /// bandwidth meets the criterion (gain ≥ −3.01 dB, phase ≥ −45°).
    #[test]
    fn the_curve_crosses_the_criterion_at_the_rows_linear_bandwidth() {
        let g = Grid::parse(
            "[design]\nlead_mm = [1.0, 2.0]\nlever_mm = [23.33]\n\
             [simulation]\nmodes = [\"single\", \"active-damped\"]\nbandwidth = false\n",
            Path::new("b.toml"),
        )
        .unwrap();
        let rows = crate::run::evaluate_range(&g, 0..g.len(), 1).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("pareto.csv");
        let mut text = crate::output::csv::header_line(g.schema());
        for r in &rows {
            crate::output::csv::write_row(g.schema(), r, &mut text);
        }
        std::fs::write(&p, &text).unwrap();
        let t = Table::read(&p).unwrap();
        let sp = Space::of_grid(&g);
        let ok: Vec<usize> = (0..rows.len())
            .filter(|&k| rows[k].status != Status::Infeasible)
            .collect();
        assert!(!ok.is_empty());
        let idx: Vec<u64> = ok.iter().map(|&k| rows[k].index).collect();
        let vals: Vec<Vec<f64>> = idx.iter().map(|&i| g.values_at(i).unwrap()).collect();
        let b = analyse(&sp, &t, &ok, &idx, &vals, 2).unwrap();
        assert_eq!(b, analyse(&sp, &t, &ok, &idx, &vals, 1).unwrap());
        let limit_db = 20.0 * std::f64::consts::FRAC_1_SQRT_2.log10();
        for d in &b {
            assert_eq!(d.modes.len(), 2);
            for m in &d.modes {
                assert!(m.error.is_none(), "{:?}", m.error);
                let bw = m.bandwidths[0].2.expect("a linear bandwidth");
                // Without the nonlinear searches the row has no small/large bandwidths.
                assert!(m.bandwidths[1].2.is_none() && m.bandwidths[2].2.is_none());
                let f = &d.frequencies_hz;
                assert!(f[0] <= bw / 10.0 * 1.000_001 && f[f.len() - 1] >= bw);
                let k = f.iter().position(|&x| x > bw).unwrap();
                let w = (bw / f[k - 1]).ln() / (f[k] / f[k - 1]).ln();
                let at = |y: &[f64]| y[k - 1] + w * (y[k] - y[k - 1]);
                let (gain, phase) = (at(&m.gain_db), at(&m.phase_deg));
                assert!(
                    (gain - limit_db).abs() < 0.05 || (phase + 45.0).abs() < 0.5,
                    "{} at {bw} Hz: {gain} dB, {phase}°",
                    m.mode
                );
                for (i, &x) in f.iter().enumerate().filter(|(_, x)| **x < 0.97 * bw) {
                    assert!(
                        m.gain_db[i] >= limit_db && m.phase_deg[i] >= -45.0,
                        "{} at {x} Hz",
                        m.mode
                    );
                }
            }
        }
    }
}

//! What the report computes for the front designs at the end of a run: the ±amplitude /
//! frequency tracking trace in every mode (`meha_core::scenario::simulate` with a
//! [`Trace`]), and the local sensitivity of every objective to every variable.
//!
//! # Elasticity
//! `E = (∂f/∂x) · x / f`, the percent change of objective `f` per percent change of
//! variable `x`, by central differences with a relative step `h` ([`STEP`], 1 %):
//! `E ≈ (f(x(1+h)) − f(x(1−h))) / (2h·x) · x / f(x)`. Each neighbour is evaluated through
//! the explorer's own path ([`Evaluator::evaluate_batch`]: validation, sizing, limits,
//! simulation in lanes). A neighbour that is infeasible, diverges, errs or has no finite
//! objective is not used: the difference is one-sided on the other neighbour (and says
//! which limit blocked the side), or undefined when both fail or `x` or `f` is 0.

use super::space::Space;
use crate::evaluate::{Candidate, Evaluator, Row, Status};
use crate::outputs::OutputRef;
use meha_core::scenario::{self, Trace};
use meha_core::sizing::size_unchecked;
use rayon::prelude::*;

/// Relative step of the central differences.
pub const STEP: f64 = 0.01;

/// Rows kept per trace (about).
pub const TRACE_POINTS: usize = 400;

/// The trace of one mode.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModeTrace {
    /// Mode name (`active-damped`).
    pub mode: &'static str,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Command (deg).
    pub command_deg: Vec<f64>,
    /// Deflection (deg).
    pub deflection_deg: Vec<f64>,
    /// Motor current (A).
    pub current_a: Vec<f64>,
    /// Chamber pressures (Pa).
    pub p_a_pa: Vec<f64>,
    /// Chamber pressure B (Pa).
    pub p_b_pa: Vec<f64>,
    /// Accumulator pressure (Pa).
    pub p_acc_pa: Vec<f64>,
    /// Why there is no trace (the simulation failed).
    pub error: Option<String>,
}

/// One elasticity.
#[derive(Debug, Clone, PartialEq)]
pub struct Elasticity {
    /// The value, `None` when undefined.
    pub value: Option<f64>,
    /// How it was computed: `central`, or why it is one-sided or undefined.
    pub note: String,
}

/// Everything computed for one front design.
#[derive(Debug, Clone, PartialEq)]
pub struct Details {
    /// Grid index.
    pub index: u64,
    /// Traces, one per mode of the grid.
    pub traces: Vec<ModeTrace>,
    /// `[objective][axis]`.
    pub elasticity: Vec<Vec<Elasticity>>,
    /// Limits that a 1 % move of a variable runs into (`lever_mm −1 %: …`).
    pub blocked: Vec<String>,
}

/// A neighbour's variable value and its objective values (or why it is not usable).
type Neighbour = (f64, Result<Vec<f64>, String>);

/// Which neighbour.
#[derive(Clone, Copy)]
enum Side {
    Down,
    Up,
}

fn trace(spec: &meha_core::Spec, mode: meha_core::params::Mode) -> ModeTrace {
    let sizing = size_unchecked(spec);
    let mut tr = Trace::with_max_points(TRACE_POINTS);
    let run = scenario::tracking_run(spec, mode);
    match scenario::simulate(spec, &sizing, &run, Some(&mut tr)) {
        Ok(_) => ModeTrace {
            mode: mode.name(),
            t_s: tr.t_s,
            command_deg: tr.command_deg,
            deflection_deg: tr.deflection_deg,
            current_a: tr.current_a,
            p_a_pa: tr.p_a_pa,
            p_b_pa: tr.p_b_pa,
            p_acc_pa: tr.p_acc_pa,
            error: None,
        },
        Err(e) => ModeTrace {
            mode: mode.name(),
            error: Some(crate::evaluate::finite_text(&e.to_string())),
            ..ModeTrace::default()
        },
    }
}

/// The usable objective values of a neighbour's row, or why it is not usable.
fn usable(row: &Row, refs: &[OutputRef]) -> Result<Vec<f64>, String> {
    match row.status {
        Status::Infeasible | Status::Diverged | Status::Error => Err(row
            .reasons
            .first()
            .cloned()
            .unwrap_or_else(|| row.status.name().to_owned())),
        Status::Ok | Status::Rejected => refs
            .iter()
            .map(|&r| row.output(r).filter(|v| v.is_finite()))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| {
                row.reasons
                    .first()
                    .cloned()
                    .unwrap_or_else(|| "objective not available".to_owned())
            }),
    }
}

/// Analyse the front designs `indices` of `grid` (`values[k]`: their variable values,
/// `base[k]`: their objective values, in the objective order) on `threads` threads.
/// Deterministic for any thread count.
pub fn analyse(
    grid: &Space<'_>,
    indices: &[u64],
    values: &[Vec<f64>],
    base: &[Vec<f64>],
    threads: usize,
) -> Result<Vec<Details>, crate::ExploreError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| {
            crate::ExploreError::Refused(format!("cannot start {threads} threads: {e}"))
        })?;
    let axes = grid.axes();
    let modes = grid.modes();
    let refs: Vec<OutputRef> = grid
        .objectives()
        .iter()
        .map(|o| {
            grid.schema()
                .layout()
                .resolve(&o.name)
                .unwrap_or(OutputRef::Sizing(0))
        })
        .collect();
    // Every neighbour of every design: (design k, axis a, side, value, the candidate).
    let mut jobs: Vec<(usize, usize, Side, f64, Candidate)> = Vec::new();
    let mut specs = Vec::with_capacity(indices.len());
    for (k, (&i, values)) in indices.iter().zip(values).enumerate() {
        let spec = grid.spec(i, values)?;
        for (a, &x) in values.iter().enumerate() {
            if x == 0.0 {
                continue;
            }
            for (side, s) in [(Side::Down, -1.0), (Side::Up, 1.0)] {
                let v = x * (1.0 + s * STEP);
                let mut n = values.clone();
                n[a] = v;
                jobs.push((
                    k,
                    a,
                    side,
                    v,
                    Candidate {
                        index: i,
                        values: n,
                    },
                ));
            }
        }
        specs.push(spec);
    }
    let ev = Evaluator::new(grid.schema());
    let (rows, traces) = pool.install(|| {
        let rows: Vec<Row> = jobs
            .par_chunks(32)
            .flat_map_iter(|chunk| {
                ev.evaluate_batch(chunk.iter().map(|(_, _, _, _, c)| c.clone()).collect())
            })
            .collect();
        let traces: Vec<Vec<ModeTrace>> = specs
            .par_iter()
            .map(|s| modes.iter().map(|&m| trace(s, m)).collect())
            .collect();
        (rows, traces)
    });
    let n_obj = refs.len();
    let mut out: Vec<Details> = indices
        .iter()
        .zip(traces)
        .map(|(&index, traces)| Details {
            index,
            traces,
            elasticity: vec![
                vec![
                    Elasticity {
                        value: None,
                        note: "variable is 0".into()
                    };
                    axes.len()
                ];
                n_obj
            ],
            blocked: Vec::new(),
        })
        .collect();
    // Pair the two sides of each (design, axis).
    let mut sides: std::collections::BTreeMap<(usize, usize), [Option<Neighbour>; 2]> =
        std::collections::BTreeMap::new();
    for ((k, a, side, v, _), row) in jobs.iter().zip(&rows) {
        let e = sides.entry((*k, *a)).or_default();
        e[*side as usize] = Some((*v, usable(row, &refs)));
    }
    for ((k, a), [down, up]) in sides {
        let (Some((xd, fd)), Some((xu, fu))) = (down, up) else {
            continue;
        };
        let x0 = specs[k].get(axes[a].section, axes[a].key).unwrap_or(0.0);
        let key = axes[a].key;
        if let Err(why) = &fd {
            out[k].blocked.push(format!("{key} −1 %: {why}"));
        }
        if let Err(why) = &fu {
            out[k].blocked.push(format!("{key} +1 %: {why}"));
        }
        for (o, &f0) in base[k].iter().enumerate().take(n_obj) {
            out[k].elasticity[o][a] = combine(f0, x0, (xd, pick(&fd, o)), (xu, pick(&fu, o)));
        }
    }
    Ok(out)
}

/// Objective `o` of a neighbour, or why it is not usable.
fn pick(r: &Result<Vec<f64>, String>, o: usize) -> Result<f64, &str> {
    r.as_ref().map(|v| v[o]).map_err(String::as_str)
}

/// Elasticities whose two one-sided values differ by more than this fraction of the larger
/// (and are not both below [`SMOOTH_FLOOR`]) are flagged as not smooth.
pub const SMOOTH_TOLERANCE: f64 = 0.5;
/// One-sided elasticities both below this are small enough to be called smooth.
pub const SMOOTH_FLOOR: f64 = 0.1;

/// The elasticity at `(x0, f0)` from the neighbours `(x, f(x) or why not)` below and above.
///
/// Central when both neighbours are usable — and flagged when the two one-sided values
/// disagree (a jump or kink between the neighbours, e.g. where the model changes regime or
/// the step size a design gets changes: the central value then averages across it);
/// one-sided when one fails; undefined when both fail or `f0` is 0.
pub fn combine(
    f0: f64,
    x0: f64,
    (xd, fd): (f64, Result<f64, &str>),
    (xu, fu): (f64, Result<f64, &str>),
) -> Elasticity {
    let e = |slope: f64| Some(slope * x0 / f0).filter(|v| v.is_finite() && f0 != 0.0);
    let (value, note) = match (fd, fu) {
        (Ok(d), Ok(u)) => {
            let central = e((u - d) / (xu - xd));
            let (lo, hi) = (e((f0 - d) / (x0 - xd)), e((u - f0) / (xu - x0)));
            let note = match (lo, hi) {
                (Some(l), Some(h))
                    if l.abs().max(h.abs()) > SMOOTH_FLOOR
                        && (l - h).abs() > SMOOTH_TOLERANCE * l.abs().max(h.abs()) =>
                {
                    format!(
                        "not smooth here: E = {l:.3} from below, {h:.3} from above (a jump or \
                         kink between the neighbours; the central value averages it)"
                    )
                }
                _ => "central".to_owned(),
            };
            (central, note)
        }
        (Err(why), Ok(u)) => (
            e((u - f0) / (xu - x0)),
            format!("one-sided (+1 % only; −1 %: {why})"),
        ),
        (Ok(d), Err(why)) => (
            e((f0 - d) / (x0 - xd)),
            format!("one-sided (−1 % only; +1 %: {why})"),
        ),
        (Err(_), Err(_)) => {
            return Elasticity {
                value: None,
                note: "undefined: both neighbours fail".to_owned(),
            };
        }
    };
    if value.is_none() {
        return Elasticity {
            value: None,
            note: "undefined: objective is 0".to_owned(),
        };
    }
    Elasticity { value, note }
}

/// The design of `grid` with every axis at the thesis prototype's value (the prototype
/// itself when it is on the grid), evaluated: its row, or `None` when an axis has no
/// prototype value.
pub fn prototype(grid: &Space<'_>) -> Option<Row> {
    let proto = meha_core::Spec::prototype();
    let values = grid
        .axes()
        .iter()
        .map(|a| proto.get(a.section, a.key))
        .collect::<Option<Vec<f64>>>()?;
    Evaluator::new(grid.schema())
        .evaluate_batch(vec![Candidate {
            index: grid.prototype_index().unwrap_or(u64::MAX),
            values,
        }])
        .pop()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use std::path::Path;

    /// The report's elasticity is the central difference of the explorer's own rows: for
    /// `mass_kg` (a sizing output, no simulation noise) it equals the value recomputed by
    /// hand from the sizing of the two neighbours; the traces are the ±20° command.
    /// The definition on exact functions: f = x² has E = 2 everywhere (central differences
    /// are exact for a quadratic: (1.01² − 0.99²)/0.02 = 2); a jump between the neighbours
    /// is flagged; a failing side makes it one-sided (f = x² from above: (1.0201 − 1)/0.01 =
    /// 2.01); both failing or f0 = 0 leave it undefined.
    #[test]
    fn combine_is_central_one_sided_or_flagged() {
        let (xd, xu) = (0.99, 1.01);
        let c = combine(1.0, 1.0, (xd, Ok(xd * xd)), (xu, Ok(xu * xu)));
        assert_eq!(c.note, "central");
        assert!((c.value.unwrap() - 2.0).abs() < 1e-12);
        let j = combine(1.0, 1.0, (xd, Ok(1.03)), (xu, Ok(1.0001)));
        assert!(j.note.starts_with("not smooth"), "{}", j.note);
        let o = combine(
            1.0,
            1.0,
            (xd, Err("lever_mm = 19.8 (must be >= 20)")),
            (xu, Ok(xu * xu)),
        );
        assert!(o.note.contains("+1 % only") && o.note.contains("lever_mm"));
        assert!((o.value.unwrap() - 2.01).abs() < 1e-9);
        assert!(
            combine(1.0, 1.0, (xd, Err("a")), (xu, Err("b")))
                .value
                .is_none()
        );
        assert!(
            combine(0.0, 1.0, (xd, Ok(0.1)), (xu, Ok(0.2)))
                .value
                .is_none()
        );
    }

    #[test]
    fn elasticity_is_the_central_difference_of_the_explorer_rows() {
        let g = Grid::parse(
            "[design]\nlead_mm = [1.0, 1.5]\nlever_mm = [23.33, 25.0]\n\
             [objectives]\nmass_kg = \"min\"\npower_density_w_per_m3 = \"max\"\n",
            Path::new("e.toml"),
        )
        .unwrap();
        let rows = crate::run::evaluate_range(&g, 0..g.len(), 1).unwrap();
        let row = rows.iter().find(|r| r.status == Status::Ok).unwrap();
        let base = row.objectives.clone().unwrap();
        let sp = Space::of_grid(&g);
        let vals = vec![g.values_at(row.index).unwrap()];
        let d = analyse(&sp, &[row.index], &vals, std::slice::from_ref(&base), 2).unwrap();
        let d1 = analyse(&sp, &[row.index], &vals, std::slice::from_ref(&base), 1).unwrap();
        assert_eq!(d, d1, "the analysis depends on the thread count");
        let d = &d[0];
        assert_eq!(d.traces.len(), g.modes().len());
        for t in &d.traces {
            assert!(t.error.is_none());
            assert!(t.t_s.len() > 100 && t.t_s.len() <= 2 * TRACE_POINTS);
            // The command is ±amplitude (deg): its peak is the requirement's 20° within the
            // decimation (a 400-point trace of 1.5 periods samples the crest within 0.5 %).
            let peak = t.command_deg.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!((peak - 20.0).abs() < 0.1, "{peak}");
        }
        // Recompute E(mass, lead) by hand from two evaluations of the neighbours.
        let spec = g.spec_at(row.index).unwrap();
        let x = spec.get("design", "lead_mm").unwrap();
        let m = |v: f64| {
            let mut s = spec.clone();
            s.set("design", "lead_mm", v);
            size_unchecked(&s).mass_kg
        };
        let want = (m(x * 1.01) - m(x * 0.99)) / (0.02 * x) * x / base[0];
        let got = d.elasticity[0][0].value.unwrap();
        assert_eq!(d.elasticity[0][0].note, "central");
        // The same arithmetic on the same values: equal to rounding (1e-12 relative).
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1e-12),
            "{got} vs {want}"
        );
    }
}

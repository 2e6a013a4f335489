//! Designs → [`Row`]s: sizing → feasibility → constraints on sizing outputs → simulation in
//! every configured mode → metrics → constraints on metrics → objectives.
//!
//! A design is a [`Candidate`]: an index and a value per variable of the [`Schema`] — a
//! grid's design at its linear index, or any design a search proposes. [`Evaluator`] takes
//! a batch of them through one path (the lanes of `tracking_many`, design by design only for
//! a custom simulator or after a panic), whoever chose them. Outputs (objectives, constraint
//! names, columns) are those of the schema's [`Layout`]; a constraint on a headline must hold
//! in every simulated mode at every operating condition.
//!
//! # Operating conditions
//! With `[conditions]` a design is sized at every condition (the condition's settings
//! replace the design's values of its keys) and simulated in every mode at every condition:
//! the jobs of a batch are design × condition × mode, all through the lanes together. A
//! design infeasible at one condition is `infeasible` (not simulated), with every violated
//! limit prefixed by its condition (`cold: temperature_minus_pour_point_c = -13 (must be
//! >= 0)`); a failing constraint names the condition and the mode
//! (`cold_active_damped_phase_lag_deg = 52.1 (must be <= 45)`).
//!
//! # Perturbed designs
//! [`Evaluator::evaluate_perturbed`] takes a [`Perturbation`] per design (a Monte Carlo
//! sample, [`crate::robust`]): applied to the design before validation, and after a
//! condition's settings to the keys the condition sets.
//!
//! # Status
//! `ok`, `infeasible` (a sizing limit is violated; not simulated), `rejected` (a
//! `[[constraint]]` fails; a constraint on a sizing output rejects before simulating),
//! `diverged` (the simulation failed), `error` (an invalid design combination, a non-finite
//! value, a missing objective, or a panic caught while evaluating). Every status but `ok` has
//! its reasons.

use crate::error::ExploreError;
use crate::grid::Grid;
use crate::layout::Layout;
use crate::outputs::{OutputRef, SIZING_OUTPUTS};
use crate::perturb::Perturbation;
use crate::rest_start::rest_peak_pressure;
use crate::schema::{Constraint, Direction, Schema};
use meha_core::params::Mode;
use meha_core::scenario::response::{add_bandwidths, tracking_with_bandwidths};
use meha_core::scenario::{Metrics, tracking};
use meha_core::sizing::{Bound, Sizing, size_unchecked};
use std::panic::{AssertUnwindSafe, catch_unwind};

mod parallel;
mod ranges;
mod row;
mod text;
pub use parallel::PIECE_RUNS;
pub use row::{Row, Status};
pub use text::{Short, finite_text, short};

/// The closed-loop run of one design in one mode (default [`tracking`]).
pub type Simulator = fn(&meha_core::Spec, &Sizing, Mode) -> Result<Metrics, meha_core::SimError>;

/// One design to evaluate: its index (a grid's linear index; a search's evaluation number)
/// and its value per variable of the schema, in the schema's variable order (user units).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Index, carried into the row.
    pub index: u64,
    /// One value per [`Schema::variables`].
    pub values: Vec<f64>,
}

impl Candidate {
    /// The design of `grid` at `index` (values empty, hence an `error` row, when the index is
    /// outside the grid).
    pub fn of_grid(grid: &Grid, index: u64) -> Candidate {
        Candidate {
            index,
            values: grid.values_at(index).unwrap_or_default(),
        }
    }
}

/// A schema's objectives and constraints resolved once, for the hot loop.
#[derive(Debug, Clone)]
pub struct Evaluator<'s> {
    schema: &'s Schema,
    simulate: Simulator,
    /// Simulate with `tracking_many` (lanes); false once another simulator is set.
    batched: bool,
    objectives: Vec<(OutputRef, Direction)>,
    constraints: Vec<Judged>,
    /// The designs' ranges, checked per schema ([`ranges::Ranges`]).
    ranges: ranges::Ranges,
}

/// A constraint resolved for the hot loop, with what its reasons are made of per grid rather
/// than per design.
#[derive(Debug, Clone)]
struct Judged {
    output: OutputRef,
    constraint: Constraint,
    /// The single values it must hold for, with their names ([`Layout::atoms`]).
    atoms: Vec<(String, OutputRef)>,
    /// The ends of its reasons: ` (must be >= {min})`, ` (must be <= {max})`.
    bounds: [String; 2],
}

impl<'s> Evaluator<'s> {
    /// Resolve the schema's output names (validated when the file was read).
    pub fn new(schema: &'s Schema) -> Evaluator<'s> {
        let layout = schema.layout();
        let resolve = |n: &str| layout.resolve(n).unwrap_or(OutputRef::Sizing(0));
        Evaluator {
            schema,
            simulate: tracking,
            batched: true,
            objectives: schema
                .objectives()
                .iter()
                .map(|o| (resolve(&o.name), o.direction))
                .collect(),
            constraints: schema
                .constraints()
                .iter()
                .map(|c| {
                    let output = resolve(&c.output);
                    let bound = |op: &str, b: Option<f64>| {
                        b.map_or_else(String::new, |b| format!(" (must be {op} {b})"))
                    };
                    Judged {
                        output,
                        constraint: c.clone(),
                        atoms: layout.atoms(&c.output, output),
                        bounds: [bound(">=", c.min), bound("<=", c.max)],
                    }
                })
                .collect(),
            ranges: ranges::Ranges::new(schema),
        }
    }

    /// Use another closed-loop run than [`tracking`] (a test seam: a simulator that fails,
    /// panics or returns NaN exercises the `diverged` and `error` paths).
    #[must_use]
    pub fn with_simulator(mut self, simulate: Simulator) -> Evaluator<'s> {
        self.simulate = simulate;
        self.batched = false;
        self
    }

    fn layout(&self) -> &'s Layout {
        self.schema.layout()
    }

    /// Evaluate one design. Never panics: a panic inside the model is caught and recorded
    /// as status `error`.
    pub fn evaluate(&self, design: Candidate) -> Row {
        self.evaluate_batch(vec![design])
            .pop()
            .expect("one row per design")
    }

    /// Evaluate a batch of designs, rows in the order given: bitwise the rows of
    /// [`Evaluator::evaluate`] for each design, whatever else is in the batch. With the
    /// default simulator, the simulations of the whole batch (every design, condition and
    /// mode) are run together by [`meha_core::scenario::tracking_many`] (lockstep lanes of
    /// four or eight, issue 6). A grid's chunk and a search's generation go through here
    /// alike. Never panics: a panic inside the model is caught and recorded as status
    /// `error` (a panic inside the lanes re-evaluates the batch design by design, so that
    /// only the design that panics is marked). A design with the wrong number of values is
    /// an `error` row.
    pub fn evaluate_batch(&self, designs: Vec<Candidate>) -> Vec<Row> {
        self.run(designs.into_iter().map(|c| (c, None)).collect())
    }

    /// [`Evaluator::evaluate_batch`] of designs each changed by its [`Perturbation`] (a
    /// Monte Carlo sample): the row of a design with the perturbation's values written into
    /// the file, bitwise.
    pub fn evaluate_perturbed(&self, designs: Vec<(Candidate, &Perturbation)>) -> Vec<Row> {
        self.run(designs.into_iter().map(|(c, p)| (c, Some(p))).collect())
    }

    fn run(&self, designs: Vec<(Candidate, Option<&Perturbation>)>) -> Vec<Row> {
        let layout = self.layout();
        let stages: Vec<Stage> = designs
            .into_iter()
            .map(|(c, p)| guarded(c.index, &c.values, layout, || self.prepare(&c, p)))
            .collect();
        if !self.batched {
            return self.one_by_one(stages);
        }
        let jobs = simulation_jobs(&stages, layout.modes());
        let nonlinear = self.schema.base().simulation.bandwidth;
        let results = catch_unwind(AssertUnwindSafe(|| {
            // tracking_many + add_bandwidths, the linear bandwidth from the gain rule's own
            // decomposition (bitwise the same rows as one_by_one's).
            let tracked = tracking_with_bandwidths(&jobs, nonlinear);
            let rest: Vec<_> = if layout.rest() {
                jobs.iter()
                    .map(|&(spec, sizing, m)| rest_peak_pressure(spec, sizing, m))
                    .collect()
            } else {
                Vec::new()
            };
            (tracked, rest)
        }));
        drop(jobs);
        let Ok((tracked, rest)) = results else {
            // Re-run one design at a time to find the one that panics.
            return self.one_by_one(stages);
        };
        let slots = layout.slots();
        let mut tracked = tracked.into_iter();
        let mut rest = rest.into_iter();
        stages
            .into_iter()
            .map(|st| match st {
                Stage::Done(row) => row,
                Stage::Simulate { row, .. } => {
                    let mine: Vec<_> = tracked.by_ref().take(slots).collect();
                    let peaks: Vec<_> = rest
                        .by_ref()
                        .take(if layout.rest() { slots } else { 0 })
                        .collect();
                    let (index, values) = (row.index, row.values.clone());
                    guarded(index, &values, layout, || {
                        self.complete(row, |k| mine[k].clone(), |k| peaks[k].clone())
                    })
                    .into_row()
                }
            })
            .collect()
    }

    /// Finish `stages` design by design with the simulator of this evaluator (`tracking`
    /// unless another was set), each guarded against panics.
    fn one_by_one(&self, stages: Vec<Stage>) -> Vec<Row> {
        let layout = self.layout();
        let modes = layout.modes();
        let nm = modes.len();
        stages
            .into_iter()
            .map(|st| match st {
                Stage::Done(row) => row,
                Stage::Simulate { row, runs } => {
                    let (index, values) = (row.index, row.values.clone());
                    guarded(index, &values, layout, || {
                        // Every condition and mode, then the bandwidths of those that ran:
                        // what the batched path computes for this design.
                        let jobs: Vec<(&meha_core::Spec, &Sizing, Mode)> = runs
                            .iter()
                            .flat_map(|(spec, sizing)| {
                                modes.iter().map(move |&m| (spec, sizing, m))
                            })
                            .collect();
                        let mut results: Vec<_> = jobs
                            .iter()
                            .map(|&(spec, sizing, m)| (self.simulate)(spec, sizing, m))
                            .collect();
                        add_bandwidths(
                            &jobs,
                            &mut results,
                            self.schema.base().simulation.bandwidth,
                        );
                        self.complete(
                            row,
                            |k| results[k].clone(),
                            |k| {
                                let (spec, sizing) = &runs[k / nm];
                                rest_peak_pressure(spec, sizing, modes[k % nm])
                            },
                        )
                    })
                    .into_row()
                }
            })
            .collect()
    }

    /// A row of status `error` with nothing computed yet.
    fn empty_row(&self, design: &Candidate) -> Row {
        empty_row(design.index, &design.values, self.layout())
    }

    /// Everything before the simulations: the design (perturbed, at every condition),
    /// sizing, feasibility, constraints on sizing outputs.
    fn prepare(&self, design: &Candidate, perturbation: Option<&Perturbation>) -> Stage {
        let layout = self.layout();
        let mut row = self.empty_row(design);
        let n = self.schema.variables().len();
        if design.values.len() != n {
            row.reasons.push(format!(
                "the design has {} values for {n} variables",
                design.values.len()
            ));
            return Stage::Done(row);
        }
        let mut spec = self.schema.spec_with(&design.values);
        let valid = if let Some(p) = perturbation {
            p.apply(&mut spec, |_, _| true);
            spec.validate()
        } else {
            // The fixed fields' ranges were checked once (issue 16, round twelve).
            self.ranges.validate(&spec, &design.values)
        };
        if let Err(source) = valid {
            row.reasons.push(format!("invalid design: {source}"));
            return Stage::Done(row);
        }
        let specs = match crate::runs::specs(self.schema, spec, perturbation) {
            Ok(specs) => specs,
            Err(reasons) => {
                row.reasons = reasons;
                return Stage::Done(row);
            }
        };
        let runs: Vec<(meha_core::Spec, Sizing)> = specs
            .into_iter()
            .map(|s| {
                let z = size_unchecked(&s);
                (s, z)
            })
            .collect();
        let values: Vec<Vec<f64>> = runs
            .iter()
            .map(|(_, z)| SIZING_OUTPUTS.iter().map(|(_, f)| f(z)).collect())
            .collect();
        if layout.conditions().is_empty() {
            row.sizing = values.into_iter().next();
        } else {
            row.sizing = Some(crate::runs::headline(&values, SIZING_OUTPUTS.len()));
            row.sizing_at = values;
        }
        if runs.iter().any(|(_, z)| !z.feasible()) {
            row.status = Status::Infeasible;
            // A violation the same at every condition (a geometry, a rating) is one reason;
            // the others are prefixed by their condition.
            let mut texts: Vec<Vec<String>> = runs
                .iter()
                .map(|(_, z)| {
                    z.violations
                        .iter()
                        .map(|v| {
                            let op = match v.bound {
                                Bound::Max => "<=",
                                Bound::Min => ">=",
                            };
                            // `{quantity} = {value} (must be {op} {limit})`.
                            let mut t = String::with_capacity(v.quantity.len() + 40);
                            t.push_str(v.quantity);
                            t.push_str(" = ");
                            Short(v.value).push_to(&mut t);
                            t.push_str(" (must be ");
                            t.push_str(op);
                            t.push(' ');
                            Short(v.limit).push_to(&mut t);
                            t.push(')');
                            t
                        })
                        .collect()
                })
                .collect();
            // One run (no conditions): its reasons as they are, what `reasons` returns for it.
            row.reasons = if texts.len() == 1 {
                texts.pop().unwrap_or_default()
            } else {
                crate::runs::reasons(&texts, layout)
            };
            return Stage::Done(row);
        }
        let at = |c: usize| -> &[f64] {
            if layout.conditions().is_empty() {
                row.sizing.as_deref().unwrap_or(&[])
            } else {
                &row.sizing_at[c]
            }
        };
        let bad = (0..runs.len()).find_map(|c| {
            at(c)
                .iter()
                .zip(SIZING_OUTPUTS)
                .find(|(v, _)| !v.is_finite())
                .map(|(v, (n, _))| format!("{}{n} is not finite ({v})", layout.run_prefix(c)))
        });
        if let Some(bad) = bad {
            row.reasons.push(bad);
            return Stage::Done(row);
        }
        // Constraints on sizing outputs: reject before spending a simulation.
        let mut failed = Vec::new();
        self.check_constraints(&row, true, &mut failed);
        if !failed.is_empty() {
            row.status = Status::Rejected;
            row.reasons = failed;
            return Stage::Done(row);
        }
        Stage::Simulate { row, runs }
    }

    /// Everything after sizing: the simulation of slot `k` is `simulate(k)` (and its
    /// rest-start pressure `rest(k)`, when on), asked in slot order until one fails;
    /// metrics, constraints on metrics, objectives.
    fn complete(
        &self,
        mut row: Row,
        mut simulate: impl FnMut(usize) -> Result<Metrics, meha_core::SimError>,
        mut rest: impl FnMut(usize) -> Result<f64, meha_core::SimError>,
    ) -> Stage {
        let layout = self.layout();
        let modes = layout.modes();
        let nm = modes.len();
        for k in 0..layout.slots() {
            match simulate(k) {
                Ok(m) => row.metrics[k] = Some(m),
                Err(e) => {
                    row.status = Status::Diverged;
                    row.reasons.push(format!(
                        "{}{}: {e}",
                        layout.run_prefix(k / nm),
                        modes[k % nm].name()
                    ));
                    return Stage::Done(row);
                }
            }
        }
        if layout.rest() {
            for k in 0..layout.slots() {
                match rest(k) {
                    Ok(p) => row.rest_peak_pa[k] = Some(p),
                    Err(e) => {
                        row.status = Status::Diverged;
                        row.reasons.push(format!(
                            "{}{}: rest start: {e}",
                            layout.run_prefix(k / nm),
                            modes[k % nm].name()
                        ));
                        return Stage::Done(row);
                    }
                }
            }
        }
        let mut failed = Vec::new();
        for k in 0..layout.slots() {
            for i in 0..layout.metrics() {
                if let Some(v) = row.metric(k, i)
                    && !v.is_finite()
                {
                    row.reasons.push(format!(
                        "{}_{} is not finite ({v})",
                        layout.slot_name(k),
                        crate::layout::metric_name(i)
                    ));
                }
            }
        }
        if !row.reasons.is_empty() {
            return Stage::Done(row);
        }
        self.check_constraints(&row, false, &mut failed);
        if !failed.is_empty() {
            row.status = Status::Rejected;
            row.reasons = failed;
            return Stage::Done(row);
        }
        let mut objectives = Vec::with_capacity(self.objectives.len());
        for (&(r, _), o) in self.objectives.iter().zip(self.schema.objectives()) {
            match row.output(r) {
                Some(v) if v.is_finite() => objectives.push(v),
                Some(v) => {
                    row.reasons
                        .push(format!("objective {} is not finite ({v})", o.name));
                }
                None => row
                    .reasons
                    .push(format!("objective {} is not available", o.name)),
            }
        }
        if row.reasons.is_empty() {
            row.status = Status::Ok;
            row.objectives = Some(objectives);
        }
        Stage::Done(row)
    }

    /// Check the constraints on sizing outputs (`sizing_only`) or on metrics; push a reason
    /// per failure. Returns whether all passed.
    fn check_constraints(&self, row: &Row, sizing_only: bool, failed: &mut Vec<String>) -> bool {
        let before = failed.len();
        for j in &self.constraints {
            let (r, c, atoms) = (&j.output, &j.constraint, &j.atoms);
            if r.is_sizing() != sizing_only {
                continue;
            }
            // A constraint on a headline holds in every mode at every condition: check each.
            let values: Vec<Option<f64>> = atoms.iter().map(|&(_, a)| row.output(a)).collect();
            // A sizing output equal at every condition fails once, under its own name.
            let same = r.is_sizing()
                && values.windows(2).all(
                    |w| matches!((w[0], w[1]), (Some(a), Some(b)) if a.to_bits() == b.to_bits()),
                );
            for ((name, _), v) in atoms
                .iter()
                .zip(values)
                .take(if same { 1 } else { usize::MAX })
            {
                let name = if same {
                    c.output.as_str()
                } else {
                    name.as_str()
                };
                match v {
                    None => failed.push(format!("{name} is not available for a constraint")),
                    Some(v) => {
                        // `{name} = {v} (must be >= {lo})`, the bound's text made once.
                        let mut fail = |bound: &str| {
                            let mut t = String::with_capacity(name.len() + 16 + bound.len());
                            t.push_str(name);
                            t.push_str(" = ");
                            Short(v).push_to(&mut t);
                            t.push_str(bound);
                            failed.push(t);
                        };
                        if let Some(lo) = c.min
                            && v < lo
                        {
                            fail(&j.bounds[0]);
                        }
                        if let Some(hi) = c.max
                            && v > hi
                        {
                            fail(&j.bounds[1]);
                        }
                    }
                }
            }
        }
        failed.len() == before
    }
}

/// A row of status `error` with no reasons yet, no sizing and no metrics.
fn empty_row(index: u64, values: &[f64], layout: &Layout) -> Row {
    Row {
        index,
        values: values.to_vec(),
        status: Status::Error,
        reasons: Vec::new(),
        sizing: None,
        sizing_at: Vec::new(),
        metrics: vec![None; layout.slots()],
        rest_peak_pa: if layout.rest() {
            vec![None; layout.slots()]
        } else {
            Vec::new()
        },
        objectives: None,
    }
}

/// A design between sizing and simulation, or finished.
// One chunk's worth (256) lives at a time: the size difference costs nothing, boxing would
// allocate per design.
#[allow(clippy::large_enum_variant)]
enum Stage {
    /// The row is final.
    Done(Row),
    /// Feasible and within the sizing constraints: to be simulated at each run (condition).
    Simulate {
        row: Row,
        runs: Vec<(meha_core::Spec, Sizing)>,
    },
}

impl Stage {
    fn into_row(self) -> Row {
        match self {
            Stage::Done(row) | Stage::Simulate { row, .. } => row,
        }
    }
}

/// The simulations of a batch in order: every design that gets that far, each of its runs
/// (conditions), each mode (what `evaluate_batch` and `evaluate_on` hand the lanes).
fn simulation_jobs<'a>(
    stages: &'a [Stage],
    modes: &'a [Mode],
) -> Vec<(&'a meha_core::Spec, &'a Sizing, Mode)> {
    stages
        .iter()
        .filter_map(|st| match st {
            Stage::Simulate { runs, .. } => Some(runs),
            Stage::Done(_) => None,
        })
        .flatten()
        .flat_map(|(spec, sizing)| modes.iter().map(move |&m| (spec, sizing, m)))
        .collect()
}

/// Run `f` for the design at `index`, turning a panic into an `error` row and any NaN/inf
/// in the reasons into words.
fn guarded(index: u64, values: &[f64], layout: &Layout, f: impl FnOnce() -> Stage) -> Stage {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Stage::Done(mut row)) => {
            for r in &mut row.reasons {
                if r.contains("NaN") || r.contains("inf") {
                    *r = finite_text(r);
                }
            }
            Stage::Done(row)
        }
        Ok(st) => st,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_owned());
            let mut row = empty_row(index, values, layout);
            row.reasons = vec![format!("panic while evaluating: {msg}")];
            Stage::Done(row)
        }
    }
}

/// Evaluate the design at `index` of `grid` (an [`ExploreError::IndexOutOfRange`] for an
/// index past the end). For many designs use [`crate::run::evaluate_range`], which resolves
/// the grid's outputs once.
pub fn evaluate(grid: &Grid, index: u64) -> Result<Row, ExploreError> {
    let values = grid.values_at(index)?;
    Ok(Evaluator::new(grid.schema()).evaluate(Candidate { index, values }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn prototype_row_matches_sizing() {
        let g = Grid::parse("", Path::new("p.toml")).unwrap();
        let row = evaluate(&g, 0).unwrap();
        let s = meha_core::size(&meha_core::Spec::prototype()).unwrap();
        let sizing = row.sizing.as_ref().unwrap();
        assert_eq!(sizing[0].to_bits(), s.power_density_w_per_m3.to_bits());
        assert_eq!(row.metrics.len(), 2);
        assert!(
            matches!(row.status, Status::Ok | Status::Rejected),
            "{row:?}"
        );
    }

    #[test]
    fn infeasible_designs_are_not_simulated_and_have_reasons() {
        let g = Grid::parse("[design]\nshaft_mm = 6\n", Path::new("p.toml")).unwrap();
        let row = evaluate(&g, 0).unwrap();
        assert_eq!(row.status, Status::Infeasible);
        assert!(
            row.reasons.iter().any(|r| r.starts_with("shaft_mm")),
            "{row:?}"
        );
        assert!(row.metrics.iter().all(Option::is_none));
        assert!(!row.reasons.iter().any(|r| r.contains("NaN")));
        // Not simulated: every output but the sizing ones is missing (what write_row's
        // shortcut for such rows assumes), the sizing ones are there.
        assert!(!row.simulated());
        let refs = g.schema().layout().refs();
        for &r in refs {
            assert_eq!(row.output(r).is_some(), r.is_sizing(), "{r:?}");
        }
        assert!(refs.iter().any(|r| !r.is_sizing()));
        let simulated = evaluate(&Grid::parse("", Path::new("p.toml")).unwrap(), 0).unwrap();
        assert!(simulated.simulated(), "{simulated:?}");
    }

    #[test]
    fn constraints_reject_with_the_failing_mode() {
        let g = Grid::parse(
            "[[constraint]]\noutput = \"rms_error_deg\"\nmax = 0\n",
            Path::new("p.toml"),
        )
        .unwrap();
        let row = evaluate(&g, 0).unwrap();
        assert_eq!(row.status, Status::Rejected);
        assert!(
            row.reasons
                .iter()
                .any(|r| r.starts_with("active_damped_rms_error_deg")),
            "{row:?}"
        );
        let g = Grid::parse(
            "[[constraint]]\noutput = \"mass_kg\"\nmax = 0.001\n",
            Path::new("p.toml"),
        )
        .unwrap();
        let row = evaluate(&g, 0).unwrap();
        assert_eq!(row.status, Status::Rejected);
        assert!(row.metrics.iter().all(Option::is_none));
    }

    #[test]
    fn failures_panics_and_nan_become_statuses_with_reasons() {
        let g = Grid::parse("[design]\nlead_mm = [1, 2]\n", Path::new("p.toml")).unwrap();
        let diverge: Simulator = |_, _, _| {
            Err(meha_core::SimError::Diverged {
                t: 0.5,
                state: "pressure",
                value: f64::INFINITY,
            })
        };
        let panic: Simulator = |_, _, _| panic!("injected failure");
        let nan: Simulator = |s, z, m| {
            let mut x = tracking(s, z, m)?;
            x.rms_error_deg = f64::NAN;
            Ok(x)
        };
        for (sim, status, want) in [
            (
                diverge,
                Status::Diverged,
                "active-active: simulation diverged",
            ),
            (
                panic,
                Status::Error,
                "panic while evaluating: injected failure",
            ),
            (
                nan,
                Status::Error,
                "active_active_rms_error_deg is not finite",
            ),
        ] {
            let ev = Evaluator::new(g.schema()).with_simulator(sim);
            for i in 0..g.len() {
                let row = ev.evaluate(Candidate::of_grid(&g, i));
                if row.status == Status::Infeasible {
                    continue;
                }
                assert_eq!(row.status, status, "{row:?}");
                assert!(row.reasons.iter().any(|r| r.contains(want)), "{row:?}");
                assert!(
                    !row.reasons
                        .iter()
                        .any(|r| r.contains("NaN") || r.contains("inf"))
                );
                assert!(row.objectives.is_none());
                assert_eq!(row.values, g.values_at(i).unwrap());
            }
        }
    }

    #[test]
    fn worst_mode_is_the_bad_end() {
        let g = Grid::parse("", Path::new("p.toml")).unwrap();
        let row = evaluate(&g, 0).unwrap();
        let rms = OutputRef::resolve("rms_error_deg", g.modes()).unwrap();
        let aa = OutputRef::resolve("active_active_rms_error_deg", g.modes()).unwrap();
        let ad = OutputRef::resolve("active_damped_rms_error_deg", g.modes()).unwrap();
        let w = row.output(rms).unwrap();
        assert_eq!(
            w.to_bits(),
            row.output(aa)
                .unwrap()
                .max(row.output(ad).unwrap())
                .to_bits()
        );
        let amp = OutputRef::resolve("amplitude_ratio", g.modes()).unwrap();
        let a_aa = OutputRef::resolve("active_active_amplitude_ratio", g.modes()).unwrap();
        assert!(row.output(amp).unwrap() <= row.output(a_aa).unwrap());
        assert!(evaluate(&g, 1).is_err());
    }
}

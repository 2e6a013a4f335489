//! Searches run by the explorer (`[search] method = "nsga2"`): the search of
//! [`crate::search`] asks for a generation, the generation is one batch through the grid's
//! evaluate path ([`Evaluator::evaluate_batch`]: sizing, the lanes of `tracking_many`, rayon),
//! and every design's row is told back — its objectives when `ok`, else a failure with the
//! violation measure of [`violation`], so that infeasible, rejected, diverged and failed
//! designs take part in selection by Deb's constraint domination.
//!
//! * [`SearchRun`]: the in-memory loop, one [`SearchRun::step`] per generation (what
//!   `meha.optimize` drives).
//! * [`disk::run`]: the same to an output directory — `designs.csv` (every evaluated design,
//!   with its `generation`), `pareto.csv` (the front of all evaluations), `summary.json`
//!   (with the `search` object: settings, hypervolume convention, per-generation history),
//!   `pareto.svg`, `convergence.svg`; checkpoints at generation boundaries, Ctrl-C, resume.
//! * [`problem`]: the schema as a [`crate::search::Problem`] and its settings.
//! * [`history`]: the front, the counts and the hypervolume history ([`history::Tracker`]).
//! * [`csv`]: the columns with `generation`.
//!
//! **Determinism.** The search is sequential and seeded; a generation's rows are evaluated
//! in parallel but each row is bitwise what the design gives alone
//! ([`Evaluator::evaluate_batch`]), and the rows are told in the batch's order, so every
//! output is identical for any thread count.

pub mod csv;
pub mod disk;
pub mod history;
pub mod problem;
pub mod violation;

use crate::error::ExploreError;
use crate::evaluate::{Candidate, Evaluator, Row};
use crate::output::search_summary::{SearchInfo, SearchVariable};
use crate::schema::Schema;
use crate::search::{Nsga2, Outcome, Variable};
use history::{Tracker, TrackerState};
use problem::Overrides;
use serde::{Deserialize, Serialize};
use violation::Measure;

/// One generation evaluated.
#[derive(Debug, Clone)]
pub struct Generation {
    /// The generation (0 is the initial population).
    pub generation: u64,
    /// Its rows in the batch's order; `index` is the evaluation number over the run.
    pub rows: Vec<Row>,
    /// Each row's CSV line (with the generation), when the run keeps lines.
    pub lines: Option<Vec<Vec<u8>>>,
}

/// A search in progress (see the module docs).
#[derive(Debug)]
pub struct SearchRun<'s> {
    schema: &'s Schema,
    evaluator: Evaluator<'s>,
    measure: Measure<'s>,
    nsga2: Nsga2,
    tracker: Tracker,
    lines: bool,
}

/// What a checkpoint holds of a search run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SearchState {
    /// The search, between two generations.
    pub nsga2: Nsga2,
    /// The front, counts, history and plot sample.
    pub tracker: TrackerState,
}

impl<'s> SearchRun<'s> {
    /// A search of `schema`'s variables with its `[search]` settings changed by
    /// `overrides`. `lines`: format every row's CSV line (for the files).
    pub fn new(
        schema: &'s Schema,
        overrides: Overrides,
        lines: bool,
    ) -> Result<SearchRun<'s>, ExploreError> {
        let problem = problem::problem(schema)?;
        let settings = problem::settings(schema, overrides)?;
        let tracker = Tracker::new(problem.maximize().to_vec(), settings.max_evaluations());
        let nsga2 = Nsga2::new(problem, settings)
            .map_err(|e| ExploreError::Argument(format!("cannot start the search: {e}")))?;
        Ok(SearchRun {
            schema,
            evaluator: Evaluator::new(schema),
            measure: Measure::new(schema),
            nsga2,
            tracker,
            lines,
        })
    }

    /// A search restored from `state` (a checkpoint of a run of this schema); refused when
    /// the state's problem is not the schema's.
    pub fn from_state(
        schema: &'s Schema,
        state: SearchState,
        lines: bool,
    ) -> Result<SearchRun<'s>, ExploreError> {
        if state.nsga2.problem() != &problem::problem(schema)? {
            return Err(ExploreError::Refused(
                "the checkpoint is of a search over other variables or objectives".into(),
            ));
        }
        Ok(SearchRun {
            schema,
            evaluator: Evaluator::new(schema),
            measure: Measure::new(schema),
            nsga2: state.nsga2,
            tracker: Tracker::from_state(state.tracker),
            lines,
        })
    }

    /// The state between two generations, for a checkpoint.
    pub fn state(&self) -> SearchState {
        SearchState {
            nsga2: self.nsga2.clone(),
            tracker: self.tracker.state(),
        }
    }

    /// The schema searched.
    pub fn schema(&self) -> &'s Schema {
        self.schema
    }

    /// The search.
    pub fn nsga2(&self) -> &Nsga2 {
        &self.nsga2
    }

    /// The front, counts and history so far.
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// Whether the budget is spent.
    pub fn is_done(&self) -> bool {
        self.nsga2.is_done()
    }

    /// Evaluate the next generation on `pool` and tell it to the search (`None` when the
    /// budget is spent).
    ///
    /// The whole generation runs inside one `pool.install`, so the pool's threads never wait
    /// on the calling thread between its passes: the batch is asked for, evaluated through
    /// [`Evaluator::evaluate_here`] (each row's outcome and CSV line made in the evaluation's
    /// last parallel pass, not in passes of their own, nor the lines one by one on one
    /// thread), and then the search's survival and the tracker's front run side by side
    /// ([`rayon::join`]; neither reads what the other writes). Every output is what the
    /// steps give one after another: each row and line is a function of its design alone,
    /// and the rows are told and absorbed in the batch's order.
    pub fn step(&mut self, pool: &rayon::ThreadPool) -> Result<Option<Generation>, ExploreError> {
        pool.install(|| self.step_here())
    }

    /// [`SearchRun::step`] on the current rayon pool.
    fn step_here(&mut self) -> Result<Option<Generation>, ExploreError> {
        let Some(batch) = self.nsga2.ask() else {
            return Ok(None);
        };
        let generation = batch.generation();
        let first = batch.first_evaluation();
        let designs: Vec<Candidate> = batch
            .designs()
            .iter()
            .enumerate()
            .map(|(i, values)| Candidate {
                index: first + i as u64,
                values: values.clone(),
            })
            .collect();
        let (schema, measure, lines) = (self.schema, &self.measure, self.lines);
        let done: Vec<(Row, Outcome, Option<Vec<u8>>)> =
            self.evaluator.evaluate_here(designs, |row| {
                let outcome = measure.outcome(&row);
                let line = lines.then(|| {
                    let mut line = Vec::with_capacity(1200);
                    csv::write_row(schema, generation, &row, &mut line);
                    line
                });
                (row, outcome, line)
            });
        let mut rows = Vec::with_capacity(done.len());
        let mut outcomes = Vec::with_capacity(done.len());
        let mut kept = Vec::with_capacity(if lines { done.len() } else { 0 });
        for (row, outcome, line) in done {
            rows.push(row);
            outcomes.push(outcome);
            kept.extend(line);
        }
        let lines = lines.then_some(kept);
        let refused = |e| ExploreError::Refused(format!("the search refused a generation: {e}"));
        // Checked first, so that a refused generation changes neither the search nor the
        // tracker.
        self.nsga2.check(&outcomes).map_err(refused)?;
        let (nsga2, tracker) = (&mut self.nsga2, &mut self.tracker);
        let (progress, ()) = rayon::join(
            || nsga2.tell(&outcomes),
            || tracker.absorb(generation, &rows, lines.as_deref()),
        );
        let progress = progress.map_err(refused)?;
        self.tracker.survived(progress.feasible as u64);
        Ok(Some(Generation {
            generation,
            rows,
            lines,
        }))
    }

    /// The `search` object of `summary.json` so far.
    pub fn info(&self) -> SearchInfo {
        let s = self.nsga2.settings();
        let p = self.nsga2.problem();
        let (hypervolume, history) = self.tracker.history();
        SearchInfo {
            method: crate::schema::Method::Nsga2.name().to_owned(),
            population: s.population as u64,
            budget: s.budget,
            seed: s.seed,
            initial: s.initial,
            tournament: s.tournament,
            crossover_probability: s.crossover_probability,
            crossover_eta: s.crossover_eta,
            mutation_eta: s.mutation_eta,
            mutation_probability: s
                .mutation_probability
                .unwrap_or(1.0 / p.variables().len() as f64),
            variables: self
                .schema
                .variables()
                .iter()
                .zip(p.variables())
                .map(|(v, sv)| {
                    let (min, max) = v.domain.bounds();
                    SearchVariable {
                        name: format!("{}.{}", v.section, v.key),
                        kind: kind(sv).to_owned(),
                        min,
                        max,
                        levels: sv.levels(),
                    }
                })
                .collect(),
            violation: VIOLATION.to_owned(),
            generations: self.nsga2.generation(),
            evaluations: self.nsga2.evaluations(),
            hypervolume,
            history,
        }
    }
}

/// The name of a search variable's kind.
fn kind(v: &Variable) -> &'static str {
    match v {
        Variable::Continuous { .. } => "continuous",
        Variable::Integer { .. } => "integer",
        Variable::Choice { .. } => "choice",
        Variable::Lattice { .. } => "lattice",
    }
}

/// The violation measure, in words, for `summary.json` (see [`violation`]).
pub const VIOLATION: &str = "ok designs are feasible (violation 0); every other design is \
    told as failed with violation = class + s/(1 + s), s the sum over its violated bounds of \
    the excess relative to the bound (the excess itself for a bound of 0, 1 for a missing \
    value): class 0 rejected by a constraint on a metric (simulated), 1 rejected by a \
    constraint on a sizing output, 2 infeasible (sizing limits and sizing constraints); \
    diverged 3.5, error 4.5; Deb's rules: feasible beats infeasible, then the smaller \
    violation wins";

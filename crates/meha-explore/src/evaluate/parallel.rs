//! [`Evaluator::evaluate_on`]: one batch on a rayon pool, split by simulations rather than
//! by designs, so the threads finish together (what a search's generation goes through);
//! [`Evaluator::evaluate_here`] the same inside the caller's `pool.install`, each row handed
//! to a function in the last parallel pass.

use super::{Candidate, Evaluator, Row, Stage, guarded, simulation_jobs};
use crate::rest_start::rest_peak_pressure;
use meha_core::scenario::response::tracking_with_bandwidths;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Simulations per piece of a batch in [`Evaluator::evaluate_on`]: two groups of the widest
/// lanes ([`MAX_LANES`](meha_core::lanes::MAX_LANES)), so every piece but the batch's last
/// fills whole groups, and small enough (a few milliseconds of work) that rayon's work
/// stealing leaves the threads idle for at most about one piece at the end of a batch.
pub const PIECE_RUNS: usize = 2 * meha_core::lanes::MAX_LANES;

impl Evaluator<'_> {
    /// [`Evaluator::evaluate_batch`] on `pool`, split for balance rather than by designs:
    /// the designs are prepared (sized, checked against their limits and the sizing
    /// constraints) in parallel, then the simulations of the whole batch — every design,
    /// condition and mode that gets that far — are cut into pieces of whole lane groups
    /// ([`PIECE_RUNS`] runs each) run in parallel, and the rows are completed in parallel.
    /// Cutting a batch by designs gives pieces of unequal work (an infeasible design costs
    /// microseconds, a simulated one two lane runs) and a remainder of scalar runs in every
    /// piece; cutting the runs gives equal pieces and one remainder.
    /// Rows in the order given, bitwise those of [`Evaluator::evaluate_batch`] (each row is
    /// what its design gives alone, and `tracking_many` is bitwise the scalar path for any
    /// grouping of its jobs), so the thread count changes nothing.
    pub fn evaluate_on(&self, pool: &rayon::ThreadPool, designs: Vec<Candidate>) -> Vec<Row> {
        pool.install(|| self.evaluate_here(designs, |row| row))
    }

    /// [`Evaluator::evaluate_on`] on the current rayon pool (call it inside
    /// `pool.install`), each row handed to `finish` in the last parallel pass: the three
    /// passes (prepare, simulate, complete) run on the pool's threads without returning to
    /// the caller's thread in between, and what the caller does with every row (a search's
    /// outcome and CSV line) costs no pass of its own. Results in the order given;
    /// `finish` sees each row exactly as [`Evaluator::evaluate_on`] returns it.
    pub fn evaluate_here<T: Send>(
        &self,
        designs: Vec<Candidate>,
        finish: impl Fn(Row) -> T + Sync,
    ) -> Vec<T> {
        let layout = self.layout();
        let stages: Vec<Stage> = designs
            .into_par_iter()
            .map(|c| guarded(c.index, &c.values, layout, || self.prepare(&c, None)))
            .collect();
        let by_design = |stages: Vec<Stage>| -> Vec<T> {
            stages
                .into_par_iter()
                .flat_map_iter(|st| self.one_by_one(vec![st]))
                .map(&finish)
                .collect()
        };
        if !self.batched {
            return by_design(stages);
        }
        let jobs = simulation_jobs(&stages, layout.modes());
        let nonlinear = self.schema.base().simulation.bandwidth;
        let rest_on = layout.rest();
        let parts: Vec<Option<_>> = jobs
            .par_chunks(PIECE_RUNS)
            .map(|chunk| {
                catch_unwind(AssertUnwindSafe(|| {
                    let tracked = tracking_with_bandwidths(chunk, nonlinear);
                    let rest: Vec<_> = if rest_on {
                        chunk
                            .iter()
                            .map(|&(spec, sizing, m)| rest_peak_pressure(spec, sizing, m))
                            .collect()
                    } else {
                        Vec::new()
                    };
                    (tracked, rest)
                }))
                .ok()
            })
            .collect();
        drop(jobs);
        let Some(parts) = parts.into_iter().collect::<Option<Vec<_>>>() else {
            // Re-run one design at a time to find the one that panics.
            return by_design(stages);
        };
        let (tracked, rest): (Vec<_>, Vec<_>) = parts.into_iter().unzip();
        let tracked: Vec<_> = tracked.into_iter().flatten().collect();
        let rest: Vec<_> = rest.into_iter().flatten().collect();
        let slots = layout.slots();
        let mut first = 0;
        let starts: Vec<usize> = stages
            .iter()
            .map(|st| {
                let at = first;
                if let Stage::Simulate { .. } = st {
                    first += slots;
                }
                at
            })
            .collect();
        stages
            .into_par_iter()
            .zip(starts)
            .map(|(st, at)| {
                finish(match st {
                    Stage::Done(row) => row,
                    Stage::Simulate { row, .. } => {
                        let (index, values) = (row.index, row.values.clone());
                        guarded(index, &values, layout, || {
                            self.complete(
                                row,
                                |k| tracked[at + k].clone(),
                                |k| rest[at + k].clone(),
                            )
                        })
                        .into_row()
                    }
                })
            })
            .collect()
    }
}

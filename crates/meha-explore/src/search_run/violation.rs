//! What a search is told of a design: the objectives of an `ok` row, or a **violation
//! measure** for every other status, so that Deb's constraint domination can rank designs
//! that failed (they are never dropped).
//!
//! # The measure
//! Each violated bound contributes its excess relative to the bound, `(value − max)/|max|`
//! or `(min − value)/|min|` (the excess itself when the bound is 0; a value that is missing
//! or not finite contributes 1). The sum `s > 0` over a design's violated bounds is squeezed
//! into one unit, `s/(1 + s) ∈ (0, 1)`, and added to the offset of the design's **class**:
//!
//! | status | class offset | bounds summed |
//! |---|---|---|
//! | `rejected` after simulating (a constraint on a metric, e.g. the bandwidth criterion) | 0 | the constraints on metrics, in every mode |
//! | `rejected` before simulating (a constraint on a sizing output) | 1 | the constraints on sizing outputs |
//! | `infeasible` (a sizing limit) | 2 | every violated sizing limit and constraint on a sizing output |
//! | `diverged` | 3.5 (all equal) | — |
//! | `error` | 4.5 (all equal) | — |
//!
//! So a simulated design that misses a constraint beats one that could not be simulated, any
//! design that could be sized beats one that could not, and within a class the design nearer
//! its bounds wins; the squeeze keeps one class from overtaking the next however far its
//! designs are from their bounds. Deb's rules only compare violations by order, so the
//! squeeze changes no ranking within a class.

use crate::evaluate::{Row, Status};
use crate::outputs::OutputRef;
use crate::schema::{Constraint, Schema};
use crate::search::Outcome;
use meha_core::sizing::{Bound, size_unchecked};

/// Class offset of a design rejected by a constraint on a metric.
pub const REJECTED_SIMULATED: f64 = 0.0;
/// Class offset of a design rejected by a constraint on a sizing output.
pub const REJECTED_SIZED: f64 = 1.0;
/// Class offset of an infeasible design.
pub const INFEASIBLE: f64 = 2.0;
/// Violation of a diverged design.
pub const DIVERGED: f64 = 3.5;
/// Violation of a design whose evaluation failed (`error`).
pub const ERROR: f64 = 4.5;

/// The schema's constraints resolved to outputs, to measure violations.
#[derive(Debug, Clone)]
pub struct Measure<'s> {
    schema: &'s Schema,
    constraints: Vec<(OutputRef, &'s Constraint)>,
}

/// The excess of `value` over a bound, relative to it (the excess itself for a bound of 0);
/// 1 for a value that is missing or not finite.
fn excess(value: Option<f64>, bound: f64, upper: bool) -> f64 {
    let Some(v) = value.filter(|v| v.is_finite()) else {
        return 1.0;
    };
    let over = if upper { v - bound } else { bound - v };
    if over <= 0.0 {
        0.0
    } else if bound == 0.0 {
        over
    } else {
        over / bound.abs()
    }
}

/// `s/(1 + s)`: any sum of excesses into `[0, 1]` (1 for an infinite sum), order kept.
fn squeeze(s: f64) -> f64 {
    if s.is_finite() { s / (1.0 + s) } else { 1.0 }
}

impl<'s> Measure<'s> {
    /// The constraints of `schema` (names validated when the file was read).
    pub fn new(schema: &'s Schema) -> Measure<'s> {
        let constraints = schema
            .constraints()
            .iter()
            .filter_map(|c| Some((OutputRef::resolve(&c.output, schema.modes())?, c)))
            .collect();
        Measure {
            schema,
            constraints,
        }
    }

    /// Sum of the relative excesses of the constraints on sizing outputs (`sizing`) or on
    /// metrics (a worst-mode name in every mode, as the evaluation checks it).
    fn constraints(&self, row: &Row, sizing: bool) -> f64 {
        let mut s = 0.0;
        for &(r, c) in &self.constraints {
            if matches!(r, OutputRef::Sizing(_)) != sizing {
                continue;
            }
            let values: Vec<Option<f64>> = match r {
                OutputRef::Worst(i) => (0..self.schema.modes().len())
                    .map(|m| row.output(OutputRef::Mode(m, i)))
                    .collect(),
                other => vec![row.output(other)],
            };
            for v in values {
                if let Some(hi) = c.max {
                    s += excess(v, hi, true);
                }
                if let Some(lo) = c.min {
                    s += excess(v, lo, false);
                }
            }
        }
        s
    }

    /// Sum of the relative excesses of the violated sizing limits of the row's design (sized
    /// again: a few microseconds, against the milliseconds of a simulation).
    fn limits(&self, row: &Row) -> f64 {
        let spec = self.schema.spec_with(&row.values);
        size_unchecked(&spec)
            .violations
            .iter()
            .map(|v| excess(Some(v.value), v.limit, v.bound == Bound::Max))
            .sum()
    }

    /// The violation of a row (0 for `ok`; see the module docs).
    pub fn violation(&self, row: &Row) -> f64 {
        match row.status {
            Status::Ok => 0.0,
            Status::Rejected if row.metrics.iter().any(Option::is_some) => {
                REJECTED_SIMULATED + squeeze(self.constraints(row, false))
            }
            Status::Rejected => REJECTED_SIZED + squeeze(self.constraints(row, true)),
            Status::Infeasible => {
                INFEASIBLE + squeeze(self.limits(row) + self.constraints(row, true))
            }
            Status::Diverged => DIVERGED,
            Status::Error => ERROR,
        }
    }

    /// What the search is told of a row: its objectives when `ok`, else a failure with its
    /// violation (always > 0: a rejected row has at least one bound it misses).
    pub fn outcome(&self, row: &Row) -> Outcome {
        match (&row.objectives, row.status) {
            (Some(obj), Status::Ok) => Outcome::feasible(obj.clone()),
            _ => Outcome::Failed {
                // A rejected row always misses a bound; the floor only guards the rule
                // "failed means > 0" against a sum that rounds to 0.
                violation: self.violation(row).max(f64::MIN_POSITIVE),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact: each case is one subtraction and one division, compared to the same
    /// operations written out.
    #[test]
    fn excess_is_relative_to_the_bound() {
        let cases = [
            (excess(Some(4.5), 3.0, true), 0.5_f64),
            (excess(Some(2.0), 3.0, true), 0.0),
            (excess(Some(0.5), 0.707, false), (0.707 - 0.5) / 0.707),
            (excess(Some(0.25), 0.0, true), 0.25),
            (excess(None, 3.0, true), 1.0),
            (excess(Some(f64::NAN), 3.0, true), 1.0),
            (excess(Some(-6.0), -3.0, false), 1.0),
        ];
        for (i, (got, want)) in cases.into_iter().enumerate() {
            assert_eq!(got.to_bits(), want.to_bits(), "case {i}: {got} vs {want}");
        }
    }

    #[test]
    fn squeeze_keeps_order_inside_one_unit() {
        let xs = [1e-12, 0.1, 1.0, 10.0, 1e12, f64::INFINITY];
        for w in xs.windows(2) {
            assert!(squeeze(w[0]) < squeeze(w[1]), "{w:?}");
        }
        assert!(squeeze(1e-12) > 0.0);
        assert!(squeeze(f64::INFINITY) <= 1.0);
    }
}

//! Feasibility: every violated limit, with the quantity, the achieved value and the allowed one.

use serde::Serialize;

/// Which side of the limit is allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// `value` must not exceed `limit`.
    Max,
    /// `value` must be at least `limit`.
    Min,
}

/// One violated limit. `quantity` carries its unit in the name (`ballscrew_force_n`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Violation {
    /// What is limited, with unit (`max_pressure_pa`).
    pub quantity: &'static str,
    /// The design's value.
    pub value: f64,
    /// The allowed value.
    pub limit: f64,
    /// Whether the limit is an upper or lower one.
    pub bound: Bound,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let op = match self.bound {
            Bound::Max => "<=",
            Bound::Min => ">=",
        };
        write!(
            f,
            "{} = {:.6} (must be {op} {:.6})",
            self.quantity, self.value, self.limit
        )
    }
}

/// Collects violations; pushes only when the check fails (a NaN value always fails).
#[derive(Debug, Default)]
pub struct Checker {
    /// The violations found so far.
    pub violations: Vec<Violation>,
}

// `!(a <= b)` on purpose: a NaN value must fail the check.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
impl Checker {
    /// Require `value <= limit`.
    pub fn max(&mut self, quantity: &'static str, value: f64, limit: f64) {
        if !(value <= limit) {
            self.violations.push(Violation {
                quantity,
                value,
                limit,
                bound: Bound::Max,
            });
        }
    }

    /// Require `value >= limit`.
    pub fn min(&mut self, quantity: &'static str, value: f64, limit: f64) {
        if !(value >= limit) {
            self.violations.push(Violation {
                quantity,
                value,
                limit,
                bound: Bound::Min,
            });
        }
    }
}

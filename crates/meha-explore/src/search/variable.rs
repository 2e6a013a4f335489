//! The search space: variables of four kinds and the objectives' directions.
//!
//! Every variable has a *gene*, the number the operators work on, and a *value*, the number
//! a design gets:
//!
//! | kind | gene | value |
//! |---|---|---|
//! | [`Variable::Continuous`] `[min, max]` | the value | the gene |
//! | [`Variable::Integer`] `[min, max]` | the integer, as `f64` | the gene |
//! | [`Variable::Choice`] `values` | the index `0..len` | `values[index]` |
//! | [`Variable::Lattice`] `{start, stop, step}` | the index `k` | `start + k·step` |
//!
//! Discrete genes (integer, choice, lattice) are always whole numbers inside their range:
//! the operators work on them relaxed to `[low − ½, high + ½]` and round back (see
//! [`operators`](super::operators)), so every value a design gets is a member of its set.

use super::bits;
use super::error::SearchError;
use serde::{Deserialize, Serialize};

/// The most points a lattice may have (2⁵³: every index is exact in an `f64`).
pub const MAX_LEVELS: u64 = 1 << 53;

/// One variable of a search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Variable {
    /// Any real value in `[min, max]` (both included). `min = max` fixes the value.
    Continuous {
        /// Lower bound.
        #[serde(with = "bits::scalar")]
        min: f64,
        /// Upper bound.
        #[serde(with = "bits::scalar")]
        max: f64,
    },
    /// Any integer in `[min, max]` (both included), `|min|, |max| ≤ 2⁵³`.
    Integer {
        /// Lower bound.
        min: i64,
        /// Upper bound.
        max: i64,
    },
    /// One of the listed values. The operators work on the index in list order, so
    /// neighbouring indices should be neighbouring values (a sorted list): crossover and
    /// mutation then make small steps in value, as they do for the other kinds.
    Choice {
        /// The values, at least one, none twice.
        #[serde(with = "bits::vec")]
        values: Vec<f64>,
    },
    /// `start, start + step, …` up to `stop`, the rule of a grid file's `{ start, stop, step }`
    /// axis: the point count is `⌊(stop − start)/step · (1 + 10⁻¹²) + 10⁻⁹⌋ + 1` (a slack of
    /// 10⁻¹² relative so that `{0.1, 0.3, 0.1}` has 3 points) and each value is rounded to 12
    /// significant digits (`0.1 + 2·0.1` is `0.3`).
    Lattice {
        /// First value.
        #[serde(with = "bits::scalar")]
        start: f64,
        /// Last value allowed (included when on the lattice).
        #[serde(with = "bits::scalar")]
        stop: f64,
        /// Spacing, > 0.
        #[serde(with = "bits::scalar")]
        step: f64,
    },
}

impl Variable {
    /// Checks the variable's own rules; `index` is its position, for the error.
    pub fn check(&self, index: usize) -> Result<(), SearchError> {
        let finite = |value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(SearchError::NonFiniteBound {
                    variable: index,
                    value,
                })
            }
        };
        match self {
            Variable::Continuous { min, max } => {
                finite(*min)?;
                finite(*max)?;
                if min > max {
                    return Err(SearchError::EmptyRange {
                        variable: index,
                        low: *min,
                        high: *max,
                    });
                }
            }
            Variable::Integer { min, max } => {
                for &value in [min, max] {
                    if value.unsigned_abs() > MAX_LEVELS {
                        return Err(SearchError::IntegerTooLarge {
                            variable: index,
                            value,
                        });
                    }
                }
                if min > max {
                    return Err(SearchError::EmptyRange {
                        variable: index,
                        low: *min as f64,
                        high: *max as f64,
                    });
                }
            }
            Variable::Choice { values } => {
                if values.is_empty() {
                    return Err(SearchError::EmptyChoice { variable: index });
                }
                for (i, &v) in values.iter().enumerate() {
                    finite(v)?;
                    if values[..i].contains(&v) {
                        return Err(SearchError::DuplicateChoice {
                            variable: index,
                            value: v,
                        });
                    }
                }
            }
            Variable::Lattice { start, stop, step } => {
                finite(*start)?;
                finite(*stop)?;
                if !(step.is_finite() && *step > 0.0) {
                    return Err(SearchError::LatticeStep {
                        variable: index,
                        step: *step,
                    });
                }
                if stop < start {
                    return Err(SearchError::EmptyRange {
                        variable: index,
                        low: *start,
                        high: *stop,
                    });
                }
                let count = lattice_count(*start, *stop, *step);
                if count.is_nan() || count > MAX_LEVELS as f64 {
                    return Err(SearchError::LatticeTooLarge {
                        variable: index,
                        count,
                        max: MAX_LEVELS,
                    });
                }
                // Points rounded to 12 digits must stay distinct; the largest magnitudes
                // (the ends) are where a small step collapses first.
                let last = count as u64 - 1;
                let same = |k: u64| {
                    lattice_value(*start, *step, k).to_bits()
                        == lattice_value(*start, *step, k + 1).to_bits()
                };
                if last >= 1 && (same(0) || same(last - 1)) {
                    return Err(SearchError::LatticeStep {
                        variable: index,
                        step: *step,
                    });
                }
            }
        }
        Ok(())
    }

    /// How many values a discrete variable has (`None` for a continuous one).
    pub fn levels(&self) -> Option<u64> {
        match self {
            Variable::Continuous { .. } => None,
            Variable::Integer { min, max } => Some(max.abs_diff(*min) + 1),
            Variable::Choice { values } => Some(values.len() as u64),
            Variable::Lattice { start, stop, step } => {
                Some(lattice_count(*start, *stop, *step) as u64)
            }
        }
    }

    /// Whether the operators treat the gene as a whole number.
    pub fn is_discrete(&self) -> bool {
        !matches!(self, Variable::Continuous { .. })
    }

    /// The gene's range `[low, high]`: the bounds of a continuous or integer variable, the
    /// index range `[0, len − 1]` of a choice or lattice.
    pub fn gene_range(&self) -> (f64, f64) {
        match self {
            Variable::Continuous { min, max } => (*min, *max),
            Variable::Integer { min, max } => (*min as f64, *max as f64),
            Variable::Choice { .. } | Variable::Lattice { .. } => {
                (0.0, (self.levels().unwrap_or(1) - 1) as f64)
            }
        }
    }

    /// The value of a design whose gene is `gene` (a whole number in range for a discrete
    /// variable; the search never makes another).
    pub fn decode(&self, gene: f64) -> f64 {
        match self {
            Variable::Continuous { .. } | Variable::Integer { .. } => gene,
            Variable::Choice { values } => values[gene as usize],
            Variable::Lattice { start, step, .. } => lattice_value(*start, *step, gene as u64),
        }
    }

    /// Whether `value` is a value of this variable (for checks and tests).
    pub fn contains(&self, value: f64) -> bool {
        match self {
            Variable::Continuous { min, max } => (*min..=*max).contains(&value),
            Variable::Integer { min, max } => {
                value.fract() == 0.0 && (*min as f64..=*max as f64).contains(&value)
            }
            Variable::Choice { values } => values.contains(&value),
            Variable::Lattice { start, step, .. } => (0..self.levels().unwrap_or(0))
                .any(|k| lattice_value(*start, *step, k).to_bits() == value.to_bits()),
        }
    }
}

/// Points of the lattice `{start, stop, step}`, as `f64` so that an overflow is visible:
/// `⌊(stop − start)/step · (1 + 10⁻¹²) + 10⁻⁹⌋ + 1`. The one rule of the file format's
/// `{ start, stop, step }` (the schema expands its lattices with it) and of
/// [`Variable::Lattice`].
pub fn lattice_count(start: f64, stop: f64, step: f64) -> f64 {
    ((stop - start) / step * (1.0 + 1e-12) + 1e-9).floor() + 1.0
}

/// Point `k` of a lattice, `start + k·step` rounded by [`round12`] (the file format's rule).
pub fn lattice_value(start: f64, step: f64, k: u64) -> f64 {
    round12(start + k as f64 * step)
}

/// `v` rounded to 12 significant digits, `-0.0` as `0.0`: `0.1 + 2·0.1` is `0.3`, not
/// `0.30000000000000004`. Deterministic, and far below any tolerance of the model.
pub fn round12(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v + 0.0;
    }
    format!("{v:.11e}").parse().unwrap_or(v) + 0.0
}

/// What is searched: the variables and, per objective, whether it is maximised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    variables: Vec<Variable>,
    maximize: Vec<bool>,
}

impl Problem {
    /// A problem over `variables` with `maximize.len()` objectives; `maximize[j]` says whether
    /// objective `j` is maximised (otherwise minimised), as in [`pareto::front`](crate::pareto::front).
    pub fn new(variables: Vec<Variable>, maximize: Vec<bool>) -> Result<Problem, SearchError> {
        let p = Problem {
            variables,
            maximize,
        };
        p.check()?;
        Ok(p)
    }

    /// Checks every rule of [`Problem::new`] (also run on a deserialised state).
    pub(crate) fn check(&self) -> Result<(), SearchError> {
        if self.variables.is_empty() {
            return Err(SearchError::NoVariables);
        }
        if self.maximize.is_empty() {
            return Err(SearchError::NoObjectives);
        }
        for (i, v) in self.variables.iter().enumerate() {
            v.check(i)?;
        }
        Ok(())
    }

    /// The variables, in order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// Per objective, whether it is maximised.
    pub fn maximize(&self) -> &[bool] {
        &self.maximize
    }

    /// Number of objectives.
    pub fn objectives(&self) -> usize {
        self.maximize.len()
    }

    /// The values of the design with genes `genes`.
    pub fn decode(&self, genes: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(genes)
            .map(|(v, &g)| v.decode(g))
            .collect()
    }

    /// Whether every gene is valid for its variable (length, range, whole numbers).
    pub(crate) fn genes_valid(&self, genes: &[f64]) -> bool {
        genes.len() == self.variables.len()
            && self.variables.iter().zip(genes).all(|(v, &g)| {
                let (lo, hi) = v.gene_range();
                (lo..=hi).contains(&g) && (!v.is_discrete() || g.fract() == 0.0)
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_follows_the_grid_rule() {
        // {0.1, 0.3, 0.1} has 3 points, the last written 0.3 (not 0.30000000000000004).
        let v = Variable::Lattice {
            start: 0.1,
            stop: 0.3,
            step: 0.1,
        };
        assert_eq!(v.levels(), Some(3));
        assert_eq!(v.decode(2.0).to_bits(), 0.3f64.to_bits());
        assert!(v.contains(0.3));
        assert!(!v.contains(0.4));
        // stop off the lattice is not reached.
        let v = Variable::Lattice {
            start: 1.0,
            stop: 2.5,
            step: 1.0,
        };
        assert_eq!(v.levels(), Some(2));
    }

    #[test]
    fn gene_ranges() {
        let i = Variable::Integer { min: -2, max: 3 };
        assert_eq!(i.gene_range(), (-2.0, 3.0));
        assert_eq!(i.levels(), Some(6));
        let c = Variable::Choice {
            values: vec![5.0, 7.0, 9.0],
        };
        assert_eq!(c.gene_range(), (0.0, 2.0));
        assert_eq!(c.decode(1.0).to_bits(), 7.0f64.to_bits());
    }

    #[test]
    fn bad_variables_are_errors_naming_the_variable() {
        let e = Problem::new(
            vec![
                Variable::Continuous { min: 0.0, max: 1.0 },
                Variable::Continuous { min: 2.0, max: 1.0 },
            ],
            vec![false],
        )
        .unwrap_err();
        assert_eq!(
            e,
            SearchError::EmptyRange {
                variable: 1,
                low: 2.0,
                high: 1.0
            }
        );
        let cases = [
            (
                Variable::Continuous {
                    min: f64::NAN,
                    max: 1.0,
                },
                "not a finite number",
            ),
            (Variable::Choice { values: vec![] }, "at least one value"),
            (
                Variable::Choice {
                    values: vec![1.0, 2.0, 1.0],
                },
                "listed twice",
            ),
            (
                Variable::Lattice {
                    start: 0.0,
                    stop: 1.0,
                    step: 0.0,
                },
                "positive finite",
            ),
            (
                Variable::Lattice {
                    start: 0.0,
                    stop: 1.0,
                    step: 1e-300,
                },
                "more than",
            ),
            (
                Variable::Integer {
                    min: 0,
                    max: i64::MAX,
                },
                "2^53",
            ),
            (
                Variable::Lattice {
                    start: 1e6,
                    stop: 1e6 + 3e-6,
                    step: 1e-6,
                },
                "12 significant digits",
            ),
        ];
        for (v, text) in cases {
            let e = Problem::new(vec![v.clone()], vec![false]).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.contains(text) && msg.contains("variable 0"),
                "{v:?}: {msg}"
            );
        }
        assert_eq!(
            Problem::new(vec![], vec![false]).unwrap_err(),
            SearchError::NoVariables
        );
        assert_eq!(
            Problem::new(vec![Variable::Integer { min: 0, max: 1 }], vec![]).unwrap_err(),
            SearchError::NoObjectives
        );
    }
}

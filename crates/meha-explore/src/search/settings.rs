//! The settings of a search: population, budget, seed, start and the operators' parameters,
//! with Deb et al. (2002)'s values as defaults.

use super::bits;
use super::error::SearchError;
use super::sampling::Initial;
use serde::{Deserialize, Serialize};

/// How long a search runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Budget {
    /// This many batches, the initial population included (`generations × population`
    /// evaluations).
    Generations(u64),
    /// At most this many evaluations (at least the population); the last batch is cut to
    /// what is left.
    Evaluations(u64),
}

/// How a binary tournament picks the better of two members.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tournament {
    /// Deb's NSGA-II reference code (`tournament` in its `tourselect.c`; pymoo's
    /// `comp_by_dom_and_crowding`): constraint domination between the two — feasible beats
    /// infeasible, the smaller violation wins between infeasible ones, Pareto dominance
    /// between feasible ones — then the larger crowding distance, then a coin. Two feasible
    /// members that do not dominate each other compare by crowding whatever their ranks.
    Dominance,
    /// The crowded comparison of Deb et al. (2002)'s text (`≺n`): the lower rank, then the
    /// larger crowding distance, then a coin.
    Rank,
}

impl Tournament {
    /// What a checkpoint written before this setting existed used.
    fn before_setting() -> Tournament {
        Tournament::Rank
    }
}

/// The settings of a search. [`Settings::new`] gives Deb et al. (2002)'s operator values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Population size `N`, also the batch size (≥ 2).
    pub population: usize,
    /// When to stop.
    pub budget: Budget,
    /// Seed of every random stream.
    pub seed: u64,
    /// How the first population is drawn (default: Latin hypercube).
    pub initial: Initial,
    /// How the binary tournaments of the selection compare (default:
    /// [`Tournament::Dominance`], Deb's reference code; a checkpoint without the field is
    /// of a search that used [`Tournament::Rank`]).
    #[serde(default = "Tournament::before_setting")]
    pub tournament: Tournament,
    /// Probability that a pair of parents is crossed (else copied), in `[0, 1]`
    /// (default 0.9, Deb et al. 2002).
    #[serde(with = "bits::scalar")]
    pub crossover_probability: f64,
    /// SBX distribution index `η_c ≥ 0`: larger keeps children nearer their parents
    /// (default 20, Deb et al. 2002; pymoo uses 15).
    #[serde(with = "bits::scalar")]
    pub crossover_eta: f64,
    /// Polynomial-mutation distribution index `η_m ≥ 0` (default 20, Deb et al. 2002 and
    /// pymoo).
    #[serde(with = "bits::scalar")]
    pub mutation_eta: f64,
    /// Per-gene mutation probability in `[0, 1]`; `None` is `1 / variables` (default, Deb
    /// et al. 2002 and pymoo).
    #[serde(with = "bits::option")]
    pub mutation_probability: Option<f64>,
}

impl Settings {
    /// `population`, `budget` and `seed` with the default operators, a Latin hypercube
    /// start and Deb's reference-code tournament.
    pub fn new(population: usize, budget: Budget, seed: u64) -> Settings {
        Settings {
            population,
            budget,
            seed,
            initial: Initial::LatinHypercube,
            tournament: Tournament::Dominance,
            crossover_probability: 0.9,
            crossover_eta: 20.0,
            mutation_eta: 20.0,
            mutation_probability: None,
        }
    }

    /// Evaluations the budget allows at most.
    pub fn max_evaluations(&self) -> u64 {
        match self.budget {
            Budget::Generations(g) => g.saturating_mul(self.population as u64),
            Budget::Evaluations(e) => e,
        }
    }

    pub(crate) fn check(&self) -> Result<(), SearchError> {
        if self.population < 2 {
            return Err(SearchError::Population {
                population: self.population,
            });
        }
        if self.max_evaluations() < self.population as u64 {
            return Err(SearchError::Budget {
                budget: self.max_evaluations(),
                population: self.population,
            });
        }
        let probability = |name, value: f64| {
            if (0.0..=1.0).contains(&value) {
                Ok(())
            } else {
                Err(SearchError::Setting {
                    name,
                    value,
                    allowed: "[0, 1]",
                })
            }
        };
        let eta = |name, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(SearchError::Setting {
                    name,
                    value,
                    allowed: "[0, ∞) (finite)",
                })
            }
        };
        probability("crossover_probability", self.crossover_probability)?;
        if let Some(p) = self.mutation_probability {
            probability("mutation_probability", p)?;
        }
        eta("crossover_eta", self.crossover_eta)?;
        eta("mutation_eta", self.mutation_eta)
    }
}

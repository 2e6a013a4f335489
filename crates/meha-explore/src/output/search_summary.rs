//! The `search` object of a search run's `summary.json`: the settings, the variables as
//! searched, the hypervolume convention and the history, generation by generation.
//!
//! In a search's summary the rest of the file reads as for a grid, with `grid.designs` the
//! budget of evaluations, `grid.axes` the variables with their number of values (0 for a
//! continuous one), `range` `[0, budget)` and `counts` the designs evaluated so far.

use serde::{Deserialize, Serialize};

/// One variable as searched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchVariable {
    /// `section.key`.
    pub name: String,
    /// `continuous`, `integer`, `choice` or `lattice`.
    pub kind: String,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Number of values (`null` for a continuous variable).
    pub levels: Option<u64>,
}

/// How the hypervolume is measured (see `search::Hypervolume`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HypervolumeInfo {
    /// In words: where the ideal and nadir come from, how objectives are normalised and what
    /// the reference point is.
    pub normalisation: String,
    /// The best value of each objective, in its units (`null` when the front is empty).
    pub ideal: Option<Vec<f64>>,
    /// The worst value of each objective on the front, in its units.
    pub nadir: Option<Vec<f64>>,
    /// The reference point in normalised units (ideal ↦ 0, nadir ↦ 1).
    pub reference: Vec<f64>,
    /// The reference point in the objectives' units.
    pub reference_in_units: Option<Vec<f64>>,
    /// Hypervolume of the front of all evaluations (normalised, a fraction of
    /// `[0, reference]`'s box; `null` when it is undefined: an empty front, or one whose
    /// ideal equals its nadir in an objective).
    pub value: Option<f64>,
}

/// One generation of the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationInfo {
    /// Generation (0 is the initial population).
    pub generation: u64,
    /// Evaluations so far (this generation included).
    pub evaluations: u64,
    /// Designs of this generation with status `ok`.
    pub ok: u64,
    /// Designs on the front of all evaluations so far (`pareto.csv` had the run stopped here).
    pub front_size: u64,
    /// Feasible members of the population after survival.
    pub feasible_in_population: u64,
    /// Hypervolume of the front of all evaluations so far, in the convention of
    /// [`SearchInfo::hypervolume`] (`null` where it is undefined).
    pub hypervolume: Option<f64>,
}

fn rank_tournament() -> crate::search::Tournament {
    crate::search::Tournament::Rank
}

/// The `search` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchInfo {
    /// `nsga2`.
    pub method: String,
    /// Designs per generation.
    pub population: u64,
    /// The budget: `{"generations": G}` or `{"evaluations": E}`.
    pub budget: crate::search::Budget,
    /// The seed of the random streams.
    pub seed: u64,
    /// The first population: `latin_hypercube` or `random`.
    pub initial: crate::search::Initial,
    /// How a binary tournament compares: `dominance` (Deb's reference code, the default) or
    /// `rank` (the crowded comparison; what a summary without the field used).
    #[serde(default = "rank_tournament")]
    pub tournament: crate::search::Tournament,
    /// Crossover probability per pair (SBX).
    pub crossover_probability: f64,
    /// SBX distribution index.
    pub crossover_eta: f64,
    /// Polynomial-mutation distribution index.
    pub mutation_eta: f64,
    /// Per-gene mutation probability (`1 / variables` unless set).
    pub mutation_probability: f64,
    /// The variables, in canonical order.
    pub variables: Vec<SearchVariable>,
    /// How failed designs are ranked: the violation measure, in words.
    pub violation: String,
    /// Generations completed.
    pub generations: u64,
    /// Evaluations completed.
    pub evaluations: u64,
    /// The hypervolume convention and the final value.
    pub hypervolume: HypervolumeInfo,
    /// Per generation, in order.
    pub history: Vec<GenerationInfo>,
}

//! `[search]`: how the designs of a file are chosen. `method = "grid"` (the default)
//! enumerates every combination of the variables' values; `method = "nsga2"` searches them
//! (Deb et al. 2002) with `population`, a budget of `generations` or `evaluations`, a
//! `seed`, and optionally the operators' parameters (`crossover_probability`,
//! `crossover_eta`, `mutation_probability`, `mutation_eta`; Deb et al. 2002's values when
//! not given) and the tournament (`tournament = "dominance"`, Deb's reference code, the
//! default; `"rank"`, the crowded comparison every search used before 20 Dec 2026).

use super::source::{Source, hint};
use crate::error::ConfigError;
pub use crate::search::{Budget, Tournament};
use toml::de::DeTable;

/// Default population of a search.
pub const DEFAULT_POPULATION: u64 = 100;
/// Default budget of a search, in generations.
pub const DEFAULT_GENERATIONS: u64 = 100;
/// Smallest population (binary tournaments and crossover pairs need a few members).
pub const MIN_POPULATION: u64 = 4;
/// Largest population.
pub const MAX_POPULATION: u64 = 1_000_000;
/// Largest number of generations.
pub const MAX_GENERATIONS: u64 = 1_000_000;
/// Largest number of evaluations.
pub const MAX_EVALUATIONS: u64 = 1_000_000_000;

/// How the designs of a file are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Every combination of the variables' values (each variable a list or a lattice).
    Grid,
    /// NSGA-II over continuous, integer and discrete variables.
    Nsga2,
}

impl Method {
    /// Every method.
    pub const ALL: [Method; 2] = [Method::Grid, Method::Nsga2];

    /// The name in the file.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Grid => "grid",
            Method::Nsga2 => "nsga2",
        }
    }
}

/// Largest distribution index of SBX and polynomial mutation (–): at 10⁶ a child lies
/// within ≈ 10⁻⁶ of its parent's spread, far past any use (pymoo's default is 15–20).
pub const MAX_ETA: f64 = 1e6;

/// The operators' parameters a file may set (`None`: the search's default,
/// [`crate::search::Settings::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Operators {
    /// Probability that a pair of parents is crossed, in `[0, 1]`.
    pub crossover_probability: Option<f64>,
    /// SBX distribution index `η_c`, in `[0, MAX_ETA]`.
    pub crossover_eta: Option<f64>,
    /// Per-gene mutation probability, in `[0, 1]` (default `1 / variables`).
    pub mutation_probability: Option<f64>,
    /// Polynomial-mutation distribution index `η_m`, in `[0, MAX_ETA]`.
    pub mutation_eta: Option<f64>,
    /// How a binary tournament compares (`"dominance"` or `"rank"`).
    pub tournament: Option<Tournament>,
}

/// The `[search]` section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// The method.
    pub method: Method,
    /// Designs per generation (a search only).
    pub population: u64,
    /// When to stop (a search only): [`crate::search::Budget`], the search's own type
    /// (`generations` counts the initial population; `evaluations` is at least the
    /// population).
    pub budget: Budget,
    /// Seed of the search's random numbers: one seed, one result, for any thread count.
    pub seed: u64,
    /// The operators' parameters given in the file.
    pub operators: Operators,
    /// Line of `method` (0 when not given).
    pub line: usize,
}

impl Default for Search {
    fn default() -> Self {
        Search {
            method: Method::Grid,
            population: DEFAULT_POPULATION,
            budget: Budget::Generations(DEFAULT_GENERATIONS),
            seed: 0,
            operators: Operators::default(),
            line: 0,
        }
    }
}

/// `[search]`.
pub(crate) fn search(src: &Source<'_>, table: &DeTable<'_>) -> Result<Search, ConfigError> {
    const KEYS: [&str; 10] = [
        "method",
        "population",
        "generations",
        "evaluations",
        "seed",
        "crossover_probability",
        "crossover_eta",
        "mutation_probability",
        "mutation_eta",
        "tournament",
    ];
    let t = src.table("[search]", table, &KEYS)?;
    let mut s = Search::default();
    if let Some(name) = t.string("method")? {
        let names = Method::ALL.map(Method::name);
        s.method = Method::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| {
                t.err(
                    "method",
                    format!(
                        "unknown method{} (methods: {})",
                        hint(&name, names),
                        names.map(|n| format!("\"{n}\"")).join(", ")
                    ),
                )
            })?;
        s.line = t.get("method").map_or(0, |(k, _)| src.line(k.span().start));
    }
    if s.method == Method::Grid {
        // A grid enumerates: the settings of a search would be silently ignored.
        if let Some(key) = KEYS[1..].iter().find(|k| t.get(k).is_some()) {
            return Err(t.err(
                key,
                "applies to a search only: set [search] method = \"nsga2\" (the default \
                 method, \"grid\", evaluates every combination)",
            ));
        }
        return Ok(s);
    }
    let big = |x: u64| x as i64;
    if let Some(p) = t.whole("population", big(MIN_POPULATION), big(MAX_POPULATION))? {
        s.population = p as u64;
    }
    let generations = t.whole("generations", 1, big(MAX_GENERATIONS))?;
    let evaluations = t.whole("evaluations", 1, big(MAX_EVALUATIONS))?;
    s.budget = match (generations, evaluations) {
        (Some(_), Some(_)) => {
            return Err(t.err(
                "evaluations",
                "give `generations` or `evaluations` (the budget), not both",
            ));
        }
        (Some(g), None) => Budget::Generations(g as u64),
        (None, Some(e)) if (e as u64) < s.population => {
            return Err(t.err(
                "evaluations",
                format!(
                    "below one generation: at least the population ({}) is evaluated",
                    s.population
                ),
            ));
        }
        (None, Some(e)) => Budget::Evaluations(e as u64),
        (None, None) => Budget::Generations(DEFAULT_GENERATIONS),
    };
    if let Some(seed) = t.whole("seed", 0, i64::MAX)? {
        s.seed = seed as u64;
    }
    let within = |key: &str, hi: f64, range: &str| -> Result<Option<f64>, ConfigError> {
        match t.finite(key, &format!("a number in {range}"))? {
            Some(x) if (0.0..=hi).contains(&x) => Ok(Some(x)),
            Some(_) => Err(t.err(key, format!("outside the allowed range {range}"))),
            None => Ok(None),
        }
    };
    let tournament = match t.string("tournament")?.as_deref() {
        None => None,
        Some("dominance") => Some(Tournament::Dominance),
        Some("rank") => Some(Tournament::Rank),
        Some(other) => {
            return Err(t.err(
                "tournament",
                format!(
                    "unknown tournament{} (tournaments: \"dominance\", \"rank\")",
                    hint(other, ["dominance", "rank"])
                ),
            ));
        }
    };
    let eta_range = format!("[0, {MAX_ETA:e}]");
    s.operators = Operators {
        crossover_probability: within("crossover_probability", 1.0, "[0, 1]")?,
        crossover_eta: within("crossover_eta", MAX_ETA, &eta_range)?,
        mutation_probability: within("mutation_probability", 1.0, "[0, 1]")?,
        mutation_eta: within("mutation_eta", MAX_ETA, &eta_range)?,
        tournament,
    };
    Ok(s)
}

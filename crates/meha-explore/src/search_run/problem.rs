//! A schema as a search problem: each variable of the file as a [`search::Variable`], the
//! objectives' directions, and the `[search]` settings (which a caller may override).
//!
//! | file | search variable |
//! |---|---|
//! | `{ min, max }` | [`Variable::Continuous`] |
//! | `{ min, max, integer = true }` | [`Variable::Integer`] |
//! | `{ start, stop, step }` | [`Variable::Lattice`] (the same rule, [`crate::search::variable::lattice_value`]) |
//! | a list, `{ start, stop, n }` | [`Variable::Choice`] of the values sorted ascending |
//!
//! A choice is searched in index order, so its values are sorted: a small step in index is
//! then a small step in value, whatever order the file lists them in. The design's values
//! (and its CSV cells) are the values themselves, so the order changes nothing else.

use crate::error::ExploreError;
use crate::schema::{Direction, Domain, Schema};
use crate::search::{self, Budget, Problem, Settings, Variable};

/// Changes to a file's `[search]` settings (from Python keyword arguments); `None` keeps the
/// file's value.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Overrides {
    /// Designs per generation.
    pub population: Option<u64>,
    /// The budget.
    pub budget: Option<Budget>,
    /// The seed.
    pub seed: Option<u64>,
}

/// The search variable of a schema variable (see the module docs).
pub fn variable(domain: &Domain) -> Variable {
    match domain {
        Domain::Continuous { min, max } => Variable::Continuous {
            min: *min,
            max: *max,
        },
        Domain::Integer { min, max } => Variable::Integer {
            min: *min as i64,
            max: *max as i64,
        },
        Domain::Lattice { start, stop, step } => Variable::Lattice {
            start: *start,
            stop: *stop,
            step: *step,
        },
        Domain::Values(values) => {
            let mut values = values.clone();
            values.sort_by(f64::total_cmp);
            Variable::Choice { values }
        }
    }
}

/// The problem of a schema: its variables in canonical order, its objectives' directions.
pub fn problem(schema: &Schema) -> Result<Problem, ExploreError> {
    let mut variables = Vec::with_capacity(schema.variables().len());
    for (i, v) in schema.variables().iter().enumerate() {
        let sv = variable(&v.domain);
        // The file format checks every rule first; should the search's own checks ever
        // refuse a variable, the message still names its file, line and key.
        sv.check(i).map_err(|e| {
            ExploreError::Config(crate::ConfigError::Invalid {
                path: schema.path().to_owned(),
                line: v.line,
                key: format!("[{}] {}", v.section, v.key),
                value: None,
                message: format!("cannot be searched: {e}"),
            })
        })?;
        variables.push(sv);
    }
    let maximize = schema
        .objectives()
        .iter()
        .map(|o| o.direction == Direction::Max)
        .collect();
    Problem::new(variables, maximize).map_err(|e| refused(schema, &e))
}

/// The settings of a schema's `[search]` with `overrides` applied (the file's method may be
/// `grid`: its defaults then apply), checked as the file format checks them.
pub fn settings(schema: &Schema, overrides: Overrides) -> Result<Settings, ExploreError> {
    use crate::schema::{MAX_EVALUATIONS, MAX_GENERATIONS, MAX_POPULATION, MIN_POPULATION};
    let s = schema.search();
    let population = overrides.population.unwrap_or(s.population);
    let budget = overrides.budget.unwrap_or(s.budget);
    let bad = |what: String| ExploreError::Argument(what);
    if !(MIN_POPULATION..=MAX_POPULATION).contains(&population) {
        return Err(bad(format!(
            "population = {population}: outside [{MIN_POPULATION}, {MAX_POPULATION}]"
        )));
    }
    match budget {
        Budget::Generations(g) if !(1..=MAX_GENERATIONS).contains(&g) => {
            return Err(bad(format!(
                "generations = {g}: outside [1, {MAX_GENERATIONS}]"
            )));
        }
        Budget::Evaluations(e) if !(population..=MAX_EVALUATIONS).contains(&e) => {
            return Err(bad(format!(
                "evaluations = {e}: outside [population = {population}, {MAX_EVALUATIONS}]"
            )));
        }
        _ => {}
    }
    let seed = overrides.seed.unwrap_or(s.seed);
    if i64::try_from(seed).is_err() {
        return Err(bad(format!("seed = {seed}: outside [0, 2^63 - 1]")));
    }
    let mut settings = Settings::new(population as usize, budget, seed);
    let o = s.operators;
    settings.crossover_probability = o
        .crossover_probability
        .unwrap_or(settings.crossover_probability);
    settings.crossover_eta = o.crossover_eta.unwrap_or(settings.crossover_eta);
    settings.mutation_probability = o.mutation_probability.or(settings.mutation_probability);
    settings.mutation_eta = o.mutation_eta.unwrap_or(settings.mutation_eta);
    settings.tournament = o.tournament.unwrap_or(settings.tournament);
    Ok(settings)
}

/// A search error on a schema the file format has already checked (a bug if it happens):
/// refused with the file's name.
fn refused(schema: &Schema, e: &search::SearchError) -> ExploreError {
    ExploreError::Refused(format!(
        "{}: cannot search these variables: {e}",
        schema.path().display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn every_variable_kind_maps_onto_its_search_kind() {
        let s = Schema::parse(
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = [2.0, 0.5, 1]\n\
             gear_ratio = { start = 1, stop = 2, step = 0.25 }\n\
             lever_mm = { start = 20, stop = 30, n = 3 }\n\
             motor_gear_teeth = { min = 10, max = 14, integer = true }\n\
             shaft_mm = { min = 2.5, max = 3.5 }\n",
            Path::new("p.toml"),
        )
        .unwrap();
        let p = problem(&s).unwrap();
        let keys: Vec<&str> = s.variables().iter().map(|v| v.key).collect();
        let kinds: Vec<(&str, &Variable)> = keys.into_iter().zip(p.variables()).collect();
        assert_eq!(
            kinds,
            [
                (
                    "lead_mm",
                    &Variable::Choice {
                        values: vec![0.5, 1.0, 2.0]
                    }
                ),
                (
                    "gear_ratio",
                    &Variable::Lattice {
                        start: 1.0,
                        stop: 2.0,
                        step: 0.25
                    }
                ),
                ("motor_gear_teeth", &Variable::Integer { min: 10, max: 14 }),
                ("shaft_mm", &Variable::Continuous { min: 2.5, max: 3.5 }),
                (
                    "lever_mm",
                    &Variable::Choice {
                        values: vec![20.0, 25.0, 30.0]
                    }
                ),
            ]
        );
        // The lattice is the grid's: the same values, bit for bit.
        let grid_values = s.variables()[1].domain.values().unwrap();
        let search_values: Vec<f64> = (0..p.variables()[1].levels().unwrap())
            .map(|k| p.variables()[1].decode(k as f64))
            .collect();
        assert_eq!(grid_values, search_values);
        assert_eq!(p.maximize(), [true, false]);
    }

    #[test]
    fn overrides_are_checked_like_the_file() {
        let s = Schema::parse(
            "[search]\nmethod = \"nsga2\"\npopulation = 10\nseed = 3\n[design]\nlead_mm = [1, 2]\n",
            Path::new("p.toml"),
        )
        .unwrap();
        let st = settings(&s, Overrides::default()).unwrap();
        assert_eq!((st.population, st.seed), (10, 3));
        let st = settings(
            &s,
            Overrides {
                seed: Some(7),
                budget: Some(Budget::Evaluations(25)),
                ..Overrides::default()
            },
        )
        .unwrap();
        assert_eq!((st.seed, st.budget), (7, Budget::Evaluations(25)));
        for (o, want) in [
            (
                Overrides {
                    population: Some(2),
                    ..Overrides::default()
                },
                "population = 2: outside [4, 1000000]",
            ),
            (
                Overrides {
                    budget: Some(Budget::Evaluations(5)),
                    ..Overrides::default()
                },
                "evaluations = 5: outside [population = 10",
            ),
            (
                Overrides {
                    budget: Some(Budget::Generations(0)),
                    ..Overrides::default()
                },
                "generations = 0",
            ),
            (
                Overrides {
                    seed: Some(u64::MAX),
                    ..Overrides::default()
                },
                "seed = 18446744073709551615",
            ),
        ] {
            let e = settings(&s, o).unwrap_err().to_string();
            assert!(e.contains(want), "{e}");
        }
    }

    #[test]
    fn the_files_operator_settings_reach_the_search_and_the_rest_keep_their_defaults() {
        let file = |extra: &str| {
            Schema::parse(
                &format!("[search]\nmethod = \"nsga2\"\n{extra}[design]\nlead_mm = [1, 2]\n"),
                Path::new("p.toml"),
            )
            .unwrap()
        };
        let default = settings(&file(""), Overrides::default()).unwrap();
        let d = Settings::new(default.population, default.budget, default.seed);
        assert_eq!(default, d);
        let st = settings(
            &file("crossover_eta = 15\nmutation_probability = 0.5\n"),
            Overrides::default(),
        )
        .unwrap();
        let want = Settings {
            crossover_eta: 15.0,
            mutation_probability: Some(0.5),
            ..d.clone()
        };
        assert_eq!(st, want);
        let st = settings(
            &file("crossover_probability = 0.5\nmutation_eta = 5\n"),
            Overrides::default(),
        )
        .unwrap();
        let want = Settings {
            crossover_probability: 0.5,
            mutation_eta: 5.0,
            ..d.clone()
        };
        assert_eq!(st, want);
        let st = settings(&file("tournament = \"rank\"\n"), Overrides::default()).unwrap();
        assert_eq!(
            st,
            Settings {
                tournament: crate::search::Tournament::Rank,
                ..d
            }
        );
    }
}

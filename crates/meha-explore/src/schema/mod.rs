//! The file format, read once into plain data: a [`Schema`] holds the base design (every
//! fixed value set), the [variables](Variable) and how designs are judged ([`Objective`],
//! [`Constraint`]), chosen ([`Search`]) and written ([`OutputConfig`]). The grid
//! ([`crate::grid`]), a search and the evaluation ([`crate::evaluate`](mod@crate::evaluate)) all read a
//! `Schema`; nothing is evaluated before the whole file is valid.
//!
//! ```toml
//! [design]
//! lead_mm = [0.5, 1, 1.5, 2]                       # a list (discrete choices)
//! gear_ratio = { start = 1, stop = 4, step = 0.5 }  # a lattice: start, start+step, … ≤ stop
//! lever_mm = { start = 20, stop = 30, n = 11 }      # a lattice of n values, both ends included
//! shaft_mm = { min = 2, max = 4 }                   # continuous (a search only)
//! motor_gear_teeth = { min = 10, max = 20, integer = true }  # every whole number in [10, 20]
//! ```
//!
//! Sections, in canonical order ([`SECTIONS`]): `[grid]`, the numeric sections `[design]`,
//! `[motor]`, `[fluid]`, `[load]`, `[aero]`, `[requirement]`, `[limits]` (every key a number
//! or a variable), `[controller]`, `[simulation]`, `[objectives]`, `[[constraint]]`,
//! `[search]`, `[output]`. A new section is one entry in [`SECTIONS`], one reader and one
//! field here.
//!
//! Variables are ordered canonically — by section (the order above) and then by the field
//! order of the parameter struct — not by their order in the file, so reordering lines does
//! not renumber designs or reorder columns. Every message names the file, the line, the key,
//! the value as written and what is allowed.

mod judging;
mod search;
mod settings;
mod source;
mod variables;

pub use judging::{
    Constraint, Direction, Objective, bandwidth_criterion, cavitation_criterion, default_objectives,
};
pub use search::{
    Budget, DEFAULT_GENERATIONS, DEFAULT_POPULATION, MAX_EVALUATIONS, MAX_GENERATIONS,
    MAX_POPULATION, MIN_POPULATION, Method, Search,
};
pub use settings::{GridSection, OutputConfig};
pub use source::suggest;
pub use variables::{Domain, MAX_AXIS_VALUES, Variable};

use crate::error::ConfigError;
use meha_core::Spec;
use meha_core::params::{Aero, Mode};
use sha2::{Digest, Sha256};
use source::{Source, entries};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::de::DeValue;
use variables::{KeyReader, KeyValue};

/// Sections a file may have, in canonical order.
pub const SECTIONS: [&str; 14] = [
    "grid",
    "design",
    "motor",
    "fluid",
    "load",
    "aero",
    "requirement",
    "limits",
    "controller",
    "simulation",
    "objectives",
    "constraint",
    "search",
    "output",
];

/// A parsed, validated file: everything the grid, a search and the evaluation need.
#[derive(Debug, Clone)]
pub struct Schema {
    name: String,
    description: String,
    path: PathBuf,
    sha256: String,
    base: Spec,
    variables: Vec<Variable>,
    objectives: Vec<Objective>,
    constraints: Vec<Constraint>,
    search: Search,
    output: OutputConfig,
}

impl Schema {
    /// Read and validate a file.
    pub fn from_path(path: &Path) -> Result<Schema, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_owned(),
            source,
        })?;
        Schema::parse(&text, path)
    }

    /// Parse the text of a file read from `path` (used in messages and for the default
    /// name, its file stem).
    pub fn parse(text: &str, path: &Path) -> Result<Schema, ConfigError> {
        Reader {
            src: Source::new(path, text),
        }
        .schema()
    }

    /// The name (`[grid] name`, default the file stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `[grid] description` (may be empty).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The file it was read from (or the name given to the parser).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// SHA-256 of the file's text, lowercase hex.
    pub fn sha256(&self) -> &str {
        &self.sha256
    }

    /// The design every variable's value is applied to (all fixed values set).
    pub fn base(&self) -> &Spec {
        &self.base
    }

    /// The variables, in canonical order (the order of the CSV columns and of a grid's
    /// index: the last varies fastest).
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The simulated modes (`[simulation] modes`).
    pub fn modes(&self) -> &[Mode] {
        &self.base.simulation.modes
    }

    /// The objectives, in file order (default [`default_objectives`]).
    pub fn objectives(&self) -> &[Objective] {
        &self.objectives
    }

    /// Every constraint: unless `[grid] bandwidth_criterion = false`, the
    /// [`bandwidth_criterion`] first, then unless `[grid] cavitation_criterion = false` the
    /// [`cavitation_criterion`], then the `[[constraint]]`s of the file.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// The `[search]` section.
    pub fn search(&self) -> &Search {
        &self.search
    }

    /// The `[output]` section.
    pub fn output(&self) -> &OutputConfig {
        &self.output
    }

    /// The design with value `values[i]` for variable `i` (user units), without the
    /// validation of [`Spec::validate`].
    pub fn spec_with(&self, values: &[f64]) -> Spec {
        let mut spec = self.base.clone();
        for (v, &x) in self.variables.iter().zip(values) {
            spec.set(v.section, v.key, x);
        }
        spec
    }
}

struct Reader<'a> {
    src: Source<'a>,
}

impl Reader<'_> {
    fn schema(&self) -> Result<Schema, ConfigError> {
        let src = &self.src;
        let doc = src.parse()?;
        let doc = doc.get_ref();
        let mut base = Spec::prototype();
        let mut variables: Vec<(usize, usize, Variable)> = Vec::new();
        let mut grid = None;
        let mut objectives = None;
        let mut constraints = Vec::new();
        let mut search = Search::default();
        let mut output = OutputConfig::default();
        let numeric = Spec::numeric_sections();
        // [simulation] first: output names depend on the modes.
        let mut ordered = entries(doc);
        ordered.sort_by_key(|(k, _)| usize::from(k.get_ref().as_ref() != "simulation"));
        for (k, v) in ordered {
            let section = k.get_ref().as_ref();
            let at = k.span().start;
            if section == "constraint" {
                let DeValue::Array(items) = v.get_ref() else {
                    return Err(src.err(
                        at,
                        "constraint",
                        None,
                        "constraints are written as [[constraint]] tables",
                    ));
                };
                for item in items {
                    constraints.push(judging::constraint(src, item, &base.simulation.modes)?);
                }
                continue;
            }
            let DeValue::Table(table) = v.get_ref() else {
                let hint = if section == "constraints" {
                    "; constraints are written as [[constraint]] tables".to_owned()
                } else if SECTIONS.contains(&section) {
                    format!("; [{section}] is a table")
                } else {
                    suggest(section, SECTIONS)
                        .map_or_else(String::new, |s| format!("; did you mean [{s}]?"))
                };
                return Err(src.err(
                    at,
                    section,
                    Some(src.shown(v.span())),
                    format!(
                        "a top-level key is not allowed here{hint} (sections: {})",
                        SECTIONS.join(", ")
                    ),
                ));
            };
            if let Some(order) = numeric.iter().position(|(s, _)| *s == section) {
                let (sec, fields) = numeric[order];
                if sec == "aero" {
                    base.aero.get_or_insert_with(Aero::prototype);
                }
                for (key, value) in entries(table) {
                    let name = key.get_ref().as_ref();
                    let Some(fi) = fields.iter().position(|f| f.key == name) else {
                        return Err(src.unknown_key(
                            key.span().start,
                            &format!("[{sec}]"),
                            name,
                            fields.iter().map(|f| f.key),
                        ));
                    };
                    let reader = KeyReader {
                        src,
                        section: sec,
                        spec: &fields[fi],
                        at: key.span().start,
                    };
                    match reader.read(value)? {
                        KeyValue::Fixed(x) => {
                            base.set(sec, fields[fi].key, x);
                        }
                        KeyValue::Variable(domain) => variables.push((
                            order,
                            fi,
                            Variable {
                                section: sec,
                                key: fields[fi].key,
                                domain,
                                line: src.line(key.span().start),
                            },
                        )),
                    }
                }
                continue;
            }
            match section {
                "grid" => grid = Some(settings::grid(src, table)?),
                "controller" => base.controller = settings::controller(src, table)?,
                "simulation" => base.simulation = settings::simulation(src, table)?,
                "objectives" => {
                    objectives = Some(judging::objectives(src, table, at, &base.simulation.modes)?);
                }
                "search" => search = search::search(src, table)?,
                "output" => output = settings::output(src, table)?,
                _ => {
                    let hint = suggest(section, SECTIONS)
                        .map_or_else(String::new, |s| format!("; did you mean [{s}]?"));
                    return Err(src.err(
                        at,
                        format!("[{section}]"),
                        None,
                        format!("unknown section{hint} (sections: {})", SECTIONS.join(", ")),
                    ));
                }
            }
        }
        variables.sort_by_key(|(s, f, _)| (*s, *f));
        let variables: Vec<Variable> = variables.into_iter().map(|(_, _, v)| v).collect();
        if search.method == Method::Grid
            && let Some(v) = variables
                .iter()
                .find(|v| matches!(v.domain, Domain::Continuous { .. }))
        {
            let (min, max) = v.domain.bounds();
            return Err(ConfigError::Invalid {
                path: src.path.to_owned(),
                line: v.line,
                key: format!("[{}] {}", v.section, v.key),
                value: Some(format!("{{ min = {min}, max = {max} }}")),
                message: "a continuous variable cannot be enumerated by a grid: set [search] \
                          method = \"nsga2\", or give a lattice { start, stop, step } / \
                          { start, stop, n } or a list"
                    .into(),
            });
        }
        if search.method != Method::Grid && variables.is_empty() {
            return Err(ConfigError::Invalid {
                path: src.path.to_owned(),
                line: search.line,
                key: "[search] method".into(),
                value: Some(format!("\"{}\"", search.method.name())),
                message: "a search needs at least one variable (a list, a lattice or { min, max })"
                    .into(),
            });
        }
        let grid = grid.unwrap_or(GridSection {
            name: None,
            description: String::new(),
            bandwidth_criterion: true,
            cavitation_criterion: true,
        });
        if grid.cavitation_criterion {
            constraints.insert(0, cavitation_criterion());
        }
        if grid.bandwidth_criterion {
            constraints.splice(0..0, bandwidth_criterion());
        }
        let mut hasher = Sha256::new();
        hasher.update(src.text.as_bytes());
        let mut sha256 = String::with_capacity(64);
        for b in hasher.finalize() {
            let _ = write!(sha256, "{b:02x}");
        }
        let schema = Schema {
            name: grid.name.unwrap_or_else(|| {
                src.path
                    .file_stem()
                    .map_or_else(|| "grid".to_owned(), |s| s.to_string_lossy().into_owned())
            }),
            description: grid.description,
            path: src.path.to_owned(),
            sha256,
            base,
            variables,
            objectives: objectives.unwrap_or_else(default_objectives),
            constraints,
            search,
            output,
        };
        // Cross-field rules (friction, temperatures) on the design of every variable's
        // first value: a fixed contradiction is the file's error, not a row.
        let first: Vec<f64> = schema
            .variables
            .iter()
            .map(|v| match &v.domain {
                Domain::Values(x) => x[0],
                Domain::Lattice { start, .. } => *start,
                Domain::Continuous { min, .. } | Domain::Integer { min, .. } => *min,
            })
            .collect();
        schema
            .spec_with(&first)
            .validate()
            .map_err(|source| ConfigError::Param {
                path: src.path.to_owned(),
                source,
            })?;
        Ok(schema)
    }
}

#[cfg(test)]
mod tests;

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
//! or a variable), `[controller]`, `[simulation]`, `[conditions]` (operating conditions,
//! [`Conditions`]), `[uncertainty]` (the Monte Carlo's spread, [`Uncertainty`]),
//! `[objectives]`, `[[constraint]]`, `[search]`, `[output]`. A new section is one entry in [`SECTIONS`], one reader and one
//! field here.
//!
//! Variables are ordered canonically — by section (the order above) and then by the field
//! order of the parameter struct — not by their order in the file, so reordering lines does
//! not renumber designs or reorder columns. Every message names the file, the line, the key,
//! the value as written and what is allowed.

mod conditions;
mod judging;
mod parameter;
mod search;
mod settings;
mod source;
mod uncertainty;
mod variables;

pub use conditions::{
    Combine, ConditionKey, Conditions, MAX_CONDITIONS, NamedCondition, value_label,
};
pub use judging::{
    Constraint, Direction, Objective, bandwidth_criterion, cavitation_criterion, default_objectives,
};
pub use search::{
    Budget, DEFAULT_GENERATIONS, DEFAULT_POPULATION, MAX_ETA, MAX_EVALUATIONS, MAX_GENERATIONS,
    MAX_POPULATION, MIN_POPULATION, Method, Operators, Search, Tournament,
};
pub use settings::{GridSection, OutputConfig};
pub use source::suggest;
pub use uncertainty::{DEFAULT_SAMPLES, Distribution, MAX_SAMPLES, Uncertain, Uncertainty};
pub use variables::{Domain, MAX_AXIS_VALUES, Variable};

use crate::error::ConfigError;
use crate::layout::Layout;
use meha_core::Spec;
use meha_core::params::{Aero, Mode};
use sha2::{Digest, Sha256};
use source::{Source, entries};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use toml::de::DeValue;
use variables::{KeyReader, KeyValue};

/// Sections a file may have, in canonical order.
pub const SECTIONS: [&str; 16] = [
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
    "conditions",
    "uncertainty",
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
    conditions: Option<Conditions>,
    uncertainty: Option<Uncertainty>,
    layout: Layout,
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

    /// The `[conditions]` section (`None`: the design is judged as it is).
    pub fn conditions(&self) -> Option<&Conditions> {
        self.conditions.as_ref()
    }

    /// The `[uncertainty]` section (`None`: not given).
    pub fn uncertainty(&self) -> Option<&Uncertainty> {
        self.uncertainty.as_ref()
    }

    /// The outputs: names in column order and where each value is found in a row.
    pub fn layout(&self) -> &Layout {
        &self.layout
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
        let mut conditions: Option<Conditions> = None;
        let mut uncertainty = None;
        let mut rest_start = false;
        let mut layout: Option<Layout> = None;
        let numeric = Spec::numeric_sections();
        // [simulation] and [conditions] first: output names depend on the modes, the
        // conditions and the rest start.
        let mut ordered = entries(doc);
        ordered.sort_by_key(|(k, _)| match k.get_ref().as_ref() {
            "simulation" => 0,
            "conditions" => 1,
            _ => 2,
        });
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
                let layout = layout.get_or_insert_with(|| {
                    layout_of(&base.simulation.modes, conditions.as_ref(), rest_start)
                });
                for item in items {
                    constraints.push(judging::constraint(src, item, layout)?);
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
                "simulation" => {
                    (base.simulation, rest_start) = settings::simulation(src, table)?;
                }
                "conditions" => conditions = Some(conditions::conditions(src, table, at)?),
                "uncertainty" => uncertainty = Some(uncertainty::uncertainty(src, table, at)?),
                "objectives" => {
                    let layout = layout.get_or_insert_with(|| {
                        layout_of(&base.simulation.modes, conditions.as_ref(), rest_start)
                    });
                    objectives = Some(judging::objectives(src, table, at, layout)?);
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
        let layout = layout
            .unwrap_or_else(|| layout_of(&base.simulation.modes, conditions.as_ref(), rest_start));
        if let (Some(c), Some(name)) = (&conditions, layout.duplicate()) {
            return Err(src.err(
                src.line_start(if c.names_line > 0 {
                    c.names_line
                } else {
                    c.line
                }),
                "[conditions] names",
                None,
                format!(
                    "the output name `{name}` would be made twice (a condition name equal to a \
                     mode's column prefix or one that makes another output's name): choose \
                     other names"
                ),
            ));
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
            conditions,
            uncertainty,
            layout,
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
        let first = schema.spec_with(&first);
        first.validate().map_err(|source| ConfigError::Param {
            path: src.path.to_owned(),
            source,
        })?;
        check_conditions(src, &schema, &first)?;
        check_uncertainty(src, &schema)?;
        Ok(schema)
    }
}

/// The layout of a file's outputs.
fn layout_of(modes: &[Mode], conditions: Option<&Conditions>, rest: bool) -> Layout {
    let names = conditions.map_or_else(Vec::new, |c| {
        c.list.iter().map(|n| n.name.clone()).collect()
    });
    Layout::new(modes, names, rest)
}

/// A condition key must not also be a variable, and every condition must make a valid
/// design of the first values of the variables.
fn check_conditions(src: &Source<'_>, schema: &Schema, first: &Spec) -> Result<(), ConfigError> {
    let Some(conds) = schema.conditions() else {
        return Ok(());
    };
    for k in &conds.keys {
        if let Some(v) = schema
            .variables()
            .iter()
            .find(|v| v.section == k.section && v.key == k.field.key)
        {
            return Err(src.err(
                src.line_start(k.line),
                format!("[conditions] {}", k.field.key),
                None,
                format!(
                    "[{}] {} is also a variable (line {}): a key is either a design variable \
                     or an operating condition",
                    v.section, v.key, v.line
                ),
            ));
        }
    }
    for c in &conds.list {
        if let Err(e) = c.condition.apply(first) {
            let line = conds
                .keys
                .iter()
                .find(|k| e.to_string().contains(k.field.key))
                .map_or(conds.line, |k| k.line);
            return Err(src.err(
                src.line_start(line),
                "[conditions]",
                None,
                format!("condition `{}` makes an invalid design: {e}", c.name),
            ));
        }
    }
    Ok(())
}

/// Every uncertain key must have a value to perturb: the design's, or every condition's.
fn check_uncertainty(src: &Source<'_>, schema: &Schema) -> Result<(), ConfigError> {
    let Some(u) = schema.uncertainty() else {
        return Ok(());
    };
    let in_conditions = |section: &str, key: &str| {
        schema.conditions().is_some_and(|c| {
            c.keys
                .iter()
                .any(|k| k.section == section && k.field.key == key)
        })
    };
    for p in &u.parameters {
        if schema.base().get(p.section, p.field.key).is_none()
            && !in_conditions(p.section, p.field.key)
        {
            return Err(src.err(
                src.line_start(p.line),
                format!("[uncertainty] {}", p.field.key),
                None,
                format!(
                    "[{}] {} has no value to perturb (absent by default): give it in [{}] or \
                     in [conditions]",
                    p.section, p.field.key, p.section
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;

//! A grid: every combination of the variables of a [`Schema`] (`[search] method = "grid"`),
//! and the stable linear index ↔ design mapping.
//!
//! Each variable is an **axis** (a list, a lattice or an integer range; a continuous variable
//! is a search's, refused when the file is read). The grid is the Cartesian product of the
//! axes, in the schema's canonical variable order; the index is row-major: the last axis
//! varies fastest. See [`crate::schema`] for the file format.

use crate::error::{ConfigError, ExploreError};
use crate::schema::{Constraint, Method, Objective, OutputConfig, Schema};
use meha_core::Spec;
use meha_core::params::Mode;
use std::path::Path;

/// One axis: a parameter and the values it takes, in index order.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Config section (`design`).
    pub section: &'static str,
    /// Config key with its unit (`lead_mm`); also the CSV column name.
    pub key: &'static str,
    /// The values, in user units, in index order.
    pub values: Vec<f64>,
    /// Line of the key in the grid file.
    pub line: usize,
}

/// A parsed, validated grid: its schema and its axes.
#[derive(Debug, Clone)]
pub struct Grid {
    schema: Schema,
    axes: Vec<Axis>,
    len: u64,
}

impl Grid {
    /// Read and validate a grid file.
    pub fn from_path(path: &Path) -> Result<Grid, ExploreError> {
        Ok(Grid::from_schema(Schema::from_path(path)?)?)
    }

    /// Parse grid text; `name` stands for the file in messages and is the default grid name
    /// (its file stem).
    pub fn from_toml_str(text: &str, name: &str) -> Result<Grid, ExploreError> {
        Ok(Grid::parse(text, Path::new(name))?)
    }

    /// Parse grid text read from `path` (used in messages and for the default name).
    pub fn parse(text: &str, path: &Path) -> Result<Grid, ConfigError> {
        Grid::from_schema(Schema::parse(text, path)?)
    }

    /// The grid of a schema whose method is `grid` (a search's file is an error naming the
    /// method's line).
    pub fn from_schema(schema: Schema) -> Result<Grid, ConfigError> {
        let search = schema.search();
        if search.method != Method::Grid {
            return Err(ConfigError::Invalid {
                path: schema.path().to_owned(),
                line: search.line,
                key: "[search] method".into(),
                value: Some(format!("\"{}\"", search.method.name())),
                message: "this file describes a search, not a grid (a grid is method = \"grid\", \
                          the default)"
                    .into(),
            });
        }
        let mut axes = Vec::with_capacity(schema.variables().len());
        let mut len: u64 = 1;
        for v in schema.variables() {
            // Every domain of a grid's schema is finite (checked when the file was read).
            let values = v.domain.values().unwrap_or_default();
            len = len
                .checked_mul(values.len() as u64)
                .ok_or_else(|| ConfigError::Invalid {
                    path: schema.path().to_owned(),
                    line: v.line,
                    key: format!("[{}] {}", v.section, v.key),
                    value: None,
                    message: "the grid has more than 2^64 designs".into(),
                })?;
            axes.push(Axis {
                section: v.section,
                key: v.key,
                values,
                line: v.line,
            });
        }
        Ok(Grid { schema, axes, len })
    }

    /// The schema the grid was built from.
    pub fn schema(&self) -> &Schema {
        &self.schema
    }

    /// The grid's name (`[grid] name`, default the file stem).
    pub fn name(&self) -> &str {
        self.schema.name()
    }

    /// `[grid] description` (may be empty).
    pub fn description(&self) -> &str {
        self.schema.description()
    }

    /// The file the grid was read from (or the name given to [`Grid::from_toml_str`]).
    pub fn path(&self) -> &Path {
        self.schema.path()
    }

    /// SHA-256 of the grid file's text, lowercase hex.
    pub fn sha256(&self) -> &str {
        self.schema.sha256()
    }

    /// The design every axis value is applied to (all fixed values set).
    pub fn base(&self) -> &Spec {
        self.schema.base()
    }

    /// The simulated modes (`[simulation] modes`).
    pub fn modes(&self) -> &[Mode] {
        self.schema.modes()
    }

    /// Whether the small- and large-signal bandwidths are searched (`[simulation]
    /// bandwidth`, default true).
    pub fn bandwidth_search(&self) -> bool {
        self.base().simulation.bandwidth
    }

    /// The objectives ([`Schema::objectives`]).
    pub fn objectives(&self) -> &[Objective] {
        self.schema.objectives()
    }

    /// Every constraint ([`Schema::constraints`]).
    pub fn constraints(&self) -> &[Constraint] {
        self.schema.constraints()
    }

    /// The `[output]` section.
    pub fn output(&self) -> &OutputConfig {
        self.schema.output()
    }

    /// The axes, in index order (the last varies fastest).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Number of designs (the product of the axis lengths; 1 with no axis).
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Never true: a grid has at least one design.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Axis values (user units) of the design at `index`, in axis order.
    pub fn values_at(&self, index: u64) -> Result<Vec<f64>, ExploreError> {
        if index >= self.len {
            return Err(ExploreError::IndexOutOfRange {
                index,
                len: self.len,
            });
        }
        let mut out = vec![0.0; self.axes.len()];
        let mut rest = index;
        for (slot, axis) in out.iter_mut().zip(&self.axes).rev() {
            let n = axis.values.len() as u64;
            *slot = axis.values[(rest % n) as usize];
            rest /= n;
        }
        Ok(out)
    }

    /// The design at `index`, validated (an invalid combination, e.g. kinetic above static
    /// friction, is [`ExploreError::Design`]).
    pub fn spec_at(&self, index: u64) -> Result<Spec, ExploreError> {
        let spec = self.spec_at_unchecked(index)?;
        spec.validate()
            .map_err(|source| ExploreError::Design { index, source })?;
        Ok(spec)
    }

    /// The design at `index` without the cross-field validation (every single value was
    /// range-checked when the grid was read).
    pub fn spec_at_unchecked(&self, index: u64) -> Result<Spec, ExploreError> {
        Ok(self.schema.spec_with(&self.values_at(index)?))
    }

    /// Index of the design whose every axis takes the value of the base design of an empty
    /// file (the thesis prototype), when the grid contains it and fixes nothing else away from
    /// it.
    pub fn prototype_index(&self) -> Option<u64> {
        let proto = Spec::prototype();
        let mut base = self.base().clone();
        for axis in &self.axes {
            base.set(axis.section, axis.key, proto.get(axis.section, axis.key)?);
        }
        base.simulation = proto.simulation.clone();
        base.controller = proto.controller;
        if base != proto {
            return None;
        }
        let mut index = 0u64;
        for axis in &self.axes {
            let p = proto.get(axis.section, axis.key)?;
            let pos = axis
                .values
                .iter()
                .position(|&v| (v - p).abs() <= 1e-12 * p.abs().max(1e-300))?;
            index = index * axis.values.len() as u64 + pos as u64;
        }
        Some(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Grid, ConfigError> {
        Grid::parse(text, Path::new("g.toml"))
    }

    #[test]
    fn empty_file_is_the_prototype() {
        let g = parse("").unwrap();
        assert_eq!(g.len(), 1);
        assert_eq!(g.spec_at(0).unwrap(), Spec::prototype());
        assert_eq!(g.prototype_index(), Some(0));
        assert_eq!(g.name(), "g");
        assert_eq!(g.objectives().len(), 2);
        // The bandwidth criterion (2) and the cavitation criterion (1).
        assert_eq!(g.constraints().len(), 3);
        assert_eq!(g.constraints()[2].output, "input_min_pressure_pa");
    }

    #[test]
    fn axes_list_step_n_and_row_major_index() {
        let g = parse(
            "[design]\nlever_mm = { start = 20, stop = 30, n = 3 }\nlead_mm = [0.5, 1]\n\
             gear_ratio = { start = 0.1, stop = 0.3, step = 0.1 }\n",
        )
        .unwrap();
        let keys: Vec<_> = g.axes().iter().map(|a| a.key).collect();
        assert_eq!(keys, ["lead_mm", "gear_ratio", "lever_mm"]);
        assert_eq!(g.axes()[1].values, [0.1, 0.2, 0.3]);
        assert_eq!(g.axes()[2].values, [20.0, 25.0, 30.0]);
        assert_eq!(g.len(), 18);
        assert_eq!(g.values_at(0).unwrap(), [0.5, 0.1, 20.0]);
        assert_eq!(g.values_at(1).unwrap(), [0.5, 0.1, 25.0]);
        assert_eq!(g.values_at(17).unwrap(), [1.0, 0.3, 30.0]);
        assert!(g.values_at(18).is_err());
        let s = g.spec_at(4).unwrap();
        assert_eq!(
            (s.design.lead_mm, s.design.gear_ratio, s.design.lever_mm),
            (0.5, 0.2, 25.0)
        );
        assert_eq!(g.prototype_index(), None);
    }

    #[test]
    fn prototype_index_found() {
        let g = parse("[design]\nlead_mm = [0.5, 1, 2]\nlever_mm = [20, 23.33]\n").unwrap();
        let i = g.prototype_index().unwrap();
        assert_eq!(g.spec_at(i).unwrap(), Spec::prototype());
    }

    proptest::proptest! {
        #[test]
        fn parser_never_panics_on_any_text(text in "\\PC{0,300}") {
            let _ = parse(&text);
        }

        #[test]
        fn ranges_never_panic(start in proptest::num::f64::ANY, stop in proptest::num::f64::ANY,
                              step in proptest::num::f64::ANY, n in 0u64..40, key in 0usize..4) {
            let key = ["lead_mm", "shaft_mm", "motor_gear_teeth", "neutral_length_mm"][key];
            let f = |v: f64| if v.is_nan() { "nan".to_owned() } else if v.is_infinite() {
                if v > 0.0 { "inf".to_owned() } else { "-inf".to_owned() } } else { format!("{v:?}") };
            for text in [
                format!("[design]\n{key} = {{ start = {}, stop = {}, step = {} }}\n", f(start), f(stop), f(step)),
                format!("[design]\n{key} = {{ start = {}, stop = {}, n = {n} }}\n", f(start), f(stop)),
                format!("[design]\n{key} = [{}, {}]\n", f(start), f(stop)),
            ] {
                if let Ok(g) = parse(&text) {
                    proptest::prop_assert!(!g.is_empty());
                    let last = g.len() - 1;
                    proptest::prop_assert!(g.spec_at_unchecked(last).is_ok());
                }
            }
        }
    }
}

//! The searched space as the report sees it: a grid's axes (a design is its grid index), or
//! a search's variables (a design is the values in its row; the index is the evaluation
//! number).
//!
//! Every figure that is drawn "over each axis" (where a limit bites, the bound warnings)
//! needs a finite set of positions per variable. A grid's are its axis values. A search's
//! discrete variable with at most [`MAX_LEVELS`] values keeps its values; any other
//! (continuous, or more values) is cut into [`BINS`] equal bins over its bounds, plotted at
//! the bin centres. The bounds of a search's variable are those of the file (what the
//! search could reach), not the extremes of the designs evaluated.

use crate::error::ExploreError;
use crate::grid::{Axis, Grid};
use crate::schema::{Constraint, Domain, Objective, Schema};
use crate::search::variable::lattice_count;
use meha_core::Spec;
use meha_core::params::Mode;

/// A search's discrete variable with at most this many values keeps them as positions.
pub const MAX_LEVELS: usize = 40;
/// Bins of a search's continuous variable (or one with more than [`MAX_LEVELS`] values).
pub const BINS: usize = 20;

/// How a design's value of one variable becomes its position on the variable's axis.
#[derive(Debug, Clone, PartialEq)]
pub enum Positions {
    /// A grid axis: the position is the index's digit in the grid's mixed radix.
    Radix(u64),
    /// The nearest of these values (a search's discrete variable).
    Nearest(Vec<f64>),
    /// `n` equal bins over `[lo, hi]` (a search's continuous variable).
    Bins {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
        /// Number of bins.
        n: usize,
    },
}

impl Positions {
    /// Number of positions.
    pub fn len(&self) -> usize {
        match self {
            Positions::Radix(n) => *n as usize,
            Positions::Nearest(v) => v.len(),
            Positions::Bins { n, .. } => *n,
        }
    }

    /// Never true: an axis has at least one position.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The position of `value` (a search's variables; a grid's come from the index).
    pub fn of(&self, value: f64) -> usize {
        match self {
            Positions::Radix(_) => 0,
            Positions::Nearest(v) => v
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - value).abs().total_cmp(&(b.1 - value).abs()))
                .map_or(0, |(i, _)| i),
            Positions::Bins { lo, hi, n } => {
                let w = (hi - lo) / *n as f64;
                if !(w > 0.0 && value.is_finite()) {
                    return 0;
                }
                (((value - lo) / w).floor().max(0.0) as usize).min(n - 1)
            }
        }
    }
}

/// A grid or a search's variables (see the module docs).
#[derive(Debug, Clone)]
pub struct Space<'a> {
    schema: &'a Schema,
    grid: Option<&'a Grid>,
    axes: Vec<Axis>,
    bounds: Vec<(f64, f64)>,
    positions: Vec<Positions>,
}

impl<'a> Space<'a> {
    /// A grid's space: its axes.
    pub fn of_grid(grid: &'a Grid) -> Space<'a> {
        let axes = grid.axes().to_vec();
        let bounds = axes
            .iter()
            .map(|a| {
                a.values
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                        (lo.min(x), hi.max(x))
                    })
            })
            .collect();
        let positions = axes
            .iter()
            .map(|a| Positions::Radix(a.values.len() as u64))
            .collect();
        Space {
            schema: grid.schema(),
            grid: Some(grid),
            axes,
            bounds,
            positions,
        }
    }

    /// A search's space: its variables, binned where continuous.
    pub fn of_search(schema: &'a Schema) -> Space<'a> {
        let mut axes = Vec::new();
        let mut bounds = Vec::new();
        let mut positions = Vec::new();
        for v in schema.variables() {
            let (lo, hi) = v.domain.bounds();
            // Counted before any value is listed (an integer range may have millions).
            let levels = match &v.domain {
                Domain::Values(x) => Some(x.len() as f64),
                Domain::Lattice { start, stop, step } => Some(lattice_count(*start, *stop, *step)),
                Domain::Integer { min, max } => Some(max - min + 1.0),
                Domain::Continuous { .. } => None,
            };
            let few = levels.is_some_and(|n| n <= MAX_LEVELS as f64);
            let (values, pos) = if let Some(values) = v.domain.values().filter(|_| few) {
                (values.clone(), Positions::Nearest(values))
            } else {
                let w = (hi - lo) / BINS as f64;
                (
                    (0..BINS).map(|i| lo + (i as f64 + 0.5) * w).collect(),
                    Positions::Bins { lo, hi, n: BINS },
                )
            };
            axes.push(Axis {
                section: v.section,
                key: v.key,
                values,
                line: v.line,
            });
            bounds.push((lo, hi));
            positions.push(pos);
        }
        Space {
            schema,
            grid: None,
            axes,
            bounds,
            positions,
        }
    }

    /// The file's schema.
    pub fn schema(&self) -> &'a Schema {
        self.schema
    }

    /// The grid, for a grid run.
    pub fn grid(&self) -> Option<&'a Grid> {
        self.grid
    }

    /// Whether this is a search's space.
    pub fn is_search(&self) -> bool {
        self.grid.is_none()
    }

    /// The variables as axes: a grid's axis values, or a search's plotted positions (the
    /// discrete values or the bin centres).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Smallest and largest value of axis `a` that the space allows.
    pub fn bounds(&self, a: usize) -> (f64, f64) {
        self.bounds[a]
    }

    /// Whether axis `a`'s positions are bins (a search's continuous variable).
    pub fn binned(&self, a: usize) -> bool {
        matches!(self.positions[a], Positions::Bins { .. })
    }

    /// How values become positions, per axis.
    pub fn positions(&self) -> &[Positions] {
        &self.positions
    }

    /// `[grid] description`.
    pub fn description(&self) -> &str {
        self.schema.description()
    }

    /// SHA-256 of the file.
    pub fn sha256(&self) -> &str {
        self.schema.sha256()
    }

    /// The design every value is applied to.
    pub fn base(&self) -> &Spec {
        self.schema.base()
    }

    /// The simulated modes.
    pub fn modes(&self) -> &[Mode] {
        self.schema.modes()
    }

    /// The objectives.
    pub fn objectives(&self) -> &[Objective] {
        self.schema.objectives()
    }

    /// Every constraint.
    pub fn constraints(&self) -> &[Constraint] {
        self.schema.constraints()
    }

    /// The prototype's grid index (a search has none).
    pub fn prototype_index(&self) -> Option<u64> {
        self.grid.and_then(Grid::prototype_index)
    }

    /// The columns of `designs.csv` and `pareto.csv` (a search's have `generation`).
    pub fn header(&self) -> Vec<String> {
        if self.is_search() {
            crate::search_run::csv::header(self.schema)
        } else {
            crate::output::csv::header(self.schema)
        }
    }

    /// The header line of `designs.csv`.
    pub fn header_line(&self) -> Vec<u8> {
        if self.is_search() {
            crate::search_run::csv::header_line(self.schema)
        } else {
            crate::output::csv::header_line(self.schema)
        }
    }

    /// The variable values of design `index` whose row holds `row_values` (a grid's come
    /// from the index, exactly; a search's are the row's, written round-trip exact).
    pub fn values(&self, index: u64, row_values: Option<Vec<f64>>) -> Option<Vec<f64>> {
        match self.grid {
            Some(g) => g.values_at(index).ok(),
            None => row_values.filter(|v| v.len() == self.axes.len()),
        }
    }

    /// The design of `values` (variable order), validated.
    pub fn spec(&self, index: u64, values: &[f64]) -> Result<Spec, ExploreError> {
        let spec = self.schema.spec_with(values);
        spec.validate()
            .map_err(|source| ExploreError::Design { index, source })?;
        Ok(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A continuous variable's bins cover its bounds (both ends inside, the upper bound in
    /// the last bin), a discrete one maps to its nearest value, a grid's axes are its own.
    #[test]
    fn positions_cover_the_bounds() {
        let s = Schema::parse(
            "[search]\nmethod = \"nsga2\"\n[design]\nlead_mm = { min = 1.0, max = 3.0 }\n\
             lever_mm = { start = 20, stop = 30, step = 2.5 }\n",
            Path::new("s.toml"),
        )
        .unwrap();
        let sp = Space::of_search(&s);
        assert!(sp.is_search());
        let lead = sp.axes().iter().position(|a| a.key == "lead_mm").unwrap();
        let lever = sp.axes().iter().position(|a| a.key == "lever_mm").unwrap();
        let p = &sp.positions()[lead];
        assert_eq!(p.len(), BINS);
        assert_eq!(p.of(1.0), 0);
        assert_eq!(p.of(3.0), BINS - 1);
        // 1.1 lies in the first bin of width 0.1 exactly at its end: bin 1 (floor).
        assert_eq!(p.of(1.15), 1);
        assert_eq!(sp.bounds(lead), (1.0, 3.0));
        assert!(sp.binned(lead) && !sp.binned(lever));
        assert_eq!(sp.axes()[lever].values, vec![20.0, 22.5, 25.0, 27.5, 30.0]);
        assert_eq!(sp.positions()[lever].of(26.0), 2);
        let g = Grid::parse("[design]\nlead_mm = [1.0, 2.0]\n", Path::new("g.toml")).unwrap();
        let gs = Space::of_grid(&g);
        assert!(!gs.is_search());
        assert_eq!(gs.bounds(0), (1.0, 2.0));
        assert_eq!(gs.values(1, None), Some(vec![2.0]));
    }
}

//! `hypervolume`: the explorer's exact hypervolume in its normalisation convention
//! (`search::Hypervolume`), on a numpy matrix — to compare fronts of different runs (a grid,
//! searches of several seeds, another optimiser) in one convention.

use crate::errors::{Error, detach};
use crate::pareto::matrix;
use meha_explore::search::Hypervolume;
use numpy::{AllowTypeChange, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Hypervolume of the rows of `objectives` (an `(n, m)` array in the objectives' own units;
/// `maximize[j]` says whether objective `j` is maximised), each objective normalised as
/// `(z − ideal)/(nadir − ideal)` (0 at `ideal`, 1 at `nadir`, for a maximised objective too)
/// and measured against `reference` in those units (default 1.1 in every objective). Exact
/// in any number of objectives; rows not strictly better than the reference add nothing.
/// The convention of a search's `summary.json` (there `ideal`/`nadir` are its own front's).
/// Raises `ValueError` for a non-finite value, an ideal not better than its nadir, or a
/// reference that is not positive.
#[pyfunction]
#[pyo3(signature = (objectives, maximize, ideal, nadir, reference=None))]
#[allow(clippy::needless_pass_by_value)] // pyo3 extracts arguments by value
pub fn hypervolume<'py>(
    py: Python<'py>,
    objectives: PyArrayLike2<'py, f64, AllowTypeChange>,
    maximize: Vec<bool>,
    ideal: Vec<f64>,
    nadir: Vec<f64>,
    reference: Option<Vec<f64>>,
) -> Result<f64, Error> {
    let (_, points) = matrix("hypervolume", &objectives, &maximize)?;
    let bad = |e: meha_explore::search::SearchError| -> Error {
        PyValueError::new_err(format!("hypervolume: {e}")).into()
    };
    let mut hv = Hypervolume::new(maximize, ideal, nadir).map_err(bad)?;
    if let Some(r) = reference {
        hv = hv.with_reference(r).map_err(bad)?;
    }
    detach(py, || hv.of(&points))?.map_err(bad)
}

//! `pareto_front` and `pareto_order`: the explorer's exact non-dominated filter, and the
//! order of `pareto.csv`, on numpy matrices.

use crate::errors::{Error, detach};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike1, PyArrayLike2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::borrow::Cow;

/// `objectives` as a row-major `n × m` matrix (no copy for a C-contiguous float64 array),
/// checked against `maximize`.
pub(crate) fn matrix<'a>(
    what: &str,
    objectives: &'a PyArrayLike2<'_, f64, AllowTypeChange>,
    maximize: &[bool],
) -> Result<(usize, Cow<'a, [f64]>), Error> {
    let shape = objectives.shape();
    let (n, m) = (shape[0], shape[1]);
    if maximize.is_empty() {
        return Err(PyValueError::new_err(format!(
            "{what}: maximize must name at least one objective"
        ))
        .into());
    }
    if m != maximize.len() {
        return Err(PyValueError::new_err(format!(
            "{what}: objectives has {m} columns but maximize has {} entries",
            maximize.len()
        ))
        .into());
    }
    // `as_slice` also accepts Fortran order, which is column-major: only a C-contiguous
    // array is the row-major matrix the filter reads.
    let c_slice = if objectives.is_c_contiguous() {
        objectives.as_slice().ok()
    } else {
        None
    };
    let points = match c_slice {
        Some(s) => Cow::Borrowed(s),
        // Fortran order, a transposed or a sliced view: one row-major copy.
        None => Cow::Owned(objectives.as_array().iter().copied().collect()),
    };
    debug_assert_eq!(points.len(), n * m);
    Ok((n, points))
}

fn to_py(py: Python<'_>, rows: Vec<usize>) -> Bound<'_, PyArray1<i64>> {
    rows.into_iter()
        .map(|i| i as i64)
        .collect::<Vec<i64>>()
        .into_pyarray(py)
}

/// Row indices (ascending) of the non-dominated rows of `objectives`, an `(n, m)` array of
/// `m` objectives; `maximize[j]` says whether objective `j` is maximised (else minimised).
///
/// Exact for any `m`, correct with ties and duplicates (equal front points are all kept);
/// rows with a NaN are never on the front. Any strides are accepted (a C-contiguous float64
/// array is used without a copy). The GIL is released during the filter.
#[pyfunction]
// pyo3 extracts arguments by value.
#[allow(clippy::needless_pass_by_value)]
pub fn pareto_front<'py>(
    py: Python<'py>,
    objectives: PyArrayLike2<'py, f64, AllowTypeChange>,
    maximize: Vec<bool>,
) -> Result<Bound<'py, PyArray1<i64>>, Error> {
    let (n, points) = matrix("pareto_front", &objectives, &maximize)?;
    let front = detach(py, || {
        if n == 0 {
            Vec::new()
        } else {
            meha_explore::pareto::front(&points, &maximize)
        }
    })?;
    Ok(to_py(py, front))
}

/// The rows of `pareto.csv` among `n` candidates, in the file's order: the non-dominated
/// rows of `objectives` (as for `pareto_front`) sorted by the first objective's value, then
/// by `index` (the designs' indices, one per row). The same function the CLI writes
/// `pareto.csv` with. The GIL is released during the filter.
#[pyfunction]
#[allow(clippy::needless_pass_by_value)]
pub fn pareto_order<'py>(
    py: Python<'py>,
    objectives: PyArrayLike2<'py, f64, AllowTypeChange>,
    maximize: Vec<bool>,
    index: PyArrayLike1<'py, u64, AllowTypeChange>,
) -> Result<Bound<'py, PyArray1<i64>>, Error> {
    let (n, points) = matrix("pareto_order", &objectives, &maximize)?;
    let index: Vec<u64> = index.as_array().iter().copied().collect();
    if index.len() != n {
        return Err(PyValueError::new_err(format!(
            "pareto_order: objectives has {n} rows but index has {}",
            index.len()
        ))
        .into());
    }
    let rows = detach(py, || {
        if n == 0 {
            Vec::new()
        } else {
            meha_explore::pareto::csv_order(&points, &maximize, &index)
        }
    })?;
    Ok(to_py(py, rows))
}

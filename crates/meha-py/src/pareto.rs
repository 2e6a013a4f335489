//! `pareto_front`: the explorer's exact non-dominated filter on a numpy matrix.

use crate::errors::{Error, detach};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLike2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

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
    let shape = objectives.shape();
    let (n, m) = (shape[0], shape[1]);
    if maximize.is_empty() {
        return Err(PyValueError::new_err(
            "pareto_front: maximize must name at least one objective",
        )
        .into());
    }
    if m != maximize.len() {
        return Err(PyValueError::new_err(format!(
            "pareto_front: objectives has {m} columns but maximize has {} entries",
            maximize.len()
        ))
        .into());
    }
    let owned;
    // `as_slice` also accepts Fortran order, which is column-major: only a C-contiguous
    // array is the row-major matrix the filter reads.
    let c_slice = if objectives.is_c_contiguous() {
        objectives.as_slice().ok()
    } else {
        None
    };
    let points: &[f64] = if let Some(s) = c_slice {
        s
    } else {
        // Fortran order, a transposed or a sliced view: one row-major copy.
        owned = objectives.as_array().iter().copied().collect::<Vec<f64>>();
        &owned
    };
    debug_assert_eq!(points.len(), n * m);
    let front = detach(py, || {
        if n == 0 {
            Vec::new()
        } else {
            meha_explore::pareto::front(points, &maximize)
        }
    })?;
    let front: Vec<i64> = front.into_iter().map(|i| i as i64).collect();
    Ok(front.into_pyarray(py))
}

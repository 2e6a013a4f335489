//! `frequency_response`: a design's frequency response in one mode — the linearised loop and
//! crest-started sine runs of the nonlinear plant at each frequency — with its three
//! bandwidths, margins and gains: the object of `meha-explore response --json` and the
//! columns of its `--csv`.

use crate::convert::json_to_py;
use crate::errors::{Error, detach};
use crate::params::{PyAero, PyFluid, PyLimits, PyLoad, PyMotor, PyRequirement};
use crate::simulate::{parse_gains, parse_mode};
use crate::spec::{Sections, spec_at};
use meha_core::params::Mode;
use meha_core::scenario::response::{ResponseRequest, frequency_response};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `(report, columns)` of [`frequency_response_run`].
type ResponseResult<'py> = (Bound<'py, PyAny>, Bound<'py, PyDict>);

/// The frequency response of one design: `(report, columns)` — the report is the object of
/// `meha-explore response --json` (bandwidths, gains, margins, points), the columns the Bode
/// table of its `--csv` as numpy arrays (NaN where a nonlinear run failed or was not made).
/// Frequencies: `frequencies_hz`, else `points` log-spaced from `from_hz` to `to_hz`;
/// `temperature_c` / `supply_voltage_v` set the operating condition as in `simulate`.
///
/// The GIL is released during the runs.
#[pyfunction]
#[pyo3(signature = (
    design=None, *, mode=None, amplitude_deg=None, frequencies_hz=None, from_hz=0.5,
    to_hz=50.0, points=21, gains=None, linear_only=false,
    motor=None, fluid=None, load=None, aero=None, requirement=None, limits=None,
    temperature_c=None, supply_voltage_v=None
))]
#[allow(clippy::too_many_arguments)]
pub fn frequency_response_run<'py>(
    py: Python<'py>,
    design: Option<&Bound<'py, PyAny>>,
    mode: Option<&str>,
    amplitude_deg: Option<f64>,
    frequencies_hz: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    from_hz: f64,
    to_hz: f64,
    points: usize,
    gains: Option<&Bound<'py, PyAny>>,
    linear_only: bool,
    motor: Option<PyRef<'py, PyMotor>>,
    fluid: Option<PyRef<'py, PyFluid>>,
    load: Option<PyRef<'py, PyLoad>>,
    aero: Option<PyRef<'py, PyAero>>,
    requirement: Option<PyRef<'py, PyRequirement>>,
    limits: Option<PyRef<'py, PyLimits>>,
    temperature_c: Option<f64>,
    supply_voltage_v: Option<f64>,
) -> Result<ResponseResult<'py>, Error> {
    let sections = Sections::new(motor, fluid, load, aero, requirement, limits);
    let spec = spec_at(design, &sections, temperature_c, supply_voltage_v)?;
    let frequencies_hz: Vec<f64> = match frequencies_hz {
        Some(f) => f.as_array().iter().copied().collect(),
        None => meha_explore::response::log_space(from_hz, to_hz, points)
            .map_err(|e| Error::Invalid(e.to_string()))?,
    };
    let req = ResponseRequest {
        mode: mode.map_or(Ok(Mode::Single), parse_mode)?,
        amplitude_deg: amplitude_deg.unwrap_or(spec.requirement.amplitude_deg),
        frequencies_hz,
        gains: parse_gains(gains)?,
        nonlinear: !linear_only,
    };
    let (report, columns) = detach(py, move || -> Result<_, Error> {
        let sizing = meha_core::size(&spec)?;
        let r = frequency_response(&spec, &sizing, &req)?;
        let report = meha_explore::response::to_json(&r, spec.requirement.frequency_hz);
        Ok((report, meha_explore::response::columns(&r)))
    })??;
    let cols = PyDict::new(py);
    for (name, col) in columns {
        cols.set_item(name, col.into_pyarray(py))?;
    }
    Ok((json_to_py(py, &report)?, cols))
}

//! `simulate`: one closed-loop run of the nonlinear plant (step, sine or a command series),
//! its metrics, its decimated trace and its energy budget.

use crate::convert::{json_to_py, number, type_name};
use crate::errors::{Error, detach};
use crate::params::{PyAero, PyFluid, PyLimits, PyLoad, PyMotor, PyRequirement};
use crate::spec::{Sections, spec_at};
use meha_core::params::Mode;
use meha_core::plant::Gains;
use meha_core::scenario::{GainsChoice, SineStart, Trace};
use meha_explore::single::{ScenarioKind, SimulateRequest};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// Keys of explicit gains given as a dict (the `[controller]` keys).
const GAIN_KEYS: [&str; 4] = [
    "kp_position_per_s",
    "ki_position_per_s2",
    "kp_speed_v_s_per_rad",
    "ki_speed_v_per_rad",
];

pub(crate) fn parse_mode(mode: &str) -> Result<Mode, Error> {
    Mode::parse(&mode.replace('_', "-")).ok_or_else(|| {
        let names: Vec<&str> = Mode::ALL.iter().map(|m| m.name()).collect();
        Error::Invalid(format!("mode `{mode}` is not one of {}", names.join(", ")))
    })
}

/// `None` (the spec's `[controller]`), `"auto"`, `(kp_pos, kp_w, ki_w)` as the CLI's
/// `--gains KP_POS,KP_W,KI_W`, `(kp_pos, ki_pos, kp_w, ki_w)`, or a dict of the
/// `[controller]` keys.
pub(crate) fn parse_gains(gains: Option<&Bound<'_, PyAny>>) -> Result<Option<GainsChoice>, Error> {
    let Some(g) = gains.filter(|g| !g.is_none()) else {
        return Ok(None);
    };
    if let Ok(s) = g.cast::<PyString>() {
        let s = s.to_str()?;
        return if s == "auto" {
            Ok(Some(GainsChoice::Auto))
        } else {
            Err(Error::Invalid(format!(
                "gains = `{s}`: expected \"auto\", (kp_position_per_s, kp_speed_v_s_per_rad, \
                 ki_speed_v_per_rad) or a dict of those keys"
            )))
        };
    }
    if let Ok(d) = g.cast::<PyDict>() {
        let mut v = [None; 4];
        for (k, val) in d.iter() {
            let key: String = k.extract()?;
            let Some(i) = GAIN_KEYS.iter().position(|g| *g == key) else {
                return Err(Error::Invalid(format!(
                    "gains: unknown key `{key}`{}",
                    crate::convert::unknown_key_hint(&key, GAIN_KEYS.iter().copied())
                )));
            };
            v[i] = Some(number("controller", GAIN_KEYS[i], &val)?);
        }
        let need = |i: usize| {
            v[i].ok_or_else(|| Error::Invalid(format!("gains: `{}` is missing", GAIN_KEYS[i])))
        };
        return Ok(Some(GainsChoice::Explicit(Gains {
            kp_position: need(0)?,
            ki_position: v[1].unwrap_or(0.0),
            kp_speed: need(2)?,
            ki_speed: need(3)?,
        })));
    }
    let items: Vec<Bound<'_, PyAny>> = g
        .try_iter()
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "gains must be None, \"auto\", a tuple or a dict, not {}",
                type_name(g)
            ))
        })?
        .collect::<PyResult<_>>()?;
    let num = |i: usize, key: &str| number("controller", key, &items[i]);
    let gains = match items.len() {
        3 => Gains {
            kp_position: num(0, GAIN_KEYS[0])?,
            ki_position: 0.0,
            kp_speed: num(1, GAIN_KEYS[2])?,
            ki_speed: num(2, GAIN_KEYS[3])?,
        },
        4 => Gains {
            kp_position: num(0, GAIN_KEYS[0])?,
            ki_position: num(1, GAIN_KEYS[1])?,
            kp_speed: num(2, GAIN_KEYS[2])?,
            ki_speed: num(3, GAIN_KEYS[3])?,
        },
        n => {
            return Err(Error::Invalid(format!(
                "gains: expected 3 values (kp_position_per_s, kp_speed_v_s_per_rad, \
                 ki_speed_v_per_rad) or 4 (with ki_position_per_s2 second), got {n}"
            )));
        }
    };
    Ok(Some(GainsChoice::Explicit(gains)))
}

/// `value` of argument `what` as one of `choices` (name, value); another is an error listing
/// the names.
fn one_of<T: Copy>(what: &str, value: &str, choices: &[(&str, T)]) -> Result<T, Error> {
    choices
        .iter()
        .find(|(name, _)| *name == value)
        .map(|&(_, v)| v)
        .ok_or_else(|| {
            let names: Vec<&str> = choices.iter().map(|(name, _)| *name).collect();
            Error::Invalid(format!(
                "{what} `{value}` is not one of {}",
                names.join(", ")
            ))
        })
}

/// The request of `simulate`'s scenario arguments: the defaults are the library's
/// ([`meha_explore::single`]), shared with `meha-explore simulate`.
#[allow(clippy::too_many_arguments)]
fn request(
    kind: &str,
    amplitude_deg: Option<f64>,
    amplitude_increments: Option<f64>,
    frequency_hz: Option<f64>,
    duration_s: Option<f64>,
    step_at_s: f64,
    start: &str,
    series: Option<(Vec<f64>, Vec<f64>)>,
) -> Result<SimulateRequest, Error> {
    let mut r = SimulateRequest::new(one_of(
        "scenario",
        kind,
        &[
            ("sine", ScenarioKind::Sine),
            ("step", ScenarioKind::Step),
            ("series", ScenarioKind::Series),
        ],
    )?);
    r.amplitude_deg = amplitude_deg;
    r.amplitude_increments = amplitude_increments;
    r.frequency_hz = frequency_hz;
    r.duration_s = duration_s;
    r.step_at_s = step_at_s;
    r.start = one_of(
        "start",
        start,
        &[("crest", SineStart::Crest), ("rest", SineStart::Rest)],
    )?;
    r.series = series;
    Ok(r)
}

/// `(metrics, trace columns, energy)` of [`simulate_run`].
type RunResult<'py> = (Bound<'py, PyAny>, Bound<'py, PyDict>, Bound<'py, PyAny>);

/// Simulate one closed-loop run of the nonlinear plant (thesis sec. 3.12) and return
/// `(metrics, trace, energy)`: the metrics dict (the keys of `meha-explore simulate --json`,
/// `None` where a metric does not apply), the decimated trace as numpy columns (empty when
/// `trace=False`; about `max_points` rows, default 5000) and the energy budget (J). `meha.simulate` wraps this in a `Simulation`.
/// `temperature_c` / `supply_voltage_v` set the operating condition as the CLI's
/// `--temperature-c` / `--supply-voltage-v`.
///
/// The GIL is released during the run.
#[pyfunction]
#[pyo3(signature = (
    design=None, scenario="sine", *, mode=None, dt=None, gains=None, fault_at=None,
    amplitude_deg=None, amplitude_increments=None, frequency_hz=None, duration_s=None,
    step_at_s=0.0, start="crest", t_s=None, command=None, trace=true, max_points=5000,
    motor=None, fluid=None, load=None, aero=None, requirement=None, limits=None,
    temperature_c=None, supply_voltage_v=None
))]
// pyo3 extracts arguments by value.
#[allow(
    clippy::too_many_arguments,
    clippy::fn_params_excessive_bools,
    clippy::needless_pass_by_value
)]
pub fn simulate_run<'py>(
    py: Python<'py>,
    design: Option<&Bound<'py, PyAny>>,
    scenario: &str,
    mode: Option<&str>,
    dt: Option<f64>,
    gains: Option<&Bound<'py, PyAny>>,
    fault_at: Option<f64>,
    amplitude_deg: Option<f64>,
    amplitude_increments: Option<f64>,
    frequency_hz: Option<f64>,
    duration_s: Option<f64>,
    step_at_s: f64,
    start: &str,
    t_s: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    command: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    trace: bool,
    max_points: usize,
    motor: Option<PyRef<'py, PyMotor>>,
    fluid: Option<PyRef<'py, PyFluid>>,
    load: Option<PyRef<'py, PyLoad>>,
    aero: Option<PyRef<'py, PyAero>>,
    requirement: Option<PyRef<'py, PyRequirement>>,
    limits: Option<PyRef<'py, PyLimits>>,
    temperature_c: Option<f64>,
    supply_voltage_v: Option<f64>,
) -> Result<RunResult<'py>, Error> {
    let sections = Sections::new(motor, fluid, load, aero, requirement, limits);
    let spec = spec_at(design, &sections, temperature_c, supply_voltage_v)?;
    let series = match (&t_s, &command) {
        (Some(t), Some(c)) => {
            let t: Vec<f64> = t.as_array().iter().copied().collect();
            let c: Vec<f64> = c.as_array().iter().copied().collect();
            if t.len() != c.len() {
                return Err(PyValueError::new_err(format!(
                    "series: t_s has {} samples but command has {}",
                    t.len(),
                    c.len()
                ))
                .into());
            }
            Some((t, c))
        }
        _ => None,
    };
    let mut req = request(
        scenario,
        amplitude_deg,
        amplitude_increments,
        frequency_hz,
        duration_s,
        step_at_s,
        start,
        series,
    )?;
    req.mode = mode.map(parse_mode).transpose()?;
    req.fault_at_s = fault_at;
    req.dt_s = dt;
    req.gains = parse_gains(gains)?;
    let run = req.run(&spec)?;
    if max_points == 0 {
        return Err(PyValueError::new_err("max_points must be at least 1").into());
    }
    let (metrics, tr, energy) = detach(py, move || -> Result<_, Error> {
        let sizing = meha_core::size(&spec)?;
        let mut tr = trace.then(|| Trace::with_max_points(max_points));
        // The energy budget is computed whether or not a trace is kept.
        let (m, energy) =
            meha_core::scenario::simulate_with_energy(&spec, &sizing, &run, tr.as_mut())?;
        Ok((m, tr, energy))
    })??;
    let metrics_json =
        serde_json::to_value(metrics).map_err(|e| Error::Panic(format!("metrics JSON: {e}")))?;
    let tr = tr.unwrap_or_default();
    let energy_json =
        serde_json::to_value(energy).map_err(|e| Error::Panic(format!("energy JSON: {e}")))?;
    let cols = PyDict::new(py);
    let Trace {
        t_s,
        command_deg,
        deflection_deg,
        motor_speed_rad_per_s,
        current_a,
        voltage_v,
        p_a_pa,
        p_b_pa,
        p_acc_pa,
        motor_angle_rad,
        ..
    } = tr;
    for (name, col) in [
        ("t_s", t_s),
        ("command_deg", command_deg),
        ("deflection_deg", deflection_deg),
        ("motor_speed_rad_per_s", motor_speed_rad_per_s),
        ("current_a", current_a),
        ("voltage_v", voltage_v),
        ("p_a_pa", p_a_pa),
        ("p_b_pa", p_b_pa),
        ("p_acc_pa", p_acc_pa),
        ("motor_angle_rad", motor_angle_rad),
    ] {
        cols.set_item(name, col.into_pyarray(py))?;
    }
    Ok((
        json_to_py(py, &metrics_json)?,
        cols,
        json_to_py(py, &energy_json)?,
    ))
}

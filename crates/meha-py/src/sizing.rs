//! `size` and `size_many`: the analytical sizing of one design as the CLI's JSON object, and
//! of many designs as numpy columns.

use crate::convert::{json_to_py, number, type_name, unknown_key_hint};
use crate::errors::{Error, detach, prefixed};
use crate::params::{PyAero, PyDesign, PyFluid, PyLimits, PyLoad, PyMotor, PyRequirement};
use crate::spec::{Sections, base_spec, spec_at};
use meha_core::{ParamError, Sizing, Spec};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArrayLikeDyn};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use serde_json::Value;

/// Designs sized between two checks for Ctrl-C.
const CHUNK: usize = 4096;

/// Size one design: every derived quantity of thesis chapters 3–4 (SI, unit in each key)
/// and its feasibility — the object `meha-explore size --json` prints, as a dict.
///
/// `design` is a `Design`, a path to a design file, or `None` (the prototype); the keyword
/// sections replace the design file's (or the prototype's). `temperature_c` (°C) and
/// `supply_voltage_v` (V) set the operating condition (`[fluid] temperature_c`, `[limits]
/// supply_voltage_v`) as `meha-explore size --temperature-c/--supply-voltage-v` do.
#[pyfunction]
#[pyo3(signature = (design=None, *, motor=None, fluid=None, load=None, aero=None, requirement=None, limits=None, temperature_c=None, supply_voltage_v=None))]
#[allow(clippy::too_many_arguments)]
pub fn size<'py>(
    py: Python<'py>,
    design: Option<&Bound<'py, PyAny>>,
    motor: Option<PyRef<'py, PyMotor>>,
    fluid: Option<PyRef<'py, PyFluid>>,
    load: Option<PyRef<'py, PyLoad>>,
    aero: Option<PyRef<'py, PyAero>>,
    requirement: Option<PyRef<'py, PyRequirement>>,
    limits: Option<PyRef<'py, PyLimits>>,
    temperature_c: Option<f64>,
    supply_voltage_v: Option<f64>,
) -> Result<Bound<'py, PyAny>, Error> {
    let sections = Sections::new(motor, fluid, load, aero, requirement, limits);
    let spec = spec_at(design, &sections, temperature_c, supply_voltage_v)?;
    let json = detach(py, || {
        meha_core::size(&spec).map(|s| meha_explore::sizing_report::sizing_json(&s))
    })??;
    Ok(json_to_py(py, &json)?)
}

/// One `size_many` column: where its values go, and the values (one value: a scalar that
/// broadcasts).
struct Column {
    section: String,
    key: String,
    scalar: bool,
    values: Vec<f64>,
}

/// Values of one column: a 0-d or 1-d array-like, or a plain number.
fn column_values(
    name: &str,
    section: &str,
    key: &str,
    v: &Bound<'_, PyAny>,
) -> Result<(bool, Vec<f64>), Error> {
    if v.is_instance_of::<PyString>() {
        return Err(Error::Invalid(format!(
            "size_many: column `{name}` must hold numbers, got str"
        )));
    }
    let Ok(arr) = v.extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>() else {
        return Ok((true, vec![number(section, key, v)?]));
    };
    let view = arr.as_array();
    match view.ndim() {
        0 => Ok((true, view.iter().copied().collect())),
        // `iter` follows the logical order whatever the strides (no contiguity needed).
        1 => Ok((false, view.iter().copied().collect())),
        d => Err(PyValueError::new_err(format!(
            "size_many: column `{name}` must be 1-dimensional, got {d} dimensions"
        ))
        .into()),
    }
}

/// Parse `size_many`'s dict: `{"lever_mm": array, "motor.resistance_ohm": array, …}`. Plain
/// keys are `[design]` fields; `section.key` addresses any numeric section. Scalars
/// broadcast; with no array at all there is one design.
fn columns_from_dict(dict: &Bound<'_, PyDict>) -> Result<(Vec<Column>, usize), Error> {
    let mut cols: Vec<Column> = Vec::new();
    for (k, v) in dict.iter() {
        let name: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("size_many: column names must be strings"))?;
        let (section, key) = name.split_once('.').unwrap_or(("design", name.as_str()));
        let Some((_, fields)) = Spec::numeric_sections()
            .into_iter()
            .find(|(s, _)| *s == section)
        else {
            let valid = Spec::numeric_sections().map(|(s, _)| s);
            return Err(Error::Invalid(format!(
                "size_many: unknown section `{section}` in column `{name}`{}",
                unknown_key_hint(section, valid.iter().copied())
            )));
        };
        if !fields.iter().any(|f| f.key == key) {
            return Err(ParamError::UnknownKey {
                section: section.to_owned(),
                key: key.to_owned(),
                suggestion: unknown_key_hint(key, fields.iter().map(|f| f.key)),
            }
            .into());
        }
        let (scalar, values) = column_values(&name, section, key, &v)?;
        if let Some(first) = cols.iter().find(|c| !c.scalar)
            && !scalar
            && first.values.len() != values.len()
        {
            let first_name = if first.section == "design" {
                first.key.clone()
            } else {
                format!("{}.{}", first.section, first.key)
            };
            return Err(PyValueError::new_err(format!(
                "size_many: column `{name}` has {} values but `{first_name}` has {}",
                values.len(),
                first.values.len()
            ))
            .into());
        }
        cols.push(Column {
            section: section.to_owned(),
            key: key.to_owned(),
            scalar,
            values,
        });
    }
    let n = cols
        .iter()
        .find(|c| !c.scalar)
        .map_or(1, |c| c.values.len());
    Ok((cols, n))
}

/// The specs of `size_many`'s `designs` argument.
fn specs_from(
    designs: &Bound<'_, PyAny>,
    base: Option<&Bound<'_, PyAny>>,
    sections: &Sections,
) -> Result<Vec<Spec>, Error> {
    let mut base = base_spec(base)?;
    sections.apply(&mut base);
    let specs = if let Ok(dict) = designs.cast::<PyDict>() {
        let (cols, n) = columns_from_dict(dict)?;
        let mut specs = vec![base; n];
        for c in &cols {
            for (i, spec) in specs.iter_mut().enumerate() {
                let v = if c.scalar { c.values[0] } else { c.values[i] };
                spec.set(&c.section, &c.key, v);
            }
        }
        specs
    } else if designs.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(
            "size_many: designs must be a sequence of meha.Design or a dict of arrays, not str",
        )
        .into());
    } else {
        let mut specs = Vec::new();
        for (i, item) in designs
            .try_iter()
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "size_many: designs must be a sequence of meha.Design or a dict of arrays, not {}",
                    type_name(designs)
                ))
            })?
            .enumerate()
        {
            let item = item?;
            let d = item.cast::<PyDesign>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "size_many: item {i} is a {}, not a meha.Design",
                    type_name(&item)
                ))
            })?;
            specs.push(Spec {
                design: d.get().0,
                ..base.clone()
            });
        }
        specs
    };
    for (i, s) in specs.iter().enumerate() {
        s.validate()
            .map_err(|e| prefixed(designs.py(), e.into(), &format!("design {i}")))?;
    }
    Ok(specs)
}

/// Numeric columns of the sizing reports, plus `feasible` and `violations`.
struct SizingColumns {
    keys: Vec<String>,
    values: Vec<Vec<f64>>,
    feasible: Vec<bool>,
    violations: Vec<String>,
}

impl SizingColumns {
    fn push(&mut self, s: &Sizing) {
        let Value::Object(map) = meha_explore::sizing_report::sizing_json(s) else {
            return;
        };
        if self.keys.is_empty() {
            for (k, v) in &map {
                if matches!(v, Value::Number(_) | Value::Null) {
                    self.keys.push(k.clone());
                    self.values.push(Vec::new());
                }
            }
        }
        for (k, col) in self.keys.iter().zip(&mut self.values) {
            col.push(map.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN));
        }
        self.feasible.push(s.feasible());
        let text: Vec<String> = s.violations.iter().map(ToString::to_string).collect();
        self.violations.push(text.join("; "));
    }
}

/// Size many designs at once: a dict of numpy arrays, one entry per key of `size()` (NaN
/// where `size()` has `None`), `feasible` (bool array) and `violations` (list of str, each
/// violated limit joined by `"; "`, empty when feasible).
///
/// `designs` is a sequence of `Design`, or a dict of equal-length arrays (scalars
/// broadcast) keyed by `[design]` field (`"lever_mm"`) or `"section.key"`
/// (`"motor.resistance_ohm"`), applied on top of `base` (a `Design`, design-file path or
/// `None` for the prototype). The keyword sections apply to every design.
#[pyfunction]
#[pyo3(signature = (designs, *, base=None, motor=None, fluid=None, load=None, aero=None, requirement=None, limits=None))]
#[allow(clippy::too_many_arguments)]
pub fn size_many<'py>(
    py: Python<'py>,
    designs: &Bound<'py, PyAny>,
    base: Option<&Bound<'py, PyAny>>,
    motor: Option<PyRef<'py, PyMotor>>,
    fluid: Option<PyRef<'py, PyFluid>>,
    load: Option<PyRef<'py, PyLoad>>,
    aero: Option<PyRef<'py, PyAero>>,
    requirement: Option<PyRef<'py, PyRequirement>>,
    limits: Option<PyRef<'py, PyLimits>>,
) -> Result<Bound<'py, PyDict>, Error> {
    let sections = Sections::new(motor, fluid, load, aero, requirement, limits);
    let specs = specs_from(designs, base, &sections)?;
    let mut cols = SizingColumns {
        keys: Vec::new(),
        values: Vec::new(),
        feasible: Vec::with_capacity(specs.len()),
        violations: Vec::with_capacity(specs.len()),
    };
    if specs.is_empty() {
        // The columns of an empty result are still every key of the report.
        cols.push(&meha_core::size(&Spec::prototype())?);
        cols.values.iter_mut().for_each(Vec::clear);
        cols.feasible.clear();
        cols.violations.clear();
    }
    for chunk in specs.chunks(CHUNK) {
        cols = detach(py, move || {
            for spec in chunk {
                cols.push(&meha_core::sizing::size_unchecked(spec));
            }
            cols
        })?;
        py.check_signals()?;
    }
    let out = PyDict::new(py);
    for (k, v) in cols.keys.into_iter().zip(cols.values) {
        out.set_item(k, v.into_pyarray(py))?;
    }
    out.set_item("feasible", PyArray1::from_vec(py, cols.feasible))?;
    out.set_item("violations", PyList::new(py, cols.violations)?)?;
    Ok(out)
}

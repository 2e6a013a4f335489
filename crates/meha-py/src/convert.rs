//! Conversions between Python objects and meha's Rust values, done while holding the GIL.

use crate::errors::Error;
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};
use serde_json::Value;

/// A JSON value (as the CLI prints it) as the Python object `json.loads` would give.
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// Python type name of `obj`, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// One parameter value: a real number (int, float, numpy scalar), not a bool or a string.
pub fn number(section: &str, key: &str, obj: &Bound<'_, PyAny>) -> Result<f64, Error> {
    if obj.is_instance_of::<PyBool>() {
        return Err(Error::Invalid(format!(
            "[{section}] {key}: expected a number, got a bool"
        )));
    }
    obj.extract::<f64>().map_err(|_| {
        Error::Invalid(format!(
            "[{section}] {key}: expected a number, got {} `{}`",
            type_name(obj),
            obj.repr()
                .map_or_else(|_| "?".to_owned(), |r| r.to_string())
        ))
    })
}

/// `", did you mean `x`?"` or the list of valid keys, for an unknown key.
pub fn unknown_key_hint<'a>(key: &str, valid: impl Iterator<Item = &'a str> + Clone) -> String {
    match meha_core::params::suggest(key, valid.clone()) {
        Some(s) => format!(", did you mean `{s}`?"),
        None => format!("; valid keys: {}", valid.collect::<Vec<_>>().join(", ")),
    }
}

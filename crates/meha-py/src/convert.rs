//! Conversions between Python objects and meha's Rust values, done while holding the GIL.

use crate::errors::Error;
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;
use std::fmt::Write as _;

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

/// A `summary.json` as the Python object `json.loads` would give (its objects' keys sorted):
/// the one conversion of `meha.Grid.summary` and `meha.optimize`. The workspace's
/// serde_json parses with `float_roundtrip`, so every number is the one written.
pub fn summary_to_py<'py>(
    py: Python<'py>,
    summary: &meha_explore::output::Summary,
) -> Result<Bound<'py, PyAny>, Error> {
    let json: Value = serde_json::from_str(&summary.to_json())
        .map_err(|e| Error::Panic(format!("summary JSON: {e}")))?;
    Ok(json_to_py(py, &json)?)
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

/// A Python value of a grid given as a dict (`{"design": {"lever_mm": [20, 25]}}`) as TOML:
/// dicts are tables, lists / tuples / numpy arrays are arrays, and ints, floats, bools and
/// strings are themselves. `where_` names the key for messages.
pub fn py_to_toml(obj: &Bound<'_, PyAny>, where_: &str) -> Result<toml::Value, Error> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(match obj.extract::<i64>() {
            Ok(i) => toml::Value::Integer(i),
            Err(_) => toml::Value::Float(obj.extract()?),
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                Error::Invalid(format!("grid: keys must be strings (in `{where_}`)"))
            })?;
            let path = if where_.is_empty() {
                key.clone()
            } else {
                format!("{where_}.{key}")
            };
            table.insert(key, py_to_toml(&v, &path)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            items.push(py_to_toml(&v?, &format!("{where_}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    // numpy arrays and scalars: through their Python equivalents.
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return py_to_toml(&plain, where_);
        }
    }
    Err(Error::Invalid(format!(
        "grid: `{where_}` is a {}; expected a number, bool, str, list or dict",
        type_name(obj)
    )))
}

/// A TOML key: bare when it can be, else quoted.
fn toml_key(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        k.to_owned()
    } else {
        toml::Value::String(k.to_owned()).to_string()
    }
}

/// One value as inline TOML, keeping the order of dict keys.
fn inline_toml(obj: &Bound<'_, PyAny>, where_: &str) -> Result<String, Error> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut parts = Vec::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                Error::Invalid(format!("grid: keys must be strings (in `{where_}`)"))
            })?;
            parts.push(format!(
                "{} = {}",
                toml_key(&key),
                inline_toml(&v, &format!("{where_}.{key}"))?
            ));
        }
        return Ok(format!("{{ {} }}", parts.join(", ")));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut parts = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            parts.push(inline_toml(&v?, &format!("{where_}[{i}]"))?);
        }
        return Ok(format!("[{}]", parts.join(", ")));
    }
    match py_to_toml(obj, where_)? {
        // numpy arrays arrive here as plain lists: emit them in order too.
        toml::Value::Array(_) => inline_toml(&obj.call_method0("tolist")?, where_),
        v => Ok(v.to_string()),
    }
}

/// A grid given as a dict (`{"design": {"lever_mm": [20, 25]}, "objectives": {…}}`) as
/// TOML text, in the dict's order (axis order is index order): top-level scalars first,
/// then one `[section]` per dict and one `[[name]]` per dict of a list of dicts
/// (`"constraint": [{…}, …]`).
pub fn grid_dict_to_toml(dict: &Bound<'_, PyDict>) -> Result<String, Error> {
    let mut root = String::new();
    let mut tables = String::new();
    for (k, v) in dict.iter() {
        let key: String = k
            .extract()
            .map_err(|_| Error::Invalid("grid: keys must be strings".to_owned()))?;
        if let Ok(section) = v.cast::<PyDict>() {
            let _ = writeln!(tables, "\n[{}]", toml_key(&key));
            for (k2, v2) in section.iter() {
                let key2: String = k2.extract().map_err(|_| {
                    Error::Invalid(format!("grid: keys must be strings (in `{key}`)"))
                })?;
                let _ = writeln!(
                    tables,
                    "{} = {}",
                    toml_key(&key2),
                    inline_toml(&v2, &format!("{key}.{key2}"))?
                );
            }
            continue;
        }
        let is_list = v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>();
        let items: Vec<Bound<'_, PyAny>> = if is_list {
            v.try_iter()?.collect::<PyResult<_>>()?
        } else {
            Vec::new()
        };
        if !items.is_empty() && items.iter().all(PyAnyMethods::is_instance_of::<PyDict>) {
            for (i, item) in items.iter().enumerate() {
                let _ = writeln!(tables, "\n[[{}]]", toml_key(&key));
                for (k2, v2) in item.cast::<PyDict>().map_err(PyErr::from)?.iter() {
                    let key2: String = k2.extract().map_err(|_| {
                        Error::Invalid(format!("grid: keys must be strings (in `{key}[{i}]`)"))
                    })?;
                    let _ = writeln!(
                        tables,
                        "{} = {}",
                        toml_key(&key2),
                        inline_toml(&v2, &format!("{key}[{i}].{key2}"))?
                    );
                }
            }
            continue;
        }
        let _ = writeln!(root, "{} = {}", toml_key(&key), inline_toml(&v, &key)?);
    }
    Ok(root + &tables)
}

//! The parameter classes `Design`, `Motor`, `Fluid`, `Load`, `Aero`, `Requirement`, `Limits`:
//! immutable, validated wrappers of the meha-core structs, with the config keys (unit in the
//! name) as attributes and keyword arguments.

use crate::convert::{number, unknown_key_hint};
use crate::errors::Error;
use meha_core::params::{Aero, Design, FieldSpec, Fluid, Limits, Load, Motor, Requirement};
use meha_core::{ParamError, Spec};
use pyo3::IntoPyObjectExt;
use pyo3::exceptions::PyAttributeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::fmt::Write as _;

/// What the bindings need of a meha-core parameter struct.
pub trait CoreParams: Copy + PartialEq + Send + Sync + 'static {
    /// Config section (`design`).
    const SECTION: &'static str;
    /// Every field: key, default, range.
    fn fields() -> &'static [FieldSpec];
    /// The thesis prototype's values.
    fn prototype() -> Self;
    /// Field by key.
    fn get(&self, key: &str) -> Option<f64>;
    /// Set a field by key (`false`: no such key).
    fn set(&mut self, key: &str, value: f64) -> bool;
    /// Make an optional field absent (`false`: not an optional field).
    fn clear(&mut self, key: &str) -> bool;
    /// This struct put into a prototype spec (to check the cross-field rules of the section).
    fn put(self, spec: &mut Spec);

    /// Ranges of every field and the cross-field rules of this section.
    fn validate(&self) -> Result<(), ParamError> {
        let mut spec = Spec::prototype();
        self.put(&mut spec);
        spec.validate()
    }
}

macro_rules! core_params {
    ($t:ty, |$s:ident, $v:ident| $put:expr) => {
        impl CoreParams for $t {
            const SECTION: &'static str = <$t>::SECTION;
            fn fields() -> &'static [FieldSpec] {
                <$t>::FIELDS
            }
            fn prototype() -> Self {
                <$t>::prototype()
            }
            fn get(&self, key: &str) -> Option<f64> {
                <$t>::get(self, key)
            }
            fn set(&mut self, key: &str, value: f64) -> bool {
                <$t>::set(self, key, value)
            }
            fn clear(&mut self, key: &str) -> bool {
                <$t>::clear(self, key)
            }
            fn put(self, $s: &mut Spec) {
                let $v = self;
                $put;
            }
        }
    };
}

core_params!(Design, |s, v| s.design = v);
core_params!(Motor, |s, v| s.motor = v);
core_params!(Fluid, |s, v| s.fluid = v);
core_params!(Load, |s, v| s.load = v);
core_params!(Aero, |s, v| s.aero = Some(v));
core_params!(Requirement, |s, v| s.requirement = v);
core_params!(Limits, |s, v| s.limits = v);

/// The field of `key`, if `P` has one.
fn field<P: CoreParams>(key: &str) -> Option<&'static FieldSpec> {
    P::fields().iter().find(|f| f.key == key)
}

/// Apply keyword arguments to `base`, then validate: an unknown key or a non-number is a
/// `ConfigError`, a value out of range a `DesignError`. `None` makes an optional field
/// (`Fluid.temperature_c`) absent.
pub fn apply_kwargs<P: CoreParams>(
    mut base: P,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> Result<P, Error> {
    if let Some(kwargs) = kwargs {
        for (k, v) in kwargs.iter() {
            let key: String = k.extract()?;
            let Some(spec) = field::<P>(&key) else {
                let hint = unknown_key_hint(&key, P::fields().iter().map(|f| f.key));
                return Err(ParamError::UnknownKey {
                    section: P::SECTION.to_owned(),
                    key,
                    suggestion: hint,
                }
                .into());
            };
            if spec.optional && v.is_none() {
                base.clear(&key);
                continue;
            }
            let x = if spec.choices.is_empty() {
                number(P::SECTION, &key, &v)?
            } else {
                choice(P::SECTION, spec, &v)?
            };
            base.set(&key, x);
        }
    }
    base.validate()?;
    Ok(base)
}

/// A model choice given from Python: its name (a `str`), as the index meha-core stores.
fn choice(section: &str, f: &FieldSpec, obj: &Bound<'_, PyAny>) -> Result<f64, Error> {
    let allowed = f.range_text();
    let name: String = obj.extract().map_err(|_| {
        Error::Invalid(format!(
            "[{section}] {}: expected a name, {allowed}, got {} `{}`",
            f.key,
            crate::convert::type_name(obj),
            obj.repr()
                .map_or_else(|_| "?".to_owned(), |r| r.to_string())
        ))
    })?;
    f.choice_index(&name).ok_or_else(|| {
        Error::Invalid(format!(
            "[{section}] {} = \"{name}\": unknown choice (allowed {allowed})",
            f.key
        ))
    })
}

/// The Python value of field `f` of `p`: the name of a model choice, `None` for an absent
/// optional field, else the number.
fn value<'py, P: CoreParams>(py: Python<'py>, p: &P, f: &FieldSpec) -> PyResult<Bound<'py, PyAny>> {
    let x = p.get(f.key);
    match (x.and_then(|x| f.choice_name(x)), x) {
        (Some(name), _) if !f.choices.is_empty() => name.into_bound_py_any(py),
        (_, x) => x.into_bound_py_any(py),
    }
}

/// `{key: value}` of every field, in declaration order (model choices by name, `None` for an
/// absent optional field).
pub fn to_dict<'py, P: CoreParams>(py: Python<'py>, p: &P) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for f in P::fields() {
        d.set_item(f.key, value(py, p, f)?)?;
    }
    Ok(d)
}

/// `{key: {"default", "min", "max", "min_exclusive", "integer", "optional", "range",
/// "choices"}}` of every field (`"default"` is `None` for an optional field: absent by
/// default; a model choice's default is its name, `min`/`max` the range of its index).
pub fn fields_dict<P: CoreParams>(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for f in P::fields() {
        let info = PyDict::new(py);
        match f.choice_name(f.default) {
            Some(name) if !f.choices.is_empty() => info.set_item("default", name)?,
            _ => info.set_item("default", (!f.optional).then_some(f.default))?,
        }
        info.set_item("min", f.lo)?;
        info.set_item("max", f.hi)?;
        info.set_item("min_exclusive", f.lo_open)?;
        info.set_item("integer", f.integer)?;
        info.set_item("optional", f.optional)?;
        info.set_item("range", f.range_text())?;
        info.set_item("choices", f.choices.to_vec())?;
        d.set_item(f.key, info)?;
    }
    Ok(d)
}

/// `Name(key=value, …)` listing the fields that differ from the prototype (so the repr
/// evaluates back to an equal object).
pub fn repr<P: CoreParams>(name: &str, p: &P) -> String {
    let proto = P::prototype();
    let mut out = format!("{name}(");
    let mut first = true;
    for f in P::fields() {
        let (v, d) = (p.get(f.key), proto.get(f.key));
        if v.map(f64::to_bits) == d.map(f64::to_bits) {
            continue;
        }
        // An optional field absent here but set in the prototype (none is, today).
        let Some(v) = v else {
            let _ = write!(out, "{}{}=None", if first { "" } else { ", " }, f.key);
            first = false;
            continue;
        };
        if !first {
            out.push_str(", ");
        }
        first = false;
        // `{:?}` prints the shortest text that parses back to the same f64 (and quotes a
        // model choice's name).
        match f.choice_name(v) {
            Some(name) if !f.choices.is_empty() => {
                let _ = write!(out, "{}='{name}'", f.key);
            }
            _ => {
                let _ = write!(out, "{}={v:?}", f.key);
            }
        }
    }
    out.push(')');
    out
}

/// A field by attribute name (a model choice by its name, `None` for an absent optional
/// field), or `AttributeError` with a hint.
pub fn getattr<'py, P: CoreParams>(
    py: Python<'py>,
    name: &str,
    p: &P,
    attr: &str,
) -> PyResult<Bound<'py, PyAny>> {
    if let Some(f) = field::<P>(attr) {
        return value(py, p, f);
    }
    let hint = if attr.starts_with('_') {
        String::new()
    } else {
        meha_core::params::suggest(attr, P::fields().iter().map(|f| f.key))
            .map(|s| format!(" (did you mean `{s}`?)"))
            .unwrap_or_default()
    };
    Err(PyAttributeError::new_err(format!(
        "'{name}' object has no attribute '{attr}'{hint}"
    )))
}

macro_rules! py_params {
    ($(#[doc = $doc:literal])* $name:ident, $pyname:literal, $core:ty) => {
        $(#[doc = $doc])*
        #[pyclass(name = $pyname, module = "meha._meha", frozen, eq)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name(pub $core);

        #[pymethods]
        impl $name {
            /// Build from keyword arguments (config keys with units); keys not given keep the
            /// prototype's values. Raises `ConfigError` for an unknown key or a non-number,
            /// `DesignError` for a value outside its range.
            #[new]
            #[pyo3(signature = (**fields))]
            fn py_new(fields: Option<&Bound<'_, PyDict>>) -> Result<Self, Error> {
                Ok(Self(apply_kwargs(<$core as CoreParams>::prototype(), fields)?))
            }

            /// The thesis prototype's values.
            #[staticmethod]
            fn prototype() -> Self {
                Self(<$core as CoreParams>::prototype())
            }

            /// Config section of these parameters.
            #[classattr]
            fn section() -> &'static str {
                <$core as CoreParams>::SECTION
            }

            /// Every field with its default (the prototype's value) and allowed range:
            /// `{key: {"default", "min", "max", "min_exclusive", "integer", "range"}}`.
            #[staticmethod]
            fn fields(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
                fields_dict::<$core>(py)
            }

            /// Every field as `{key: value}` (`Cls(**obj.to_dict()) == obj`).
            // pyo3 methods take `&self`; the Python name is the conventional `to_dict`.
            #[allow(clippy::wrong_self_convention)]
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                to_dict(py, &self.0)
            }

            /// A copy with some fields changed, validated like the constructor.
            #[pyo3(signature = (**changes))]
            fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> Result<Self, Error> {
                Ok(Self(apply_kwargs(self.0, changes)?))
            }

            fn __getattr__<'py>(&self, py: Python<'py>, attr: &str) -> PyResult<Bound<'py, PyAny>> {
                getattr(py, $pyname, &self.0, attr)
            }

            fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
                let mut names: Vec<String> = slf.get_type().dir()?.extract()?;
                names.extend(<$core as CoreParams>::fields().iter().map(|f| f.key.to_owned()));
                names.sort();
                Ok(names)
            }

            fn __repr__(&self) -> String {
                repr($pyname, &self.0)
            }

            /// Pickling (and `copy`) rebuild the object from its fields.
            fn __getnewargs_ex__<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
                Ok((PyTuple::empty(py), to_dict(py, &self.0)?))
            }
        }
    };
}

py_params!(
    /// One MEHA design: transmission, pistons, lever, channels, accumulator, structure,
    /// friction and leakage, in user units (`lead_mm`). Config section `[design]`.
    PyDesign,
    "Design",
    Design
);
py_params!(
    /// The motor: Faulhaber 2232BX4 by default. Config section `[motor]`.
    PyMotor,
    "Motor",
    Motor
);
py_params!(
    /// The hydraulic fluid. Config section `[fluid]`.
    PyFluid,
    "Fluid",
    Fluid
);
py_params!(
    /// The load at the output: hinge-moment slope and surface inertia. Config section `[load]`.
    PyLoad,
    "Load",
    Load
);
py_params!(
    /// An aerodynamic control surface whose hinge-moment slope follows from eqs. 2-1..2-7;
    /// when given it replaces `Load.hinge_moment_slope_nm_per_deg`. Config section `[aero]`.
    PyAero,
    "Aero",
    Aero
);
py_params!(
    /// The required motion (±20° at 3 Hz by default). Config section `[requirement]`.
    PyRequirement,
    "Requirement",
    Requirement
);
py_params!(
    /// Supply, component ratings, strength and temperature limits. Config section `[limits]`.
    PyLimits,
    "Limits",
    Limits
);

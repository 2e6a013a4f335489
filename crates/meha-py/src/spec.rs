//! Building a [`Spec`] from the Python arguments shared by `size`, `size_many`, `simulate` and
//! `frequency_response`: a design (a `Design`, a design-file path or `None`) plus optional
//! section overrides and, but for `size_many`, an operating condition.

use crate::convert::type_name;
use crate::errors::Error;
use crate::params::{PyAero, PyDesign, PyFluid, PyLimits, PyLoad, PyMotor, PyRequirement};
use meha_core::Spec;
use meha_core::params::Condition;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// The section objects passed as keyword arguments (`motor=`, `fluid=`, …); `None` keeps the
/// design file's (or the prototype's) section.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sections {
    /// `motor=`
    pub motor: Option<PyMotor>,
    /// `fluid=`
    pub fluid: Option<PyFluid>,
    /// `load=`
    pub load: Option<PyLoad>,
    /// `aero=`
    pub aero: Option<PyAero>,
    /// `requirement=`
    pub requirement: Option<PyRequirement>,
    /// `limits=`
    pub limits: Option<PyLimits>,
}

impl Sections {
    /// Gather the keyword arguments (each already type-checked by pyo3).
    pub fn new(
        motor: Option<PyRef<'_, PyMotor>>,
        fluid: Option<PyRef<'_, PyFluid>>,
        load: Option<PyRef<'_, PyLoad>>,
        aero: Option<PyRef<'_, PyAero>>,
        requirement: Option<PyRef<'_, PyRequirement>>,
        limits: Option<PyRef<'_, PyLimits>>,
    ) -> Self {
        Self {
            motor: motor.map(|m| *m),
            fluid: fluid.map(|m| *m),
            load: load.map(|m| *m),
            aero: aero.map(|m| *m),
            requirement: requirement.map(|m| *m),
            limits: limits.map(|m| *m),
        }
    }

    /// Overwrite the sections given.
    pub fn apply(&self, spec: &mut Spec) {
        if let Some(m) = self.motor {
            spec.motor = m.0;
        }
        if let Some(f) = self.fluid {
            spec.fluid = f.0;
        }
        if let Some(l) = self.load {
            spec.load = l.0;
        }
        if let Some(a) = self.aero {
            spec.aero = Some(a.0);
        }
        if let Some(r) = self.requirement {
            spec.requirement = r.0;
        }
        if let Some(l) = self.limits {
            spec.limits = l.0;
        }
    }
}

/// The base spec of a `design` argument: `None` → the prototype, a `Design` → the prototype
/// with that design, a `str`/`os.PathLike` → the design file (every section of it).
pub fn base_spec(design: Option<&Bound<'_, PyAny>>) -> Result<Spec, Error> {
    let Some(obj) = design.filter(|d| !d.is_none()) else {
        return Ok(Spec::prototype());
    };
    if let Ok(d) = obj.cast::<PyDesign>() {
        return Ok(Spec {
            design: d.get().0,
            ..Spec::prototype()
        });
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        return Ok(meha_explore::load_spec(&path)?);
    }
    Err(PyTypeError::new_err(format!(
        "design must be a meha.Design, a path to a design file or None, not {}",
        type_name(obj)
    ))
    .into())
}

/// `base_spec(design)` with the section overrides, validated.
pub fn spec_from(design: Option<&Bound<'_, PyAny>>, sections: &Sections) -> Result<Spec, Error> {
    let mut spec = base_spec(design)?;
    sections.apply(&mut spec);
    spec.validate()?;
    Ok(spec)
}

/// The spec of `size`, `simulate` and `frequency_response` from the arguments they share:
/// `design` with the keyword `sections` ([`spec_from`]) at the operating condition of
/// `temperature_c=` / `supply_voltage_v=` (`at_condition`).
pub fn spec_at(
    design: Option<&Bound<'_, PyAny>>,
    sections: &Sections,
    temperature_c: Option<f64>,
    supply_voltage_v: Option<f64>,
) -> Result<Spec, Error> {
    at_condition(
        &spec_from(design, sections)?,
        temperature_c,
        supply_voltage_v,
    )
}

/// `spec` at the operating condition of `size`/`simulate`'s `temperature_c=` and
/// `supply_voltage_v=` (`None` keeps the spec's): a bad value is a `DesignError` naming the
/// key, the value and the allowed range.
fn at_condition(
    spec: &Spec,
    temperature_c: Option<f64>,
    supply_voltage_v: Option<f64>,
) -> Result<Spec, Error> {
    let mut c = Condition::new();
    if let Some(t) = temperature_c {
        c = c.temperature_c(t)?;
    }
    if let Some(u) = supply_voltage_v {
        c = c.supply_voltage_v(u)?;
    }
    Ok(c.apply(spec)?)
}

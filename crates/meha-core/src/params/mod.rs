//! Plain-data parameters, in user units with the unit in every key. Each struct has a
//! `prototype()` holding the thesis values; [`Spec`] gathers them as one design file does.

mod condition;
mod controller;
mod design;
mod field;
mod fluid;
mod limits;
mod load;
mod motor;
mod requirement;
mod simulation;

pub use condition::{Condition, Setting};
pub use controller::{Controller, GainRule};
pub use design::{ChannelLossModel, Design, FrictionModel};
pub use field::{FieldSpec, suggest};
pub use fluid::Fluid;
pub use limits::Limits;
pub use load::{Aero, Load};
pub use motor::Motor;
pub use requirement::Requirement;
pub use simulation::{Mode, Simulation};

use crate::error::ParamError;
use serde::{Deserialize, Serialize};

/// Everything that defines one design and how it is judged: the sections of a design file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Spec {
    /// `[design]`: geometry and hardware.
    pub design: Design,
    /// `[motor]`.
    pub motor: Motor,
    /// `[fluid]`.
    pub fluid: Fluid,
    /// `[load]`.
    pub load: Load,
    /// `[aero]`: optional aerodynamic surface; when present it sets the hinge-moment slope.
    pub aero: Option<Aero>,
    /// `[requirement]`.
    pub requirement: Requirement,
    /// `[limits]`.
    pub limits: Limits,
    /// `[controller]`.
    pub controller: Controller,
    /// `[simulation]`.
    pub simulation: Simulation,
}

impl Spec {
    /// The thesis prototype with its test load (Table 2-2 slope, sec. 5.4 inertia).
    pub fn prototype() -> Self {
        Self::default()
    }

    /// Names of the numeric sections and their fields (for grid axes and key suggestions).
    pub fn numeric_sections() -> [(&'static str, &'static [FieldSpec]); 7] {
        [
            (Design::SECTION, Design::FIELDS),
            (Motor::SECTION, Motor::FIELDS),
            (Fluid::SECTION, Fluid::FIELDS),
            (Load::SECTION, Load::FIELDS),
            (Aero::SECTION, Aero::FIELDS),
            (Requirement::SECTION, Requirement::FIELDS),
            (Limits::SECTION, Limits::FIELDS),
        ]
    }

    /// Read a numeric field by section and key.
    pub fn get(&self, section: &str, key: &str) -> Option<f64> {
        match section {
            "design" => self.design.get(key),
            "motor" => self.motor.get(key),
            "fluid" => self.fluid.get(key),
            "load" => self.load.get(key),
            "aero" => self.aero.unwrap_or_default().get(key),
            "requirement" => self.requirement.get(key),
            "limits" => self.limits.get(key),
            _ => None,
        }
    }

    /// Set a numeric field by section and key; `false` if there is no such field. Setting an
    /// `[aero]` key switches the aerodynamic load model on.
    pub fn set(&mut self, section: &str, key: &str, value: f64) -> bool {
        match section {
            "design" => self.design.set(key, value),
            "motor" => self.motor.set(key, value),
            "fluid" => self.fluid.set(key, value),
            "load" => self.load.set(key, value),
            "aero" => self
                .aero
                .get_or_insert_with(Aero::prototype)
                .set(key, value),
            "requirement" => self.requirement.set(key, value),
            "limits" => self.limits.set(key, value),
            _ => false,
        }
    }

    /// Check every numeric field's range and the cross-field rules that make a design
    /// meaningful at all (an error, not an infeasibility: e.g. T_min above T_max): the first
    /// error of [`Spec::validate_ranges`], else of [`Spec::validate_relations`].
    pub fn validate(&self) -> Result<(), ParamError> {
        self.validate_ranges()?;
        self.validate_relations()
    }

    /// [`Spec::validate`] for a caller that may already know every range holds: with
    /// `ranges_hold` only [`Spec::validate_relations`] runs, else the whole check. The
    /// caller's knowledge must be exact (e.g. a grid whose fixed keys were checked once and
    /// whose axis values were checked against their fields' ranges; issue 16, round twelve):
    /// then the result is `validate`'s, its first error included.
    pub fn validate_knowing_ranges(&self, ranges_hold: bool) -> Result<(), ParamError> {
        if ranges_hold {
            self.validate_relations()
        } else {
            self.validate()
        }
    }

    /// Check every numeric field of the sections `[design]` … `[limits]` against its
    /// allowed range ([`FieldSpec::check`]), section by section in the order of
    /// [`Spec::numeric_sections`] (`[aero]` only when present), in each the fields in the
    /// order of its `FIELDS`: the first violation is returned.
    pub fn validate_ranges(&self) -> Result<(), ParamError> {
        self.design.validate()?;
        self.motor.validate()?;
        self.fluid.validate()?;
        self.load.validate()?;
        if let Some(a) = &self.aero {
            a.validate()?;
        }
        self.requirement.validate()?;
        self.limits.validate()?;
        Ok(())
    }

    /// The rest of [`Spec::validate`] once [`Spec::validate_ranges`] holds: the cross-field
    /// rules (temperatures, viscosities, kinetic against static friction) and the
    /// `[simulation]` step and duration, the first violation returned. A caller that knows
    /// every range holds (the explorer's grid, whose designs differ from a checked base only
    /// in checked axis values; issue 16, round twelve) checks only these per design: the
    /// result is then [`Spec::validate`]'s.
    pub fn validate_relations(&self) -> Result<(), ParamError> {
        let l = &self.limits;
        if !(l.temperature_min_c <= l.temperature_nominal_c
            && l.temperature_nominal_c <= l.temperature_max_c)
        {
            return Err(ParamError::Inconsistent {
                section: "limits",
                key: "temperature_nominal_c",
                value: l.temperature_nominal_c,
                reason: format!(
                    "must lie between temperature_min_c = {} and temperature_max_c = {}",
                    l.temperature_min_c, l.temperature_max_c
                ),
            });
        }
        let f = &self.fluid;
        // Both are finite here (range-checked by `validate_ranges`).
        if f.viscosity_100c_mm2_per_s >= f.viscosity_40c_mm2_per_s {
            return Err(ParamError::Inconsistent {
                section: "fluid",
                key: "viscosity_100c_mm2_per_s",
                value: f.viscosity_100c_mm2_per_s,
                reason: format!(
                    "must be below viscosity_40c_mm2_per_s = {} (allowed [2, {})): a \
                     viscosity falls with temperature",
                    f.viscosity_40c_mm2_per_s, f.viscosity_40c_mm2_per_s
                ),
            });
        }
        let d = &self.design;
        for (kinetic_key, kinetic, static_key, stat) in [
            (
                "input_kinetic_friction_n",
                d.input_kinetic_friction_n,
                "input_static_friction_n",
                d.input_static_friction_n,
            ),
            (
                "output_kinetic_friction_n",
                d.output_kinetic_friction_n,
                "output_static_friction_n",
                d.output_static_friction_n,
            ),
            (
                "seal_kinetic_friction_n_per_mm",
                d.seal_kinetic_friction_n_per_mm,
                "seal_static_friction_n_per_mm",
                d.seal_static_friction_n_per_mm,
            ),
            (
                "drivetrain_kinetic_torque_mnm",
                d.drivetrain_kinetic_torque_mnm,
                "drivetrain_static_torque_mnm",
                d.drivetrain_static_torque_mnm,
            ),
        ] {
            if kinetic > stat {
                return Err(ParamError::Inconsistent {
                    section: "design",
                    key: kinetic_key,
                    value: kinetic,
                    reason: format!(
                        "kinetic friction must not exceed static friction {static_key} = {stat}"
                    ),
                });
            }
        }
        for (key, v) in [
            ("dt_s", self.simulation.dt_s),
            ("duration_s", self.simulation.duration_s),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0 && v <= 1e4)
            {
                return Err(ParamError::OutOfRange {
                    section: "simulation",
                    key,
                    value: v,
                    range: "(0, 10000]".into(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prototype_validates_and_round_trips_through_toml() {
        let s = Spec::prototype();
        s.validate().unwrap();
        let text = toml::to_string(&s).unwrap();
        let back: Spec = toml::from_str(&text).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn bad_values_name_field_value_and_range() {
        let mut s = Spec::prototype();
        assert!(s.set("design", "lead_mm", -1.0));
        let msg = s.validate().unwrap_err().to_string();
        assert!(
            msg.contains("lead_mm") && msg.contains("-1") && msg.contains("[0.05, 50]"),
            "{msg}"
        );
        s.design.lead_mm = f64::NAN;
        assert!(s.validate().unwrap_err().to_string().contains("finite"));
        s.design.lead_mm = 1.0;
        s.design.motor_gear_teeth = 12.5;
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("whole number")
        );
    }

    /// Knowing the ranges hold skips exactly the range checks: an out-of-range value is
    /// `validate`'s error when the caller does not claim the ranges, and passes unseen when it
    /// (wrongly) does; a cross-field violation is `validate`'s error either way.
    #[test]
    fn knowing_the_ranges_skips_only_the_range_checks() {
        let mut s = Spec::prototype();
        assert!(s.set("design", "lead_mm", -1.0));
        assert_eq!(s.validate_knowing_ranges(false), s.validate());
        assert!(s.validate().is_err());
        assert_eq!(s.validate_knowing_ranges(true), Ok(()));
        let mut s = Spec::prototype();
        s.limits.temperature_nominal_c = s.limits.temperature_max_c + 1.0;
        assert!(s.validate().is_err());
        assert_eq!(s.validate_knowing_ranges(true), s.validate());
        assert_eq!(s.validate_knowing_ranges(false), s.validate());
    }

    #[test]
    fn unknown_keys_are_rejected() {
        let err = toml::from_str::<Spec>("[design]\nlead_m = 1.0\n").unwrap_err();
        assert!(err.to_string().contains("lead_m"), "{err}");
        assert_eq!(
            suggest("lead_m", Design::FIELDS.iter().map(|f| f.key)),
            Some("lead_mm")
        );
    }
}

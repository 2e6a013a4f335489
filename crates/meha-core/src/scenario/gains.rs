//! The gains of a run ([`GainsChoice`], [`resolve_gains`]): explicit, the spec's
//! `[controller]` keys, or the `auto` rule on the design's linearised plant
//! ([`crate::plant::tuning`], docs/MODEL.md "Auto gain rule").

use super::steps::DT_MAX;
use crate::error::{ParamError, SimError};
use crate::params::{GainRule, Mode, Spec};
use crate::plant::linear::DeflectionLoop;
use crate::plant::{self, Gains, Partner, Plant};
use crate::sizing::Sizing;
use serde::{Deserialize, Serialize};

/// How the gains are chosen for a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GainsChoice {
    /// The `auto` rule ([`auto_gains`]).
    Auto,
    /// Explicit gains.
    Explicit(Gains),
}

/// The gains of a run: explicit choice, else the spec's `[controller]` (explicit keys, or
/// `auto`). Explicit gains must be finite and non-negative.
pub fn resolve_gains(
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    choice: Option<&GainsChoice>,
) -> Result<Gains, SimError> {
    resolve_gains_sharing(spec, sizing, mode, choice).map(|(g, _)| g)
}

/// [`resolve_gains`], and when the `auto` rule chose them on this very plant (no operating
/// temperature) the closed-loop deflection response it leaves behind, bitwise
/// [`plant::linear::DeflectionLoop::new`] of the design's plant with those gains: the linear
/// bandwidth then needs no second plant and no second decomposition.
pub fn resolve_gains_sharing(
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    choice: Option<&GainsChoice>,
) -> Result<(Gains, Option<DeflectionLoop>), SimError> {
    resolve_gains_in(spec, sizing, mode, choice, &mut RulePlants::default())
}

/// The `auto` rule's plant of the last design it was asked for (issue 16, round eleven): the
/// plant depends on the design only (`Plant::new` at [`Gains::default`], [`DT_MAX`],
/// [`AUTO_LEVER_RANGE`]; the mode enters the rule through the partner), so a design's modes,
/// which come one after the other in a batch, build it once. A design is the same when its
/// `Spec` and `Sizing` are the same objects (`std::ptr::eq`): the references live as long as
/// the cache, so an address cannot be reused by another design meanwhile.
#[derive(Default)]
pub(crate) struct RulePlants<'a> {
    last: Option<(&'a Spec, &'a Sizing, Result<Plant, SimError>)>,
}

impl<'a> RulePlants<'a> {
    /// `Plant::new(spec, sizing, Gains::default(), DT_MAX, AUTO_LEVER_RANGE)`, bitwise.
    fn plant(&mut self, spec: &'a Spec, sizing: &'a Sizing) -> Result<Plant, SimError> {
        match &self.last {
            Some((s, z, p)) if std::ptr::eq(*s, spec) && std::ptr::eq(*z, sizing) => p.clone(),
            _ => {
                let p = Plant::new(spec, sizing, Gains::default(), DT_MAX, AUTO_LEVER_RANGE);
                self.last = Some((spec, sizing, p.clone()));
                p
            }
        }
    }
}

/// [`resolve_gains_sharing`] taking the `auto` rule's plant from `plants` (a design's modes
/// build it once; bitwise the same gains and response).
pub(crate) fn resolve_gains_in<'a>(
    spec: &'a Spec,
    sizing: &'a Sizing,
    mode: Mode,
    choice: Option<&GainsChoice>,
    plants: &mut RulePlants<'a>,
) -> Result<(Gains, Option<DeflectionLoop>), SimError> {
    let c = &spec.controller;
    let mut shared = None;
    let mut auto = || {
        auto_rule(spec, sizing, mode, plants).map(|(g, l)| {
            shared = l;
            g
        })
    };
    let g = match choice {
        Some(GainsChoice::Auto) => auto()?,
        Some(GainsChoice::Explicit(g)) => *g,
        None => {
            let any = c.kp_position_per_s.is_some()
                || c.kp_speed_v_s_per_rad.is_some()
                || c.ki_speed_v_per_rad.is_some();
            match c.gains {
                Some(GainRule::Explicit) | None if any || c.gains.is_some() => {
                    let need = |v: Option<f64>, key: &'static str| {
                        v.ok_or(SimError::Param(ParamError::Inconsistent {
                            section: "controller",
                            key,
                            value: f64::NAN,
                            reason: "explicit gains need kp_position_per_s, kp_speed_v_s_per_rad and ki_speed_v_per_rad".into(),
                        }))
                    };
                    Gains {
                        kp_position: need(c.kp_position_per_s, "kp_position_per_s")?,
                        ki_position: c.ki_position_per_s2.unwrap_or(0.0),
                        kp_speed: need(c.kp_speed_v_s_per_rad, "kp_speed_v_s_per_rad")?,
                        ki_speed: need(c.ki_speed_v_per_rad, "ki_speed_v_per_rad")?,
                    }
                }
                _ => auto()?,
            }
        }
    };
    for (key, v) in [
        ("kp_position_per_s", g.kp_position),
        ("ki_position_per_s2", g.ki_position),
        ("kp_speed_v_s_per_rad", g.kp_speed),
        ("ki_speed_v_per_rad", g.ki_speed),
    ] {
        if !(v.is_finite() && (0.0..=1e6).contains(&v)) {
            return Err(SimError::Param(ParamError::OutOfRange {
                section: "controller",
                key,
                value: v,
                range: "[0, 1e6]".into(),
            }));
        }
    }
    Ok((g, shared))
}

/// The `auto` gain rule ([`plant::tuning::auto_gains`], docs/MODEL.md) for the design
/// (`spec`, `sizing`) in `mode`: the speed PI from the design's two-inertia model, the
/// largest position gain with phase margin ≥ 45°, gain margin ≥ 6 dB and closed-loop output
/// peak ≤ 1.3 of the linearised loop. Errors: the plant cannot be built (lever geometry).
///
/// The gains belong to the design, not to its operating condition: a design judged at an
/// operating temperature (`[fluid] temperature_c`) keeps the gains tuned at its nominal
/// fluid state (the `[fluid]` values without a temperature), as a controller tuned once
/// would; the supply voltage does not enter the linear model.
pub fn auto_gains(spec: &Spec, sizing: &Sizing, mode: Mode) -> Result<Gains, SimError> {
    auto_rule(spec, sizing, mode, &mut RulePlants::default()).map(|(g, _)| g)
}

/// [`auto_gains`] and, without an operating temperature (then the rule's plant is the
/// design's), the rule's closed-loop deflection response at those gains
/// ([`plant::tuning::auto_rule`]).
fn auto_rule<'a>(
    spec: &'a Spec,
    sizing: &'a Sizing,
    mode: Mode,
    plants: &mut RulePlants<'a>,
) -> Result<(Gains, Option<DeflectionLoop>), SimError> {
    if spec.fluid.temperature_c.is_some() {
        let mut nominal = spec.clone();
        nominal.fluid.temperature_c = None;
        let at_nominal = crate::sizing::size_unchecked(&nominal);
        let plant = Plant::new(
            &nominal,
            &at_nominal,
            Gains::default(),
            DT_MAX,
            AUTO_LEVER_RANGE,
        )?;
        return Ok((plant::tuning::auto_gains(&plant, Partner::of(mode)), None));
    }
    let plant = plants.plant(spec, sizing)?;
    let (g, l) = plant::tuning::auto_rule(&plant, Partner::of(mode));
    Ok((g, Some(l)))
}

/// Lever range of the plant the `auto` rule linearises (rad): the rule reads the fitted
/// lever only at neutral (exact to < 1e-5, docs/MODEL.md); one fixed range makes the gains
/// independent of the scenario. The linear bandwidth's plant
/// ([`super::response::linear_loop`]) uses the same range, so the two share the rule's
/// decomposition.
pub(crate) const AUTO_LEVER_RANGE: f64 = 0.5;

//! The nonlinear closed-loop plant of thesis section 3.12, at fixed step.
//!
//! One concept per file: [`motor`] (eqs. 3-5..3-7, exact current update), [`friction`]
//! (eq. 3-51, Karnopp stick–slip), [`chambers`] (eqs. 3-52..3-56, channel drops, leakage),
//! [`refeed`] (check valves, accumulator, Figs. 3-14/3-15), [`load`] (lever kinematics,
//! output piston and load, eqs. 3-57/3-58), [`controller`] (Fig. 3-10 cascade), [`mode`]
//! (single, active-active, active-damped), [`state`], [`mod@step`] (one fixed step) and
//! [`stability`] (fastest eigenvalue of the linearised plant → largest stable step).
//!
//! [`Plant::new`] takes every derived quantity (areas, volumes, inertias, ratios,
//! resistances, accumulator) from [`Sizing`]; non-derived inputs (motor constants,
//! friction, leakage, supply limits) from [`Spec`].
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` also catches NaN, on purpose

pub mod chambers;
pub mod controller;
pub mod friction;
pub mod load;
pub mod mode;
pub mod motor;
pub mod refeed;
pub mod stability;
pub mod state;
pub mod step;

pub use controller::Gains;
pub use mode::Partner;
pub use state::{Power, State, StepOut};
pub use step::step;

use crate::error::SimError;
use crate::params::Spec;
use crate::sizing::Sizing;
use chambers::Circuit;
use controller::{ControlLimits, ControllerState};
use friction::Stribeck;
use load::{Lever, SurfaceLoad};
use motor::Electrics;
use refeed::Accumulator;

/// Encoder increments per motor revolution (sec. 6.1).
pub const INCREMENTS_PER_REV: f64 = 3000.0;

/// Every constant of the plant for one design, one step size and one set of gains (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant {
    /// Fixed step (s).
    pub dt: f64,
    /// Exact electrical update.
    pub electrics: Electrics,
    /// Motor controller current limit (A).
    pub current_limit: f64,
    /// Speed and voltage limits.
    pub limits: ControlLimits,
    /// Controller gains.
    pub gains: Gains,
    /// Inertia of the motor DOF: J_m + J_g + J_b + J_ip (kg·m²), eqs. 3-8, 3-40..3-42.
    pub inertia_motor: f64,
    /// 1 / `inertia_motor` (1/(kg·m²)).
    pub inv_inertia_motor: f64,
    /// Nut travel per motor radian L/(2π Gr) (m/rad), eqs. 3-45, 3-47.
    pub screw: f64,
    /// Hydraulic circuit.
    pub circuit: Circuit,
    /// Spring accumulator.
    pub accumulator: Accumulator,
    /// Input-piston friction referred to the motor (Nm, s/rad).
    pub friction_motor: Stribeck,
    /// Output-piston friction at the piston (N, s/m).
    pub friction_output: Stribeck,
    /// Bypass path laminar (Pa·s/m³) and quadratic (Pa·s²/m⁶) coefficients.
    pub bypass_r: f64,
    /// See `bypass_r`.
    pub bypass_k: f64,
    /// Surface load and piston mass.
    pub load: SurfaceLoad,
    /// Lever kinematics.
    pub lever: Lever,
    /// Motor angle per metre of output-piston travel A/(2A_ip · screw) (rad/m): θ = x(δ) × this
    /// is the exact volume-continuity map from deflection to motor angle.
    pub motor_per_piston: f64,
    /// Nominal total reduction ratio N (eq. 3-2), for reports only.
    pub reduction_ratio: f64,
    /// Motor speed beyond which the run is declared diverged (rad/s).
    pub omega_bound: f64,
}

impl Plant {
    /// Build the plant of `spec`/`sizing` with `gains`, step `dt` (s) and lever range
    /// `range` (rad: the largest |δ| the run may reach).
    pub fn new(
        spec: &Spec,
        sizing: &Sizing,
        gains: Gains,
        dt: f64,
        range: f64,
    ) -> Result<Self, SimError> {
        let m = &spec.motor;
        let d = &spec.design;
        let screw = sizing.lead_m_per_rad / sizing.gear_ratio;
        let lever = Lever::new(sizing.lever_m, sizing.neutral_length_m, range).ok_or(
            SimError::Diverged {
                t: 0.0,
                state: "lever_geometry",
                value: range,
            },
        )?;
        if !(sizing.load_inertia_kg_m2 + sizing.output_piston_mass_kg > 0.0) {
            return Err(SimError::Param(crate::error::ParamError::Inconsistent {
                section: "load",
                key: "inertia_kg_m2",
                value: sizing.load_inertia_kg_m2,
                reason: "the lever needs inertia: load inertia or output-piston mass must be > 0"
                    .into(),
            }));
        }
        let inv_vs = 1.0 / d.stribeck_velocity_m_per_s;
        let input = Stribeck {
            fs: d.input_static_friction_n,
            fc: d.input_kinetic_friction_n,
            inv_vs,
        };
        Ok(Self {
            dt,
            electrics: Electrics::new(
                m.resistance_ohm,
                m.inductance_h,
                m.torque_constant_nm_per_a,
                m.back_emf_v_s_per_rad,
                dt,
            ),
            current_limit: spec.limits.current_limit_a,
            limits: ControlLimits {
                speed: sizing.motor_speed_limit_rad_per_s,
                voltage: spec.limits.supply_voltage_v,
            },
            gains,
            inertia_motor: m.inertia_kg_m2
                + sizing.inertia_gear_train_kg_m2
                + sizing.inertia_ballscrew_kg_m2
                + sizing.inertia_input_pistons_kg_m2,
            inv_inertia_motor: 1.0
                / (m.inertia_kg_m2
                    + sizing.inertia_gear_train_kg_m2
                    + sizing.inertia_ballscrew_kg_m2
                    + sizing.inertia_input_pistons_kg_m2),
            screw,
            circuit: Circuit {
                side_volume: sizing.side_volume_m3,
                bulk_modulus: spec.fluid.bulk_modulus_pa,
                area_input: sizing.area_input_side_m2,
                area_output: sizing.area_output_m2,
                channel_r: sizing.channel_resistance_pa_s_per_m3,
                channel_k: sizing.channel_quadratic_pa_s2_per_m6,
                internal_leakage: d.internal_leakage_m3_per_pa_s,
                external_leakage: d.external_leakage_m3_per_pa_s,
            },
            accumulator: Accumulator::new(
                sizing.accumulator_area_m2,
                sizing.accumulator_spring_n_per_m,
            ),
            friction_motor: input.scaled(screw, screw),
            friction_output: Stribeck {
                fs: d.output_static_friction_n,
                fc: d.output_kinetic_friction_n,
                inv_vs,
            },
            bypass_r: sizing.bypass_resistance_pa_s_per_m3,
            bypass_k: sizing.bypass_quadratic_pa_s2_per_m6,
            load: SurfaceLoad {
                inertia: sizing.load_inertia_kg_m2,
                hinge_slope: sizing.hinge_moment_slope_nm_per_rad,
                piston_mass: sizing.output_piston_mass_kg,
            },
            lever,
            motor_per_piston: sizing.area_output_m2 / (sizing.area_input_side_m2 * screw),
            reduction_ratio: sizing.reduction_ratio_nominal,
            omega_bound: 20.0
                * sizing
                    .motor_no_load_speed_rad_per_s
                    .max(sizing.motor_speed_limit_rad_per_s),
        })
    }

    /// Total inertia seen by one motor (kg·m²): motor DOF plus its share of the load and
    /// the output pistons reflected through the nominal N, for the `auto` gain rule.
    pub fn reflected_inertia(spec: &Spec, sizing: &Sizing, partner: Partner) -> f64 {
        let n = sizing.reduction_ratio_nominal;
        let lever_j = sizing.load_inertia_kg_m2
            + partner.pistons() * sizing.output_piston_mass_kg * sizing.lever_m * sizing.lever_m;
        spec.motor.inertia_kg_m2
            + sizing.inertia_gear_train_kg_m2
            + sizing.inertia_ballscrew_kg_m2
            + sizing.inertia_input_pistons_kg_m2
            + lever_j / partner.active() / (n * n)
    }

    /// Motor angle of deflection δ (rad) by exact volume continuity (rigid fluid).
    #[inline]
    pub fn motor_angle(&self, delta: f64) -> f64 {
        self.lever.position(delta) * self.motor_per_piston
    }

    /// Deflection of motor angle θ (rad): the inverse of [`Plant::motor_angle`] (Newton).
    pub fn deflection_of(&self, theta: f64) -> f64 {
        let mut d = theta / self.reduction_ratio;
        for _ in 0..50 {
            let (x, a, _) = self.lever.eval(d);
            let step = (x * self.motor_per_piston - theta) / (a * self.motor_per_piston);
            d -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        d
    }

    /// A state at rest at deflection `delta0` (rad) holding lever torque `torque` (Nm) by
    /// pressure: the low side at the accumulator pressure, the high side above it by
    /// torque/(n A a); the motor at the matching angle, its controller integrator preset to the
    /// holding voltage. `acc_compression` is the accumulator spring compression (m).
    pub fn state_at_rest(
        &self,
        delta0: f64,
        torque: f64,
        partner: Partner,
        acc_compression: f64,
    ) -> State {
        let (_, arm, arm_d) = self.lever.eval(delta0);
        let c = &self.circuit;
        let dp = torque / (partner.active() * c.area_output * arm);
        let p_acc = self.accumulator.pressure(acc_compression);
        let (p_a, p_b) = if dp >= 0.0 {
            (p_acc + dp, p_acc)
        } else {
            (p_acc, p_acc - dp)
        };
        let i0 = self.screw * c.area_input * dp / self.electrics.torque_constant;
        State {
            t: 0.0,
            theta: self.motor_angle(delta0),
            omega: 0.0,
            motor_stuck: true,
            current: i0,
            p_a,
            p_b,
            acc_compression,
            delta: delta0,
            delta_rate: 0.0,
            lever_stuck: true,
            arm,
            arm_d,
            ctrl: ControllerState {
                int_position: 0.0,
                int_speed: self.electrics.resistance * i0,
            },
            partner,
        }
    }
}

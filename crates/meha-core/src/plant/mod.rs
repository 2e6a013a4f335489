//! The nonlinear closed-loop plant of thesis section 3.12, at fixed step.
//!
//! One concept per file: [`motor`] (eqs. 3-5..3-7, exact current update), [`friction`]
//! (eq. 3-51, Karnopp stick–slip), [`seals`] (friction per seal and drivetrain, issue 15),
//! [`chambers`] (eqs. 3-52..3-56, channel drops, leakage),
//! [`refeed`] (check valves, accumulator, Figs. 3-14/3-15), [`load`] (lever kinematics,
//! output piston and load, eqs. 3-57/3-58), [`controller`] (Fig. 3-10 cascade), [`mode`]
//! (single, active-active, active-damped), [`state`], [`mod@step`] (one fixed step),
//! [`linear`] (the plant linearised at neutral: eigenvalues, margins, frequency response),
//! [`tuning`] (the `auto` gain rule) and [`stability`] (fastest eigenvalue of the
//! linearised plant → largest stable step).
//!
//! [`Plant::new`] takes every derived quantity (areas, volumes, inertias, ratios,
//! resistances, accumulator, and the fluid state: bulk modulus and leakage at the operating
//! temperature) from [`Sizing`]; non-derived inputs (motor constants, friction, supply
//! limits) from [`Spec`].
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` also catches NaN, on purpose

pub mod chambers;
pub mod controller;
pub mod friction;
pub mod linear;
pub mod load;
pub mod mode;
pub mod motor;
pub mod refeed;
pub mod seals;
pub mod stability;
pub mod state;
pub mod step;
pub mod tuning;

pub use controller::Gains;
pub use mode::{Partner, Roles};
pub use state::{Power, State, StepOut};

pub use step::step;

use crate::error::SimError;
use crate::lanes::{Pack, Real};
use crate::params::Spec;
use crate::sizing::Sizing;
use chambers::Circuit;
use controller::{ControlLimits, ControllerState};
use load::{Lever, SurfaceLoad};
use motor::Electrics;
use refeed::Accumulator;
use seals::SealFriction;

/// Encoder increments per motor revolution (sec. 6.1).
pub const INCREMENTS_PER_REV: f64 = 3000.0;

/// Every constant of the plant for one design, one step size and one set of gains (SI);
/// `R` is `f64`, or lanes of several designs advanced in lockstep ([`crate::lanes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plant<R: Real = f64> {
    /// Fixed step (s).
    pub dt: R,
    /// Exact electrical update.
    pub electrics: Electrics<R>,
    /// Motor controller current limit (A).
    pub current_limit: R,
    /// Speed and voltage limits.
    pub limits: ControlLimits<R>,
    /// Controller gains.
    pub gains: Gains<R>,
    /// Inertia of the motor DOF: J_m + J_g + J_b + J_ip (kg·m²), eqs. 3-8, 3-40..3-42.
    pub inertia_motor: R,
    /// 1 / `inertia_motor` (1/(kg·m²)).
    pub inv_inertia_motor: R,
    /// Nut travel per motor radian L/(2π Gr) (m/rad), eqs. 3-45, 3-47.
    pub screw: R,
    /// Hydraulic circuit.
    pub circuit: Circuit<R>,
    /// Spring accumulator.
    pub accumulator: Accumulator<R>,
    /// Input-piston seals and drivetrain friction referred to the motor (Nm, s/rad), on the
    /// input chambers' pressures.
    pub friction_motor: SealFriction<R>,
    /// One output piston's friction (piston and rod seals) at the piston (N, s/m).
    pub friction_output: SealFriction<R>,
    /// Designed input stroke: the nut's end stop |x_ip| (m), `Sizing::input_stroke_m`.
    pub input_stroke: R,
    /// Designed output stroke: the output piston's end stop |x| (m), `Sizing::output_stroke_m`.
    pub output_stroke: R,
    /// Bypass path laminar (Pa·s/m³) and quadratic (Pa·s²/m⁶) coefficients.
    pub bypass_r: R,
    /// See `bypass_r`.
    pub bypass_k: R,
    /// Surface load and piston mass.
    pub load: SurfaceLoad<R>,
    /// Lever kinematics.
    pub lever: Lever<R>,
    /// Motor angle per metre of output-piston travel A/(2A_ip · screw) (rad/m): θ = x(δ) × this
    /// is the exact volume-continuity map from deflection to motor angle.
    pub motor_per_piston: R,
    /// Nominal total reduction ratio N (eq. 3-2), for reports only.
    pub reduction_ratio: R,
    /// Motor speed beyond which the run is declared diverged (rad/s).
    pub omega_bound: R,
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
        let inertia_motor = Self::motor_dof_inertia(spec, sizing);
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
            inertia_motor,
            inv_inertia_motor: 1.0 / inertia_motor,
            screw,
            circuit: Circuit {
                side_volume: sizing.side_volume_m3,
                bulk_modulus: sizing.bulk_modulus_pa,
                area_input: sizing.area_input_side_m2,
                area_output: sizing.area_output_m2,
                channel_r: sizing.channel_resistance_pa_s_per_m3,
                channel_k: sizing.channel_quadratic_pa_s2_per_m6,
                internal_leakage: sizing.internal_leakage_m3_per_pa_s,
                external_leakage: sizing.external_leakage_m3_per_pa_s,
            },
            accumulator: Accumulator::new(
                sizing.accumulator_area_m2,
                sizing.accumulator_spring_n_per_m,
            ),
            friction_motor: seals::motor(d, screw, sizing.gear_ratio),
            friction_output: seals::output(d),
            input_stroke: sizing.input_stroke_m,
            output_stroke: sizing.output_stroke_m,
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

    /// Inertia of the motor DOF: J_m + J_g + J_b + J_ip (kg·m²), eqs. 3-8, 3-40..3-42.
    fn motor_dof_inertia(spec: &Spec, sizing: &Sizing) -> f64 {
        spec.motor.inertia_kg_m2
            + sizing.inertia_gear_train_kg_m2
            + sizing.inertia_ballscrew_kg_m2
            + sizing.inertia_input_pistons_kg_m2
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
            roles: Roles::of(partner),
        }
    }
}

/// Energy stored in the plant's state for one active MEHA (J), the terms an energy budget of
/// a non-periodic run must book besides the losses (`scenario::Energy`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stored {
    /// Kinetic: motor DOF ½ J ω² plus the lever DOF ½ (I + n M a²) δ̇² per active MEHA.
    pub kinetic: f64,
    /// Magnetic: ½ L I².
    pub magnetic: f64,
    /// Compressed fluid of both sides: Σ V p²/(2B) (linear compressibility, p over ambient).
    pub hydraulic: f64,
    /// Accumulator spring ½ k x².
    pub accumulator: f64,
}

impl Plant {
    /// The same plant advanced with step `dt` (s): the step and the electrics' exact
    /// zero-order-hold factors, which depend on it (eqs. 3-5..3-7); every other block is the
    /// same. `spec` is the one this plant was built from.
    #[must_use]
    pub fn with_step(&self, spec: &Spec, dt: f64) -> Self {
        let m = &spec.motor;
        Self {
            dt,
            electrics: Electrics::new(
                m.resistance_ohm,
                m.inductance_h,
                m.torque_constant_nm_per_a,
                m.back_emf_v_s_per_rad,
                dt,
            ),
            ..*self
        }
    }

    /// The energy stored in state `s` (J), per active MEHA.
    pub fn stored_energy(&self, s: &State) -> Stored {
        let c = &self.circuit;
        let n_act = s.roles.active;
        let j_lever = self.load.inertia + s.roles.pistons * self.load.piston_mass * s.arm * s.arm;
        let (va, vb) = c.volumes(self.lever.position(s.delta), self.screw * s.theta);
        Stored {
            kinetic: 0.5 * self.inertia_motor * s.omega * s.omega
                + 0.5 * j_lever * s.delta_rate * s.delta_rate / n_act,
            magnetic: 0.5 * self.electrics.inductance * s.current * s.current,
            hydraulic: 0.5 * (va * s.p_a * s.p_a + vb * s.p_b * s.p_b) / c.bulk_modulus,
            accumulator: 0.5 * self.accumulator.spring * s.acc_compression * s.acc_compression,
        }
    }
}

impl<R: Real> Plant<R> {
    /// Motor angle of deflection δ (rad) by exact volume continuity (rigid fluid).
    #[inline(always)]
    pub fn motor_angle(&self, delta: R) -> R {
        self.lever.position(delta) * self.motor_per_piston
    }
}

impl<L: Real> Plant<L> {
    /// The plants of `K::N` designs as lanes of kind `k`.
    pub fn lanes<K: Pack<L = L>>(k: K, p: &[&Plant]) -> Self {
        Self {
            dt: k.gather(p, |p| p.dt),
            electrics: Electrics {
                resistance: k.gather(p, |p| p.electrics.resistance),
                inductance: k.gather(p, |p| p.electrics.inductance),
                conductance: k.gather(p, |p| p.electrics.conductance),
                torque_constant: k.gather(p, |p| p.electrics.torque_constant),
                back_emf: k.gather(p, |p| p.electrics.back_emf),
                decay: k.gather(p, |p| p.electrics.decay),
                mean_weight: k.gather(p, |p| p.electrics.mean_weight),
                sq_cross: k.gather(p, |p| p.electrics.sq_cross),
                sq_square: k.gather(p, |p| p.electrics.sq_square),
            },
            current_limit: k.gather(p, |p| p.current_limit),
            limits: ControlLimits {
                speed: k.gather(p, |p| p.limits.speed),
                voltage: k.gather(p, |p| p.limits.voltage),
            },
            gains: Gains {
                kp_position: k.gather(p, |p| p.gains.kp_position),
                ki_position: k.gather(p, |p| p.gains.ki_position),
                kp_speed: k.gather(p, |p| p.gains.kp_speed),
                ki_speed: k.gather(p, |p| p.gains.ki_speed),
            },
            inertia_motor: k.gather(p, |p| p.inertia_motor),
            inv_inertia_motor: k.gather(p, |p| p.inv_inertia_motor),
            screw: k.gather(p, |p| p.screw),
            circuit: Circuit {
                side_volume: k.gather(p, |p| p.circuit.side_volume),
                bulk_modulus: k.gather(p, |p| p.circuit.bulk_modulus),
                area_input: k.gather(p, |p| p.circuit.area_input),
                area_output: k.gather(p, |p| p.circuit.area_output),
                channel_r: k.gather(p, |p| p.circuit.channel_r),
                channel_k: k.gather(p, |p| p.circuit.channel_k),
                internal_leakage: k.gather(p, |p| p.circuit.internal_leakage),
                external_leakage: k.gather(p, |p| p.circuit.external_leakage),
            },
            accumulator: Accumulator {
                area: k.gather(p, |p| p.accumulator.area),
                spring: k.gather(p, |p| p.accumulator.spring),
                pressure_per_m: k.gather(p, |p| p.accumulator.pressure_per_m),
                inv_area: k.gather(p, |p| p.accumulator.inv_area),
            },
            friction_motor: SealFriction::lanes(
                k,
                &p.iter().map(|p| &p.friction_motor).collect::<Vec<_>>(),
            ),
            friction_output: SealFriction::lanes(
                k,
                &p.iter().map(|p| &p.friction_output).collect::<Vec<_>>(),
            ),
            input_stroke: k.gather(p, |p| p.input_stroke),
            output_stroke: k.gather(p, |p| p.output_stroke),
            bypass_r: k.gather(p, |p| p.bypass_r),
            bypass_k: k.gather(p, |p| p.bypass_k),
            load: SurfaceLoad {
                inertia: k.gather(p, |p| p.load.inertia),
                hinge_slope: k.gather(p, |p| p.load.hinge_slope),
                piston_mass: k.gather(p, |p| p.load.piston_mass),
            },
            lever: Lever::lanes(k, &p.iter().map(|p| &p.lever).collect::<Vec<_>>()),
            motor_per_piston: k.gather(p, |p| p.motor_per_piston),
            reduction_ratio: k.gather(p, |p| p.reduction_ratio),
            omega_bound: k.gather(p, |p| p.omega_bound),
        }
    }
}

impl<L: Real> State<L> {
    /// The states of `K::N` runs as lanes of kind `k`.
    pub fn lanes<K: Pack<L = L>>(k: K, s: &[&State]) -> Self {
        Self {
            t: k.gather(s, |s| s.t),
            theta: k.gather(s, |s| s.theta),
            omega: k.gather(s, |s| s.omega),
            motor_stuck: k.gather_mask(s, |s| s.motor_stuck),
            current: k.gather(s, |s| s.current),
            p_a: k.gather(s, |s| s.p_a),
            p_b: k.gather(s, |s| s.p_b),
            acc_compression: k.gather(s, |s| s.acc_compression),
            delta: k.gather(s, |s| s.delta),
            delta_rate: k.gather(s, |s| s.delta_rate),
            lever_stuck: k.gather_mask(s, |s| s.lever_stuck),
            arm: k.gather(s, |s| s.arm),
            arm_d: k.gather(s, |s| s.arm_d),
            ctrl: ControllerState {
                int_position: k.gather(s, |s| s.ctrl.int_position),
                int_speed: k.gather(s, |s| s.ctrl.int_speed),
            },
            roles: Roles {
                active: k.gather(s, |s| s.roles.active),
                pistons: k.gather(s, |s| s.roles.pistons),
                damped: k.gather_mask(s, |s| s.roles.damped),
            },
        }
    }

    /// Lane `i` as a scalar state.
    pub fn lane<K: Pack<L = L>>(&self, i: usize) -> State {
        let f = |x: L| K::lane(x, i);
        let b = |m: L::Mask| K::lane_mask(m, i);
        State {
            t: f(self.t),
            theta: f(self.theta),
            omega: f(self.omega),
            motor_stuck: b(self.motor_stuck),
            current: f(self.current),
            p_a: f(self.p_a),
            p_b: f(self.p_b),
            acc_compression: f(self.acc_compression),
            delta: f(self.delta),
            delta_rate: f(self.delta_rate),
            lever_stuck: b(self.lever_stuck),
            arm: f(self.arm),
            arm_d: f(self.arm_d),
            ctrl: ControllerState {
                int_position: f(self.ctrl.int_position),
                int_speed: f(self.ctrl.int_speed),
            },
            roles: Roles {
                active: f(self.roles.active),
                pistons: f(self.roles.pistons),
                damped: b(self.roles.damped),
            },
        }
    }
}

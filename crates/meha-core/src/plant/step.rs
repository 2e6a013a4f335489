//! One fixed step of the closed-loop plant: a pure function of (&Plant, &mut State, command).
//!
//! Scheme (docs/MODEL.md): controller sample at the motor speed predicted at mid-step → exact
//! electrical update (zero-order-hold voltage) → semi-implicit (symplectic) Euler of the two
//! mechanical DOFs with Karnopp friction (the motor's kinetic friction at the predicted speed,
//! a breakaway's at the kick's mean speed), forces from the pressures at the start of the step
//! → pressures from the flows of the *new* velocities → check valves and accumulator. No
//! allocation, no `dyn`.
//!
//! Written once for `f64` and for lanes ([`crate::lanes`]): [`advance`] is branch-free and
//! reports where a divergence check failed as a mask ([`Checks::after`] gives the checks
//! themselves); [`step`] is the scalar step that turns the first failed check into a
//! [`SimError::Diverged`].
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use super::Plant;
use super::chambers::channel_drop;
use super::friction::{Stribeck, karnopp, karnopp_at};
use super::refeed::Accumulator;
use super::seals::SealFriction;
use super::state::{Power, State, StepOut};
use crate::error::SimError;
use crate::lanes::Real;

/// Pressure above which the state is declared diverged (Pa): far above any seal rating.
pub const PRESSURE_BOUND: f64 = 1e9;

/// The divergence checks of one step, in the order the scalar step reports them: each mask
/// is set where the check failed (NaN fails every check). [`advance`] reports only their
/// union; [`Checks::after`] forms them from the state after the step, where one failed.
#[derive(Debug, Clone, Copy)]
pub struct Checks<R: Real> {
    /// |δ| left the lever's fitted range (value: `State::delta`, at the step's start time).
    pub deflection: R::Mask,
    /// A piston reached its end stop: |x_ip| > the designed input stroke or |x| > the designed
    /// output stroke (values: the nut or output-piston position, at the step's end time).
    pub stroke: R::Mask,
    /// The nut position x_ip and output-piston displacement x (m) of the check.
    pub x_nut: R,
    /// See `x_nut`.
    pub x_out: R,
    /// The nut's end stop failed (else the output piston's), where `stroke` is set.
    pub stroke_input: R::Mask,
    /// A chamber volume is not positive: a piston beyond the end of its chamber (value:
    /// min(V_A, V_B), at the step's start time).
    pub volume: R::Mask,
    /// The chamber volumes (m³) of the check.
    pub va: R,
    /// See `va`.
    pub vb: R,
    /// A chamber pressure is not below [`PRESSURE_BOUND`] (values: `State::p_a`/`p_b`).
    pub pressure: R::Mask,
    /// |ω| is not below `Plant::omega_bound` (value: `State::omega`).
    pub speed: R::Mask,
}

impl<R: Real> Checks<R> {
    /// Lanes where any check failed.
    #[inline(always)]
    pub fn failed(&self) -> R::Mask {
        self.deflection | self.stroke | self.volume | self.pressure | self.speed
    }

    /// The checks of the state `s` after a step of `p`: the step's own operations on the
    /// same values (the nut and output-piston positions and the volumes recomputed from the
    /// new θ and δ), so the same bits, and `failed()` is the mask [`advance`] reported.
    ///
    /// Why recomputed (issue 16, round thirteen, docs/MODEL.md "Integrator and step size"):
    /// the step returned all of them, ten lane values formed before the chambers' update and
    /// read only where a lane failed, so every lane step kept them to its end and stored
    /// them to the stack; it now returns their union, formed as they are checked.
    #[inline(always)]
    pub fn after(p: &Plant<R>, s: &State<R>) -> Self {
        let (x, _, _) = p.lever.eval(s.delta);
        let x_nut = p.screw * s.theta;
        let (va, vb) = p.circuit.volumes(x, x_nut);
        let (stroke, stroke_input) = stroke_out(p, x_nut, x);
        Self {
            deflection: deflection_out(p, s.delta),
            stroke,
            x_nut,
            x_out: x,
            stroke_input,
            volume: volume_out(va, vb),
            va,
            vb,
            pressure: pressure_out(s.p_a, s.p_b),
            speed: speed_out(p, s.omega),
        }
    }
}

/// |δ| out of the lever's fitted range (or NaN).
#[inline(always)]
fn deflection_out<R: Real>(p: &Plant<R>, delta: R) -> R::Mask {
    !delta.abs().lt(p.lever.range)
}

/// A piston at its end stop, the designed strokes (`!(|x| <= stroke)` also catches NaN):
/// (either, the nut's).
#[inline(always)]
fn stroke_out<R: Real>(p: &Plant<R>, x_nut: R, x: R) -> (R::Mask, R::Mask) {
    let nut_out = !x_nut.abs().le(p.input_stroke);
    (nut_out | !x.abs().le(p.output_stroke), nut_out)
}

/// A chamber volume not positive.
#[inline(always)]
fn volume_out<R: Real>(va: R, vb: R) -> R::Mask {
    !(va.gt(va.lit(0.0)) & vb.gt(va.lit(0.0)))
}

/// A chamber pressure not below [`PRESSURE_BOUND`].
#[inline(always)]
fn pressure_out<R: Real>(pa: R, pb: R) -> R::Mask {
    let bound = pa.lit(PRESSURE_BOUND);
    !(pa.lt(bound) & pb.lt(bound))
}

/// |ω| not below `Plant::omega_bound`.
#[inline(always)]
fn speed_out<R: Real>(p: &Plant<R>, omega: R) -> R::Mask {
    !omega.abs().lt(p.omega_bound)
}

impl Checks<f64> {
    /// The first failed check as the error the scalar step returns; `t0` is the step's start
    /// time, `s` the state after the step.
    #[cold]
    #[inline(never)]
    pub fn error(&self, t0: f64, s: &State) -> Option<SimError> {
        let (t, state, value) = if self.deflection {
            (t0, "deflection_rad", s.delta)
        } else if self.stroke {
            // A piston at its end stop: the design's stroke is exceeded (docs/MODEL.md).
            if self.stroke_input {
                (s.t, "input_stroke_m", self.x_nut)
            } else {
                (s.t, "output_stroke_m", self.x_out)
            }
        } else if self.volume {
            // A piston beyond the end of its chamber: the design's stroke is exceeded.
            (t0, "chamber_volume_m3", self.va.min(self.vb))
        } else if self.pressure {
            if s.p_a < PRESSURE_BOUND {
                (s.t, "p_b_pa", s.p_b)
            } else {
                (s.t, "p_a_pa", s.p_a)
            }
        } else if self.speed {
            (s.t, "motor_speed_rad_per_s", s.omega)
        } else {
            return None;
        };
        Some(SimError::Diverged { t, state, value })
    }
}

/// The motor's Stribeck curve at side pressures `sides` = |p₁| + |p₂| (Pa): bitwise
/// `p.friction_motor.at(sides, 0)`, without its across term. The motor's seals hold the
/// sides only (`seals::motor` sets `per_pa_across` = +0), so that term is the fused
/// `+0 × 0 + F` = F for every F but −0. The fused multiply–add it saves sat on the step's
/// loop-carried chain (pressures → motor friction → mid-step speed → current → speed →
/// volumes → pressures, docs/MODEL.md "Integrator and step size").
#[inline(always)]
fn motor_friction<R: Real>(f: &SealFriction<R>, sides: R) -> Stribeck<R> {
    Stribeck {
        fs: f.per_pa_sides.mul_add(sides, f.base.fs),
        fc: f.per_pa_sides.mul_add(sides, f.base.fc),
        inv_vs: f.base.inv_vs,
    }
}

/// Advance `s` by one step `plant.dt` towards motor-angle command `theta_cmd` (rad).
// Measured (issue 6): inlined into the run loop, 0.43 ms per prototype `tracking` against
// 0.50–0.53 ms as a call (unused energy-budget terms are dropped, the loop is scheduled whole).
#[allow(clippy::inline_always)]
#[inline(always)]
pub fn step(p: &Plant, s: &mut State, theta_cmd: f64) -> Result<StepOut, SimError> {
    step_kicked(p, s, theta_cmd, p.dt)
}

/// [`step`] with the velocities' update spanning `kick` (s) instead of the step
/// ([`advance_kicked`]): `plant.dt / 2` for the first step from a state given at one instant,
/// the mean of the two steps where the step size changes.
#[allow(clippy::inline_always)]
#[inline(always)]
pub fn step_kicked(
    p: &Plant,
    s: &mut State,
    theta_cmd: f64,
    kick: f64,
) -> Result<StepOut, SimError> {
    let t0 = s.t;
    let (out, failed) = advance_kicked(p, s, theta_cmd, kick);
    if failed {
        Err(Checks::after(p, s)
            .error(t0, s)
            .expect("a failed check is an error"))
    } else {
        Ok(out)
    }
}

/// [`step`] for `f64` or lanes, branch-free: the new state, what the step reports, and the
/// mask of the lanes where a divergence check failed (a lane that failed one holds
/// meaningless values from then on; [`Checks::after`] says which check and with what value).
#[allow(clippy::inline_always)]
#[inline(always)]
pub fn advance<R: Real>(p: &Plant<R>, s: &mut State<R>, theta_cmd: R) -> (StepOut<R>, R::Mask) {
    advance_kicked(p, s, theta_cmd, p.dt)
}

/// [`advance`] with the velocity update (the "kick" of the two mechanical DOFs' momentum
/// equations, eqs. 3-8/3-46 and 3-57/3-58) spanning `kick` (s) instead of `plant.dt`; every
/// other update (positions, pressures, electrics, controller) spans `plant.dt`.
///
/// Why (issue 16, docs/MODEL.md "Integrator and step size", round seven): the semi-implicit
/// Euler of the step is the leapfrog (Störmer–Verlet) scheme with the velocities at the
/// middle of the steps, so a velocity update spans from the middle of the last step to the
/// middle of this one. From a state given at one instant (the run's start at rest) the first
/// update spans half a step, `kick` = dt/2; where the step changes from dt₁ to dt₂ (the
/// transient's step to the window's) it spans (dt₁ + dt₂)/2. With `kick` = dt there the
/// scheme starts from a velocity half a step off, an O(dt) error that the check valves (a
/// peak detector) keep: the lever of a crest start moved 45 % too far in its first 0.2 ms at
/// 1e-4 s, the side it unloads was refed 5 % more, and the window's mean pressure inherited
/// it (the minimum pressure of the lever-35/piston-5 design, active-damped, +0.45 %).
#[allow(clippy::inline_always)]
#[inline(always)]
pub fn advance_kicked<R: Real>(
    p: &Plant<R>,
    s: &mut State<R>,
    theta_cmd: R,
    kick: R,
) -> (StepOut<R>, R::Mask) {
    let dt = p.dt;
    let c = &p.circuit;
    let zero = dt.lit(0.0);
    let half = dt.lit(0.5);
    let two = dt.lit(2.0);
    let n_act = s.roles.active;
    let n_p = s.roles.pistons;
    let damped = s.roles.damped;

    // Motor DOF (eqs. 3-8, 3-45..3-50): rotor + gear train + ballscrew + input pistons, its
    // forces from the state at the start of the step.
    let v_nut = p.screw * s.omega; // eqs. 3-45, 3-47 (lead per radian)
    let q_in = c.area_input * v_nut; // eq. 3-49
    let drop_c = channel_drop(c.channel_r, c.channel_k, q_in);
    let f_nut = c.area_input * two.mul_add(drop_c, s.p_a - s.p_b); // eq. 3-50 + channel drops
    let nut_torque = p.screw * f_nut; // eq. 3-48
    // Input seals hold their own chambers' pressures (node ± channel drop), docs/MODEL.md.
    let fr_motor = motor_friction(
        &p.friction_motor,
        (s.p_a + drop_c).abs() + (s.p_b - drop_c).abs(),
    );
    let fr_sliding = fr_motor.magnitude_where(s.omega, !s.motor_stuck); // eq. 3-51

    // The motor speed predicted at mid-step, what the held voltage acts on (issue 16,
    // docs/MODEL.md "Integrator and step size"): ω + dt/2 × the acceleration at the start of
    // the step (eqs. 3-6, 3-46, 3-48, 3-51 with the current, pressures and kinetic friction
    // there; no extra plant evaluation), at rest while stuck and not past rest (friction
    // stops a reversal). The speed PI and the back-EMF sampled at the step's start instead
    // act dt/2 late: 0.55–0.84 % on peak currents at 1e-4 s.
    let accel = (p.electrics.torque_constant.mul_add(s.current, -nut_torque)
        - fr_sliding.copysign(s.omega))
        * p.inv_inertia_motor;
    let predicted = (half * dt).mul_add(accel, s.omega);
    let omega_mid = R::select(
        s.motor_stuck | (predicted * s.omega).lt(zero),
        zero,
        predicted,
    );
    // The kinetic friction the kick applies (eq. 3-51) at that predicted speed, not at the
    // stored one (issue 16, round eight, docs/MODEL.md "Integrator and step size"): the
    // leapfrog's stored velocity is the last step's mid-step value, half a step before the
    // instant the pressures and the current are at, and ω + dt/2 × ω̇₀ is the speed there
    // (the same prediction; the step's other forces, the pressures', act at that instant).
    // At the stored speed the Stribeck drop after a breakaway came half a step late (fixed
    // 1.5e-4 s against 5e-6 s, the stick–slip peak of the input pressures of lead 2 mm /
    // gear 1, single: +0.63 % → +0.52 %, and < 0.3 % with the breakaway below).
    let fr_kick = fr_motor.magnitude_where(omega_mid, !s.motor_stuck);

    // Controller (Fig. 3-10) and electrics (eqs. 3-5..3-7) at the predicted speed.
    let (w_cmd, v_dem, v_sat) = s.ctrl.output(
        &p.gains.sampled(half * dt),
        &p.limits,
        theta_cmd,
        s.theta,
        omega_mid,
    );
    let el = p
        .electrics
        .step(s.current, v_dem, omega_mid, p.current_limit);
    let saturated = v_sat | el.current_limited;
    s.ctrl.integrate(
        &p.gains, &p.limits, theta_cmd, s.theta, omega_mid, w_cmd, el.voltage, saturated, dt,
    );

    // The motor torque (eq. 3-6) less the nut's (eqs. 3-46, 3-48), fused: the mean current
    // is on the step's chain.
    let drive_m = p
        .electrics
        .torque_constant
        .mul_add(el.mean_current, -nut_torque);
    let (omega1, m_stuck, t_fr_in) = karnopp_at(
        &fr_motor,
        fr_kick,
        s.omega,
        s.motor_stuck,
        drive_m,
        kick * p.inv_inertia_motor,
    );
    // Breakaway (issue 16, round eight): a kick from rest applies the Stribeck friction
    // (eq. 3-51) at its mean speed ω₁/2 (ω₁ predicted with F_s, Karnopp's value at rest),
    // instead of F_s for the whole kick, which held the motor back as if the breakaway came
    // later (the crest start's breakaway sets the check valves' pump-up of the transient:
    // the minimum pressure of lever 35 / piston 5, active-damped, +0.56 % → +0.39 % off the
    // run at 5e-6 s with a 1.5e-4 s transient). Capped at F_s, so a kick from rest never
    // reverses. Only where a lane breaks away.
    let broke = s.motor_stuck & !m_stuck;
    let (omega1, t_fr_in) = if R::any(broke) {
        let fr = -fr_motor
            .magnitude(half * omega1)
            .min(fr_motor.fs)
            .copysign(drive_m);
        (
            R::select(broke, kick * p.inv_inertia_motor * (drive_m + fr), omega1),
            R::select(broke, fr, t_fr_in),
        )
    } else {
        (omega1, t_fr_in)
    };

    // Lever DOF (eqs. 3-57, 3-58 with the exact moment arm a = dx/dδ).
    let (arm, arm_d) = (s.arm, s.arm_d); // lever at δ, evaluated at the end of the last step
    let ld = &p.load;
    let m_arm = n_p * ld.piston_mass * arm;
    let j_lever = m_arm.mul_add(arm, ld.inertia);
    let v_out = arm * s.delta_rate;
    // Eq. 3-57: the pressures' moment (on the step's chain) enters last, by one fused
    // multiply–add, after the hinge moment and the piston mass's centripetal term.
    let resisting = ld
        .hinge_slope
        .mul_add(s.delta, m_arm * arm_d * s.delta_rate * s.delta_rate);
    let tau = (n_act * c.area_output * (s.p_a - s.p_b)).mul_add(arm, -resisting);
    // Damped partner: eq. 3-61 with the CFD term, quasi-static (τ = V R_by/2B ≈ µs,
    // docs/MODEL.md).
    let dp_bypass = R::select(
        damped,
        channel_drop(p.bypass_r, p.bypass_k, c.area_output * v_out),
        zero,
    );
    let tau = R::select(
        damped,
        (c.area_output * dp_bypass).neg_mul_add(arm, tau),
        tau,
    );
    // Output-piston seals: each active MEHA's at its chambers, the damped partner's at its
    // accumulator pressure and the bypass drop (n_p − n_act is 1 for it, 0 otherwise).
    let p_acc = p.accumulator.pressure(s.acc_compression);
    let own = p
        .friction_output
        .at(s.p_a.abs() + s.p_b.abs(), (s.p_a - s.p_b).abs());
    let bypassed = dp_bypass.abs();
    let partner = p
        .friction_output
        .at((p_acc + bypassed).abs() + p_acc.abs(), bypassed);
    let n_partner = n_p - n_act;
    let fr_lever = Stribeck {
        fs: n_act.mul_add(own.fs, n_partner * partner.fs) * arm,
        fc: n_act.mul_add(own.fc, n_partner * partner.fc) * arm,
        inv_vs: own.inv_vs * arm,
    };
    let (rate1, l_stuck, t_fr_out) =
        karnopp(&fr_lever, s.delta_rate, s.lever_stuck, tau, kick / j_lever);

    // Positions (symplectic: new velocities).
    let omega_avg = half * (s.omega + omega1);
    let rate_avg = half * (s.delta_rate + rate1);
    let delta_old = s.delta;
    s.theta = dt.mul_add(omega1, s.theta);
    s.delta = dt.mul_add(rate1, s.delta);
    s.omega = omega1;
    s.motor_stuck = m_stuck;
    s.delta_rate = rate1;
    s.lever_stuck = l_stuck;
    s.current = el.current;
    let bad_deflection = deflection_out(p, s.delta);

    // Chambers (eqs. 3-52..3-56) with the new flows, then refeed (Figs. 3-14, 3-15).
    let (x, arm1, arm1_d) = p.lever.eval(s.delta);
    s.arm = arm1;
    s.arm_d = arm1_d;
    let x_nut = p.screw * s.theta;
    let (va, vb) = c.volumes(x, x_nut);
    // The checks' union as they are formed (`Checks::failed`'s order), not the checks:
    // `Checks::after` recomputes them where a lane failed.
    let failed = bad_deflection | stroke_out(p, x_nut, x).0 | volume_out(va, vb);
    // The output pistons' flow over the step (eq. 3-52, Q = A dx/dt = A a(δ) δ̇) with the arm
    // at mid-step, a(δ) + a'(δ) Δδ/2 = a(δ_{n+½}) + O(Δδ²), so that it moves A (x(δ₁) − x(δ₀))
    // to second order, the volume change the chambers' geometry (eqs. 3-55, 3-56) sees (issue
    // 16, round nine, docs/MODEL.md "Integrator and step size"). With the arm at the step's
    // start the pressures drifted by ½ A a' Δδ² B/V per step, O(dt) over a stroke: the
    // minimum pressure of lever 35 / piston 5, active-damped, −0.38 % off the run at 5e-6 s
    // at a fixed 2e-4 s (−0.23 % with the mid-step arm).
    let arm_mid = (half * dt * rate1).mul_add(arm_d, arm);
    let (mut pa, mut pb, fl) = c.advance(
        s.p_a,
        s.p_b,
        p.screw * omega1,
        arm_mid * rate1,
        va,
        vb,
        p_acc,
        dt,
    );
    let (refeed_a, loss_a) = Accumulator::check_valve(&mut pa, p_acc, va, c.bulk_modulus);
    let (refeed_b, loss_b) = Accumulator::check_valve(&mut pb, p_acc, vb, c.bulk_modulus);
    s.acc_compression = (dt * (fl.external_a + fl.external_b) - (refeed_a + refeed_b))
        .mul_add(p.accumulator.inv_area, s.acc_compression);
    let throttling = fl.external_b.mul_add(
        s.p_b - p_acc,
        fl.external_a.mul_add(
            s.p_a - p_acc,
            fl.internal.mul_add(s.p_a - s.p_b, two * drop_c * q_in),
        ),
    ) + dp_bypass * c.area_output * arm * rate_avg / n_act;
    s.p_a = pa;
    s.p_b = pb;
    s.t = s.t + dt;
    let failed = failed | pressure_out(pa, pb) | speed_out(p, s.omega);

    // Input chambers at the end of the step: the nodes ± the channel drop of the new flow.
    let drop1 = channel_drop(c.channel_r, c.channel_k, c.area_input * p.screw * omega1);
    let (in_a, in_b) = (pa + drop1, pb - drop1);
    let hi = R::select(damped, p_acc + bypassed, pa.max(pb));
    let lo = R::select(damped, p_acc, pa.min(pb));
    (
        StepOut {
            voltage: el.voltage,
            mean_current: el.mean_current,
            saturated,
            voltage_clamped: v_sat,
            current_steady: el.steady,
            current_lag_s: p.electrics.inductance * p.electrics.conductance,
            p_acc,
            partner_p_high: hi,
            partner_p_low: lo,
            input_p_high: in_a.max(in_b),
            input_p_low: in_a.min(in_b),
            // The side drawn from as if relaxed to the accumulator pressure (the first motion
            // after a rest: leakage has brought both sides back to P_ac, while during a run
            // the check valves pump the mean pressure up).
            input_p_relaxed: p_acc - drop1.abs(),
            power: Power {
                electrical: el.voltage * el.mean_current,
                resistive: p.electrics.resistance * el.mean_square,
                friction_input: -t_fr_in * omega_avg,
                friction_output: -t_fr_out * rate_avg / n_act,
                throttling,
                refeed: (loss_a + loss_b) / dt,
                // The hinge moment is a linear spring (eq. 2-7's slope): its work is the
                // change of ½ k δ², k δ_mid Δδ/dt with Δδ = dt δ̇₁ (the step's own
                // displacement, symplectic). At the mean rate (δ̇₀ + δ̇₁)/2 instead it was
                // over-booked by ½ k dt ∫δ̇² dt, 0.057–0.133 % of the input of a ±20° / 3 Hz
                // run at 1e-4 s (docs/MODEL.md, "Integrator and step size").
                mechanical: ld.hinge_slope * half * (delta_old + s.delta) * rate1 / n_act,
            },
        },
        failed,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Pack, Portable};
    use crate::params::{Design, Spec};
    use crate::plant::{Gains, Partner};

    /// `advance` reports the union of the checks that `Checks::after` forms from the state
    /// after the step (issue 16, round thirteen): from states that fail none (at rest, at
    /// 20°, and stuck at twice the speed bound, which the step brings to rest) and states
    /// crafted to fail each one (the nut 0.1 mm beyond its stroke, the output piston beyond
    /// its stroke at 23°, δ = 10 rad, P_A at twice the bound, ω at twice its bound and
    /// sliding, a NaN pressure), the scalar step's mask equals `after(..).failed()` and the
    /// named check is set; a lane group of four of them (the portable lanes, every case in
    /// every lane position) reports each lane's scalar mask. A step that checked the speed
    /// before its update fails the stuck case.
    #[test]
    fn the_reported_union_is_the_checks_of_the_state_after_the_step() {
        let spec = Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let p = Plant::new(&spec, &sizing, Gains::THESIS, 4e-5, 0.6).unwrap();
        let acc = sizing.accumulator_compression_m;
        let rest = |deg: f64| p.state_at_rest(deg.to_radians(), 0.0, Partner::None, acc);
        let mut cases: Vec<(&str, State, f64)> = vec![("none", rest(0.0), 0.0)];
        let s = rest(20.0);
        cases.push(("none", s, s.theta));
        let mut s = rest(0.0);
        s.theta = (sizing.input_stroke_m + 1e-4) / p.screw;
        cases.push(("stroke", s, s.theta));
        let mut s = rest(23.0);
        s.theta = 0.0;
        cases.push(("stroke", s, 0.0));
        let mut s = rest(0.0);
        s.delta = 10.0;
        cases.push(("deflection", s, 0.0));
        let mut s = rest(0.0);
        s.p_a = 2.0 * PRESSURE_BOUND;
        cases.push(("pressure", s, 0.0));
        let mut s = rest(0.0);
        s.omega = 2.0 * p.omega_bound;
        // Stuck (Karnopp), the motor ends the step at rest: no check fails after it.
        cases.push(("none", s, 0.0));
        s.motor_stuck = false;
        cases.push(("speed", s, 0.0));
        let mut s = rest(0.0);
        s.p_b = f64::NAN;
        cases.push(("any", s, 0.0));
        let mut masks = Vec::new();
        for (what, s0, cmd) in &cases {
            let mut s = *s0;
            let (_, failed) = advance(&p, &mut s, *cmd);
            let c = Checks::after(&p, &s);
            assert_eq!(failed, c.failed(), "{what}");
            let named = match *what {
                "none" => !failed,
                "stroke" => c.stroke,
                "deflection" => c.deflection,
                "pressure" => c.pressure,
                "speed" => c.speed,
                _ => failed,
            };
            assert!(named, "{what}: {c:?}");
            masks.push(failed);
        }
        let k = Portable;
        let lanes = Plant::lanes(k, &[&p; 4]);
        for first in 0..cases.len() {
            let pick: Vec<usize> = (0..4).map(|i| (first + i) % cases.len()).collect();
            let states: Vec<&State> = pick.iter().map(|&j| &cases[j].1).collect();
            let mut s = State::lanes(k, &states);
            let cmd = k.gather(&pick.iter().collect::<Vec<_>>(), |&j| cases[j].2);
            let (_, failed) = advance(&lanes, &mut s, cmd);
            for (i, &j) in pick.iter().enumerate() {
                assert_eq!(
                    Portable::lane_mask(failed, i),
                    masks[j],
                    "case {j} in lane {i}"
                );
            }
        }
    }

    #[test]
    fn motor_friction_is_the_seal_law_without_its_zero_across_term() {
        // Bitwise `at(sides, 0)` for both friction models of the prototype and pressures from
        // 0 to 40 MPa (and a NaN, which must stay NaN): the property the step relies on.
        for model in [0.0, 1.0] {
            // friction_model: 0 fixed, 1 seals
            let d = Design {
                friction_model: model,
                ..Design::prototype()
            };
            let f = super::super::seals::motor(&d, 1e-3 / std::f64::consts::TAU, 2.0);
            assert_eq!(f.per_pa_across.to_bits(), 0.0_f64.to_bits());
            for sides in [0.0, 1.0, 2e5, 3.3e6, 4e7, f64::NAN] {
                let (a, b) = (motor_friction(&f, sides), f.at(sides, 0.0));
                assert_eq!(a.fs.to_bits(), b.fs.to_bits(), "{sides}");
                assert_eq!(a.fc.to_bits(), b.fc.to_bits(), "{sides}");
                assert_eq!(a.inv_vs.to_bits(), b.inv_vs.to_bits());
            }
        }
    }
}

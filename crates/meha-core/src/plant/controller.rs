//! The motor controller's cascade (Fig. 3-10): outer position loop on the motor angle, inner
//! speed PI, both clamped, with conditional-integration anti-windup.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;
use serde::{Deserialize, Serialize};

/// Gains in SI (`R`: `f64`, or lanes of several designs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Gains<R = f64> {
    /// Position-loop proportional gain K_p,pos on motor angle (1/s).
    pub kp_position: R,
    /// Position-loop integral gain K_i,pos (1/s², default 0).
    pub ki_position: R,
    /// Speed-loop proportional gain K_p,ω (V·s/rad).
    pub kp_speed: R,
    /// Speed-loop integral gain K_i,ω (V/rad).
    pub ki_speed: R,
}

impl Gains {
    /// The thesis prototype's gains as SEED-NOTES gives them (they reproduce Table 6-7's
    /// model column): K_p,pos = 100 1/s, K_p,ω = 0.04 V·s/rad, K_i,ω = 6 V/rad.
    pub const THESIS: Gains = Gains {
        kp_position: 100.0,
        ki_position: 0.0,
        kp_speed: 0.04,
        ki_speed: 6.0,
    };

    /// A speed PI placed on a rigid motor + reflected load (J ω̇ = K_t (V − K_m ω)/R) with
    /// its closed-loop pole at `w` (rad/s) and its PI zero at w/2: K_p,ω = w J R / K_t − K_m
    /// (at least 0.1 K_m), K_i,ω = K_p,ω w / 2; K_p,pos = `kp_position` (1/s), K_i,pos = 0.
    /// `inertia` is the total inertia at the motor (kg·m²). Used for the thesis's
    /// simplified model (sec. 3.3), whose transmission is rigid; the `auto` rule of the
    /// full plant is [`super::tuning::auto_gains`].
    pub fn rigid_speed_loop(
        w: f64,
        kp_position: f64,
        inertia: f64,
        resistance: f64,
        kt: f64,
        ke: f64,
    ) -> Self {
        let kp = (w * inertia * resistance / kt - ke).max(0.1 * ke);
        Self {
            kp_position,
            ki_position: 0.0,
            kp_speed: kp,
            ki_speed: kp * w * 0.5,
        }
    }
}

impl<R: Real> Gains<R> {
    /// The gains of the controller sampled once per step and held (issue 16, round nine,
    /// docs/MODEL.md "Integrator and step size"), `half_dt` = dt/2 (s): each proportional gain
    /// raised by its integral gain × dt/2, K_p + K_i dt/2, so that the output at t_n holds the
    /// integrals by the trapezoid rule, ∫₀^{t_n} e dt = Σ_{k<n} e_k dt + (e_n − e₀) dt/2,
    /// instead of the integrators' left sums, which lag the continuous PI of Fig. 3-10 by
    /// dt/2 (the constant e₀ dt/2 is left out: the loop's integrators absorb it). The
    /// integrators themselves ([`ControllerState::integrate`]) keep their left sums. The
    /// lag was first order on every active-active peak current (the prototype +0.26 % at
    /// 1e-4 s, +0.51 % at 2e-4 s against the run at 5e-6 s; −0.01 / −0.07 % with it): the
    /// Tustin form of a sampled PI.
    #[inline(always)]
    #[must_use]
    pub fn sampled(&self, half_dt: R) -> Self {
        Self {
            kp_position: self.ki_position.mul_add(half_dt, self.kp_position),
            ki_position: self.ki_position,
            kp_speed: self.ki_speed.mul_add(half_dt, self.kp_speed),
            ki_speed: self.ki_speed,
        }
    }
}

/// Controller state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerState<R = f64> {
    /// Position-loop integrator (rad/s).
    pub int_position: R,
    /// Speed-loop integrator (V).
    pub int_speed: R,
}

/// Limits the controller output respects.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlLimits<R = f64> {
    /// Motor speed limit (rad/s), `Sizing::motor_speed_limit_rad_per_s`.
    pub speed: R,
    /// Supply voltage (V).
    pub voltage: R,
}

impl<R: Real> ControllerState<R> {
    /// One controller sample: returns (speed command, voltage demand, voltage saturated).
    /// The speed integrator is updated later by [`ControllerState::integrate`] once the
    /// current limit is known (anti-windup needs both).
    #[inline(always)]
    pub fn output(
        &self,
        g: &Gains<R>,
        lim: &ControlLimits<R>,
        theta_cmd: R,
        theta: R,
        omega: R,
    ) -> (R, R, R::Mask) {
        let e = theta_cmd - theta;
        let w_cmd = g
            .kp_position
            .mul_add(e, self.int_position)
            .clamp(-lim.speed, lim.speed);
        let v = g.kp_speed.mul_add(w_cmd - omega, self.int_speed);
        let vs = v.clamp(-lim.voltage, lim.voltage);
        (w_cmd, vs, vs.abs().lt(v.abs()))
    }

    /// Integrate with conditional anti-windup: an integrator is frozen while its loop output
    /// is saturated and the error would push it further into saturation.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn integrate(
        &mut self,
        g: &Gains<R>,
        lim: &ControlLimits<R>,
        theta_cmd: R,
        theta: R,
        omega: R,
        w_cmd: R,
        v: R,
        saturated: R::Mask,
        dt: R,
    ) {
        let zero = theta.lit(0.0);
        let e_w = w_cmd - omega;
        let freeze_speed = saturated & (e_w * v).gt(zero);
        self.int_speed = R::select(
            freeze_speed,
            self.int_speed,
            (g.ki_speed * e_w).mul_add(dt, self.int_speed),
        );
        let e = theta_cmd - theta;
        let speed_sat = w_cmd.abs().ge(lim.speed);
        let freeze_position = (speed_sat | saturated) & (e * w_cmd).gt(zero);
        self.int_position = R::select(
            freeze_position,
            self.int_position,
            (g.ki_position * e).mul_add(dt, self.int_position),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The held output at t_n is the continuous PI of Fig. 3-10 with its integral by the
    /// trapezoid rule (`Gains::sampled`): for a speed error rising as a ramp e = a t from
    /// zero the rule is exact, so v_n = K_p a t_n + K_i a t_n²/2 to rounding (1e-12), where
    /// the integrator's left sum alone lags by K_i a t_n dt/2 (2.5e-4 relative at step 20 of
    /// these gains, far above the tolerance).
    #[test]
    fn sampled_output_holds_the_trapezoid_integral() {
        let g = Gains {
            kp_position: 0.0,
            ki_position: 0.0,
            kp_speed: 0.14,
            ki_speed: 30.0,
        };
        let lim = ControlLimits {
            speed: 1e9,
            voltage: 1e9,
        };
        let (a, dt) = (2.0e4, 1.6e-4);
        let mut c = ControllerState::default();
        let mut left_sum_error = 0.0_f64;
        for n in 0..200 {
            let t = f64::from(n) * dt;
            let omega = -a * t; // θ = θ_cmd: w_cmd = 0, the speed error e = a t
            let (w, v, sat) = c.output(&g.sampled(0.5 * dt), &lim, 0.0, 0.0, omega);
            let exact = g.kp_speed * a * t + g.ki_speed * a * t * t / 2.0;
            if n > 0 {
                assert_relative_eq!(v, exact, max_relative = 1e-12);
                let (_, held, _) = c.output(&g, &lim, 0.0, 0.0, omega);
                left_sum_error = left_sum_error.max((held - exact).abs() / exact);
            }
            assert!(!sat);
            c.integrate(&g, &lim, 0.0, 0.0, omega, w, v, false, dt);
        }
        assert!(left_sum_error > 1e-4, "{left_sum_error}");
    }
}

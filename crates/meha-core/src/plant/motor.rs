//! Motor electrics (eqs. 3-5..3-7) with an exact exponential update of the current, so the
//! fast electrical pole (L_a/R_a ≈ 35 µs for the prototype) never limits the step size.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;

/// Precomputed constants of the exact current update over one step of length `dt`, with the
/// voltage and the back-EMF held constant over the step (zero-order hold, as a PWM motor
/// controller updates its output once per sample).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Electrics<R = f64> {
    /// Terminal resistance R_a (Ω).
    pub resistance: R,
    /// Terminal inductance L_a (H), for the magnetic energy ½ L I² of the energy budget.
    pub inductance: R,
    /// 1 / R_a (S).
    pub conductance: R,
    /// Torque constant K_t (Nm/A), eq. 3-6.
    pub torque_constant: R,
    /// Back-EMF constant K_m (V·s/rad), eq. 3-7.
    pub back_emf: R,
    /// Decay over one step d = exp(−dt R/L) (–).
    pub decay: R,
    /// Mean-value weight w = (1 − d) L/(R dt) (–): Ī = I_ss + (I₀ − I_ss) w.
    pub mean_weight: R,
    /// Weights of the exact ∫I² dt: `cross` = τ(1 − d)/dt, `square` = τ(1 − d²)/(2 dt) (–).
    pub sq_cross: R,
    /// See `sq_cross`.
    pub sq_square: R,
}

/// The result of one electrical step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElectricStep<R: Real = f64> {
    /// Current at the end of the step (A).
    pub current: R,
    /// Mean current over the step (A): the torque-producing current.
    pub mean_current: R,
    /// Mean of I² over the step (A²), for the resistive loss.
    pub mean_square: R,
    /// Voltage actually applied (V), after the current limit.
    pub voltage: R,
    /// The current the held voltage drives the motor towards, (V − K_m ω)/R_a (A): the
    /// quasi-static current of the step, which the exact update approaches with L_a/R_a.
    pub steady: R,
    /// The current limit was active.
    pub current_limited: R::Mask,
}

impl Electrics {
    /// Constants for resistance `r` (Ω), inductance `l` (H), K_t, K_m and step `dt` (s).
    pub fn new(r: f64, l: f64, kt: f64, ke: f64, dt: f64) -> Self {
        let tau = l / r;
        let x = dt / tau;
        let decay = (-x).exp();
        Self {
            resistance: r,
            inductance: l,
            conductance: 1.0 / r,
            torque_constant: kt,
            back_emf: ke,
            decay,
            mean_weight: (1.0 - decay) / x,
            sq_cross: (1.0 - decay) / x,
            sq_square: (1.0 - decay * decay) / (2.0 * x),
        }
    }
}

impl<R: Real> Electrics<R> {
    /// Advance the current over one step with applied voltage `v` at motor speed `omega`,
    /// exactly solving L dI/dt = V − R I − K_m ω (eq. 3-5), then enforce the controller's
    /// current limit |I| ≤ `limit` (sec. 3.3) by lowering the applied voltage.
    #[inline(always)]
    pub fn step(&self, i0: R, v: R, omega: R, limit: R) -> ElectricStep<R> {
        // V − K_m ω by one fused multiply–add (issue 16, round eleven), on the step's chain.
        let i_ss_free = self.back_emf.neg_mul_add(omega, v) * self.conductance; // eq. 3-7
        let i1_free = (i0 - i_ss_free).mul_add(self.decay, i_ss_free);
        let limited = i1_free.abs().gt(limit);
        let (i1, i_ss, v) = if R::any(limited) {
            // At the limit: the end current is ±I_max, and the held voltage that reaches it.
            let i1_lim = limit.copysign(i1_free);
            let i_ss_lim = i0.neg_mul_add(self.decay, i1_lim) / (i0.lit(1.0) - self.decay);
            let v_lim = self.resistance.mul_add(i_ss_lim, self.back_emf * omega); // eq. 3-7
            (
                R::select(limited, i1_lim, i1_free),
                R::select(limited, i_ss_lim, i_ss_free),
                R::select(limited, v_lim, v),
            )
        } else {
            (i1_free, i_ss_free, v)
        };
        let a = i0 - i_ss;
        let mean = a.mul_add(self.mean_weight, i_ss);
        let mean_square = (a * a).mul_add(
            self.sq_square,
            i_ss.mul_add(i_ss, i0.lit(2.0) * i_ss * a * self.sq_cross),
        );
        ElectricStep {
            current: i1,
            mean_current: mean,
            mean_square,
            voltage: v,
            steady: i_ss,
            current_limited: limited,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn exact_update_matches_fine_explicit_integration() {
        // 1e5 explicit Euler substeps of a 1e-4 s step: O(h) error ≈ 1e-5 relative.
        let e = Electrics::new(12.4, 440e-6, 0.0314, 0.0314, 1e-4);
        let s = e.step(0.2, 10.0, 100.0, 3.0);
        let (mut i, mut int_i, mut int_i2) = (0.2_f64, 0.0, 0.0);
        let n = 100_000;
        let h = 1e-4 / f64::from(n);
        for _ in 0..n {
            int_i += i * h;
            int_i2 += i * i * h;
            i += h * (10.0 - 12.4 * i - 0.0314 * 100.0) / 440e-6;
        }
        assert_relative_eq!(s.current, i, max_relative = 1e-4);
        assert_relative_eq!(s.mean_current, int_i / 1e-4, max_relative = 1e-4);
        assert_relative_eq!(s.mean_square, int_i2 / 1e-4, max_relative = 1e-4);
        assert!(!s.current_limited);
    }

    #[test]
    fn current_limit_lowers_the_voltage() {
        let e = Electrics::new(12.4, 440e-6, 0.0314, 0.0314, 1e-4);
        let s = e.step(0.0, 28.0, 0.0, 1.0);
        assert!(s.current_limited);
        assert_relative_eq!(s.current, 1.0, max_relative = 1e-12);
        assert!(s.voltage < 28.0 && s.voltage > 12.4);
    }
}

//! Stribeck friction (eq. 3-51, with the negative exponent of SEED-NOTES) and a Karnopp
//! stick–slip update for one degree of freedom at fixed step.
//!
//! Why Karnopp: the set-valued Coulomb force at v = 0 cannot be integrated with a smooth
//! approximation (tanh(v/ε)) without either a tiny step (stiffness F_s/ε) or a creeping
//! "stuck" state. Karnopp's formulation makes *stuck* an explicit state: a stuck body stays
//! at rest while the net driving force is within ±F_s (the friction force then equals minus
//! the driving force exactly), and breaks away when it exceeds F_s. A moving body whose
//! velocity would change sign within a step stops at zero (friction cannot reverse motion),
//! at the fraction τ = v₀/(v₀ − v₁) of the step where its velocity reaches zero; for the rest
//! of the step, 1 − τ, it sticks (|drive| ≤ F_s) or breaks away the other way at once, with
//! F_s as a breakaway step has (issue 16: before, every reversal stayed stuck for the rest of the step, up to one whole
//! step at rest — the largest error of a coarse step, docs/MODEL.md). The update never
//! chatters, whatever the step.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;

/// Static/kinetic friction of one sliding contact, in the units of its degree of freedom
/// (force or torque), and the inverse Stribeck velocity in that DOF's velocity units.
/// `R` is `f64`, or lanes of several designs ([`crate::lanes`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stribeck<R = f64> {
    /// Static (breakaway) friction F_s (N or Nm).
    pub fs: R,
    /// Kinetic friction F_c (N or Nm).
    pub fc: R,
    /// 1 / v_s (s/m or s/rad).
    pub inv_vs: R,
}

/// Beyond this many Stribeck velocities the exponential is skipped: exp(−40) < 5e-18 (–).
const STRIBECK_BAND: f64 = 40.0;

impl<R: Real> Stribeck<R> {
    /// Friction magnitude at speed `v` (eq. 3-51): F_c + (F_s − F_c) exp(−|v|/v_s), the
    /// exponential only evaluated in lanes of `need` within the Stribeck band.
    #[inline(always)]
    pub fn magnitude_where(&self, v: R, need: R::Mask) -> R {
        let r = v.abs() * self.inv_vs;
        let band = !r.gt(r.lit(STRIBECK_BAND));
        if !R::any(band) {
            // Every lane beyond the band (most steps): the select below gives F_c. Returned
            // at once, F_s − F_c, its product and sum leave the step's loop-carried chain
            // (the pressures set F_s and F_c through the seals; docs/MODEL.md "Integrator and
            // step size").
            return self.fc;
        }
        let e = R::exp_where(band & need, -r);
        R::select(band, (self.fs - self.fc).mul_add(e, self.fc), self.fc)
    }

    /// Friction magnitude at speed `v` (eq. 3-51).
    #[inline(always)]
    pub fn magnitude(&self, v: R) -> R {
        self.magnitude_where(v, v.lit_mask(true))
    }
}

/// One Karnopp step: velocity `v` (with `stuck` flag), net driving force `drive` (all forces
/// but this friction), `dt_m` = step / inertia (s/kg or s/(kg·m²)). Returns (new velocity,
/// new stuck flag, the friction force actually applied over the step, used for the energy
/// budget). Both cases are selected per lane; a case no lane is in is not computed.
#[inline(always)]
pub fn karnopp<R: Real>(
    f: &Stribeck<R>,
    v: R,
    stuck: R::Mask,
    drive: R,
    dt_m: R,
) -> (R, R::Mask, R) {
    if R::any(!stuck) {
        karnopp_at(f, f.magnitude_where(v, !stuck), v, stuck, drive, dt_m)
    } else {
        karnopp_at(f, v.lit(0.0), v, stuck, drive, dt_m)
    }
}

/// [`karnopp`] with the sliding friction magnitude given (eq. 3-51): with
/// `sliding_magnitude` = `f.magnitude_where(v, !stuck)` bitwise the same as [`karnopp`]; the
/// motor's step passes it at its predicted speed instead (`plant::step::advance_kicked`,
/// docs/MODEL.md "Integrator and step size", issue 16 round eight).
#[inline(always)]
pub fn karnopp_at<R: Real>(
    f: &Stribeck<R>,
    sliding_magnitude: R,
    v: R,
    stuck: R::Mask,
    drive: R,
    dt_m: R,
) -> (R, R::Mask, R) {
    let zero = v.lit(0.0);
    // Stuck: held while |drive| ≤ F_s (friction = −drive); breakaway with F_s (eq. 3-51 at
    // v = 0).
    let (v_stuck, hold, fr_stuck) = if R::any(stuck) {
        let hold = drive.abs().le(f.fs);
        let fr_break = -f.fs.copysign(drive);
        (
            R::select(hold, zero, dt_m * (drive + fr_break)),
            hold,
            R::select(hold, -drive, fr_break),
        )
    } else {
        (zero, v.lit_mask(false), zero)
    };
    // Sliding: a velocity that would reverse within the step stops at rest, at τ of the step;
    // the applied friction is then what stops it (and, breaking away for the rest of the
    // step, −F_s there).
    let sliding = !stuck;
    let (v_slide, stop, fr_slide) = if R::any(sliding) {
        let fr = -sliding_magnitude.copysign(v);
        let v1 = dt_m.mul_add(drive + fr, v);
        let stop = (v1 * v).le(zero);
        if R::any(stop & sliding) {
            // Where the velocity reaches zero inside the step (fraction τ of it), the body
            // either sticks (|drive| ≤ F_s) or breaks away at once the other way for the
            // rest of the step, 1 − τ.
            let tau = v / (v - v1);
            let rest = v.lit(1.0) - tau;
            let hold2 = drive.abs().le(f.fs);
            let fb = -f.fs.copysign(drive);
            let v_go = rest * dt_m * (drive + fb);
            (
                R::select(stop, R::select(hold2, zero, v_go), v1),
                stop & hold2,
                R::select(
                    stop,
                    R::select(hold2, -v / dt_m - drive, tau.mul_add(fr, rest * fb)),
                    fr,
                ),
            )
        } else {
            (v1, stop, fr)
        }
    } else {
        (zero, v.lit_mask(false), zero)
    };
    if !R::any(stuck) {
        // Every lane sliding (most steps): the selects below give the sliding values; without
        // them the new velocity leaves one select earlier on the step's chain.
        return (v_slide, stop, fr_slide);
    }
    (
        R::select(stuck, v_stuck, v_slide),
        (stuck & hold) | (sliding & stop),
        R::select(stuck, fr_stuck, fr_slide),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const F: Stribeck = Stribeck {
        fs: 142.0,
        fc: 118.0,
        inv_vs: 1e4,
    };

    #[test]
    fn stribeck_curve_has_the_negative_exponent() {
        assert_relative_eq!(F.magnitude(0.0), 142.0);
        assert_relative_eq!(F.magnitude(1e-4), 118.0 + 24.0 / std::f64::consts::E);
        assert_relative_eq!(F.magnitude(-1.0), 118.0);
    }

    #[test]
    fn stuck_below_breakaway_slips_above() {
        assert_eq!(karnopp(&F, 0.0, true, 141.0, 1e-3), (0.0, true, -141.0));
        let (v, stuck, fr) = karnopp(&F, 0.0, true, 150.0, 1e-3);
        assert!(!stuck && v > 0.0);
        assert_relative_eq!(fr, -142.0);
    }

    #[test]
    fn decelerating_body_stops_instead_of_chattering() {
        // Kinetic friction decelerates v = 0.05 m/s at 118 m/s² (m = 1): stops within 1 step
        // of 1e-3 s at the latest and stays stuck (no sign flips) for 100 more steps.
        let (mut v, mut stuck) = (0.05, false);
        let mut stopped_at = None;
        for k in 0..200 {
            let (v1, s1, _) = karnopp(&F, v, stuck, 0.0, 1e-3);
            assert!(v1 >= 0.0);
            v = v1;
            stuck = s1;
            if stuck && stopped_at.is_none() {
                stopped_at = Some(k);
            }
        }
        let k = stopped_at.unwrap();
        assert!((0.05_f64 / 118.0 / 1e-3 - f64::from(k)).abs() < 1.5, "{k}");
        assert!(stuck);
    }

    #[test]
    fn reversal_inside_a_step_breaks_away_for_the_rest_of_it() {
        // v = 0.01 m/s against a drive of −500 N (m = 1 kg, dt = 1e-3 s): the velocity reaches
        // zero after τ = 0.01/0.618 of the step (kinetic friction 118 N; the Stribeck term
        // e^(−100) is negligible), then |drive| > F_s = 142 N breaks it away for 1 − τ:
        // v₁ = (1 − τ) dt (drive + F_s). Exact to rounding (1e-12 relative).
        let (v0, drive, dt_m) = (0.01, -500.0, 1e-3);
        let v_lin = v0 + dt_m * (drive - F.magnitude(v0));
        let tau = v0 / (v0 - v_lin);
        let (v1, stuck, fr) = karnopp(&F, v0, false, drive, dt_m);
        assert!(!stuck && v1 < 0.0);
        assert_relative_eq!(
            v1,
            (1.0 - tau) * dt_m * (drive + 142.0),
            max_relative = 1e-12
        );
        // The friction it reports is the one that changes the momentum over the step.
        assert_relative_eq!(v1, v0 + dt_m * (drive + fr), max_relative = 1e-12);
        // Below breakaway it stops and sticks, as before.
        let (v1, stuck, fr) = karnopp(&F, v0, false, -130.0, dt_m);
        assert!(stuck);
        assert_eq!(v1.to_bits(), 0.0_f64.to_bits()); // exactly at rest
        assert_relative_eq!(fr, -v0 / dt_m + 130.0, max_relative = 1e-12);
    }

    #[test]
    fn reversal_in_one_step_matches_fine_steps() {
        // A reversal under a constant drive, one step of 1e-3 s against 10 000 steps of
        // 1e-7 s, with F_s = F_c (the located crossing is what is tested; with a Stribeck
        // drop the rest of the step breaks away with F_s, as a breakaway step does, so it is
        // 5 % slower here than the fine steps, whose friction falls to F_c within 1e-4 m/s).
        // Agreement to the fine steps' own O(h) error: 1e-3 relative of 0.43 m/s; a stop for
        // the rest of the step would be 100 % off.
        let f = Stribeck {
            fs: 118.0,
            fc: 118.0,
            inv_vs: 1e4,
        };
        let (v0, drive) = (0.05, -600.0);
        let (v1, stuck, _) = karnopp(&f, v0, false, drive, 1e-3);
        let (mut v, mut st) = (v0, false);
        for _ in 0..10_000 {
            let (a, b, _) = karnopp(&f, v, st, drive, 1e-7);
            v = a;
            st = b;
        }
        assert!(!stuck && !st);
        assert_relative_eq!(v1, v, max_relative = 1e-3);
    }
}

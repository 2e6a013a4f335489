//! Online accumulators of a run's metrics: [`Acc`] over the scored window (one run, or lanes
//! of runs in `scenario::batch`) and [`StepAcc`] for a step response's times and peak.

use super::accumulate_phasor::Phasors;
use crate::lanes::{Pack, Real};
use crate::plant::{State, StepOut};

/// Online metric accumulators of the scored window, for one run (`f64`) or for lanes of
/// runs (`scenario::batch`): both add their samples with [`Acc::sample`].
#[derive(Debug, Clone, Copy)]
pub(super) struct Acc<R: Real = f64> {
    pub(super) n: usize,
    pub(super) sum_e2: R,
    pub(super) max_e: R,
    pub(super) peak_i: R,
    pub(super) peak_v: R,
    /// The peak detector's corner (`peak_current`): |I| of the last two steps (A), newest
    /// first; |u| of the last three (A); whether the voltage clamp held in the last two (1
    /// or 0); the largest current of the samples before those two and of located corners
    /// (A); 1 where the last sample is beside a located corner (it never joins the maximum).
    pub(super) i_last: [R; 2],
    /// See `i_last`.
    pub(super) u_last: [R; 3],
    /// See `i_last`.
    pub(super) clamped_last: [R; 2],
    /// See `i_last`.
    pub(super) committed: R,
    /// See `i_last`.
    pub(super) skip: R,
    /// Steps at the voltage or current limit (–, a whole number).
    pub(super) sat: R,
    pub(super) p_max: R,
    pub(super) p_min: R,
    pub(super) p_in_max: R,
    pub(super) p_in_min: R,
    pub(super) energy: R,
    /// Phasors Σ y e^{−iωt} of output and command (all a bandwidth search accumulates).
    pub(super) phasors: Phasors<R>,
    pub(super) fault_dev: R,
}

impl<R: Real> Acc<R> {
    /// Empty accumulators (of the lane kind of `like`).
    pub(super) fn new(like: R) -> Self {
        let zero = like.lit(0.0);
        Self {
            n: 0,
            sum_e2: zero,
            max_e: zero,
            peak_i: zero,
            peak_v: zero,
            i_last: [zero; 2],
            u_last: [zero; 3],
            clamped_last: [zero; 2],
            committed: zero,
            skip: zero,
            sat: zero,
            p_max: like.lit(f64::NEG_INFINITY),
            p_min: like.lit(f64::INFINITY),
            p_in_max: like.lit(f64::NEG_INFINITY),
            p_in_min: like.lit(f64::INFINITY),
            energy: zero,
            phasors: Phasors::new(like),
            fault_dev: zero,
        }
    }

    /// Add one step of the scored window: measured `y` and commanded `y_cmd` signal (deg),
    /// the command's phasor (`c1`, `s1`) at the end of the step, the state after it, what the
    /// step reported and its length `dt` (s).
    #[allow(clippy::inline_always, clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn sample(
        &mut self,
        y: R,
        y_cmd: R,
        c1: R,
        s1: R,
        s: &State<R>,
        out: &StepOut<R>,
        dt: R,
    ) {
        let e = y_cmd - y;
        self.n += 1;
        self.sum_e2 = self.sum_e2 + e * e;
        self.max_e = self.max_e.max(e.abs());
        self.peak_current(s.current.abs(), out, dt);
        self.peak_v = self.peak_v.max(out.voltage.abs());
        self.sat = self.sat + R::ones(out.saturated);
        self.p_max = self.p_max.max(
            s.p_a
                .max(s.p_b)
                .max(out.partner_p_high)
                .max(out.input_p_high),
        );
        self.p_min = self
            .p_min
            .min(s.p_a.min(s.p_b).min(out.partner_p_low).min(out.input_p_low));
        self.energy = self.energy + out.power.electrical * dt;
        self.phasors.sample(y, y_cmd, c1, s1);
    }

    /// The peak current (eqs. 3-5..3-7) with the voltage clamp's onset located between the
    /// samples (issue 16, round nine, docs/MODEL.md "Integrator and step size"); `i0` = |I|
    /// at the end of this step of length `dt` (s).
    ///
    /// Where the speed PI's demand reaches the supply, |I| peaks in a corner: it rises with
    /// the demand until the held voltage clamps, then falls as (V_max − K_m|ω|)/R_a with
    /// the speed. The step ends sample that corner with a phase quantised to dt, so the
    /// largest sample was up to ≈ dt × the slopes below it and scattered in dt (piston 8 mm,
    /// single, fixed steps against 5e-6 s: −0.29 % at 1.2e-4 s, +0.05 % at 1.5e-4 s,
    /// −0.54 % at 1.44e-4 s). Here, at the step after the clamp engaged (step m clamped,
    /// m − 1 not), the corner is the intersection of the line through the quasi-static
    /// currents u = (V − K_m ω)/R_a of steps m − 2, m − 1 (rising) with the line through
    /// those of m, m + 1 (falling), u* (exact for linear pieces, O(dt²) otherwise; u is what
    /// each held voltage drives, so the lines do not depend on how far the current settled
    /// within a step). The motor's current follows u with its lag τ = L_a/R_a, which rounds
    /// the corner: a lag driven by a corner of slopes s₁ up and s₂ down peaks at
    /// u* − s₂ τ ln(1 + s₁/s₂) (the lag's response to the two ramps), ≈ 0.3 % of the peak
    /// for the prototype's motor. That value replaces the two samples beside the corner in
    /// the running maximum; every other sample counts as before. Away from clamp onsets
    /// (the smooth maxima of the active-active runs, a current limit) this is the largest
    /// sample, bitwise as before.
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn peak_current(&mut self, i0: R, out: &StepOut<R>, dt: R) {
        let zero = i0.lit(0.0);
        let u0 = out.current_steady.abs();
        let [u1, u2, u3] = self.u_last;
        let [i1, i2] = self.i_last;
        let onset = self.clamped_last[0].gt(zero) & !self.clamped_last[1].gt(zero);
        let at_corner = if self.n >= 5 && R::any(onset) {
            let s1 = u2 - u3;
            let s2 = u0 - u1;
            // The intersection's place within step m − 1 → m (0..1).
            let x = (u1 - s2 - u2) / (s1 - s2);
            let at = onset & s1.gt(zero) & s2.lt(zero) & x.ge(zero) & x.le(i0.lit(1.0));
            if R::any(at) {
                let ratio = R::select(at, s1 / -s2, zero);
                let lag = out.current_lag_s / dt;
                let peak = u2 + s1 * x + s2 * lag * R::ln_1p_where(at, ratio);
                self.committed = R::select(at, self.committed.max(peak), self.committed);
            }
            at
        } else {
            i0.lit_mask(false)
        };
        // The sample two steps back joins the maximum unless it is beside a corner.
        let beside = self.skip.gt(zero) | at_corner;
        self.committed = R::select(beside, self.committed, self.committed.max(i2));
        self.skip = R::ones(at_corner);
        self.peak_i = self.committed.max(i0).max(R::select(at_corner, zero, i1));
        self.u_last = [u0, u1, u2];
        self.i_last = [i0, i1];
        self.clamped_last = [R::ones(out.voltage_clamped), self.clamped_last[0]];
    }

    /// Add one step of the whole run (transient included) to the input-chamber extremes: the
    /// first motion from rest, with the low side still at the accumulator pressure, is where
    /// the input chambers are drawn lowest (docs/MODEL.md).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    pub(super) fn sample_input(&mut self, out: &StepOut<R>) {
        self.p_in_max = self.p_in_max.max(out.input_p_high);
        self.p_in_min = self.p_in_min.min(out.input_p_low.min(out.input_p_relaxed));
    }

    /// Lane `i` of lane accumulators of kind `K`.
    pub(super) fn lane<K: Pack<L = R>>(&self, i: usize) -> Acc {
        let f = |x: R| K::lane(x, i);
        Acc {
            n: self.n,
            sum_e2: f(self.sum_e2),
            max_e: f(self.max_e),
            peak_i: f(self.peak_i),
            peak_v: f(self.peak_v),
            i_last: self.i_last.map(f),
            u_last: self.u_last.map(f),
            clamped_last: self.clamped_last.map(f),
            committed: f(self.committed),
            skip: f(self.skip),
            sat: f(self.sat),
            p_max: f(self.p_max),
            p_min: f(self.p_min),
            p_in_max: f(self.p_in_max),
            p_in_min: f(self.p_in_min),
            energy: f(self.energy),
            phasors: self.phasors.lane::<K>(i),
            fault_dev: f(self.fault_dev),
        }
    }
}

/// Step-response bookkeeping (on the commanded signal y).
#[derive(Debug, Clone, Copy)]
pub(super) struct StepAcc {
    pub(super) target: f64,
    pub(super) y_prev: f64,
    pub(super) t_prev: f64,
    pub(super) t10: Option<f64>,
    pub(super) t90: Option<f64>,
    pub(super) peak: f64,
    pub(super) theta_peak: f64,
    pub(super) last_out: f64,
    pub(super) ever_in: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::Power;

    fn out(u: f64, clamped: bool, lag: f64) -> StepOut {
        StepOut {
            voltage: 0.0,
            mean_current: 0.0,
            saturated: clamped,
            voltage_clamped: clamped,
            current_steady: u,
            current_lag_s: lag,
            p_acc: 0.0,
            partner_p_high: 0.0,
            partner_p_low: 0.0,
            input_p_high: 0.0,
            input_p_low: 0.0,
            input_p_relaxed: 0.0,
            power: Power::default(),
        }
    }

    /// The peak detector's corner (`Acc::peak_current`) on a synthetic clamp onset: the
    /// quasi-static current u rises at s₁ = 380 A/s to a corner of 2.58 A at t* and falls at
    /// s₂ = 290 A/s after it (piston 8 mm, single, at the voltage limit), the samples are the
    /// exact lag (τ = 35 µs) of the held u, and the clamp flag is set from the first step
    /// after t*. The continuous current (the lag driven by u) peaks at
    /// u* − s₂ τ ln(1 + s₁/s₂); at every phase of t* within the step the detector is within
    /// 2e-5 relative of it (the lines are exact, what is left is the samples' lag residue
    /// e^{−dt/τ}, ≈ 1 % of the step's jump), while the largest sample alone misses it by up
    /// to 0.9 % and by more than 0.25 % at some phase.
    #[test]
    fn clamp_corner_is_located_between_the_samples() {
        let (s1, s2, corner, tau, dt): (f64, f64, f64, f64, f64) =
            (380.0, 290.0, 2.58, 35e-6, 1.6e-4);
        let truth = corner - s2 * tau * (1.0 + s1 / s2).ln();
        let decay = (-dt / tau).exp();
        let mut worst_plain = 0.0_f64;
        for phase in 0..20 {
            // 25 steps of rise and 25 of fall around t* (|u| ≥ 1 A throughout).
            let t_star = 25.0 * dt + (f64::from(phase) + 0.5) / 20.0 * dt;
            let u_at = |t: f64| {
                if t < t_star {
                    corner - s1 * (t_star - t)
                } else {
                    corner - s2 * (t - t_star)
                }
            };
            let mut acc = Acc::new(0.0);
            let (mut i, mut plain) = (u_at(0.0), 0.0_f64);
            for k in 0..50 {
                let t = f64::from(k) * dt;
                let u = u_at(t);
                i = u + (i - u) * decay;
                acc.n += 1;
                acc.peak_current(i.abs(), &out(u, t >= t_star, tau), dt);
                plain = plain.max(i);
            }
            let err = (acc.peak_i - truth).abs() / truth;
            assert!(
                err < 2e-5,
                "phase {phase}: {} against {truth} ({err:e})",
                acc.peak_i
            );
            worst_plain = worst_plain.max((plain - truth).abs() / truth);
        }
        assert!(worst_plain > 2.5e-3, "{worst_plain}");
    }
}

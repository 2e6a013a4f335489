//! Online accumulators of a run's metrics: [`Acc`] over the scored window (one run, or lanes
//! of runs in `scenario::batch`) and [`StepAcc`] for a step response's times and peak.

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
    /// Steps at the voltage or current limit (–, a whole number).
    pub(super) sat: R,
    pub(super) p_max: R,
    pub(super) p_min: R,
    pub(super) p_in_max: R,
    pub(super) p_in_min: R,
    pub(super) energy: R,
    // Phasors Σ y e^{−iωt} of output and command.
    pub(super) yr: R,
    pub(super) yi: R,
    pub(super) cr: R,
    pub(super) ci: R,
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
            sat: zero,
            p_max: like.lit(f64::NEG_INFINITY),
            p_min: like.lit(f64::INFINITY),
            p_in_max: like.lit(f64::NEG_INFINITY),
            p_in_min: like.lit(f64::INFINITY),
            energy: zero,
            yr: zero,
            yi: zero,
            cr: zero,
            ci: zero,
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
        self.peak_i = self.peak_i.max(s.current.abs());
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
        self.yr = self.yr + y * c1;
        self.yi = self.yi - y * s1;
        self.cr = self.cr + y_cmd * c1;
        self.ci = self.ci - y_cmd * s1;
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
            sat: f(self.sat),
            p_max: f(self.p_max),
            p_min: f(self.p_min),
            p_in_max: f(self.p_in_max),
            p_in_min: f(self.p_in_min),
            energy: f(self.energy),
            yr: f(self.yr),
            yi: f(self.yi),
            cr: f(self.cr),
            ci: f(self.ci),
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

//! What a bandwidth search's sine run accumulates (issue 16, round ten; docs/MODEL.md
//! "Integrator and step size"): the phasors of output and command ([`Phasors`]) and the gain
//! and lag they give ([`Phasors::gain_and_lag`]); the full accumulators
//! ([`super::accumulate::Acc`]) hold the same `Phasors`.
//!
//! A search reads of each run only its response point — amplitude ratio and lag of the
//! whole-period projection ([`super::response::point_of`]) — and whether the run diverged
//! (the plant step's checks, `plant::step::Checks`, which do not depend on any accumulator).
//! The run's other metrics (RMS and largest error, peak current with its clamp-corner
//! detector, peak voltage, saturation, pressure extremes, energy) are never read, so its
//! steps need not accumulate them: with them gone the plant step's outputs that only they
//! read (partner and input-chamber pressures, the electrical power, the quasi-static
//! current, …) are not computed either. `Acc::sample` adds its phasors with this same
//! [`Phasors::sample`], so the point is bitwise the full run's (`scenario::batch` tests it).

use crate::lanes::{Pack, Real};

/// The phasors Σ y e^{−iωt} of output and command over the scored window, for one run
/// (`f64`) or lanes of runs (`scenario::batch`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Phasors<R: Real = f64> {
    pub(super) yr: R,
    pub(super) yi: R,
    pub(super) cr: R,
    pub(super) ci: R,
}

impl<R: Real> Phasors<R> {
    /// Zero phasors (of the lane kind of `like`).
    pub(super) fn new(like: R) -> Self {
        let zero = like.lit(0.0);
        Self {
            yr: zero,
            yi: zero,
            cr: zero,
            ci: zero,
        }
    }

    /// Add one step of the scored window: measured `y` and commanded `y_cmd` signal (deg) and
    /// the command's phasor (`c1`, `s1`) at the end of the step (also `Acc::sample`'s).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    pub(super) fn sample(&mut self, y: R, y_cmd: R, c1: R, s1: R) {
        self.yr = self.yr + y * c1;
        self.yi = self.yi - y * s1;
        self.cr = self.cr + y_cmd * c1;
        self.ci = self.ci - y_cmd * s1;
    }

    /// Lane `i` of lane phasors of kind `K`.
    pub(super) fn lane<K: Pack<L = R>>(&self, i: usize) -> Phasors {
        Phasors {
            yr: K::lane(self.yr, i),
            yi: K::lane(self.yi, i),
            cr: K::lane(self.cr, i),
            ci: K::lane(self.ci, i),
        }
    }
}

impl Phasors {
    /// Amplitude ratio |Y|/|C| (–; 0 without command) and lag of Y behind C (deg, in
    /// (−180°, 180°]) of the output's phasor `yr` + i `yi` and the command's `cr` + i `ci`:
    /// what a sine run reports (`Metrics::amplitude_ratio`, `Metrics::phase_lag_deg`).
    pub(super) fn gain_and_lag(&self) -> (f64, f64) {
        let Self { yr, yi, cr, ci } = *self;
        let ay = yr.hypot(yi);
        let ac = cr.hypot(ci);
        let ratio = if ac > 0.0 { ay / ac } else { 0.0 };
        let mut lag = (ci.atan2(cr) - yi.atan2(yr)).to_degrees();
        if lag > 180.0 {
            lag -= 360.0;
        } else if lag <= -180.0 {
            lag += 360.0;
        }
        (ratio, lag)
    }
}

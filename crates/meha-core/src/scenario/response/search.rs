//! One nonlinear bandwidth search's rules ([`super::search_many`] runs them): per (design,
//! mode, amplitude) a bracket stepped out from a first guess and narrowed to [`BRACKET`],
//! the steps and the predicted crossing (docs/MODEL.md, "How the search steps").

use super::sine::SineSteps;
use super::{BRACKET, CEILING_HZ, ResponsePoint};
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::Gains;
use crate::sizing::Sizing;
use serde::Serialize;

/// One bandwidth search: a design in a mode with its gains, at one amplitude.
#[derive(Debug, Clone, Copy)]
pub struct SearchJob<'a> {
    /// The design.
    pub spec: &'a Spec,
    /// Its sizing.
    pub sizing: &'a Sizing,
    /// Redundancy mode.
    pub mode: Mode,
    /// Gains (resolved once for the design and mode).
    pub gains: Gains,
    /// Command amplitude (deg at the output).
    pub amplitude_deg: f64,
    /// First frequency to try (Hz): the linear bandwidth, or a better guess.
    pub guess_hz: f64,
    /// Step factor of the bracketing (–, > 1): the next frequency tried after the first
    /// point while the bracket is open.
    pub step: f64,
    /// A point already simulated at this amplitude (e.g. the tracking run at the
    /// requirement's frequency), used as the first point instead of a new run.
    pub known: Option<ResponsePoint>,
    /// Typical slope of the margin against ln f near the bandwidth (per unit ln f), when
    /// known ([`LARGE_SIGNAL_SLOPE`]): the bracketing steps from a one-sided point by the
    /// Newton step margin/slope, and from the failing end of a wide bracket likewise.
    pub slope: Option<f64>,
    /// Steps of the sine runs ([`super::search_steps`] of the amplitude; `None`: the
    /// tracking run's default step, the runs of `meha-explore simulate --scenario sine`).
    pub steps: Option<SineSteps>,
}

/// The result of one bandwidth search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchResult {
    /// The bandwidth (Hz): the criterion's crossing interpolated (linearly in log f on
    /// [`ResponsePoint::margin`]) inside the final bracket; 0 below the floor, the ceiling
    /// above it.
    pub bandwidth_hz: f64,
    /// Highest frequency simulated that meets the criterion (Hz; 0 if none).
    pub lo_hz: f64,
    /// Lowest frequency simulated above it that fails (Hz; the ceiling if none).
    pub hi_hz: f64,
    /// Sine runs this search simulated (–).
    pub runs: usize,
    /// Plant steps of those runs (–): the search's cost.
    pub steps: usize,
    /// Of those runs, the scouts (–; [`super::Scouts`]).
    pub scouts: usize,
}

/// Largest upward step of the bracketing from a point that meets the criterion (–): the
/// guesses of the examples' designs lie within a factor 1.2 below the bandwidth.
pub const MAX_STEP_UP: f64 = 1.25;

/// Typical slope of the margin against ln f between a large-signal (±20°) search's first
/// point and the bandwidth (per unit ln f, negative): m/ln(f/f_bw) is 10–19 for 80 % of
/// small.toml's designs (median 14 below the bandwidth, 16 above), against 7–70 at ±4°. The
/// large-signal search's first step is the Newton step −m/16 from it.
pub const LARGE_SIGNAL_SLOPE: f64 = 16.0;

/// Widest bracket in which a search spends two runs straddling its predicted crossing, in
/// units of the final bracket's width ln [`BRACKET`] (–); a wider one gets one run at the
/// prediction.
pub const PAIR_BRACKET: f64 = 2.5;

/// Most rounds of [`super::search_many`] (–): bracketing from a guess a factor 4 off with a step
/// of 1.25 takes 7, narrowing a 1.25 bracket to 1 % about 5.
pub const MAX_ROUNDS: usize = 40;

/// State of one search between rounds.
#[derive(Debug, Clone)]
pub(super) struct Search {
    pub(super) lo: Option<ResponsePoint>,
    pub(super) hi: Option<ResponsePoint>,
    /// The point that was `lo` (or `hi`) before the last one, while no bracket exists: the
    /// secant through both extrapolates the crossing.
    pub(super) prev: Option<ResponsePoint>,
    /// Illinois weights of the lo and hi margins in the interpolation: halved for the end
    /// that stays while the other moves twice in a row (regula falsi would stall there).
    pub(super) weight: (f64, f64),
    /// Which end moved last (true: lo).
    pub(super) last_lo: Option<bool>,
    /// Every point simulated (a third point for the quadratic interpolation).
    pub(super) seen: Vec<ResponsePoint>,
    pub(super) floor: f64,
    pub(super) ceiling: f64,
    pub(super) step: f64,
    pub(super) slope: Option<f64>,
    pub(super) runs: usize,
    pub(super) steps: usize,
    pub(super) scouts: usize,
    pub(super) done: Option<Result<SearchResult, SimError>>,
}

impl Search {
    /// A search with no point yet: the floor (Hz), the step factor of its bracketing (–)
    /// and its typical slope ([`SearchJob::slope`]); the ceiling is [`CEILING_HZ`].
    pub(super) fn new(floor: f64, step: f64, slope: Option<f64>) -> Self {
        Self {
            lo: None,
            hi: None,
            prev: None,
            weight: (1.0, 1.0),
            last_lo: None,
            seen: Vec::new(),
            floor,
            ceiling: CEILING_HZ,
            step,
            slope,
            runs: 0,
            steps: 0,
            scouts: 0,
            done: None,
        }
    }

    pub(super) fn add(&mut self, p: ResponsePoint) {
        self.seen.push(p);
        if p.meets_criterion() {
            if self.lo.is_none_or(|lo| p.frequency_hz > lo.frequency_hz)
                && self.hi.is_none_or(|hi| p.frequency_hz < hi.frequency_hz)
            {
                self.prev = self.lo;
                self.lo = Some(p);
                self.moved(true);
            }
        } else if self.hi.is_none_or(|hi| p.frequency_hz < hi.frequency_hz)
            && self.lo.is_none_or(|lo| p.frequency_hz > lo.frequency_hz)
        {
            self.prev = self.hi;
            self.hi = Some(p);
            self.moved(false);
        }
    }

    fn moved(&mut self, lo: bool) {
        if lo {
            self.weight.0 = 1.0;
            if self.last_lo == Some(true) {
                self.weight.1 *= 0.5;
            }
        } else {
            self.weight.1 = 1.0;
            if self.last_lo == Some(false) {
                self.weight.0 *= 0.5;
            }
        }
        self.last_lo = Some(lo);
    }

    /// The next frequency outwards from the one-sided point `p` (towards higher frequency
    /// when `up`): the predicted crossing 0.45 % beyond (so that the next point likely
    /// brackets it closely) — predicted by the Newton step with the search's typical slope
    /// when it has one, else by the secant of the margin through `p` and the previous point
    /// on the same side — else one [`Search::step`] (no prediction, or one pointing back);
    /// at least 0.45 % and at most a factor [`MAX_STEP_UP`] above, 2 below. (The margin
    /// falls ever faster above the bandwidth, so the secant from two points below it
    /// overshoots.)
    fn outward(&self, p: ResponsePoint, up: bool) -> f64 {
        let (lo_step, hi_step) = (
            self.step.ln(),
            if up { MAX_STEP_UP.ln() } else { 2f64.ln() },
        );
        let beyond = 0.45 * BRACKET.ln();
        let mut d = lo_step;
        if let Some(slope) = self.slope {
            let m = p.margin().clamp(-10.0, 10.0).abs();
            d = (m / slope + beyond).clamp(beyond, hi_step);
        } else if let Some(dx) = self.prev.and_then(|q| secant_beyond(q, p, up)) {
            d = (dx + beyond).clamp(beyond, hi_step);
        }
        p.frequency_hz * if up { d.exp() } else { (-d).exp() }
    }

    /// The predicted crossing (ln Hz) inside the bracket `lo` (meets) … `hi` (fails): for
    /// each of the two conditions that fails at `hi` (gain in dB above −3 dB, lag below 45°
    /// in units of 15°, each smooth in log f where the margin, their minimum, has a kink),
    /// its zero by inverse quadratic interpolation through `lo`, `hi` and the simulated
    /// point nearest the bracket when that lands inside it, else by linear interpolation
    /// (Illinois-weighted ends); the smaller of the two, and whether every prediction that
    /// counted was quadratic.
    pub(super) fn predict(&self, lo: ResponsePoint, hi: ResponsePoint) -> (f64, bool) {
        let (a, b) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
        let third = self
            .seen
            .iter()
            .filter(|p| {
                let x = p.frequency_hz.ln();
                (x - a).abs() > 1e-12 && (x - b).abs() > 1e-12
            })
            .filter(|p| p.amplitude_ratio > 0.0)
            .min_by(|p, q| {
                let d = |r: &ResponsePoint| (r.frequency_hz.ln() - 0.5 * (a + b)).abs();
                d(p).total_cmp(&d(q))
            })
            .copied();
        let mut x = f64::INFINITY;
        let mut quadratic = true;
        for part in [ResponsePoint::gain_part, ResponsePoint::phase_part] {
            let (ya, yb) = (part(&lo).clamp(-10.0, 10.0), part(&hi).clamp(-10.0, 10.0));
            if yb >= 0.0 {
                continue; // this condition holds at hi
            }
            let mut xk = None;
            if let Some(c) = third.filter(|_| hi.amplitude_ratio > 0.0) {
                let (xc, yc) = (c.frequency_hz.ln(), part(&c));
                // Inverse quadratic interpolation: ln f as a quadratic in the condition's
                // value through the three points, at value 0.
                if (ya - yb).abs() > 1e-12 && (ya - yc).abs() > 1e-12 && (yb - yc).abs() > 1e-12 {
                    let q = a * yb * yc / ((ya - yb) * (ya - yc))
                        + b * ya * yc / ((yb - ya) * (yb - yc))
                        + xc * ya * yb / ((yc - ya) * (yc - yb));
                    if q > a && q < b {
                        xk = Some(q);
                    }
                }
            }
            let (xk, q) = xk.map_or_else(
                || {
                    let (wa, wb) = (ya * self.weight.0, yb * self.weight.1);
                    let x = if wa > wb {
                        a + (b - a) * wa / (wa - wb)
                    } else {
                        0.5 * (a + b)
                    };
                    (x, false)
                },
                |x| (x, true),
            );
            if xk < x {
                x = xk;
                quadratic = q;
            }
        }
        if x.is_finite() {
            (x, quadratic)
        } else {
            (0.5 * (a + b), false)
        }
    }

    pub(super) fn finish(&mut self, bandwidth_hz: f64) {
        self.done = Some(Ok(SearchResult {
            bandwidth_hz,
            lo_hz: self.lo.map_or(0.0, |p| p.frequency_hz),
            hi_hz: self.hi.map_or(self.ceiling, |p| p.frequency_hz),
            runs: self.runs,
            steps: self.steps,
            scouts: self.scouts,
        }));
    }

    /// The frequencies to simulate next (none when the search is done).
    pub(super) fn propose(&mut self, out: &mut Vec<f64>) {
        if self.done.is_some() {
            return;
        }
        match (self.lo, self.hi) {
            (None, None) => unreachable!("a search starts with a point"),
            (Some(lo), None) => {
                if lo.frequency_hz >= self.ceiling {
                    self.finish(self.ceiling);
                } else {
                    out.push(self.outward(lo, true).min(self.ceiling));
                }
            }
            (None, Some(hi)) => {
                if hi.frequency_hz <= self.floor {
                    self.finish(0.0);
                } else {
                    out.push(self.outward(hi, false).max(self.floor));
                }
            }
            (Some(lo), Some(hi)) => {
                let (a, b) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
                let (x, quadratic) = self.predict(lo, hi);
                if b - a <= BRACKET.ln() {
                    self.finish(x.exp());
                    return;
                }
                let close = BRACKET.ln();
                let half = 0.45 * close;
                if b - a <= PAIR_BRACKET * close && quadratic {
                    // Close: two runs straddling the predicted crossing close the bracket
                    // when the prediction is within 0.45 %; one suffices when it and an end
                    // of the bracket are within 1 % either way.
                    let (y0, y1) = (x - half, x + half);
                    if y1 - a <= close && y1 < b {
                        out.push(y1.exp());
                    } else if b - y0 <= close && y0 > a {
                        out.push(y0.exp());
                    } else {
                        for y in [y0, y1] {
                            if y > a && y < b {
                                out.push(y.exp());
                            }
                        }
                    }
                    if out.is_empty() {
                        out.push(x.exp());
                    }
                } else {
                    // Safeguarded interpolation (the only one while the bracket is wide or
                    // the prediction a straight line through its ends, which the margin's
                    // curvature puts 1–3 % off): at least a tenth of the bracket from its
                    // ends, so that it shrinks geometrically even where the margin is curved.
                    let mut y = x;
                    if let Some(slope) = self.slope.filter(|_| b - a > 10.0 * close && !quadratic) {
                        // A wide bracket (the tracking run's point at the requirement's
                        // frequency and a guess above the bandwidth, nothing else yet): the
                        // margin falls ever faster above the bandwidth, so a straight line from
                        // the far end lands low; a step from `hi` at the margin's typical slope
                        // there lands closer. (With a third point the quadratic is better.)
                        y = y.max(b + hi.margin().clamp(-10.0, 0.0) / slope);
                    }
                    let y = y.clamp(a + 0.1 * (b - a), b - 0.1 * (b - a));
                    out.push(y.exp());
                }
            }
        }
    }
}

/// How far beyond `p` (in ln f, > 0; towards higher frequency when `up`) the secant of the
/// margin through `q` and `p` crosses zero, if it crosses on that side.
pub(super) fn secant_beyond(q: ResponsePoint, p: ResponsePoint, up: bool) -> Option<f64> {
    let (a, b) = (q.frequency_hz.ln(), p.frequency_hz.ln());
    let (ma, mb) = (q.margin().clamp(-10.0, 10.0), p.margin().clamp(-10.0, 10.0));
    if (ma - mb).abs() > 1e-12 && (a - b).abs() > 1e-12 {
        let x = b - mb * (b - a) / (mb - ma);
        let dx = if up { x - b } else { b - x };
        if dx.is_finite() && dx > 0.0 {
            return Some(dx);
        }
    }
    None
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::scenario::response::{GAIN_LIMIT, GUESS_STEP, LAG_LIMIT_DEG};

    /// A search with `points` (floor 0.75 Hz, step [`GUESS_STEP`], `slope`).
    pub(in crate::scenario::response) fn search(
        points: &[ResponsePoint],
        slope: Option<f64>,
    ) -> Search {
        let mut s = Search::new(0.75, GUESS_STEP, slope);
        for &p in points {
            s.add(p);
        }
        s
    }

    /// A point whose gain is `gain_db` above −3 dB and whose lag is `phase` × 15° below 45°.
    pub(in crate::scenario::response) fn point(
        frequency_hz: f64,
        gain_db: f64,
        phase: f64,
    ) -> ResponsePoint {
        ResponsePoint {
            frequency_hz,
            amplitude_ratio: GAIN_LIMIT * 10f64.powf(gain_db / 20.0),
            phase_lag_deg: LAG_LIMIT_DEG - 15.0 * phase,
        }
    }

    /// Where ln f is a quadratic in the lag condition's value y (ln f = x₀ + c₁y + c₂y²),
    /// the inverse quadratic interpolation through three points is exact: the predicted
    /// crossing is x₀ to 1e-12 (rounding of three products of O(1) terms).
    #[test]
    fn quadratic_prediction_is_exact_on_a_quadratic() {
        let (x0, c1, c2) = (10f64.ln(), -0.04, 0.006);
        let at = |y: f64| point((x0 + c1 * y + c2 * y * y).exp(), 3.0, y);
        let s = search(&[at(1.2), at(-0.9), at(0.4)], None);
        let (x, quadratic) = s.predict(s.lo.unwrap(), s.hi.unwrap());
        assert!(quadratic);
        assert!((x - x0).abs() < 1e-12, "{} vs {}", x.exp(), x0.exp());
    }

    /// Each condition is interpolated on its own: the gain fails at hi, the lag holds there,
    /// so the crossing is the gain's (two thirds of the way in ln f for +2 dB and −1 dB), not
    /// where the margin — their minimum, 0.5 at lo, −1 at hi, kinked between — crosses
    /// (one third of the way).
    #[test]
    fn prediction_follows_the_failing_condition() {
        let (lo, hi) = (point(5.0, 2.0, 0.5), point(6.0, -1.0, 1.0));
        let s = search(&[lo, hi], None);
        let (x, quadratic) = s.predict(s.lo.unwrap(), s.hi.unwrap());
        assert!(!quadratic);
        let want = 5f64.ln() + (6f64 / 5.0).ln() * 2.0 / 3.0;
        assert!((x - want).abs() < 1e-12, "{} vs {}", x.exp(), want.exp());
    }

    /// The bracketing's steps: with a typical slope, the Newton step |m|/slope plus 0.45 %
    /// (so that the next point likely lies just past the crossing), downwards from a failing
    /// point and upwards from a meeting one, the upward step at most [`MAX_STEP_UP`];
    /// without one, a first step of [`GUESS_STEP`], then the secant through the two points
    /// plus 0.45 %. Tolerance 1e-12 relative (a few roundings).
    #[test]
    fn outward_steps() {
        let beyond = 0.45 * BRACKET.ln();
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        let fails = point(6.0, 1.0, -0.8);
        let s = search(&[fails], Some(LARGE_SIGNAL_SLOPE));
        let want = 6.0 * (-(0.8 / LARGE_SIGNAL_SLOPE + beyond)).exp();
        assert!(close(s.outward(fails, false), want));
        let meets = point(4.0, 1.0, 0.6);
        let s = search(&[meets], Some(LARGE_SIGNAL_SLOPE));
        assert!(close(
            s.outward(meets, true),
            4.0 * (0.6 / LARGE_SIGNAL_SLOPE + beyond).exp()
        ));
        let far = point(4.0, 9.0, 9.0);
        assert!(close(
            search(&[far], Some(LARGE_SIGNAL_SLOPE)).outward(far, true),
            4.0 * MAX_STEP_UP
        ));
        let s = search(&[fails], None);
        assert!(close(s.outward(fails, false), 6.0 / GUESS_STEP));
        // Margins −0.8 at 6 Hz and −0.2 at 5.5 Hz: the secant crosses 0 at
        // ln 5.5 − 0.2 (ln 6 − ln 5.5)/0.6.
        let nearer = point(5.5, 1.0, -0.2);
        let s = search(&[fails, nearer], None);
        let x = 5.5f64.ln() - 0.2 * (6f64 / 5.5).ln() / 0.6;
        assert!(close(s.outward(nearer, false), (x - beyond).exp()));
    }
}

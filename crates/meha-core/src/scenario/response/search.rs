//! The nonlinear bandwidth search ([`search_many`]): per (design, mode, amplitude) a bracket
//! stepped out from a first guess and narrowed to [`BRACKET`], every round of all searches
//! one batch of lockstep lanes (docs/MODEL.md, "How the search steps"); with [`Scouts`]
//! ([`search_many_scouted`], the explorer's searches) the crossing is first located by cheap
//! coarse-step runs, the final bracket made of definition runs only.

use super::sine::{SineJob, SineSteps, point_of, sine_jobs_probed};
use super::{BRACKET, CEILING_HZ, FLOOR_FRACTION, ResponsePoint};
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::Gains;
use crate::scenario::run::{Probe, TRANSIENT_S};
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
    /// Of those runs, the scouts (–; [`Scouts`]).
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

/// Most rounds of [`search_many`] (–): bracketing from a guess a factor 4 off with a step
/// of 1.25 takes 7, narrowing a 1.25 bracket to 1 % about 5.
pub const MAX_ROUNDS: usize = 40;

/// State of one search between rounds.
#[derive(Debug, Clone)]
struct Search {
    lo: Option<ResponsePoint>,
    hi: Option<ResponsePoint>,
    /// The point that was `lo` (or `hi`) before the last one, while no bracket exists: the
    /// secant through both extrapolates the crossing.
    prev: Option<ResponsePoint>,
    /// Illinois weights of the lo and hi margins in the interpolation: halved for the end
    /// that stays while the other moves twice in a row (regula falsi would stall there).
    weight: (f64, f64),
    /// Which end moved last (true: lo).
    last_lo: Option<bool>,
    /// Every point simulated (a third point for the quadratic interpolation).
    seen: Vec<ResponsePoint>,
    floor: f64,
    ceiling: f64,
    step: f64,
    slope: Option<f64>,
    runs: usize,
    steps: usize,
    scouts: usize,
    done: Option<Result<SearchResult, SimError>>,
}

impl Search {
    fn add(&mut self, p: ResponsePoint) {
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
    fn predict(&self, lo: ResponsePoint, hi: ResponsePoint) -> (f64, bool) {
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

    fn finish(&mut self, bandwidth_hz: f64) {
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
    fn propose(&mut self, out: &mut Vec<f64>) {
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
fn secant_beyond(q: ResponsePoint, p: ResponsePoint, up: bool) -> Option<f64> {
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

/// Scout runs of a search (issue 16; docs/MODEL.md, "How the search steps"): cheap sine
/// runs — a shorter cold transient and coarser steps than the definition's run — that
/// locate the crossing before any definition run is spent. A scouted search brackets the
/// crossing with scouts (the rules of [`search_many`]) until their bracket is within
/// [`Scouts::bracket`], then places two definition runs straddling the scouts' predicted
/// crossing at ±0.45 % of the final bracket's width; from there on only definition runs
/// count: a scout is never an end of the final bracket and never enters its interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scouts {
    /// Cold transient of a scout run before its scored period (s).
    pub transient_s: f64,
    /// Factor on the largest window and transient steps of the search's runs (–, ≥ 1).
    pub coarsen: f64,
    /// Factor on their stability fractions (–, ≥ 1; 1: where the stability limit binds the
    /// scout's step is the definition's).
    pub safety: f64,
    /// The scouting ends once its bracket is within this (hi/lo, –, ≥ [`BRACKET`]).
    pub bracket: f64,
}

impl Scouts {
    /// The steps of a scout of a search whose runs are at `steps`.
    fn steps(self, steps: SineSteps) -> SineSteps {
        SineSteps {
            window_s: steps.window_s * self.coarsen,
            window_safety: steps.window_safety * self.safety,
            transient_s: steps.transient_s * self.coarsen,
            transient_safety: steps.transient_safety * self.safety,
        }
    }
}

/// The scouts of the small-signal (±4°) searches (issue 16; docs/MODEL.md, "How the search
/// steps"): the definition's 0.2 s transient, steps 5× the ±4° runs' (window 6.65e-4 s,
/// transient 5e-4 s) bounded by 3× their stability fractions (window ≤ 0.3 ×, transient
/// ≤ 0.45 × the limit), scouting to a 3 % bracket: a scout costs ≈ a fifth of a definition
/// run, and the pair straddling its crossing closes the bracket in 91 % of the tuning cut's
/// searches. There −40.5 % plant steps per ±4° search (13 000 → 7 733), on the bench's
/// spread −31.6 % (12 573 → 8 594). A 0.1 s transient instead puts the crossing 0.28 %
/// high (median; p10 0.81 %), so its pairs miss a third of the time.
pub const SMALL_SIGNAL_SCOUTS: Scouts = Scouts {
    transient_s: 0.2,
    coarsen: 5.0,
    safety: 3.0,
    bracket: 1.03,
};

/// The scouts of the large-signal (±20°) searches (issue 16; docs/MODEL.md, "How the search
/// steps"): the definition's 0.2 s transient (a 0.1 or 0.15 s one misses the settling
/// ±20° runs' crossing: its pair closes ≤ 15 % of the searches), steps 8× the ±20° runs'
/// (window 1.6e-3 s, transient 8e-4 s) bounded by 3× their stability fractions, scouting to
/// a 6 % bracket. On the tuning cut −40.7 % plant steps per ±20° search (13 465 → 7 985),
/// on the bench's spread −39.1 % (16 400 → 9 987).
pub const LARGE_SIGNAL_SCOUTS: Scouts = Scouts {
    transient_s: 0.2,
    coarsen: 8.0,
    safety: 3.0,
    bracket: 1.06,
};

/// The scouts of a bandwidth search at ±`amplitude_deg`: [`LARGE_SIGNAL_SCOUTS`] at ±20°,
/// [`SMALL_SIGNAL_SCOUTS`] at ±4°, none at any other amplitude (its runs are at the
/// tracking run's step, [`super::search_steps`]).
pub fn search_scouts(amplitude_deg: f64) -> Option<Scouts> {
    if (amplitude_deg - 20.0).abs() < 1e-9 {
        Some(LARGE_SIGNAL_SCOUTS)
    } else if (amplitude_deg - super::SMALL_SIGNAL_AMPLITUDE_DEG).abs() < 1e-9 {
        Some(SMALL_SIGNAL_SCOUTS)
    } else {
        None
    }
}

/// One sine run of a search, in the order simulated ([`search_many_traced`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRun {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// A scout run (false: a definition run, crest start, 0.2 s cold transient).
    pub scout: bool,
    /// Its plant steps (–).
    pub steps: usize,
    /// Its point (a diverged run fails the criterion: zero gain, 180° lag); `None` when it
    /// ended the search with an error.
    pub point: Option<ResponsePoint>,
}

/// Where a scouted search stands.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Bracketing with scouts.
    Scouting,
    /// The two definition runs straddling the scouts' crossing are simulated.
    Pair,
    /// Definition runs only (the rules of an unscouted search).
    Definition,
}

/// One search of [`search_many_traced`]: the definition runs' search, the scouts' while
/// scouting.
struct Entry {
    def: Search,
    scout: Option<Search>,
    phase: Phase,
    /// ln of [`Scouts::bracket`].
    scout_bracket: f64,
    /// The definition runs of the pair (phase [`Phase::Pair`]).
    pair: Vec<ResponsePoint>,
    /// The scouts' slope of the margin against ln f across their last bracket (negative;
    /// `None` without one).
    scout_slope: Option<f64>,
    trace: Vec<SearchRun>,
}

impl Entry {
    /// The runs to simulate next (frequency, scout?); none when the search is done.
    fn propose(&mut self, tmp: &mut Vec<f64>, out: &mut Vec<(f64, bool)>) {
        if self.def.done.is_some() {
            return;
        }
        let (floor, ceiling) = (self.def.floor, self.def.ceiling);
        match self.phase {
            Phase::Scouting => {
                let sc = self
                    .scout
                    .as_mut()
                    .expect("a scouting search has its scouts");
                let near = match (sc.lo, sc.hi) {
                    (Some(lo), Some(hi))
                        if (hi.frequency_hz / lo.frequency_hz).ln() <= self.scout_bracket =>
                    {
                        Some(sc.predict(lo, hi).0)
                    }
                    _ => None,
                };
                if let (Some(lo), Some(hi)) = (sc.lo, sc.hi) {
                    let (a, b) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
                    let (ma, mb) = (
                        lo.margin().clamp(-10.0, 10.0),
                        hi.margin().clamp(-10.0, 10.0),
                    );
                    let slope = (mb - ma) / (b - a);
                    self.scout_slope = (slope.is_finite() && slope < 0.0).then_some(slope);
                }
                let near = if let Some(x) = near {
                    Ok(x)
                } else {
                    tmp.clear();
                    sc.propose(tmp);
                    match sc.done.take() {
                        None => {
                            out.extend(tmp.iter().map(|&f| (f, true)));
                            return;
                        }
                        // The scouts meet the criterion at the ceiling or fail it at the
                        // floor: one definition run there decides.
                        Some(Ok(r)) if r.bandwidth_hz >= ceiling => Err(ceiling),
                        Some(Ok(r)) if r.bandwidth_hz <= 0.0 => Err(floor),
                        Some(Ok(r)) => Ok(r.bandwidth_hz.ln()),
                        Some(Err(e)) => {
                            self.def.done = Some(Err(e));
                            return;
                        }
                    }
                };
                self.scout = None;
                match near {
                    Ok(x) => {
                        self.phase = Phase::Pair;
                        let half = 0.45 * BRACKET.ln();
                        let n = out.len();
                        for y in [x - half, x + half] {
                            let f = y.exp().clamp(floor, ceiling);
                            if out[n..].iter().all(|&(g, _)| g.to_bits() != f.to_bits()) {
                                out.push((f, false));
                            }
                        }
                    }
                    Err(f) => {
                        self.phase = Phase::Definition;
                        out.push((f, false));
                    }
                }
            }
            Phase::Pair => {
                self.phase = Phase::Definition;
                if let Some(f) = self.beyond_pair() {
                    out.push((f.clamp(floor, ceiling), false));
                } else {
                    tmp.clear();
                    self.def.propose(tmp);
                    out.extend(tmp.iter().map(|&f| (f, false)));
                }
            }
            Phase::Definition => {
                tmp.clear();
                self.def.propose(tmp);
                out.extend(tmp.iter().map(|&f| (f, false)));
            }
        }
    }

    /// When the pair lies on one side of the crossing (the scouts' prediction off by more
    /// than 0.45 %), one definition run 0.45 % beyond the crossing the pair's secant
    /// predicts from its inner point (at most ×[`MAX_STEP_UP`] up, ×2 down; without a
    /// secant one [`Search::step`]), inside the definition runs' bracket if there is one;
    /// `None` when the pair brackets the crossing or does not set the end the step leaves.
    fn beyond_pair(&self) -> Option<f64> {
        let [p, q] = self.pair[..] else { return None };
        let (p0, p1) = if p.frequency_hz < q.frequency_hz {
            (p, q)
        } else {
            (q, p)
        };
        let up = p0.meets_criterion() && p1.meets_criterion();
        let down = !p0.meets_criterion() && !p1.meets_criterion();
        let (near, far) = if up { (p1, p0) } else { (p0, p1) };
        let at_end = if up {
            self.def.lo == Some(near) && self.def.hi.is_none()
        } else {
            down && self.def.hi == Some(near)
        };
        if !at_end || near.frequency_hz >= self.def.ceiling || near.frequency_hz <= self.def.floor {
            return None;
        }
        let beyond = 0.45 * BRACKET.ln();
        let hi_step = if up { MAX_STEP_UP.ln() } else { 2f64.ln() };
        // The scouts' slope over their bracket (a few %) rather than the pair's secant
        // (0.9 %, where the period-to-period jitter of the lag is a tenth of its rise).
        let newton = self
            .scout_slope
            .map(|k| -near.margin().clamp(-10.0, 10.0) / k * if up { 1.0 } else { -1.0 })
            .filter(|dx| dx.is_finite() && *dx > 0.0);
        let d = newton
            .or_else(|| secant_beyond(far, near, up))
            .map_or(self.def.step.ln(), |dx| {
                (dx + beyond).clamp(beyond, hi_step)
            });
        let x = near.frequency_hz.ln();
        let mut y = if up { x + d } else { x - d };
        if let Some(lo) = self.def.lo.filter(|_| down) {
            let a = lo.frequency_hz.ln();
            y = y.max(a + 0.1 * (x - a));
        }
        Some(y.exp())
    }
}

/// Run the bandwidth searches of `jobs`, results in job order. Each round gathers the next
/// one or two frequencies of every unfinished search and simulates them together with
/// [`crate::scenario::simulate_many`] (lanes across jobs and frequencies); a search is done when its
/// bracket [lo (meets), hi (fails)] is within [`BRACKET`], or when it meets the criterion at
/// [`CEILING_HZ`] or fails it at the floor ([`FLOOR_FRACTION`] × the requirement's
/// frequency). A run that diverges fails the criterion at its frequency; any other
/// simulation error (an explicit step above the stability limit, an invalid setting) ends
/// that search with the error.
///
/// The search assumes one crossing near the guess: stepping out from the guess, it stops
/// at the first frequency pair that brackets one. Each job's sine runs are at its
/// [`SearchJob::steps`]; every run is the definition's (no scouts: [`search_many_scouted`]).
pub fn search_many(jobs: &[SearchJob<'_>]) -> Vec<Result<SearchResult, SimError>> {
    search_many_scouted(jobs, |_| None)
}

/// [`search_many`], a search at ±A scouted by `scouts(A)` ([`Scouts`]; only a job with
/// steps of its own, [`SearchJob::steps`], and no explicit `[simulation] dt_s`):
/// [`SearchResult::runs`] and [`SearchResult::steps`] count the scouts too.
pub fn search_many_scouted(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<Result<SearchResult, SimError>> {
    search_many_traced(jobs, scouts)
        .into_iter()
        .map(|(r, _)| r)
        .collect()
}

/// [`search_many_scouted`], with every search's runs in the order simulated.
pub fn search_many_traced(
    jobs: &[SearchJob<'_>],
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<(Result<SearchResult, SimError>, Vec<SearchRun>)> {
    let new_search = |j: &SearchJob<'_>| Search {
        lo: None,
        hi: None,
        prev: None,
        weight: (1.0, 1.0),
        last_lo: None,
        seen: Vec::new(),
        floor: FLOOR_FRACTION * j.spec.requirement.frequency_hz,
        ceiling: CEILING_HZ,
        step: j.step.max(1.0 + 1e-3),
        slope: j.slope,
        runs: 0,
        steps: 0,
        scouts: 0,
        done: None,
    };
    // Scouts need steps of their own: with an explicit `[simulation] dt_s` (used throughout)
    // a scout would cost a definition run.
    let scouted = |j: &SearchJob<'_>| {
        scouts(j.amplitude_deg).filter(|_| j.steps.is_some() && j.spec.simulation.dt_s.is_none())
    };
    let mut searches: Vec<Entry> = jobs
        .iter()
        .map(|j| Entry {
            def: new_search(j),
            scout: scouted(j).map(|_| new_search(j)),
            phase: if scouted(j).is_some() {
                Phase::Scouting
            } else {
                Phase::Definition
            },
            scout_bracket: scouted(j).map_or(0.0, |s| s.bracket.max(BRACKET).ln()),
            pair: Vec::new(),
            scout_slope: None,
            trace: Vec::new(),
        })
        .collect();
    // The first point: the known one, else the guess (a scout when scouting).
    let mut pending: Vec<(usize, f64, bool)> = Vec::new();
    // Searches whose first proposal is already pending (not proposed again in round one).
    let mut started = vec![false; jobs.len()];
    for (i, (j, e)) in jobs.iter().zip(&mut searches).enumerate() {
        let guess = j.guess_hz.clamp(e.def.floor, e.def.ceiling);
        let scout = e.scout.is_some();
        match j.known {
            // Known point and guess together: often a bracket after the first round.
            Some(p) if (guess / p.frequency_hz).ln().abs() > BRACKET.ln() => {
                e.def.add(p);
                if let Some(s) = &mut e.scout {
                    s.add(p);
                }
                pending.push((i, guess, scout));
                started[i] = true;
            }
            Some(p) => {
                e.def.add(p);
                if let Some(s) = &mut e.scout {
                    s.add(p);
                }
            }
            None => {
                pending.push((i, guess, scout));
                started[i] = true;
            }
        }
    }
    // Each search's probe plant and step limit, built by its first run and reused by the
    // others (they differ only in frequency, transient and steps: `Sim::with_probe`, the
    // same bits).
    let mut probes: Vec<Option<Probe>> = vec![None; jobs.len()];
    let (mut tmp, mut next) = (Vec::new(), Vec::new());
    for _round in 0..MAX_ROUNDS {
        for (i, e) in searches.iter_mut().enumerate() {
            if std::mem::take(&mut started[i]) {
                continue; // its first run is pending
            }
            next.clear();
            e.propose(&mut tmp, &mut next);
            pending.extend(next.iter().map(|&(f, scout)| (i, f, scout)));
        }
        if pending.is_empty() {
            break;
        }
        let batch: Vec<SineJob<'_>> = pending
            .iter()
            .map(|&(i, f, scout)| {
                let j = &jobs[i];
                let s = scouted(j).filter(|_| scout);
                SineJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: j.amplitude_deg,
                    frequency_hz: f,
                    transient_s: s.map_or(TRANSIENT_S, |s| s.transient_s),
                    start: None,
                    steps: match s {
                        Some(s) => j.steps.map(|st| s.steps(st)),
                        None => j.steps,
                    },
                }
            })
            .collect();
        let mut batch_probes: Vec<Option<Probe>> =
            pending.iter().map(|&(i, _, _)| probes[i]).collect();
        let (results, counts) = sine_jobs_probed(&batch, &mut batch_probes);
        for (&(i, _, _), p) in pending.iter().zip(batch_probes) {
            probes[i] = probes[i].or(p);
        }
        for ((&(i, f, scout), r), n) in pending.iter().zip(results).zip(counts) {
            let e = &mut searches[i];
            if e.def.done.is_some() {
                continue;
            }
            e.def.runs += 1;
            e.def.steps += n;
            e.def.scouts += usize::from(scout);
            let point = match r {
                Ok((m, _)) => point_of(f, &m),
                // A sine that diverges (lever out of range, pressure, speed) does not meet
                // the criterion at that frequency.
                Err(SimError::Diverged { .. }) => ResponsePoint {
                    frequency_hz: f,
                    amplitude_ratio: 0.0,
                    phase_lag_deg: 180.0,
                },
                Err(err) => {
                    e.trace.push(SearchRun {
                        frequency_hz: f,
                        scout,
                        steps: n,
                        point: None,
                    });
                    e.def.done = Some(Err(err));
                    continue;
                }
            };
            e.trace.push(SearchRun {
                frequency_hz: f,
                scout,
                steps: n,
                point: Some(point),
            });
            if scout {
                if let Some(s) = &mut e.scout {
                    s.add(point);
                }
            } else {
                e.def.add(point);
                if e.phase == Phase::Pair {
                    e.pair.push(point);
                }
            }
        }
        pending.clear();
    }
    searches
        .into_iter()
        .map(|e| {
            let mut s = e.def;
            if s.done.is_none() {
                // Not closed within MAX_ROUNDS (never seen): the best estimate so far.
                let f = match (s.lo, s.hi) {
                    (Some(lo), Some(hi)) => (lo.frequency_hz * hi.frequency_hz).sqrt(),
                    (Some(lo), None) => lo.frequency_hz,
                    _ => 0.0,
                };
                s.finish(f);
            }
            (s.done.expect("every search ends"), e.trace)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::response::{GAIN_LIMIT, GUESS_STEP, LAG_LIMIT_DEG};

    fn search(points: &[ResponsePoint], slope: Option<f64>) -> Search {
        let mut s = Search {
            lo: None,
            hi: None,
            prev: None,
            weight: (1.0, 1.0),
            last_lo: None,
            seen: Vec::new(),
            floor: 0.75,
            ceiling: CEILING_HZ,
            step: GUESS_STEP,
            slope,
            runs: 0,
            steps: 0,
            scouts: 0,
            done: None,
        };
        for &p in points {
            s.add(p);
        }
        s
    }

    /// A point whose gain is `gain_db` above −3 dB and whose lag is `phase` × 15° below 45°.
    fn point(frequency_hz: f64, gain_db: f64, phase: f64) -> ResponsePoint {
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

    /// A pair that misses the crossing (both meet, or both fail): one definition run 0.45 %
    /// beyond the crossing the scouts' slope predicts from the pair's inner point (Newton
    /// with the slope across the scouts' bracket, not the pair's own secant); none when the
    /// pair brackets the crossing. Tolerance 1e-12 relative (a few roundings).
    #[test]
    fn a_missed_pair_steps_past_the_crossing_at_the_scouts_slope() {
        let beyond = 0.45 * BRACKET.ln();
        let entry = |pair: [ResponsePoint; 2], slope: f64| {
            let mut def = search(&[], None);
            for p in pair {
                def.add(p);
            }
            Entry {
                def,
                scout: None,
                phase: Phase::Pair,
                scout_bracket: 1.03f64.ln(),
                pair: pair.to_vec(),
                scout_slope: Some(slope),
                trace: Vec::new(),
            }
        };
        // Both meet (margins 0.3 and 0.2; the lag binds): Newton from the upper at slope −20.
        let e = entry([point(10.0, 3.0, 0.3), point(10.09, 3.0, 0.2)], -20.0);
        let want = 10.09 * (0.2 / 20.0 + beyond).exp();
        assert!((e.beyond_pair().unwrap() / want - 1.0).abs() < 1e-12);
        // Both fail (margins −0.1 and −0.3): from the lower one, downwards.
        let e = entry([point(10.0, 3.0, -0.1), point(10.09, 3.0, -0.3)], -20.0);
        let want = 10.0 * (-(0.1 / 20.0 + beyond)).exp();
        assert!((e.beyond_pair().unwrap() / want - 1.0).abs() < 1e-12);
        // A bracketing pair needs no step.
        let e = entry([point(10.0, 3.0, 0.1), point(10.09, 3.0, -0.1)], -20.0);
        assert!(e.beyond_pair().is_none());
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

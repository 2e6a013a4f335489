//! Frequency response and bandwidth (thesis sec. 2.2, Table 2-2, sec. 5.4 / Fig. 5-40).
//!
//! * **Linear**: the closed loop δ/δ_cmd of the plant linearised at neutral
//!   ([`crate::plant::linear`]) over frequency; [`linear_bandwidth`] is the highest frequency
//!   up to which the gain stays ≥ 1/√2 (−3 dB) and the lag ≤ 45° (sec. 2.2's criterion),
//!   reported with the frequencies where each condition first fails.
//! * **Nonlinear**: crest-started sine runs of the full plant ([`sine_run`]), gain and phase
//!   by the whole-period projection of the scored window; [`bandwidths_many`] finds for many
//!   (design, mode) jobs at once the highest frequency meeting the same criterion at ±4°
//!   (Table 2-2, small signal) and at the requirement's amplitude (large signal): a bracket
//!   stepped out from the linear bandwidth, then narrowed to 1 % — every round one batch of
//!   [`super::simulate_many`] lanes across all jobs.

use super::command::{CommandUnit, Scenario, SineStart};
use super::metrics::Metrics;
use super::run::{GainsChoice, Run};
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::linear::{Linear, Transfer};
use crate::plant::{Gains, Partner, Plant};
use crate::sizing::Sizing;
use serde::Serialize;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Gain at the bandwidth (–): −3 dB (sec. 2.2).
pub const GAIN_LIMIT: f64 = FRAC_1_SQRT_2;
/// Lag at the bandwidth (deg): −45° (sec. 2.2).
pub const LAG_LIMIT_DEG: f64 = 45.0;
/// Amplitude of the small-signal bandwidth (deg): Table 2-2's "Bandwidth 3 Hz ±4°".
pub const SMALL_SIGNAL_AMPLITUDE_DEG: f64 = 4.0;
/// Final bracket of the nonlinear searches: hi/lo ≤ this (–), "bisected to 1 %".
pub const BRACKET: f64 = 1.01;
/// Lowest frequency the nonlinear searches go to, as a fraction of the requirement's
/// frequency (–): a design that fails the criterion there reports a bandwidth of 0. One
/// period at 0.75 Hz is 26 700 steps of 5e-5 s (3.6 tracking runs); a design whose
/// bandwidth is a quarter of the requirement is out of the running anyway.
pub const FLOOR_FRACTION: f64 = 0.25;
/// Highest frequency the nonlinear searches go to (Hz): a design meeting the criterion
/// there reports this value. Above every linear bandwidth of the examples (≤ 65 Hz).
pub const CEILING_HZ: f64 = 100.0;
/// Lowest frequency of the linear scan (Hz): the loop's slowest dynamics (leakage creep
/// under the hinge load, ≈ 1e-5 rad/s) lie far below it.
pub const LINEAR_START_HZ: f64 = 0.1;
/// Highest frequency of the linear scan (Hz).
pub const LINEAR_END_HZ: f64 = 1e3;

/// The linear bandwidth and its two conditions (Hz).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LinearBandwidth {
    /// The criterion: the first frequency where the gain falls below 1/√2 or the lag
    /// exceeds 45° (the smaller of the two below).
    pub bandwidth_hz: f64,
    /// First frequency where the gain falls below 1/√2 (−3 dB).
    pub gain_hz: f64,
    /// First frequency where the lag exceeds 45°.
    pub phase_hz: f64,
}

/// One point of a frequency response: amplitude ratio (–) and lag (deg, positive behind).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ResponsePoint {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// |δ|/|δ_cmd| at that frequency (–).
    pub amplitude_ratio: f64,
    /// Phase lag of δ behind δ_cmd (deg).
    pub phase_lag_deg: f64,
}

impl ResponsePoint {
    /// Gain in dB.
    pub fn gain_db(&self) -> f64 {
        20.0 * self.amplitude_ratio.log10()
    }

    /// Whether the bandwidth criterion holds here.
    pub fn meets_criterion(&self) -> bool {
        self.amplitude_ratio >= GAIN_LIMIT && self.phase_lag_deg <= LAG_LIMIT_DEG
    }

    /// Signed distance to the criterion's boundary (≥ 0 when it holds): the smaller of the
    /// gain above −3 dB (dB) and the lag below 45° in units of 15° (a first-order lag
    /// crosses −45° losing about 1 dB per 15°).
    pub fn margin(&self) -> f64 {
        self.gain_part().min(self.phase_part())
    }

    /// The gain condition's part of [`ResponsePoint::margin`]: dB above −3 dB.
    pub fn gain_part(&self) -> f64 {
        20.0 * (self.amplitude_ratio / GAIN_LIMIT).log10()
    }

    /// The lag condition's part of [`ResponsePoint::margin`]: the lag below 45° in units of
    /// 15°.
    pub fn phase_part(&self) -> f64 {
        (LAG_LIMIT_DEG - self.phase_lag_deg) / 15.0
    }
}

/// The linearised closed loop of `spec`/`sizing` in `mode` with `gains`.
pub fn linear_model(
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    gains: Gains,
) -> Result<Linear, SimError> {
    let plant = Plant::new(spec, sizing, gains, super::run::DT_MAX, 0.5)?;
    Ok(Linear::new(&plant, Partner::of(mode)))
}

/// The linear closed-loop response at `frequency_hz` of the deflection transfer `t`.
pub fn linear_point(t: &Transfer<1>, frequency_hz: f64, near_lag_deg: f64) -> ResponsePoint {
    let [h] = t.eval(2.0 * PI * frequency_hz);
    let mut lag = -h.arg().to_degrees();
    lag += 360.0 * ((near_lag_deg - lag) / 360.0).round();
    ResponsePoint {
        frequency_hz,
        amplitude_ratio: h.norm(),
        phase_lag_deg: lag,
    }
}

/// The linear response at each of `frequencies_hz` (ascending), the lag unwrapped along
/// them from the first (taken in (−180°, 180°]).
pub fn linear_response(t: &Transfer<1>, frequencies_hz: &[f64]) -> Vec<ResponsePoint> {
    let mut near = 0.0;
    frequencies_hz
        .iter()
        .map(|&f| {
            let p = linear_point(t, f, near);
            near = p.phase_lag_deg;
            p
        })
        .collect()
}

/// The linear bandwidth of the deflection transfer `t` (sec. 2.2's criterion): a scan of
/// 10 points per decade from [`LINEAR_START_HZ`] (lag unwrapped along it) to the first
/// failure of each condition, refined by regula falsi (Illinois) in log f to 1e-9 relative.
/// A condition that fails at the start reports 0; one that never fails up to
/// [`LINEAR_END_HZ`] reports that frequency.
pub fn linear_bandwidth(t: &Transfer<1>) -> LinearBandwidth {
    let ratio = 10f64.powf(1.0 / 10.0);
    let first = linear_point(t, LINEAR_START_HZ, 0.0);
    let gain = |p: &ResponsePoint| (p.amplitude_ratio / GAIN_LIMIT).ln();
    let phase = |p: &ResponsePoint| (LAG_LIMIT_DEG - p.phase_lag_deg) / LAG_LIMIT_DEG;
    let refine = |lo: ResponsePoint, hi: ResponsePoint, g: &dyn Fn(&ResponsePoint) -> f64| {
        let (mut lo, mut hi) = (lo, hi);
        let (mut glo, mut ghi) = (g(&lo), g(&hi));
        let mut side = 0_i8;
        for _ in 0..60 {
            let (x0, x1) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
            if x1 - x0 < 1e-9 {
                break;
            }
            let x = if glo > ghi {
                (x0 + glo * (x1 - x0) / (glo - ghi)).clamp(x0, x1)
            } else {
                0.5 * (x0 + x1)
            };
            let m = linear_point(t, x.exp(), lo.phase_lag_deg);
            let gm = g(&m);
            if gm >= 0.0 {
                lo = m;
                glo = gm;
                if side == 1 {
                    ghi *= 0.5;
                }
                side = 1;
            } else {
                hi = m;
                ghi = gm;
                if side == -1 {
                    glo *= 0.5;
                }
                side = -1;
            }
        }
        (lo.frequency_hz * hi.frequency_hz).sqrt()
    };
    let mut gain_hz = (gain(&first) < 0.0).then_some(0.0);
    let mut phase_hz = (phase(&first) < 0.0).then_some(0.0);
    let mut prev = first;
    while gain_hz.is_none() || phase_hz.is_none() {
        let f = prev.frequency_hz * ratio;
        if f > LINEAR_END_HZ {
            break;
        }
        let p = linear_point(t, f, prev.phase_lag_deg);
        if gain_hz.is_none() && gain(&p) < 0.0 {
            gain_hz = Some(refine(prev, p, &gain));
        }
        if phase_hz.is_none() && phase(&p) < 0.0 {
            phase_hz = Some(refine(prev, p, &phase));
        }
        prev = p;
    }
    let gain_hz = gain_hz.unwrap_or(LINEAR_END_HZ);
    let phase_hz = phase_hz.unwrap_or(LINEAR_END_HZ);
    LinearBandwidth {
        bandwidth_hz: gain_hz.min(phase_hz),
        gain_hz,
        phase_hz,
    }
}

/// The nonlinear run of one frequency-response point: ±`amplitude_deg` at the output at
/// `frequency_hz`, crest start ([`SineStart::Crest`]: transient 0.2 s, then one whole
/// period scored), in `mode` with `gains`, the spec's `[simulation] dt_s` (default: chosen
/// per design). The same run as `meha-explore simulate --scenario sine` with these values.
pub fn sine_run(amplitude_deg: f64, frequency_hz: f64, mode: Mode, gains: Gains) -> Run {
    Run {
        scenario: Scenario::Sine {
            amplitude: amplitude_deg,
            unit: CommandUnit::Deg,
            frequency_hz,
            duration_s: None,
            start: SineStart::Crest,
        },
        mode,
        dt_s: None,
        gains: Some(GainsChoice::Explicit(gains)),
        fault_at_s: None,
    }
}

/// The response point a sine run's metrics report.
pub fn point_of(frequency_hz: f64, m: &Metrics) -> ResponsePoint {
    ResponsePoint {
        frequency_hz,
        amplitude_ratio: m.amplitude_ratio.unwrap_or(0.0),
        phase_lag_deg: m.phase_lag_deg.unwrap_or(180.0),
    }
}

/// Where a ±`amplitude_deg` sine first needs more than the motor can give (Hz): the
/// smaller of the frequency at which the rigid-transmission voltage
/// θ̂ |R/K_t (K_g − (J_m + J_L) ω²) + j K_m ω| plus the kinetic friction's R I reaches the
/// supply, and the one at which the peak motor speed θ̂ ω reaches its limit (θ̂ = N_δ ×
/// amplitude, the two-inertia quantities of [`crate::plant::tuning::TwoInertia`]). A
/// sizing estimate for the searches' first guesses (the criterion fails 10–40 % above it,
/// where the saturated part of the period has grown); 0 when the sine saturates at every
/// frequency.
pub fn saturation_hz(
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    amplitude_deg: f64,
) -> Result<f64, SimError> {
    let plant = Plant::new(spec, sizing, Gains::default(), super::run::DT_MAX, 0.5)?;
    let partner = Partner::of(mode);
    let ti = crate::plant::tuning::TwoInertia::of(&plant, partner);
    let (_, arm, _) = plant.lever.eval(0.0);
    let theta = arm * plant.motor_per_piston * amplitude_deg.to_radians().abs();
    let e = &plant.electrics;
    // Running friction at the accumulator pressure on both sides (its pressure terms at the
    // loaded crest would add more; an estimate for a guess).
    let p_acc = plant.accumulator.pressure(sizing.accumulator_compression_m);
    let running = plant.friction_motor.at(2.0 * p_acc, 0.0).fc;
    let friction = running / e.torque_constant * e.resistance;
    let budget = spec.limits.supply_voltage_v - friction;
    let j = ti.j_motor + ti.j_load;
    let volts = |w: f64| {
        let re = e.resistance / e.torque_constant * (ti.k_ground - j * w * w);
        theta * re.hypot(e.back_emf * w)
    };
    let w_rate = plant.limits.speed / theta.max(1e-12);
    // Above √(K_g/J) (inertia and hinge cancel) the voltage only grows: bisect there.
    let (mut lo, mut hi) = ((ti.k_ground / j).sqrt().min(w_rate), w_rate);
    if volts(hi) <= budget {
        return Ok(w_rate / (2.0 * PI));
    }
    if volts(lo) > budget {
        return Ok(0.0);
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if volts(m) > budget {
            hi = m;
        } else {
            lo = m;
        }
    }
    Ok(lo / (2.0 * PI))
}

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
        } else if let Some(q) = self.prev {
            let (a, b) = (q.frequency_hz.ln(), p.frequency_hz.ln());
            let (ma, mb) = (q.margin().clamp(-10.0, 10.0), p.margin().clamp(-10.0, 10.0));
            if (ma - mb).abs() > 1e-12 && (a - b).abs() > 1e-12 {
                let x = b - mb * (b - a) / (mb - ma);
                let dx = if up { x - b } else { b - x };
                if dx.is_finite() && dx > 0.0 {
                    d = (dx + beyond).clamp(beyond, hi_step);
                }
            }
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

/// Run the bandwidth searches of `jobs`, results in job order. Each round gathers the next
/// one or two frequencies of every unfinished search and simulates them together with
/// [`super::simulate_many`] (lanes across jobs and frequencies); a search is done when its
/// bracket [lo (meets), hi (fails)] is within [`BRACKET`], or when it meets the criterion at
/// [`CEILING_HZ`] or fails it at the floor ([`FLOOR_FRACTION`] × the requirement's
/// frequency). A run that diverges fails the criterion at its frequency; any other
/// simulation error (an explicit step above the stability limit, an invalid setting) ends
/// that search with the error.
///
/// The search assumes one crossing near the guess: stepping out from the guess, it stops
/// at the first frequency pair that brackets one.
pub fn search_many(jobs: &[SearchJob<'_>]) -> Vec<Result<SearchResult, SimError>> {
    let mut searches: Vec<Search> = jobs
        .iter()
        .map(|j| Search {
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
            done: None,
        })
        .collect();
    // The first point: the known one, else the guess.
    let mut pending: Vec<(usize, f64)> = Vec::new();
    // Searches whose first proposal is already pending (not proposed again in round one).
    let mut started = vec![false; jobs.len()];
    for (i, (j, s)) in jobs.iter().zip(&mut searches).enumerate() {
        let guess = j.guess_hz.clamp(s.floor, s.ceiling);
        match j.known {
            // Known point and guess together: often a bracket after the first round.
            Some(p) if (guess / p.frequency_hz).ln().abs() > BRACKET.ln() => {
                s.add(p);
                pending.push((i, guess));
                started[i] = true;
            }
            Some(p) => s.add(p),
            None => {
                pending.push((i, guess));
                started[i] = true;
            }
        }
    }
    let mut next = Vec::new();
    for _round in 0..MAX_ROUNDS {
        for (i, s) in searches.iter_mut().enumerate() {
            if std::mem::take(&mut started[i]) {
                continue; // its first run is pending
            }
            next.clear();
            s.propose(&mut next);
            pending.extend(next.iter().map(|&f| (i, f)));
        }
        if pending.is_empty() {
            break;
        }
        let runs: Vec<Run> = pending
            .iter()
            .map(|&(i, f)| sine_run(jobs[i].amplitude_deg, f, jobs[i].mode, jobs[i].gains))
            .collect();
        let batch: Vec<(&Spec, &Sizing, &Run)> = pending
            .iter()
            .zip(&runs)
            .map(|(&(i, _), r)| (jobs[i].spec, jobs[i].sizing, r))
            .collect();
        let results = super::simulate_many(&batch);
        for (&(i, f), r) in pending.iter().zip(results) {
            let s = &mut searches[i];
            if s.done.is_some() {
                continue;
            }
            s.runs += 1;
            match r {
                Ok(m) => s.add(point_of(f, &m)),
                // A sine that diverges (lever out of range, pressure, speed) does not meet
                // the criterion at that frequency.
                Err(SimError::Diverged { .. }) => s.add(ResponsePoint {
                    frequency_hz: f,
                    amplitude_ratio: 0.0,
                    phase_lag_deg: 180.0,
                }),
                Err(e) => s.done = Some(Err(e)),
            }
        }
        pending.clear();
    }
    searches
        .into_iter()
        .map(|mut s| {
            if s.done.is_none() {
                // Not closed within MAX_ROUNDS (never seen): the best estimate so far.
                let f = match (s.lo, s.hi) {
                    (Some(lo), Some(hi)) => (lo.frequency_hz * hi.frequency_hz).sqrt(),
                    (Some(lo), None) => lo.frequency_hz,
                    _ => 0.0,
                };
                s.finish(f);
            }
            s.done.expect("every search ends")
        })
        .collect()
}

/// Step factor of the bracketing after a first guess from [`saturation_hz`] (–): the guesses
/// of the examples' designs are within 15 % of the bandwidth.
pub const GUESS_STEP: f64 = 1.1;
/// First guess of the small-signal search: min(this × linear bandwidth, [`SMALL_GUESS`] ×
/// the ±4° saturation frequency) (–): friction alone puts the nonlinear bandwidth 0–10 %
/// below the linear one.
pub const LINEAR_GUESS: f64 = 0.95;
/// See [`LINEAR_GUESS`]: the ±4° criterion fails −10…+35 % (median 16 %) above
/// [`saturation_hz`].
pub const SMALL_GUESS: f64 = 1.15;
/// First guess of the large-signal search: [`LARGE_GUESS`] × the saturation frequency at
/// the requirement's amplitude (the criterion fails 7–60 %, median 30 %, above it), at most
/// the linear guess.
pub const LARGE_GUESS: f64 = 1.3;

/// Bounds of the large-signal search's first guess, as multiples of the small-signal
/// bandwidth (–): on small.toml's designs (both modes) the ±20° bandwidth is 0.31–0.79 ×
/// the ±4° one, 0.33–0.63 for 96 % of them (median 0.43, between the speed limit's 4/20
/// and the voltage limit's √(4/20)); the saturation estimate alone is 2–3× high for some.
pub const LARGE_PER_SMALL: (f64, f64) = (0.35, 0.65);

/// The smaller of the two guesses; the linear one alone when the saturation estimate is 0
/// (a sine that saturates at every frequency by the estimate's rigid model).
fn guess(linear: f64, saturation: f64) -> f64 {
    if saturation > 0.0 {
        linear.min(saturation)
    } else {
        linear
    }
}

/// The three bandwidths of one design in one mode, and the gains behind them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bandwidths {
    /// The gains of every run (the tracking run's).
    pub gains: Gains,
    /// The linear bandwidth and its two conditions.
    pub linear: LinearBandwidth,
    /// At ±[`SMALL_SIGNAL_AMPLITUDE_DEG`] (`None` when not searched).
    pub small_signal: Option<SearchResult>,
    /// At ± the requirement's amplitude (`None` when not searched).
    pub large_signal: Option<SearchResult>,
}

/// One design in one mode for [`bandwidths_many`].
#[derive(Debug, Clone, Copy)]
pub struct BandwidthJob<'a> {
    /// The design.
    pub spec: &'a Spec,
    /// Its sizing.
    pub sizing: &'a Sizing,
    /// Redundancy mode.
    pub mode: Mode,
    /// Gains (resolved once: `resolve_gains` of the spec's `[controller]`).
    pub gains: Gains,
    /// The tracking run at the requirement's amplitude and frequency with these gains,
    /// when already simulated: the large-signal search's first point.
    pub tracking: Option<&'a Metrics>,
    /// Search the two nonlinear bandwidths (false: the linear one only).
    pub nonlinear: bool,
}

/// The bandwidths of every job, in job order: the linear one from the linearised loop, the
/// nonlinear ones by [`search_many`] — the small-signal searches of all jobs together (their
/// runs share lanes), then all large-signal ones, each first guess bounded by
/// [`LARGE_PER_SMALL`] × the design's small-signal bandwidth. Errors: the plant cannot be built, a sine run
/// failed (divergence, step limit).
pub fn bandwidths_many(jobs: &[BandwidthJob<'_>]) -> Vec<Result<Bandwidths, SimError>> {
    let mut out: Vec<Result<Bandwidths, SimError>> = Vec::with_capacity(jobs.len());
    let mut searches: Vec<SearchJob<'_>> = Vec::new();
    let mut slot: Vec<Option<usize>> = Vec::with_capacity(jobs.len());
    for j in jobs {
        let prepared = (|| {
            let lin = linear_model(j.spec, j.sizing, j.mode, j.gains)?;
            let linear = linear_bandwidth(&lin.closed_loop());
            let b = Bandwidths {
                gains: j.gains,
                linear,
                small_signal: None,
                large_signal: None,
            };
            if !j.nonlinear {
                return Ok((b, None));
            }
            let req = &j.spec.requirement;
            let lin_guess = LINEAR_GUESS * linear.bandwidth_hz;
            let sat_small = saturation_hz(j.spec, j.sizing, j.mode, SMALL_SIGNAL_AMPLITUDE_DEG)?;
            let sat_large = saturation_hz(j.spec, j.sizing, j.mode, req.amplitude_deg)?;
            let small = SearchJob {
                spec: j.spec,
                sizing: j.sizing,
                mode: j.mode,
                gains: j.gains,
                amplitude_deg: SMALL_SIGNAL_AMPLITUDE_DEG,
                guess_hz: guess(lin_guess, SMALL_GUESS * sat_small),
                step: GUESS_STEP,
                known: None,
                slope: None,
            };
            let large = SearchJob {
                amplitude_deg: req.amplitude_deg,
                guess_hz: guess(lin_guess, LARGE_GUESS * sat_large),
                // The tracking run is this search's run at the requirement's frequency unless
                // `[simulation] duration_s` scores it over other periods.
                known: j
                    .tracking
                    .filter(|_| j.spec.simulation.duration_s.is_none())
                    .map(|m| point_of(req.frequency_hz, m)),
                slope: Some(LARGE_SIGNAL_SLOPE),
                ..small
            };
            Ok((b, Some([small, large])))
        })();
        match prepared {
            Ok((b, pair)) => {
                slot.push(pair.map(|p| {
                    searches.extend(p);
                    searches.len() - 2
                }));
                out.push(Ok(b));
            }
            Err(e) => {
                slot.push(None);
                out.push(Err(e));
            }
        }
    }
    // The small-signal searches first: their bandwidths bound the large-signal guesses.
    let small: Vec<SearchJob<'_>> = searches.iter().step_by(2).copied().collect();
    let found_small = search_many(&small);
    let large: Vec<SearchJob<'_>> = searches
        .iter()
        .skip(1)
        .step_by(2)
        .zip(&found_small)
        .map(|(j, s)| match s {
            Ok(s) if s.bandwidth_hz > 0.0 && s.bandwidth_hz < CEILING_HZ => SearchJob {
                guess_hz: j.guess_hz.clamp(
                    LARGE_PER_SMALL.0 * s.bandwidth_hz,
                    LARGE_PER_SMALL.1 * s.bandwidth_hz,
                ),
                ..*j
            },
            _ => *j,
        })
        .collect();
    let found_large = search_many(&large);
    for (o, s) in out.iter_mut().zip(slot) {
        let (Ok(b), Some(i)) = (o.as_mut(), s) else {
            continue;
        };
        match (&found_small[i / 2], &found_large[i / 2]) {
            (Ok(small), Ok(large)) => {
                b.small_signal = Some(*small);
                b.large_signal = Some(*large);
            }
            (Err(e), _) | (_, Err(e)) => *o = Err(e.clone()),
        }
    }
    out
}

/// Add the bandwidths to the tracking results of `jobs` (the explorer's standard run of each
/// design in each mode, e.g. from [`super::tracking_many`]): for every `Ok` result, the linear
/// bandwidth with the gains that run used, and with `nonlinear` the small- and large-signal
/// ones (all searches together, the tracking run as the large-signal search's first point)
/// and the tracking margin. A search that fails (its plant cannot be built, a sine run
/// diverges) turns that job's result into the error.
pub fn add_bandwidths(
    jobs: &[(&Spec, &Sizing, Mode)],
    results: &mut [Result<Metrics, SimError>],
    nonlinear: bool,
) {
    let ok: Vec<usize> = (0..jobs.len()).filter(|&i| results[i].is_ok()).collect();
    let metrics: Vec<Metrics> = ok
        .iter()
        .filter_map(|&i| results[i].as_ref().ok().copied())
        .collect();
    let bj: Vec<BandwidthJob<'_>> = ok
        .iter()
        .zip(&metrics)
        .map(|(&i, m)| {
            let (spec, sizing, mode) = jobs[i];
            BandwidthJob {
                spec,
                sizing,
                mode,
                gains: Gains {
                    kp_position: m.kp_position_per_s,
                    ki_position: m.ki_position_per_s2,
                    kp_speed: m.kp_speed_v_s_per_rad,
                    ki_speed: m.ki_speed_v_per_rad,
                },
                tracking: Some(m),
                nonlinear,
            }
        })
        .collect();
    let found = bandwidths_many(&bj);
    for (&i, b) in ok.iter().zip(found) {
        match b {
            Ok(b) => {
                let Ok(m) = &mut results[i] else { continue };
                m.bandwidth_linear_hz = Some(b.linear.bandwidth_hz);
                m.bandwidth_small_signal_hz = b.small_signal.map(|r| r.bandwidth_hz);
                m.bandwidth_large_signal_hz = b.large_signal.map(|r| r.bandwidth_hz);
                m.tracking_margin = b
                    .large_signal
                    .map(|r| r.bandwidth_hz / jobs[i].0.requirement.frequency_hz);
            }
            Err(e) => results[i] = Err(e),
        }
    }
}

/// What [`frequency_response`] computes.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseRequest {
    /// Redundancy mode.
    pub mode: Mode,
    /// Amplitude of the nonlinear runs (deg at the output), in (0, 90].
    pub amplitude_deg: f64,
    /// Frequencies of the table (Hz), each in (0, 1000].
    pub frequencies_hz: Vec<f64>,
    /// Gains (`None`: the spec's `[controller]`).
    pub gains: Option<GainsChoice>,
    /// Simulate the nonlinear runs and search the nonlinear bandwidths (false: the linear
    /// model only).
    pub nonlinear: bool,
}

/// A design's frequency response in one mode: the linear model and the nonlinear runs at
/// the requested frequencies, the margins of the position loop and the three bandwidths.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Redundancy mode.
    pub mode: Mode,
    /// Amplitude of the nonlinear runs (deg).
    pub amplitude_deg: f64,
    /// The gains of every run and of the linear model.
    pub gains: Gains,
    /// Phase and gain margins of the linearised position loop.
    pub margins: crate::plant::tuning::Margins,
    /// The bandwidths (the nonlinear ones `None` without `nonlinear`).
    pub bandwidths: Bandwidths,
    /// The linear response at each requested frequency.
    pub linear: Vec<ResponsePoint>,
    /// The nonlinear runs at each requested frequency (empty without `nonlinear`); a run
    /// that failed is its error's message.
    pub nonlinear: Vec<Result<ResponsePoint, String>>,
}

/// The frequency response of `spec`/`sizing` for `req`: the linear response at every
/// frequency, and with `req.nonlinear` one crest-started sine run per frequency (all in
/// lockstep lanes, bitwise the scalar [`super::simulate`] of [`sine_run`]) and the small- and
/// large-signal bandwidth searches. Errors: an invalid request (amplitude, frequencies, gains)
/// as [`SimError::Param`] naming the key, value and range; the plant cannot be built; a
/// bandwidth search failed.
pub fn frequency_response(
    spec: &Spec,
    sizing: &Sizing,
    req: &ResponseRequest,
) -> Result<FrequencyResponse, SimError> {
    let bad = |key: &'static str, value: f64, range: &str| {
        SimError::Param(crate::error::ParamError::OutOfRange {
            section: "response",
            key,
            value,
            range: range.into(),
        })
    };
    if !(req.amplitude_deg > 0.0 && req.amplitude_deg <= 90.0) {
        return Err(bad("amplitude_deg", req.amplitude_deg, "(0, 90]"));
    }
    if req.frequencies_hz.is_empty() || req.frequencies_hz.len() > 10_000 {
        return Err(bad(
            "points",
            req.frequencies_hz.len() as f64,
            "1 to 10000 frequencies",
        ));
    }
    if let Some(&f) = req
        .frequencies_hz
        .iter()
        .find(|f| !(**f > 0.0 && **f <= 1000.0))
    {
        return Err(bad("frequency_hz", f, "(0, 1000]"));
    }
    let gains = super::resolve_gains(spec, sizing, req.mode, req.gains.as_ref())?;
    let lin = linear_model(spec, sizing, req.mode, gains)?;
    let mut sorted = req.frequencies_hz.clone();
    sorted.sort_by(f64::total_cmp);
    let closed = lin.closed_loop();
    // The lag unwrapped along the sorted frequencies, then reported in request order.
    let along = linear_response(&closed, &sorted);
    let linear: Vec<ResponsePoint> = req
        .frequencies_hz
        .iter()
        .map(|f| {
            let i = sorted.partition_point(|x| x < f);
            along[i]
        })
        .collect();
    let margins = crate::plant::tuning::margins(&lin.open_loop());
    let job = BandwidthJob {
        spec,
        sizing,
        mode: req.mode,
        gains,
        tracking: None,
        nonlinear: req.nonlinear,
    };
    let bandwidths = bandwidths_many(&[job])
        .pop()
        .expect("one job, one result")?;
    let nonlinear = if req.nonlinear {
        let runs: Vec<Run> = req
            .frequencies_hz
            .iter()
            .map(|&f| sine_run(req.amplitude_deg, f, req.mode, gains))
            .collect();
        let jobs: Vec<(&Spec, &Sizing, &Run)> = runs.iter().map(|r| (spec, sizing, r)).collect();
        let mut points: Vec<Result<ResponsePoint, String>> = super::simulate_many(&jobs)
            .into_iter()
            .zip(&req.frequencies_hz)
            .map(|(r, &f)| r.map(|m| point_of(f, &m)).map_err(|e| e.to_string()))
            .collect();
        // The projection's lag is in (−180°, 180°]: unwrap it along ascending frequency.
        let mut order: Vec<usize> = (0..points.len()).collect();
        order.sort_by(|&a, &b| req.frequencies_hz[a].total_cmp(&req.frequencies_hz[b]));
        let mut near: Option<f64> = None;
        for i in order {
            if let Ok(p) = &mut points[i] {
                if let Some(n) = near {
                    p.phase_lag_deg += 360.0 * ((n - p.phase_lag_deg) / 360.0).round();
                }
                near = Some(p.phase_lag_deg);
            }
        }
        points
    } else {
        Vec::new()
    };
    Ok(FrequencyResponse {
        mode: req.mode,
        amplitude_deg: req.amplitude_deg,
        gains,
        margins,
        bandwidths,
        linear,
        nonlinear,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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

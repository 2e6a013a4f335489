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

use super::metrics::Metrics;
use super::prepare::Probe;
use super::run::{GainsChoice, Run};
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::linear::{DeflectionLoop, Linear, Transfer};
use crate::plant::{Gains, Partner, Plant};
use crate::sizing::Sizing;
use nalgebra::Complex;
use serde::Serialize;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

mod linear;
pub use linear::linear_bandwidth;
mod rounds;
mod search;
mod sine;

pub use rounds::{
    LARGE_SIGNAL_SCOUTS, MAX_SCOUTS, SCOUT_BASE_STEPS, SMALL_SIGNAL_SCOUTS, Scouts, SearchRun,
    search_many, search_many_scouted, search_many_traced, search_scouts,
};
pub use search::{
    LARGE_SIGNAL_SLOPE, MAX_ROUNDS, MAX_STEP_UP, PAIR_BRACKET, SearchJob, SearchResult,
};
pub use sine::{
    EndState, LARGE_SIGNAL_STEPS, SMALL_SIGNAL_STEPS, SineJob, SineSteps, point_of, saturation_hz,
    search_steps, sine_job_scalar, sine_jobs, sine_run,
};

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
/// period at 0.75 Hz is 10 000 steps of the ±4° searches' 1.33e-4 s window (≈ 1.7 tracking
/// runs); a design whose bandwidth is a quarter of the requirement is out of the running
/// anyway.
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

/// A closed-loop deflection response δ/δ_cmd (–) on the imaginary axis: what
/// [`linear_point`], [`linear_response`] and [`linear_bandwidth`] read.
pub trait Deflection {
    /// δ/δ_cmd at ω (rad/s).
    fn deflection(&self, w: f64) -> Complex<f64>;
}

impl Deflection for Transfer<1> {
    #[inline]
    fn deflection(&self, w: f64) -> Complex<f64> {
        self.eval(w)[0]
    }
}

impl Deflection for DeflectionLoop {
    #[inline]
    fn deflection(&self, w: f64) -> Complex<f64> {
        self.eval(w)
    }
}

/// The closed-loop deflection response of `spec`/`sizing` in `mode` with `gains`, as the
/// linear bandwidth reads it ([`DeflectionLoop`]; for the `auto` gains bitwise the response
/// the rule leaves behind, so the explorer takes it from the tracking run's preparation,
/// [`tracking_with_bandwidths`]).
pub fn linear_loop(
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    gains: Gains,
) -> Result<DeflectionLoop, SimError> {
    let plant = Plant::new(
        spec,
        sizing,
        gains,
        super::run::DT_MAX,
        super::run::AUTO_LEVER_RANGE,
    )?;
    Ok(DeflectionLoop::new(&plant, Partner::of(mode)))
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
pub fn linear_point<T: Deflection + ?Sized>(
    t: &T,
    frequency_hz: f64,
    near_lag_deg: f64,
) -> ResponsePoint {
    let h = t.deflection(2.0 * PI * frequency_hz);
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
pub fn linear_response<T: Deflection + ?Sized>(
    t: &T,
    frequencies_hz: &[f64],
) -> Vec<ResponsePoint> {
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

/// Where the linear bandwidth's refinement stops on the condition's value (–; the gain's
/// ln(|H|/0.707), the lag's (45° − lag)/45°): 1e-12 is 4.5e-11° of lag or 1e-12 in ln|H|, a
/// frequency within ≈ 1e-12 relative on the examples' slopes (1.4° per 0.1 % at the −45°
/// point), and above the evaluation's round-off. Without it a converged end could stall the
/// bracket (issue 16: the returned midpoint of a stalled bracket moved the bandwidth by up to
/// 4e-5 under 1e-14 changes of the transfer).
pub const LINEAR_ROOT_TOLERANCE: f64 = 1e-12;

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
    bandwidths_many_at(jobs, search_steps)
}

/// [`bandwidths_many`] with the sine runs of a search at ±A at `steps(A)` (`None`: the
/// tracking run's default step), scouted by [`search_scouts`]; [`bandwidths_many`] uses
/// [`search_steps`]. The step study's entry (docs/MODEL.md, "Step of the search runs").
pub fn bandwidths_many_at(
    jobs: &[BandwidthJob<'_>],
    steps: impl Fn(f64) -> Option<SineSteps>,
) -> Vec<Result<Bandwidths, SimError>> {
    bandwidths_many_known(jobs, &[], &[], steps, search_scouts)
}

/// [`bandwidths_many_at`] with the searches at ±A scouted by `scouts(A)` (`None`: every run
/// the definition's). The scouts study's entry (docs/MODEL.md, "How the search steps").
pub fn bandwidths_many_scouted(
    jobs: &[BandwidthJob<'_>],
    steps: impl Fn(f64) -> Option<SineSteps>,
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<Result<Bandwidths, SimError>> {
    bandwidths_many_known(jobs, &[], &[], steps, scouts)
}

/// [`bandwidths_many_at`], with `known[i]` job i's linear bandwidth where it was already
/// computed ([`tracking_with_bandwidths`]: from the `auto` rule's decomposition, bitwise what
/// [`linear_loop`] gives) and `probes[i]` its tracking run's probe where known (given to its
/// large-signal search, `rounds::search_many_probed`).
fn bandwidths_many_known(
    jobs: &[BandwidthJob<'_>],
    known: &[Option<LinearBandwidth>],
    probes: &[Option<Probe>],
    steps: impl Fn(f64) -> Option<SineSteps>,
    scouts: impl Fn(f64) -> Option<Scouts>,
) -> Vec<Result<Bandwidths, SimError>> {
    let mut out: Vec<Result<Bandwidths, SimError>> = Vec::with_capacity(jobs.len());
    let mut searches: Vec<SearchJob<'_>> = Vec::new();
    let mut slot: Vec<Option<usize>> = Vec::with_capacity(jobs.len());
    let mut last_saturation: Option<(&Spec, &Sizing, Plant)> = None;
    for (i, j) in jobs.iter().enumerate() {
        let prepared = (|| {
            let linear = match known.get(i).copied().flatten() {
                Some(l) => l,
                None => linear_bandwidth(&linear_loop(j.spec, j.sizing, j.mode, j.gains)?),
            };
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
            // One plant for both estimates (issue 16, round ten: the same bits as one each)
            // and for a design's modes, which follow each other (round eleven: it depends on
            // neither mode nor amplitude).
            let plant = match last_saturation {
                Some((s, z, p)) if std::ptr::eq(s, j.spec) && std::ptr::eq(z, j.sizing) => p,
                _ => {
                    let p = sine::saturation_plant(j.spec, j.sizing)?;
                    last_saturation = Some((j.spec, j.sizing, p));
                    p
                }
            };
            let sat_small = sine::saturation_hz_of(
                &plant,
                j.spec,
                j.sizing,
                j.mode,
                SMALL_SIGNAL_AMPLITUDE_DEG,
            );
            let sat_large =
                sine::saturation_hz_of(&plant, j.spec, j.sizing, j.mode, req.amplitude_deg);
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
                steps: steps(SMALL_SIGNAL_AMPLITUDE_DEG),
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
                steps: steps(req.amplitude_deg),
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
    let found_small = search_many_scouted(&small, &scouts);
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
    let large_probes: Vec<Option<Probe>> = slot
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_some())
        .map(|(i, _)| probes.get(i).copied().flatten())
        .collect();
    let found_large = rounds::search_many_probed(&large, &scouts, large_probes);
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
    add_bandwidths_probed(jobs, results, &[], &[], nonlinear);
}

/// The explorer's standard runs with their bandwidths: bitwise [`super::tracking_many`] then
/// [`add_bandwidths`], but the linear bandwidth of a job whose gains the `auto` rule chose
/// comes from the rule's own decomposition of the open loop (no second plant, no second
/// Schur form; docs/MODEL.md, *Linear model*).
pub fn tracking_with_bandwidths(
    jobs: &[(&Spec, &Sizing, Mode)],
    nonlinear: bool,
) -> Vec<Result<Metrics, SimError>> {
    let runs: Vec<Run> = jobs
        .iter()
        .map(|(spec, _, mode)| super::tracking_run(spec, *mode))
        .collect();
    let mut known = Vec::with_capacity(jobs.len());
    // Each tracking run's probe plant and stability limit: the large-signal search's runs
    // share its design, mode, gains and range (±A at the output) and reuse it (issue 16,
    // round ten; `Sim::with_probe` checks that they match).
    let mut probes = Vec::with_capacity(jobs.len());
    // A design's modes follow each other: they share the gain rule's plant and the probe's
    // (issue 16, round eleven; neither depends on the mode, bitwise the same runs).
    let mut rule_plants = super::gains::RulePlants::default();
    let mut last: Option<(&Spec, &Sizing, Probe)> = None;
    let sims: Vec<_> = jobs
        .iter()
        .zip(&runs)
        .map(|(&(spec, sizing, mode), run)| {
            let (gains, shared) = super::gains::resolve_gains_in(
                spec,
                sizing,
                mode,
                run.gains.as_ref(),
                &mut rule_plants,
            )
            .inspect_err(|_| {
                known.push(None);
                probes.push(None);
            })?;
            known.push(shared.map(|l| linear_bandwidth(&l)));
            let same = last
                .as_ref()
                .filter(|(s, z, _)| std::ptr::eq(*s, spec) && std::ptr::eq(*z, sizing))
                .map(|(_, _, p)| p);
            super::run::Sim::with_probe(spec, sizing, run, true, gains, same)
                .map(|(sim, probe)| {
                    last = Some((spec, sizing, probe));
                    probes.push(Some(probe));
                    sim
                })
                .inspect_err(|_| probes.push(None))
        })
        .collect();
    let mut results: Vec<Result<Metrics, SimError>> =
        super::batch::simulate_sims(sims, super::LaneKernel::Auto)
            .into_iter()
            .map(|r| r.map(|(m, _)| m))
            .collect();
    add_bandwidths_probed(jobs, &mut results, &known, &probes, nonlinear);
    results
}

/// [`add_bandwidths`] with `known[i]` job i's linear bandwidth where already computed and
/// `probes[i]` its tracking run's probe where known (the large-signal search's, reused where
/// it matches).
fn add_bandwidths_probed(
    jobs: &[(&Spec, &Sizing, Mode)],
    results: &mut [Result<Metrics, SimError>],
    known: &[Option<LinearBandwidth>],
    probes: &[Option<Probe>],
    nonlinear: bool,
) {
    let ok: Vec<usize> = (0..jobs.len()).filter(|&i| results[i].is_ok()).collect();
    let known: Vec<Option<LinearBandwidth>> = ok
        .iter()
        .map(|&i| known.get(i).copied().flatten())
        .collect();
    let probes: Vec<Option<Probe>> = ok
        .iter()
        .map(|&i| probes.get(i).copied().flatten())
        .collect();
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
    let found = bandwidths_many_known(&bj, &known, &probes, search_steps, search_scouts);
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
/// lockstep lanes, bitwise the scalar [`super::simulate`] of [`sine_run`]: at the tracking
/// run's step, as `meha-explore simulate --scenario sine`) and the small- and large-signal
/// bandwidth searches (their runs at [`search_steps`], as in the explorer). Errors: an invalid request (amplitude, frequencies, gains)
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

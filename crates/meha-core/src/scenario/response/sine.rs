//! The nonlinear response points of the bandwidth searches: the crest-started sine run of
//! one frequency ([`sine_run`], the definition's run), the same with another transient or
//! warm-started from an earlier run's end ([`SineJob`], [`sine_jobs`]), the point a run
//! reports ([`point_of`]) and the saturation estimate behind the searches' first guesses
//! ([`saturation_hz`]).

use super::ResponsePoint;
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::{Gains, Partner, Plant};
use crate::scenario::command::{CommandUnit, Scenario, SineStart};
use crate::scenario::metrics::Metrics;
use crate::scenario::prepare::{Draft, Probe};
use crate::scenario::run::{GainsChoice, Run, resolve_gains};
use crate::sizing::Sizing;
use std::f64::consts::PI;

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

/// Where a sine run ended: the plant's state after its last step and the command's phase
/// there (rad, the crest 0) — the start of a warm-started run ([`SineJob::start`]).
#[derive(Debug, Clone, Copy)]
pub struct EndState {
    /// The plant's state after the last step.
    pub state: crate::plant::State,
    /// The command's phase at that instant (rad, in (−π, π]; the crest is 0).
    pub phase: f64,
}

/// The steps of a sine run of its own, instead of the tracking run's default
/// (docs/MODEL.md, "Step of the search runs"): the scored window at
/// min(`window_s`, `window_safety` × the stability limit `stability::step_limit`), lowered
/// to divide the period, the transient at min(`transient_s`, `transient_safety` × the
/// limit), lowered to divide the transient. Only for runs on the default step: an explicit
/// `[simulation] dt_s` is used throughout, as in every run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineSteps {
    /// Largest window step (s).
    pub window_s: f64,
    /// Largest window step as a fraction of the stability limit (–).
    pub window_safety: f64,
    /// Largest transient step (s).
    pub transient_s: f64,
    /// Largest transient step as a fraction of the stability limit (–).
    pub transient_safety: f64,
}

/// The steps of the large-signal (±20°) searches' sine runs (issue 16; docs/MODEL.md, "Step
/// of the search runs"): since round eight window 3e-4 s, transient 4e-4 s (2e-4 / 2e-4 s in
/// round seven, the transient 1e-4 s before the leapfrog's start), bounded by the stability
/// limit as the tracking run's steps are (window ≤ 0.1 ×, transient ≤ 0.15 × the limit
/// `stability::step_limit`; a bound transient on the ladder of `on_ladder`). A search reads
/// only each run's amplitude ratio and lag, whole-period projections, which converge at a
/// coarser step than the stick–slip peaks that set the tracking run's step. Against the same
/// searches at 1e-5 s throughout, on every 37th feasible design of `examples/quick.toml`
/// (2 356 unscouted searches, every lead; the plant of round eight): median 0.027 %, p99
/// 0.082 %, max 0.105 % (round seven's steps: 0.015 / 0.058 / 0.081 %), 6 203 plant steps
/// per search against 9 012; on the convergence study's designs within 0.452 %, on the
/// bench's spread within 0.426 % (both the 1 % bracket's spread: round seven's steps 0.453 /
/// 0.428 % there).
pub const LARGE_SIGNAL_STEPS: SineSteps = SineSteps {
    window_s: 3e-4,
    window_safety: 0.1,
    transient_s: 4e-4,
    transient_safety: 0.15,
};

/// The steps of the small-signal (±4°) searches' sine runs (issue 16): since round eight
/// window 2e-4 s, transient 3e-4 s (round seven: both 2e-4 s; round five 1.33e-4 / 1e-4 s),
/// bounded by the stability limit as [`LARGE_SIGNAL_STEPS`] is. On the 2 630 unscouted ±4°
/// searches of `examples/quick.toml`'s lead-2…3 mm designs (both modes; the ones a coarser
/// transient moved most before the leapfrog's start) against the search at 1e-5 s, with the
/// plant of round eight: median 0.048 %, p99 0.139 %, max 0.560 % — one search over 0.5 %,
/// a final bracket placed differently (4 runs against 5); round seven's steps 0.037 /
/// 0.104 / 0.655 %, also one over — 5 801 plant steps per search against 7 275; on the
/// convergence study's designs 0.110 %, on the bench's spread 0.163 % (docs/MODEL.md, "Step
/// of the search runs").
pub const SMALL_SIGNAL_STEPS: SineSteps = SineSteps {
    window_s: 2e-4,
    window_safety: 0.1,
    transient_s: 3e-4,
    transient_safety: 0.15,
};

/// The steps of a bandwidth search's sine runs at ±`amplitude_deg`: [`LARGE_SIGNAL_STEPS`]
/// at ±20° (Table 2-2's requirement), [`SMALL_SIGNAL_STEPS`] at ±4°, `None` — the tracking
/// run's default step — at any other amplitude (not studied).
pub fn search_steps(amplitude_deg: f64) -> Option<SineSteps> {
    if (amplitude_deg - 20.0).abs() < 1e-9 {
        Some(LARGE_SIGNAL_STEPS)
    } else if (amplitude_deg - super::SMALL_SIGNAL_AMPLITUDE_DEG).abs() < 1e-9 {
        Some(SMALL_SIGNAL_STEPS)
    } else {
        None
    }
}

impl SineSteps {
    /// The steps scaled by `factor` (the step study's references: `factor` 0.1 is the run at a
    /// tenth of the default step throughout, as the tracking runs' dt → 0 study).
    #[must_use]
    pub fn scaled(self, factor: f64) -> Self {
        self.coarsened(factor, factor)
    }

    /// The largest steps times `step` and their stability fractions times `safety` (the
    /// scouts' steps, `response::Scouts`).
    #[must_use]
    pub fn coarsened(self, step: f64, safety: f64) -> Self {
        Self {
            window_s: self.window_s * step,
            window_safety: self.window_safety * safety,
            transient_s: self.transient_s * step,
            transient_safety: self.transient_safety * safety,
        }
    }
}

/// The transient's steps of a run at `steps` on a ladder (issue 16, round eight): where the
/// stability limit `limit` binds the transient step (transient_safety × limit below
/// transient_s), its count of steps over the transient `transient` (s) is rounded up to the
/// next rung of the ladder n₀, n₁ = n₀ + ⌈n₀/5⌉, … (n₀ the count at transient_s; rungs ≈ 20 %
/// apart), so that the runs of designs with nearby limits share one schedule and advance in
/// one group of lanes ([`crate::scenario::simulate_many`] groups runs by their transient's
/// steps). The step only gets finer (never above the bound). Returns the largest transient
/// step and its stability fraction to give [`Draft::with_steps`]: `steps`' own where the
/// limit does not bind, else one that makes it take the rung's count of steps. `bound` is
/// the bound transient step min(transient_s, transient_safety × limit) (s; since round
/// twelve the caller's, [`Draft::bounded`], which computes the limit only where it binds).
fn on_ladder(steps: SineSteps, bound: f64, transient: f64) -> (f64, f64) {
    let own = (steps.transient_s, steps.transient_safety);
    if !(bound > 0.0 && bound < steps.transient_s && transient > 0.0 && transient.is_finite()) {
        return own;
    }
    let n = (transient / bound).ceil() as usize;
    let mut rung = ((transient / steps.transient_s).ceil() as usize).max(1);
    while rung < n {
        rung += rung.div_ceil(5);
    }
    // `with_steps` takes ⌈transient / step⌉ steps: half a step of margin against rounding.
    (transient / (rung as f64 - 0.5), f64::INFINITY)
}

/// One sine run of a bandwidth search: [`sine_run`] of `amplitude_deg` at `frequency_hz`
/// with a transient of `transient_s`, at the steps `steps` (`None`: the tracking run's
/// default) and, with `start`, warm-started from an earlier run's end (its state, the
/// command's phase continuing from it) instead of at rest at the crest.
#[derive(Debug, Clone, Copy)]
pub struct SineJob<'a> {
    /// The design.
    pub spec: &'a Spec,
    /// Its sizing.
    pub sizing: &'a Sizing,
    /// Redundancy mode.
    pub mode: Mode,
    /// Gains.
    pub gains: Gains,
    /// Command amplitude (deg at the output).
    pub amplitude_deg: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Transient before the scored period (s): [`crate::scenario::run::TRANSIENT_S`] for the
    /// definition's cold run.
    pub transient_s: f64,
    /// Warm start (`None`: at rest at the crest).
    pub start: Option<EndState>,
    /// Steps of the run (`None`: the tracking run's default step and coarse transient).
    pub steps: Option<SineSteps>,
}

impl SineJob<'_> {
    /// The job's run `run` (= [`SineJob::run`]) in preparation, reusing `probe` where it
    /// matches (`Sim::with_probe`); [`SineJob::finish`] gives it the job's start and steps.
    fn draft<'r>(&self, run: &'r Run, probe: Option<&Probe>) -> Result<Draft<'r>, SimError> {
        let gains = resolve_gains(self.spec, self.sizing, run.mode, run.gains.as_ref())?;
        // The window's cap is the tightest the steps ask (2 × safety / cap the smallest): the
        // probe forms its certified bound for it (`Draft::new_primed`).
        let prime = self.steps.map(|st| (st.window_safety, st.window_s));
        Draft::new_primed(self.spec, self.sizing, run, true, gains, probe, prime)
    }

    /// The job's start and steps given to its `draft`, which is then built — in place
    /// (issue 16, round twelve: a search's run where its batch keeps it); its probe keeps the
    /// exact limit where these steps computed it, for the next runs.
    fn finish(&self, draft: &mut Draft<'_>) {
        draft.with_start(self.transient_s, self.start.map(|e| (e.state, e.phase)));
        if let Some(st) = self.steps {
            let bound = draft.bounded(st.transient_safety, st.transient_s);
            let (transient_s, transient_safety) = on_ladder(st, bound, draft.transient().1);
            draft.with_steps(
                self.spec,
                st.window_s,
                st.window_safety,
                transient_s,
                transient_safety,
            );
        }
        draft.build(self.spec);
    }

    fn run(&self) -> Run {
        sine_run(self.amplitude_deg, self.frequency_hz, self.mode, self.gains)
    }
}

/// The end state of `sim`'s run from its start phase (the transient and whole periods).
fn end_phase(frequency_hz: f64, start_phase: f64, transient_s: f64) -> f64 {
    let x = start_phase + 2.0 * PI * (frequency_hz * transient_s).fract();
    x - 2.0 * PI * ((x + PI) / (2.0 * PI)).floor()
}

/// The sine runs of `jobs` in lockstep lanes ([`crate::scenario::simulate_many`]'s grouping), results
/// in job order: each point's metrics and where it ended; bitwise [`sine_job_scalar`] of each.
pub fn sine_jobs(jobs: &[SineJob<'_>]) -> Vec<Result<(Metrics, EndState), SimError>> {
    sine_jobs_counted(jobs).0
}

/// The result of one sine job: its metrics and where it ended.
type SineResult = Result<(Metrics, EndState), SimError>;

/// [`sine_jobs`] and the plant steps each job's run takes (0 for a run that could not be
/// prepared).
pub(super) fn sine_jobs_counted(jobs: &[SineJob<'_>]) -> (Vec<SineResult>, Vec<usize>) {
    sine_jobs_probed(jobs, &mut vec![None; jobs.len()])
}

/// [`sine_jobs_counted`] with each job's probe (`Sim::with_probe`): `probes[i]`, if any, is
/// reused where it matches job `i`'s run; on return `probes[i]` holds the probe job `i` used
/// where it had none or that one has the exact limit and it had not (else, and where the run
/// could not be prepared, it is unchanged: [`prepare_probed`]). The same bits as without.
pub(super) fn sine_jobs_probed(
    jobs: &[SineJob<'_>],
    probes: &mut [Option<Probe>],
) -> (Vec<SineResult>, Vec<usize>) {
    let runs: Vec<Run> = jobs.iter().map(SineJob::run).collect();
    let slots: Vec<usize> = (0..jobs.len()).collect();
    let (drafts, steps) = prepare_probed(jobs, &runs, probes, &slots);
    let phases: Vec<(f64, f64)> = drafts
        .iter()
        .map(|d| {
            d.as_ref()
                .map_or((0.0, 0.0), |d| (d.sim().start_phase(), d.transient().1))
        })
        .collect();
    let out = crate::scenario::batch::simulate_sims(drafts, crate::scenario::LaneKernel::Auto)
        .into_iter()
        .zip(jobs.iter().zip(phases))
        .map(|(r, (j, (p0, tr)))| {
            r.map(|(m, state)| {
                let phase = end_phase(j.frequency_hz, p0, tr);
                (m, EndState { state, phase })
            })
        })
        .collect();
    (out, steps)
}

/// [`sine_jobs_probed`] reporting of each run only its response point (what a bandwidth
/// search reads, [`point_of`] of its metrics; issue 16, round ten): bitwise that point, and
/// for a run that fails the same error. Its lanes accumulate the phasors alone
/// (`scenario::batch::simulate_sims_gain_lag`). Job `i`'s probe is `probes[slots[i]]` (a
/// search's: the batch's runs of one search share it, [`prepare_probed`]).
pub(super) fn sine_points_probed(
    jobs: &[SineJob<'_>],
    probes: &mut [Option<Probe>],
    slots: &[usize],
) -> (Vec<Result<ResponsePoint, SimError>>, Vec<usize>) {
    let runs: Vec<Run> = jobs.iter().map(SineJob::run).collect();
    let (drafts, steps) = prepare_probed(jobs, &runs, probes, slots);
    let out =
        crate::scenario::batch::simulate_sims_gain_lag(drafts, crate::scenario::LaneKernel::Auto)
            .into_iter()
            .zip(jobs)
            .map(|(r, j)| {
                r.map(|((amplitude_ratio, phase_lag_deg), _)| ResponsePoint {
                    frequency_hz: j.frequency_hz,
                    amplitude_ratio,
                    phase_lag_deg,
                })
            })
            .collect();
    (out, steps)
}

/// The runs of `jobs` (`runs[i]` = `jobs[i].run()`) prepared, each with the probe of its
/// slot `probes[slots[i]]` where it has one, and each one's plant steps (0 where it could not
/// be prepared). Each run is built where the batch keeps it (issue 16, round twelve: a run
/// is ≈ 2.2 kB and a probe 728 bytes, and both were moved by value through each layer here,
/// ≈ 5 M of `memcpy` instructions on `examples/quick.toml --shard 7/200`, docs/MODEL.md
/// "Performance"); the probes are read where they are. After the batch is prepared, a slot
/// without a probe takes that of its first run that was prepared, and a slot whose probe
/// lacks the exact stability limit takes that of its first run that computed it
/// ([`Probe::knows_more_than`]; for its next runs) — what a search's slot kept when each run
/// wrote its probe to a copy of the slot (round twelve, i16-limit). The same bits as without
/// probes: a probe is a pure function of what `Draft::new` compares.
fn prepare_probed<'r>(
    jobs: &[SineJob<'_>],
    runs: &'r [Run],
    probes: &mut [Option<Probe>],
    slots: &[usize],
) -> (Vec<Result<Draft<'r>, SimError>>, Vec<usize>) {
    assert_eq!(jobs.len(), slots.len(), "one probe slot per job");
    let mut drafts: Vec<Result<Draft<'r>, SimError>> = Vec::with_capacity(jobs.len());
    // A job without a probe takes that of the previous job prepared when it is the same
    // design (its other mode, next in the batch): `Draft::new` reuses of it only what
    // matches — the plant at the same range — bitwise the runs without (issue 16, round
    // eleven). Its index in `drafts`.
    let mut last: Option<usize> = None;
    for (i, (j, r)) in jobs.iter().zip(runs).enumerate() {
        let given = probes[slots[i]].as_ref().or_else(|| {
            last.filter(|&k| {
                std::ptr::eq(jobs[k].spec, j.spec) && std::ptr::eq(jobs[k].sizing, j.sizing)
            })
            .and_then(|k| drafts[k].as_ref().ok())
            .map(Draft::probe)
        });
        drafts.push(j.draft(r, given));
        if let Some(Ok(draft)) = drafts.last_mut() {
            j.finish(draft);
            last = Some(i);
        }
    }
    for (draft, &slot) in drafts.iter().zip(slots) {
        if let Ok(draft) = draft {
            let p = draft.probe();
            if probes[slot].is_none() || p.knows_more_than(probes[slot].as_ref()) {
                probes[slot] = Some(*p);
            }
        }
    }
    let steps: Vec<usize> = drafts
        .iter()
        .map(|d| d.as_ref().map_or(0, |d| d.sim().n_steps))
        .collect();
    (drafts, steps)
}

/// One [`SineJob`] on the scalar path (the reference the lanes of [`sine_jobs`] equal).
pub fn sine_job_scalar(job: &SineJob<'_>) -> Result<(Metrics, EndState), SimError> {
    let run = job.run();
    let mut draft = job.draft(&run, None)?;
    job.finish(&mut draft);
    let sim = draft.as_mut();
    let (p0, tr) = (sim.start_phase(), sim.transient().1);
    let (m, state) = sim.run_to_end()?;
    Ok((
        m,
        EndState {
            state,
            phase: end_phase(job.frequency_hz, p0, tr),
        },
    ))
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
    let plant = saturation_plant(spec, sizing)?;
    Ok(saturation_hz_of(&plant, spec, sizing, mode, amplitude_deg))
}

/// The plant [`saturation_hz`] reads (any mode, any amplitude): built once for a design's
/// two estimates (issue 16, round ten).
pub(super) fn saturation_plant(spec: &Spec, sizing: &Sizing) -> Result<Plant, SimError> {
    Plant::new(
        spec,
        sizing,
        Gains::default(),
        crate::scenario::run::DT_MAX,
        0.5,
    )
}

/// [`saturation_hz`] with its plant ([`saturation_plant`] of `spec`, `sizing`).
pub(super) fn saturation_hz_of(
    plant: &Plant,
    spec: &Spec,
    sizing: &Sizing,
    mode: Mode,
    amplitude_deg: f64,
) -> f64 {
    let partner = Partner::of(mode);
    let ti = crate::plant::tuning::TwoInertia::of(plant, partner);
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
        return w_rate / (2.0 * PI);
    }
    if volts(lo) > budget {
        return 0.0;
    }
    for _ in 0..60 {
        let m = 0.5 * (lo + hi);
        if volts(m) > budget {
            hi = m;
        } else {
            lo = m;
        }
    }
    lo / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::run::TRANSIENT_S;

    /// The transient's ladder (issue 16, round eight): where the stability limit does not bind,
    /// the steps are the search's own; where it binds, the run takes a rung's count of steps
    /// (n₀ = ⌈0.2 s / 3e-4 s⌉ = 667, then +⌈n/5⌉ each), never a step above the bound
    /// transient_safety × limit, at most one rung finer than the bound needs, and the limits
    /// 0.5–2 ms (a factor 4: 300 distinct counts without the ladder) share at most 9 counts.
    /// Exact: counts are integers, the bound is compared as `with_steps` computes it.
    #[test]
    fn a_bound_transient_takes_a_rung_of_the_ladder() {
        let st = SMALL_SIGNAL_STEPS;
        let bound = |limit: f64| st.transient_s.min(st.transient_safety * limit);
        assert_eq!(
            on_ladder(st, bound(1.0), TRANSIENT_S),
            (st.transient_s, st.transient_safety)
        );
        assert_eq!(
            on_ladder(st, bound(2.5e-3), TRANSIENT_S),
            (st.transient_s, st.transient_safety)
        );
        let mut rungs = vec![(TRANSIENT_S / st.transient_s).ceil() as usize];
        while rungs.len() < 40 {
            let n = *rungs.last().unwrap();
            rungs.push(n + n.div_ceil(5));
        }
        let mut counts = std::collections::BTreeSet::new();
        for k in 0..300 {
            let limit = 5e-4 * 4f64.powf(f64::from(k) / 300.0);
            let (step, safety) = on_ladder(st, bound(limit), TRANSIENT_S);
            // What `Draft::with_steps` does with them.
            let dt_tr = step.min(safety * limit);
            let n = (TRANSIENT_S / dt_tr).ceil() as usize;
            let i = rungs.iter().position(|&r| r == n).expect("a rung");
            let bound = st.transient_safety * limit;
            assert!(TRANSIENT_S / n as f64 <= bound, "{limit}: {n}");
            assert!(TRANSIENT_S / rungs[i - 1] as f64 > bound, "{limit}: {n}");
            counts.insert(n);
        }
        assert!(counts.len() <= 9, "{counts:?}");
    }

    /// The probe a search's first run builds, reused by its runs at other frequencies, gives
    /// the bits of each run building its own (issue 16); a probe that does not match a run
    /// (a ±20° run's range for a ±4° run, other gains) is not used: that run's bits are
    /// its own too. Bitwise: the probe is a pure function of what `Sim::with_probe`
    /// compares, so any difference is a wrong reuse.
    #[test]
    fn a_reused_probe_gives_the_runs_own_bits_and_a_foreign_one_is_not_used() {
        let spec = Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let mode = Mode::ActiveActive;
        let gains = resolve_gains(&spec, &sizing, mode, None).unwrap();
        let job = |amplitude_deg: f64, frequency_hz: f64, gains: Gains| SineJob {
            spec: &spec,
            sizing: &sizing,
            mode,
            gains,
            amplitude_deg,
            frequency_hz,
            transient_s: TRANSIENT_S,
            start: None,
            steps: search_steps(amplitude_deg),
        };
        let bits = |r: &SineResult| {
            let (m, e) = r.as_ref().unwrap();
            (
                m.amplitude_ratio.map(f64::to_bits),
                m.phase_lag_deg.map(f64::to_bits),
                m.rms_error_deg.to_bits(),
                e.state.theta.to_bits(),
                e.state.p_a.to_bits(),
            )
        };
        let mut first = [None];
        let (_, n) = sine_jobs_probed(&[job(4.0, 10.0, gains)], &mut first);
        assert!(n[0] > 0 && first[0].is_some());
        let mut large = [None];
        sine_jobs_probed(&[job(20.0, 5.0, gains)], &mut large);
        let other = Gains {
            kp_position: 0.9 * gains.kp_position,
            ..gains
        };
        let cases = [
            (job(4.0, 12.0, gains), first[0]),
            (job(4.0, 7.5, gains), first[0]),
            (job(4.0, 12.0, gains), large[0]),
            (job(20.0, 4.0, gains), first[0]),
            (job(4.0, 12.0, other), first[0]),
        ];
        for (j, p) in cases {
            let mut slot = [p];
            let (reused, _) = sine_jobs_probed(&[j], &mut slot);
            let (own, _) = sine_jobs_counted(&[j]);
            assert_eq!(
                bits(&reused[0]),
                bits(&own[0]),
                "{} Hz ±{}°",
                j.frequency_hz,
                j.amplitude_deg
            );
            assert_eq!(bits(&own[0]), bits(&Ok(sine_job_scalar(&j).unwrap())));
        }
    }
}

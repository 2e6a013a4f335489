//! Many runs at once: [`simulate_many`] runs every crest-started sine in degrees (any
//! amplitude, frequency, step) in lockstep lanes of four or eight ([`crate::lanes`],
//! issue 6) — one design's frequencies side by side, or many designs at one frequency — and
//! everything else one by one; [`tracking_many`] is the explorer's standard run of many
//! (design, mode) jobs. Each job's result is bitwise the one the scalar
//! [`simulate`](super::simulate) returns for it (`tests/lanes.rs`): the lanes run the same
//! generic plant step, the same command and the same metric accumulation, lane by lane;
//! lanes whose runs are shorter finish early and are read out at their own last step.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use super::accumulate_phasor::Phasors;
use super::command::{Scenario, SineStart};
use super::metrics::Metrics;
use super::run::{Acc, Run, Sim};
use super::tracking_run;
use crate::error::SimError;
use crate::lanes::{Pack, Portable, Real};
use crate::params::{Mode, Spec};
use crate::plant::step::{Checks, advance_kicked};
use crate::plant::{Plant, State, StepOut};
use crate::sizing::Sizing;
use std::collections::BTreeMap;

/// [`tracking`](super::tracking) of every job `(spec, sizing, mode)`, results in job order:
/// bitwise the results of calling `tracking` on each job, for any grouping of the jobs.
///
/// Jobs whose runs have the same step schedule (all jobs on the default step, `run::DT_MAX`,
/// share one) are advanced together in lanes — eight at a time with AVX-512, four with AVX2 or the
/// portable kernel; a remainder too small for a group, and runs the lanes do not cover
/// (faults), run one by one.
pub fn tracking_many(jobs: &[(&Spec, &Sizing, Mode)]) -> Vec<Result<Metrics, SimError>> {
    tracking_many_with(jobs, LaneKernel::Auto)
}

/// [`tracking_many`] with a chosen lane implementation (the results do not depend on it; the
/// choice is for tests and benchmarks).
pub fn tracking_many_with(
    jobs: &[(&Spec, &Sizing, Mode)],
    kernel: LaneKernel,
) -> Vec<Result<Metrics, SimError>> {
    let runs: Vec<Run> = jobs
        .iter()
        .map(|(spec, _, mode)| tracking_run(spec, *mode))
        .collect();
    let jobs: Vec<(&Spec, &Sizing, &Run)> = jobs
        .iter()
        .zip(&runs)
        .map(|((spec, sizing, _), run)| (*spec, *sizing, run))
        .collect();
    simulate_many_with(&jobs, kernel)
}

/// [`simulate`](super::simulate) (without trace) of every job `(spec, sizing, run)`, results
/// in job order: bitwise the scalar results, for any grouping of the jobs.
///
/// Crest-started sines in degrees without a fault go through the lanes: jobs whose
/// transients end at the same step (every default-step run does: its 0.2 s transient is a
/// fixed number of steps whatever the frequency — 2 500 of 8e-5 s for a tracking run, 2 000
/// of 1e-4 s for a bandwidth search's run) are grouped, sorted by length and
/// advanced four or eight at a time; a lane whose run is shorter is read out at its last
/// step and idles until the longest of its group ends. A remainder of two or three goes
/// through one group of four with copies in the empty lanes (`MIN_PADDED`); other runs
/// (steps, series, rest starts, faults) and a single remaining run run one by one.
pub fn simulate_many(jobs: &[(&Spec, &Sizing, &Run)]) -> Vec<Result<Metrics, SimError>> {
    simulate_many_with(jobs, LaneKernel::Auto)
}

/// [`simulate_many`] with a chosen lane implementation.
pub fn simulate_many_with(
    jobs: &[(&Spec, &Sizing, &Run)],
    kernel: LaneKernel,
) -> Vec<Result<Metrics, SimError>> {
    let sims: Vec<Result<Sim<'_>, SimError>> = jobs
        .iter()
        .map(|(spec, sizing, run)| Sim::new(spec, sizing, run, true))
        .collect();
    simulate_sims(sims, kernel)
        .into_iter()
        .map(|r| r.map(|(m, _)| m))
        .collect()
}

/// Run prepared simulations (e.g. warm-started ones, [`Draft::with_start`](super::prepare::Draft::with_start)) as
/// [`simulate_many_with`] runs its jobs, results in order: the metrics and the state after
/// each run's last step, bitwise those of [`Sim::run_to_end`] on each. The runs, or what
/// holds them (a search's drafts, `S`), are run where they are.
pub(super) fn simulate_sims<'r, S: AsRef<Sim<'r>> + AsMut<Sim<'r>>>(
    prepared: Vec<Result<S, SimError>>,
    kernel: LaneKernel,
) -> Vec<Result<(Metrics, State), SimError>> {
    run_grouped::<Full, _, _>(
        prepared,
        kernel,
        |sim, acc, s| {
            sim.acc = acc;
            sim.s = s;
            sim.k = sim.n_steps;
            (sim.finish(), s)
        },
        Sim::run_to_end,
    )
}

/// Amplitude ratio (–) and lag (deg) of a sine run: `Metrics::amplitude_ratio` and
/// `Metrics::phase_lag_deg`, all a bandwidth search reads of it.
pub(super) type GainLag = (f64, f64);

/// [`simulate_sims`] for the sine runs of a bandwidth search (issue 16, round ten): of each
/// run only its amplitude ratio and lag (and the state after its last step), bitwise those
/// [`simulate_sims`] reports, or its error, the same error. The lanes accumulate the
/// phasors alone ([`Phasors`]), none of the metrics a search never reads; a run the lanes
/// do not take runs the scalar [`Sim::run_to_end`] and reports its metrics' ratio and lag.
pub(super) fn simulate_sims_gain_lag<'r, S: AsRef<Sim<'r>> + AsMut<Sim<'r>>>(
    prepared: Vec<Result<S, SimError>>,
    kernel: LaneKernel,
) -> Vec<Result<(GainLag, State), SimError>> {
    run_grouped::<PhasorsOnly, _, _>(
        prepared,
        kernel,
        |_, phasors, s| (phasors.gain_and_lag(), s),
        |sim| {
            sim.run_to_end().map(|(m, s)| {
                let ratio = m
                    .amplitude_ratio
                    .expect("a sine run has an amplitude ratio");
                let lag = m.phase_lag_deg.expect("a sine run has a lag");
                ((ratio, lag), s)
            })
        },
    )
}

/// The grouping of [`simulate_sims`] with the accumulation `M`: the runs the lanes take, in
/// groups, each lane's accumulators and end state turned into its result by `lanes`; the
/// others by `alone`. The lanes read the runs where they were prepared (issue 16, round
/// ten: a run is ≈ 2.3 kB — two plants, state, accumulators — and was moved four times on
/// its way into a group and back, part of the searches' 6.5 M `memcpy` instructions on
/// `examples/quick.toml --shard 7/200`, docs/MODEL.md "Performance"); a padded group's empty
/// lanes read its last run again. Since round twelve the runs the lanes do not take run
/// where they are too (`alone` borrows them), and no run is moved out at the end.
fn run_grouped<'r, M: Metering, T, S: AsRef<Sim<'r>> + AsMut<Sim<'r>>>(
    mut prepared: Vec<Result<S, SimError>>,
    kernel: LaneKernel,
    lanes: impl Fn(&mut Sim<'r>, M::One, State) -> T,
    alone: impl Fn(&mut Sim<'r>) -> Result<T, SimError>,
) -> Vec<Result<T, SimError>> {
    let mut out: Vec<Option<Result<T, SimError>>> = (0..prepared.len()).map(|_| None).collect();
    // (transient steps, window start) → (run length, job) of the jobs that share them.
    let mut groups: BTreeMap<(usize, usize), Vec<(usize, usize)>> = BTreeMap::new();
    for (j, prepared) in prepared.iter().enumerate() {
        if let Ok(sim) = prepared
            && lane_ready(sim.as_ref())
        {
            let sim = sim.as_ref();
            groups
                .entry((sim.n_tr, sim.w0))
                .or_default()
                .push((sim.n_steps, j));
        }
    }
    let kernel = kernel.resolve();
    // Run the jobs `group` in one group of lanes (`width` lanes, the last job repeated in
    // the empty ones).
    let mut run_group = |group: &[(usize, usize)], width: usize| {
        let mut lanes_of: Vec<&Sim<'r>> = group
            .iter()
            .map(|&(_, j)| {
                prepared[j]
                    .as_ref()
                    .expect("a grouped job is prepared")
                    .as_ref()
            })
            .collect();
        let pad = *lanes_of.last().expect("at least two runs");
        lanes_of.resize(width, pad);
        let ran = kernel.run::<M>(lanes_of);
        for (&(_, j), r) in group.iter().zip(ran) {
            let sim = prepared[j]
                .as_mut()
                .expect("a grouped job is prepared")
                .as_mut();
            out[j] = Some(r.map(|(acc, s)| lanes(sim, acc, s)));
        }
    };
    for members in groups.values_mut() {
        // Similar lengths side by side: the lanes of a group idle least.
        members.sort_unstable();
        let mut rest: &[(usize, usize)] = members;
        while rest.len() >= 4 {
            // The widest group that is full: 8 lanes on AVX-512, else 4.
            let width = if rest.len() >= 8 && kernel.widest() == 8 {
                8
            } else {
                4
            };
            let (group, tail) = rest.split_at(width);
            run_group(group, width);
            rest = tail;
        }
        if rest.len() >= MIN_PADDED {
            // Two or three runs left: one group of four with copies of the last run in the
            // empty lanes (their results are dropped) costs less than running them one by
            // one.
            run_group(rest, 4);
        }
    }
    out.into_iter()
        .zip(&mut prepared)
        .map(|(r, prepared)| match r {
            Some(r) => r,
            None => match prepared {
                Ok(sim) => alone(sim.as_mut()),
                Err(e) => Err(e.clone()),
            },
        })
        .collect()
}

/// The fewest runs of one schedule that go through the lanes as a group of four, the empty
/// lanes filled with copies (issue 16): a group step of four AVX2 lanes costs ≈ 1.4 scalar
/// steps (the prototype's tracking run: 107 ns per scalar step, ≈ 152 ns per group step),
/// so two or three runs are cheaper in one padded group, a single run alone.
const MIN_PADDED: usize = 2;

/// A crest-started sine without fault: what the lanes cover.
fn lane_ready(sim: &Sim<'_>) -> bool {
    sim.reference.is_none()
        && sim.fault_k.is_none()
        && matches!(
            sim.run.scenario,
            Scenario::Sine {
                start: SineStart::Crest,
                unit: super::CommandUnit::Deg,
                ..
            }
        )
}

/// `f64::to_radians`' factor.
const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;
/// `f64::to_degrees`' factor.
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Which lane implementation [`tracking_many_with`] uses. Every choice gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LaneKernel {
    /// The widest this CPU has (checked once at run time): AVX-512 (8 lanes), AVX2 (4),
    /// else portable.
    #[default]
    Auto,
    /// AVX2 (4 lanes) if the CPU has it, else portable.
    Avx2,
    /// `wide::f64x4` as compiled for the build target (4 lanes; SSE2 on a default x86-64
    /// build).
    Portable,
}

/// A kernel with its CPU support resolved.
#[derive(Clone, Copy)]
enum Kernel {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2(crate::lanes::Avx2),
    #[cfg(target_arch = "x86_64")]
    Avx512(crate::lanes::Avx512, crate::lanes::Avx2),
}

impl LaneKernel {
    fn resolve(self) -> Kernel {
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 = crate::lanes::Avx2::detect();
            match (self, avx2) {
                (LaneKernel::Auto, Some(a2)) => {
                    if let Some(a512) = crate::lanes::Avx512::detect() {
                        return Kernel::Avx512(a512, a2);
                    }
                    return Kernel::Avx2(a2);
                }
                (LaneKernel::Avx2, Some(a2)) => return Kernel::Avx2(a2),
                _ => {}
            }
        }
        let _ = self;
        Kernel::Portable
    }
}

impl Kernel {
    /// Lanes of the widest group.
    fn widest(self) -> usize {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(..) => 8,
            _ => 4,
        }
    }

    /// Run `sims` (4 or, with AVX-512, 8 of them) in lockstep, accumulating `M`: each run
    /// with its lane's accumulators and state after its last step, or its error. The loop is
    /// compiled with the kernel's instruction set enabled (pulp's `vectorize`), which is why
    /// everything it calls is `#[inline(always)]`; the runs are moved into the closures, so
    /// that each is `FnOnce` only and `vectorize` calls its `#[inline(always)]` body itself
    /// (a closure that only borrows is `Fn`, called through a `call_once` shim that LLVM did
    /// not inline: the whole loop ran outside AVX, every intrinsic a call, 7× the
    /// instructions).
    fn run<M: Metering>(self, sims: Vec<&Sim<'_>>) -> Vec<Ran<M::One>> {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(a512, a2) => {
                if sims.len() == 8 {
                    a512.0.vectorize(
                        #[inline(always)]
                        move || lockstep::<_, M>(a512, sims),
                    )
                } else {
                    a2.0.vectorize(
                        #[inline(always)]
                        move || lockstep::<_, M>(a2, sims),
                    )
                }
            }
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(a2) => a2.0.vectorize(
                #[inline(always)]
                move || lockstep::<_, M>(a2, sims),
            ),
            Kernel::Portable => lockstep::<_, M>(Portable, sims),
        }
    }
}

/// What the lanes give of a run: its lane's accumulators `T` and state after its last step,
/// or its error.
type Ran<T> = Result<(T, State), SimError>;

/// What the lanes accumulate per step, for lanes of any kind: [`Full`] — every metric of
/// the run ([`Acc`]) — or [`PhasorsOnly`] — the phasors a bandwidth search reads
/// ([`Phasors`]; issue 16, round ten).
trait Metering {
    /// The accumulators for lanes `R`.
    type At<R: Real>: Meter<R, One = Self::One>;
    /// One lane's accumulators.
    type One;
}

/// Every metric of the run ([`Acc`]).
struct Full;

impl Metering for Full {
    type At<R: Real> = Acc<R>;
    type One = Acc;
}

/// The phasors of output and command only ([`Phasors`]).
struct PhasorsOnly;

impl Metering for PhasorsOnly {
    type At<R: Real> = Phasors<R>;
    type One = Phasors;
}

/// Accumulators the lockstep loop adds every step to.
trait Meter<R: Real>: Copy {
    /// One lane's accumulators.
    type One;
    /// Empty accumulators (of the lane kind of `like`).
    fn empty(like: R) -> Self;
    /// Add a step (`in_window`: of the scored window) with what `Acc::sample` takes.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        in_window: bool,
        y: R,
        y_cmd: R,
        c1: R,
        s1: R,
        s: &State<R>,
        out: &StepOut<R>,
        dt: R,
    );
    /// Lane `i` (lanes of kind `K`).
    fn lane<K: Pack<L = R>>(&self, i: usize) -> Self::One;
}

impl<R: Real> Meter<R> for Acc<R> {
    type One = Acc;
    #[inline(always)]
    fn empty(like: R) -> Self {
        Acc::new(like)
    }
    #[inline(always)]
    fn add(
        &mut self,
        in_window: bool,
        y: R,
        y_cmd: R,
        c1: R,
        s1: R,
        s: &State<R>,
        out: &StepOut<R>,
        dt: R,
    ) {
        self.sample_input(out);
        if in_window {
            self.sample(y, y_cmd, c1, s1, s, out, dt);
        }
    }
    #[inline(always)]
    fn lane<K: Pack<L = R>>(&self, i: usize) -> Acc {
        Acc::lane::<K>(self, i)
    }
}

impl<R: Real> Meter<R> for Phasors<R> {
    type One = Phasors;
    #[inline(always)]
    fn empty(like: R) -> Self {
        Phasors::new(like)
    }
    #[inline(always)]
    fn add(
        &mut self,
        in_window: bool,
        y: R,
        y_cmd: R,
        c1: R,
        s1: R,
        _s: &State<R>,
        _out: &StepOut<R>,
        _dt: R,
    ) {
        if in_window {
            self.sample(y, y_cmd, c1, s1);
        }
    }
    #[inline(always)]
    fn lane<K: Pack<L = R>>(&self, i: usize) -> Phasors {
        Phasors::lane::<K>(self, i)
    }
}

/// The lockstep loop for lanes of kind `k`: `Sim::advance` for a crest-started sine in
/// degrees, with `f64` replaced by lanes, accumulating `M`; each lane's accumulators and state
/// after its last step, or its error, beside its run.
// The runs by value (a Vec of references), not a slice: the closure that calls this inside
// `vectorize` must consume what it captures (`Kernel::run`).
#[allow(clippy::inline_always, clippy::needless_pass_by_value)]
#[inline(always)]
fn lockstep<K: Pack, M: Metering>(k: K, sims: Vec<&Sim<'_>>) -> Vec<Ran<M::One>> {
    debug_assert_eq!(sims.len(), K::N);
    let r: &[&Sim<'_>] = &sims;
    let plant = Plant::lanes(k, &r.iter().map(|s| &s.plant).collect::<Vec<_>>());
    let plant_tr = Plant::lanes(k, &r.iter().map(|s| &s.plant_tr).collect::<Vec<_>>());
    let init: Vec<State> = r.iter().map(|s| s.s).collect();
    let mut s = State::lanes(k, &init.iter().collect::<Vec<_>>());
    let amplitude = k.gather(r, |s| match s.run.scenario {
        Scenario::Sine { amplitude, .. } => amplitude,
        _ => 0.0,
    });
    let (rot_c, rot_s) = (k.gather(r, |s| s.rot_c), k.gather(r, |s| s.rot_s));
    let (tr_c, tr_s) = (k.gather(r, |s| s.rot_tr.0), k.gather(r, |s| s.rot_tr.1));
    let dt = k.gather(r, |s| s.dt);
    // The velocity update's span on the first step and at the hand-over (`Sim::kick`).
    let first_kick = k.gather(r, |s| s.first_kick);
    let half = dt.lit(0.5);
    let (mut ec, mut es) = (k.gather(r, |s| s.ec), k.gather(r, |s| s.es));
    let mut theta_cmd = k.gather(r, |s| s.theta_cmd);
    // Shared by the group: the transient's length and the window's start; the lengths
    // differ (sorted ascending by `simulate_many`, any order works).
    let (n_tr, w0) = (sims[0].n_tr, sims[0].w0);
    debug_assert!(sims.iter().all(|s| s.n_tr == n_tr && s.w0 == w0));
    let ends: Vec<usize> = sims.iter().map(|s| s.n_steps).collect();
    let n_steps = ends.iter().copied().max().unwrap_or(0);
    let rad = dt.lit(RAD_PER_DEG);
    let deg = dt.lit(DEG_PER_RAD);

    let mut acc = M::At::<K::L>::empty(dt);
    let mut errors: Vec<Option<SimError>> = vec![None; K::N];
    let mut alive = dt.lit_mask(true);
    // Each lane's accumulators and state at its own last step.
    let mut finished: Vec<Option<(M::One, State)>> = (0..K::N).map(|_| None).collect();
    let mut next_end = ends.iter().copied().min().unwrap_or(0);

    // The schedule's two segments, each with its plant and command rotation: the transient
    // (steps 0..n_tr at its step) and the window. Within a segment the plant is invariant, one
    // pointer (issue 16, round ten: before, one loop selected the plant every step behind a
    // `black_box`, without which the optimiser selected every field's address between the
    // two plants — lea, lea, cmov per use, ≈ 10 % of a step).
    let split = n_tr.min(n_steps);
    let segments = [
        (0..split, &plant_tr, tr_c, tr_s),
        (split..n_steps, &plant, rot_c, rot_s),
    ];
    // The command's plant (the window's, in both segments) as a local copy, and below each
    // segment's plant as one (issue 16, round thirteen): a plant whose address is stored
    // (`segments`) may be written, as far as the optimiser knows, by any call in the loop
    // (the cold failure and read-out paths), so its fields were loaded anew each step and,
    // to be used twice, spilled to the stack; a copy whose address never escapes is read
    // once before the loop, its fields invariant. The same values, so the same bits.
    let cmd = plant;
    'run: for (steps, segment_plant, rc, rs) in segments {
        let local = *segment_plant;
        let p = &local;
        for k_step in steps {
            let kick = if k_step == 0 {
                first_kick * p.dt
            } else if k_step == n_tr {
                half * (plant_tr.dt + plant.dt)
            } else {
                p.dt
            };
            let t0 = s.t;
            let (out, failed) = advance_kicked(p, &mut s, theta_cmd, kick);
            let failed = failed & alive;
            if K::L::any(failed) {
                // The lanes' state by a copy, here and at the read-out: a state whose address
                // reaches a call lives in memory, every field loaded at a step's start and
                // stored at its end; by copies, what stays in registers is the register
                // allocator's choice (issue 16, round thirteen: −8 instructions a step).
                let mut at = s;
                record_failures(k, failed, segment_plant, t0, &mut at, &init, &mut errors);
                s = at;
                alive = alive & !failed;
                if !K::L::any(alive) {
                    break 'run;
                }
            }
            // Advance the command to t_{k+1}.
            let c1 = ec * rc - es * rs;
            let s1 = es * rc + ec * rs;
            ec = c1;
            es = s1;
            let a_cmd = amplitude * c1;
            theta_cmd = cmd.motor_angle(a_cmd * rad);
            acc.add(k_step + 1 > w0, s.delta * deg, a_cmd, c1, s1, &s, &out, dt);
            if k_step + 1 == next_end {
                let at = s;
                alive = read_out::<K, M>(k_step + 1, &ends, &acc, &at, alive, &mut finished, k);
                next_end = ends
                    .iter()
                    .copied()
                    .filter(|&e| e > k_step + 1)
                    .min()
                    .unwrap_or(0);
            }
        }
    }

    errors
        .into_iter()
        .zip(finished)
        .map(|(error, done)| match error {
            Some(e) => Err(e),
            None => Ok(done.expect("a lane without error ran to its end")),
        })
        .collect()
}

/// The lanes whose runs end after step `k` (`ends`): their accumulators and state are
/// copied out (unless they failed earlier) and they leave the alive mask, so that what they
/// compute while the longer lanes finish is ignored. Returns the new alive mask.
#[allow(clippy::inline_always)]
#[inline(always)]
fn read_out<K: Pack, M: Metering>(
    k: usize,
    ends: &[usize],
    acc: &M::At<K::L>,
    s: &State<K::L>,
    alive: <K::L as Real>::Mask,
    finished: &mut [Option<(M::One, State)>],
    kind: K,
) -> <K::L as Real>::Mask {
    let mut keep = [true; crate::lanes::MAX_LANES];
    for (i, &end) in ends.iter().enumerate() {
        if end == k {
            keep[i] = false;
            if K::lane_mask(alive, i) {
                finished[i] = Some((acc.lane::<K>(i), s.lane::<K>(i)));
            }
        }
    }
    alive & kind.pack_mask(&keep[..K::N])
}

/// Record the scalar step's error for each lane in `failed` (the checks of the state `s`
/// after the failed step of `p`) and restart those lanes from their initial state, so that
/// they keep computing finite values (ignored) while the others finish.
#[cold]
fn record_failures<K: Pack>(
    k: K,
    failed: <K::L as Real>::Mask,
    p: &Plant<K::L>,
    t0: K::L,
    s: &mut State<K::L>,
    init: &[State],
    errors: &mut [Option<SimError>],
) {
    let checks = Checks::after(p, s);
    let mut states: Vec<State> = (0..K::N).map(|i| s.lane::<K>(i)).collect();
    for (i, state) in states.iter_mut().enumerate() {
        if !K::lane_mask(failed, i) {
            continue;
        }
        let c = Checks::<f64> {
            deflection: K::lane_mask(checks.deflection, i),
            stroke: K::lane_mask(checks.stroke, i),
            x_nut: K::lane(checks.x_nut, i),
            x_out: K::lane(checks.x_out, i),
            stroke_input: K::lane_mask(checks.stroke_input, i),
            volume: K::lane_mask(checks.volume, i),
            va: K::lane(checks.va, i),
            vb: K::lane(checks.vb, i),
            pressure: K::lane_mask(checks.pressure, i),
            speed: K::lane_mask(checks.speed, i),
        };
        let t = K::lane(t0, i);
        errors[i] = c.error(t, state);
        *state = init[i];
        state.t = t;
    }
    *s = State::lanes(k, &states.iter().collect::<Vec<_>>());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::command::CommandUnit;
    use crate::scenario::simulate;

    /// The phasors-only lanes of a bandwidth search (issue 16, round ten) report bitwise the
    /// amplitude ratio and lag, end state and error of the full accumulation, for 1–7 runs
    /// (full groups, padded groups and a run alone, which takes the scalar path), at ±4°,
    /// ±20° and ±75° (lever out of its fitted range: every such run diverges, in lanes and
    /// alone). Bitwise: the phasors are the same operations in the same order, and nothing
    /// else a run computes depends on the accumulators.
    #[test]
    fn phasor_lanes_give_the_full_runs_gain_lag_and_errors_bitwise() {
        let spec = Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let cases: Vec<(f64, f64)> = [4.0, 20.0, 75.0]
            .iter()
            .flat_map(|&a| [2.0, 3.0, 5.0, 7.5, 10.0, 14.0, 9.0].map(|f| (a, f)))
            .collect();
        let runs: Vec<Run> = cases
            .iter()
            .map(|&(amplitude, frequency_hz)| {
                Run::new(
                    Scenario::Sine {
                        amplitude,
                        unit: CommandUnit::Deg,
                        frequency_hz,
                        duration_s: None,
                        start: SineStart::Crest,
                    },
                    Mode::ActiveActive,
                )
            })
            .collect();
        let mut diverged = 0;
        for chunk in runs.chunks(7) {
            for n in 1..=chunk.len() {
                let prepared = || -> Vec<Result<Sim<'_>, SimError>> {
                    chunk[..n]
                        .iter()
                        .map(|r| Sim::new(&spec, &sizing, r, true))
                        .collect()
                };
                let full = simulate_sims(prepared(), LaneKernel::Auto);
                let light = simulate_sims_gain_lag(prepared(), LaneKernel::Auto);
                for (i, (f, l)) in full.iter().zip(&light).enumerate() {
                    match (f, l) {
                        (Ok((m, sf)), Ok(((ratio, lag), sl))) => {
                            assert_eq!(
                                m.amplitude_ratio.map(f64::to_bits),
                                Some(ratio.to_bits()),
                                "{n} runs, run {i}"
                            );
                            assert_eq!(
                                m.phase_lag_deg.map(f64::to_bits),
                                Some(lag.to_bits()),
                                "{n} runs, run {i}"
                            );
                            assert_eq!(format!("{sf:?}"), format!("{sl:?}"), "{n} runs, run {i}");
                        }
                        (Err(a), Err(b)) => {
                            assert_eq!(a.to_string(), b.to_string(), "{n} runs, run {i}");
                            diverged += 1;
                        }
                        _ => panic!("{n} runs, run {i}: {f:?} against {l:?}"),
                    }
                }
            }
        }
        // The ±75° runs: every one of the 28 (1 + 2 + … + 7) diverges.
        assert_eq!(diverged, 28);
    }

    /// Two or three runs of one schedule go through one group of four lanes, the empty lanes
    /// filled with copies ([`MIN_PADDED`]); one run alone. Every result bitwise the scalar
    /// run's, for 1–7 jobs (remainders 1, 2, 3 beside full groups): the copies' results are
    /// dropped, and a lane computes only its own run. Compared through `{:?}` of the metrics
    /// (shortest round-trip digits: equal strings are equal bits).
    #[test]
    fn padded_groups_give_the_scalar_bits() {
        let spec = Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let freqs = [3.0, 5.0, 7.5, 10.0, 12.0, 14.0, 9.0];
        let runs: Vec<Run> = freqs
            .iter()
            .map(|&f| {
                Run::new(
                    Scenario::Sine {
                        amplitude: 4.0,
                        unit: CommandUnit::Deg,
                        frequency_hz: f,
                        duration_s: None,
                        start: SineStart::Crest,
                    },
                    Mode::ActiveActive,
                )
            })
            .collect();
        let scalar: Vec<String> = runs
            .iter()
            .map(|r| format!("{:?}", simulate(&spec, &sizing, r, None).unwrap()))
            .collect();
        for n in 1..=runs.len() {
            let jobs: Vec<(&Spec, &Sizing, &Run)> =
                runs[..n].iter().map(|r| (&spec, &sizing, r)).collect();
            for (i, m) in simulate_many(&jobs).into_iter().enumerate() {
                assert_eq!(format!("{:?}", m.unwrap()), scalar[i], "{n} jobs, job {i}");
            }
        }
    }
}

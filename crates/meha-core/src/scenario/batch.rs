//! [`tracking`](super::tracking) of many (design, mode) jobs at once: jobs whose step
//! schedules match run in lockstep lanes of four or eight ([`crate::lanes`], issue 6); the
//! others one by one. Each job's result is bitwise the one `tracking` returns for it
//! (`tests/lanes.rs`): the lanes run the same generic plant step, the same command and the same
//! metric accumulation, lane by lane.

use super::command::{Scenario, SineStart};
use super::metrics::Metrics;
use super::run::{Acc, Run, Sim};
use super::tracking_run;
use crate::error::SimError;
use crate::lanes::{Pack, Portable, Real};
use crate::params::{Mode, Spec};
use crate::plant::step::{Checks, advance};
use crate::plant::{Plant, State};
use crate::sizing::Sizing;
use std::collections::BTreeMap;

/// [`tracking`](super::tracking) of every job `(spec, sizing, mode)`, results in job order:
/// bitwise the results of calling `tracking` on each job, for any grouping of the jobs.
///
/// Jobs whose runs have the same step schedule (step, transient step, step counts; all jobs
/// on the default 4e-5 s step share one) are advanced together in lanes — eight at a time
/// with AVX-512, four with AVX2 or the portable kernel; a remainder too small for a group,
/// and runs the lanes do not cover (faults), run one by one.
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
    let mut out: Vec<Option<Result<Metrics, SimError>>> = vec![None; jobs.len()];
    let mut sims: Vec<Option<Sim<'_>>> = Vec::with_capacity(jobs.len());
    let mut groups: BTreeMap<(u64, u64, usize, usize, usize), Vec<usize>> = BTreeMap::new();
    for (j, ((spec, sizing, _), run)) in jobs.iter().zip(&runs).enumerate() {
        match Sim::new(spec, sizing, run, true) {
            Ok(sim) => {
                if lane_ready(&sim) {
                    let key = (
                        sim.dt.to_bits(),
                        sim.plant_tr.dt.to_bits(),
                        sim.n_tr,
                        sim.n_steps,
                        sim.w0,
                    );
                    groups.entry(key).or_default().push(j);
                }
                sims.push(Some(sim));
            }
            Err(e) => {
                out[j] = Some(Err(e));
                sims.push(None);
            }
        }
    }
    let kernel = kernel.resolve();
    for members in groups.values() {
        let mut rest: &[usize] = members;
        while rest.len() >= 4 {
            // The widest group that is full: 8 lanes on AVX-512, else 4.
            let width = if rest.len() >= 8 && kernel.widest() == 8 {
                8
            } else {
                4
            };
            let (group, tail) = rest.split_at(width);
            let lanes: Vec<Sim<'_>> = group
                .iter()
                .map(|&j| sims[j].take().expect("each job is taken once"))
                .collect();
            for (&j, r) in group.iter().zip(kernel.run(lanes)) {
                out[j] = Some(r);
            }
            rest = tail;
        }
    }
    for (j, sim) in sims.into_iter().enumerate() {
        if let Some(sim) = sim {
            out[j] = Some(sim.run(None));
        }
    }
    out.into_iter()
        .map(|r| r.expect("every job has a result"))
        .collect()
}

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

    /// Run `sims` (4 or, with AVX-512, 8 of them) in lockstep. The loop is compiled with the
    /// kernel's instruction set enabled (pulp's `vectorize`), which is why everything it calls
    /// is `#[inline(always)]`.
    fn run(self, sims: Vec<Sim<'_>>) -> Vec<Result<Metrics, SimError>> {
        match self {
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512(a512, a2) => {
                if sims.len() == 8 {
                    a512.0.vectorize(
                        #[inline(always)]
                        move || lockstep(a512, sims),
                    )
                } else {
                    a2.0.vectorize(
                        #[inline(always)]
                        move || lockstep(a2, sims),
                    )
                }
            }
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2(a2) => a2.0.vectorize(
                #[inline(always)]
                move || lockstep(a2, sims),
            ),
            Kernel::Portable => lockstep(Portable, sims),
        }
    }
}

/// The lockstep loop for lanes of kind `k`: `Sim::advance` for a crest-started sine in
/// degrees, with `f64` replaced by lanes.
#[allow(clippy::inline_always)]
#[inline(always)]
fn lockstep<K: Pack>(k: K, sims: Vec<Sim<'_>>) -> Vec<Result<Metrics, SimError>> {
    debug_assert_eq!(sims.len(), K::N);
    let r: Vec<&Sim<'_>> = sims.iter().collect();
    let plant = Plant::lanes(k, &r.iter().map(|s| &s.plant).collect::<Vec<_>>());
    let plant_tr = Plant::lanes(k, &r.iter().map(|s| &s.plant_tr).collect::<Vec<_>>());
    let init: Vec<State> = r.iter().map(|s| s.s).collect();
    let mut s = State::lanes(k, &init.iter().collect::<Vec<_>>());
    let amplitude = k.gather(&r, |s| match s.run.scenario {
        Scenario::Sine { amplitude, .. } => amplitude,
        _ => 0.0,
    });
    let (rot_c, rot_s) = (k.gather(&r, |s| s.rot_c), k.gather(&r, |s| s.rot_s));
    let (tr_c, tr_s) = (k.gather(&r, |s| s.rot_tr.0), k.gather(&r, |s| s.rot_tr.1));
    let dt = k.gather(&r, |s| s.dt);
    let (mut ec, mut es) = (k.gather(&r, |s| s.ec), k.gather(&r, |s| s.es));
    let mut theta_cmd = k.gather(&r, |s| s.theta_cmd);
    let (n_tr, n_steps, w0) = (sims[0].n_tr, sims[0].n_steps, sims[0].w0);
    let rad = dt.lit(RAD_PER_DEG);
    let deg = dt.lit(DEG_PER_RAD);

    let mut acc = Acc::new(dt);
    let mut errors: Vec<Option<SimError>> = vec![None; K::N];
    let mut alive = dt.lit_mask(true);

    for k_step in 0..n_steps {
        let (p, rc, rs) = if k_step < n_tr {
            (&plant_tr, tr_c, tr_s)
        } else {
            (&plant, rot_c, rot_s)
        };
        let t0 = s.t;
        let (out, checks) = advance(p, &mut s, theta_cmd);
        let failed = checks.failed() & alive;
        if K::L::any(failed) {
            record_failures(k, failed, &checks, t0, &mut s, &init, &mut errors);
            alive = alive & !failed;
            if !K::L::any(alive) {
                break;
            }
        }
        // Advance the command to t_{k+1}.
        let c1 = ec * rc - es * rs;
        let s1 = es * rc + ec * rs;
        ec = c1;
        es = s1;
        let a_cmd = amplitude * c1;
        theta_cmd = plant.motor_angle(a_cmd * rad);
        acc.sample_input(&out);
        if k_step + 1 > w0 {
            acc.sample(s.delta * deg, a_cmd, c1, s1, &s, &out, dt);
        }
    }

    sims.into_iter()
        .zip(errors)
        .enumerate()
        .map(|(i, (mut sim, error))| {
            if let Some(e) = error {
                return Err(e);
            }
            sim.acc = acc.lane::<K>(i);
            sim.s = s.lane::<K>(i);
            sim.k = n_steps;
            Ok(sim.finish())
        })
        .collect()
}

/// Record the scalar step's error for each lane in `failed` and restart those lanes from
/// their initial state, so that they keep computing finite values (ignored) while the others
/// finish.
#[cold]
fn record_failures<K: Pack>(
    k: K,
    failed: <K::L as Real>::Mask,
    checks: &Checks<K::L>,
    t0: K::L,
    s: &mut State<K::L>,
    init: &[State],
    errors: &mut [Option<SimError>],
) {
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

//! [`tracking`](super::tracking) of many (design, mode) jobs at once: jobs whose step
//! schedules match run in lockstep lanes of four ([`crate::lanes`], issue 6); the others
//! one by one. Each job's result is bitwise the one `tracking` returns for it
//! (`tests/lanes.rs`): the lanes run the same generic plant step, the same command and the same
//! metric accumulation, lane by lane.

use super::command::{Scenario, SineStart};
use super::metrics::Metrics;
use super::run::{Acc, Run, Sim};
use super::tracking_run;
use crate::error::SimError;
use crate::lanes::{Pack4, Portable, Real};
use crate::params::{Mode, Spec};
use crate::plant::step::{Checks, advance};
use crate::plant::{Plant, State};
use crate::sizing::Sizing;
use std::collections::BTreeMap;

/// Lanes per lockstep group.
pub const LANES: usize = 4;

/// [`tracking`](super::tracking) of every job `(spec, sizing, mode)`, results in job order:
/// bitwise the results of calling `tracking` on each job, for any grouping of the jobs.
///
/// Jobs whose runs have the same step schedule (step, transient step, step counts; all jobs
/// on the default 4e-5 s step share one) are advanced four at a time in lanes; a remainder of
/// fewer than four, and runs the lanes do not cover (faults), run one by one.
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
    for members in groups.values() {
        for group in members.chunks(LANES) {
            if let Ok(idx) = <[usize; LANES]>::try_from(group) {
                let lanes = idx.map(|j| sims[j].take().expect("each job is taken once"));
                for (j, r) in idx.into_iter().zip(run_lanes(lanes, kernel)) {
                    out[j] = Some(r);
                }
            }
        }
    }
    for (j, sim) in sims.into_iter().enumerate() {
        if let Some(sim) = sim {
            out[j] = Some(run_one(sim));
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

/// The scalar run, as `simulate` does it.
fn run_one(mut sim: Sim<'_>) -> Result<Metrics, SimError> {
    while !sim.done() {
        sim.advance(None)?;
    }
    Ok(sim.finish())
}

/// `f64::to_radians`' factor.
const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;
/// `f64::to_degrees`' factor.
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Which lane implementation [`tracking_many_with`] uses. Every choice gives the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LaneKernel {
    /// AVX2 when the CPU has it (checked once at run time), else portable.
    #[default]
    Auto,
    /// `wide::f64x4` as compiled for the build target (SSE2 on a default x86-64 build).
    Portable,
}

/// Four runs with the same step schedule in lockstep, on the best lanes this CPU has.
fn run_lanes(sims: [Sim<'_>; LANES], kernel: LaneKernel) -> [Result<Metrics, SimError>; LANES] {
    #[cfg(target_arch = "x86_64")]
    if kernel == LaneKernel::Auto {
        if let Some(avx) = crate::lanes::Avx2::detect() {
            // The whole loop compiled with AVX2 enabled (pulp's `vectorize`): one AVX register
            // per quantity instead of two SSE2 registers.
            return avx.0.vectorize(
                #[inline(always)]
                move || lockstep(avx, sims),
            );
        }
    }
    let _ = kernel;
    lockstep(Portable, sims)
}

/// The lockstep loop for lanes of kind `k`: `Sim::advance` for a crest-started sine in
/// degrees, with `f64` replaced by lanes.
#[allow(clippy::inline_always)]
#[inline(always)]
fn lockstep<K: Pack4>(k: K, sims: [Sim<'_>; LANES]) -> [Result<Metrics, SimError>; LANES] {
    let r = sims.each_ref();
    let plant = Plant::lanes(k, r.map(|s| &s.plant));
    let plant_tr = Plant::lanes(k, r.map(|s| &s.plant_tr));
    let init: [State; LANES] = r.map(|s| s.s);
    let mut s = State::lanes(k, init.each_ref());
    let amplitude = k.gather(r, |s| match s.run.scenario {
        Scenario::Sine { amplitude, .. } => amplitude,
        _ => 0.0,
    });
    let (rot_c, rot_s) = (k.gather(r, |s| s.rot_c), k.gather(r, |s| s.rot_s));
    let (tr_c, tr_s) = (k.gather(r, |s| s.rot_tr.0), k.gather(r, |s| s.rot_tr.1));
    let dt = k.gather(r, |s| s.dt);
    let (mut ec, mut es) = (k.gather(r, |s| s.ec), k.gather(r, |s| s.es));
    let mut theta_cmd = k.gather(r, |s| s.theta_cmd);
    let (n_tr, n_steps, w0) = (sims[0].n_tr, sims[0].n_steps, sims[0].w0);
    let rad = dt.lit(RAD_PER_DEG);
    let deg = dt.lit(DEG_PER_RAD);

    let zero = dt.lit(0.0);
    let (mut sum_e2, mut max_e, mut peak_i, mut peak_v, mut sat) = (zero, zero, zero, zero, zero);
    let mut p_max = dt.lit(f64::NEG_INFINITY);
    let mut p_min = dt.lit(f64::INFINITY);
    let (mut energy, mut yr, mut yi, mut cr, mut ci) = (zero, zero, zero, zero, zero);
    let mut errors: [Option<SimError>; LANES] = Default::default();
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
        if k_step + 1 > w0 {
            let y = s.delta * deg;
            let e = a_cmd - y;
            sum_e2 = sum_e2 + e * e;
            max_e = max_e.max(e.abs());
            peak_i = peak_i.max(s.current.abs());
            peak_v = peak_v.max(out.voltage.abs());
            sat = sat + K::L::ones(out.saturated);
            p_max = p_max.max(s.p_a.max(s.p_b).max(out.partner_p_high));
            p_min = p_min.min(s.p_a.min(s.p_b).min(out.partner_p_low));
            energy = energy + out.power.electrical * dt;
            yr = yr + y * c1;
            yi = yi - y * s1;
            cr = cr + a_cmd * c1;
            ci = ci - a_cmd * s1;
        }
    }

    let lane = |v: K::L, i: usize| K::unpack(v)[i];
    let mut sims = sims.map(Some);
    std::array::from_fn(|i| {
        if let Some(e) = errors[i].take() {
            return Err(e);
        }
        let mut sim = sims[i].take().expect("each lane is finished once");
        sim.acc = Acc {
            n: n_steps - w0,
            sum_e2: lane(sum_e2, i),
            max_e: lane(max_e, i),
            peak_i: lane(peak_i, i),
            peak_v: lane(peak_v, i),
            sat: lane(sat, i) as usize,
            p_max: lane(p_max, i),
            p_min: lane(p_min, i),
            energy: lane(energy, i),
            yr: lane(yr, i),
            yi: lane(yi, i),
            cr: lane(cr, i),
            ci: lane(ci, i),
            ..Acc::new()
        };
        sim.s = s.lane::<K>(i);
        sim.k = n_steps;
        Ok(sim.finish())
    })
}

/// Record the scalar step's error for each lane in `failed` and restart those lanes from
/// their initial state, so that they keep computing finite values (ignored) while the others
/// finish.
#[cold]
fn record_failures<K: Pack4>(
    k: K,
    failed: <K::L as Real>::Mask,
    checks: &Checks<K::L>,
    t0: K::L,
    s: &mut State<K::L>,
    init: &[State; LANES],
    errors: &mut [Option<SimError>; LANES],
) {
    let mut states: [State; LANES] = std::array::from_fn(|i| s.lane::<K>(i));
    let failed = K::unpack_mask(failed);
    let (deflection, volume) = (
        K::unpack_mask(checks.deflection),
        K::unpack_mask(checks.volume),
    );
    let (pressure, speed) = (
        K::unpack_mask(checks.pressure),
        K::unpack_mask(checks.speed),
    );
    let (va, vb, t0) = (K::unpack(checks.va), K::unpack(checks.vb), K::unpack(t0));
    for i in 0..LANES {
        if !failed[i] {
            continue;
        }
        let c = Checks::<f64> {
            deflection: deflection[i],
            volume: volume[i],
            va: va[i],
            vb: vb[i],
            pressure: pressure[i],
            speed: speed[i],
        };
        errors[i] = c.error(t0[i], &states[i]);
        states[i] = init[i];
        states[i].t = t0[i];
    }
    *s = State::lanes(k, states.each_ref());
}

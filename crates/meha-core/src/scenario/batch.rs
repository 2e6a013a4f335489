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
use crate::lanes::{F64x4, Real, gather, lane_set};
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
                for (j, r) in idx.into_iter().zip(run_lanes(lanes)) {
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

/// Four runs with the same step schedule in lockstep. The loop is `Sim::advance` for a
/// crest-started sine in degrees, with `f64` replaced by lanes.
fn run_lanes(sims: [Sim<'_>; LANES]) -> [Result<Metrics, SimError>; LANES] {
    let r = sims.each_ref();
    let plant = Plant::lanes(r.map(|s| &s.plant));
    let plant_tr = Plant::lanes(r.map(|s| &s.plant_tr));
    let init: [State; LANES] = r.map(|s| s.s);
    let mut s = State::lanes(init.each_ref());
    let amplitude = gather(r, |s| match s.run.scenario {
        Scenario::Sine { amplitude, .. } => amplitude,
        _ => 0.0,
    });
    let (rot_c, rot_s) = (gather(r, |s| s.rot_c), gather(r, |s| s.rot_s));
    let (tr_c, tr_s) = (gather(r, |s| s.rot_tr.0), gather(r, |s| s.rot_tr.1));
    let dt = gather(r, |s| s.dt);
    let (mut ec, mut es) = (gather(r, |s| s.ec), gather(r, |s| s.es));
    let mut theta_cmd = gather(r, |s| s.theta_cmd);
    let (n_tr, n_steps, w0) = (sims[0].n_tr, sims[0].n_steps, sims[0].w0);
    let rad = F64x4::splat(RAD_PER_DEG);
    let deg = F64x4::splat(DEG_PER_RAD);

    let zero = F64x4::ZERO;
    let (mut sum_e2, mut max_e, mut peak_i, mut peak_v, mut sat) = (zero, zero, zero, zero, zero);
    let mut p_max = F64x4::splat(f64::NEG_INFINITY);
    let mut p_min = F64x4::splat(f64::INFINITY);
    let (mut energy, mut yr, mut yi, mut cr, mut ci) = (zero, zero, zero, zero, zero);
    let mut errors: [Option<SimError>; LANES] = Default::default();
    let mut alive = <F64x4 as Real>::mask(true);

    for k in 0..n_steps {
        let (p, rc, rs) = if k < n_tr {
            (&plant_tr, tr_c, tr_s)
        } else {
            (&plant, rot_c, rot_s)
        };
        let t0 = s.t;
        let (out, checks) = advance(p, &mut s, theta_cmd);
        let failed = checks.failed() & alive;
        if failed.any() {
            record_failures(failed, &checks, t0, &mut s, &init, &mut errors);
            alive &= !failed;
            if !alive.any() {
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
        if k + 1 > w0 {
            let y = s.delta * deg;
            let e = a_cmd - y;
            sum_e2 += e * e;
            max_e = Real::max(max_e, e.abs());
            peak_i = Real::max(peak_i, s.current.abs());
            peak_v = Real::max(peak_v, out.voltage.abs());
            sat += <F64x4 as Real>::ones(out.saturated);
            p_max = Real::max(
                p_max,
                Real::max(Real::max(s.p_a, s.p_b), out.partner_p_high),
            );
            p_min = Real::min(p_min, Real::min(Real::min(s.p_a, s.p_b), out.partner_p_low));
            energy += out.power.electrical * dt;
            yr += y * c1;
            yi -= y * s1;
            cr += a_cmd * c1;
            ci -= a_cmd * s1;
        }
    }

    let lane = |v: F64x4, i: usize| v.to_array()[i];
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
        sim.s = s.lane(i);
        sim.k = n_steps;
        Ok(sim.finish())
    })
}

/// Record the scalar step's error for each lane in `failed` and restart those lanes from
/// their initial state, so that they keep computing finite values (ignored) while the others
/// finish.
#[cold]
fn record_failures(
    failed: F64x4,
    checks: &Checks<F64x4>,
    t0: F64x4,
    s: &mut State<F64x4>,
    init: &[State; LANES],
    errors: &mut [Option<SimError>; LANES],
) {
    let mut states: [State; LANES] = std::array::from_fn(|i| s.lane(i));
    for i in 0..LANES {
        if !lane_set(failed, i) {
            continue;
        }
        let c = Checks::<f64> {
            deflection: lane_set(checks.deflection, i),
            volume: lane_set(checks.volume, i),
            va: checks.va.to_array()[i],
            vb: checks.vb.to_array()[i],
            pressure: lane_set(checks.pressure, i),
            speed: lane_set(checks.speed, i),
        };
        errors[i] = c.error(t0.to_array()[i], &states[i]);
        states[i] = init[i];
        states[i].t = t0.to_array()[i];
    }
    *s = State::lanes(states.each_ref());
}

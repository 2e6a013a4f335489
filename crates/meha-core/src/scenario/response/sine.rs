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
use crate::scenario::run::{GainsChoice, Run};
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

/// One sine run of a bandwidth search: [`sine_run`] of `amplitude_deg` at `frequency_hz`
/// with a transient of `transient_s` and, with `start`, warm-started from an earlier run's
/// end (its state, the command's phase continuing from it) instead of at rest at the crest.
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
}

impl SineJob<'_> {
    fn prepare<'r>(&self, run: &'r Run) -> Result<crate::scenario::run::Sim<'r>, SimError> {
        let sim = crate::scenario::run::Sim::new(self.spec, self.sizing, run, true)?;
        Ok(sim.with_start(
            self.spec,
            self.transient_s,
            self.start.map(|e| (e.state, e.phase)),
        ))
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
    let runs: Vec<Run> = jobs.iter().map(SineJob::run).collect();
    let sims: Vec<_> = jobs.iter().zip(&runs).map(|(j, r)| j.prepare(r)).collect();
    let phases: Vec<(f64, f64)> = sims
        .iter()
        .map(|s| {
            s.as_ref()
                .map_or((0.0, 0.0), |s| (s.start_phase(), s.transient().1))
        })
        .collect();
    crate::scenario::batch::simulate_sims(sims, crate::scenario::LaneKernel::Auto)
        .into_iter()
        .zip(jobs.iter().zip(phases))
        .map(|(r, (j, (p0, tr)))| {
            r.map(|(m, state)| {
                let phase = end_phase(j.frequency_hz, p0, tr);
                (m, EndState { state, phase })
            })
        })
        .collect()
}

/// One [`SineJob`] on the scalar path (the reference the lanes of [`sine_jobs`] equal).
pub fn sine_job_scalar(job: &SineJob<'_>) -> Result<(Metrics, EndState), SimError> {
    let run = job.run();
    let sim = job.prepare(&run)?;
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
    let plant = Plant::new(
        spec,
        sizing,
        Gains::default(),
        crate::scenario::run::DT_MAX,
        0.5,
    )?;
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

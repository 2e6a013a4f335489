//! The general run: a [`Run`] (scenario, mode, step, gains, fault) → [`Metrics`] (+ an
//! optional [`Trace`]). Allocation-free unless a trace is recorded.
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x < bound)` also catches NaN, on purpose

use super::command::{CommandUnit, Scenario, SineStart, interpolate};
use super::metrics::Metrics;
use super::trace::{Energy, Trace};
use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::plant::{self, Partner, Plant, State, Stored};
use crate::sizing::Sizing;
use serde::{Deserialize, Serialize};

pub(super) use super::accumulate::{Acc, StepAcc};
pub(crate) use super::gains::AUTO_LEVER_RANGE;
pub use super::gains::{GainsChoice, auto_gains, resolve_gains, resolve_gains_sharing};
pub use super::steps::{
    DT_MAX, DT_SAFETY, MAX_STEPS, STEP_TAIL_S, TRANSIENT_DT_FACTOR, TRANSIENT_REST_PERIODS,
    TRANSIENT_S,
};

/// Settling band of a step: |error| ≤ this fraction of the step (–), docs/MODEL.md.
pub const SETTLING_BAND: f64 = 0.02;
/// A step has settled when, besides the band, the motor is at rest: |ω| ≤ this (rad/s,
/// ≈ 10 rpm). Table 6-7's 140 ms reads as "until the motor comes to rest" (SEED-NOTES: its
/// 2 % band alone is entered before the overshoot peak).
pub const SETTLING_SPEED: f64 = 1.0;

/// One simulation request (the API the CLI and Python wrap).
///
/// * `scenario` — step, sine or series ([`Scenario`]);
/// * `mode` — single, active-active or active-damped;
/// * `dt_s` — fixed step (s); `None`: the spec's `[simulation] dt_s`, else
///   min([`DT_MAX`], [`DT_SAFETY`] × stability limit). For a sine the step is lowered to the
///   next value that divides the period exactly (`Metrics::dt_s` reports the one used). A step
///   above the design's stability limit is [`SimError::StepTooLarge`];
/// * `gains` — `None`: the spec's `[controller]` section (explicit keys, or `auto`);
/// * `fault_at_s` — only with `mode = active-active`: the second MEHA's bypass opens at this
///   time (it becomes damped); `Metrics::fault_deviation_deg` is the largest deviation from
///   the fault-free response (simulated in lockstep) after it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// What is commanded.
    pub scenario: Scenario,
    /// Redundancy mode.
    pub mode: Mode,
    /// Fixed step (s).
    pub dt_s: Option<f64>,
    /// Gains.
    pub gains: Option<GainsChoice>,
    /// Fault time (s).
    pub fault_at_s: Option<f64>,
}

impl Run {
    /// A run of `scenario` in `mode` with every other setting from the spec.
    pub fn new(scenario: Scenario, mode: Mode) -> Self {
        Self {
            scenario,
            mode,
            dt_s: None,
            gains: None,
            fault_at_s: None,
        }
    }
}

/// Simulate `run` for the design (`spec`, `sizing`), recording into `trace` when given.
///
/// Returns the [`Metrics`] of the scored window (sine: whole periods after the transient;
/// step and series: the whole run). With `trace`, every `trace.every`-th step is appended to
/// its columns (`every = 0`: chosen so about `trace.max_points` rows are kept) and
/// `trace.energy` holds the scored window's energy budget. Errors: invalid scenario or gains
/// ([`SimError::Param`], naming key, value and range), [`SimError::StepTooLarge`],
/// [`SimError::Diverged`] (time, state, value) — never a NaN metric.
///
/// ```
/// use meha_core::params::Mode;
/// use meha_core::scenario::{simulate, CommandUnit, Run, Scenario, Trace};
/// let spec = meha_core::Spec::prototype();
/// let sizing = meha_core::size(&spec).unwrap();
/// let step = Scenario::Step { amplitude: 18333.0, unit: CommandUnit::Increments, at_s: 0.0, duration_s: Some(0.3) };
/// let mut trace = Trace::with_max_points(500);
/// let m = simulate(&spec, &sizing, &Run::new(step, Mode::Single), Some(&mut trace)).unwrap();
/// assert!(m.rise_time_s.unwrap() > 0.0 && trace.t_s.len() <= 501);
/// ```
pub fn simulate(
    spec: &Spec,
    sizing: &Sizing,
    run: &Run,
    trace: Option<&mut Trace>,
) -> Result<Metrics, SimError> {
    simulate_with_energy(spec, sizing, run, trace).map(|(m, _)| m)
}

/// [`simulate`] that also returns the scored window's energy budget ([`Energy`]), which is
/// computed whether or not a trace is recorded (with a trace, `trace.energy` holds it too).
pub fn simulate_with_energy(
    spec: &Spec,
    sizing: &Sizing,
    run: &Run,
    mut trace: Option<&mut Trace>,
) -> Result<(Metrics, Energy), SimError> {
    let mut sim = Sim::new(spec, sizing, run, true)?;
    if let Some(tr) = trace.as_deref_mut() {
        sim.start_trace(tr);
    }
    sim.advance_to_end(trace.as_deref_mut())?;
    let energy = sim.energy_budget();
    if let Some(tr) = trace {
        tr.energy = energy;
    }
    Ok((sim.finish(), energy))
}

/// [`simulate`] without a trace and with one step size for the whole run: the transient of a
/// crest-started sine at the window's step instead of [`TRANSIENT_DT_FACTOR`] × it. The
/// setting before issue 6 (the benches' baseline; the transient study's reference).
pub fn simulate_fixed_step(spec: &Spec, sizing: &Sizing, run: &Run) -> Result<Metrics, SimError> {
    Sim::new(spec, sizing, run, false)?.run(None)
}

/// One run in progress: the prepared plant, state, command and metric accumulators.
///
/// [`simulate`] is `new` → `advance` until `done` → `finish`.
#[derive(Debug, Clone)]
pub(super) struct Sim<'r> {
    pub(super) run: &'r Run,
    pub(super) plant: Plant,
    /// The plant at the transient's step (= `plant` unless the transient is coarse).
    pub(super) plant_tr: Plant,
    /// Steps of the coarse transient (0: none).
    pub(super) n_tr: usize,
    pub(super) rot_tr: (f64, f64),
    /// The first step's velocity update as a fraction of that step
    /// ([`plant::step::advance_kicked`]): 0.5 from the state at one instant the run starts
    /// from, 1 from a warm start (the end state of an earlier run, whose velocities are
    /// already half a step on).
    pub(super) first_kick: f64,
    pub(super) s: State,
    pub(super) reference: Option<State>,
    pub(super) fault_k: Option<usize>,
    pub(super) unit: CommandUnit,
    pub(super) n_nom: f64,
    pub(super) inc: f64,
    pub(super) dt: f64,
    pub(super) period: f64,
    pub(super) n_steps: usize,
    pub(super) w0: usize,
    pub(super) k: usize,
    pub(super) rot_c: f64,
    pub(super) rot_s: f64,
    pub(super) ec: f64,
    pub(super) es: f64,
    pub(super) cursor: usize,
    pub(super) a_cmd: f64,
    pub(super) theta_cmd: f64,
    pub(super) is_step: bool,
    pub(super) step_at: f64,
    pub(super) band: f64,
    pub(super) sign: f64,
    pub(super) every: usize,
    pub(super) acc: Acc,
    /// Energy flows of the scored window (J), accumulated on every scalar run.
    pub(super) energy: Energy,
    /// Energy stored at the start of the scored window (J).
    pub(super) stored0: Stored,
    pub(super) st: StepAcc,
}

/// A run is its own prepared run (`batch::simulate_sims` takes runs or what holds them).
impl<'r> AsRef<Sim<'r>> for Sim<'r> {
    fn as_ref(&self) -> &Self {
        self
    }
}

impl<'r> AsMut<Sim<'r>> for Sim<'r> {
    fn as_mut(&mut self) -> &mut Self {
        self
    }
}

impl Sim<'_> {
    /// The command's phase (rad, the crest 0) at the start of the run.
    pub(super) fn start_phase(&self) -> f64 {
        self.es.atan2(self.ec)
    }

    /// Steps of the transient, and its length (s).
    pub(super) fn transient(&self) -> (usize, f64) {
        if self.n_tr > 0 {
            (self.n_tr, self.n_tr as f64 * self.plant_tr.dt)
        } else {
            (self.w0, self.w0 as f64 * self.dt)
        }
    }

    /// The command at step `k` with the sine's phasor (cos, sin) = (`c`, `sn`).
    #[inline]
    pub(super) fn command(&mut self, k: usize, c: f64, sn: f64) -> f64 {
        let dt = self.dt;
        match &self.run.scenario {
            Scenario::Step {
                amplitude, at_s, ..
            } => {
                if (k as f64) * dt >= *at_s - 0.5 * dt {
                    *amplitude
                } else {
                    0.0
                }
            }
            Scenario::Sine {
                amplitude, start, ..
            } => match start {
                SineStart::Crest => amplitude * c,
                SineStart::Rest => amplitude * sn,
            },
            Scenario::Series { t_s, values, .. } => {
                interpolate(t_s, values, &mut self.cursor, k as f64 * dt)
            }
        }
    }

    /// The measured signal y (output deg; motor commands: θ/N).
    #[inline]
    fn y_of(&self, theta: f64, delta: f64) -> f64 {
        match self.unit {
            CommandUnit::Deg => delta.to_degrees(),
            CommandUnit::Increments => (theta / self.n_nom).to_degrees(),
        }
    }

    fn start_trace(&mut self, tr: &mut Trace) {
        self.every = if tr.every > 0 {
            tr.every
        } else {
            self.n_steps.div_ceil(tr.max_points.max(1)).max(1)
        };
        tr.every = self.every;
        record(
            tr,
            &self.plant,
            &self.s,
            self.unit,
            self.a_cmd,
            0.0,
            0.0,
            self.plant.accumulator.pressure(self.s.acc_compression),
            self.inc,
        );
    }

    /// The span of step `k`'s velocity update (s; `p` its plant), the leapfrog's
    /// ([`plant::step::advance_kicked`], docs/MODEL.md "Integrator and step size", round
    /// seven): half the first step from the run's start state, the mean of the transient's
    /// and the window's step where one hands over to the other, the step elsewhere.
    #[inline]
    pub(super) fn kick(&self, k: usize, p: &Plant) -> f64 {
        if k == 0 {
            self.first_kick * p.dt
        } else if k == self.n_tr {
            0.5 * (self.plant_tr.dt + self.plant.dt)
        } else {
            p.dt
        }
    }

    #[inline]
    pub(super) fn done(&self) -> bool {
        self.k >= self.n_steps
    }

    /// `advance` until `done`, then `finish` (recording into `trace` when given).
    #[inline]
    pub(super) fn run(mut self, trace: Option<&mut Trace>) -> Result<Metrics, SimError> {
        self.advance_to_end(trace)?;
        Ok(self.finish())
    }

    /// [`Sim::run`] without a trace, also returning the state after the last step (where a
    /// warm-started run of a bandwidth search starts, `prepare::Draft::with_start`). In place
    /// (issue 16, round twelve: a batch's runs are not moved out of it to run alone).
    pub(super) fn run_to_end(&mut self) -> Result<(Metrics, State), SimError> {
        self.advance_to_end(None)?;
        let s = self.s;
        Ok((self.finish(), s))
    }

    /// [`Sim::advance`] until [`Sim::done`] (recording into `trace` when given). On x86-64
    /// with AVX2 and FMA (`pulp::x86::V3`, detected at run time as the lanes' kernel is) the
    /// loop is compiled with that instruction set: VEX-encoded three-operand scalar
    /// arithmetic, fewer register copies than the x86-64 baseline's SSE2. The operations
    /// are the same IEEE ones in the same order (Rust never contracts a·b + c by itself; the
    /// step's fused multiply–adds, issue 16's round eleven, are `f64::mul_add`: one rounding,
    /// a `vfmadd` here and the library's correctly rounded `fma` in the baseline loop), so the
    /// results are bitwise those of the baseline loop, which runs elsewhere.
    pub(super) fn advance_to_end(&mut self, trace: Option<&mut Trace>) -> Result<(), SimError> {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = pulp::x86::V3::try_new() {
            return v3.vectorize(
                #[inline(always)]
                || self.advance_loop(trace),
            );
        }
        self.advance_loop(trace)
    }

    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn advance_loop(&mut self, mut trace: Option<&mut Trace>) -> Result<(), SimError> {
        while !self.done() {
            self.advance(trace.as_deref_mut())?;
        }
        Ok(())
    }

    /// One step of the plant (and the fault-free reference), the command and the metrics
    /// (`#[inline(always)]`: compiled into [`Sim::advance_to_end`]'s loop with its
    /// instruction set).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    pub(super) fn advance(&mut self, trace: Option<&mut Trace>) -> Result<(), SimError> {
        let k = self.k;
        let dt = self.dt;
        if Some(k) == self.fault_k {
            self.s.set_partner(Partner::Damped);
        }
        let (p, (rot_c, rot_s)) = if k < self.n_tr {
            (&self.plant_tr, self.rot_tr)
        } else {
            (&self.plant, (self.rot_c, self.rot_s))
        };
        let kick = self.kick(k, p);
        let out = plant::step::step_kicked(p, &mut self.s, self.theta_cmd, kick)?;
        if let Some(r) = self.reference.as_mut() {
            plant::step::step_kicked(p, r, self.theta_cmd, kick)?;
        }
        // Advance the command to t_{k+1}.
        let (ec, es) = (self.ec, self.es);
        let (c1, s1) = (ec * rot_c - es * rot_s, es * rot_c + ec * rot_s);
        self.ec = c1;
        self.es = s1;
        self.a_cmd = self.command(k + 1, c1, s1);
        self.theta_cmd = theta_of(&self.plant, self.unit, self.inc, self.a_cmd);
        let t = (k + 1) as f64 * dt;
        let s = &self.s;
        let y = self.y_of(s.theta, s.delta);
        let y_cmd = y_cmd_of(self.unit, self.inc, self.n_nom, self.a_cmd);
        let acc = &mut self.acc;

        if let (Some(r), Some(kf)) = (self.reference.as_ref(), self.fault_k)
            && k >= kf
        {
            let y_ref = match self.unit {
                CommandUnit::Deg => r.delta.to_degrees(),
                CommandUnit::Increments => (r.theta / self.n_nom).to_degrees(),
            };
            acc.fault_dev = acc.fault_dev.max((y - y_ref).abs());
        }
        acc.sample_input(&out);
        if k + 1 > self.w0 {
            acc.sample(y, y_cmd, c1, s1, s, &out, dt);
        }
        if k + 1 > self.w0 {
            let e = &mut self.energy;
            let pw = &out.power;
            e.electrical_j += pw.electrical * dt;
            e.resistive_j += pw.resistive * dt;
            e.friction_input_j += pw.friction_input * dt;
            e.friction_output_j += pw.friction_output * dt;
            e.throttling_j += pw.throttling * dt;
            e.refeed_j += pw.refeed * dt;
            e.mechanical_j += pw.mechanical * dt;
        } else if k + 1 == self.w0 {
            self.stored0 = self.plant.stored_energy(&self.s);
        }
        if self.is_step && t >= self.step_at {
            let st = &mut self.st;
            let ys = self.sign * y;
            let tgt = self.sign * st.target;
            let interp =
                |level: f64| st.t_prev + (t - st.t_prev) * (level - st.y_prev) / (ys - st.y_prev);
            if st.t10.is_none() && ys >= 0.1 * tgt {
                st.t10 = Some(interp(0.1 * tgt));
            }
            if st.t90.is_none() && ys >= 0.9 * tgt {
                st.t90 = Some(interp(0.9 * tgt));
            }
            st.peak = st.peak.max(ys);
            st.theta_peak = st.theta_peak.max(self.sign * s.theta);
            if (ys - tgt).abs() > self.band || s.omega.abs() > SETTLING_SPEED {
                st.last_out = t;
            } else {
                st.ever_in = true;
            }
            st.y_prev = ys;
            st.t_prev = t;
        }
        if let Some(tr) = trace
            && (k + 1).is_multiple_of(self.every)
        {
            record(
                tr,
                &self.plant,
                &self.s,
                self.unit,
                self.a_cmd,
                out.voltage,
                0.0,
                out.p_acc,
                self.inc,
            );
        }
        self.k = k + 1;
        Ok(())
    }

    /// The energy budget of the scored window so far: the accumulated flows and the change
    /// of the stored energy since the window began.
    pub(super) fn energy_budget(&self) -> Energy {
        let (a, b) = (self.stored0, self.plant.stored_energy(&self.s));
        Energy {
            stored_kinetic_j: b.kinetic - a.kinetic,
            stored_magnetic_j: b.magnetic - a.magnetic,
            stored_hydraulic_j: b.hydraulic - a.hydraulic,
            stored_accumulator_j: b.accumulator - a.accumulator,
            ..self.energy
        }
    }

    /// The metrics of the finished run.
    pub(super) fn finish(&self) -> Metrics {
        let (acc, st, s, dt, period) = (&self.acc, &self.st, &self.s, self.dt, self.period);
        let n = acc.n.max(1) as f64;
        let mut m = Metrics {
            rms_error_deg: (acc.sum_e2 / n).sqrt(),
            max_error_deg: acc.max_e,
            peak_current_a: acc.peak_i,
            peak_voltage_v: acc.peak_v,
            saturated_fraction: acc.sat / n,
            peak_pressure_pa: acc.p_max,
            min_pressure_pa: acc.p_min,
            input_peak_pressure_pa: acc.p_in_max,
            input_min_pressure_pa: acc.p_in_min,
            dt_s: dt,
            kp_position_per_s: self.plant.gains.kp_position,
            ki_position_per_s2: self.plant.gains.ki_position,
            kp_speed_v_s_per_rad: self.plant.gains.kp_speed,
            ki_speed_v_per_rad: self.plant.gains.ki_speed,
            ..Metrics::default()
        };
        if period > 0.0 {
            let (ratio, lag) = acc.phasors.gain_and_lag();
            m.amplitude_ratio = Some(ratio);
            m.phase_lag_deg = Some(lag);
            m.energy_per_period_j = Some(
                acc.energy
                    / ((self.n_steps - self.w0) as f64 * dt / period)
                        .round()
                        .max(1.0),
            );
        }
        if self.is_step {
            let amplitude = match &self.run.scenario {
                Scenario::Step { amplitude, .. } => *amplitude,
                _ => 0.0,
            };
            let target_theta = theta_of(&self.plant, self.unit, self.inc, amplitude);
            let (sign, band) = (self.sign, self.band);
            let tgt = sign * st.target;
            m.rise_time_s = match (st.t10, st.t90) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            };
            m.overshoot_deg = Some((st.peak - tgt).max(0.0));
            m.overshoot_increments =
                Some(((st.theta_peak - sign * target_theta) / self.inc).max(0.0));
            let settled_at_end = (st.y_prev - tgt).abs() <= band && s.omega.abs() <= SETTLING_SPEED;
            m.settling_time_s =
                (settled_at_end && st.ever_in).then(|| (st.last_out - self.step_at).max(0.0));
            m.steady_error_deg = Some(sign * (tgt - st.y_prev));
        }
        if self.reference.is_some() {
            m.fault_deviation_deg = Some(acc.fault_dev);
        }
        m
    }
}

/// Motor-angle command (rad) of a command value `a` in `unit`.
#[inline]
pub(super) fn theta_of(plant: &Plant, unit: CommandUnit, inc: f64, a: f64) -> f64 {
    match unit {
        CommandUnit::Deg => plant.motor_angle(a.to_radians()),
        CommandUnit::Increments => a * inc,
    }
}

/// The commanded signal in output deg (motor commands: θ/N).
#[inline]
pub(super) fn y_cmd_of(unit: CommandUnit, inc: f64, n_nom: f64, a: f64) -> f64 {
    match unit {
        CommandUnit::Deg => a,
        CommandUnit::Increments => (a * inc / n_nom).to_degrees(),
    }
}

#[allow(clippy::too_many_arguments)]
fn record(
    tr: &mut Trace,
    plant: &Plant,
    s: &State,
    unit: CommandUnit,
    a_cmd: f64,
    v: f64,
    _i: f64,
    p_acc: f64,
    inc: f64,
) {
    let cmd_deg = match unit {
        CommandUnit::Deg => a_cmd,
        CommandUnit::Increments => plant.deflection_of(a_cmd * inc).to_degrees(),
    };
    tr.t_s.push(s.t);
    tr.command_deg.push(cmd_deg);
    tr.deflection_deg.push(s.delta.to_degrees());
    tr.motor_speed_rad_per_s.push(s.omega);
    tr.current_a.push(s.current);
    tr.voltage_v.push(v);
    tr.p_a_pa.push(s.p_a);
    tr.p_b_pa.push(s.p_b);
    tr.p_acc_pa.push(p_acc);
    tr.motor_angle_rad.push(s.theta);
}

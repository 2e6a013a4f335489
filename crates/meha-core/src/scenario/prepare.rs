//! A run's preparation (issue 16, round ten): the [`Probe`] — the plant at [`DT_MAX`] and
//! its stability limit from which a run's step is chosen (docs/MODEL.md "Integrator and step
//! size") — and the [`Draft`], a run whose plants carry only their steps until
//! [`Draft::build`] gives them their electrics (docs/MODEL.md "Performance", "Round ten, the
//! searches' preparation"). [`Sim::with_probe`] is `Draft::new` → `Draft::build`.
#![allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x < bound)` also catches NaN, on purpose

use super::accumulate::{Acc, StepAcc};
use super::command::{CommandUnit, Scenario, SineStart};
use super::gains::resolve_gains;
use super::run::{Run, SETTLING_BAND, Sim, theta_of, y_cmd_of};
use super::steps::{
    DT_MAX, DT_SAFETY, MAX_STEPS, STEP_TAIL_S, TRANSIENT_DT_FACTOR, TRANSIENT_REST_PERIODS,
    TRANSIENT_S,
};
use super::trace::Energy;
use crate::error::{ParamError, SimError};
use crate::params::{Mode, Spec};
use crate::plant::{Gains, INCREMENTS_PER_REV, Partner, Plant, State, stability};
use crate::sizing::Sizing;
use std::f64::consts::PI;

fn bad(key: &'static str, value: f64, range: &str) -> SimError {
    SimError::Param(ParamError::OutOfRange {
        section: "scenario",
        key,
        value,
        range: range.into(),
    })
}

/// A run's probe plant (its constants at [`DT_MAX`] for the command's lever range) and
/// the plant's stability limit ([`stability::step_limit`], s, and its eigenvalue, 1/s): what
/// [`Sim::with_gains`] derives from the design, the gains, the partner and the range before
/// it chooses the step (≈ 30 k instructions: the plant and its eigenvalues). A bandwidth
/// search's sine runs differ only in their frequency, so a search builds it once and its
/// other runs reuse it ([`Sim::with_probe`]; issue 16). Since round twelve the limit is
/// computed only where a step needs it: a step min(cap, safety × limit) whose cap a
/// certified bound of the eigenvalue proves ([`Probe::at_least`]) takes the cap without it
/// (bit for bit the same step).
#[derive(Debug, Clone, Copy)]
pub(super) struct Probe {
    plant: Plant,
    gains: Gains,
    partner: Partner,
    range: f64,
    /// (limit, eigenvalue) once computed ([`Probe::exact`]).
    exact: Option<(f64, f64)>,
    /// The certified bound of the eigenvalue once formed (1/s; for the first cap asked,
    /// [`Probe::at_least`]), so that the probe's other runs only compare.
    rho: Option<f64>,
}

/// `a` and `b` the same bits (`==` would take −0 for +0).
fn same_bits(a: &Gains, b: &Gains) -> bool {
    let bits = |g: &Gains| [g.kp_position, g.ki_position, g.kp_speed, g.ki_speed].map(f64::to_bits);
    bits(a) == bits(b)
}

impl Probe {
    fn new(
        spec: &Spec,
        sizing: &Sizing,
        gains: Gains,
        range: f64,
        partner: Partner,
    ) -> Result<Self, SimError> {
        Ok(Self::of(
            &Plant::new(spec, sizing, gains, DT_MAX, range)?,
            gains,
            range,
            partner,
        ))
    }

    /// The probe of `plant` (built at [`DT_MAX`] for `range`) with `gains` in the mode of
    /// `partner`.
    fn of(plant: &Plant, gains: Gains, range: f64, partner: Partner) -> Self {
        let plant = Plant { gains, ..*plant };
        Self {
            plant,
            gains,
            partner,
            range,
            exact: None,
            rho: None,
        }
    }

    /// Whether this probe has its exact limit and `other` (the same design's, or none)
    /// has not: a search then keeps this one (`rounds::search_many_traced_probed`).
    pub(super) fn knows_more_than(&self, other: Option<&Probe>) -> bool {
        self.exact.is_some() && other.is_none_or(|o| o.exact.is_none())
    }

    /// The stability limit (s) and its eigenvalue (1/s), [`stability::step_limit`] of the
    /// probe's plant and partner (computed once).
    fn exact(&mut self) -> (f64, f64) {
        *self
            .exact
            .get_or_insert_with(|| stability::step_limit(&self.plant, self.partner))
    }

    /// Whether `safety * limit >= cap` (floating point, the exact limit's) is certain:
    /// from the exact limit where it is known, else from the certified bound
    /// ([`stability::certifies`]; `false` there says nothing), formed once for the first
    /// cap asked ([`stability::fastest_eigenvalue_bound`] squares until it certifies that
    /// one). Where true, `cap.min(safety * limit)` is `cap`, and `cap > limit` is false.
    fn at_least(&mut self, safety: f64, cap: f64) -> bool {
        if let Some((limit, _)) = self.exact {
            safety * limit >= cap
        } else {
            let (plant, partner) = (&self.plant, self.partner);
            let rho = *self.rho.get_or_insert_with(|| {
                stability::fastest_eigenvalue_bound(plant, partner, safety, cap)
            });
            stability::certifies(rho, safety, cap)
        }
    }
}

/// `cap.min(safety × limit)` of the run's exact stability limit — computed only where the
/// limit is not proven not to bind (the same bits either way: [`Probe::at_least`]).
fn bounded(probe: &mut Probe, fault_limit: Option<f64>, safety: f64, cap: f64) -> f64 {
    match fault_limit {
        Some(limit) => cap.min(safety * limit),
        None if probe.at_least(safety, cap) => cap,
        None => cap.min(safety * probe.exact().0),
    }
}

/// A run in preparation (issue 16, round ten): a [`Sim`] whose two plants hold their steps
/// (`dt`) but still the probe's electrics (at [`DT_MAX`]); [`Draft::build`] gives them the
/// electrics' exact factors at their steps ([`Plant::with_step`]) once, after a bandwidth
/// search's run has changed its start and steps ([`Draft::with_start`],
/// [`Draft::with_steps`]) — before, each of these rebuilt the plants (up to five
/// `with_step`s a run where two do) and moved the whole run in and out. Until then only
/// what does not depend on the step is read of the plants (lever, motor angle, rest
/// state, stored energy: no electrics' factor), so the bits are those of building the plants
/// at each change.
pub(super) struct Draft<'r> {
    sim: Sim<'r>,
    /// The probe the run's step came from (its exact limit computed where a step needed it).
    probe: Probe,
    /// A fault run's stability limit (s; computed always: the faster of its two modes).
    fault_limit: Option<f64>,
}

impl<'r> Draft<'r> {
    /// [`Sim::with_probe`] without the plants' electrics at their steps.
    pub(super) fn new(
        spec: &Spec,
        sizing: &Sizing,
        run: &'r Run,
        coarse_transient: bool,
        gains: Gains,
        probe: Option<&Probe>,
    ) -> Result<Self, SimError> {
        Self::new_primed(spec, sizing, run, coarse_transient, gains, probe, None)
    }

    /// [`Draft::new`] with `prime` = (safety, cap) the tightest cap the run's steps will
    /// ask (a search run's window, [`Draft::with_steps`]): a probe without its certified
    /// bound forms it for that cap first, not for the default step's (which it then
    /// certifies too where it can) — else the bound would stop at the looser cap's need and
    /// the tighter one compute the eigenvalues. Cost only: the bits are the same.
    pub(super) fn new_primed(
        spec: &Spec,
        sizing: &Sizing,
        run: &'r Run,
        coarse_transient: bool,
        gains: Gains,
        probe: Option<&Probe>,
        prime: Option<(f64, f64)>,
    ) -> Result<Self, SimError> {
        let partner = Partner::of(run.mode);
        if run.fault_at_s.is_some() && run.mode != Mode::ActiveActive {
            return Err(SimError::Param(ParamError::Inconsistent {
                section: "scenario",
                key: "fault_at_s",
                value: run.fault_at_s.unwrap_or(f64::NAN),
                reason: "a fault needs mode = active-active (it switches to active-damped)".into(),
            }));
        }
        let unit = run.scenario.unit();
        let n_nom = sizing.reduction_ratio_nominal;
        let inc = 2.0 * PI / INCREMENTS_PER_REV;
        // Amplitude in output radians (approximate for increments) for the lever range.
        let to_rad = |a: f64| match unit {
            CommandUnit::Deg => a.to_radians(),
            CommandUnit::Increments => a * inc / n_nom,
        };
        let (span, period, t_end, window_start_t) = match &run.scenario {
            Scenario::Step {
                amplitude,
                at_s,
                duration_s,
                ..
            } => {
                if !(amplitude.is_finite()) {
                    return Err(bad("amplitude", *amplitude, "finite"));
                }
                if !(at_s.is_finite() && *at_s >= 0.0) {
                    return Err(bad("at_s", *at_s, "[0, ∞)"));
                }
                (
                    to_rad(*amplitude).abs(),
                    0.0,
                    duration_s.unwrap_or(at_s + STEP_TAIL_S),
                    0.0,
                )
            }
            Scenario::Sine {
                amplitude,
                frequency_hz,
                duration_s,
                start,
                ..
            } => {
                if !(amplitude.is_finite()) {
                    return Err(bad("amplitude", *amplitude, "finite"));
                }
                if !(frequency_hz.is_finite() && *frequency_hz > 0.0 && *frequency_hz <= 1000.0) {
                    return Err(bad("frequency_hz", *frequency_hz, "(0, 1000]"));
                }
                let p = 1.0 / frequency_hz;
                let tr = match start {
                    SineStart::Crest => TRANSIENT_S,
                    SineStart::Rest => TRANSIENT_REST_PERIODS * p,
                };
                let d = duration_s.unwrap_or(tr + p);
                let periods = ((d - tr) / p + 1e-9).floor();
                if !(periods >= 1.0) {
                    return Err(bad(
                        "duration_s",
                        d,
                        &format!("≥ transient {tr} s + one period {p} s"),
                    ));
                }
                (to_rad(*amplitude).abs(), p, tr + periods * p, tr)
            }
            Scenario::Series { t_s, values, .. } => {
                if t_s.len() != values.len() || t_s.is_empty() {
                    return Err(bad(
                        "values",
                        values.len() as f64,
                        &format!("as many samples as t_s ({})", t_s.len()),
                    ));
                }
                if t_s.windows(2).any(|w| !(w[1] > w[0]))
                    || !t_s.iter().chain(values).all(|v| v.is_finite())
                {
                    return Err(bad("t_s", f64::NAN, "finite, strictly increasing"));
                }
                let m = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                (to_rad(m), 0.0, t_s[t_s.len() - 1], 0.0)
            }
        };
        if !(t_end.is_finite() && t_end > 0.0 && t_end <= 1e4) {
            return Err(bad("duration_s", t_end, "(0, 10000]"));
        }
        let range = (1.5 * span + 0.1).min(1.4);

        // Step size: stability limit from the linearised plant. A probe of this design at
        // this range serves whole when gains and partner match; else its plant does, which
        // depends on neither (`Plant::new` only stores the gains; issue 16, round eleven: a
        // design's other mode), with the stability limit of this run's gains and partner.
        let mut probe = match probe {
            Some(p) if run.fault_at_s.is_none() && p.range.to_bits() == range.to_bits() => {
                if same_bits(&p.gains, &gains) && p.partner == partner {
                    *p
                } else {
                    Probe::of(&p.plant, gains, range, partner)
                }
            }
            _ => Probe::new(spec, sizing, gains, range, partner)?,
        };
        if let Some((safety, cap)) = prime {
            probe.at_least(safety, cap);
        }
        // A fault run: the faster of its mode's and active-damped's eigenvalues, both
        // computed (rare: no shortcut).
        let fault = run.fault_at_s.map(|_| {
            let (limit, lambda) = probe.exact();
            let lambda_fault = stability::step_limit(&probe.plant, Partner::Damped).1;
            if lambda_fault > lambda {
                (2.0 / lambda_fault, lambda_fault)
            } else {
                (limit, lambda)
            }
        });
        let fault_limit = fault.map(|(limit, _)| limit);
        let mut dt = match run.dt_s.or(spec.simulation.dt_s) {
            Some(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(bad("dt_s", dt, "(0, stability limit]"));
                }
                // `dt > limit` is false where the bound proves dt ≤ limit; else the exact
                // limit and eigenvalue decide and are reported.
                if fault.is_some() || !probe.at_least(1.0, dt) {
                    let (limit, lambda) = fault.unwrap_or_else(|| probe.exact());
                    if dt > limit {
                        return Err(SimError::StepTooLarge {
                            dt,
                            limit,
                            eigenvalue: lambda,
                        });
                    }
                }
                dt
            }
            None => bounded(&mut probe, fault_limit, DT_SAFETY, DT_MAX),
        };
        if period > 0.0 {
            dt = period / (period / dt).ceil();
        }
        // The step only (the electrics at it: `Draft::build`).
        let plant = Plant { dt, ..probe.plant };
        if !(dt.is_finite() && dt > 0.0 && t_end / dt <= MAX_STEPS) {
            return Err(bad(
                "dt_s",
                dt,
                &format!("a step with at most {MAX_STEPS:e} steps in {t_end} s"),
            ));
        }
        let mut n_steps = (t_end / dt).round() as usize;
        let mut w0 = (window_start_t / dt).round() as usize;

        let omega_c = if period > 0.0 { 2.0 * PI / period } else { 0.0 };
        let (rot_c, rot_s) = ((omega_c * dt).cos(), (omega_c * dt).sin());
        // Default step on a crest-started sine: the transient at TRANSIENT_DT_FACTOR × dt
        // (whole steps in the transient; since round four of issue 16 finer than the window,
        // the name `coarse` kept from when it was coarser), the window at dt.
        let coarse = coarse_transient
            && run.dt_s.or(spec.simulation.dt_s).is_none()
            && run.fault_at_s.is_none()
            && matches!(
                run.scenario,
                Scenario::Sine {
                    start: SineStart::Crest,
                    ..
                }
            );
        let (plant_tr, n_tr, rot_tr) = if coarse {
            let dt_tr = window_start_t / (window_start_t / (TRANSIENT_DT_FACTOR * dt)).ceil();
            let n_tr = (window_start_t / dt_tr).round() as usize;
            n_steps = n_tr + ((t_end - window_start_t) / dt).round() as usize;
            w0 = n_tr;
            let plant_tr = Plant { dt: dt_tr, ..plant };
            let rot = ((omega_c * dt_tr).cos(), (omega_c * dt_tr).sin());
            (plant_tr, n_tr, rot)
        } else {
            (plant, 0, (rot_c, rot_s))
        };

        // Initial state.
        // The accumulator at the operating temperature (its nominal compression without one).
        let acc0 = sizing.accumulator_compression_at_temperature_m;
        let n_p = partner.pistons();
        let j_lever = sizing.load_inertia_kg_m2
            + n_p * sizing.output_piston_mass_kg * sizing.lever_m * sizing.lever_m;
        // Crest start: the plant at rest at its own crest, where (P position loop) the command
        // crosses it, the command's phase being the loop's lag φ₀ = atan(ω/K_p,pos) past its
        // crest.
        let phi0 = match &run.scenario {
            Scenario::Sine {
                start: SineStart::Crest,
                ..
            } => (omega_c / gains.kp_position.max(1e-9)).atan(),
            _ => 0.0,
        };
        let to_theta = |a: f64| theta_of(&plant, unit, inc, a);
        let (delta0, torque0) = match &run.scenario {
            Scenario::Sine {
                amplitude,
                start: SineStart::Crest,
                ..
            } => {
                let d0 = plant.deflection_of(to_theta(*amplitude * phi0.cos()));
                (
                    d0,
                    (sizing.hinge_moment_slope_nm_per_rad - j_lever * omega_c * omega_c) * d0,
                )
            }
            Scenario::Series { values, .. } => {
                let d0 = plant.deflection_of(to_theta(values[0]));
                (d0, sizing.hinge_moment_slope_nm_per_rad * d0)
            }
            Scenario::Step { .. } | Scenario::Sine { .. } => (0.0, 0.0),
        };
        let mut s = plant.state_at_rest(delta0, torque0, partner, acc0);
        if phi0 > 0.0 {
            // The motor's own crest acceleration −ω² θ₀ is provided by the preset current too.
            s.current -=
                plant.inertia_motor * omega_c * omega_c * s.theta / plant.electrics.torque_constant;
            s.ctrl.int_speed = plant.electrics.resistance * s.current;
        }
        let reference: Option<State> = run.fault_at_s.map(|_| s);
        let fault_k = run.fault_at_s.map(|t| (t / dt).round() as usize);

        let is_step = matches!(run.scenario, Scenario::Step { .. });
        let (step_target, step_at) = if let Scenario::Step {
            amplitude, at_s, ..
        } = &run.scenario
        {
            (y_cmd_of(unit, inc, n_nom, *amplitude), *at_s)
        } else {
            (0.0, 0.0)
        };
        // Built as the draft returned (issue 16, round twelve: the run, ≈ 2.2 kB, was built
        // alone and then copied into an `Ok((draft, probe))` with a second 728-byte probe).
        let mut draft = Self {
            sim: Sim {
                run,
                plant,
                plant_tr,
                n_tr,
                rot_tr,
                first_kick: 0.5,
                s,
                reference,
                fault_k,
                unit,
                n_nom,
                inc,
                dt,
                period,
                n_steps,
                w0,
                k: 0,
                rot_c,
                rot_s,
                ec: phi0.cos(),
                es: phi0.sin(),
                cursor: 0,
                a_cmd: 0.0,
                theta_cmd: 0.0,
                is_step,
                step_at,
                band: SETTLING_BAND * step_target.abs(),
                sign: if step_target < 0.0 { -1.0 } else { 1.0 },
                every: 1,
                acc: Acc::new(0.0),
                energy: Energy::default(),
                stored0: plant.stored_energy(&s),
                st: StepAcc {
                    target: step_target,
                    y_prev: 0.0,
                    t_prev: 0.0,
                    t10: None,
                    t90: None,
                    peak: 0.0,
                    theta_peak: 0.0,
                    last_out: 0.0,
                    ever_in: false,
                },
            },
            probe,
            fault_limit,
        };
        let sim = &mut draft.sim;
        sim.a_cmd = sim.command(0, sim.ec, sim.es);
        sim.theta_cmd = theta_of(&sim.plant, unit, inc, sim.a_cmd);
        Ok(draft)
    }

    /// The run with its plants' electrics at their steps: the window's plant from the
    /// probe's at `plant.dt`, the transient's from it at `plant_tr.dt` (the same plant where
    /// the steps are the same bits) — bitwise what [`Plant::with_step`] at each change gave.
    ///
    /// In place (issue 16, round twelve: a search's run where its batch keeps it, not moved
    /// in and out), once, after the last change of the steps. Only the electrics are set:
    /// `with_step` changes the step (each plant holds its own already) and the electrics'
    /// factors, which depend on the spec's motor and the step alone, and the two plants
    /// differ in nothing else (`plant_tr` is `plant` at another `dt` from `Draft::new` on) —
    /// so the plants are those of `plant = plant.with_step(dt)`, `plant_tr =
    /// plant.with_step(dt_tr)` (or `plant` at the same bits), without two ≈ 0.7 kB plants
    /// rebuilt and copied per run.
    pub(super) fn build(&mut self, spec: &Spec) {
        let sim = &mut self.sim;
        let dt = sim.plant.dt;
        sim.plant.electrics = sim.plant.with_step(spec, dt).electrics;
        sim.plant_tr.electrics = if sim.plant_tr.dt.to_bits() == dt.to_bits() {
            sim.plant.electrics
        } else {
            sim.plant.with_step(spec, sim.plant_tr.dt).electrics
        };
    }

    /// The run (its plants' electrics at their steps once [`Draft::build`] has run).
    pub(super) fn sim(&self) -> &Sim<'r> {
        &self.sim
    }

    /// This crest-started sine with another start (bandwidth searches, docs/MODEL.md
    /// "Linear model, frequency response and bandwidths"): a transient of `transient_s`
    /// (instead of [`TRANSIENT_S`]; at the coarse step of a default-step run, in whole
    /// coarse steps; 0: none) before the same scored window (the whole periods of the run),
    /// and with `start` = (state, phase) the plant starting from that state with the
    /// command's phase at `phase` (rad; the crest is 0) instead of at rest at its crest — the
    /// warm start from an earlier run's end state. Nothing else changes (plant, steps of the
    /// window, gains). Only for crest-started sines without a fault (others: unchanged).
    pub(super) fn with_start(&mut self, transient_s: f64, start: Option<(State, f64)>) {
        let s = &mut self.sim;
        let sine = matches!(
            s.run.scenario,
            Scenario::Sine {
                start: SineStart::Crest,
                ..
            }
        );
        if !sine || s.reference.is_some() || !(transient_s >= 0.0 && transient_s.is_finite()) {
            return;
        }
        let window = s.n_steps - s.w0;
        let omega_c = 2.0 * PI / s.period;
        if s.n_tr > 0 {
            // Coarse transient: whole coarse steps of at most TRANSIENT_DT_FACTOR × dt.
            let n_tr = (transient_s / (TRANSIENT_DT_FACTOR * s.dt)).ceil() as usize;
            let dt_tr = if n_tr > 0 {
                transient_s / n_tr as f64
            } else {
                s.dt
            };
            s.plant_tr.dt = dt_tr; // its electrics: `Draft::build`
            s.rot_tr = ((omega_c * dt_tr).cos(), (omega_c * dt_tr).sin());
            s.n_tr = n_tr;
            s.w0 = n_tr;
        } else {
            s.w0 = (transient_s / s.dt).round() as usize;
        }
        s.n_steps = s.w0 + window;
        if let Some((state, phase)) = start {
            s.s = State { t: 0.0, ..state };
            s.first_kick = 1.0;
            s.ec = phase.cos();
            s.es = phase.sin();
            s.a_cmd = s.command(0, s.ec, s.es);
            s.theta_cmd = theta_of(&s.plant, s.unit, s.inc, s.a_cmd);
        }
        s.stored0 = s.plant.stored_energy(&s.s);
    }

    /// This default-step crest-started sine at the steps of its own (the bandwidth
    /// searches' sine runs, `response::SineSteps`; docs/MODEL.md "Step of the search
    /// runs"): the scored window at min(`window_s`, `window_safety` × the stability limit),
    /// lowered to divide the period, and the transient (its length unchanged) at
    /// min(`transient_s`, `transient_safety` × the limit), lowered to divide it. The same
    /// start, command and window otherwise. Only for runs on the default step (no explicit
    /// `dt_s`) without a fault: others are returned unchanged (an explicit step is used
    /// throughout, as in every run).
    pub(super) fn with_steps(
        &mut self,
        spec: &Spec,
        window_s: f64,
        window_safety: f64,
        transient_s: f64,
        transient_safety: f64,
    ) {
        let s = &mut self.sim;
        let own = s.run.dt_s.or(spec.simulation.dt_s).is_none()
            && s.reference.is_none()
            && s.period > 0.0
            && matches!(
                s.run.scenario,
                Scenario::Sine {
                    start: SineStart::Crest,
                    ..
                }
            );
        if !own {
            return;
        }
        let dt = bounded(&mut self.probe, self.fault_limit, window_safety, window_s);
        let dt_tr = bounded(
            &mut self.probe,
            self.fault_limit,
            transient_safety,
            transient_s,
        );
        if !(dt > 0.0 && dt.is_finite() && dt_tr > 0.0 && dt_tr.is_finite()) {
            return;
        }
        let s = &mut self.sim;
        let window_len = (s.n_steps - s.w0) as f64 * s.dt;
        let (_, tr) = s.transient();
        let dt = s.period / (s.period / dt).ceil();
        let window = (window_len / dt).round() as usize;
        let n_tr = (tr / dt_tr).ceil() as usize;
        let dt_tr = if n_tr > 0 { tr / n_tr as f64 } else { dt };
        let omega_c = 2.0 * PI / s.period;
        // The steps (their electrics: `Draft::build`).
        s.plant.dt = dt;
        s.plant_tr.dt = dt_tr;
        s.dt = dt;
        s.rot_c = (omega_c * dt).cos();
        s.rot_s = (omega_c * dt).sin();
        s.rot_tr = ((omega_c * dt_tr).cos(), (omega_c * dt_tr).sin());
        s.n_tr = n_tr;
        s.w0 = n_tr;
        s.n_steps = n_tr + window;
        s.stored0 = s.plant.stored_energy(&s.s);
    }

    /// `cap.min(safety × the stability limit of the run's plant)` (s; the limit computed
    /// only where it may bind).
    pub(super) fn bounded(&mut self, safety: f64, cap: f64) -> f64 {
        bounded(&mut self.probe, self.fault_limit, safety, cap)
    }

    /// The probe the run used, with its exact limit where one of its steps needed it.
    pub(super) fn probe(&self) -> &Probe {
        &self.probe
    }

    /// [`Sim::transient`].
    pub(super) fn transient(&self) -> (usize, f64) {
        self.sim.transient()
    }
}

/// The run a draft holds, where it is (the batches run it in place: `batch::simulate_sims`).
impl<'r> AsRef<Sim<'r>> for Draft<'r> {
    fn as_ref(&self) -> &Sim<'r> {
        &self.sim
    }
}

impl<'r> AsMut<Sim<'r>> for Draft<'r> {
    fn as_mut(&mut self) -> &mut Sim<'r> {
        &mut self.sim
    }
}

/// The constructors of a run: every one goes through [`Draft`] (here, so that `run.rs`, which
/// runs a prepared [`Sim`], does not import its preparation back).
impl<'r> Sim<'r> {
    /// `coarse_transient`: allow the coarse transient of a default-step crest-started sine.
    pub(super) fn new(
        spec: &Spec,
        sizing: &Sizing,
        run: &'r Run,
        coarse_transient: bool,
    ) -> Result<Self, SimError> {
        let gains = resolve_gains(spec, sizing, run.mode, run.gains.as_ref())?;
        Self::with_gains(spec, sizing, run, coarse_transient, gains)
    }

    /// [`Sim::new`] with the gains already resolved (`resolve_gains` of `run.gains`).
    pub(super) fn with_gains(
        spec: &Spec,
        sizing: &Sizing,
        run: &'r Run,
        coarse_transient: bool,
        gains: Gains,
    ) -> Result<Self, SimError> {
        Self::with_probe(spec, sizing, run, coarse_transient, gains, None).map(|(sim, _)| sim)
    }

    /// [`Sim::with_gains`] reusing `probe` — the probe plant and stability limit of an
    /// earlier run of the same design (`spec`, `sizing`) — when it matches this run: whole
    /// with the same gains, partner and range bits and no fault; its plant alone with the
    /// same range and no fault (the plant depends on neither gains nor mode: a design's
    /// other mode, issue 16 round eleven); else it is built anew, as without one. Returns
    /// the run and the probe it used. The bits are those of building the probe here: the
    /// probe is a pure function of the design and what is compared.
    pub(super) fn with_probe(
        spec: &Spec,
        sizing: &Sizing,
        run: &'r Run,
        coarse_transient: bool,
        gains: Gains,
        probe: Option<&Probe>,
    ) -> Result<(Self, Probe), SimError> {
        Draft::new(spec, sizing, run, coarse_transient, gains, probe).map(|mut draft| {
            draft.build(spec);
            (draft.sim, draft.probe)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::linear::tests::random_designs;
    use crate::scenario::response::sine_run;

    /// The run's steps as computed before round twelve: every step from the exact limit
    /// (`stability::step_limit` of the probe plant), on 150 random designs and the prototype
    /// × 3 modes × auto and 1.6 × auto position gains: the tracking run's window and coarse
    /// transient (±20° at 3 Hz), the ±4° search's steps (`with_steps` at 2e-4 / 0.1 and
    /// 3e-4 / 0.15, on the ±4° range), and an explicit step just above the limit, which is
    /// `StepTooLarge` with the exact limit and eigenvalue, and one just below, which runs
    /// at it. Exact (bits): the shortcut may change no step and no message.
    #[test]
    fn the_steps_are_the_exact_limits_steps_bitwise() {
        let mut designs = random_designs(150, 5);
        let spec = Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        designs.push((spec, sizing));
        let mut capped = 0;
        for (spec, sizing) in &designs {
            for mode in Mode::ALL {
                let auto = resolve_gains(spec, sizing, mode, None).unwrap();
                let hot = Gains {
                    kp_position: 1.6 * auto.kp_position,
                    ..auto
                };
                for gains in [auto, hot] {
                    let exact = |amplitude_deg: f64| {
                        let span = amplitude_deg.to_radians();
                        let range = (1.5 * span + 0.1).min(1.4);
                        let p = Plant::new(spec, sizing, gains, DT_MAX, range).unwrap();
                        stability::step_limit(&p, Partner::of(mode))
                    };
                    let period = 1.0 / 3.0;
                    let divide = |dt: f64| period / (period / dt).ceil();
                    // Tracking run.
                    let run = sine_run(20.0, 3.0, mode, gains);
                    let (limit, lambda) = exact(20.0);
                    let sim = Sim::with_gains(spec, sizing, &run, true, gains).unwrap();
                    let dt = divide(DT_MAX.min(DT_SAFETY * limit));
                    capped += usize::from(DT_SAFETY * limit >= DT_MAX);
                    assert_eq!(sim.dt.to_bits(), dt.to_bits(), "{limit}");
                    let tr = TRANSIENT_S / (TRANSIENT_S / (TRANSIENT_DT_FACTOR * dt)).ceil();
                    assert_eq!(sim.plant_tr.dt.to_bits(), tr.to_bits());
                    // Explicit steps around the limit.
                    for (f, fails) in [(1.0 + 1e-9, true), (1.0 - 1e-9, false)] {
                        let run = Run {
                            dt_s: Some(f * limit),
                            ..run.clone()
                        };
                        match Sim::with_gains(spec, sizing, &run, true, gains) {
                            Err(SimError::StepTooLarge {
                                dt,
                                limit: l,
                                eigenvalue,
                            }) => {
                                assert!(fails);
                                assert_eq!(
                                    [dt, l, eigenvalue].map(f64::to_bits),
                                    [f * limit, limit, lambda].map(f64::to_bits)
                                );
                            }
                            Ok(sim) => {
                                assert!(!fails);
                                let dt = divide(f * limit);
                                assert_eq!(sim.dt.to_bits(), dt.to_bits());
                            }
                            Err(e) => panic!("{e}"),
                        }
                    }
                    // A ±4° search run at its own steps.
                    let run = sine_run(4.0, 3.0, mode, gains);
                    let (limit, _) = exact(4.0);
                    let mut draft = Draft::new(spec, sizing, &run, true, gains, None).unwrap();
                    draft.with_steps(spec, 2e-4, 0.1, 3e-4, 0.15);
                    draft.build(spec);
                    let sim = draft.sim();
                    let dt = divide(2e-4_f64.min(0.1 * limit));
                    assert_eq!(sim.dt.to_bits(), dt.to_bits(), "{limit}");
                    // The transient's length: the default run's coarse steps.
                    let coarse = {
                        let dt = divide(DT_MAX.min(DT_SAFETY * limit));
                        let dt_tr = TRANSIENT_S / (TRANSIENT_S / (TRANSIENT_DT_FACTOR * dt)).ceil();
                        (TRANSIENT_S / dt_tr).round() * dt_tr
                    };
                    let dt_tr = 3e-4_f64.min(0.15 * limit);
                    let tr = coarse / (coarse / dt_tr).ceil();
                    assert_eq!(sim.plant_tr.dt.to_bits(), tr.to_bits());
                }
            }
        }
        assert!(capped > 0, "the shortcut's case occurs");
    }
}

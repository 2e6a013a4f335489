//! Scenarios (step, sine, command series), runs and metrics.
//!
//! * [`command`] — [`Scenario`], [`CommandUnit`] (output deg or encoder increments), [`SineStart`];
//! * [`run`] — [`Run`], [`simulate`] (the general API), [`resolve_gains`];
//! * [`metrics`] — [`Metrics`]; [`trace`] — optional decimated [`Trace`] and energy budget;
//! * [`tracking`] — the explorer's standard run; [`tracking_many`] — the same for many jobs,
//!   in lockstep lanes, and [`simulate_many`] for any runs ([`batch`]).

mod accumulate;
mod accumulate_phasor;
pub mod batch;
pub mod command;
pub mod gains;
pub mod metrics;
mod prepare;
pub mod response;
pub mod run;
pub mod steps;
pub mod trace;

pub use batch::{LaneKernel, simulate_many, simulate_many_with, tracking_many, tracking_many_with};
pub use command::{CommandUnit, Scenario, SineStart};
pub use metrics::Metrics;
pub use run::{
    GainsChoice, Run, resolve_gains, simulate, simulate_fixed_step, simulate_with_energy,
};
pub use trace::{Energy, Trace};

use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::sizing::Sizing;

/// The explorer's standard run: ±`requirement.amplitude_deg` at `requirement.frequency_hz`,
/// closed loop, in `mode`, with the `[controller]` and `[simulation]` settings of `spec`;
/// whole-period sine metrics after the transient.
///
/// The sine starts at its crest with the plant at rest there ([`SineStart::Crest`]); the
/// scored window is the last whole period(s) after [`run::TRANSIENT_S`]
/// (`simulation.duration_s` sets the total, default transient + one period). No allocation.
pub fn tracking(spec: &Spec, sizing: &Sizing, mode: Mode) -> Result<Metrics, SimError> {
    simulate(spec, sizing, &tracking_run(spec, mode), None)
}

/// [`tracking`] with the setting before issue 6: one step for the whole run (the transient
/// at the window's step, [`run::simulate_fixed_step`]). The benches' baseline.
pub fn tracking_fixed_step(spec: &Spec, sizing: &Sizing, mode: Mode) -> Result<Metrics, SimError> {
    run::simulate_fixed_step(spec, sizing, &tracking_run(spec, mode))
}

/// The [`Run`] of [`tracking`].
pub fn tracking_run(spec: &Spec, mode: Mode) -> Run {
    Run {
        scenario: Scenario::Sine {
            amplitude: spec.requirement.amplitude_deg,
            unit: CommandUnit::Deg,
            frequency_hz: spec.requirement.frequency_hz,
            duration_s: spec.simulation.duration_s,
            start: SineStart::Crest,
        },
        mode,
        dt_s: None,
        gains: None,
        fault_at_s: None,
    }
}

#[cfg(test)]
mod tests;

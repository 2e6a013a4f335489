//! The rest-start pressure (`[simulation] rest_start = true`): the highest chamber pressure
//! of the required sine started from rest, start-up included.
//!
//! The explorer's tracking run starts at the sine's crest with the low side at the
//! accumulator pressure, so its pressures are those of sustained tracking in a circuit that
//! no harder motion has pumped up. From rest the command A sin 2πft starts at full speed; the
//! start-up draws one side below the accumulator pressure, the check valves refill it, and
//! only leakage (hours) takes the fluid out again: the whole cycle runs higher (docs/MODEL.md
//! "History of the pressures"). This run is that start: the thesis's sine from neutral at
//! rest, two periods of transient and one scored period, with every other setting of the
//! tracking run (gains, step, mode), and its peak over **every step** of the active MEHA's
//! chambers — the two sides and the input chambers — and over the scored window for every
//! MEHA, the damped one included.

use meha_core::SimError;
use meha_core::params::{Mode, Spec};
use meha_core::scenario::{CommandUnit, Run, Scenario, SineStart, Trace, simulate};
use meha_core::sizing::Sizing;

/// The rest-start run of `spec` in `mode`.
pub fn rest_run(spec: &Spec, mode: Mode) -> Run {
    Run {
        scenario: Scenario::Sine {
            amplitude: spec.requirement.amplitude_deg,
            unit: CommandUnit::Deg,
            frequency_hz: spec.requirement.frequency_hz,
            duration_s: None,
            start: SineStart::Rest,
        },
        mode,
        dt_s: None,
        gains: None,
        fault_at_s: None,
    }
}

/// The highest chamber pressure (Pa) of [`rest_run`]: every step of the active MEHA's two
/// sides and input chambers (the run's whole-run input peak), and the scored window's peak
/// of every MEHA.
pub fn rest_peak_pressure(spec: &Spec, sizing: &Sizing, mode: Mode) -> Result<f64, SimError> {
    let mut trace = Trace {
        every: 1,
        ..Trace::default()
    };
    let m = simulate(spec, sizing, &rest_run(spec, mode), Some(&mut trace))?;
    Ok(trace
        .p_a_pa
        .iter()
        .chain(&trace.p_b_pa)
        .fold(m.peak_pressure_pa.max(m.input_peak_pressure_pa), |a, &p| {
            a.max(p)
        }))
}

//! Scenarios (step, sine, command series), runs and metrics.
//!
//! PLACEHOLDER until the plant lands (issue 3): [`tracking`] is the function the explorer
//! calls; its signature is fixed, its body is not the model yet.

pub mod metrics;

pub use metrics::Metrics;

use crate::error::SimError;
use crate::params::{Mode, Spec};
use crate::sizing::Sizing;

/// The explorer's standard run: ±`requirement.amplitude_deg` at `requirement.frequency_hz`,
/// closed loop, in `mode`, with the `[controller]` and `[simulation]` settings of `spec`;
/// whole-period sine metrics after the transient.
pub fn tracking(spec: &Spec, sizing: &Sizing, mode: Mode) -> Result<Metrics, SimError> {
    // Placeholder (quasi-static estimate) so the explorer can be built in parallel.
    let share = match mode {
        Mode::ActiveActive => 0.5,
        Mode::Single | Mode::ActiveDamped => 1.0,
    };
    let i = sizing.holding_current_a * share;
    let v = spec.motor.resistance_ohm * i
        + spec.motor.back_emf_v_s_per_rad * sizing.required_motor_speed_rad_per_s;
    Ok(Metrics {
        amplitude_ratio: Some(1.0 / (1.0 + (spec.requirement.frequency_hz / sizing.bandwidth_hz).powi(2)).sqrt()),
        phase_lag_deg: Some((spec.requirement.frequency_hz / sizing.bandwidth_hz).atan().to_degrees()),
        rms_error_deg: spec.requirement.amplitude_deg * spec.requirement.frequency_hz / sizing.bandwidth_hz / 2f64.sqrt(),
        max_error_deg: spec.requirement.amplitude_deg * spec.requirement.frequency_hz / sizing.bandwidth_hz,
        peak_current_a: i,
        peak_voltage_v: v.min(spec.limits.supply_voltage_v),
        saturated_fraction: 0.0,
        peak_pressure_pa: sizing.accumulator_pressure_pa + sizing.required_torque_nm / sizing.lever_m / sizing.area_output_m2,
        min_pressure_pa: sizing.accumulator_pressure_pa,
        energy_per_period_j: Some(v * i / spec.requirement.frequency_hz),
        ..Metrics::default()
    })
}

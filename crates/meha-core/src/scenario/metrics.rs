//! Metrics of one simulated run. Scenario-specific metrics are `None` when they do not apply
//! (a step has no phase lag), never NaN.

use serde::Serialize;

/// Pressure over ambient below which the oil cavitates (Pa): 0, i.e. ambient. A mineral oil
/// filled at atmospheric pressure holds ≈ 8–9 % air by volume in solution (Henry's law);
/// below the pressure it was saturated at, that air comes out of solution (gaseous
/// cavitation), long before the vapour pressure (a few Pa absolute for a mineral oil,
/// −101 kPa here) is reached. The thesis names the risk for the low side of the connecting
/// channels (sec. 3.8). Conservative: gas release is slow, so a short excursion below it is a
/// flag, not necessarily damage.
pub const GAS_RELEASE_PRESSURE_PA: f64 = 0.0;

/// What a run reports. Units are in the names; angles are at the actuator output.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Metrics {
    /// Step: 10–90 % rise time (s).
    pub rise_time_s: Option<f64>,
    /// Step: overshoot beyond the commanded value (deg at the output).
    pub overshoot_deg: Option<f64>,
    /// Step: overshoot in motor-encoder increments (3000 per motor revolution, sec. 6.1).
    pub overshoot_increments: Option<f64>,
    /// Step: settling time into the band documented in docs/MODEL.md (s).
    pub settling_time_s: Option<f64>,
    /// Step: error at the end of the run (deg).
    pub steady_error_deg: Option<f64>,
    /// Sine: output/command amplitude at the command frequency (–).
    pub amplitude_ratio: Option<f64>,
    /// Sine: phase lag of the output behind the command (deg, positive = lagging).
    pub phase_lag_deg: Option<f64>,
    /// RMS tracking error over the scored window (deg).
    pub rms_error_deg: f64,
    /// Largest absolute tracking error over the scored window (deg).
    pub max_error_deg: f64,
    /// Largest absolute motor current (A).
    pub peak_current_a: f64,
    /// Largest absolute motor voltage (V).
    pub peak_voltage_v: f64,
    /// Fraction of the scored window with the voltage or current at its limit (–).
    pub saturated_fraction: f64,
    /// Highest pressure of any chamber of any MEHA over the scored window, input chambers
    /// included (Pa, over ambient).
    pub peak_pressure_pa: f64,
    /// Lowest pressure of any chamber of any MEHA over the scored window, input chambers
    /// included (Pa, over ambient).
    pub min_pressure_pa: f64,
    /// Highest input-chamber pressure of the active MEHA over the whole run, transient
    /// included: the node plus the connecting channel's drop on the side the nut pushes (Pa,
    /// over ambient).
    pub input_peak_pressure_pa: f64,
    /// Lowest input-chamber pressure of the active MEHA over the whole run, transient
    /// included: the node minus the channel drop on the side the nut draws from, the node
    /// taken as simulated and as relaxed to the accumulator pressure (Pa, over ambient).
    /// During a run the check valves pump the mean pressure up (a peak detector), so the
    /// worst suction of a flow is at the first motion after a rest, when leakage has brought
    /// both sides back to P_ac: P_ac − Δp_c(Q). Below [`GAS_RELEASE_PRESSURE_PA`] the oil
    /// releases dissolved air (cavitation; the explorer rejects such a design).
    pub input_min_pressure_pa: f64,
    /// Sine: electrical energy drawn per period by each active motor (J).
    pub energy_per_period_j: Option<f64>,
    /// Fault scenario: largest deviation from the fault-free response after t_fault (deg).
    pub fault_deviation_deg: Option<f64>,
    /// The fixed step actually used (s).
    pub dt_s: f64,
    /// Position-loop proportional gain the run used (1/s): explicit, or what `auto` chose.
    pub kp_position_per_s: f64,
    /// Position-loop integral gain the run used (1/s²).
    pub ki_position_per_s2: f64,
    /// Speed-loop proportional gain the run used (V·s/rad).
    pub kp_speed_v_s_per_rad: f64,
    /// Speed-loop integral gain the run used (V/rad).
    pub ki_speed_v_per_rad: f64,
    /// Linear bandwidth of the design in this mode with these gains (Hz, sec. 2.2's
    /// criterion; `scenario::response`). Set by [`super::response::add_bandwidths`] (the
    /// explorer, `meha-explore response`), `None` for a single run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth_linear_hz: Option<f64>,
    /// Small-signal (±4°, Table 2-2) bandwidth of the nonlinear plant (Hz); see
    /// `bandwidth_linear_hz`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth_small_signal_hz: Option<f64>,
    /// Large-signal (± the requirement's amplitude) bandwidth of the nonlinear plant (Hz);
    /// see `bandwidth_linear_hz`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth_large_signal_hz: Option<f64>,
    /// `bandwidth_large_signal_hz` over the requirement's frequency (–): ≥ 1 where the design
    /// meets the criterion at full amplitude beyond the required frequency.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracking_margin: Option<f64>,
}

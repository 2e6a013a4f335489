//! The plant state of one simulation.

use super::controller::ControllerState;
use super::mode::Partner;

/// State of the (first) active MEHA, the lever and the partner. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// Motor angle θ_m (rad) from neutral.
    pub theta: f64,
    /// Motor speed (rad/s).
    pub omega: f64,
    /// Motor stuck by static friction (Karnopp).
    pub motor_stuck: bool,
    /// Motor current (A).
    pub current: f64,
    /// Chamber pressures of sides A and B (Pa, absolute).
    pub p_a: f64,
    /// See `p_a`.
    pub p_b: f64,
    /// Accumulator spring compression (m).
    pub acc_compression: f64,
    /// Deflection δ (rad).
    pub delta: f64,
    /// Deflection rate (rad/s).
    pub delta_rate: f64,
    /// Lever stuck by the output pistons' static friction (Karnopp).
    pub lever_stuck: bool,
    /// Moment arm dx/dδ at `delta` (m), cached from the previous step's lever evaluation.
    pub arm: f64,
    /// Its derivative d²x/dδ² at `delta` (m).
    pub arm_d: f64,
    /// Controller integrators.
    pub ctrl: ControllerState,
    /// The second MEHA's role.
    pub partner: Partner,
}

/// What one step reports besides the new state (for metrics, traces and energy budgets).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepOut {
    /// Applied motor voltage (V) and mean current over the step (A).
    pub voltage: f64,
    /// See `voltage`.
    pub mean_current: f64,
    /// Voltage or current at its limit during this step.
    pub saturated: bool,
    /// Accumulator pressure (Pa).
    pub p_acc: f64,
    /// Damped partner's chamber pressures (Pa), equal to the active ones otherwise.
    pub partner_p_high: f64,
    /// See `partner_p_high`.
    pub partner_p_low: f64,
    /// Power terms averaged over the step (W) for one active MEHA (energy budget).
    pub power: Power,
}

/// Power flows of one step (W). Electrical in = the sum of the others over whole periods.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Power {
    /// Electrical power drawn by one active motor V Ī.
    pub electrical: f64,
    /// Copper loss R mean(I²).
    pub resistive: f64,
    /// Input-piston friction (at the nut) of one MEHA.
    pub friction_input: f64,
    /// Output-piston friction of all pistons on the lever, per active MEHA.
    pub friction_output: f64,
    /// Throttling in the connecting channels, bypass and leakage paths, per active MEHA.
    pub throttling: f64,
    /// Mechanical power into the hinge moment (aero load), per active MEHA.
    pub mechanical: f64,
}

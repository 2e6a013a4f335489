//! The plant state of one simulation.

use super::controller::ControllerState;
use super::mode::{Partner, Roles};
use crate::lanes::Real;

/// State of the (first) active MEHA, the lever and the partner. SI units (`R`: `f64`, or
/// lanes of several designs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<R: Real = f64> {
    /// Time (s).
    pub t: R,
    /// Motor angle θ_m (rad) from neutral.
    pub theta: R,
    /// Motor speed (rad/s).
    pub omega: R,
    /// Motor stuck by static friction (Karnopp).
    pub motor_stuck: R::Mask,
    /// Motor current (A).
    pub current: R,
    /// Chamber pressures of sides A and B (Pa, absolute).
    pub p_a: R,
    /// See `p_a`.
    pub p_b: R,
    /// Accumulator spring compression (m).
    pub acc_compression: R,
    /// Deflection δ (rad).
    pub delta: R,
    /// Deflection rate (rad/s).
    pub delta_rate: R,
    /// Lever stuck by the output pistons' static friction (Karnopp).
    pub lever_stuck: R::Mask,
    /// Moment arm dx/dδ at `delta` (m), cached from the previous step's lever evaluation.
    pub arm: R,
    /// Its derivative d²x/dδ² at `delta` (m).
    pub arm_d: R,
    /// Controller integrators.
    pub ctrl: ControllerState<R>,
    /// The second MEHA's role, as the step uses it (set by [`State::set_partner`]).
    pub roles: Roles<R>,
}

impl State {
    /// Give the second MEHA the role `partner` (a fault switches it to damped mid-run).
    pub fn set_partner(&mut self, partner: Partner) {
        self.roles = Roles::of(partner);
    }
}

/// What one step reports besides the new state (for metrics, traces and energy budgets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOut<R: Real = f64> {
    /// Applied motor voltage (V) and mean current over the step (A).
    pub voltage: R,
    /// See `voltage`.
    pub mean_current: R,
    /// Voltage or current at its limit during this step.
    pub saturated: R::Mask,
    /// The controller's voltage demand clamped at the supply this step (not the current
    /// limit): where the clamp engages, the current's peak is a corner between two samples
    /// (`scenario::accumulate`).
    pub voltage_clamped: R::Mask,
    /// The step's quasi-static current (A, `ElectricStep::steady`) and the electrical time
    /// constant L_a/R_a (s): the peak detector's corner.
    pub current_steady: R,
    /// See `current_steady`.
    pub current_lag_s: R,
    /// Accumulator pressure (Pa).
    pub p_acc: R,
    /// Damped partner's chamber pressures (Pa), equal to the active ones otherwise.
    pub partner_p_high: R,
    /// See `partner_p_high`.
    pub partner_p_low: R,
    /// Highest and lowest input-chamber pressure of the active MEHA at the end of the step
    /// (Pa): the nodes ± the connecting channel's drop (the input pistons push fluid through
    /// the channels, so the drawn side's input chambers sit below their node).
    pub input_p_high: R,
    /// See `input_p_high`.
    pub input_p_low: R,
    /// The drawn side's input chambers if its node were at the accumulator pressure, P_ac −
    /// |Δp_c| (Pa): a side relaxed by leakage after a rest, the worst case of this flow's
    /// suction (docs/MODEL.md).
    pub input_p_relaxed: R,
    /// Power terms averaged over the step (W) for one active MEHA (energy budget).
    pub power: Power<R>,
}

/// Power flows of one step (W). Electrical in = the sum of the others over whole periods.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Power<R = f64> {
    /// Electrical power drawn by one active motor V Ī.
    pub electrical: R,
    /// Copper loss R mean(I²).
    pub resistive: R,
    /// Input-piston friction (at the nut) of one MEHA.
    pub friction_input: R,
    /// Output-piston friction of all pistons on the lever, per active MEHA.
    pub friction_output: R,
    /// Throttling in the connecting channels, bypass and leakage paths, per active MEHA.
    pub throttling: R,
    /// Throttling in the check valves while they refeed a side (Figs. 3-14, 3-15).
    pub refeed: R,
    /// Mechanical power into the hinge moment (aero load), per active MEHA.
    pub mechanical: R,
}

//! Step sizes and run lengths of the general run ([`super::run`]): the default step and its
//! stability fraction, the transients before a sine's scored window and the transient's step,
//! the guard on a run's length (docs/MODEL.md "Integrator and step size").

/// Largest default step (s): the convergence study of docs/MODEL.md. Issue 16, round four
/// (the speed PI and back-EMF at the motor speed predicted at mid-step, `plant::step`):
/// every metric of the prototype and the extreme designs within 0.45 % of the dt → 0 limit,
/// 0.33 % on halving, with the transient at [`TRANSIENT_DT_FACTOR`] × it (8e-5 s). Fixed
/// steps are not smooth in dt (stick–slip events): 9e-5 s gives 0.51 %, 1.2e-4 s 0.62 %
/// (minimum pressure of the lever-35/piston-5 design, active-damped). 6.67e-5 s before
/// (round three), 5e-5 s in round one, 4e-5 s before issue 16.
pub const DT_MAX: f64 = 1e-4;
/// Default step as a fraction of the stability limit 2/|λ|max (–): |λ| dt ≤ 0.2.
pub const DT_SAFETY: f64 = 0.1;
/// Transient before the scored window of a crest-started sine (s): with 0.1 s the peak
/// pressure is still 1.3–3.5 % below its value one period later (check-valve pump-up in the
/// second period); with 0.2 s every metric is within 0.1 % of a 0.3 s transient (prototype
/// and feasible extremes, docs/MODEL.md).
pub const TRANSIENT_S: f64 = 0.2;
/// Step of a crest-started sine's transient as a multiple of the window's step (–), when the
/// step is the default (an explicit `dt_s` is used throughout). The transient only has to
/// bring the plant onto its periodic orbit (check-valve pump-up, integrators); its states are
/// handed to the window's step. The check valves' pump-up in the transient sets the mean
/// pressure of the window, and it grows with the transient's step: with the 1e-4 s window,
/// a transient at 1e-4 / 1.2e-4 s moves the minimum pressure of the lever-35/piston-5 design
/// (active-damped) by 0.58 / 0.63 % from the dt → 0 limit, at 8e-5 s 0.43 %. So since round
/// four the transient is *finer* than the window: 0.8 × 1e-4 s = 8e-5 s (2 500 + 3 334 steps
/// at 3 Hz instead of 2 000 + 4 998). Was 1.5 × 6.67e-5 s = 1e-4 s (round three), 4 × 5e-5 s
/// before. Convergence and transient studies: docs/MODEL.md.
pub const TRANSIENT_DT_FACTOR: f64 = 0.8;
/// Transient before the scored window of a rest-started sine (s): the start-up and the
/// check-valve pump-up take about one period more.
pub const TRANSIENT_REST_PERIODS: f64 = 2.0;
/// Most steps one run may take (–): guards against a vanishing stability limit.
pub const MAX_STEPS: f64 = 1e9;
/// Default simulated time after a step (s).
pub const STEP_TAIL_S: f64 = 0.5;

//! Step sizes and run lengths of the general run ([`super::run`]): the default step and its
//! stability fraction, the transients before a sine's scored window and the transient's step,
//! the guard on a run's length (docs/MODEL.md "Integrator and step size").

/// Largest default step (s): the convergence study of docs/MODEL.md. Issue 16, round nine
/// (the sampled PI's integrals by the trapezoid rule, the output flow at the mid-step arm, the
/// peak current's clamp corner located between samples): every metric of the prototype and
/// the extreme designs within 0.35 % of the run at 5e-6 s (0.34 % of the dt → 0 limit at
/// dt/10), 0.27 % on halving, with the transient at 1.25 × this step = 1.75e-4 s
/// ([`TRANSIENT_DT_FACTOR`]): 1 143 + 2 381 steps per tracking run at 3 Hz instead of
/// round eight's 1 334 + 2 778 (−14 %). 1.6e-4 s also passes those studies (0.37 / 0.32 /
/// 0.38 %), but on the twenty quick.toml designs that moved most it is 0.68 % off a 1e-5 s
/// run (active-active peak currents; 1.2e-4 / 1.3e-4 / 1.4e-4 / 1.5e-4 s: 0.46 / 0.41 /
/// 0.48 / 0.62 %, round eight's default 0.90 %). Round ten (diagnosis, kept): what puts 1.5e-4
/// and 1.6e-4 s over 0.5 % there is a smooth second-order error of the fast slews' peak
/// currents (lead 2.75 mm / gear 2, active-active: −0.34 / −0.48 / −0.82 % at fixed 1.4e-4 /
/// 1.6e-4 / 2e-4 s), not an event between samples; the Karnopp stop's corner and the reversal
/// spike at the voltage limit scatter by up to ±0.55 % on top at any of these steps.
/// 1.2e-4 s in rounds seven and eight, 1e-4 s
/// in round four (transient 8e-5 s), 6.67e-5 s in round three, 5e-5 s in round one, 4e-5 s
/// before issue 16.
pub const DT_MAX: f64 = 1.4e-4;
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
/// handed to the window's step (the velocity update of the first window step spans the mean
/// of the two steps, `plant::step::advance_kicked`). The check valves' pump-up in the
/// transient sets the mean pressure of the window, so the transient's step sets the minimum
/// pressure of the lever-35/piston-5 design (active-damped), the study's worst case until
/// round nine. 1.25 since issue 16's round eight: 1.25 × 1.4e-4 s = 1.75e-4 s since round
/// nine (lowered to divide 0.2 s: 1 143 steps); with the window at 1.5e-4 s, transients of
/// 1.5e-4 / 1.75e-4 / 2e-4 / 2.25e-4 s put that minimum pressure 0.34 / 0.31 / 0.32 / 0.62 %
/// off the run at 5e-6 s (above 2e-4 s the pump-up fails). Round eight: 1.25 × 1.2e-4 s =
/// 1.5e-4 s; 1 × dt in round seven, 0.8 × 1e-4 s in round four (the run then started half a
/// step off, see `advance_kicked`), 1.5 × 6.67e-5 s = 1e-4 s in round three, 4 × 5e-5 s
/// before. Convergence and transient studies: docs/MODEL.md.
pub const TRANSIENT_DT_FACTOR: f64 = 1.25;
/// Transient before the scored window of a rest-started sine (s): the start-up and the
/// check-valve pump-up take about one period more.
pub const TRANSIENT_REST_PERIODS: f64 = 2.0;
/// Most steps one run may take (–): guards against a vanishing stability limit.
pub const MAX_STEPS: f64 = 1e9;
/// Default simulated time after a step (s).
pub const STEP_TAIL_S: f64 = 0.5;

//! Step sizes and run lengths of the general run ([`super::run`]): the default step and its
//! stability fraction, the transients before a sine's scored window and the transient's step,
//! the guard on a run's length (docs/MODEL.md "Integrator and step size").

/// Largest default step (s): the convergence study of docs/MODEL.md. Issue 16, round seven
/// (the leapfrog's start, `plant::step::advance_kicked`), kept in round eight (the motor's
/// friction at its predicted speed): every metric of the prototype and the extreme designs
/// within 0.37 % of the dt → 0 limit (0.39 % of the run at 5e-6 s), 0.31 % on halving, with
/// the transient at 1.25 × this step ([`TRANSIENT_DT_FACTOR`]). Fixed steps of 1e-4 / 1.2e-4 /
/// 1.3e-4 / 1.5e-4 s give 0.31 / 0.41 / 0.48 / 0.51 % against 5e-6 s; above 1.3e-4 s the
/// peak current at the voltage limit (a corner sampled at the step ends) makes the studies
/// fail at some steps and pass at others (1.35e-4 s: 0.51 % on halving; 1.4e-4 s: 0.72 % of
/// the transient against the fixed step). 1e-4 s in round four
/// (transient 8e-5 s), 6.67e-5 s in round three, 5e-5 s in round one, 4e-5 s before issue 16.
pub const DT_MAX: f64 = 1.2e-4;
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
/// pressure of the lever-35/piston-5 design (active-damped), the study's worst case. Since
/// issue 16's round eight (the motor's friction at its predicted speed and a breakaway's at
/// the kick's mean speed, `plant::step::advance_kicked`) 1.25 × 1.2e-4 s = 1.5e-4 s: that
/// minimum pressure is 0.39 % off the run at 5e-6 s (0.36–0.43 % for any factor from 1 to
/// 1.45; 0.54–0.68 % at 1.6, 1.85 and 2.2, scattered: not smooth in the transient's step),
/// with 1 334 + 2 778 steps at 3 Hz instead of 1 667 + 2 778. Without round eight's friction
/// a factor of 1.1–1.4 gave 0.53–0.61 %. Was 1 × dt in round seven, 0.8 × 1e-4 s in round
/// four (the run then started half a step off, see `advance_kicked`), 1.5 × 6.67e-5 s =
/// 1e-4 s in round three, 4 × 5e-5 s before. Convergence and transient studies:
/// docs/MODEL.md.
pub const TRANSIENT_DT_FACTOR: f64 = 1.25;
/// Transient before the scored window of a rest-started sine (s): the start-up and the
/// check-valve pump-up take about one period more.
pub const TRANSIENT_REST_PERIODS: f64 = 2.0;
/// Most steps one run may take (–): guards against a vanishing stability limit.
pub const MAX_STEPS: f64 = 1e9;
/// Default simulated time after a step (s).
pub const STEP_TAIL_S: f64 = 0.5;

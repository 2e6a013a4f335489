//! Refeeding circuit: check valves and spring accumulator (Figs. 3-14, 3-15, eq. 3-36).
//!
//! A check valve opens when its side's pressure would fall below the accumulator pressure;
//! the fluid needed to hold it there, ΔV = (P_ac − P) V/B, is taken from the accumulator,
//! whose spring compression (and so its pressure P_ac = k_ac x_ac / A_ac) falls accordingly.
//! External leakage (eq. 3-54) flows the other way and compresses the spring.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;

/// Spring accumulator constants.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Accumulator<R = f64> {
    /// Piston area A_ac (m²).
    pub area: R,
    /// Spring stiffness k_ac (N/m).
    pub spring: R,
    /// k_ac / A_ac (Pa/m), precomputed: the hot loop multiplies instead of dividing.
    pub pressure_per_m: R,
    /// 1 / A_ac (1/m²).
    pub inv_area: R,
}

impl Accumulator {
    /// Accumulator of piston area `area` (m²) and spring stiffness `spring` (N/m).
    pub fn new(area: f64, spring: f64) -> Self {
        Self {
            area,
            spring,
            pressure_per_m: spring / area,
            inv_area: 1.0 / area,
        }
    }
}

impl<R: Real> Accumulator<R> {
    /// Pressure at spring compression `x` (m), eq. 3-36: k_ac x / A_ac.
    #[inline(always)]
    pub fn pressure(&self, x: R) -> R {
        self.pressure_per_m * x
    }

    /// Apply the check valve of one side: if `p` (Pa) is below `p_acc`, lift it to `p_acc`.
    /// Returns the refeed volume ΔV = (P_ac − p) V/B (m³) for a side of volume `v` (m³) and
    /// bulk modulus `b`, and the energy the valve dissipates (J): the accumulator delivers
    /// P_ac ΔV, the side's compressed fluid gains V (P_ac² − p²)/(2B), the difference
    /// ΔV (P_ac − p)/2 is throttled in the valve.
    #[inline(always)]
    pub fn check_valve(p: &mut R, p_acc: R, v: R, b: R) -> (R, R) {
        let open = p.lt(p_acc);
        let zero = p_acc.lit(0.0);
        if !R::any(open) {
            // Closed in every lane (most steps): the values below without their division,
            // which sat on the step's loop-carried chain (pressure → refeed → accumulator →
            // leakage → pressure) and queued behind the chambers' division in the divider.
            return (zero, zero);
        }
        let gap = p_acc - *p;
        let dv = gap * v / b;
        *p = R::select(open, p_acc, *p);
        (
            R::select(open, dv, zero),
            R::select(open, p_acc.lit(0.5) * dv * gap, zero),
        )
    }
}

//! Chamber pressures of one side each (eqs. 3-52..3-56, with the P_B correction of 3-56),
//! the algebraic channel drop (sec. 3.12: "a polynomial function of the flow rate") and the
//! internal/external leakage (eqs. 3-53, 3-54).
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;

/// Hydraulic constants of one MEHA's closed circuit (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Circuit<R = f64> {
    /// Fluid volume of one side at neutral V_o (m³), `Sizing::side_volume_m3`.
    pub side_volume: R,
    /// Bulk modulus B_o (Pa).
    pub bulk_modulus: R,
    /// Total input-piston area of one side, the 2A_ip of eqs. 3-49, 3-50, 3-55 (m²).
    pub area_input: R,
    /// Output-piston annulus A (m²).
    pub area_output: R,
    /// Laminar (Pa·s/m³) and quadratic (Pa·s²/m⁶) coefficients of one connecting channel.
    pub channel_r: R,
    /// See `channel_r`.
    pub channel_k: R,
    /// Internal leakage coefficient C_lossi (m³/(Pa·s)), eq. 3-53.
    pub internal_leakage: R,
    /// External leakage coefficient C_losse (m³/(Pa·s)), eq. 3-54.
    pub external_leakage: R,
}

/// Channel drop Δp(Q) = R Q + K Q|Q| (Pa), the laminar term of eq. 3-31 plus the CFD term.
/// `sizing::channels::pressure_drop`'s law, for lanes too, the quadratic term added by one
/// fused multiply–add (issue 16, round eleven: one rounding fewer than the sizing's
/// expression, so equal to it to an ulp).
#[inline(always)]
pub fn channel_drop<R: Real>(r: R, k: R, q: R) -> R {
    (k * q).mul_add(q.abs(), r * q)
}

/// Flows of one step (m³/s) for the energy budget.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flows<R = f64> {
    /// Internal leakage A → B, eq. 3-53.
    pub internal: R,
    /// External leakage of side A and side B into the accumulator, eq. 3-54 (3-56 with P_B).
    pub external_a: R,
    /// See `external_a`.
    pub external_b: R,
}

impl<R: Real> Circuit<R> {
    /// Instantaneous volumes (V_A, V_B) for output-piston displacement `x` and nut position
    /// `x_ip` (m): V_o + A x − 2A_ip x_ip and V_o − A x + 2A_ip x_ip (eqs. 3-55, 3-56).
    #[inline(always)]
    pub fn volumes(&self, x: R, x_ip: R) -> (R, R) {
        // The nut position (on the step's loop-carried chain) enters last, by one fused
        // multiply–add (issue 16, round eleven).
        let dv = self.area_input.neg_mul_add(x_ip, self.area_output * x);
        (self.side_volume + dv, self.side_volume - dv)
    }

    /// Advance (P_A, P_B) over `dt` with nut speed `v_nut` and output-piston speed `v_out`
    /// (m/s), volumes `va`, `vb`, accumulator pressure `p_acc` (explicit in the leakage
    /// terms, whose time constants are hours). Eqs. 3-52..3-56, the external leakage of
    /// side B using P_B (the printed P_A is a slip).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn advance(
        &self,
        p_a: R,
        p_b: R,
        v_nut: R,
        v_out: R,
        va: R,
        vb: R,
        p_acc: R,
        dt: R,
    ) -> (R, R, Flows<R>) {
        let q_in = self.area_input * v_nut; // eq. 3-49
        let q_op = self.area_output * v_out; // eq. 3-52
        let fl = Flows {
            internal: self.internal_leakage * (p_a - p_b), // eq. 3-53
            external_a: self.external_leakage * (p_a - p_acc), // eq. 3-54
            external_b: self.external_leakage * (p_b - p_acc), // eq. 3-56 corrected
        };
        // One division for both sides: B dt / V_A = B dt V_B / (V_A V_B), likewise for B.
        let k = dt * self.bulk_modulus / (va * vb);
        let pa = (k * vb).mul_add(q_in - q_op - fl.external_a - fl.internal, p_a); // eq. 3-55
        let pb = (k * va).mul_add(-q_in + q_op - fl.external_b + fl.internal, p_b); // eq. 3-56
        (pa, pb, fl)
    }
}

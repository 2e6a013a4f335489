//! Gear train: pitch diameters (eqs. 3-14..3-16), contact ratios (eqs. 3-17, 3-18 as printed,
//! plus the textbook form used for feasibility), tooth force (eq. 3-20) and AGMA bending
//! stress (eq. 3-19, factors of Table 4-4), gear inertias for eq. 3-40.

use std::f64::consts::PI;

/// AGMA factors of Table 4-4: geometry K_J, application K_a, size K_s, load distribution
/// K_ld (K_m in the table), rim thickness K_B, dynamic K_v.
pub const AGMA_KJ: f64 = 0.39;
/// Application factor K_a (Table 4-4).
pub const AGMA_KA: f64 = 2.0;
/// Size factor K_s (Table 4-4).
pub const AGMA_KS: f64 = 1.0;
/// Load-distribution factor K_ld (Table 4-4).
pub const AGMA_KLD: f64 = 1.0;
/// Rim-thickness factor K_B (Table 4-4).
pub const AGMA_KB: f64 = 1.0;
/// Dynamic factor K_v (Table 4-4).
pub const AGMA_KV: f64 = 0.76;

const PRESSURE_ANGLE: f64 = 20.0 * PI / 180.0;

/// Pitch diameter d = m N (m), eqs. 3-14, 3-15, 3-16.
#[inline]
pub fn pitch_diameter(module: f64, teeth: f64) -> f64 {
    module * teeth
}

/// Contact ratio of a mesh as printed in eqs. 3-17 / 3-18 (addendum `r + 1.25 m`, base
/// `r − m`: non-standard; reproduces eq. 4-2's 2.2, gives 2.24 where eq. 4-3 prints 3.2).
#[inline]
pub fn contact_ratio_thesis(module: f64, d1: f64, d2: f64) -> f64 {
    let term = |d: f64| ((d / 2.0 + 1.25 * module).powi(2) - (d / 2.0 - module).powi(2)).sqrt();
    (term(d1) + term(d2) - 0.5 * (d1 + d2) * PRESSURE_ANGLE.sin())
        / (PI * module * PRESSURE_ANGLE.cos())
}

/// Textbook involute contact ratio (addendum radius r + m, base radius r cos 20°), used
/// for the feasibility check against `min_contact_ratio`.
#[inline]
pub fn contact_ratio(module: f64, d1: f64, d2: f64) -> f64 {
    let c = PRESSURE_ANGLE.cos();
    let term = |d: f64| ((d / 2.0 + module).powi(2) - (d / 2.0 * c).powi(2)).sqrt();
    (term(d1) + term(d2) - 0.5 * (d1 + d2) * PRESSURE_ANGLE.sin()) / (PI * module * c)
}

/// Tooth force F_gear = T_e,max / (d_e/2) (N), eq. 3-20 (eq. 4-4 prints T/d_e = 15.7 N).
#[inline]
pub fn tooth_force(motor_torque: f64, d_e: f64) -> f64 {
    motor_torque / (d_e / 2.0)
}

/// AGMA bending stress σ_t = F/(m w) K_a K_s K_ld K_B/(K_v K_J) (Pa), eq. 3-19.
#[inline]
pub fn bending_stress(force: f64, module: f64, face_width: f64) -> f64 {
    force / (module * face_width) * AGMA_KA * AGMA_KS * AGMA_KLD * AGMA_KB / (AGMA_KV * AGMA_KJ)
}

/// Inertia of a solid steel disc of the pitch diameter, ρ π w d⁴/32 (kg·m²). Reproduces the
/// idler (1.89e-8) and ballscrew gear (4.8e-8) of Table 5-8 with w = 3 mm.
#[inline]
pub fn disc_inertia(density: f64, face_width: f64, d: f64) -> f64 {
    density * PI * face_width * d.powi(4) / 32.0
}

/// Mass of the same disc (kg).
#[inline]
pub fn disc_mass(density: f64, face_width: f64, d: f64) -> f64 {
    density * PI / 4.0 * d * d * face_width
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::mm;
    use approx::assert_relative_eq;

    #[test]
    fn eq_4_2_and_4_3_contact_ratios() {
        let (m, de, di, db) = (mm(0.5), mm(6.0), mm(9.5), mm(12.0));
        // Eq. 4-2 prints 2.2 (2 digits → 2.5 %).
        assert_relative_eq!(contact_ratio_thesis(m, de, di), 2.2, max_relative = 0.025);
        // Eq. 4-3 prints 3.2; its own formula gives 2.24 (SEED-NOTES): both documented.
        let printed = 3.2;
        let formula = contact_ratio_thesis(m, db, di);
        assert_relative_eq!(formula, 2.24, max_relative = 5e-3);
        assert!((formula - printed).abs() > 0.9);
        // Textbook values ≈ 1.48 and 1.57 (SEED-NOTES, 3 digits).
        assert_relative_eq!(contact_ratio(m, de, di), 1.48, max_relative = 5e-3);
        assert_relative_eq!(contact_ratio(m, db, di), 1.57, max_relative = 5e-3);
    }

    #[test]
    fn eq_4_4_and_4_5_gear_force_and_stress() {
        let de = mm(6.0);
        // Eq. 4-4 prints 15.7 N = T/d_e; eq. 3-20 as written gives 31.3 N.
        assert_relative_eq!(0.094 / de, 15.7, max_relative = 3e-3);
        assert_relative_eq!(tooth_force(0.094, de), 31.3, max_relative = 3e-3);
        // Eq. 4-5 prints 70.6 MPa from 15.7 N with w = 3 mm (3 digits).
        assert_relative_eq!(
            bending_stress(15.7, mm(0.5), mm(3.0)),
            70.6e6,
            max_relative = 2e-3
        );
    }

    #[test]
    fn table_5_8_gear_inertias() {
        // Solid steel discs (7800 kg/m³, w = 3 mm); the printed idler and ballscrew gear
        // inertias (3 and 2 digits) within 1 %; the motor gear (3.307e-9, with a hub) within 10 %.
        let w = mm(3.0);
        assert_relative_eq!(
            disc_inertia(7800.0, w, mm(9.5)),
            1.89e-8,
            max_relative = 0.01
        );
        assert_relative_eq!(
            disc_inertia(7800.0, w, mm(12.0)),
            4.8e-8,
            max_relative = 0.01
        );
        assert_relative_eq!(
            disc_inertia(7800.0, w, mm(6.0)),
            3.307e-9,
            max_relative = 0.1
        );
    }
}

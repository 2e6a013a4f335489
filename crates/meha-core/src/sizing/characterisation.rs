//! Quantities identified from the prototype's tests (chapter 6): friction from motor current
//! (eqs. 6-1..6-6) and the seal/drivetrain coefficients of `friction_model = "seals"`,
//! leakage coefficient from creep (Table 6-6), holding current (eq. 6-7).

use std::f64::consts::PI;

/// The friction tests of sec. 6.2 with the stainless-steel casings, as forces at the nut (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionTests {
    /// Input assembly (ballscrew, gears, input pistons oiled, no fluid pressure), breakout
    /// and running: Table 6-3, 142 / 118 N.
    pub input_static_n: f64,
    /// See `input_static_n`.
    pub input_kinetic_n: f64,
    /// The whole MEHA in the vice, no load: eqs. 6-3 / 6-4, 158 / 130 N.
    pub combined_static_n: f64,
    /// See `combined_static_n`.
    pub combined_kinetic_n: f64,
}

impl FrictionTests {
    /// The thesis's values (Table 6-3, eqs. 6-3, 6-4).
    pub const THESIS: Self = Self {
        input_static_n: 142.0,
        input_kinetic_n: 118.0,
        combined_static_n: 158.0,
        combined_kinetic_n: 130.0,
    };
}

/// The seals of one MEHA as the identification sees them (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SealGeometry {
    /// Input piston diameter (m) and pistons per side of the nut (–).
    pub input_piston: f64,
    /// See `input_piston`.
    pub input_pistons_per_side: f64,
    /// Output piston and rod diameters (m); the rod passes both end caps (eq. 3-33).
    pub output_piston: f64,
    /// See `output_piston`.
    pub shaft: f64,
    /// Total input-piston area of one side (m²) and output annulus (m²).
    pub area_input_side: f64,
    /// See `area_input_side`.
    pub area_output: f64,
    /// Ballscrew lead (m/rev).
    pub lead: f64,
}

/// Seal and drivetrain friction identified from [`FrictionTests`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SealIdentification {
    /// Breakout and running seal friction per unit circumference at zero pressure f_c (N/m).
    pub seal_static_n_per_m: f64,
    /// See `seal_static_n_per_m`.
    pub seal_kinetic_n_per_m: f64,
    /// Drivetrain drag at the ballscrew shaft, breakout and running (Nm).
    pub drivetrain_static_nm: f64,
    /// See `drivetrain_static_nm`.
    pub drivetrain_kinetic_nm: f64,
    /// Pressure difference across the output piston that moves it in the combined test,
    /// breakout and running (Pa).
    pub combined_dp_static_pa: f64,
    /// See `combined_dp_static_pa`.
    pub combined_dp_kinetic_pa: f64,
}

/// Identify the seal friction f_c (breakout, running) and the drivetrain drag from sec. 6.2's
/// test sequence, given the pressure coefficient `per_m_pa` f_p (N/(m·Pa)) and the fluid
/// pressure of the combined test `p_test` (Pa, the accumulator pressure: the circuit is
/// filled, the MEHA unloaded):
///
/// 1. Input assembly (Table 6-3), no pressure: F_in = n π d_ip f_c + F_dt.
/// 2. Whole MEHA (eqs. 6-3, 6-4): the output piston moves on a pressure difference ΔP that
///    overcomes its own seals, ΔP A = f_c π (d_p + 2 d_s) + f_p π d_p ΔP + f_p π d_s (2P + ΔP)
///    (piston seal on ΔP, rod seals on each side), and the nut force rises to
///    F_comb = F_in + f_p π d_ip n_side (2P + ΔP) + 2A_ip ΔP (input seals at their sides'
///    pressures). Channel drops are left out: the measured currents are flat over 300–6000
///    rpm (Tables 6-2, 6-4) to their 0.01 A resolution, ≈ 4 N at the nut.
///
/// Step 2 gives ΔP, then f_c; step 1 the drivetrain force F_dt, as a torque F_dt L/(2π) at
/// the ballscrew shaft. The thesis's own reading (eqs. 6-5, 6-6) is the f_p = 0 case of step 2
/// without the rods' and input seals' pressure terms: 16 / 12 N at the nut.
pub fn identify_seal_friction(
    tests: &FrictionTests,
    g: &SealGeometry,
    per_m_pa: f64,
    p_test: f64,
) -> SealIdentification {
    let fp = per_m_pa;
    let n = 2.0 * g.input_pistons_per_side;
    let one = |f_in: f64, f_comb: f64| {
        let k_in = fp * PI * g.input_piston * g.input_pistons_per_side;
        let dp = (f_comb - f_in - 2.0 * k_in * p_test) / (k_in + g.area_input_side);
        let f_out = dp * g.area_output;
        let fc = (f_out - fp * PI * g.output_piston * dp - fp * PI * g.shaft * (2.0 * p_test + dp))
            / (PI * (g.output_piston + 2.0 * g.shaft));
        let f_dt = f_in - n * PI * g.input_piston * fc;
        (fc, f_dt * g.lead / (2.0 * PI), dp)
    };
    let (fs, ts, dps) = one(tests.input_static_n, tests.combined_static_n);
    let (fc, tc, dpc) = one(tests.input_kinetic_n, tests.combined_kinetic_n);
    SealIdentification {
        seal_static_n_per_m: fs,
        seal_kinetic_n_per_m: fc,
        drivetrain_static_nm: ts,
        drivetrain_kinetic_nm: tc,
        combined_dp_static_pa: dps,
        combined_dp_kinetic_pa: dpc,
    }
}

/// Force at the nut from a motor current, I K_t (N_b/N_e) (2π/L) (N), eqs. 6-1..6-4
/// (`lead` in m/rev).
#[inline]
pub fn nut_force_from_current(current: f64, kt: f64, gear_ratio: f64, lead: f64) -> f64 {
    current * kt * gear_ratio * 2.0 * PI / lead
}

/// Leakage rate from the output creep Δx over `duration`: Q = A Δx / t (m³/s), Table 6-6.
#[inline]
pub fn leakage_rate(area_output: f64, creep: f64, duration: f64) -> f64 {
    area_output * creep / duration
}

/// Leakage coefficient C = Q / ΔP (m³/(Pa·s)), Table 6-6.
#[inline]
pub fn leakage_coefficient(rate: f64, pressure: f64) -> f64 {
    rate / pressure
}

/// Motor current to hold a hinge moment, T / N / K_t (A), eq. 6-7 (friction-free).
#[inline]
pub fn holding_current(torque: f64, n: f64, kt: f64) -> f64 {
    torque / n / kt
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{circle_area, mm};
    use approx::assert_relative_eq;

    #[test]
    fn eqs_6_1_to_6_6_friction() {
        let f = |i| nut_force_from_current(i, 0.0314, 2.0, mm(1.0));
        // Printed 196.9 / 150.6 N (eqs. 6-1, 6-2) vs formula 197.3 / 149.9: 0.5 %.
        assert_relative_eq!(f(0.5), 196.9, max_relative = 5e-3);
        assert_relative_eq!(f(0.38), 150.6, max_relative = 5e-3);
        assert_relative_eq!(f(0.4), 158.0, max_relative = 2e-3); // eq. 6-3
        assert_relative_eq!(f(0.33), 130.0, max_relative = 2e-3); // eq. 6-4
        // Eqs. 6-5, 6-6 (158 − 142 = 16 N, 130 − 118 = 12 N) are the f_p = 0, rod-free case of
        // `identify_seal_friction` (`seal_friction_defaults_are_the_identification_from_sec_6_2`).
    }

    #[test]
    fn seal_friction_defaults_are_the_identification_from_sec_6_2() {
        // Calibration pins: the `[design]` defaults are `identify_seal_friction` on the thesis's
        // tests, the prototype's seals and f_p = 0.05 N/(mm·MPa) at the prototype's accumulator
        // pressure, rounded to 4 significant digits (asserted at that rounding, 5e-4).
        let spec = crate::Spec::prototype();
        let s = crate::size(&spec).unwrap();
        let d = &spec.design;
        let g = SealGeometry {
            input_piston: mm(d.input_piston_mm),
            input_pistons_per_side: d.input_pistons_per_side,
            output_piston: mm(d.output_piston_mm),
            shaft: mm(d.shaft_mm),
            area_input_side: s.area_input_side_m2,
            area_output: s.area_output_m2,
            lead: s.lead_m_per_rev,
        };
        let (_, _, fp) = crate::plant::seals::coefficients(d);
        let id = identify_seal_friction(&FrictionTests::THESIS, &g, fp, s.accumulator_pressure_pa);
        eprintln!("{id:?}");
        assert_relative_eq!(
            id.seal_static_n_per_m,
            d.seal_static_friction_n_per_mm * 1e3,
            max_relative = 5e-4
        );
        assert_relative_eq!(
            id.seal_kinetic_n_per_m,
            d.seal_kinetic_friction_n_per_mm * 1e3,
            max_relative = 5e-4
        );
        assert_relative_eq!(
            id.drivetrain_static_nm,
            d.drivetrain_static_torque_mnm * 1e-3,
            max_relative = 5e-4
        );
        assert_relative_eq!(
            id.drivetrain_kinetic_nm,
            d.drivetrain_kinetic_torque_mnm * 1e-3,
            max_relative = 5e-4
        );
        // With f_p = 0 and no rods the identification is the thesis's own subtraction
        // (eqs. 6-5, 6-6): 16 / 12 N at the nut = the output piston's friction × 2A_ip/A.
        let bare = SealGeometry { shaft: 0.0, ..g };
        let id0 = identify_seal_friction(&FrictionTests::THESIS, &bare, 0.0, 0.0);
        let at_nut = |fc: f64| fc * PI * g.output_piston * g.area_input_side / g.area_output;
        assert_relative_eq!(at_nut(id0.seal_static_n_per_m), 16.0, max_relative = 1e-12);
        assert_relative_eq!(at_nut(id0.seal_kinetic_n_per_m), 12.0, max_relative = 1e-12);
    }

    #[test]
    fn table_6_6_leakage() {
        let a = circle_area(mm(6.0)) - circle_area(mm(3.0));
        // Each row: pressure (MPa), creep over one hour (mm), rate, coefficient; the creep is
        // printed to 1–2 digits, so the rate reproduces to 2 %.
        let rows = [
            (2.0, 0.07, 4.12e-13, 2.06e-19),
            (4.0, 0.13, 7.66e-13, 1.91e-19),
            (6.0, 0.2, 1.18e-12, 1.96e-19),
            (8.0, 0.27, 1.59e-12, 1.99e-19),
        ];
        let mut sum = 0.0;
        for (p, dx, q, c) in rows {
            let rate = leakage_rate(a, mm(dx), 3600.0);
            assert_relative_eq!(rate, q, max_relative = 2e-2);
            assert_relative_eq!(leakage_coefficient(q, p * 1e6), c, max_relative = 5e-3);
            sum += c;
        }
        assert_relative_eq!(sum / 4.0, 1.98e-19, max_relative = 5e-3);
    }

    #[test]
    fn eq_6_7_holding_current() {
        assert_relative_eq!(
            holding_current(4.0, 110.0, 0.0314),
            1.16,
            max_relative = 2e-3
        );
    }
}

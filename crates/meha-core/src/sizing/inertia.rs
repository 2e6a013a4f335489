//! Transmission inertia reflected to the motor, time constant and bandwidth (eqs. 3-40..3-44,
//! 2-11, 2-12). Lead enters per *radian* here (SEED-NOTES trap 2): `lead_per_rad = L/(2π)`.

use std::f64::consts::PI;

/// Gear-train inertia at the motor J_g = J_me + n_i (N_e/N_i)² J_i + (N_e/N_b)² J_bg (kg·m²),
/// eq. 3-40 (with `idlers` idler gears; Table 5-8 needs two).
#[inline]
pub fn gear_train(
    j_motor_gear: f64,
    j_idler: f64,
    idlers: f64,
    j_ballscrew_gear: f64,
    ne: f64,
    ni: f64,
    nb: f64,
) -> f64 {
    j_motor_gear + idlers * (ne / ni).powi(2) * j_idler + (ne / nb).powi(2) * j_ballscrew_gear
}

/// Ballscrew shaft and nut at the motor J_b = (N_e/N_b)² (J_bs + m_nut L²) (kg·m²), eq. 3-41.
#[inline]
pub fn ballscrew(j_shaft: f64, m_nut: f64, gear_ratio: f64, lead_per_rad: f64) -> f64 {
    (j_shaft + m_nut * lead_per_rad * lead_per_rad) / (gear_ratio * gear_ratio)
}

/// Input pistons at the motor J_ip = (N_e/N_b)² m_ip L² (kg·m²), eq. 3-42.
#[inline]
pub fn input_pistons(m_ip: f64, gear_ratio: f64, lead_per_rad: f64) -> f64 {
    m_ip * lead_per_rad * lead_per_rad / (gear_ratio * gear_ratio)
}

/// Output piston at the motor J = m L² (N_e/N_b)² (2A_ip/A)² (kg·m²), eq. 3-43.
#[inline]
pub fn output_piston(
    m: f64,
    gear_ratio: f64,
    lead_per_rad: f64,
    area_input_side: f64,
    area_output: f64,
) -> f64 {
    m * lead_per_rad * lead_per_rad / (gear_ratio * gear_ratio)
        * (area_input_side / area_output).powi(2)
}

/// Mechanical time constant τ = R_a (J_m + J_t + J_load/N²) / (K_t K_m) (s), eq. 2-12.
#[inline]
pub fn time_constant(r: f64, j_motor: f64, j_t: f64, j_load: f64, n: f64, kt: f64, ke: f64) -> f64 {
    r * (j_motor + j_t + j_load / (n * n)) / (kt * ke)
}

/// Bandwidth f = 1/(2π τ) (Hz), eq. 2-11 (sec. 3.11's reprint as 12πτ is a typo).
#[inline]
pub fn bandwidth(tau: f64) -> f64 {
    1.0 / (2.0 * PI * tau)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{circle_area, mm};
    use approx::assert_relative_eq;

    const L: f64 = 1e-3 / (2.0 * PI);

    #[test]
    fn table_5_8_components() {
        // Printed to 3 digits; the output piston (2.34e-10) is 1.6 % off its own formula
        // (rounded areas in the thesis) → 2 %.
        let jg = gear_train(3.307e-9, 1.89e-8, 2.0, 4.8e-8, 12.0, 19.0, 24.0);
        assert_relative_eq!(jg, 3.04e-8, max_relative = 3e-3);
        assert_relative_eq!(
            ballscrew(4.76e-8, 0.028, 2.0, L),
            1.21e-8,
            max_relative = 3e-3
        );
        assert_relative_eq!(ballscrew(0.0, 0.028, 2.0, L), 1.77e-10, max_relative = 3e-3);
        assert_relative_eq!(input_pistons(0.0127, 2.0, L), 8.04e-11, max_relative = 3e-3);
        let aip = 2.0 * circle_area(mm(6.0));
        let a = circle_area(mm(6.0)) - circle_area(mm(3.0));
        assert_relative_eq!(
            output_piston(0.00528, 2.0, L, aip, a),
            2.34e-10,
            max_relative = 2e-2
        );
    }

    #[test]
    fn table_5_8_total_and_eqs_5_5_5_6() {
        // The component sum is 4.28e-8; Table 5-8 prints twice that, 8.56e-8 (SEED-NOTES).
        let sum = 3.04e-8 + 1.21e-8 + 8.04e-11 + 2.34e-10;
        assert_relative_eq!(sum, 4.28e-8, max_relative = 2e-3);
        assert_relative_eq!(2.0 * sum, 8.56e-8, max_relative = 2e-3);
        // Eq. 5-5 prints 23.2 ms, with the printed (doubled) total; its formula on the
        // component sum gives 22.7 ms.
        let printed = time_constant(12.4, 0.52e-6, 8.56e-8, 0.015, 110.0, 0.0314, 0.0314);
        assert_relative_eq!(printed, 23.2e-3, max_relative = 2e-3);
        let summed = time_constant(12.4, 0.52e-6, sum, 0.015, 110.0, 0.0314, 0.0314);
        assert_relative_eq!(summed, 22.7e-3, max_relative = 2e-3);
        // Sec. 5.4: J_load = I/N² = 1.24e-6.
        assert_relative_eq!(0.015 / 110.0_f64.powi(2), 1.24e-6, max_relative = 2e-3);
        // Eq. 5-6: 6.86 Hz from the printed 23.2 ms; 7.0 Hz from the component sum.
        assert_relative_eq!(bandwidth(summed), 7.01, max_relative = 2e-3);
        assert_relative_eq!(bandwidth(printed), 6.86, max_relative = 2e-3);
    }
}

//! Piston areas, pressure, output force and torque, strokes (eqs. 3-21..3-24, Table 4-5).
//!
//! Naming (SEED-NOTES trap 1): `area_one_input_piston` is one input piston; `area_input_side`
//! is the total input-piston area on one side of the nut (the `A_ip` of eqs. 3-2, 3-21 and the
//! `2 A_ip` of eqs. 3-26, 3-32, 3-43, 3-49, 3-50). The two are never mixed.

use crate::units::circle_area;

/// Output-piston annulus A = π/4 (d_p² − d_shaft²) (m²), eq. 3-22 (double-rod piston: the
/// same annulus on both sides, eq. 3-33).
#[inline]
pub fn output_area(d_piston: f64, d_shaft: f64) -> f64 {
    circle_area(d_piston) - circle_area(d_shaft)
}

/// Maximum pressure above the accumulator pressure ΔP_max = F_b,max / A_ip (Pa), eq. 3-21.
#[inline]
pub fn max_pressure(ballscrew_force: f64, area_input_side: f64) -> f64 {
    ballscrew_force / area_input_side
}

/// Output-piston force F_max = ΔP_max A (N), eq. 3-22.
#[inline]
pub fn output_force(dp: f64, area_output: f64) -> f64 {
    dp * area_output
}

/// Output torque T_max = F_max l_l sin θ (Nm), eq. 3-23.
#[inline]
pub fn output_torque(force: f64, lever: f64, sin_theta: f64) -> f64 {
    force * lever * sin_theta
}

/// Nominal output stroke ±x = l_l tan δ_max (m), Table 4-5's "nominal ±x".
#[inline]
pub fn output_stroke_nominal(lever: f64, delta_max: f64) -> f64 {
    lever * delta_max.tan()
}

/// Input stroke from volume continuity x_ip = A x_max / A_ip (m), eq. 3-24.
#[inline]
pub fn input_stroke_from_volume(area_output: f64, x_max: f64, area_input_side: f64) -> f64 {
    area_output * x_max / area_input_side
}

/// Goal function of Table 4-5, d_p² x (mm³ when given mm), eq. 4-9.
#[inline]
pub fn goal_function(d_piston: f64, x: f64) -> f64 {
    d_piston * d_piston * x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{deg, mm};
    use approx::assert_relative_eq;

    #[test]
    fn eq_4_8_pressure_and_prototype_force_torque() {
        let aip = 2.0 * circle_area(mm(6.0));
        let dp = max_pressure(1181.0, aip);
        assert_relative_eq!(dp, 20.9e6, max_relative = 2e-3); // eq. 4-8, 3 digits
        let a = output_area(mm(6.0), mm(3.0));
        assert_relative_eq!(a * 1e6, 21.21, max_relative = 1e-3); // Table 4-5
        let f = output_force(dp, a);
        assert_relative_eq!(f, 443.20, max_relative = 1e-3); // Table 4-5: 443.20 N
        assert_relative_eq!(output_torque(f, mm(23.33), 1.0), 10.34, max_relative = 1e-3); // sec. 4.6
        let x = output_stroke_nominal(mm(23.33), deg(20.0));
        assert_relative_eq!(x * 1e3, 8.49, max_relative = 1e-3);
        assert_relative_eq!(goal_function(6.0, x * 1e3), 306.0, max_relative = 2e-3);
    }

    #[test]
    fn pressure_times_area_is_force() {
        // A physical identity: exact to rounding.
        for (f, d) in [(100.0, 4.0), (1181.0, 6.0), (5000.0, 10.0)] {
            let a = 2.0 * circle_area(mm(d));
            assert_relative_eq!(max_pressure(f, a) * a, f, max_relative = 1e-14);
        }
    }
}

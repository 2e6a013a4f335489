//! Speeds and flows (eqs. 3-25, 3-26, 4-10..4-12).

use std::f64::consts::PI;

/// Motor speed limit (rad/s): the motor's no-load speed or the ballscrew limit times the
/// gear ratio, whichever is lower (sec. 4.3, 4.7: 8890 rpm capped to 8000 rpm).
#[inline]
pub fn motor_speed_limit(no_load: f64, ballscrew_limit: f64, gear_ratio: f64) -> f64 {
    no_load.min(ballscrew_limit * gear_ratio)
}

/// Maximum nut speed ẋ_ip,max = θ̇_m,max/(N_b/N_e) L/(2π) (m/s), eq. 3-25 (`lead` in m/rev).
#[inline]
pub fn nut_speed(motor_speed: f64, gear_ratio: f64, lead: f64) -> f64 {
    motor_speed / gear_ratio * lead / (2.0 * PI)
}

/// Flow Q_max = 2 A_ip ẋ_ip,max (m³/s), eq. 3-26 (`area_input_side` = the `2 A_ip`).
#[inline]
pub fn flow(area_input_side: f64, nut_speed: f64) -> f64 {
    area_input_side * nut_speed
}

/// Output-piston speed ẋ_max = Q_max / A (m/s), eq. 4-12.
#[inline]
pub fn output_speed(flow: f64, area_output: f64) -> f64 {
    flow / area_output
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{circle_area, mm, rpm};
    use approx::assert_relative_eq;

    #[test]
    fn eqs_4_10_to_4_12() {
        let w = motor_speed_limit(rpm(8890.0), rpm(4000.0), 2.0);
        assert_relative_eq!(w, 837.76, max_relative = 1e-5); // eq. 4-10
        let v = nut_speed(w, 2.0, mm(1.0));
        assert_relative_eq!(v, 0.067, max_relative = 6e-3); // 0.0667 printed as 0.067
        let aip = 2.0 * circle_area(mm(6.0));
        assert_relative_eq!(aip, 5.655e-5, max_relative = 1e-4);
        // Eq. 4-11 prints 3.79e-6 = 5.655e-5 × 0.067 (rounded speed); the unrounded formula
        // gives 3.77e-6 (eq. 4-13 uses 3.77e-6): both shown.
        let q = flow(aip, v);
        assert_relative_eq!(q, 3.77e-6, max_relative = 1e-3);
        assert_relative_eq!(flow(aip, 0.067), 3.79e-6, max_relative = 1e-3);
        // Eq. 4-12 prints 0.179 m/s (from 3.79e-6); the formula gives 0.178.
        let a = circle_area(mm(6.0)) - circle_area(mm(3.0));
        assert_relative_eq!(output_speed(3.79e-6, a), 0.179, max_relative = 2e-3);
        assert_relative_eq!(output_speed(q, a), 0.1777, max_relative = 1e-3);
    }
}

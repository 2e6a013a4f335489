//! Quantities identified from the prototype's tests (chapter 6): friction from motor current
//! (eqs. 6-1..6-6), leakage coefficient from creep (Table 6-6), holding current (eq. 6-7).

use std::f64::consts::PI;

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
        assert_relative_eq!(158.0 - 142.0, 16.0); // eq. 6-5
        assert_relative_eq!(130.0 - 118.0, 12.0); // eq. 6-6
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

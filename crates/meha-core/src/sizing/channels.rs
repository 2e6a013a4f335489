//! Flow resistance of the connecting and bypass channels (eqs. 3-27..3-31) plus a quadratic
//! minor-loss term fitted to the CFD points of sections 5.2 / 5.3.

use std::f64::consts::PI;

/// Laminar (Hagen–Poiseuille) resistance R = 128 μ l / (π d⁴) (Pa·s/m³), eqs. 3-30, 3-31.
#[inline]
pub fn laminar_resistance(viscosity: f64, length: f64, diameter: f64) -> f64 {
    128.0 * viscosity * length / (PI * diameter.powi(4))
}

/// Quadratic minor-loss coefficient K = ζ ρ / (2 A²) (Pa·s²/m⁶) so that Δp = K Q|Q| — the
/// bends and corners that make the CFD curves of Figs. 5-35 and 5-38 non-linear.
#[inline]
pub fn quadratic_coefficient(loss_coefficient: f64, density: f64, diameter: f64) -> f64 {
    let a = PI / 4.0 * diameter * diameter;
    loss_coefficient * density / (2.0 * a * a)
}

/// Pressure drop Δp(Q) = R Q + K Q|Q| (Pa): the polynomial channel model of section 3.12.
#[inline]
pub fn pressure_drop(laminar: f64, quadratic: f64, q: f64) -> f64 {
    laminar * q + quadratic * q * q.abs()
}

/// Mean velocity in a channel v = Q / (π d²/4) (m/s), eqs. 3-27, 3-28.
#[inline]
pub fn velocity(q: f64, diameter: f64) -> f64 {
    q / (PI / 4.0 * diameter * diameter)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::mm;
    use approx::assert_relative_eq;

    const MU: f64 = 0.02784;

    #[test]
    fn table_4_6_bypass_drop_over_diameter() {
        // Table 4-6 uses Q = 3.79e-6 m³/s (eq. 4-11); printed to 2–3 digits → 2 % (the
        // 5 mm row prints one digit, 0.001 MPa: 5 %).
        for (d, mpa, tol) in [
            (1.0, 0.632, 0.01),
            (2.0, 0.0395, 0.01),
            (3.0, 0.0078, 0.01),
            (4.0, 0.0025, 0.02),
            (5.0, 0.001, 0.05),
        ] {
            let dp = laminar_resistance(MU, mm(147.0), mm(d)) * 3.79e-6;
            assert_relative_eq!(dp / 1e6, mpa, max_relative = tol);
        }
    }

    #[test]
    fn eqs_4_13_and_4_14() {
        // Eq. 4-13 writes Q = 3.77e-6 and prints 0.0395 MPa (3 digits).
        let r_by = laminar_resistance(MU, mm(147.0), mm(2.0));
        assert_relative_eq!(r_by * 3.77e-6, 0.0395e6, max_relative = 6e-3);
        // Eq. 4-14: 0.0126 MPa with l_c = 47 mm.
        let r_c = laminar_resistance(MU, mm(47.0), mm(2.0));
        assert_relative_eq!(r_c * 3.79e-6, 0.0126e6, max_relative = 3e-3);
    }

    #[test]
    fn cfd_points_are_reproduced_by_the_default_loss_coefficients() {
        // Finest meshes of Tables 5-6 / 5-7: 88.3 kPa (normal) and 400.6 kPa (bypass) at the
        // maximum flow 3.79e-6 m³/s; ζ = 119.5 and 570 are fitted to 3 digits → 0.5 %.
        let q = 3.79e-6;
        let normal = pressure_drop(
            laminar_resistance(MU, mm(47.0), mm(2.0)),
            quadratic_coefficient(119.5, 870.0, mm(2.0)),
            q,
        );
        assert_relative_eq!(normal, 88.3e3, max_relative = 5e-3);
        let bypass = pressure_drop(
            laminar_resistance(MU, mm(147.0), mm(2.0)),
            quadratic_coefficient(570.0, 870.0, mm(2.0)),
            q,
        );
        assert_relative_eq!(bypass, 400.6e3, max_relative = 5e-3);
        // Odd in Q: reversing the flow reverses the drop.
        assert_relative_eq!(pressure_drop(1.0, 2.0, -q), -pressure_drop(1.0, 2.0, q));
    }
}

//! Aerodynamic hinge moment of a control surface (eqs. 2-1..2-7).

use crate::params::Aero;
use std::f64::consts::PI;

/// Normal-force coefficient |C_N| of the surface at δ + α (–): eq. 2-1 when
/// M² > 1 + (8/(π AR))², eq. 2-2 otherwise.
pub fn normal_force_coefficient(mach: f64, aspect_ratio: f64, angle: f64) -> f64 {
    let (s, c) = angle.sin_cos();
    let sc = (s * c).abs();
    if mach * mach > 1.0 + (8.0 / (PI * aspect_ratio)).powi(2) {
        4.0 * sc / (mach * mach - 1.0).sqrt() + 2.0 * s * s // eq. 2-1
    } else {
        (PI * aspect_ratio / 2.0) * sc + 2.0 * s * s // eq. 2-2
    }
}

/// Dynamic pressure ½ ρ_a (M c)² (Pa), the factor of eq. 2-3.
pub fn dynamic_pressure(a: &Aero) -> f64 {
    0.5 * a.air_density_kg_per_m3 * (a.mach * a.speed_of_sound_m_per_s).powi(2)
}

/// Aerodynamic-centre position x_AC (m): eq. 2-4 (subsonic, 0.25 c_MAC) or eq. 2-5
/// (supersonic, as a fraction of c_MAC).
pub fn aerodynamic_centre(a: &Aero) -> f64 {
    if a.mach < 1.0 {
        0.25 * a.mean_chord_m // eq. 2-4
    } else {
        let b = a.aspect_ratio * (a.mach * a.mach - 1.0).sqrt();
        a.mean_chord_m * (b - 0.67) / (2.0 * b - 1.0) // eq. 2-5
    }
}

/// Hinge moment T at deflection δ (Nm), eqs. 2-3 and 2-6; signed like δ + α.
pub fn hinge_moment(a: &Aero, delta: f64) -> f64 {
    let angle = delta + a.angle_of_attack_deg.to_radians();
    let n = dynamic_pressure(a)
        * a.surface_area_m2
        * normal_force_coefficient(a.mach, a.aspect_ratio, angle); // eq. 2-3
    (n * (aerodynamic_centre(a) - a.hinge_line_m)).copysign(angle) // eq. 2-6
}

/// Linear hinge-moment slope K_aero = T_max / δ_max (Nm/rad), eq. 2-7.
pub fn hinge_moment_slope(a: &Aero, delta_max: f64) -> f64 {
    hinge_moment(a, delta_max) / delta_max
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn sec_2_2_dynamic_pressure() {
        // 180 lb/ft² = 8618.4 Pa (exact conversion, 5 digits).
        assert_relative_eq!(180.0 * 47.880_26, 8618.4, max_relative = 1e-5);
        // The thesis equates it with M 0.35 at sea level and M 0.5 at 18000 ft; eq. 2-3's
        // factor gives 8688 and 8851 Pa: within 3 % of 8618.4, as printed.
        let sea = Aero::prototype();
        assert_relative_eq!(dynamic_pressure(&sea), 8618.4, max_relative = 0.01);
        let alt = Aero {
            mach: 0.5,
            air_density_kg_per_m3: 0.698,
            speed_of_sound_m_per_s: 318.5,
            ..sea
        };
        assert_relative_eq!(dynamic_pressure(&alt), 8618.4, max_relative = 0.03);
    }

    #[test]
    fn hinge_moment_is_odd_and_grows_with_deflection() {
        let a = Aero::prototype();
        let mut last = 0.0;
        for i in 1..=20 {
            let d = f64::from(i).to_radians();
            let t = hinge_moment(&a, d);
            assert!(t > last, "monotone at {i}°");
            assert_relative_eq!(hinge_moment(&a, -d), -t, max_relative = 1e-12);
            last = t;
        }
        assert!(hinge_moment_slope(&a, 20f64.to_radians()) > 0.0);
    }
}

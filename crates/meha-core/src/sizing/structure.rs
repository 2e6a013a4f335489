//! Stresses and margins: lever arm (eq. 3-39), casing hoop stress (eq. 4-22), ballscrew and
//! bearing margins (eqs. 4-1, 4-6, 4-7).

/// Lever bending stress as eq. 3-39 writes it, σ_l = (F l_l) l_l / (b h³/12) (Pa). It uses
/// l_l where beam theory has h/2; it is the conservative one and gives eq. 5-3's 30.1 MPa,
/// nearer the FE result of 37 MPa (eq. 5-4) than beam theory. Used for feasibility.
#[inline]
pub fn lever_stress(force: f64, lever: f64, breadth: f64, height: f64) -> f64 {
    force * lever * lever / (breadth * height.powi(3) / 12.0)
}

/// Beam-theory bending stress at the root, σ = M (h/2)/I = 6 F l / (b h²) (Pa), reported
/// beside eq. 3-39.
#[inline]
pub fn lever_stress_beam(force: f64, lever: f64, breadth: f64, height: f64) -> f64 {
    6.0 * force * lever / (breadth * height * height)
}

/// Thin-wall hoop stress σ_h = ΔP d / (2 t) (Pa): what eq. 4-22's 62.7 MPa is (its printed
/// formula omits the 2).
#[inline]
pub fn hoop_stress(pressure: f64, bore: f64, wall: f64) -> f64 {
    pressure * bore / (2.0 * wall)
}

/// Margin of safety MOS = rating / load − 1 (–), eqs. 4-1, 4-7, 5-1.
#[inline]
pub fn margin(rating: f64, load: f64) -> f64 {
    rating / load - 1.0
}

/// Mean-to-peak factor for the bearing load (–, 0.65, sec. 4.5).
pub const BEARING_MEAN_FACTOR: f64 = 0.65;
/// Axial-to-equivalent-radial factor for the bearing load (–, 0.5, eq. 4-6).
pub const BEARING_AXIAL_FACTOR: f64 = 0.5;

/// Equivalent bearing load 0.5 × (0.65 × F_b) (N), eq. 4-6.
#[inline]
pub fn bearing_load(ballscrew_force: f64) -> f64 {
    BEARING_AXIAL_FACTOR * (BEARING_MEAN_FACTOR * ballscrew_force)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::mm;
    use approx::assert_relative_eq;

    #[test]
    fn eq_5_3_lever_stress() {
        // Eq. 5-3 prints 30.1 MPa for F = 443.2 N, l = 23.35 mm, b = 18, h = 17.5 mm.
        let s = lever_stress(443.2, mm(23.35), mm(18.0), mm(17.5));
        assert_relative_eq!(s, 30.1e6, max_relative = 2e-3);
        // Beam theory gives 11.3 MPa; both documented.
        let b = lever_stress_beam(443.2, mm(23.35), mm(18.0), mm(17.5));
        assert_relative_eq!(b, 11.26e6, max_relative = 2e-3);
    }

    #[test]
    fn eq_4_22_hoop_stress() {
        assert_relative_eq!(
            hoop_stress(20.9e6, mm(6.0), mm(1.0)),
            62.7e6,
            max_relative = 1e-3
        );
    }

    #[test]
    fn eqs_4_1_4_6_4_7_and_5_1_5_2_margins() {
        // Eq. 4-1 prints 0.16 where 1200/1181 − 1 = 0.016 (SEED-NOTES): assert the formula.
        assert_relative_eq!(margin(1200.0, 1181.0), 0.0161, max_relative = 1e-2);
        assert_relative_eq!(bearing_load(1181.0), 384.0, max_relative = 1e-3); // eq. 4-6
        // Eq. 4-7 prints 0.14; 440/384 − 1 = 0.146.
        assert_relative_eq!(margin(440.0, 384.0), 0.146, max_relative = 3e-3);
        assert_relative_eq!(margin(1000.0, 612.0), 0.63, max_relative = 1e-2); // eq. 5-1
        assert_relative_eq!(margin(1000.0, 223.0), 3.5, max_relative = 1e-2); // eq. 5-2
        assert_relative_eq!(margin(1000.0, 37.0), 26.0, max_relative = 1e-2); // eq. 5-4
    }
}

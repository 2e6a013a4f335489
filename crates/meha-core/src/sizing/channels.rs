//! Flow resistance of the connecting and bypass channels (eqs. 3-27..3-31) plus the minor
//! losses of their bends and corners, fitted to the CFD points of sections 5.2 / 5.3.
//!
//! The CFD gives one converged point per path (Tables 5-6, 5-7: the mesh studies at
//! Q = 3.79e-6 m³/s; the curves of Figs. 5-35, 5-38 are not printed). At that point the
//! channels' Reynolds number is ≈ 75: laminar. Minor losses of laminar flow are linear in the
//! flow (K ∝ 1/Re), so a fitted ζ ρ v²/2 extrapolates wrongly as Q². The `laminar` model uses
//! Hooper's 2-K method, K = K₁/Re + K_∞ per fitting (W. B. Hooper, "The two-K method predicts
//! head losses in pipe fittings", Chem. Eng. 88(17), 1981, pp. 96–100), with the constants of
//! a standard 90° elbow (K₁ = 800, K_∞ = 0.40) and the number of equivalent elbows fitted so
//! that K equals the CFD's ζ at the CFD point: the quadratic part is then Re/2000 of the minor
//! loss, 3.6 % at the CFD point, half at Re ≈ 2000 where the flow turns turbulent.

use crate::params::ChannelLossModel;
use std::f64::consts::PI;

/// Hooper's K₁ of a standard 90° elbow (threaded, r/D = 1) (–).
pub const HOOPER_K1: f64 = 800.0;
/// Hooper's K_∞ of the same elbow (–).
pub const HOOPER_K_INF: f64 = 0.40;
/// Flow of the CFD mesh studies, Tables 5-6/5-7 (m³/s; sec. 5.2: "3.79 × 10⁻⁶").
pub const CFD_FLOW_M3_PER_S: f64 = 3.79e-6;
/// Channel diameter of the CFD geometry (m; the prototype's 2 mm, sec. 4.8).
pub const CFD_DIAMETER_M: f64 = 2e-3;
/// Density and viscosity of the CFD's oil, Hyspin 32 at 25 °C (kg/m³, Pa·s; sec. 4.8).
pub const CFD_DENSITY_KG_PER_M3: f64 = 870.0;
/// See [`CFD_DENSITY_KG_PER_M3`].
pub const CFD_VISCOSITY_PA_S: f64 = 0.02784;

/// Reynolds number ρ v d / μ of flow `q` (m³/s) in a channel of diameter `diameter` (m) (–).
#[inline]
pub fn reynolds(q: f64, diameter: f64, density: f64, viscosity: f64) -> f64 {
    density * velocity(q, diameter).abs() * diameter / viscosity
}

/// Minor-loss coefficients of a path with loss coefficient `zeta` at the CFD point (–) in a
/// channel of diameter `diameter` (m) with the design's oil (`density`, `viscosity`):
/// (linear Pa·s/m³, quadratic Pa·s²/m⁶), Δp = linear Q + quadratic Q|Q|.
///
/// * `Quadratic`: (0, ζ ρ/(2A²)), ζ at every flow.
/// * `Laminar`: n_e equivalent elbows, n_e = ζ / (K₁/Re_cfd + K_∞) with Re_cfd the CFD point's
///   Reynolds number; K₁/Re ρ v²/2 = K₁ μ v/(2d) gives the linear n_e K₁ μ/(2 d A), K_∞ the
///   quadratic n_e K_∞ ρ/(2A²). Matches `Quadratic` exactly at the CFD point (same oil,
///   diameter and flow) and scales with the design's diameter and viscosity.
pub fn minor_losses(
    zeta: f64,
    model: ChannelLossModel,
    density: f64,
    viscosity: f64,
    diameter: f64,
) -> (f64, f64) {
    match model {
        ChannelLossModel::Quadratic => (0.0, quadratic_coefficient(zeta, density, diameter)),
        ChannelLossModel::Laminar => {
            let re = reynolds(
                CFD_FLOW_M3_PER_S,
                CFD_DIAMETER_M,
                CFD_DENSITY_KG_PER_M3,
                CFD_VISCOSITY_PA_S,
            );
            let elbows = zeta / (HOOPER_K1 / re + HOOPER_K_INF);
            let a = PI / 4.0 * diameter * diameter;
            (
                elbows * HOOPER_K1 * viscosity / (2.0 * diameter * a),
                quadratic_coefficient(elbows * HOOPER_K_INF, density, diameter),
            )
        }
    }
}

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

    /// The path's drop at flow `q` with loss coefficient `zeta` and both loss models.
    fn path_drop(zeta: f64, length_mm: f64, model: ChannelLossModel, q: f64) -> f64 {
        let (lin, quad) = minor_losses(zeta, model, 870.0, MU, mm(2.0));
        pressure_drop(
            laminar_resistance(MU, mm(length_mm), mm(2.0)) + lin,
            quad,
            q,
        )
    }

    #[test]
    fn cfd_points_are_reproduced_by_the_default_loss_coefficients() {
        // Calibration pins: the finest meshes of Tables 5-6 / 5-7, 88 325 Pa (normal, 76×98×74)
        // and 403 700 Pa (bypass, 56×78×54) at 3.79e-6 m³/s. The defaults ζ = 119.6 / 575.3 are
        // those fits rounded to 4 digits: asserted at that rounding, 5e-4.
        let d = crate::params::Design::prototype();
        let q = CFD_FLOW_M3_PER_S;
        for model in [ChannelLossModel::Quadratic, ChannelLossModel::Laminar] {
            let normal = path_drop(d.channel_loss_coefficient, d.channel_length_mm, model, q);
            assert_relative_eq!(normal, 88_325.0, max_relative = 5e-4);
            let bypass = path_drop(d.bypass_loss_coefficient, d.bypass_length_mm, model, q);
            assert_relative_eq!(bypass, 403_700.0, max_relative = 5e-4);
            // Odd in Q: reversing the flow reverses the drop.
            assert_relative_eq!(
                path_drop(119.6, 47.0, model, -q),
                -path_drop(119.6, 47.0, model, q),
                max_relative = 1e-15
            );
        }
        // Table 5-7's chosen mesh (36×58×34) gives 400 550 Pa: 0.8 % below the finest.
        assert!((400_550.0_f64 / 403_700.0 - 1.0).abs() < 0.008);
    }

    #[test]
    fn laminar_losses_are_linear_at_low_reynolds_and_quadratic_only_as_re_grows() {
        // The CFD point is laminar: Re = 75.4 (2 mm, 1.206 m/s, Hyspin 32).
        let re = reynolds(CFD_FLOW_M3_PER_S, CFD_DIAMETER_M, 870.0, MU);
        assert_relative_eq!(re, 75.4, max_relative = 1e-3);
        let q = CFD_FLOW_M3_PER_S;
        let lam = |q| path_drop(119.6, 47.0, ChannelLossModel::Laminar, q);
        let quad = |q| path_drop(119.6, 47.0, ChannelLossModel::Quadratic, q);
        // Linear in Q below the CFD point: halving the flow halves the drop to within the
        // K_∞ share of the minor loss (Re/(2000 + Re) = 3.6 % at the CFD point; Δp(Q/2)·2 is
        // below Δp(Q) by half of it of the minor part, 1.6 % of the total: asserted 2 %).
        assert_relative_eq!(2.0 * lam(0.5 * q), lam(q), max_relative = 0.02);
        // The quadratic form is far from linear at the same Re (2·Δp(Q/2) is 0.57 Δp(Q)).
        assert!(2.0 * quad(0.5 * q) < 0.6 * quad(q));
        // Above the CFD point the laminar form grows slower than Q², and the quadratic share
        // of its minor loss is Re/(2000 + Re) (Hooper's K_∞/K₁ of an elbow).
        assert!(lam(4.0 * q) < quad(4.0 * q) && lam(4.0 * q) > 4.0 * lam(q));
        let (lin, k) = minor_losses(119.6, ChannelLossModel::Laminar, 870.0, MU, mm(2.0));
        let share = k * q * q / (lin * q + k * q * q);
        assert_relative_eq!(share, re / (2000.0 + re), max_relative = 1e-9);
        // Scales with the design: a 3 mm channel drops less, a more viscous oil more.
        let (l3, k3) = minor_losses(119.6, ChannelLossModel::Laminar, 870.0, MU, mm(3.0));
        assert!(l3 < lin && k3 < k);
        let (lv, _) = minor_losses(119.6, ChannelLossModel::Laminar, 870.0, 2.0 * MU, mm(2.0));
        assert_relative_eq!(lv, 2.0 * lin, max_relative = 1e-12);
    }
}

//! Output piston, lever and load (eqs. 3-57, 3-58, Appendix A): exact lever kinematics
//! precomputed as a polynomial of the deflection, so the hot loop needs no sqrt/sin/cos.

use crate::sizing::transmission::lever_kinematics;

/// Degree of the fitted polynomial x(δ).
const DEGREE: usize = 10;
const N: usize = DEGREE + 1;

/// Output-piston displacement x(δ) = ℓ(δ) − x_o as a polynomial in u = δ/range, fitted by
/// interpolation at Chebyshev nodes of `sizing::transmission::lever_kinematics` (eq. A-10).
/// The moment arm is its derivative dx/dδ = l_l sin θ(δ) (exact consistency of work and flow).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lever {
    /// Monomial coefficients in u (m).
    coef: [f64; N],
    /// Half-width of the fitted range (rad).
    pub range: f64,
    inv_range: f64,
}

impl Lever {
    /// Fit on [−range, range]; the range is shrunk until the geometry is real and sin θ > 0
    /// at both ends. `None` if even a tiny range has no real geometry.
    pub fn new(lever: f64, x_o: f64, range: f64) -> Option<Self> {
        let mut r = range;
        let ok = |d: f64| lever_kinematics(lever, x_o, d).is_some_and(|(_, a)| a > 0.05 * lever);
        while !(ok(r) && ok(-r)) {
            r *= 0.9;
            if r < 1e-3 {
                return None;
            }
        }
        let mut m = nalgebra::SMatrix::<f64, N, N>::zeros();
        let mut y = nalgebra::SVector::<f64, N>::zeros();
        for k in 0..N {
            let u = ((2 * k + 1) as f64 * std::f64::consts::PI / (2 * N) as f64).cos();
            let mut p = 1.0;
            for j in 0..N {
                m[(k, j)] = p;
                p *= u;
            }
            y[k] = lever_kinematics(lever, x_o, u * r)?.0;
        }
        let c = m.lu().solve(&y)?;
        let mut coef = [0.0; N];
        coef.copy_from_slice(c.as_slice());
        Some(Self {
            coef,
            range: r,
            inv_range: 1.0 / r,
        })
    }

    /// (x, dx/dδ, d²x/dδ²) at deflection δ (m, m, m): Horner for value and derivatives.
    #[inline]
    pub fn eval(&self, delta: f64) -> (f64, f64, f64) {
        let u = delta * self.inv_range;
        let (mut p, mut d1, mut d2) = (self.coef[DEGREE], 0.0, 0.0);
        for j in (0..DEGREE).rev() {
            d2 = d2 * u + 2.0 * d1;
            d1 = d1 * u + p;
            p = p * u + self.coef[j];
        }
        (p, d1 * self.inv_range, d2 * self.inv_range * self.inv_range)
    }
}

/// The lever DOF's load: the control surface (inertia, linear hinge moment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceLoad {
    /// Load inertia about the hinge I (kg·m²).
    pub inertia: f64,
    /// Hinge-moment slope K (Nm/rad): aerodynamic moment −K δ (F_L l_l of eq. 3-58).
    pub hinge_slope: f64,
    /// Output-piston (and rod) mass M (kg), eq. 3-58.
    pub piston_mass: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{deg, mm};
    use approx::assert_relative_eq;

    #[test]
    fn polynomial_matches_exact_kinematics() {
        // Degree 10 on ±40° (the tracking range is ±36°): x(δ) is resolved to < 1 nm (1e-7 of the stroke); the
        // arm, a derivative of the interpolant, to 3e-6 relative at worst (longest lever, range end; asserted 1e-5: 500×
        // below the 0.5 % metric tolerance). Checked at prototype and extreme levers.
        for (l, x0) in [(23.33, 89.0), (18.0, 89.0), (35.0, 89.0), (35.0, 60.0)] {
            let lev = Lever::new(mm(l), mm(x0), deg(40.0)).unwrap();
            for k in -40..=40 {
                let d = deg(f64::from(k) * lev.range.to_degrees() / 40.0);
                let (x, a) = lever_kinematics(mm(l), mm(x0), d).unwrap();
                let (px, pa, _) = lev.eval(d);
                assert!((px - x).abs() < 1e-9, "{l} {k} {px} {x}");
                assert_relative_eq!(pa, a, max_relative = 1e-5);
            }
        }
    }
}

//! Output piston, lever and load (eqs. 3-57, 3-58, Appendix A): exact lever kinematics
//! precomputed as a polynomial of the deflection, so the hot loop needs no sqrt/sin/cos.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use crate::lanes::Real;
use crate::sizing::transmission::lever_kinematics;

/// Degree of the fitted polynomial x(δ).
const DEGREE: usize = 10;
const N: usize = DEGREE + 1;

/// Output-piston displacement x(δ) = ℓ(δ) − x_o as a polynomial in u = δ/range, fitted by
/// interpolation at Chebyshev nodes of `sizing::transmission::lever_kinematics` (eq. A-10).
/// The moment arm is its derivative dx/dδ = l_l sin θ(δ) (exact consistency of work and flow).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lever<R = f64> {
    /// Monomial coefficients in u (m).
    coef: [R; N],
    /// Coefficients of dx/dδ in u (m/rad): (j + 1) c_{j+1} / range.
    d1: [R; N - 1],
    /// Coefficients of d²x/dδ² in u (m/rad²): (j + 1)(j + 2) c_{j+2} / range².
    d2: [R; N - 2],
    /// Half-width of the fitted range (rad).
    pub range: R,
    inv_range: R,
}

/// Estrin's scheme for a polynomial of degree ≤ 10 given u, u², u⁴, u⁸: the same value as
/// Horner's to rounding, with a dependency chain of 4 multiply–adds instead of 10 (the lever
/// is on the step's critical path), each one fused (issue 16, round eleven).
#[inline(always)]
fn estrin<R: Real, const M: usize>(c: &[R; M], u: R, u2: R, u4: R, u8: R) -> R {
    // Missing coefficients (j ≥ M) are left out rather than multiplied as zeros: a + 0·x is
    // a for every finite x (but the sign of an exact −0), and M is a constant, so the terms
    // vanish at compile time (−4 multiply–adds per step for the derivatives' polynomials).
    // Inner functions rather than closures, so that they can be `inline(always)`: inside a
    // wide lane type a closure may be left out of line, compiled without the kernel's
    // instruction set.
    #[inline(always)]
    fn at<R: Real, const M: usize>(c: &[R; M], j: usize) -> Option<R> {
        (j < M).then(|| c[j])
    }
    #[inline(always)]
    fn lin<R: Real>(a: Option<R>, b: Option<R>, x: R) -> Option<R> {
        match (a, b) {
            (Some(a), Some(b)) => Some(b.mul_add(x, a)),
            (Some(a), None) => Some(a),
            (None, Some(b)) => Some(x.lit(0.0) + b * x),
            (None, None) => None,
        }
    }
    let a01 = lin(at(c, 0), at(c, 1), u);
    let a23 = lin(at(c, 2), at(c, 3), u);
    let a45 = lin(at(c, 4), at(c, 5), u);
    let a67 = lin(at(c, 6), at(c, 7), u);
    let a89 = lin(at(c, 8), at(c, 9), u);
    let b03 = lin(a01, a23, u2);
    let b47 = lin(a45, a67, u2);
    let b8 = lin(a89, at(c, 10), u2);
    lin(lin(b03, b47, u4), b8, u8).unwrap_or(u.lit(0.0))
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
        let inv_range = 1.0 / r;
        let d1 = std::array::from_fn(|j| (j + 1) as f64 * coef[j + 1] * inv_range);
        let d2 = std::array::from_fn(|j| {
            ((j + 1) * (j + 2)) as f64 * coef[j + 2] * inv_range * inv_range
        });
        Some(Self {
            coef,
            d1,
            d2,
            range: r,
            inv_range: 1.0 / r,
        })
    }
}

impl<R: Real> Lever<R> {
    /// (x, dx/dδ, d²x/dδ²) at deflection δ (m, m, m): the polynomial and its two derivative
    /// polynomials (coefficients precomputed), each by Estrin's scheme.
    #[inline(always)]
    pub fn eval(&self, delta: R) -> (R, R, R) {
        let u = delta * self.inv_range;
        let u2 = u * u;
        let u4 = u2 * u2;
        let u8 = u4 * u4;
        (
            estrin(&self.coef, u, u2, u4, u8),
            estrin(&self.d1, u, u2, u4, u8),
            estrin(&self.d2, u, u2, u4, u8),
        )
    }

    /// x(δ) alone (m), as [`Lever::eval`]'s first component.
    #[inline(always)]
    pub fn position(&self, delta: R) -> R {
        let u = delta * self.inv_range;
        let u2 = u * u;
        let u4 = u2 * u2;
        estrin(&self.coef, u, u2, u4, u4 * u4)
    }
}

impl<L: Real> Lever<L> {
    /// The levers of `K::N` designs as lanes of kind `k`.
    pub fn lanes<K: crate::lanes::Pack<L = L>>(k: K, l: &[&Lever]) -> Self {
        Self {
            coef: std::array::from_fn(|j| k.gather(l, |x| x.coef[j])),
            d1: std::array::from_fn(|j| k.gather(l, |x| x.d1[j])),
            d2: std::array::from_fn(|j| k.gather(l, |x| x.d2[j])),
            range: k.gather(l, |x| x.range),
            inv_range: k.gather(l, |x| x.inv_range),
        }
    }
}

/// The lever DOF's load: the control surface (inertia, linear hinge moment).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceLoad<R = f64> {
    /// Load inertia about the hinge I (kg·m²).
    pub inertia: R,
    /// Hinge-moment slope K (Nm/rad): aerodynamic moment −K δ (F_L l_l of eq. 3-58).
    pub hinge_slope: R,
    /// Output-piston (and rod) mass M (kg), eq. 3-58.
    pub piston_mass: R,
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

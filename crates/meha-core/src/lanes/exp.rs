//! The exponential of the lanes (issue 16, round twelve): e^x written once with [`Real`]'s
//! operations, so that the scalar path and every lane type give the same bits.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use super::Real;

/// `x.exp()` behind a call LLVM cannot speculate (`f64::exp` is an intrinsic it may hoist out
/// of a branch): [`Real::exp_where`]'s fallback outside [`EXP_DOMAIN`], the same function in
/// every lane type and in the scalar path.
#[inline(never)]
pub(super) fn exp_out_of_line(x: f64) -> f64 {
    x.exp()
}

/// The inputs on which [`exp`] is e^x within one ulp: every result in [e⁻⁷⁰⁸, e⁷⁰⁹] is a
/// normal number, and so is `exp`'s polynomial scaled by 2ⁿ, n = round(x / ln 2) ∈
/// [−1021, 1023] (−708 / ln 2 = −1021.4, 709 / ln 2 = 1022.9).
pub const EXP_DOMAIN: (f64, f64) = (-708.0, 709.0);

/// e^x per lane for x in [`EXP_DOMAIN`] (outside it the result is meaningless; NaN gives a
/// NaN or garbage: [`Real::exp_where`] sends those lanes to the standard library), within
/// 0.6 ulp of the exact value (0.559 measured) and within one ulp of `f64::exp` (tested,
/// `tests/lanes.rs`). Written once with the lanes' operations — adds, multiplies, fused
/// multiply–adds (one rounding in every lane type) and [`Real::mul_pow2_shifted`] — so the
/// scalar path and every lane type give the same bits (issue 16, round twelve, docs/MODEL.md
/// "Integrator and step size": the Stribeck exponential had been the standard library's
/// `exp` called per lane, out of line, every vector register clobbered around it).
///
/// The method: x = n ln 2 + r, n the integer nearest x / ln 2 (|r| ≤ ln 2 / 2 + 2⁻⁴⁰), by
/// Cody and Waite's two-constant split of ln 2 (fdlibm's `e_exp.c` constants: `LN2_HI` has 32
/// significant bits, so n · `LN2_HI` and x − n · `LN2_HI` are exact for |n| < 2¹¹); e^r by its
/// Taylor series to r¹⁴ (the truncation ≤ 1e-19 relative at |r| = 0.347: 0.001 ulp) as
/// 1 + r + r²/2 + r³ q(r), q's twelve terms in Estrin's scheme (four fused multiply–adds deep
/// instead of Horner's eleven: the exponential is on the step's loop-carried chain); 1 + r_hi
/// with its exact rounding error (Fast2Sum), r² with its exact error (a fused multiply–add),
/// the reduction's low part and the error of r = r_hi + r_lo summed as small terms, so that
/// only the last two additions round at the result's scale. The error, in ulps of a result in
/// [½, 1) where they are largest: the last rounding 0.5, the one before it (r²/2 + …, < 0.06
/// in magnitude) 0.03, r³ q and the small terms ≈ 0.02: ≈ 0.56 (0.559 measured on 729 113
/// points, `tests/lanes.rs`; with q from r² on, each of its roundings at q's 0.44 cost up to
/// 0.03 more: 0.64 measured). Then
/// e^x = e^r · 2ⁿ, 2ⁿ added to the exponent bits ([`Real::mul_pow2_shifted`]).
#[inline(always)]
pub fn exp<R: Real>(x: R) -> R {
    // 1.5·2⁵²: x·log₂e + SHIFT rounds to SHIFT + n, n in the low bits.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    // ln 2 = LN2_HI + LN2_LO + 2⁻⁸⁵·…: LN2_HI's low 21 significand bits are zero.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000); // 0.693147180369123816490
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76); // 1.90821492927058770002e-10
    // 1/k!, k = 3..14 (the nearest doubles).
    const C: [f64; 12] = [
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
        1.0 / 87_178_291_200.0,
    ];
    let k = x.mul_add(x.lit(std::f64::consts::LOG2_E), x.lit(SHIFT));
    let n = k - x.lit(SHIFT); // exact: n
    let r_hi = n.neg_mul_add(x.lit(LN2_HI), x); // exact
    let r_lo = n.neg_mul_add(x.lit(LN2_LO), x.lit(0.0)); // −n·LN2_LO, below 2⁻²²
    let r = r_hi + r_lo;
    let dr = (r_hi - r) + r_lo; // exact: r_hi + r_lo = r + dr
    // q(r) = Σ r^(k−3)/k!, k = 3..14, by Estrin's scheme.
    let c = |i: usize| x.lit(C[i]);
    let r2 = r * r;
    let r2_err = r.mul_add(r, -r2); // exact: r² = r2 + r2_err
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = r.mul_add(c(1), c(0));
    let a1 = r.mul_add(c(3), c(2));
    let a2 = r.mul_add(c(5), c(4));
    let a3 = r.mul_add(c(7), c(6));
    let a4 = r.mul_add(c(9), c(8));
    let a5 = r.mul_add(c(11), c(10));
    let b0 = r2.mul_add(a1, a0);
    let b1 = r2.mul_add(a3, a2);
    let b2 = r2.mul_add(a5, a4);
    let q = r8.mul_add(b2, r4.mul_add(b1, b0));
    // e^(r + dr) = 1 + r_hi + r_lo + r²/2 + r³ q: 1 + r_hi with its rounding error (exact,
    // |r_hi| < 1), r²/2 as r2/2 (exact) with r2_err/2 and dr's r·dr in the small terms.
    let half = x.lit(0.5);
    let one = x.lit(1.0);
    let s = one + r_hi;
    let s_err = (one - s) + r_hi;
    let small = half.mul_add(r2_err, s_err + r.mul_add(dr, r_lo));
    let p = s + half.mul_add(r2, (r2 * r).mul_add(q, small));
    p.mul_pow2_shifted(k)
}

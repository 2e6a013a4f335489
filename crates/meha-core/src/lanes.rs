//! One plant code for one design or for several in lockstep lanes (issue 6).
//!
//! The plant step (`plant::step`) is written once, generic over [`Real`]: `f64` is one
//! design; a lane vector is several designs advanced together. Lane kinds ([`Pack`]):
//! [`Portable`] ([`F64x4`] = `wide::f64x4`, four lanes in whatever `wide` compiles to, two SSE2
//! registers on a default x86-64 build) and, on x86-64 CPUs that have them (checked at run
//! time), `Avx2` (four lanes in an AVX register) and `Avx512` (eight lanes in an AVX-512
//! register). Every branch of the model (Karnopp stick/slip, current limit, anti-windup,
//! check valves, the damped partner) is a lane mask and a [`Real::select`], so the lanes never
//! diverge in control flow. Every operation is an IEEE-754 lane-wise add, subtract, multiply,
//! divide, fused multiply–add ([`Real::mul_add`], correctly rounded in every lane type),
//! compare, sign or select, and the one transcendental (the Stribeck `exp`) is [`exp`], written
//! once with those operations for every lane type and the scalar path (issue 16, round
//! twelve): a lane computes **bitwise** what the scalar path computes (tested on 1,000 random
//! designs, `tests/lanes.rs`).
//!
//! The files (issue 16, round thirteen: one concept each; every item is used as
//! `lanes::Name`, whichever file holds it):
//! * this one: [`Real`], the arithmetic the plant is written over, its scalar `f64`
//!   implementation (the reference every lane type must equal bitwise), and the tests that
//!   hold the lane types to it;
//! * `lanes/exp.rs`: [`exp`], the exponential written once over [`Real`];
//! * `lanes/pack.rs`: [`Pack`], a kind of lane vector (how many lanes, packing and unpacking,
//!   the CPU-support token), and [`MAX_LANES`];
//! * `lanes/portable.rs`: the portable kernel, [`F64x4`] (`wide::f64x4`) as [`Real`] and its
//!   kind [`Portable`];
//! * `lanes/avx2.rs` (x86-64): `Avx4` and `AvxMask`, four lanes in an AVX register, and their
//!   kind `Avx2` (`pulp::x86::V3`);
//! * `lanes/avx512.rs` (x86-64): `Avx8` and `Avx8Mask`, eight lanes in an AVX-512 register,
//!   and their kind `Avx512` (`pulp::x86::V4`).
//!
//! The files below this one use only [`Real`] and [`Pack`] (the kernels both, `pack` and `exp`
//! [`Real`] alone): no kernel uses another, and this one uses only `exp` (in
//! [`Real::exp_where`]), so the only mutual use is a child's of its parent, as before the split.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

mod exp;
use exp::exp_out_of_line;
pub use exp::{EXP_DOMAIN, exp};

mod pack;
pub use pack::{MAX_LANES, Pack};

mod portable;
pub use portable::{F64x4, Portable, lane_set};

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
pub use avx2::{Avx2, Avx4, AvxMask};

#[cfg(target_arch = "x86_64")]
mod avx512;
#[cfg(target_arch = "x86_64")]
pub use avx512::{Avx8, Avx8Mask, Avx512};

/// A floating-point number or a vector of lanes, for the plant's generic step.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// Lane-wise booleans: `bool` for `f64`, an all-ones/all-zeros mask for lanes.
    type Mask: Copy
        + Debug
        + PartialEq
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Number of lanes (–).
    const LANES: usize;
    /// Every lane `x` (a value of the same kind as `self`, whose lanes are ignored).
    #[must_use]
    fn lit(self, x: f64) -> Self;
    /// Every lane `b` (a mask of the same kind as `self`'s).
    fn lit_mask(self, b: bool) -> Self::Mask;
    /// |x| per lane.
    #[must_use]
    fn abs(self) -> Self;
    /// |x| with the sign of `sign`, per lane (as `f64::copysign`).
    #[must_use]
    fn copysign(self, sign: Self) -> Self;
    /// `self < o` per lane (false with a NaN).
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o` per lane.
    fn le(self, o: Self) -> Self::Mask;
    /// `self > o` per lane.
    fn gt(self, o: Self) -> Self::Mask;
    /// `self >= o` per lane.
    fn ge(self, o: Self) -> Self::Mask;
    /// `a` where `m`, else `b`, per lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether any lane of `m` is set.
    fn any(m: Self::Mask) -> bool;
    /// `f(x)` per lane where `m`, else 0, `f` called on the set lanes only (on none when no
    /// lane is set): a scalar function the lanes have no vector form of.
    fn map_where(m: Self::Mask, x: Self, f: impl Fn(f64) -> f64) -> Self;
    /// `exp(x)` where `m`, else +0, per lane: [`exp`] (within one ulp of the standard
    /// library's `f64::exp`, the same bits in every lane type and in the scalar path), written
    /// with the lanes' own operations; where a set lane's `x` is outside [`EXP_DOMAIN`] (or
    /// NaN) that lane takes the standard library's `exp` (no caller does: the Stribeck band
    /// passes [−40, −0]). Nothing is computed when no lane is set.
    #[inline(always)]
    fn exp_where(m: Self::Mask, x: Self) -> Self {
        let zero = x.lit(0.0);
        if !Self::any(m) {
            return zero;
        }
        let inside = x.ge(x.lit(EXP_DOMAIN.0)) & x.le(x.lit(EXP_DOMAIN.1));
        let y = Self::select(m & inside, exp(x), zero);
        let outside = m & !inside;
        if Self::any(outside) {
            return Self::select(outside, Self::map_where(outside, x, exp_out_of_line), y);
        }
        y
    }
    /// `ln(1 + x)` (the standard library's `ln_1p`, per lane) where `m`, else 0.
    #[inline]
    fn ln_1p_where(m: Self::Mask, x: Self) -> Self {
        Self::map_where(m, x, f64::ln_1p)
    }
    /// 1 where `m`, else 0 (–).
    fn ones(m: Self::Mask) -> Self;
    /// `self × b + c` per lane with one rounding (IEEE-754 fusedMultiplyAdd, as
    /// `f64::mul_add`): every lane type gives the correctly rounded value, so the lanes stay
    /// bitwise equal to the scalar path (issue 16, round eleven, docs/MODEL.md "Integrator and
    /// step size").
    #[must_use]
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `self` · 2ⁿ for `k` = 1.5·2⁵² + n (an integer n, |n| < 2⁵¹, as
    /// `x.mul_add(y, 1.5·2⁵²)` leaves the nearest integer to x·y): per lane, the bits of `self`
    /// plus those of `k` shifted left by 52 as 64-bit integers (wrapping), i.e. n added to
    /// `self`'s exponent field (the shift drops all of `k` but n's low 12 bits). Exact while
    /// `self` and the result are normal numbers; [`exp`]'s 2ⁿ (issue 16, round twelve).
    #[must_use]
    fn mul_pow2_shifted(self, k: Self) -> Self;
    /// `c − self × b` per lane with one rounding: `(−self).mul_add(b, c)` bitwise (the
    /// negation is exact), one instruction (`vfnmadd`) in the AVX lanes.
    #[inline(always)]
    #[must_use]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        (-self).mul_add(b, c)
    }

    /// The larger of two values per lane: `o` where `self < o`, else `self` (equal to
    /// `f64::max` for non-NaN values).
    #[inline(always)]
    #[must_use]
    fn max(self, o: Self) -> Self {
        Self::select(self.lt(o), o, self)
    }

    /// The smaller of two values per lane (equal to `f64::min` for non-NaN values).
    #[inline(always)]
    #[must_use]
    fn min(self, o: Self) -> Self {
        Self::select(o.lt(self), o, self)
    }

    /// `self` clamped to [`lo`, `hi`] per lane (equal to `f64::clamp`, NaN stays NaN).
    #[inline(always)]
    #[must_use]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline]
    fn lit(self, x: f64) -> Self {
        x
    }
    #[inline]
    fn lit_mask(self, b: bool) -> bool {
        b
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline]
    fn any(m: bool) -> bool {
        m
    }
    #[inline]
    fn map_where(m: bool, x: Self, f: impl Fn(f64) -> f64) -> Self {
        if m { f(x) } else { 0.0 }
    }
    // The scalar path keeps `ln_1p` behind a call ([`ln_1p_out_of_line`]).
    #[inline]
    fn ln_1p_where(m: bool, x: Self) -> Self {
        Self::map_where(m, x, ln_1p_out_of_line)
    }
    #[inline]
    fn ones(m: bool) -> Self {
        if m { 1.0 } else { 0.0 }
    }
    // One `vfmadd` where the caller is compiled with FMA (the run loop,
    // `scenario::run::Sim::advance_to_end`, with `pulp::x86::V3`), else the C library's
    // correctly rounded `fma`: the same bits either way.
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        f64::mul_add(self, b, c)
    }
    #[inline(always)]
    fn mul_pow2_shifted(self, k: Self) -> Self {
        f64::from_bits(self.to_bits().wrapping_add(k.to_bits() << 52))
    }
}

/// `x.ln_1p()` behind a call, for the same reason as [`exp_out_of_line`] (the peak
/// detector's corner needs it only where a voltage clamp engages).
#[inline(never)]
fn ln_1p_out_of_line(x: f64) -> f64 {
    x.ln_1p()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed zeros, a subnormal, a huge value, NaN and infinity: the values on which the lane
    /// types must give bitwise what `f64` gives.
    const SPECIAL: [f64; 8] = [
        0.0,
        -0.0,
        1.5,
        -2.25,
        1e-310,
        -1e300,
        f64::NAN,
        f64::INFINITY,
    ];

    #[test]
    fn lane_ops_equal_scalar_ops_bitwise() {
        // The helpers the plant uses must give each lane exactly what the f64 implementation
        // gives.
        let mut xs = SPECIAL.to_vec();
        xs.extend([3.0, -7.0e-5]);
        for &a in &xs {
            for &b in &xs {
                let va = F64x4::from([a, b, a, b]);
                let vb = F64x4::from([b, a, b, a]);
                let check = |v: F64x4, s: [f64; 4], what: &str| {
                    for (x, y) in v.to_array().iter().zip(s) {
                        assert_eq!(x.to_bits(), y.to_bits(), "{what}({a}, {b})");
                    }
                };
                let sc = |f: fn(f64, f64) -> f64| [f(a, b), f(b, a), f(a, b), f(b, a)];
                check(Real::max(va, vb), sc(<f64 as Real>::max), "max");
                check(Real::min(va, vb), sc(<f64 as Real>::min), "min");
                check(Real::copysign(va, vb), sc(f64::copysign), "copysign");
                check(
                    <F64x4 as Real>::select(va.lt(vb), va, vb),
                    sc(|x, y| if x < y { x } else { y }),
                    "select",
                );
                check(
                    <F64x4 as Real>::exp_where(va.le(vb), va),
                    sc(|x, y| <f64 as Real>::exp_where(x <= y, x)),
                    "exp_where",
                );
                check(
                    <F64x4 as Real>::ones(va.ge(vb) | va.gt(vb)),
                    sc(|x, y| f64::from(u8::from(x >= y))),
                    "ones",
                );
            }
        }
        let m = Portable.gather_mask(&[&1, &2, &3, &4], |x| x % 2 == 0);
        assert!(!lane_set(m, 0) && lane_set(m, 1) && !lane_set(m, 2) && lane_set(m, 3));
    }

    /// `mul_add` and `neg_mul_add` of every lane type are the scalar `f64::mul_add` bitwise
    /// (one rounding), on the special values above and on a product whose unfused rounding
    /// loses it: (1 + 2⁻³⁰)(1 − 2⁻³⁰) − 1 is exactly −2⁻⁶⁰ fused and 0 as a multiply and an
    /// add, so a lane type that fell back to two roundings fails here. The scalar side here is
    /// the C library's `fma` (this test is not compiled with FMA), the run loop's a `vfmadd`.
    #[test]
    fn fused_multiply_add_is_one_rounding_in_every_lane_type() {
        let e = 2f64.powi(-30);
        let (a, b, c) = (1.0 + e, 1.0 - e, -1.0);
        assert_eq!(a.mul_add(b, c).to_bits(), (-(e * e)).to_bits());
        assert_eq!((a * b + c).to_bits(), 0.0_f64.to_bits()); // what an unfused fallback gives
        let mut xs = SPECIAL.to_vec();
        xs.extend([a, b, c]);
        let mut triples = Vec::new();
        for &x in &xs {
            for &y in &xs {
                for &z in &xs {
                    triples.push([x, y, z]);
                }
            }
        }
        let scalar = |t: &[f64; 3]| {
            (
                <f64 as Real>::mul_add(t[0], t[1], t[2]),
                <f64 as Real>::neg_mul_add(t[0], t[1], t[2]),
            )
        };
        let check = |got: &[f64], want: &[(f64, f64)], which: usize, kind: &str| {
            for (g, w) in got.iter().zip(want) {
                // A NaN's sign and payload are the instruction's (x86 makes −NaN of ∞ × 0):
                // NaN against NaN, every other value bit for bit.
                let w = if which == 0 { w.0 } else { w.1 };
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{kind} {which}"
                );
            }
        };
        for chunk in triples.chunks_exact(8) {
            let want: Vec<(f64, f64)> = chunk.iter().map(scalar).collect();
            let col = |j: usize| -> Vec<f64> { chunk.iter().map(|t| t[j]).collect() };
            let (x, y, z) = (col(0), col(1), col(2));
            for half in 0..2 {
                let r = half * 4..half * 4 + 4;
                let w = &want[r.clone()];
                let (px, py, pz) = (
                    Portable.pack(&x[r.clone()]),
                    Portable.pack(&y[r.clone()]),
                    Portable.pack(&z[r.clone()]),
                );
                // The trait's method by name: `wide::f64x4` has an inherent `mul_add`, unfused
                // on a default x86-64 build (this test fails with it).
                check(&Real::mul_add(px, py, pz).to_array(), w, 0, "portable");
                check(&Real::neg_mul_add(px, py, pz).to_array(), w, 1, "portable");
                #[cfg(target_arch = "x86_64")]
                if let Some(k) = Avx2::detect() {
                    let (vx, vy, vz) = (
                        k.pack(&x[r.clone()]),
                        k.pack(&y[r.clone()]),
                        k.pack(&z[r.clone()]),
                    );
                    let mut out = [0.0; 4];
                    Avx2::unpack(vx.mul_add(vy, vz), &mut out);
                    check(&out, w, 0, "avx2");
                    Avx2::unpack(vx.neg_mul_add(vy, vz), &mut out);
                    check(&out, w, 1, "avx2");
                }
            }
            #[cfg(target_arch = "x86_64")]
            if let Some(k) = Avx512::detect() {
                let (vx, vy, vz) = (k.pack(&x), k.pack(&y), k.pack(&z));
                let mut out = [0.0; 8];
                Avx512::unpack(vx.mul_add(vy, vz), &mut out);
                check(&out, &want, 0, "avx512");
                Avx512::unpack(vx.neg_mul_add(vy, vz), &mut out);
                check(&out, &want, 1, "avx512");
            }
        }
    }
}

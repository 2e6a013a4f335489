//! One plant code for one design or for several in lockstep lanes (issue 6).
//!
//! The plant step (`plant::step`) is written once, generic over [`Real`]: `f64` is one
//! design, [`F64x4`] (`wide::f64x4`, two SSE2 or one AVX register) is four designs advanced
//! together. Every branch of the model (Karnopp stick/slip, current limit, anti-windup,
//! check valves, the damped partner) is a lane mask and a [`Real::select`], so the lanes never
//! diverge in control flow. Every operation is an IEEE-754 lane-wise add, subtract, multiply,
//! divide, compare, sign or select, and the one transcendental (the Stribeck `exp`) is the
//! standard library's per lane: a lane computes **bitwise** what the scalar path computes
//! (tested on 1,000 random designs, `tests/lanes.rs`).

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Four `f64` lanes.
pub use wide::f64x4 as F64x4;

/// A floating-point number or a vector of lanes, for the plant's generic step.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Default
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
        + Default
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Number of lanes (–).
    const LANES: usize;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// Every lane `b`.
    fn mask(b: bool) -> Self::Mask;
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
    /// `exp(x)` (the standard library's, per lane) where `m`, else 0.
    fn exp_where(m: Self::Mask, x: Self) -> Self;
    /// 1 where `m`, else 0 (–).
    fn ones(m: Self::Mask) -> Self;

    /// The larger of two values per lane: `o` where `self < o`, else `self` (equal to
    /// `f64::max` for non-NaN values).
    #[inline]
    #[must_use]
    fn max(self, o: Self) -> Self {
        Self::select(self.lt(o), o, self)
    }

    /// The smaller of two values per lane (equal to `f64::min` for non-NaN values).
    #[inline]
    #[must_use]
    fn min(self, o: Self) -> Self {
        Self::select(o.lt(self), o, self)
    }

    /// `self` clamped to [`lo`, `hi`] per lane (equal to `f64::clamp`, NaN stays NaN).
    #[inline]
    #[must_use]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
}

impl Real for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline]
    fn mask(b: bool) -> bool {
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
    fn exp_where(m: bool, x: Self) -> Self {
        if m { x.exp() } else { 0.0 }
    }
    #[inline]
    fn ones(m: bool) -> Self {
        if m { 1.0 } else { 0.0 }
    }
}

impl Real for F64x4 {
    type Mask = F64x4;
    const LANES: usize = 4;
    #[inline]
    fn splat(x: f64) -> Self {
        F64x4::splat(x)
    }
    #[inline]
    fn mask(b: bool) -> F64x4 {
        F64x4::from_bits(wide::u64x4::splat(if b { u64::MAX } else { 0 }))
    }
    #[inline]
    fn abs(self) -> Self {
        F64x4::abs(self)
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        F64x4::copysign(self, sign)
    }
    #[inline]
    fn lt(self, o: Self) -> F64x4 {
        self.simd_lt(o)
    }
    #[inline]
    fn le(self, o: Self) -> F64x4 {
        self.simd_le(o)
    }
    #[inline]
    fn gt(self, o: Self) -> F64x4 {
        self.simd_gt(o)
    }
    #[inline]
    fn ge(self, o: Self) -> F64x4 {
        self.simd_ge(o)
    }
    #[inline]
    fn select(m: F64x4, a: Self, b: Self) -> Self {
        m.bitselect(a, b)
    }
    #[inline]
    fn any(m: F64x4) -> bool {
        m.any()
    }
    #[inline]
    fn exp_where(m: F64x4, x: Self) -> Self {
        let bits = m.to_bitmask();
        if bits == 0 {
            return F64x4::ZERO;
        }
        let xs = x.to_array();
        F64x4::from(std::array::from_fn::<f64, 4, _>(|i| {
            if bits >> i & 1 == 1 { xs[i].exp() } else { 0.0 }
        }))
    }
    #[inline]
    fn ones(m: F64x4) -> Self {
        m.bitselect(F64x4::ONE, F64x4::ZERO)
    }
}

/// Lane `i` of a mask (`true` when set).
#[inline]
pub fn lane_set(m: F64x4, i: usize) -> bool {
    m.to_bitmask() >> i & 1 == 1
}

/// Build lanes from four values taken from four items by `f`.
#[inline]
pub fn gather<T>(items: [&T; 4], f: impl Fn(&T) -> f64) -> F64x4 {
    F64x4::from(items.map(f))
}

/// A mask from four booleans taken from four items by `f`.
#[inline]
pub fn gather_mask<T>(items: [&T; 4], f: impl Fn(&T) -> bool) -> F64x4 {
    F64x4::from_bits(wide::u64x4::from(
        items.map(|x| if f(x) { u64::MAX } else { 0 }),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_ops_equal_scalar_ops_bitwise() {
        // Signed zeros, subnormals, NaN and infinities included: the helpers the plant uses
        // must give each lane exactly what the f64 implementation gives.
        let xs = [
            0.0,
            -0.0,
            1.5,
            -2.25,
            1e-310,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            3.0,
            -7.0e-5,
        ];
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
                    sc(|x, y| if x <= y { x.exp() } else { 0.0 }),
                    "exp_where",
                );
                check(
                    <F64x4 as Real>::ones(va.ge(vb) | va.gt(vb)),
                    sc(|x, y| f64::from(u8::from(x >= y))),
                    "ones",
                );
            }
        }
        let m = gather_mask([&1, &2, &3, &4], |x| x % 2 == 0);
        assert!(!lane_set(m, 0) && lane_set(m, 1) && !lane_set(m, 2) && lane_set(m, 3));
    }
}

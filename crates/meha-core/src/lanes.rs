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
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

mod exp;
use exp::exp_out_of_line;
pub use exp::{EXP_DOMAIN, exp};

/// Four `f64` lanes.
pub use wide::f64x4 as F64x4;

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

impl Real for F64x4 {
    type Mask = F64x4;
    const LANES: usize = 4;
    #[inline]
    fn lit(self, x: f64) -> Self {
        F64x4::splat(x)
    }
    #[inline]
    fn lit_mask(self, b: bool) -> F64x4 {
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
    fn map_where(m: F64x4, x: Self, f: impl Fn(f64) -> f64) -> Self {
        let bits = m.to_bitmask();
        if bits == 0 {
            return F64x4::ZERO;
        }
        let xs = x.to_array();
        F64x4::from(std::array::from_fn::<f64, 4, _>(|i| {
            if bits >> i & 1 == 1 { f(xs[i]) } else { 0.0 }
        }))
    }
    #[inline]
    fn ones(m: F64x4) -> Self {
        m.bitselect(F64x4::ONE, F64x4::ZERO)
    }
    // `wide`'s `mul_add` is fused only where the build target has FMA (x86 with `fma`, or
    // aarch64's NEON); elsewhere it is a multiply and an add, two roundings, which would part
    // the lanes from the scalar path. There each lane takes `f64::mul_add` (the C library's
    // `fma` on an x86-64 baseline build: the portable kernel runs only on CPUs without AVX2).
    #[inline]
    fn mul_add(self, b: Self, c: Self) -> Self {
        #[cfg(any(
            target_feature = "fma",
            all(target_arch = "aarch64", target_feature = "neon")
        ))]
        {
            F64x4::mul_add(self, b, c)
        }
        #[cfg(not(any(
            target_feature = "fma",
            all(target_arch = "aarch64", target_feature = "neon")
        )))]
        {
            let (x, y, z) = (self.to_array(), b.to_array(), c.to_array());
            F64x4::from(std::array::from_fn::<f64, 4, _>(|i| {
                x[i].mul_add(y[i], z[i])
            }))
        }
    }
    #[inline]
    fn mul_pow2_shifted(self, k: Self) -> Self {
        F64x4::from_bits(self.to_bits() + (k.to_bits() << 52_u32))
    }
}

/// Lane `i` of a mask (`true` when set).
#[inline]
pub fn lane_set(m: F64x4, i: usize) -> bool {
    m.to_bitmask() >> i & 1 == 1
}

/// Most lanes of any kind (–).
pub const MAX_LANES: usize = 8;

/// A kind of lane vector: how many lanes, how to pack values into lanes and unpack them (a
/// kind may carry the proof that the CPU supports its instructions). Slices have `N` items.
pub trait Pack: Copy {
    /// Lanes (–), at most [`MAX_LANES`].
    const N: usize;
    /// The lane type.
    type L: Real;
    /// `N` values as lanes.
    fn pack(self, a: &[f64]) -> Self::L;
    /// `N` booleans as a mask.
    fn pack_mask(self, a: &[bool]) -> <Self::L as Real>::Mask;
    /// The lanes into `out` (`N` values).
    fn unpack(v: Self::L, out: &mut [f64]);
    /// The mask into `out` (`N` booleans).
    fn unpack_mask(m: <Self::L as Real>::Mask, out: &mut [bool]);
    /// Lanes of the values `f` takes from `N` items.
    #[inline]
    fn gather<T>(self, items: &[&T], f: impl Fn(&T) -> f64) -> Self::L {
        let mut buf = [0.0; MAX_LANES];
        for (b, x) in buf.iter_mut().zip(items) {
            *b = f(x);
        }
        self.pack(&buf[..Self::N])
    }
    /// A mask of the booleans `f` takes from `N` items.
    #[inline]
    fn gather_mask<T>(self, items: &[&T], f: impl Fn(&T) -> bool) -> <Self::L as Real>::Mask {
        let mut buf = [false; MAX_LANES];
        for (b, x) in buf.iter_mut().zip(items) {
            *b = f(x);
        }
        self.pack_mask(&buf[..Self::N])
    }
    /// Lane `i` of `v`.
    #[inline]
    fn lane(v: Self::L, i: usize) -> f64 {
        let mut buf = [0.0; MAX_LANES];
        Self::unpack(v, &mut buf[..Self::N]);
        buf[i]
    }
    /// Lane `i` of `m`.
    #[inline]
    fn lane_mask(m: <Self::L as Real>::Mask, i: usize) -> bool {
        let mut buf = [false; MAX_LANES];
        Self::unpack_mask(m, &mut buf[..Self::N]);
        buf[i]
    }
}

/// The portable kind: [`F64x4`] (SSE2 on x86-64, whatever `wide` compiles to elsewhere).
#[derive(Debug, Clone, Copy)]
pub struct Portable;

impl Pack for Portable {
    const N: usize = 4;
    type L = F64x4;
    #[inline]
    fn pack(self, a: &[f64]) -> F64x4 {
        F64x4::from([a[0], a[1], a[2], a[3]])
    }
    #[inline]
    fn pack_mask(self, a: &[bool]) -> F64x4 {
        let m = |x: bool| if x { u64::MAX } else { 0 };
        F64x4::from_bits(wide::u64x4::from([m(a[0]), m(a[1]), m(a[2]), m(a[3])]))
    }
    #[inline]
    fn unpack(v: F64x4, out: &mut [f64]) {
        out.copy_from_slice(&v.to_array());
    }
    #[inline]
    fn unpack_mask(m: F64x4, out: &mut [bool]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = lane_set(m, i);
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::{Avx2, Avx4, AvxMask};
#[cfg(target_arch = "x86_64")]
pub use avx512::{Avx8, Avx8Mask, Avx512};

/// Four lanes in one AVX register, through `pulp`'s safe intrinsics: a value carries the
/// `pulp::x86::V3` token, the proof (checked once at run time) that the CPU has AVX2 and FMA.
/// `wide` picks its instruction set when it is compiled, so a default (x86-64 baseline) build
/// can only reach AVX through a run-time choice like this one (`scenario::batch`).
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{Pack, Real};
    use core::arch::x86_64::{__m256d, __m256i, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ};
    use pulp::bytemuck::cast;
    use pulp::x86::V3;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Four `f64` lanes in an AVX register.
    #[derive(Clone, Copy)]
    pub struct Avx4 {
        v: __m256d,
        s: V3,
    }

    /// A mask of four lanes (all bits set or clear per lane) in an AVX register.
    #[derive(Clone, Copy)]
    pub struct AvxMask {
        m: __m256d,
        s: V3,
    }

    /// The AVX2 kind (with its CPU-support token).
    #[derive(Debug, Clone, Copy)]
    pub struct Avx2(pub V3);

    impl Avx2 {
        /// The AVX2 kind if this CPU has AVX2 and FMA.
        pub fn detect() -> Option<Self> {
            V3::try_new().map(Avx2)
        }
    }

    impl std::fmt::Debug for Avx4 {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            cast::<__m256d, [f64; 4]>(self.v).fmt(f)
        }
    }
    impl PartialEq for Avx4 {
        fn eq(&self, o: &Self) -> bool {
            cast::<__m256d, [f64; 4]>(self.v) == cast::<__m256d, [f64; 4]>(o.v)
        }
    }
    impl std::fmt::Debug for AvxMask {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            cast::<__m256d, [u64; 4]>(self.m).fmt(f)
        }
    }
    impl PartialEq for AvxMask {
        fn eq(&self, o: &Self) -> bool {
            cast::<__m256d, [u64; 4]>(self.m) == cast::<__m256d, [u64; 4]>(o.m)
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $t:ident, $field:ident, $intr:ident) => {
            impl $tr for $t {
                type Output = $t;
                #[inline(always)]
                fn $f(self, o: $t) -> $t {
                    $t {
                        $field: self.s.avx.$intr(self.$field, o.$field),
                        s: self.s,
                    }
                }
            }
        };
    }
    binop!(Add, add, Avx4, v, _mm256_add_pd);
    binop!(Sub, sub, Avx4, v, _mm256_sub_pd);
    binop!(Mul, mul, Avx4, v, _mm256_mul_pd);
    binop!(Div, div, Avx4, v, _mm256_div_pd);
    binop!(BitAnd, bitand, AvxMask, m, _mm256_and_pd);
    binop!(BitOr, bitor, AvxMask, m, _mm256_or_pd);

    impl Avx4 {
        #[inline(always)]
        fn with(self, v: __m256d) -> Self {
            Avx4 { v, s: self.s }
        }
        #[inline(always)]
        fn sign_bit(self) -> __m256d {
            self.s.avx._mm256_set1_pd(-0.0)
        }
        #[inline(always)]
        fn mask(self, m: __m256d) -> AvxMask {
            AvxMask { m, s: self.s }
        }
    }

    impl Neg for Avx4 {
        type Output = Avx4;
        #[inline(always)]
        fn neg(self) -> Avx4 {
            self.with(self.s.avx._mm256_xor_pd(self.v, self.sign_bit()))
        }
    }

    impl Not for AvxMask {
        type Output = AvxMask;
        #[inline(always)]
        fn not(self) -> AvxMask {
            let ones = cast::<[u64; 4], __m256d>([u64::MAX; 4]);
            AvxMask {
                m: self.s.avx._mm256_xor_pd(self.m, ones),
                s: self.s,
            }
        }
    }

    impl Real for Avx4 {
        type Mask = AvxMask;
        const LANES: usize = 4;
        #[inline(always)]
        fn lit(self, x: f64) -> Self {
            self.with(self.s.avx._mm256_set1_pd(x))
        }
        #[inline(always)]
        fn lit_mask(self, b: bool) -> AvxMask {
            self.mask(cast::<[u64; 4], __m256d>([if b { u64::MAX } else { 0 }; 4]))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // Clear the sign bit, as f64::abs.
            self.with(self.s.avx._mm256_andnot_pd(self.sign_bit(), self.v))
        }
        #[inline(always)]
        fn copysign(self, sign: Self) -> Self {
            // The magnitude bits of self, the sign bit of `sign`, as f64::copysign.
            let b = self.sign_bit();
            let avx = self.s.avx;
            self.with(avx._mm256_or_pd(
                avx._mm256_andnot_pd(b, self.v),
                avx._mm256_and_pd(b, sign.v),
            ))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> AvxMask {
            self.mask(self.s.avx._mm256_cmp_pd::<_CMP_LT_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn le(self, o: Self) -> AvxMask {
            self.mask(self.s.avx._mm256_cmp_pd::<_CMP_LE_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> AvxMask {
            self.mask(self.s.avx._mm256_cmp_pd::<_CMP_GT_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn ge(self, o: Self) -> AvxMask {
            self.mask(self.s.avx._mm256_cmp_pd::<_CMP_GE_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn select(m: AvxMask, a: Self, b: Self) -> Self {
            a.with(m.s.avx._mm256_blendv_pd(b.v, a.v, m.m))
        }
        #[inline(always)]
        fn any(m: AvxMask) -> bool {
            m.s.avx._mm256_movemask_pd(m.m) != 0
        }
        #[inline]
        fn map_where(m: AvxMask, x: Self, f: impl Fn(f64) -> f64) -> Self {
            let bits = m.s.avx._mm256_movemask_pd(m.m);
            if bits == 0 {
                return x.lit(0.0);
            }
            let xs = cast::<__m256d, [f64; 4]>(x.v);
            let e: [f64; 4] =
                std::array::from_fn(|i| if bits >> i & 1 == 1 { f(xs[i]) } else { 0.0 });
            x.with(cast::<[f64; 4], __m256d>(e))
        }
        #[inline(always)]
        fn ones(m: AvxMask) -> Self {
            let one = Avx4 {
                v: m.s.avx._mm256_set1_pd(1.0),
                s: m.s,
            };
            Self::select(m, one, one.lit(0.0))
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            self.with(self.s.fma._mm256_fmadd_pd(self.v, b.v, c.v))
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            self.with(self.s.fma._mm256_fnmadd_pd(self.v, b.v, c.v))
        }
        #[inline(always)]
        fn mul_pow2_shifted(self, k: Self) -> Self {
            let avx2 = self.s.avx2;
            let shifted = avx2._mm256_slli_epi64::<52>(cast::<__m256d, __m256i>(k.v));
            let sum = avx2._mm256_add_epi64(cast::<__m256d, __m256i>(self.v), shifted);
            self.with(cast::<__m256i, __m256d>(sum))
        }
    }

    impl Pack for Avx2 {
        const N: usize = 4;
        type L = Avx4;
        #[inline(always)]
        fn pack(self, a: &[f64]) -> Avx4 {
            Avx4 {
                v: cast::<[f64; 4], __m256d>([a[0], a[1], a[2], a[3]]),
                s: self.0,
            }
        }
        #[inline(always)]
        fn pack_mask(self, a: &[bool]) -> AvxMask {
            let m = |x: bool| if x { u64::MAX } else { 0 };
            AvxMask {
                m: cast::<[u64; 4], __m256d>([m(a[0]), m(a[1]), m(a[2]), m(a[3])]),
                s: self.0,
            }
        }
        #[inline(always)]
        fn unpack(v: Avx4, out: &mut [f64]) {
            out.copy_from_slice(&cast::<__m256d, [f64; 4]>(v.v));
        }
        #[inline(always)]
        fn unpack_mask(m: AvxMask, out: &mut [bool]) {
            for (o, x) in out.iter_mut().zip(cast::<__m256d, [u64; 4]>(m.m)) {
                *o = x != 0;
            }
        }
    }
}

/// Eight lanes in one AVX-512 register, through `pulp`'s safe intrinsics (the value carries
/// the `pulp::x86::V4` token: AVX-512 F/BW/CD/DQ/VL, checked once at run time). Masks are
/// AVX-512 mask registers.
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::{Pack, Real};
    use core::arch::x86_64::{
        __m512d, __m512i, __mmask8, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ,
    };
    use pulp::bytemuck::cast;
    use pulp::x86::V4;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Eight `f64` lanes in an AVX-512 register.
    #[derive(Clone, Copy)]
    pub struct Avx8 {
        v: __m512d,
        s: V4,
    }

    /// A mask of eight lanes (one bit per lane).
    #[derive(Clone, Copy)]
    pub struct Avx8Mask {
        k: __mmask8,
        s: V4,
    }

    /// The AVX-512 kind (with its CPU-support token).
    #[derive(Debug, Clone, Copy)]
    pub struct Avx512(pub V4);

    impl Avx512 {
        /// The AVX-512 kind if this CPU has AVX-512 F/BW/CD/DQ/VL.
        pub fn detect() -> Option<Self> {
            V4::try_new().map(Avx512)
        }
    }

    impl std::fmt::Debug for Avx8 {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            cast::<__m512d, [f64; 8]>(self.v).fmt(f)
        }
    }
    impl PartialEq for Avx8 {
        fn eq(&self, o: &Self) -> bool {
            cast::<__m512d, [f64; 8]>(self.v) == cast::<__m512d, [f64; 8]>(o.v)
        }
    }
    impl std::fmt::Debug for Avx8Mask {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "{:08b}", self.k)
        }
    }
    impl PartialEq for Avx8Mask {
        fn eq(&self, o: &Self) -> bool {
            self.k == o.k
        }
    }

    macro_rules! binop {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for Avx8 {
                type Output = Avx8;
                #[inline(always)]
                fn $f(self, o: Avx8) -> Avx8 {
                    self.with(self.s.avx512f.$intr(self.v, o.v))
                }
            }
        };
    }
    binop!(Add, add, _mm512_add_pd);
    binop!(Sub, sub, _mm512_sub_pd);
    binop!(Mul, mul, _mm512_mul_pd);
    binop!(Div, div, _mm512_div_pd);

    impl BitAnd for Avx8Mask {
        type Output = Avx8Mask;
        #[inline(always)]
        fn bitand(self, o: Avx8Mask) -> Avx8Mask {
            Avx8Mask {
                k: self.k & o.k,
                s: self.s,
            }
        }
    }
    impl BitOr for Avx8Mask {
        type Output = Avx8Mask;
        #[inline(always)]
        fn bitor(self, o: Avx8Mask) -> Avx8Mask {
            Avx8Mask {
                k: self.k | o.k,
                s: self.s,
            }
        }
    }
    impl Not for Avx8Mask {
        type Output = Avx8Mask;
        #[inline(always)]
        fn not(self) -> Avx8Mask {
            Avx8Mask {
                k: !self.k,
                s: self.s,
            }
        }
    }

    impl Avx8 {
        #[inline(always)]
        fn with(self, v: __m512d) -> Self {
            Avx8 { v, s: self.s }
        }
        #[inline(always)]
        fn sign_bit(self) -> __m512d {
            self.s.avx512f._mm512_set1_pd(-0.0)
        }
        #[inline(always)]
        fn mask(self, k: __mmask8) -> Avx8Mask {
            Avx8Mask { k, s: self.s }
        }
    }

    impl Neg for Avx8 {
        type Output = Avx8;
        #[inline(always)]
        fn neg(self) -> Avx8 {
            self.with(self.s.avx512dq._mm512_xor_pd(self.v, self.sign_bit()))
        }
    }

    impl Real for Avx8 {
        type Mask = Avx8Mask;
        const LANES: usize = 8;
        #[inline(always)]
        fn lit(self, x: f64) -> Self {
            self.with(self.s.avx512f._mm512_set1_pd(x))
        }
        #[inline(always)]
        fn lit_mask(self, b: bool) -> Avx8Mask {
            self.mask(if b { 0xff } else { 0 })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            // Clear the sign bit, as f64::abs.
            self.with(self.s.avx512dq._mm512_andnot_pd(self.sign_bit(), self.v))
        }
        #[inline(always)]
        fn copysign(self, sign: Self) -> Self {
            // The magnitude bits of self, the sign bit of `sign`, as f64::copysign.
            let b = self.sign_bit();
            let dq = self.s.avx512dq;
            self.with(dq._mm512_or_pd(dq._mm512_andnot_pd(b, self.v), dq._mm512_and_pd(b, sign.v)))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> Avx8Mask {
            self.mask(self.s.avx512f._mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn le(self, o: Self) -> Avx8Mask {
            self.mask(self.s.avx512f._mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> Avx8Mask {
            self.mask(self.s.avx512f._mm512_cmp_pd_mask::<_CMP_GT_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn ge(self, o: Self) -> Avx8Mask {
            self.mask(self.s.avx512f._mm512_cmp_pd_mask::<_CMP_GE_OQ>(self.v, o.v))
        }
        #[inline(always)]
        fn select(m: Avx8Mask, a: Self, b: Self) -> Self {
            // mask_blend takes its second operand where the mask bit is set.
            a.with(m.s.avx512f._mm512_mask_blend_pd(m.k, b.v, a.v))
        }
        #[inline(always)]
        fn any(m: Avx8Mask) -> bool {
            m.k != 0
        }
        #[inline]
        fn map_where(m: Avx8Mask, x: Self, f: impl Fn(f64) -> f64) -> Self {
            if m.k == 0 {
                return x.lit(0.0);
            }
            let xs = cast::<__m512d, [f64; 8]>(x.v);
            let e: [f64; 8] =
                std::array::from_fn(|i| if m.k >> i & 1 == 1 { f(xs[i]) } else { 0.0 });
            x.with(cast::<[f64; 8], __m512d>(e))
        }
        #[inline(always)]
        fn ones(m: Avx8Mask) -> Self {
            let one = Avx8 {
                v: m.s.avx512f._mm512_set1_pd(1.0),
                s: m.s,
            };
            Self::select(m, one, one.lit(0.0))
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            self.with(self.s.avx512f._mm512_fmadd_pd(self.v, b.v, c.v))
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            self.with(self.s.avx512f._mm512_fnmadd_pd(self.v, b.v, c.v))
        }
        #[inline(always)]
        fn mul_pow2_shifted(self, k: Self) -> Self {
            let f = self.s.avx512f;
            let shifted = f._mm512_slli_epi64::<52>(cast::<__m512d, __m512i>(k.v));
            let sum = f._mm512_add_epi64(cast::<__m512d, __m512i>(self.v), shifted);
            self.with(cast::<__m512i, __m512d>(sum))
        }
    }

    impl Pack for Avx512 {
        const N: usize = 8;
        type L = Avx8;
        #[inline(always)]
        fn pack(self, a: &[f64]) -> Avx8 {
            let mut b = [0.0; 8];
            b.copy_from_slice(a);
            Avx8 {
                v: cast::<[f64; 8], __m512d>(b),
                s: self.0,
            }
        }
        #[inline(always)]
        fn pack_mask(self, a: &[bool]) -> Avx8Mask {
            let k = a
                .iter()
                .enumerate()
                .fold(0u8, |k, (i, &x)| k | (u8::from(x) << i));
            Avx8Mask { k, s: self.0 }
        }
        #[inline(always)]
        fn unpack(v: Avx8, out: &mut [f64]) {
            out.copy_from_slice(&cast::<__m512d, [f64; 8]>(v.v));
        }
        #[inline(always)]
        fn unpack_mask(m: Avx8Mask, out: &mut [bool]) {
            for (i, o) in out.iter_mut().enumerate() {
                *o = m.k >> i & 1 == 1;
            }
        }
    }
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

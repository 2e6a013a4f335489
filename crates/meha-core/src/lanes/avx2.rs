//! Four lanes in one AVX register, through `pulp`'s safe intrinsics: a value carries the
//! `pulp::x86::V3` token, the proof (checked once at run time) that the CPU has AVX2 and FMA.
//! `wide` picks its instruction set when it is compiled, so a default (x86-64 baseline) build
//! can only reach AVX through a run-time choice like this one (`scenario::batch`).
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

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
        let e: [f64; 4] = std::array::from_fn(|i| if bits >> i & 1 == 1 { f(xs[i]) } else { 0.0 });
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

//! Eight lanes in one AVX-512 register, through `pulp`'s safe intrinsics (the value carries
//! the `pulp::x86::V4` token: AVX-512 F/BW/CD/DQ/VL, checked once at run time). Masks are
//! AVX-512 mask registers.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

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
        let e: [f64; 8] = std::array::from_fn(|i| if m.k >> i & 1 == 1 { f(xs[i]) } else { 0.0 });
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

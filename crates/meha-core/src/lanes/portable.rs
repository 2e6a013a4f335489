//! The portable kernel (issue 6): four lanes as `wide::f64x4`, which picks its instruction set
//! when it is compiled (two SSE2 registers on a default x86-64 build, NEON on aarch64), and
//! its kind [`Portable`]. The one kernel on a CPU without AVX2 and on other architectures.

use super::{Pack, Real};

/// Four `f64` lanes.
pub use wide::f64x4 as F64x4;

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

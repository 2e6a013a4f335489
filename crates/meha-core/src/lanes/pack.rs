//! Kinds of lane vector (issue 6): [`Pack`], how a batch puts its designs' values into the
//! lanes of a [`Real`] and takes them out, and [`MAX_LANES`].

use super::Real;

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

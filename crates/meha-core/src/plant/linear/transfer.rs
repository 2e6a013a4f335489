//! Transfer functions H_k(s) = c_kᵀ (sI − A)⁻¹ b of the linear model on the imaginary axis
//! (docs/MODEL.md, "Linear model"): decomposed once, then a few hundred flops per frequency,
//! on the stack.
//!
//! * [`Transfer`] (issue 16): A balanced by exact powers of two, D⁻¹ A D (Parlett–Reinsch,
//!   as LAPACK's `dgebal` without permutations: the model mixes pressures in Pa with angles in
//!   rad, entries 1e-5 … 1e9), then the real Schur form D⁻¹ A D = Q T Qᵀ (nalgebra). Then
//!   H_k(jω) = (c_kᵀ D Q) (jωI − T)⁻¹ (Qᵀ D⁻¹ b): one back-substitution through the
//!   quasi-triangular T (real off-diagonal entries, 1×1 and 2×2 diagonal blocks), ≈ 220 flops
//!   for 7 states. Both transformations are well conditioned (D is exact, Q orthogonal), so no
//!   eigenvector basis and no residue is formed: near-double poles (the speed-loop placement
//!   puts two pole pairs on one circle) cost no accuracy. The diagonal blocks of T are the
//!   poles ([`Transfer::for_each_pole`]).
//!   Then (issue 16, round three) T is block-diagonalised by the Sylvester equations between
//!   its diagonal blocks (Bavely–Stewart), so each evaluation is a sum of ≈ 4 first- and
//!   second-order sections with one division each (≈ 140 instructions for both outputs of
//!   the open loop instead of ≈ 650); where a coupling exceeds [`MAX_COUPLING`] (two poles too
//!   close, 0.5 % of the transfers) or two blocks share a pole (an 8-state open loop has two
//!   integrators) the back-substitution through T is kept.
//! * [`HessenbergTransfer`]: the evaluation before issue 16 (Hessenberg form of A, one
//!   Gaussian elimination per frequency), kept as the reference the fast path is tested against
//!   and as its fallback should the Schur iteration not converge.

use super::{Matrix, STATES, Vector};
use nalgebra::{Complex, SMatrix};

mod sections;
pub use sections::MAX_COUPLING;
use sections::Sections;

/// Iterations the Schur decomposition may take before the Hessenberg path takes over (–);
/// a 7×7 or 8×8 matrix converges in ≈ 10–20.
const SCHUR_MAX_ITERATIONS: usize = 500;

/// H_k(s) = c_kᵀ (sI − A)⁻¹ b for `K` outputs, evaluated on the imaginary axis through the
/// real Schur form of the balanced A (module docs). No allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer<const K: usize> {
    form: Form<K>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // on the stack either way; boxing would allocate
enum Form<const K: usize> {
    Sections(Sections<K>),
    Schur(SchurTransfer<K>),
    Hessenberg(HessenbergTransfer<K>, [Complex<f64>; STATES]),
}

impl<const K: usize> Transfer<K> {
    /// c_kᵀ (sI − A)⁻¹ b for each `c_k`, on the leading `n` states (7 or 8) of `a`, `b`, `c`.
    pub fn new(a: &Matrix, b: &Vector, c: [Vector; K], n: usize) -> Self {
        assert!(
            n == STATES || n == STATES - 1,
            "a transfer uses 7 or 8 states"
        );
        let form = if let Some(s) = SchurTransfer::new(a, b, &c, n) {
            match Sections::of(&s) {
                Some(d) => Form::Sections(d),
                None => Form::Schur(s),
            }
        } else {
            let mut poles = [Complex::new(f64::NAN, 0.0); STATES];
            if n == STATES {
                poles.copy_from_slice(a.complex_eigenvalues().as_slice());
            } else {
                let e = a
                    .fixed_view::<7, 7>(0, 0)
                    .into_owned()
                    .complex_eigenvalues();
                poles[..n].copy_from_slice(e.as_slice());
            }
            Form::Hessenberg(HessenbergTransfer::new(a, b, c, n), poles)
        };
        Self { form }
    }

    /// H_k(jω) at ω (rad/s); infinite when jω is a pole.
    #[inline]
    pub fn eval(&self, w: f64) -> [Complex<f64>; K] {
        match &self.form {
            Form::Sections(d) => d.eval(w),
            Form::Schur(s) => s.eval(w),
            Form::Hessenberg(h, _) => h.eval(w),
        }
    }

    /// The first output of [`Transfer::eval`] at ω, bitwise, without forming the others in
    /// sections (issue 16, round eleven: the `auto` rule's phase crossings read G alone).
    #[inline]
    pub fn eval_first(&self, w: f64) -> Complex<f64> {
        match &self.form {
            Form::Sections(d) => d.eval_leading::<1>(w)[0],
            _ => self.eval(w)[0],
        }
    }

    /// [`Transfer::eval`] at four frequencies, bitwise: in sections four at once (one per
    /// SIMD lane, issue 16 round eleven), else one after the other.
    #[inline]
    pub fn eval4(&self, w: [f64; 4]) -> [[Complex<f64>; K]; 4] {
        if let Form::Sections(d) = &self.form
            && let Some(h) = d.eval4(w)
        {
            return h;
        }
        w.map(|w| self.eval(w))
    }

    /// Call `f` with every pole (eigenvalue of A on the states used, 1/s): the diagonal
    /// blocks of the Schur form (a complex pair as λ and its conjugate).
    pub fn for_each_pole(&self, mut f: impl FnMut(Complex<f64>)) {
        match &self.form {
            Form::Sections(d) => d.for_each_pole(f),
            Form::Schur(s) => s.for_each_pole(f),
            Form::Hessenberg(h, poles) => poles[..h.n].iter().for_each(|l| f(*l)),
        }
    }

    /// Whether the Schur form is in use (block-diagonalised or not); false only if its
    /// iteration did not converge.
    pub fn is_schur(&self) -> bool {
        matches!(self.form, Form::Schur(_) | Form::Sections(_))
    }

    /// Whether the Schur form was block-diagonalised into first- and second-order sections
    /// (false: the coupling between two blocks was too ill-conditioned, [`MAX_COUPLING`], and
    /// the transfer is evaluated by back-substitution through the Schur form).
    pub fn is_sections(&self) -> bool {
        matches!(self.form, Form::Sections(_))
    }
}

/// The Schur form of the balanced A with the transformed input and outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SchurTransfer<const K: usize> {
    /// The diagonal blocks from the last row up: (first row, rows), with T's entries
    /// [p, q, r, s] (a 1×1 block uses p).
    blocks: [(usize, usize, [f64; 4]); STATES],
    /// Number of blocks.
    n_blocks: usize,
    /// `cols[j][k]` = T[k][j] for the rows k above column j's block, else 0: the column the
    /// back-substitution moves over once x_j is known.
    cols: [[f64; STATES]; STATES],
    /// Qᵀ D⁻¹ b.
    b: [f64; STATES],
    /// Qᵀ D c_k.
    c: [[f64; STATES]; K],
}

/// Balance the leading `n`×`n` block of `m` in place by powers of two (Parlett & Reinsch
/// 1969; LAPACK `dgebal`, job 'S'): m ← D⁻¹ m D with row and column norms (off the diagonal)
/// within a factor 2 of each other. Exact: only exponents change. Returns D.
#[allow(clippy::needless_range_loop)] // row i and column i together
fn balance(m: &mut [[f64; STATES]; STATES], n: usize) -> [f64; STATES] {
    const RADIX: f64 = 2.0;
    let n = n.min(STATES);
    let mut d = [1.0; STATES];
    for _ in 0..64 {
        let mut converged = true;
        for i in 0..n {
            // The off-diagonal sums in the order j = 0, 1, … (skipping i), as two loops
            // (issue 16, round eleven: the filter's test per term was half the function's
            // instructions; the same additions, the same bits).
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..i {
                c += m[j][i].abs();
                r += m[i][j].abs();
            }
            for j in i + 1..n {
                c += m[j][i].abs();
                r += m[i][j].abs();
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c >= g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    m[i][j] /= f;
                    m[j][i] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}

impl<const K: usize> SchurTransfer<K> {
    fn new(a: &Matrix, b: &Vector, c: &[Vector; K], n: usize) -> Option<Self> {
        let mut m = [[0.0; STATES]; STATES];
        for (i, row) in m.iter_mut().enumerate().take(n) {
            for (j, v) in row.iter_mut().enumerate().take(n) {
                *v = a[(i, j)];
            }
        }
        let d = balance(&mut m, n);
        let mut t = [[0.0; STATES]; STATES];
        let mut q = [[0.0; STATES]; STATES];
        // The real Schur form (Q, T) of the leading n×n block of m.
        macro_rules! schur {
            ($n:literal) => {{
                let a = SMatrix::<f64, $n, $n>::from_fn(|i, j| m[i][j]);
                let (qm, tm) =
                    nalgebra::Schur::try_new(a, f64::EPSILON, SCHUR_MAX_ITERATIONS)?.unpack();
                for i in 0..$n {
                    for j in 0..$n {
                        q[i][j] = qm[(i, j)];
                        t[i][j] = tm[(i, j)];
                    }
                }
            }};
        }
        if n == STATES {
            schur!(8);
        } else {
            schur!(7);
        }
        let mut pair = [false; STATES];
        let mut i = 0;
        while i + 1 < n {
            if t[i + 1][i] == 0.0 {
                i += 1;
            } else {
                pair[i] = true;
                i += 2;
            }
        }
        // Qᵀ v on the leading n states.
        let qt = |v: [f64; STATES]| -> [f64; STATES] {
            std::array::from_fn(|j| {
                if j < n {
                    (0..n).map(|i| q[i][j] * v[i]).sum()
                } else {
                    0.0
                }
            })
        };
        let b = qt(std::array::from_fn(
            |i| if i < n { b[i] / d[i] } else { 0.0 },
        ));
        let c = c.map(|c| {
            qt(std::array::from_fn(
                |i| if i < n { c[i] * d[i] } else { 0.0 },
            ))
        });
        let finite = t[..n]
            .iter()
            .flatten()
            .chain(&b)
            .chain(c.iter().flatten())
            .all(|v| v.is_finite());
        let mut blocks = [(0, 0, [0.0; 4]); STATES];
        let mut n_blocks = 0;
        let mut cols = [[0.0; STATES]; STATES];
        let mut top = 0;
        while top < n {
            let rows = if pair[top] { 2 } else { 1 };
            let e = if rows == 2 {
                [
                    t[top][top],
                    t[top][top + 1],
                    t[top + 1][top],
                    t[top + 1][top + 1],
                ]
            } else {
                [t[top][top], 0.0, 0.0, 0.0]
            };
            blocks[n_blocks] = (top, rows, e);
            n_blocks += 1;
            for j in top..top + rows {
                for k in 0..top {
                    cols[j][k] = t[k][j];
                }
            }
            top += rows;
        }
        blocks[..n_blocks].reverse();
        finite.then_some(Self {
            blocks,
            n_blocks,
            cols,
            b,
            c,
        })
    }

    fn for_each_pole(&self, mut f: impl FnMut(Complex<f64>)) {
        for &(_, rows, e) in self.blocks[..self.n_blocks].iter().rev() {
            block_poles(rows, e, &mut f);
        }
    }

    /// Solve (jωI − T) x = Qᵀ D⁻¹ b block by block from the last row up (column-oriented:
    /// each solved x_j moves its column of T to the right-hand side), then the outputs.
    #[inline]
    fn eval(&self, w: f64) -> [Complex<f64>; K] {
        let (mut rr, mut ri) = (self.b, [0.0; STATES]);
        let (mut xr, mut xi) = ([0.0; STATES], [0.0; STATES]);
        // The off-diagonal entries of jωI − T are −T: moved over, they add (rows above the
        // block `top` only: T is quasi-upper-triangular).
        let mut move_over = |j: usize,
                             top: usize,
                             x: Complex<f64>,
                             rr: &mut [f64; STATES],
                             ri: &mut [f64; STATES]| {
            let col = &self.cols[j][..top];
            for ((r, m), c) in rr[..top].iter_mut().zip(&mut ri[..top]).zip(col) {
                *r += c * x.re;
                *m += c * x.im;
            }
            xr[j] = x.re;
            xi[j] = x.im;
        };
        for &(top, rows, [p, q, r, s]) in &self.blocks[..self.n_blocks] {
            if rows == 1 {
                // (jω − p) x = r
                let den = p * p + w * w;
                if den == 0.0 {
                    return [Complex::new(f64::INFINITY, 0.0); K];
                }
                let (a, m) = (rr[top], ri[top]);
                let inv = 1.0 / den;
                let x = Complex::new((-a * p + m * w) * inv, (-m * p - a * w) * inv);
                move_over(top, top, x, &mut rr, &mut ri);
            } else {
                // [[jω − p, −q], [−r, jω − s]] (x₁, x₂) = (r₁, r₂) by Cramer's rule, in real
                // arithmetic: det = (p s − q r − ω²) − jω (p + s).
                let (dr, di) = (p * s - q * r - w * w, -w * (p + s));
                let den = dr * dr + di * di;
                if den == 0.0 {
                    return [Complex::new(f64::INFINITY, 0.0); K];
                }
                let (ir, ii) = (dr / den, -di / den); // 1/det
                let (r1r, r1i, r2r, r2i) = (rr[top], ri[top], rr[top + 1], ri[top + 1]);
                // (jω − s) r₁ + q r₂ and (jω − p) r₂ + r r₁
                let (n1r, n1i) = (-s * r1r - w * r1i + q * r2r, w * r1r - s * r1i + q * r2i);
                let (n2r, n2i) = (-p * r2r - w * r2i + r * r1r, w * r2r - p * r2i + r * r1i);
                let x1 = Complex::new(n1r * ir - n1i * ii, n1r * ii + n1i * ir);
                let x2 = Complex::new(n2r * ir - n2i * ii, n2r * ii + n2i * ir);
                move_over(top, top, x1, &mut rr, &mut ri);
                move_over(top + 1, top, x2, &mut rr, &mut ri);
            }
        }
        self.c.map(|c| {
            let (mut r, mut m) = (0.0, 0.0);
            for ((c, a), b) in c.iter().zip(&xr).zip(&xi) {
                r += c * a;
                m += c * b;
            }
            Complex::new(r, m)
        })
    }
}

/// The poles of a diagonal block of a real Schur form (a 2×2 block's pair as λ and its
/// conjugate, or its two real eigenvalues).
fn block_poles(rows: usize, [p, q, r, s]: [f64; 4], f: &mut impl FnMut(Complex<f64>)) {
    if rows == 2 {
        // Eigenvalues of [[p, q], [r, s]]: (p + s)/2 ± √(((p − s)/2)² + q r).
        let mean = 0.5 * (p + s);
        let h = 0.5 * (p - s);
        let disc = h * h + q * r;
        if disc < 0.0 {
            let im = (-disc).sqrt();
            f(Complex::new(mean, im));
            f(Complex::new(mean, -im));
        } else {
            f(Complex::new(mean + disc.sqrt(), 0.0));
            f(Complex::new(mean - disc.sqrt(), 0.0));
        }
    } else {
        f(Complex::new(p, 0.0));
    }
}

/// The evaluation before issue 16, the reference of [`Transfer`]: A reduced once to
/// Hessenberg form H = Qᵀ A Q (Householder, nalgebra), so H_k(jω) = (Qᵀc_k)ᵀ (jωI − H)⁻¹
/// (Qᵀb) needs one Hessenberg solve (Gaussian elimination with partial pivoting between
/// adjacent rows), O(n²) per frequency. No allocation; tested against a dense complex LU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HessenbergTransfer<const K: usize> {
    /// States used (the leading `n` of the model's, 7 or 8).
    n: usize,
    /// −H, row-major (the real part of jωI − H).
    neg_h: [[f64; STATES]; STATES],
    b: [f64; STATES],
    c: [[f64; STATES]; K],
}

impl<const K: usize> HessenbergTransfer<K> {
    /// c_kᵀ (sI − A)⁻¹ b for each `c_k`, on the leading `n` states (7 or 8) of `a`, `b`, `c`.
    pub fn new(a: &Matrix, b: &Vector, c: [Vector; K], n: usize) -> Self {
        let mut q = [[0.0; STATES]; STATES];
        let mut neg_h = [[0.0; STATES]; STATES];
        if n == STATES {
            let (qm, h) = a.hessenberg().unpack();
            for i in 0..n {
                for j in 0..n {
                    q[i][j] = qm[(i, j)];
                    neg_h[i][j] = -h[(i, j)];
                }
            }
        } else {
            assert_eq!(n, STATES - 1, "a transfer uses 7 or 8 states");
            let (qm, h) = a
                .fixed_view::<7, 7>(0, 0)
                .into_owned()
                .hessenberg()
                .unpack();
            for i in 0..n {
                for j in 0..n {
                    q[i][j] = qm[(i, j)];
                    neg_h[i][j] = -h[(i, j)];
                }
            }
        }
        // Qᵀ v on the leading n states.
        let qt = |v: &Vector| -> [f64; STATES] {
            std::array::from_fn(|j| {
                if j < n {
                    (0..n).map(|i| q[i][j] * v[i]).sum()
                } else {
                    0.0
                }
            })
        };
        Self {
            n,
            neg_h,
            b: qt(b),
            c: c.map(|c| qt(&c)),
        }
    }

    /// H_k(jω) at ω (rad/s); infinite when jω is a pole.
    pub fn eval(&self, w: f64) -> [Complex<f64>; K] {
        let n = self.n;
        // jωI − H in split real/imaginary rows; the right-hand side is real at first.
        let mut re = self.neg_h;
        let mut im = [[0.0; STATES]; STATES];
        for (i, row) in im.iter_mut().enumerate().take(n) {
            row[i] = w;
        }
        let (mut xr, mut xi) = (self.b, [0.0; STATES]);
        let pole = [Complex::new(f64::INFINITY, 0.0); K];
        // Forward elimination: only row k + 1 has an entry below the diagonal of column k.
        for k in 0..n - 1 {
            if re[k + 1][k] * re[k + 1][k] + im[k + 1][k] * im[k + 1][k]
                > re[k][k] * re[k][k] + im[k][k] * im[k][k]
            {
                re.swap(k, k + 1);
                im.swap(k, k + 1);
                xr.swap(k, k + 1);
                xi.swap(k, k + 1);
            }
            let d = re[k][k] * re[k][k] + im[k][k] * im[k][k];
            if d == 0.0 {
                return pole;
            }
            // f = m[k+1][k] / m[k][k]
            let (ar, ai) = (re[k + 1][k], im[k + 1][k]);
            let fr = (ar * re[k][k] + ai * im[k][k]) / d;
            let fi = (ai * re[k][k] - ar * im[k][k]) / d;
            for j in k..n {
                let (vr, vi) = (re[k][j], im[k][j]);
                re[k + 1][j] -= fr * vr - fi * vi;
                im[k + 1][j] -= fr * vi + fi * vr;
            }
            let (vr, vi) = (xr[k], xi[k]);
            xr[k + 1] -= fr * vr - fi * vi;
            xi[k + 1] -= fr * vi + fi * vr;
        }
        for i in (0..n).rev() {
            let (mut ar, mut ai) = (xr[i], xi[i]);
            for j in i + 1..n {
                ar -= re[i][j] * xr[j] - im[i][j] * xi[j];
                ai -= re[i][j] * xi[j] + im[i][j] * xr[j];
            }
            let d = re[i][i] * re[i][i] + im[i][i] * im[i][i];
            if d == 0.0 {
                return pole;
            }
            xr[i] = (ar * re[i][i] + ai * im[i][i]) / d;
            xi[i] = (ai * re[i][i] - ar * im[i][i]) / d;
        }
        self.c.map(|c| {
            let (mut r, mut m) = (0.0, 0.0);
            for i in 0..n {
                r += c[i] * xr[i];
                m += c[i] * xi[i];
            }
            Complex::new(r, m)
        })
    }
}

//! The Schur form block-diagonalised into first- and second-order sections (issue 16,
//! round three; docs/MODEL.md, *Linear model*): the fast evaluation of [`super::Transfer`],
//! with the back-substitution through the Schur form as its fallback.

use super::{STATES, SchurTransfer, block_poles};
use crate::lanes::{F64x4, Real};
use nalgebra::Complex;

/// Largest entry of a coupling X between two diagonal blocks of the Schur form that the
/// block diagonalisation accepts (–; balanced coordinates). Beyond it the two blocks' poles
/// are too close for the similarity [[I, X], [0, I]] to be well conditioned (its condition
/// number is ≈ ‖X‖²) and the transfer keeps the back-substitution through the Schur form.
/// docs/MODEL.md, *Linear model*, has the measurement behind the value.
pub const MAX_COUPLING: f64 = 1e4;

/// One first- or second-order section of a block-diagonalised Schur form: the 1×1 block p
/// (H_k = α_k/(s − p)) or the 2×2 block B (H_k = (α_k s + β_k)/(s² − tr B s + det B)).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section<const K: usize> {
    /// Rows of the block (1 or 2).
    rows: usize,
    /// The block's entries [p, q, r, s] (a 1×1 block uses p): its poles.
    block: [f64; 4],
    /// tr B (the pole p of a 1×1 block).
    tr: f64,
    /// det B (unused for a 1×1 block).
    det: f64,
    /// Residue numerators α_k (s-coefficient) and β_k (constant).
    alpha: [f64; K],
    beta: [f64; K],
}

/// The Schur form block-diagonalised by solving the Sylvester equations between its diagonal
/// blocks (Bavely & Stewart 1979, without reordering): T = S diag(B_i) S⁻¹ with S a product
/// of [[I, X], [0, I]], so H_k(s) = Σ_i (c_k S)_iᵀ (sI − B_i)⁻¹ (S⁻¹ b)_i, a sum of first-
/// and second-order sections: one division per section and frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sections<const K: usize> {
    secs: [Section<K>; STATES],
    n_secs: usize,
}

impl<const K: usize> Sections<K> {
    /// The sections of `s`; `None` when a coupling exceeds [`MAX_COUPLING`] or a Sylvester
    /// equation is singular (two blocks share a pole).
    #[allow(clippy::needless_range_loop)] // blocks of rows and columns of T together
    pub(super) fn of(s: &SchurTransfer<K>) -> Option<Self> {
        // The blocks top down, and T.
        let mut order = [(0_usize, 0_usize, [0.0; 4]); STATES];
        let nb = s.n_blocks;
        for (o, b) in order.iter_mut().zip(s.blocks[..nb].iter().rev()) {
            *o = *b;
        }
        let n = order[nb - 1].0 + order[nb - 1].1;
        let mut t = [[0.0; STATES]; STATES];
        for &(top, rows, [p, q, r, v]) in &order[..nb] {
            t[top][top] = p;
            if rows == 2 {
                t[top][top + 1] = q;
                t[top + 1][top] = r;
                t[top + 1][top + 1] = v;
            }
        }
        for j in 0..n {
            for k in 0..n {
                if s.cols[j][k] != 0.0 {
                    t[k][j] = s.cols[j][k];
                }
            }
        }
        let (mut b, mut c) = (s.b, s.c);
        for i in 0..nb.saturating_sub(1) {
            let (top, rows, _) = order[i];
            let r1 = top + rows;
            // T11 X − X T22 = −T12, one block column of T22 at a time (left to right):
            // T11 X_j − X_j B_j = −T12_j + Σ_{m < j} X_m T22_mj.
            let mut x = [[0.0; STATES]; 2];
            for &(tj, rj, _) in &order[i + 1..nb] {
                let mut m = nalgebra::Matrix4::<f64>::identity();
                let mut v = nalgebra::Vector4::<f64>::zeros();
                for jj in 0..rj {
                    for a in 0..rows {
                        let row = a + rows * jj;
                        let mut rhs = -t[top + a][tj + jj];
                        for mm in r1..tj {
                            rhs += x[a][mm] * t[mm][tj + jj];
                        }
                        v[row] = rhs;
                        for a2 in 0..rows {
                            m[(row, a2 + rows * jj)] = t[top + a][top + a2];
                        }
                        for j2 in 0..rj {
                            let col = a + rows * j2;
                            let e = t[tj + j2][tj + jj];
                            if col == row {
                                m[(row, col)] -= e;
                            } else {
                                m[(row, col)] = -e;
                            }
                        }
                    }
                }
                let y = solve(&m, &v, rows * rj)?;
                for jj in 0..rj {
                    for a in 0..rows {
                        x[a][tj + jj] = y[a + rows * jj];
                    }
                }
            }
            let worst = x[..rows]
                .iter()
                .flat_map(|r| &r[r1..n])
                .fold(0.0_f64, |w, v| {
                    if v.is_finite() {
                        w.max(v.abs())
                    } else {
                        f64::INFINITY
                    }
                });
            if !(worst <= MAX_COUPLING) {
                return None;
            }
            // b₁ ← b₁ − X b₂, c₂ ← c₂ + Xᵀ c₁.
            for a in 0..rows {
                b[top + a] -= (r1..n).map(|j| x[a][j] * b[j]).sum::<f64>();
            }
            for ck in &mut c {
                for j in r1..n {
                    ck[j] += (0..rows).map(|a| x[a][j] * ck[top + a]).sum::<f64>();
                }
            }
        }
        let mut secs = [Section {
            rows: 0,
            block: [0.0; 4],
            tr: 0.0,
            det: 0.0,
            alpha: [0.0; K],
            beta: [0.0; K],
        }; STATES];
        for (sec, &(top, rows, e)) in secs.iter_mut().zip(&order[..nb]) {
            let [p, q, r, v] = e;
            *sec = if rows == 1 {
                Section {
                    rows,
                    block: e,
                    tr: p,
                    det: 0.0,
                    alpha: std::array::from_fn(|k| c[k][top] * b[top]),
                    beta: [0.0; K],
                }
            } else {
                let (b1, b2) = (b[top], b[top + 1]);
                Section {
                    rows,
                    block: e,
                    tr: p + v,
                    det: p * v - q * r,
                    alpha: std::array::from_fn(|k| c[k][top] * b1 + c[k][top + 1] * b2),
                    beta: std::array::from_fn(|k| {
                        let (c1, c2) = (c[k][top], c[k][top + 1]);
                        c1 * (q * b2 - v * b1) + c2 * (r * b1 - p * b2)
                    }),
                }
            };
        }
        let finite = secs[..nb]
            .iter()
            .all(|s| s.alpha.iter().chain(&s.beta).all(|v| v.is_finite()));
        finite.then_some(Self { secs, n_secs: nb })
    }

    pub(super) fn for_each_pole(&self, mut f: impl FnMut(Complex<f64>)) {
        for sec in &self.secs[..self.n_secs] {
            block_poles(sec.rows, sec.block, &mut f);
        }
    }

    /// Σ over the sections, in real arithmetic: a 1×1 section α/(jω − p), a 2×2 one
    /// (β + jωα)/((det − ω²) − jω tr).
    #[inline]
    pub(super) fn eval(&self, w: f64) -> [Complex<f64>; K] {
        self.eval_leading::<K>(w)
    }

    /// [`Sections::eval`] of the leading `N` ≤ `K` outputs only (issue 16, round eleven: a
    /// phase crossing reads the open loop alone): each output's sum is formed by itself, so
    /// these are the bits of the full evaluation's first `N`.
    #[inline]
    pub(super) fn eval_leading<const N: usize>(&self, w: f64) -> [Complex<f64>; N] {
        match self.sums::<f64, N>(w) {
            Some((re, im)) => std::array::from_fn(|k| Complex::new(re[k], im[k])),
            None => [Complex::new(f64::INFINITY, 0.0); N],
        }
    }

    /// [`Sections::eval`] at four frequencies at once, one per lane of [`F64x4`] (issue 16,
    /// round eleven: the `auto` rule's grid): [`Sections::sums`] in lanes, so each lane takes
    /// the scalar evaluation's operations in its order and each result is bitwise
    /// [`Sections::eval`] at its frequency. `None` when a lane meets a pole (a zero
    /// denominator: the scalar evaluation's infinite value).
    #[inline]
    pub(super) fn eval4(&self, w: [f64; 4]) -> Option<[[Complex<f64>; K]; 4]> {
        let (re, im) = self.sums::<F64x4, K>(F64x4::from(w))?;
        let (re, im) = (re.map(F64x4::to_array), im.map(F64x4::to_array));
        Some(std::array::from_fn(|l| {
            std::array::from_fn(|k| Complex::new(re[k][l], im[k][l]))
        }))
    }

    /// The real and imaginary parts of the leading `N` ≤ `K` outputs' sums over the sections
    /// at ω, one frequency per lane of `R` (`f64`: one; [`F64x4`]: four), written once for
    /// [`Sections::eval_leading`] and [`Sections::eval4`] (issue 16, round thirteen; until then
    /// `eval4` was a copy in `wide::f64x4`). IEEE additions, multiplications and divisions
    /// only, no fused or reordered step, so a lane gives the scalar bits. `None` when jω is a
    /// pole in some lane (a zero denominator). Inlined into both callers (their code before
    /// the merge was this body).
    #[allow(clippy::inline_always)]
    #[inline(always)]
    fn sums<R: Real, const N: usize>(&self, w: R) -> Option<([R; N], [R; N])> {
        const { assert!(N <= K) };
        let zero = w.lit(0.0);
        let one = w.lit(1.0);
        let w2 = w * w;
        let neg_w = -w;
        // A denominator is a sum of two squares: +0, positive, +∞ or NaN, never −0 or
        // negative, so `≤ 0` is `= 0` (one compare, as `== 0.0`).
        let at_pole = |den: R| R::any(den.le(zero));
        let (mut re, mut im) = ([zero; N], [zero; N]);
        for sec in &self.secs[..self.n_secs] {
            if sec.rows == 1 {
                let p = w.lit(sec.tr);
                let den = p * p + w2;
                if at_pole(den) {
                    return None;
                }
                let inv = one / den;
                let (fr, fi) = (-p * inv, neg_w * inv);
                for k in 0..N {
                    let a = w.lit(sec.alpha[k]);
                    re[k] = re[k] + a * fr;
                    im[k] = im[k] + a * fi;
                }
            } else {
                let dr = w.lit(sec.det) - w2;
                let wt = w * w.lit(sec.tr);
                let den = dr * dr + wt * wt;
                if at_pole(den) {
                    return None;
                }
                let inv = one / den;
                let (dr, wt) = (dr * inv, wt * inv);
                for k in 0..N {
                    let (a, b) = (w * w.lit(sec.alpha[k]), w.lit(sec.beta[k]));
                    re[k] = re[k] + (b * dr - a * wt);
                    im[k] = im[k] + (a * dr + b * wt);
                }
            }
        }
        Some((re, im))
    }
}

/// The solution of the Sylvester equations' Kronecker system `m` y = `v` of `unknowns` (1, 2
/// or 4) unknowns, `m` padded with the identity beyond them: nalgebra's full-pivoting LU of
/// the padded 4×4 (`None` when singular), except for one unknown, where that LU's result is
/// v₀/m₀₀ bit for bit and the division is taken instead (issue 16, round eleven: about half
/// of the systems on quick.toml, ≈ 900 instructions each for the LU and its solve). Why bitwise: the padding's pivots (ones) have zero
/// multipliers and zero off-diagonal entries, so each of their elimination and substitution
/// steps adds a signed zero to the real entry and to its right-hand side, which leaves a
/// nonzero value unchanged; the real unknown is then the upper solve's b/diag. A zero or
/// non-finite right-hand side (where a signed zero could differ) and a non-finite entry
/// keep the LU.
fn solve(
    m: &nalgebra::Matrix4<f64>,
    v: &nalgebra::Vector4<f64>,
    unknowns: usize,
) -> Option<nalgebra::Vector4<f64>> {
    let (m0, v0) = (m[(0, 0)], v[0]);
    if unknowns == 1 && v0 != 0.0 && v0.is_finite() && m0.is_finite() {
        // The padded LU's last pivot is this entry: zero → not invertible.
        return (m0 != 0.0).then(|| nalgebra::Vector4::new(v0 / m0, 0.0, 0.0, 0.0));
    }
    m.full_piv_lu().solve(v)
}

#[cfg(test)]
mod tests {
    use super::super::super::tests::random_designs;
    use super::super::super::{DELTA, Linear, THETA, Vector};
    use super::super::SchurTransfer;
    use super::*;
    use crate::params::Mode;
    use crate::plant::{Gains, Partner, Plant};

    /// The sections against the back-substitution through the same Schur form (the path
    /// they replace, `SchurTransfer::eval`), on 100 random designs × 3 modes, the open loop
    /// of the auto rule (unit position gain) and the closed loop at the auto gains, on 400
    /// log-spaced frequencies over 10 … 1e5 rad/s plus each lightly damped pole. Error
    /// relative to |H|, or to 1e-4 of the transfer's peak where smaller (as the dense-LU
    /// test in `plant::linear`). The similarity's condition number is ≈ (1 + ‖X‖)², so the
    /// error is bounded by ≈ ε (1 + max‖X‖)² ≈ 2e-8 at [`MAX_COUPLING`]; tolerance 1e-9,
    /// measured 2.5e-12 (most couplings are ≤ 10, docs/MODEL.md). At least 95 % of the
    /// transfers must be in sections (measured 99.x %).
    #[test]
    fn sections_equal_the_back_substitution() {
        const FLOOR: f64 = 1e-4;
        const TOL: f64 = 1e-9;
        let (mut worst, mut used, mut all) = (0.0_f64, 0_usize, 0_usize);
        for (spec, sizing) in random_designs(100, 7) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let g = crate::scenario::resolve_gains(&spec, &sizing, mode, None).unwrap();
                let unit = Gains {
                    kp_position: 1.0,
                    ..g
                };
                for (gains, open) in [(unit, true), (g, false)] {
                    let p = Plant::new(&spec, &sizing, gains, 4e-5, 0.5).unwrap();
                    let lin = Linear::new(&p, partner);
                    let n = lin.dynamic_states();
                    let a_ol = lin.open_loop_matrix();
                    let mut c_theta = Vector::zeros();
                    c_theta[THETA] = 1.0;
                    let mut c_delta = Vector::zeros();
                    c_delta[DELTA] = lin.theta_per_delta;
                    let (a, c) = if open {
                        (a_ol, [c_theta, c_delta])
                    } else {
                        (lin.a, [c_delta, c_theta])
                    };
                    let s = SchurTransfer::new(&a, &lin.b, &c, n).unwrap();
                    all += 1;
                    let Some(d) = Sections::of(&s) else { continue };
                    used += 1;
                    let mut ws: Vec<f64> = (0..400)
                        .map(|i| 10.0 * 1e4_f64.powf(f64::from(i) / 399.0))
                        .collect();
                    d.for_each_pole(|l| {
                        if l.im > 10.0 && -l.re < 0.3 * l.norm() {
                            ws.push(l.im);
                        }
                    });
                    let vals: Vec<_> = ws.iter().map(|&w| (s.eval(w), d.eval(w))).collect();
                    for k in 0..2 {
                        let peak = vals.iter().fold(0.0_f64, |m, v| m.max(v.0[k].norm()));
                        for (v, w) in vals.iter().zip(&ws) {
                            let e = (v.0[k] - v.1[k]).norm() / v.0[k].norm().max(FLOOR * peak);
                            worst = worst.max(e);
                            assert!(e <= TOL, "{mode:?} ω {w}: {} vs {}", v.0[k], v.1[k]);
                        }
                    }
                }
            }
        }
        eprintln!("worst difference {worst:.2e}; {used} of {all} transfers in sections");
        assert!(used * 100 >= 95 * all, "{used} of {all}");
    }

    /// SplitMix64 → [0, 1), deterministic.
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Issue 16, round eleven: the one-unknown Sylvester system solved by division is bitwise
    /// nalgebra's full-pivoting LU of the identity-padded 4×4 it replaces (the solution and
    /// `None` when singular), on 200 000 random (m₀₀, v₀) of either sign over 1e-12 … 1e12
    /// (pivots below, at and above the padding's ones), exact ±1, ±0 and a zero right-hand
    /// side (which keeps the LU). Exact equality: the claim is bit for bit.
    #[test]
    fn one_unknown_is_the_padded_lu_bitwise() {
        let mut u = uniform(42);
        let mut cases: Vec<(f64, f64)> = (0..200_000)
            .map(|_| {
                let sign = |u: f64| if u < 0.5 { -1.0 } else { 1.0 };
                let m = sign(u()) * 10f64.powf(24.0 * u() - 12.0);
                let v = sign(u()) * 10f64.powf(24.0 * u() - 12.0);
                (m, v)
            })
            .collect();
        for m in [1.0, -1.0, 0.0, -0.0, 0.5, 2.0] {
            for v in [1.0, -3.5, 0.0, -0.0, 1e-300, 7e300] {
                cases.push((m, v));
            }
        }
        for (m0, v0) in cases {
            let mut m = nalgebra::Matrix4::<f64>::identity();
            m[(0, 0)] = m0;
            let v = nalgebra::Vector4::new(v0, 0.0, 0.0, 0.0);
            let lu = m.full_piv_lu().solve(&v).map(|y| y[0].to_bits());
            let got = solve(&m, &v, 1).map(|y| y[0].to_bits());
            assert_eq!(got, lu, "m {m0:e} v {v0:e}");
        }
    }

    /// Issue 16, round eleven: four frequencies at once (`eval4`, one per SIMD lane) are
    /// bitwise four scalar evaluations, and the first output alone (`eval_first`) the first
    /// of the full evaluation, on 100 random designs × 3 modes, the rule's open loop
    /// (two outputs) and the closed loop (one) at the auto gains, at 200 random quadruples of
    /// frequencies over 1 … 1e6 rad/s and at ω = 0 in one lane (the pole test). Exact.
    #[test]
    fn four_lanes_are_four_scalar_evaluations_bitwise() {
        let mut u = uniform(3);
        let bits = |h: &[Complex<f64>]| -> Vec<u64> {
            h.iter()
                .flat_map(|z| [z.re.to_bits(), z.im.to_bits()])
                .collect()
        };
        let mut in_sections = 0;
        for (spec, sizing) in random_designs(100, 19) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let g = crate::scenario::resolve_gains(&spec, &sizing, mode, None).unwrap();
                let p = Plant::new(&spec, &sizing, g, 4e-5, 0.5).unwrap();
                let lin = Linear::new(&p, partner);
                let unit = Plant {
                    gains: Gains {
                        kp_position: 1.0,
                        ..g
                    },
                    ..p
                };
                let open = Linear::new(&unit, partner).open_loop();
                let closed = lin.closed_loop();
                for q in 0..=200 {
                    let mut w: [f64; 4] = std::array::from_fn(|_| 10f64.powf(6.0 * u()));
                    if q == 200 {
                        w[2] = 0.0;
                    }
                    let four = open.eval4(w);
                    let one = closed.eval4(w);
                    for l in 0..4 {
                        assert_eq!(bits(&four[l]), bits(&open.eval(w[l])), "{mode:?} ω {w:?}");
                        assert_eq!(bits(&one[l]), bits(&closed.eval(w[l])), "{mode:?} ω {w:?}");
                        assert_eq!(
                            bits(&[open.eval_first(w[l])]),
                            bits(&open.eval(w[l])[..1]),
                            "{mode:?} ω {}",
                            w[l]
                        );
                    }
                    in_sections +=
                        usize::from(open.is_sections()) + usize::from(closed.is_sections());
                }
            }
        }
        assert!(
            in_sections > 100_000,
            "{in_sections} quadruples in sections"
        );
    }
}

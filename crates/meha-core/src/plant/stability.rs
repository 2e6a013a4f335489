//! Largest stable step: the fastest eigenvalue of the plant linearised at neutral
//! ([`super::linear`]), and a certified upper bound of it that decides without the
//! eigenvalues whether the limit binds a step ([`limit_at_least`]; issue 16, round twelve).

use super::linear::Linear;
use super::{Partner, Plant};

/// Magnitude of the fastest eigenvalue (1/s) of the closed loop linearised at neutral, rest,
/// without friction (a constant force in slip) and with the current quasi-static (the
/// electrical pole is integrated exactly and excluded); see [`Linear`].
pub fn fastest_eigenvalue(p: &Plant, partner: Partner) -> f64 {
    let mut fastest = 0.0_f64;
    Linear::new(p, partner).for_each_eigenvalue(|l| fastest = fastest.max(l.norm()));
    fastest
}

/// Largest stable step (s) of the semi-implicit Euler scheme: 2/|λ|max (explicit Euler on a
/// real mode and symplectic Euler on an oscillatory one are both stable below it).
pub fn step_limit(p: &Plant, partner: Partner) -> (f64, f64) {
    let l = fastest_eigenvalue(p, partner);
    (2.0 / l, l)
}

/// Relative margin (–) by which `radius_bound`'s bound of the exact spectral radius is
/// raised before it is compared with [`fastest_eigenvalue`]: the eigenvalues are computed
/// (nalgebra's real Schur form of the unbalanced matrix), not exact. Measured on 400 random
/// designs and the prototype × 3 modes × two gain sets
/// (`tests::the_bound_holds_on_random_and_example_designs`), the computed |λ|max of A and
/// that of the exactly scaled B (the same eigenvalues) differ by ≤ 5e-9 relative but for one
/// matrix at 1.03e-7 (a near-double eigenvalue, whose computed value moves as √ε); the
/// bound's own rounding is covered separately, rigorously. 1e-3 is 10⁴ times the worst
/// seen, and costs the shortcut only the designs within 0.1 % of a cap.
pub const SCHUR_MARGIN: f64 = 1e-3;

/// Largest number of squarings of [`radius_bound`] (k = 2⁶ = 64: the bound is then within
/// 7 % of |λ|max on `examples/quick.toml`'s designs, 5 % median).
const MAX_SQUARINGS: u32 = 6;

/// Whether `safety × step_limit(p, partner).0 >= cap` — in floating point, as the step
/// choice min(cap, safety × limit) computes it — is certain without the eigenvalue problem
/// (issue 16, round twelve): [`certifies`] of [`fastest_eigenvalue_bound`]. `false` says
/// nothing: compute [`step_limit`].
pub fn limit_at_least(p: &Plant, partner: Partner, safety: f64, cap: f64) -> bool {
    certifies(
        fastest_eigenvalue_bound(p, partner, safety, cap),
        safety,
        cap,
    )
}

/// Whether the bound `rho` ≥ the computed |λ|max ([`fastest_eigenvalue_bound`]) proves
/// `safety * step_limit(..).0 >= cap`: `safety * (2.0 / ρ̄) >= cap` with ρ̄ = `rho` raised
/// by [`SCHUR_MARGIN`]. Division and multiplication by a positive number are monotone in
/// floating point, so |λ|max ≤ ρ̄ makes the exact limit's product at least as large: the
/// step min(cap, safety × limit) is `cap`, bit for bit the exact path's (a NaN `rho`
/// certifies nothing).
pub fn certifies(rho: f64, safety: f64, cap: f64) -> bool {
    let r = rho * (1.0 + SCHUR_MARGIN);
    safety * (2.0 / r) >= cap
}

/// A certified upper bound (1/s) of [`fastest_eigenvalue`] without the eigenvalue problem:
/// the least of `radius_bound`'s bounds of the closed loop's spectral radius, squaring
/// until one [`certifies`] `safety`, `cap` (or that looks out of reach); ∞ where none can be
/// formed. Holds for the exact radius rigorously; for the computed one with
/// [`SCHUR_MARGIN`], which [`certifies`] applies.
#[inline(never)] // its own entry in profiles
pub fn fastest_eigenvalue_bound(p: &Plant, partner: Partner, safety: f64, cap: f64) -> f64 {
    let a = padded(&Linear::new(p, partner));
    let accept = |rho: f64| certifies(rho, safety, cap);
    // The step is cap when the radius is below 2 safety / cap: hopeless above ≈ 3 % over it
    // (`radius_bound` stops early there; a heuristic of cost only).
    let target = 2.0 * safety / cap;
    // With AVX2 (`pulp::x86::V3`, detected at run time as the lanes' kernel is) the 8-wide
    // rows are two 4-wide vectors (issue 16, round thirteen); the same operations otherwise
    // (mul and add, never contracted): the bound's rounding analysis holds for any order.
    #[cfg(target_arch = "x86_64")]
    if let Some(v3) = pulp::x86::V3::try_new() {
        return v3.vectorize(
            #[inline(always)]
            || radius_bound(&a, target, accept),
        );
    }
    radius_bound(&a, target, accept)
}

/// The matrix [`radius_bound`] bounds: the closed loop's A (7 states, or 8 with a position
/// integrator; see [`Linear`]) in an 8×8 array, a 7-state A padded with a zero row and
/// column — the spectrum gains a 0 and every power's ∞-norm is unchanged, so ρ and the
/// bounds are those of the 7×7 — so that each row is whole vectors (issue 16, round
/// thirteen).
fn padded(lin: &Linear) -> [[f64; 8]; 8] {
    let n = if lin.position_integrator { 8 } else { 7 };
    std::array::from_fn(|i| {
        std::array::from_fn(|j| if i < n && j < n { lin.a[(i, j)] } else { 0.0 })
    })
}

/// Unit roundoff of f64 (2⁻⁵³).
const U: f64 = f64::EPSILON / 2.0;

/// ∞-norm (largest absolute row sum) of `s` as computed. A sum of N nonnegative terms is
/// within γ_N = N u/(1 − N u) of its computed value (Higham 2002, eq. 3.5 / Lemma 3.1), so
/// the exact norm ≤ computed × (1 + 2 γ_N) in any order of summation: [`radius_bound`] raises
/// it so. Each row is summed in four interleaved partial sums (4-wide vectors; issue 16,
/// round thirteen).
#[allow(clippy::inline_always)]
#[inline(always)] // compiled into `radius_bound` with its instruction set
fn norm_inf<const N: usize>(s: &[[f64; N]; N]) -> f64 {
    let mut m = 0.0_f64;
    for row in s {
        let mut acc = [0.0_f64; 4];
        for (j, v) in row.iter().enumerate() {
            acc[j % 4] += v.abs();
        }
        m = m.max((acc[0] + acc[2]) + (acc[1] + acc[3]));
    }
    m
}

/// Absolute slack for underflowed products in a normalised square (≫ N² × 2⁻¹⁰⁷⁴).
const TINY: f64 = 1e-300;

/// 2^e as an f64 (e in the normal range).
fn pow2(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// The binary exponent of a positive normal `x` (x ∈ [2^e, 2^(e+1))).
fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023
}

/// The binary exponents e of D = diag(2^eᵢ) of [`radius_bound`]: the Perron vector of |A| + I
/// after eight power steps (its largest entry 1), each entry rounded down to a power of two;
/// `None` where the power steps fail or an entry is not normal. So eᵢ ∈ [−1022, 0] and
/// 2^(eⱼ − eᵢ) is a normal number.
#[allow(clippy::needless_range_loop, clippy::inline_always)] // index loops over rows and columns
#[inline(always)] // compiled into `radius_bound` with its instruction set
fn perron_exponents<const N: usize>(a: &[[f64; N]; N]) -> Option<[i32; N]> {
    // Power steps on |A| + I (the identity keeps every entry positive), y = x + |A| x
    // summed column by column over |A|ᵀ (a whole row of y per column: vectors).
    let at: [[f64; N]; N] = std::array::from_fn(|j| std::array::from_fn(|i| a[i][j].abs()));
    let mut x = [1.0_f64; N];
    for _ in 0..8 {
        let mut y = x;
        for j in 0..N {
            for i in 0..N {
                y[i] += at[j][i] * x[j];
            }
        }
        let top = y.iter().fold(0.0_f64, |m, &t| m.max(t));
        if !(top.is_finite() && top > 0.0) {
            return None;
        }
        for i in 0..N {
            x[i] = y[i] / top;
        }
    }
    let mut e = [0_i32; N];
    for i in 0..N {
        if !(x[i].is_normal()) {
            return None;
        }
        e[i] = exponent(x[i]);
    }
    Some(e)
}

/// B = D⁻¹AD of [`radius_bound`] (D of [`perron_exponents`]: B is A scaled exactly); `None`
/// where an entry of B would be subnormal or not finite (inexact), or D cannot be formed.
/// A product v × 2^k (2^k normal) is exact unless it overflows or falls below the normal
/// range, so an entry is exact where it is normal or v = 0 (issue 16, round thirteen:
/// branch-free, instead of scaling each entry back; `tests::the_scaling_is_exact`).
#[allow(
    clippy::needless_range_loop, // index loops over rows and columns
    clippy::inline_always,
    clippy::needless_bitwise_bool // branch-free on purpose
)]
#[inline(always)] // compiled into `radius_bound` with its instruction set
fn scaled<const N: usize>(a: &[[f64; N]; N]) -> Option<[[f64; N]; N]> {
    let e = perron_exponents(a)?;
    let mut s = [[0.0_f64; N]; N];
    let mut exact = true;
    for i in 0..N {
        for j in 0..N {
            let v = a[i][j];
            let w = v * pow2(e[j] - e[i]);
            let m = w.abs();
            // Non-short-circuit `|`: no branch per entry (a NaN is in no range).
            exact &= (f64::MIN_POSITIVE..=f64::MAX).contains(&m) | (v == 0.0);
            s[i][j] = w;
        }
    }
    exact.then_some(s)
}

/// A certified upper bound of the spectral radius ρ(A) of the N×N `a`: the least of the
/// bounds below, each offered to `accept` as it improves, until it takes one or they are
/// exhausted (∞ where none can be formed):
/// ρ(A) = ρ(B) ≤ ‖B^k‖^{1/k} for B = D⁻¹AD, any diagonal D and any induced norm (Horn &
/// Johnson 2013, Thm. 5.6.9, Cor. 5.6.14), here the ∞-norm and k = 2, 4, …, 2^[`MAX_SQUARINGS`]
/// by repeated squaring. D is the Perron vector of |A| + I after eight power steps, each entry
/// rounded to a power of two, so B is A scaled exactly (no rounding; a B entry that would be
/// subnormal or not finite gives up). Each square is normalised by a power of two (exact)
/// and its rounding is bounded rigorously: with S_k the computed and T_k the exact (equally
/// scaled) power, Δ_k = S_k − T_k, fl(S²) = S² + E, |E| ≤ γ_N |S|² (Higham 2002, eq. 3.13),
/// ‖ |S|² ‖∞ ≤ ‖S‖∞², so ‖Δ_{k+1}‖ ≤ (2‖S_k‖‖Δ_k‖ + ‖Δ_k‖² + γ_N ‖S_k‖²)/σ_k (σ_k the
/// normalisation) and ρ(A)^{2^k} ≤ (‖S_k‖ + ‖Δ_k‖) × 2^{E_k}; the recurrence's own
/// rounding and `powf`'s are covered by raising each term by 1e-12 (≫ their few ulps).
/// `target`: the radius the caller needs a bound below; from k = 16 on, where the bounds
/// converge as C^{1/k} (`b_{2k}² / b_k` estimates ρ within ≈ 1 %), the squaring stops once
/// that estimate is 3 % above it (cost only: a bound is never wrong for stopping).
#[allow(clippy::needless_range_loop, clippy::inline_always)] // index loops over the square's rows and columns
#[inline(always)] // compiled into `fastest_eigenvalue_bound`'s instruction set
fn radius_bound<const N: usize>(
    a: &[[f64; N]; N],
    target: f64,
    accept: impl Fn(f64) -> bool,
) -> f64 {
    let Some(mut s) = scaled(a) else {
        return f64::INFINITY;
    };
    let gamma = N as f64 * U / (1.0 - N as f64 * U);
    let up = 1.0 + 1e-12;
    let norm_up = |s: &[[f64; N]; N]| norm_inf(s) * (1.0 + 2.0 * gamma) * up;
    let mut n = norm_up(&s);
    if n == 0.0 {
        return 0.0;
    }
    if !n.is_finite() {
        return f64::INFINITY;
    }
    // S is the exact power's 2^{-scale}: normalise S to norm ≈ 1 first.
    let sh = exponent(n);
    if sh.abs() > 1000 {
        return f64::INFINITY; // 2^{-sh} not a normal number
    }
    for row in &mut s {
        for v in row.iter_mut() {
            *v *= pow2(-sh);
        }
    }
    let mut scale = f64::from(sh); // log2 of the factor S carries, for k = 1
    n *= pow2(-sh);
    let mut d = 0.0_f64; // bound of ‖Δ‖ (same scale as S)
    let mut k = 1.0_f64;
    let mut previous = f64::INFINITY; // the bound at k/2
    let mut least = f64::INFINITY;
    for m in 1..=MAX_SQUARINGS {
        let mut c = [[0.0_f64; N]; N];
        for i in 0..N {
            for q in 0..N {
                let l = s[i][q];
                for j in 0..N {
                    c[i][j] += l * s[q][j];
                }
            }
        }
        // TINY: products that underflow (|S| ≤ 1 entries; each error < 2⁻¹⁰⁷⁴).
        let dc = (2.0 * n * d + d * d + gamma * n * n + TINY) * up;
        let nc = norm_up(&c);
        if !(nc.is_finite() && nc > 0.0) {
            // Underflow to zero is a radius ≈ 0, but not certified here.
            return least;
        }
        // Normal, not subnormal: the power-of-two scaling below is then exact but for
        // entries that fall subnormal (TINY).
        let sh = exponent(nc);
        let f = pow2(-sh);
        for row in &mut c {
            for v in row.iter_mut() {
                *v *= f;
            }
        }
        s = c;
        n = nc * f;
        // Exact unless an entry falls subnormal (|c| < 2⁻¹⁰²² ≪ ‖c‖ ≈ 1): ≤ 2⁻¹⁰⁷⁵ each.
        d = dc * f + TINY;
        scale = 2.0 * scale + f64::from(sh);
        k *= 2.0;
        // ρ ≤ ((n + d) 2^scale)^{1/k}
        let bound = ((n + d) * up).log2().mul_add(1.0 / k, scale / k).exp2() * up;
        least = least.min(bound);
        if accept(least) || (m >= 4 && bound * bound / previous > 1.03 * target) {
            return least;
        }
        previous = bound;
    }
    least
}

#[cfg(test)]
mod tests;

use super::*;
use crate::params::Mode;
use crate::plant::Gains;
use crate::plant::linear::tests::random_designs;
use crate::scenario::run::{DT_MAX, DT_SAFETY};
use nalgebra::DMatrix;
use std::cell::RefCell;

/// The linearised plants the tests sweep: `n` random designs (the example grids' axes) and
/// the prototype, in each mode, at the auto gains and at 3× the auto position gain with a
/// position integrator (8 states) — with its linearisation.
fn plants(n: usize, seed: u64) -> Vec<(Plant, Partner, Linear)> {
    let mut designs = random_designs(n, seed);
    let spec = crate::Spec::prototype();
    let sizing = crate::size(&spec).unwrap();
    designs.push((spec, sizing));
    let mut out = Vec::new();
    for (spec, sizing) in &designs {
        for mode in Mode::ALL {
            let partner = Partner::of(mode);
            let g = crate::scenario::resolve_gains(spec, sizing, mode, None).unwrap();
            let hot = Gains {
                kp_position: 3.0 * g.kp_position,
                ki_position: 2.0 * g.kp_position,
                ..g
            };
            for gains in [g, hot] {
                let p = Plant::new(spec, sizing, gains, DT_MAX, 0.62).unwrap();
                out.push((p, partner, Linear::new(&p, partner)));
            }
        }
    }
    out
}

/// Every bound [`radius_bound`] offers (k = 2 … 64, no early stop) and the |λ|max of the
/// exactly scaled matrix B, by nalgebra's eigenvalues.
fn bounds_of<const N: usize>(a: &[[f64; N]; N]) -> (Vec<f64>, f64) {
    let seen = RefCell::new(Vec::new());
    let least = radius_bound(a, f64::INFINITY, |b| {
        seen.borrow_mut().push(b);
        false
    });
    let min = seen.borrow().iter().fold(f64::INFINITY, |m, b| m.min(*b));
    assert_eq!(least.to_bits(), min.to_bits());
    let b = scaled(a).expect("scalable");
    let m = DMatrix::<f64>::from_fn(N, N, |i, j| b[i][j]);
    let radius = m
        .complex_eigenvalues()
        .iter()
        .fold(0.0_f64, |r, l| r.max(l.norm()));
    (seen.into_inner(), radius)
}

fn bounds(lin: &Linear) -> (Vec<f64>, f64) {
    bounds_of(&padded(lin))
}

/// The certified bound is an upper bound of the computed |λ|max on 400 random designs and
/// the prototype × 3 modes × two gain sets (2 406 matrices, 7 and 8 states): every one of
/// the six bounds (k = 2 … 64) ≥ `fastest_eigenvalue`, without [`SCHUR_MARGIN`] (the
/// theorem holds for the exact radius; the margin is for the computed one). The margin's
/// claim: the computed |λ|max of the unbalanced A and of the exactly scaled B (the same
/// eigenvalues) differ by ≤ 1e-8 relative, ≥ 100 × below the margin (measured ≈ 1e-13). And
/// the bound is useful: at k = 64 within 15 % of |λ|max (measured ≤ 7 % on quick.toml's
/// designs), so that the designs with |λ|max below ≈ 0.87 × a cap's radius get the cap
/// without the eigenvalues.
#[test]
fn the_bound_holds_on_random_and_example_designs() {
    let (mut worst_gap, mut worst_tight, mut least) = (0.0_f64, 0.0_f64, f64::INFINITY);
    for (p, partner, lin) in plants(400, 12) {
        let exact = fastest_eigenvalue(&p, partner);
        assert!(exact.is_finite() && exact > 0.0, "{exact}");
        let (seen, radius_b) = bounds(&lin);
        assert_eq!(seen.len(), MAX_SQUARINGS as usize);
        for (m, b) in seen.iter().enumerate() {
            assert!(*b >= exact, "k = 2^{}: bound {b} < |λ|max {exact}", m + 1);
            least = least.min(b / exact);
        }
        let gap = (radius_b - exact).abs() / exact;
        if gap > worst_gap {
            eprintln!(
                "gap {gap:.2e}: {radius_b} vs {exact}, {partner:?} {:?}",
                p.gains
            );
        }
        worst_gap = worst_gap.max(gap);
        let tight = seen[seen.len() - 1] / exact;
        worst_tight = worst_tight.max(tight);
        assert!(tight <= 1.15, "{tight}");
    }
    eprintln!(
        "least bound / |λ|max {least:.6}, at k = 64 at most {worst_tight:.4}; \
         computed |λ|max of A vs B: {worst_gap:.2e}"
    );
    assert!(worst_gap <= SCHUR_MARGIN / 100.0, "{worst_gap}");
}

/// Where [`limit_at_least`] certifies, the step min(cap, safety × limit) of the exact limit
/// is the cap bit for bit, for every (safety, cap) a run asks (the tracking run's default,
/// the ±4° and ±20° searches' window and transient, their scouts', an explicit step of 1e-4
/// s against the limit, and a cap a certification must refuse: 0.1 × the limit of 1e-3 s is
/// below 2e-4 s for |λ|max above 1000 /s) on 400 random designs × 3 modes × two gain sets.
/// Exact (bits). And the shortcut is taken: ≥ 80 % of the tracking caps certified (measured
/// 98 % of those at the cap on quick.toml).
#[test]
fn a_certified_step_is_the_exact_step_bitwise() {
    let caps = [
        (DT_SAFETY, DT_MAX),
        (0.1, 2e-4),
        (0.15, 3e-4),
        (0.1, 3e-4),
        (0.15, 4e-4),
        (0.3, 6e-4),
        (0.45, 6e-4),
        (0.3, 1e-3),
        (0.45, 1e-3),
        (1.0, 1e-4),
        (f64::INFINITY, 4e-4),
    ];
    let (mut certified, mut at_cap, mut tracking) = ([0_usize; 11], [0_usize; 11], 0_usize);
    let all = plants(400, 77);
    for (p, partner, _) in &all {
        let (limit, _) = step_limit(p, *partner);
        for (i, &(safety, cap)) in caps.iter().enumerate() {
            let exact = cap.min(safety * limit);
            at_cap[i] += usize::from(exact.to_bits() == cap.to_bits());
            if limit_at_least(p, *partner, safety, cap) {
                certified[i] += 1;
                assert_eq!(
                    exact.to_bits(),
                    cap.to_bits(),
                    "{safety} × {limit} vs {cap}"
                );
            }
        }
        tracking += usize::from(DT_SAFETY * limit >= DT_MAX);
    }
    eprintln!(
        "certified {certified:?} of at the cap {at_cap:?} ({} plants)",
        all.len()
    );
    assert!(
        tracking > 0 && certified[0] * 10 >= tracking * 8,
        "{certified:?} {tracking}"
    );
}

/// `scaled`'s shortcut (an entry v × 2^(eⱼ − eᵢ) is exact where it is normal or v = 0) is
/// exact: on the 2 406 matrices of [`the_bound_holds_on_random_and_example_designs`]'s sweep,
/// every entry of B scaled back by 2^(eᵢ − eⱼ) is A's entry bit for bit (the check the
/// shortcut replaced), and a matrix whose scaling must underflow an entry is refused
/// (`None`): a 1e300 coupling makes D span ≈ 2^-1000 (x₂ ≈ 1e-300 beside x₀ = 1), so a
/// 1e-30 entry a₀₂ scales to ≈ 1e-330, subnormal; as are a NaN and an ∞ entry.
#[test]
fn the_scaling_is_exact() {
    let mut checked = 0_usize;
    for (_, _, lin) in plants(400, 12) {
        let a = padded(&lin);
        let e = perron_exponents(&a).expect("D");
        let b = scaled(&a).expect("scalable");
        for i in 0..8 {
            for j in 0..8 {
                let back = b[i][j] * pow2(e[i] - e[j]);
                assert_eq!(back.to_bits(), a[i][j].to_bits(), "({i}, {j})");
                checked += usize::from(a[i][j] != 0.0);
            }
        }
    }
    assert!(checked > 2406 * 20, "{checked}");
    let mut a = [[0.0_f64; 8]; 8];
    for (i, row) in a.iter_mut().enumerate() {
        row[i] = -1.0;
    }
    a[0][1] = 1e300;
    a[1][0] = 1e-300;
    let e = perron_exponents(&a).expect("D");
    assert!(e[0] == 0 && e[2] < -990, "{e:?}");
    assert!(
        scaled(&a).is_some(),
        "the same D without the small entry is exact"
    );
    a[0][2] = 1e-30;
    assert!(scaled(&a).is_none());
    for bad in [f64::NAN, f64::INFINITY] {
        let mut c = [[0.0_f64; 8]; 8];
        c[2][3] = bad;
        assert!(scaled(&c).is_none());
    }
}

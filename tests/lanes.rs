//! Issue 6 guard: the lockstep lanes (`scenario::tracking_many`) give every job bitwise the
//! result of the scalar `tracking`, on 1,000 random designs over the example grid's axes
//! (and beyond them, so that infeasible and diverging designs exercise the error paths), with
//! every lane implementation: AVX-512 (8 lanes), AVX2 (4) and portable (4), as far as the CPU
//! has them (a kernel the CPU lacks falls back to the next one). Issue 11: the same for any
//! crest-started sines (`scenario::simulate_many`): a design's frequencies side by side and
//! many designs at one frequency, lanes of different lengths in one group.
//!
//! Tolerance: none. Each lane executes the same IEEE-754 operations in the same order as the
//! scalar step (`meha_core::lanes`; the fused multiply–adds correctly rounded in every lane
//! type, as the scalar `f64::mul_add`), so any difference is a bug, not rounding.

use meha_core::params::Mode;
use meha_core::scenario::{
    LaneKernel, Metrics, Run, response, simulate, simulate_many_with, tracking, tracking_many_with,
};
use meha_core::sizing::size_unchecked;
use meha_core::{SimError, Sizing, Spec};
use proptest::prelude::*;

/// Every field of the metrics as bits (NaN-safe, signed-zero exact).
fn bits(m: &Metrics) -> Vec<u64> {
    let v = serde_json::to_value(m).expect("metrics serialise");
    v.as_object()
        .expect("an object")
        .values()
        .map(|x| x.as_f64().map_or(u64::MAX, f64::to_bits))
        .collect()
}

fn same(a: &Result<Metrics, SimError>, b: &Result<Metrics, SimError>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => bits(a) == bits(b),
        (Err(a), Err(b)) => format!("{a:?}") == format!("{b:?}"),
        _ => false,
    }
}

fn design() -> impl Strategy<Value = (Spec, Mode)> {
    (
        0.3..2.5_f64,   // lead_mm
        0.8..3.5_f64,   // gear_ratio
        4.5..9.0_f64,   // output_piston_mm
        0.3..0.6_f64,   // shaft / piston
        15.0..40.0_f64, // lever_mm
        0.0..0.03_f64,  // load inertia kg·m²
        10.0..60.0_f64, // amplitude_deg: large ones leave the lever range or the chambers
        prop_oneof![
            Just(None),
            Just(Some(5e-5)),
            Just(Some(1e-4)),
            Just(Some(2e-4))
        ], // [simulation] dt_s
        prop_oneof![
            Just(Mode::Single),
            Just(Mode::ActiveActive),
            Just(Mode::ActiveDamped)
        ],
    )
        .prop_map(
            |(lead, gear, piston, shaft, lever, inertia, amplitude, dt, mode)| {
                let mut s = Spec::prototype();
                s.design.lead_mm = lead;
                s.design.gear_ratio = gear;
                s.design.output_piston_mm = piston;
                s.design.shaft_mm = piston * shaft;
                s.design.lever_mm = lever;
                s.load.inertia_kg_m2 = inertia;
                s.requirement.amplitude_deg = amplitude;
                s.simulation.dt_s = dt;
                (s, mode)
            },
        )
}

proptest! {
    // 4 cases × 250 designs = 1,000 designs per run, each batch grouped into lanes.
    #![proptest_config(ProptestConfig { cases: 4, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn lanes_equal_the_scalar_path_bitwise(designs in prop::collection::vec(design(), 250)) {
        let sized: Vec<(Spec, Sizing, Mode)> = designs
            .into_iter()
            .map(|(s, m)| {
                let z = size_unchecked(&s);
                (s, z, m)
            })
            .collect();
        let jobs: Vec<(&Spec, &Sizing, Mode)> = sized.iter().map(|(s, z, m)| (s, z, *m)).collect();
        let auto = tracking_many_with(&jobs, LaneKernel::Auto);
        let avx2 = tracking_many_with(&jobs, LaneKernel::Avx2);
        let portable = tracking_many_with(&jobs, LaneKernel::Portable);
        let mut errors = 0;
        for ((((spec, sizing, mode), a), x), p) in jobs.iter().zip(&auto).zip(&avx2).zip(&portable) {
            let scalar = tracking(spec, sizing, *mode);
            errors += usize::from(scalar.is_err());
            for (kernel, b) in [("auto", a), ("avx2", x), ("portable", p)] {
                prop_assert!(
                    same(&scalar, b),
                    "{kernel} {mode:?} lead {} gear {} piston {} lever {}:\n scalar {scalar:?}\n lanes  {b:?}",
                    spec.design.lead_mm, spec.design.gear_ratio, spec.design.output_piston_mm,
                    spec.design.lever_mm
                );
            }
        }
        // The sample must exercise both paths of a lane: finishing and failing.
        prop_assert!(errors < jobs.len());
    }
}

/// A lane that fails mid-run is reported with the scalar path's error (time, state, value)
/// and does not disturb the lanes beside it (one group of eight with AVX-512, two of four
/// otherwise). The failing run: the prototype at an
/// explicit step just below its linear stability limit (the first of 0.9, 0.95, 0.98, 0.99 ×
/// it where the nonlinear plant blows up after 0.05 s; 0.9 × until issue 16 located the
/// Karnopp reversal inside the step, which keeps it finite there); its neighbours are seven
/// designs that finish at that step.
#[test]
fn a_lane_failing_mid_run_leaves_its_neighbours_alone() {
    let mut proto = Spec::prototype();
    let proto_sizing = size_unchecked(&proto);
    proto.simulation.dt_s = Some(1.0);
    let Err(SimError::StepTooLarge { limit, .. }) = tracking(&proto, &proto_sizing, Mode::Single)
    else {
        panic!("a 1 s step must be refused");
    };
    let dt = [0.9, 0.95, 0.98, 0.99]
        .into_iter()
        .map(|f| f * limit)
        .find(|&dt| {
            let mut p = proto.clone();
            p.simulation.dt_s = Some(dt);
            matches!(
                tracking(&p, &proto_sizing, Mode::Single),
                Err(SimError::Diverged { t, .. }) if t > 0.05
            )
        })
        .expect("the prototype diverges mid-run just below its stability limit");
    proto.simulation.dt_s = Some(dt);
    let mut specs: Vec<Spec> = meha_tests::spread(80)
        .into_iter()
        .map(|mut s| {
            s.simulation.dt_s = Some(dt);
            s
        })
        .filter(|s| tracking(s, &size_unchecked(s), Mode::Single).is_ok())
        .take(7)
        .collect();
    assert_eq!(
        specs.len(),
        7,
        "seven designs of the spread finish at {dt} s"
    );
    specs.insert(2, proto);
    let sizings: Vec<Sizing> = specs.iter().map(size_unchecked).collect();
    let jobs: Vec<(&Spec, &Sizing, Mode)> = specs
        .iter()
        .zip(&sizings)
        .map(|(s, z)| (s, z, Mode::Single))
        .collect();
    for kernel in [LaneKernel::Auto, LaneKernel::Avx2, LaneKernel::Portable] {
        let batched = tracking_many_with(&jobs, kernel);
        match &batched[2] {
            Err(SimError::Diverged { t, .. }) => assert!(*t > 0.05, "fails mid-run, at {t} s"),
            other => panic!("the prototype at 0.9 × its limit should diverge: {other:?}"),
        }
        for ((spec, sizing, mode), b) in jobs.iter().zip(&batched) {
            assert!(same(&tracking(spec, sizing, *mode), b), "{kernel:?} {b:?}");
        }
        assert_eq!(batched.iter().filter(|r| r.is_ok()).count(), 7);
    }
}

/// (amplitude deg, frequency Hz) of each sine run of a design.
type Points = Vec<(f64, f64)>;

/// Sine runs for the frequency response: `(design, mode, points)`.
fn sweep() -> impl Strategy<Value = (Spec, Mode, Points)> {
    (
        design(),
        prop::collection::vec((1.0..40.0_f64, 0.75..40.0_f64), 1..7),
        any::<bool>(),
    )
        .prop_map(|((mut s, mode), points, shared_frequency)| {
            // Half the cases sweep one design's frequencies; the others put every point of
            // the batch at one frequency (many designs at one frequency).
            let points = if shared_frequency {
                points.into_iter().map(|(a, _)| (a, 7.5)).collect()
            } else {
                points
            };
            s.requirement.amplitude_deg = 20.0;
            (s, mode, points)
        })
}

proptest! {
    // 4 cases × 60 designs × 1–6 points ≈ 840 sine runs per run.
    #![proptest_config(ProptestConfig { cases: 4, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn response_lanes_equal_the_scalar_path_bitwise(designs in prop::collection::vec(sweep(), 60)) {
        let sized: Vec<(Spec, Sizing, Mode, Points)> = designs
            .into_iter()
            .map(|(s, m, p)| {
                let z = size_unchecked(&s);
                (s, z, m, p)
            })
            .collect();
        let mut runs: Vec<(usize, Run)> = Vec::new();
        for (i, (spec, sizing, mode, points)) in sized.iter().enumerate() {
            // Explicit gains, as the response searches pass them (auto where they resolve).
            let gains = meha_core::scenario::resolve_gains(spec, sizing, *mode, None)
                .unwrap_or(meha_core::plant::Gains::THESIS);
            for &(a, f) in points {
                runs.push((i, response::sine_run(a, f, *mode, gains)));
            }
        }
        let jobs: Vec<(&Spec, &Sizing, &Run)> = runs
            .iter()
            .map(|(i, r)| (&sized[*i].0, &sized[*i].1, r))
            .collect();
        for kernel in [LaneKernel::Auto, LaneKernel::Avx2, LaneKernel::Portable] {
            let lanes = simulate_many_with(&jobs, kernel);
            for ((spec, sizing, run), b) in jobs.iter().zip(&lanes) {
                let scalar = simulate(spec, sizing, run, None);
                prop_assert!(same(&scalar, b), "{kernel:?} {run:?}:\n scalar {scalar:?}\n lanes  {b:?}");
            }
        }
    }
}

// ---- The lanes' exponential (issue 16, round twelve: `lanes::exp`, `Real::exp_where`) ----

use meha_core::lanes::{self, EXP_DOMAIN, Pack, Portable, Real};

/// The inputs the exponential is checked on: its edges and special values — ±0, tiny
/// negatives (e^x rounds to 1, or to 1 − 2⁻⁵³), the Stribeck band's end −40 (`plant::friction`
/// skips beyond 40 Stribeck velocities) and its neighbours, the points where x / ln 2 is half
/// an integer (the reduction's ties), the domain's ends and just beyond them (the standard
/// library's fallback: subnormal and zero results, overflow), NaN and infinities — then a
/// dense sweep of the band [−40, 0] and random points of the whole domain.
fn exp_inputs() -> Vec<f64> {
    let ln2 = std::f64::consts::LN_2;
    let mut xs = vec![
        0.0,
        -0.0,
        -f64::from_bits(1),
        -1e-300,
        -f64::MIN_POSITIVE,
        -(2f64.powi(-54)),
        -(2f64.powi(-53)),
        -1e-17,
        -1e-10,
        -0.5 * ln2,
        -1.5 * ln2,
        -57.5 * ln2,
        0.5 * ln2,
        -1.0,
        -10.0,
        -39.999_999_999_999_99,
        -40.0,
        -40.000_000_000_000_01,
        EXP_DOMAIN.0,
        EXP_DOMAIN.0 + 1e-9,
        EXP_DOMAIN.1,
        EXP_DOMAIN.1 - 1e-9,
        1.0,
        // Outside the domain: the standard library's exp per lane.
        -708.000_000_000_1,
        -745.0, // a subnormal result
        -746.0, // 0
        -1e300,
        709.5,
        710.0, // +∞
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    let n = 1 << 16;
    xs.extend((0..=n).map(|i| -40.0 * f64::from(i) / f64::from(n)));
    // A fixed xorshift stream: random points of the domain and of the band.
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..4096 {
        xs.push(EXP_DOMAIN.0 + (EXP_DOMAIN.1 - EXP_DOMAIN.0) * uniform());
        xs.push(-40.0 * uniform());
    }
    xs
}

/// Lane `i` of chunk `j`'s mask: every lane set, then alternating patterns, so each input is
/// seen both set and masked out.
fn exp_mask(j: usize, i: usize) -> bool {
    match j % 4 {
        0 | 1 => true,
        2 => i.is_multiple_of(2),
        _ => i % 3 != 1,
    }
}

/// Every lane type gives bitwise the scalar `exp_where` on the inputs above (set lanes e^x,
/// masked-out lanes +0); no tolerance: the same IEEE operations in the same order
/// (`lanes::exp`), the fused multiply–adds correctly rounded in every lane type, and the
/// same standard library function outside the domain.
#[test]
fn exp_where_in_every_lane_type_is_the_scalar_one_bitwise() {
    let xs = exp_inputs();
    let scalar = |x: f64, m: bool| <f64 as Real>::exp_where(m, x);
    let check = |got: &[f64], x: &[f64], m: &[bool], kind: &str| {
        for ((g, &x), &m) in got.iter().zip(x).zip(m) {
            let want = scalar(x, m);
            assert_eq!(
                g.to_bits(),
                want.to_bits(),
                "{kind} exp_where({m}, {x:e}): {g:e} against {want:e}"
            );
            if !m {
                assert_eq!(
                    g.to_bits(),
                    0.0_f64.to_bits(),
                    "{kind}: a masked-out lane is +0"
                );
            }
        }
    };
    for (j, chunk) in xs.chunks_exact(8).enumerate() {
        let mask: Vec<bool> = (0..8).map(|i| exp_mask(j, i)).collect();
        for half in 0..2 {
            let (x, m) = (
                &chunk[half * 4..half * 4 + 4],
                &mask[half * 4..half * 4 + 4],
            );
            let v = Portable.pack(x);
            let got = <lanes::F64x4 as Real>::exp_where(Portable.pack_mask(m), v).to_array();
            check(&got, x, m, "portable");
            #[cfg(target_arch = "x86_64")]
            if let Some(k) = lanes::Avx2::detect() {
                let mut out = [0.0; 4];
                lanes::Avx2::unpack(Real::exp_where(k.pack_mask(m), k.pack(x)), &mut out);
                check(&out, x, m, "avx2");
            }
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(k) = lanes::Avx512::detect() {
            let mut out = [0.0; 8];
            lanes::Avx512::unpack(Real::exp_where(k.pack_mask(&mask), k.pack(chunk)), &mut out);
            check(&out, chunk, &mask, "avx512");
        }
    }
    // No lane set: +0 everywhere, and the scalar's 0 where not set.
    let none = Portable.pack_mask(&[false; 4]);
    let got =
        <lanes::F64x4 as Real>::exp_where(none, Portable.pack(&[-1.0, f64::NAN, 1e300, -0.0]));
    assert!(got.to_array().iter().all(|g| g.to_bits() == 0));
    assert_eq!(scalar(-1.0, false).to_bits(), 0.0_f64.to_bits());
}

/// A double-double (hi + lo, |lo| ≤ ulp(hi)/2) reference for e^x: e^(x/2¹⁰) by its Taylor
/// series in double-double arithmetic (|x/2¹⁰| < 0.7, 40 terms: truncation < 1e-60), then
/// squared ten times. Each double-double operation is within ≈ 2⁻¹⁰⁴ relative and the ten
/// squarings double the relative error each time, so the reference is within ≈ 2⁻⁹³ relative
/// of e^x: 10⁻¹² ulp of a double, exact for judging a double's error in ulps.
fn exp_reference(x: f64) -> (f64, f64) {
    fn two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    }
    fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
        let s = a + b;
        (s, b - (s - a))
    }
    fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let p = a.0 * b.0;
        let e = a.0.mul_add(b.0, -p); // the product's exact rounding error
        fast_two_sum(p, e + (a.0 * b.1 + a.1 * b.0))
    }
    fn add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        let (s, e) = two_sum(a.0, b.0);
        fast_two_sum(s, e + a.1 + b.1)
    }
    fn div_small(a: (f64, f64), k: f64) -> (f64, f64) {
        // a / k for a small integer k: q + the remainder's quotient.
        let q = a.0 / k;
        let r = add(a, mul((q, 0.0), (-k, 0.0)));
        fast_two_sum(q, r.0 / k)
    }
    let y = (x / 1024.0, 0.0); // exact: a power of two
    let (mut term, mut sum) = ((1.0, 0.0), (1.0, 0.0));
    for k in 1..=40 {
        term = div_small(mul(term, y), f64::from(k));
        sum = add(sum, term);
    }
    for _ in 0..10 {
        sum = mul(sum, sum);
    }
    sum
}

/// The error of `y` against the reference `r` in units of the last place of r's binade.
fn ulps(y: f64, r: (f64, f64)) -> f64 {
    let ulp = f64::from_bits(r.0.to_bits() + 1) - r.0;
    ((y - r.0) - r.1) / ulp
}

/// Accuracy of the lanes' exponential, where the plant uses it (the Stribeck band [−40, −0])
/// and over its whole domain: within 0.6 ulp of e^x (`lanes::exp`'s analysis: 0.5 ulp for its
/// last rounding and ≈ 0.06 from the rest; 0.559 measured here; the earlier versions of the
/// method, with one more rounding at the result's scale, measured 0.64–0.69 and fail), and so
/// within one ulp of the standard library's `f64::exp` (glibc's is measured within 0.505 ulp
/// here and asserted ≤ 0.52: two doubles within 0.6 and 0.52 ulp of e^x are less than two
/// ulps apart, so at most one double). The error is measured down to −650 (below, the
/// reference's low parts underflow), the distance to `f64::exp` over the whole domain. The
/// reference is checked on the standard library: it must find glibc's error ≤ 0.52 ulp too (a
/// wrong reference would not). `--nocapture` prints the figures.
#[test]
fn exp_is_within_0_6_ulp_of_e_to_the_x_and_one_ulp_of_the_standard_library() {
    let mut xs = exp_inputs();
    xs.retain(|x| (EXP_DOMAIN.0..=EXP_DOMAIN.1).contains(x));
    // Denser in the band: every 2⁻¹⁴ of [−40, 0] plus the points between.
    let n = 40 << 14;
    xs.extend((0..=n).map(|i| -f64::from(i) / f64::from(1 << 14) - 0.37e-5));
    let (mut worst, mut worst_std, mut at) = (0.0_f64, 0.0_f64, 0.0);
    let (mut differ, mut beyond_one) = (0_usize, 0_usize);
    for &x in &xs {
        let y = lanes::exp(x);
        let s = x.exp();
        // Below e⁻⁶⁵⁰ the reference's low parts would lose digits to underflow.
        if x >= -650.0 {
            let r = exp_reference(x);
            let e = ulps(y, r).abs();
            if e > worst {
                worst = e;
                at = x;
            }
            worst_std = worst_std.max(ulps(s, r).abs());
        }
        if y.to_bits() != s.to_bits() {
            differ += 1;
            if y.to_bits().abs_diff(s.to_bits()) > 1 {
                beyond_one += 1;
            }
        }
    }
    eprintln!(
        "lanes::exp on {} points of [{}, {}]: worst {worst:.4} ulp (at {at}), glibc {worst_std:.4} ulp; \
         {differ} differ from f64::exp by one ulp, {beyond_one} by more",
        xs.len(),
        EXP_DOMAIN.0,
        EXP_DOMAIN.1
    );
    assert!(
        worst_std <= 0.52,
        "the reference finds glibc's exp {worst_std} ulp off"
    );
    assert!(worst <= 0.6, "lanes::exp is {worst} ulp off at {at}");
    assert_eq!(
        beyond_one, 0,
        "lanes::exp is more than one ulp from f64::exp"
    );
}

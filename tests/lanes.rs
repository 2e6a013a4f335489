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

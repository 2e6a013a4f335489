//! The `auto` gain rule on the nonlinear plant (issue 11): the 3 Hz tracking score is a
//! continuous function of the hardware, and two motors never score worse than one. The
//! rule's own conditions (margins, peak, speed-loop placement, continuity of the gains) are
//! unit tests of `meha_core::plant::tuning`.

use meha_core::params::Mode;
use meha_core::plant::Gains;
use meha_core::scenario::{GainsChoice, Metrics, simulate, tracking, tracking_many, tracking_run};
use meha_core::{Sizing, Spec};

fn design(lead: f64, gear: f64, piston: f64, lever: f64) -> Spec {
    let mut s = Spec::prototype();
    s.design.lead_mm = lead;
    s.design.gear_ratio = gear;
    s.design.output_piston_mm = piston;
    s.design.shaft_mm = piston / 2.0;
    s.design.lever_mm = lever;
    s
}

/// Issue 11's saturating design, lead 2 mm, output piston 8 mm, lever 30 mm (shaft 3 mm as
/// the prototype's): with the rule before issue 11 active-active tracked worse than
/// active-damped (on today's plant 8.2° RMS / 34.8° lag against 5.4° / 20.8°; on the plant
/// the issue was filed on, 10.6° / 47.4° against 7.6°) and worse than the thesis gains
/// 100 / 0.04 / 6 (4.5° / 17.9°). Now two motors track better than one (3.6° / 13.5° against
/// 4.9° / 17.9°), better than with the thesis gains, and within the criterion.
#[test]
fn two_motors_beat_one_on_the_saturating_design() {
    let mut spec = design(2.0, 2.0, 8.0, 30.0);
    spec.design.shaft_mm = 3.0;
    let sizing = meha_core::size(&spec).unwrap();
    let aa = tracking(&spec, &sizing, Mode::ActiveActive).unwrap();
    let ad = tracking(&spec, &sizing, Mode::ActiveDamped).unwrap();
    let mut run = tracking_run(&spec, Mode::ActiveActive);
    run.gains = Some(GainsChoice::Explicit(Gains::THESIS));
    let thesis = simulate(&spec, &sizing, &run, None).unwrap();
    eprintln!(
        "AA {:.2}° / {:.1}°, AD {:.2}° / {:.1}°, AA with the thesis gains {:.2}° / {:.1}°",
        aa.rms_error_deg,
        aa.phase_lag_deg.unwrap(),
        ad.rms_error_deg,
        ad.phase_lag_deg.unwrap(),
        thesis.rms_error_deg,
        thesis.phase_lag_deg.unwrap()
    );
    assert!(aa.rms_error_deg < ad.rms_error_deg);
    assert!(aa.rms_error_deg < thesis.rms_error_deg);
    assert!(aa.phase_lag_deg.unwrap() < 45.0 && aa.amplitude_ratio.unwrap() > 0.707);
}

/// On a spread of feasible designs (lead 0.5–2.5 mm, gear 1–3.5, piston 5–8 mm, lever
/// 18–30 mm) active-active never tracks worse than active-damped: a second motor and a
/// second stiff circuit can only help, and the rule, tuning each mode for its own loop,
/// must not undo that (measured worst ratio 0.84 over 212 designs).
#[test]
fn two_motors_never_score_worse_than_one() {
    let mut specs = Vec::new();
    for lead in [0.5, 1.0, 2.0, 2.5] {
        for gear in [1.0, 2.0, 3.5] {
            for piston in [5.0, 8.0] {
                for lever in [18.0, 23.33, 30.0] {
                    specs.push(design(lead, gear, piston, lever));
                }
            }
        }
    }
    let sized: Vec<(Spec, Sizing)> = specs
        .into_iter()
        .filter_map(|s| {
            let z = meha_core::size(&s).ok()?;
            z.feasible().then_some((s, z))
        })
        .collect();
    assert!(sized.len() >= 15, "{} feasible designs", sized.len());
    let jobs: Vec<(&Spec, &Sizing, Mode)> = sized
        .iter()
        .flat_map(|(s, z)| [(s, z, Mode::ActiveActive), (s, z, Mode::ActiveDamped)])
        .collect();
    let results = tracking_many(&jobs);
    let mut compared = 0;
    for (pair, (spec, _)) in results.chunks(2).zip(&sized) {
        let (Ok(aa), Ok(ad)) = (&pair[0], &pair[1]) else {
            continue;
        };
        compared += 1;
        let d = &spec.design;
        assert!(
            aa.rms_error_deg <= ad.rms_error_deg,
            "lead {} gear {} piston {} lever {}: AA {} > AD {}",
            d.lead_mm,
            d.gear_ratio,
            d.output_piston_mm,
            d.lever_mm,
            aa.rms_error_deg,
            ad.rms_error_deg
        );
    }
    assert!(compared >= 15);
}

/// The tracking score is continuous in the design: a lever sweep 24–26 mm in 0.1 mm steps
/// (issue 11: the old rule gave active-damped 2.945° at 24.5 mm, 2.790° at 25 mm and
/// 2.851° at 25.5 mm as it switched speed-loop candidates) moves the RMS error by at most
/// 0.02° per step in either mode (measured ≤ 0.014°), an eighth of the old switch. What
/// changes along the sweep is physics: the saturated fraction grows smoothly (0 → 0.34
/// active-active, 0.28 → 0.46 active-damped) and the RMS follows it (2.29 → 2.39°,
/// 2.87 → 3.04°).
#[test]
fn tracking_score_is_continuous_in_the_lever() {
    let specs: Vec<Spec> = (0..=20)
        .map(|i| {
            let mut s = Spec::prototype();
            s.design.lever_mm = 24.0 + 0.1 * f64::from(i);
            s
        })
        .collect();
    let sizings: Vec<Sizing> = specs.iter().map(|s| meha_core::size(s).unwrap()).collect();
    for mode in [Mode::ActiveActive, Mode::ActiveDamped] {
        let jobs: Vec<(&Spec, &Sizing, Mode)> = specs
            .iter()
            .zip(&sizings)
            .map(|(s, z)| (s, z, mode))
            .collect();
        let m: Vec<Metrics> = tracking_many(&jobs)
            .into_iter()
            .map(|r| r.expect("the sweep tracks"))
            .collect();
        for w in m.windows(2) {
            let step = (w[1].rms_error_deg - w[0].rms_error_deg).abs();
            let sat = (w[1].saturated_fraction - w[0].saturated_fraction).abs();
            assert!(
                step < 0.02,
                "{mode:?}: RMS step {step}° (saturated fraction step {sat})"
            );
            assert!(sat < 0.06, "{mode:?}: saturated fraction step {sat}");
        }
    }
}

/// Issue 16: the explorer's `tracking_with_bandwidths` takes the linear bandwidth of an
/// `auto`-tuned job from the gain rule's own decomposition; the rows are bitwise those of
/// `tracking_many` + `add_bandwidths` (which rebuild the plant), for auto gains, explicit
/// gains with a position integrator (the closed-loop path) and a design at an operating
/// temperature (the rule's plant is then the nominal one: nothing is shared), nonlinear
/// bandwidths off (all) and on (the prototype).
#[test]
fn the_shared_linear_bandwidth_is_bitwise_the_rebuilt_one() {
    use meha_core::scenario::response::{add_bandwidths, tracking_with_bandwidths};
    let mut specs = vec![
        Spec::prototype(),
        design(0.5, 3.0, 6.0, 28.0),
        design(2.0, 1.5, 8.0, 35.0),
    ];
    let mut explicit = Spec::prototype();
    explicit.controller.kp_position_per_s = Some(80.0);
    explicit.controller.ki_position_per_s2 = Some(40.0);
    explicit.controller.kp_speed_v_s_per_rad = Some(0.04);
    explicit.controller.ki_speed_v_per_rad = Some(6.0);
    specs.push(explicit);
    let mut warm = Spec::prototype();
    warm.fluid.temperature_c = Some(60.0);
    specs.push(warm);
    let sized: Vec<(Spec, Sizing)> = specs
        .into_iter()
        .map(|s| {
            let z = meha_core::size(&s).unwrap();
            (s, z)
        })
        .collect();
    let jobs: Vec<(&Spec, &Sizing, Mode)> = sized
        .iter()
        .flat_map(|(s, z)| [Mode::ActiveActive, Mode::ActiveDamped].map(|m| (s, z, m)))
        .collect();
    // The nonlinear searches on the prototype only (their runs dominate a debug build).
    for (nonlinear, jobs) in [(false, &jobs[..]), (true, &jobs[..2])] {
        let shared = tracking_with_bandwidths(jobs, nonlinear);
        let mut rebuilt = tracking_many(jobs);
        add_bandwidths(jobs, &mut rebuilt, nonlinear);
        for (a, b) in shared.iter().zip(&rebuilt) {
            let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
            assert!(a.bandwidth_linear_hz.is_some_and(|f| f > 1.0), "{a:?}");
            assert_eq!(
                serde_json::to_string(a).unwrap(),
                serde_json::to_string(b).unwrap()
            );
            for (x, y) in [
                (a.bandwidth_linear_hz, b.bandwidth_linear_hz),
                (a.bandwidth_small_signal_hz, b.bandwidth_small_signal_hz),
                (a.bandwidth_large_signal_hz, b.bandwidth_large_signal_hz),
            ] {
                assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
            }
        }
    }
}

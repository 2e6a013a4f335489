//! Frequency response and bandwidth (issue 11): the thesis's Bode figure of the simplified
//! model, linear against nonlinear bandwidths, the 1 % bracket of the searches and the
//! trends. Tolerances are stated and justified where they are asserted.

use meha_core::params::Mode;
use meha_core::plant::Gains;
use meha_core::scenario::response::{
    self, BRACKET, BandwidthJob, Bandwidths, SMALL_SIGNAL_AMPLITUDE_DEG, linear_bandwidth,
    linear_model,
};
use meha_core::scenario::{resolve_gains, simulate, tracking};
use meha_core::{Sizing, Spec};
use meha_tests::plant_cases;
use std::f64::consts::PI;

/// Eq. 5-5's mechanical time constant from the values the thesis prints in sec. 5.4
/// (R_a 12.4 Ω, J_m 0.52e-6, transmission 8.56e-8 and load 1.24e-6 kg·m², K_t = K_m 0.0314):
/// 23.2 ms.
fn tau_eq_5_5() -> f64 {
    12.4 * (0.52e-6 + 8.56e-8 + 1.24e-6) / (0.0314 * 0.0314)
}

/// The gains documented for Fig. 5-40 (docs/MODEL.md): K_p,pos = 1/τ (eq. 5-5), the speed PI
/// placed on the rigid inertia at `ratio` × K_p,pos with its zero at half of that.
fn fig_5_40_gains(spec: &Spec, sizing: &Sizing, ratio: f64) -> Gains {
    let m = &spec.motor;
    let n = sizing.reduction_ratio_nominal;
    let j = m.inertia_kg_m2 + sizing.load_inertia_kg_m2 / (n * n);
    let kp = 1.0 / tau_eq_5_5();
    Gains::rigid_speed_loop(
        ratio * kp,
        kp,
        j,
        m.resistance_ohm,
        m.torque_constant_nm_per_a,
        m.back_emf_v_s_per_rad,
    )
}

/// Sec. 5.4 / Fig. 5-40: the simplified model of sec. 3.3 (rigid, frictionless, leak-free,
/// motor and load inertia only: `plant_cases::simplified`) has a position-loop bandwidth of
/// 42.9 rad/s = 6.83 Hz. The thesis prints no gains; with K_p,pos = 1/τ = 43.1 1/s (eq. 5-5)
/// and the speed loop 20 × faster (sec. 3.3 asks for "at least a magnitude") the linear
/// bandwidth is 42.97 rad/s. Tolerance 0.5 %: 42.9 is read off a plot to three figures
/// (±0.12 %) and the 6.83 Hz beside it is 42.9/2π rounded. Any speed loop at least 10 ×
/// faster gives 42.46–43.09 rad/s, which brackets 42.9 (−1.0 … +0.4 %); and the −3 dB and
/// −45° frequencies nearly coincide (within 3 %), as sec. 2.2 says of this loop.
#[test]
fn fig_5_40_simplified_model_bandwidth() {
    let (spec, sizing) = plant_cases::simplified(Spec::prototype());
    let bw = |ratio: f64| {
        let lin = linear_model(
            &spec,
            &sizing,
            Mode::Single,
            fig_5_40_gains(&spec, &sizing, ratio),
        )
        .unwrap();
        linear_bandwidth(&lin.closed_loop())
    };
    let b = bw(20.0);
    let w = 2.0 * PI * b.bandwidth_hz;
    eprintln!("Fig. 5-40: {b:?} = {w:.3} rad/s (thesis 42.9 rad/s, 6.83 Hz)");
    assert!((w / 42.9 - 1.0).abs() < 5e-3, "{w} rad/s");
    assert!((b.bandwidth_hz / 6.83 - 1.0).abs() < 5e-3);
    assert!((b.gain_hz / b.phase_hz - 1.0).abs() < 0.03, "{b:?}");
    let slow = 2.0 * PI * bw(10.0).bandwidth_hz;
    let fast = 2.0 * PI * bw(1000.0).bandwidth_hz;
    assert!(slow < 42.9 && 42.9 < fast, "{slow} … {fast}");
    assert!(slow / 42.9 > 0.985 && fast / 42.9 < 1.01, "{slow} … {fast}");
}

/// A design with its supply, current and speed limits lifted far beyond reach (500 V, 100 A,
/// 1e5 rpm): the ±4° runs never saturate.
fn unsaturated(mut spec: Spec) -> Spec {
    spec.limits.supply_voltage_v = 500.0;
    spec.limits.current_limit_a = 100.0;
    spec.limits.ballscrew_speed_limit_rpm = 1e5;
    spec.motor.no_load_speed_rpm = 1e5;
    spec
}

/// No friction and no quadratic (CFD) term in the channel and bypass drops: the two
/// nonlinearities the linear model drops besides saturation (it keeps the laminar drops).
fn frictionless(mut spec: Spec) -> Spec {
    let d = &mut spec.design;
    d.friction_model = 0.0; // "fixed", with every force zero
    d.input_static_friction_n = 0.0;
    d.input_kinetic_friction_n = 0.0;
    d.output_static_friction_n = 0.0;
    d.output_kinetic_friction_n = 0.0;
    d.channel_loss_coefficient = 0.0;
    d.bypass_loss_coefficient = 0.0;
    spec
}

/// Five designs around the prototype (lead, gear, piston, lever, load inertia).
fn five() -> Vec<Spec> {
    [
        (1.0, 2.0, 6.0, 23.33, 0.015),
        (2.0, 3.0, 6.0, 23.33, 0.015),
        (1.5, 2.5, 7.0, 25.0, 0.03),
        (1.0, 1.5, 5.0, 21.5, 0.06),
        (2.0, 2.0, 8.0, 30.0, 0.015),
    ]
    .into_iter()
    .map(|(lead, gear, piston, lever, inertia)| {
        let mut s = Spec::prototype();
        s.design.lead_mm = lead;
        s.design.gear_ratio = gear;
        s.design.output_piston_mm = piston;
        s.design.shaft_mm = piston / 2.0;
        s.design.lever_mm = lever;
        s.load.inertia_kg_m2 = inertia;
        s
    })
    .collect()
}

fn bandwidths(specs: &[Spec], modes: &[Mode]) -> Vec<(Spec, Mode, Bandwidths)> {
    let sized: Vec<(Spec, Sizing)> = specs
        .iter()
        .map(|s| (s.clone(), meha_core::size(s).expect("sizes")))
        .collect();
    let mut jobs = Vec::new();
    for (spec, sizing) in &sized {
        for &mode in modes {
            jobs.push(BandwidthJob {
                spec,
                sizing,
                mode,
                gains: resolve_gains(spec, sizing, mode, None).unwrap(),
                tracking: None,
                nonlinear: true,
            });
        }
    }
    response::bandwidths_many(&jobs)
        .into_iter()
        .zip(&jobs)
        .map(|(b, j)| (j.spec.clone(), j.mode, b.expect("bandwidths")))
        .collect()
}

/// Small, unsaturated signals: the nonlinear small-signal bandwidth equals the linear one.
/// With the supply limits lifted, friction and the quadratic flow losses off, on five
/// designs in two modes: within 1.5 % (the search's 1 % bracket with the crossing
/// interpolated inside it, plus the plant's remaining nonlinearities at ±4° — lever
/// geometry, chamber volumes, check valves — which move it by < 0.5 % on these designs).
/// With friction and the quadratic drops (still unsaturated) the Coulomb friction and the
/// CFD term of the bypass add amplitude-dependent damping: the bandwidth is lower, never
/// more than 1 % above the linear value (measured 0.93–0.97 × on the four designs at
/// 0.015–0.03 kg·m², 0.78–0.84 × on the 0.06 kg·m² one, whose position gain is the lowest
/// against the same friction; asserted > 0.75 ×).
#[test]
fn small_signal_bandwidth_matches_linear_without_saturation() {
    let modes = [Mode::ActiveActive, Mode::ActiveDamped];
    let clean: Vec<Spec> = five()
        .into_iter()
        .map(|s| frictionless(unsaturated(s)))
        .collect();
    for (spec, mode, b) in bandwidths(&clean, &modes) {
        let small = b.small_signal.unwrap().bandwidth_hz;
        let lin = b.linear.bandwidth_hz;
        eprintln!(
            "{mode:?} lead {} lever {}: linear {lin:.3} Hz, ±4° {small:.3} Hz",
            spec.design.lead_mm, spec.design.lever_mm
        );
        assert!(
            (small / lin - 1.0).abs() < 0.015,
            "{mode:?} {small} vs {lin}"
        );
    }
    let rubbing: Vec<Spec> = five().into_iter().map(unsaturated).collect();
    for (spec, mode, b) in bandwidths(&rubbing, &modes) {
        let r = b.small_signal.unwrap().bandwidth_hz / b.linear.bandwidth_hz;
        eprintln!(
            "{mode:?} lead {} lever {} with friction: ±4°/linear {r:.3}",
            spec.design.lead_mm, spec.design.lever_mm
        );
        assert!(r > 0.75 && r < 1.01, "{mode:?} friction: {r}");
    }
}

/// At ±20° saturation separates the bandwidths: with the real supply the large-signal
/// bandwidth of the four designs that the voltage limits lies below the small-signal one by
/// more than the 1 % bracket, the small-signal one at or below the linear one, and the run
/// at the large-signal bandwidth spends a good part of its period at the voltage or current
/// limit (> 10 %), where the ±4° run at the same frequency spends less. (The fifth design,
/// 0.06 kg·m² on a 5 mm piston, is slow enough for friction to dominate: at ±4° its
/// active-damped bandwidth is below the ±20° one, 2.95 against 3.04 Hz.)
#[test]
fn saturation_separates_large_from_small_signal() {
    let mut designs = five();
    designs.remove(3);
    for (spec, mode, b) in bandwidths(&designs, &[Mode::ActiveActive, Mode::ActiveDamped]) {
        let small = b.small_signal.unwrap().bandwidth_hz;
        let large = b.large_signal.unwrap().bandwidth_hz;
        assert!(
            large * BRACKET < small && small <= BRACKET * b.linear.bandwidth_hz,
            "{mode:?} {b:?}"
        );
        let sizing = meha_core::size(&spec).unwrap();
        let at = |amplitude: f64| {
            simulate(
                &spec,
                &sizing,
                &response::sine_run(amplitude, large, mode, b.gains),
                None,
            )
            .unwrap()
            .saturated_fraction
        };
        let (big, small_sat) = (
            at(spec.requirement.amplitude_deg),
            at(SMALL_SIGNAL_AMPLITUDE_DEG),
        );
        assert!(
            big > 0.1 && small_sat < big,
            "{mode:?} {big} vs {small_sat}"
        );
    }
}

/// The searches close to 1 %: lo meets the criterion, hi fails it, hi/lo ≤ 1.01 and the
/// reported bandwidth lies between them (checked by scalar runs at lo and hi at the
/// searches' own steps, [`response::search_steps`]: the batch's lanes give the scalar
/// bits, so these are the runs the search saw).
#[test]
fn searches_bracket_the_bandwidth_to_one_percent() {
    // The spread's lever-18 mm design with lead 1.5 mm, gear 2 and 5 mm output pistons (its
    // ±20° lag at the bandwidth: 45.05° in the first period, 51.14° in the next; active-damped
    // 45.11° → 51.19°; at earlier steps 64.4° / 67.6° after seven periods).
    let mut spec = Spec::prototype();
    spec.design.lead_mm = 1.5;
    spec.design.gear_ratio = 2.0;
    spec.design.output_piston_mm = 5.0;
    spec.design.shaft_mm = 2.5;
    spec.design.lever_mm = 18.0;
    for (spec, mode, b) in bandwidths(&[spec], &[Mode::ActiveActive, Mode::ActiveDamped]) {
        let sizing = meha_core::size(&spec).unwrap();
        for (amplitude, r) in [
            (SMALL_SIGNAL_AMPLITUDE_DEG, b.small_signal.unwrap()),
            (spec.requirement.amplitude_deg, b.large_signal.unwrap()),
        ] {
            assert!(r.hi_hz / r.lo_hz <= BRACKET, "{mode:?} {r:?}");
            assert!(
                r.lo_hz <= r.bandwidth_hz && r.bandwidth_hz <= r.hi_hz,
                "{r:?}"
            );
            let point = |f: f64| {
                let (m, _) = response::sine_job_scalar(&response::SineJob {
                    spec: &spec,
                    sizing: &sizing,
                    mode,
                    gains: b.gains,
                    amplitude_deg: amplitude,
                    frequency_hz: f,
                    transient_s: meha_core::scenario::run::TRANSIENT_S,
                    start: None,
                    steps: response::search_steps(amplitude),
                })
                .unwrap();
                response::point_of(f, &m)
            };
            assert!(
                point(r.lo_hz).meets_criterion(),
                "{mode:?} {amplitude}° at lo {r:?}"
            );
            assert!(
                !point(r.hi_hz).meets_criterion(),
                "{mode:?} {amplitude}° at hi {r:?}"
            );
        }
    }
}

/// Trend: more load inertia lowers every bandwidth (prototype, 0.01 → 0.03 → 0.06 kg·m²,
/// both modes). Strictly for the linear one; for the nonlinear ones by more than the 1 %
/// bracket.
#[test]
fn more_load_inertia_lowers_the_bandwidths() {
    let specs: Vec<Spec> = [0.01, 0.03, 0.06]
        .into_iter()
        .map(|i| {
            let mut s = Spec::prototype();
            s.load.inertia_kg_m2 = i;
            s
        })
        .collect();
    for mode in [Mode::ActiveActive, Mode::ActiveDamped] {
        let b = bandwidths(&specs, &[mode]);
        for w in b.windows(2) {
            let (x, y) = (&w[0].2, &w[1].2);
            assert!(y.linear.bandwidth_hz < x.linear.bandwidth_hz, "{mode:?}");
            for (a, c) in [
                (x.small_signal.unwrap(), y.small_signal.unwrap()),
                (x.large_signal.unwrap(), y.large_signal.unwrap()),
            ] {
                assert!(
                    c.bandwidth_hz * BRACKET < a.bandwidth_hz,
                    "{mode:?} {a:?} → {c:?}"
                );
            }
        }
    }
}

/// Trend: a higher supply voltage never lowers the large-signal bandwidth (prototype and a
/// voltage-starved design, 20 → 36 V; tolerance the 1 % bracket).
#[test]
fn higher_supply_never_lowers_the_large_signal_bandwidth() {
    for base in [Spec::prototype(), five()[4].clone()] {
        let specs: Vec<Spec> = [20.0, 24.0, 28.0, 32.0, 36.0]
            .into_iter()
            .map(|v| {
                let mut s = base.clone();
                s.limits.supply_voltage_v = v;
                s
            })
            .collect();
        for mode in [Mode::ActiveActive, Mode::ActiveDamped] {
            let b = bandwidths(&specs, &[mode]);
            let large: Vec<f64> = b
                .iter()
                .map(|x| x.2.large_signal.unwrap().bandwidth_hz)
                .collect();
            for w in large.windows(2) {
                assert!(w[1] * BRACKET >= w[0], "{mode:?} {large:?}");
            }
            assert!(large[4] > large[0], "{mode:?} {large:?}");
        }
    }
}

/// The crest-started run has settled within its 0.2 s transient at every frequency the
/// searches use: scoring two periods instead of one changes amplitude ratio and lag by less
/// than 0.5 % / 0.3° at the floor (0.75 Hz, 0.15 periods of transient), at the requirement's
/// 3 Hz and near the prototype's bandwidths (±4° at 12 Hz, ±20° at 5.5 Hz). (A transient
/// not yet decayed would show in the first period. Far beyond the large-signal bandwidth a
/// saturated run is not periodic: ±20° at 12 Hz moves by 0.3° from period to period.)
#[test]
fn the_transient_has_settled_at_low_and_high_frequency() {
    let (spec, sizing) = plant_cases::prototype();
    let g = resolve_gains(&spec, &sizing, Mode::ActiveDamped, None).unwrap();
    for (a, fs) in [(4.0, [0.75, 3.0, 12.0]), (20.0, [0.75, 3.0, 5.5])] {
        for f in fs {
            let one = response::sine_run(a, f, Mode::ActiveDamped, g);
            let mut two = one.clone();
            if let meha_core::scenario::Scenario::Sine { duration_s, .. } = &mut two.scenario {
                *duration_s = Some(meha_core::scenario::run::TRANSIENT_S + 2.0 / f);
            }
            let m1 = simulate(&spec, &sizing, &one, None).unwrap();
            let m2 = simulate(&spec, &sizing, &two, None).unwrap();
            let (r1, r2) = (m1.amplitude_ratio.unwrap(), m2.amplitude_ratio.unwrap());
            let (l1, l2) = (m1.phase_lag_deg.unwrap(), m2.phase_lag_deg.unwrap());
            // ±20° at 5.5 Hz is saturated (lag 66°, beyond the 45° criterion) and not quite
            // periodic: its lag moves 0.29° from the first to the second period at dt = 2.5e-5 s
            // and 0.33° at 5e-5 s (issue 16's first round; a third period moves it 0.09° more),
            // so its bound is 0.35°; 0.3° everywhere else.
            let lag_bound = if a > 10.0 && f > 5.0 { 0.35 } else { 0.3 };
            assert!(
                (r1 / r2 - 1.0).abs() < 5e-3 && (l1 - l2).abs() < lag_bound,
                "{f} Hz ±{a}°: {r1} {l1} vs {r2} {l2}"
            );
        }
    }
    // The tracking run is the same run as the response point at the requirement.
    let m = tracking(&spec, &sizing, Mode::ActiveDamped).unwrap();
    let p = simulate(
        &spec,
        &sizing,
        &response::sine_run(20.0, 3.0, Mode::ActiveDamped, g),
        None,
    )
    .unwrap();
    assert_eq!(m.rms_error_deg.to_bits(), p.rms_error_deg.to_bits());
}

/// The sine runs of [`response::sine_jobs`] with another transient, warm-started from an
/// earlier run's end (issue 16's study of shorter searches, docs/MODEL.md) or at the
/// searches' own steps ([`response::search_steps`]): in lanes, bitwise
/// the scalar [`response::sine_job_scalar`] of each (metrics, end state and phase); and the
/// cold job with the explorer's 0.2 s transient is the definition's run, bitwise
/// [`simulate`] of [`response::sine_run`].
#[test]
fn warm_and_short_sine_jobs_in_lanes_equal_scalar() {
    use meha_core::scenario::run::TRANSIENT_S;
    let designs: Vec<(Spec, Sizing)> = five()[..3]
        .iter()
        .map(|s| (s.clone(), meha_core::size(s).unwrap()))
        .collect();
    for (amplitude, fs) in [(4.0, [9.0, 9.3, 10.1, 11.0]), (20.0, [4.2, 4.5, 4.6, 5.1])] {
        let mut cold = Vec::new();
        for (spec, sizing) in &designs {
            for mode in [Mode::ActiveActive, Mode::ActiveDamped] {
                let gains = resolve_gains(spec, sizing, mode, None).unwrap();
                for &f in &fs {
                    cold.push(response::SineJob {
                        spec,
                        sizing,
                        mode,
                        gains,
                        amplitude_deg: amplitude,
                        frequency_hz: f,
                        transient_s: TRANSIENT_S,
                        start: None,
                        steps: None,
                    });
                }
            }
        }
        let ends = response::sine_jobs(&cold);
        // The definition's run.
        for (j, r) in cold.iter().zip(&ends) {
            let (m, _) = r.as_ref().unwrap();
            let run = response::sine_run(j.amplitude_deg, j.frequency_hz, j.mode, j.gains);
            let d = simulate(j.spec, j.sizing, &run, None).unwrap();
            assert_eq!(
                m.amplitude_ratio.map(f64::to_bits),
                d.amplitude_ratio.map(f64::to_bits)
            );
            assert_eq!(
                m.phase_lag_deg.map(f64::to_bits),
                d.phase_lag_deg.map(f64::to_bits)
            );
            assert_eq!(m.rms_error_deg.to_bits(), d.rms_error_deg.to_bits());
        }
        // Warm starts from the neighbouring frequency's end, with 0 and 0.02 s of transient,
        // and cold starts with a 0.05 s transient.
        let mut other = Vec::new();
        for (k, j) in cold.iter().enumerate() {
            let from = if k % 4 == 3 { k - 1 } else { k + 1 };
            let (_, end) = ends[from].as_ref().unwrap();
            for (transient_s, start) in [(0.0, Some(*end)), (0.02, Some(*end)), (0.05, None)] {
                other.push(response::SineJob {
                    transient_s,
                    start,
                    ..*j
                });
            }
            // The searches' own steps (their runs), cold and warm.
            for start in [None, Some(*end)] {
                other.push(response::SineJob {
                    start,
                    steps: response::search_steps(j.amplitude_deg),
                    ..*j
                });
            }
        }
        for (j, r) in other.iter().zip(response::sine_jobs(&other)) {
            let (m, e) = r.unwrap();
            let (ms, es) = response::sine_job_scalar(j).unwrap();
            assert_eq!(
                m.amplitude_ratio.map(f64::to_bits),
                ms.amplitude_ratio.map(f64::to_bits)
            );
            assert_eq!(
                m.phase_lag_deg.map(f64::to_bits),
                ms.phase_lag_deg.map(f64::to_bits)
            );
            assert_eq!(m.peak_pressure_pa.to_bits(), ms.peak_pressure_pa.to_bits());
            assert_eq!(e.phase.to_bits(), es.phase.to_bits());
            assert_eq!(e.state.theta.to_bits(), es.state.theta.to_bits());
            assert_eq!(e.state.p_a.to_bits(), es.state.p_a.to_bits());
        }
    }
}

/// Why the searches keep the cold 0.2 s run (issue 16, docs/MODEL.md "Transient and warm
/// start"): a warm start continues the orbit — from its own end at the same frequency, with
/// no transient, the ±4° run of the prototype at 12 Hz (periodic there) reproduces the
/// cold run with one period more of transient within 0.2 % and 0.1° (the extra period runs
/// at the window's step there, at the transient's in the cold run; measured 20 Dec 2026 at
/// the tracking run's default steps (`steps: None`, 1e-4 s window, 8e-5 s transient): 0.026 %
/// / 0.009°; 0.135 % / 0.004° at the earlier 6.67e-5 s window, 0.025 % / 0.006° at 5e-5 /
/// 2e-4 s; at ±4° stick–slip moves single points by 0.1–0.6° from period to period) — but at
/// ±20° the response at the large-signal bandwidth need not be periodic after the 0.2 s
/// transient: on a lever-18 mm design of the spread one period more adds more than 2° of lag
/// (measured 20 Dec 2026: 45.05° → 51.14° active-active, 45.11° → 51.19° active-damped; on
/// the spread's designs +0.1…+7.5°, settling over 3–7 periods, the prototype +0.4°, measured
/// at earlier steps), so no warm start or shorter transient reproduces the definition's value
/// there.
#[test]
fn warm_start_continues_the_orbit_but_the_large_signal_point_is_not_periodic() {
    use meha_core::scenario::run::TRANSIENT_S;
    let (spec, sizing) = plant_cases::prototype();
    let mode = Mode::ActiveDamped;
    let gains = resolve_gains(&spec, &sizing, mode, None).unwrap();
    let f = 12.0;
    let cold = response::SineJob {
        spec: &spec,
        sizing: &sizing,
        mode,
        gains,
        amplitude_deg: 4.0,
        frequency_hz: f,
        transient_s: TRANSIENT_S,
        start: None,
        steps: None,
    };
    let (_, end) = response::sine_job_scalar(&cold).unwrap();
    let (warm, _) = response::sine_job_scalar(&response::SineJob {
        transient_s: 0.0,
        start: Some(end),
        ..cold
    })
    .unwrap();
    let (later, _) = response::sine_job_scalar(&response::SineJob {
        transient_s: TRANSIENT_S + 1.0 / f,
        ..cold
    })
    .unwrap();
    let (w, l) = (response::point_of(f, &warm), response::point_of(f, &later));
    eprintln!("prototype ±4° 12 Hz: warm {w:?}, cold + 1 period {l:?}");
    assert!(
        (w.amplitude_ratio / l.amplitude_ratio - 1.0).abs() < 2e-3,
        "{w:?} {l:?}"
    );
    assert!(
        (w.phase_lag_deg - l.phase_lag_deg).abs() < 0.1,
        "{w:?} {l:?}"
    );

    // The spread's lever-18 mm design with lead 1.5 mm, gear 2 and 5 mm output pistons (its
    // ±20° lag at the bandwidth: 45.05° in the first period, 51.14° in the next; active-damped
    // 45.11° → 51.19°; at earlier steps 64.4° / 67.6° after seven periods).
    let mut spec = Spec::prototype();
    spec.design.lead_mm = 1.5;
    spec.design.gear_ratio = 2.0;
    spec.design.output_piston_mm = 5.0;
    spec.design.shaft_mm = 2.5;
    spec.design.lever_mm = 18.0;
    for (spec, mode, b) in bandwidths(&[spec], &[Mode::ActiveActive, Mode::ActiveDamped]) {
        let sizing = meha_core::size(&spec).unwrap();
        let f = b.large_signal.unwrap().bandwidth_hz;
        let job = response::SineJob {
            spec: &spec,
            sizing: &sizing,
            mode,
            gains: b.gains,
            amplitude_deg: spec.requirement.amplitude_deg,
            frequency_hz: f,
            transient_s: TRANSIENT_S,
            start: None,
            steps: None,
        };
        let (first, _) = response::sine_job_scalar(&job).unwrap();
        let (second, _) = response::sine_job_scalar(&response::SineJob {
            transient_s: TRANSIENT_S + 1.0 / f,
            ..job
        })
        .unwrap();
        let (p1, p2) = (
            response::point_of(f, &first),
            response::point_of(f, &second),
        );
        eprintln!(
            "{mode:?} lead {} ±20° at its bandwidth {f:.3} Hz: lag {:.2}° then {:.2}°",
            spec.design.lead_mm, p1.phase_lag_deg, p2.phase_lag_deg
        );
        assert!(p2.phase_lag_deg - p1.phase_lag_deg > 2.0, "{p1:?} {p2:?}");
    }
}

/// Issue 16's accuracy guard for the searches' own steps ([`response::search_steps`],
/// docs/MODEL.md "Step of the search runs"): both nonlinear bandwidths within 0.5 % of the
/// dt → 0 limit — the bound, the one the tracking runs' step meets — taken as the
/// same search with every run at a tenth of the tracking run's default step throughout
/// (1.2e-5 s since issue 16's round seven; the dt/20 search is within 0.004 % of it on the
/// study's designs). On the cases where the step study (`search_transient_study
/// step_study`, 9 designs × 3 modes) measured the largest changes in earlier rounds — the
/// 8 mm pistons active-active at ±4° (0.248 % then; round seven's 2e-4 s steps: 0.038 %),
/// gear 3 with lead 1.5 mm active-active at ±20° (0.225 %; now 0.022 %) — and the prototype
/// active-damped (0.112 % / 0.131 %; now 0.086 % / 0.062 %). The
/// reference runs without the tracking run as its first point (all its runs at the fine
/// step); the explorer's search has it (at the tracking run's step), as here.
#[test]
fn search_steps_are_within_the_bound_of_the_dt_limit() {
    use meha_core::scenario::run::{DT_MAX, DT_SAFETY};
    let tenth = response::SineSteps {
        window_s: DT_MAX / 10.0,
        window_safety: DT_SAFETY / 10.0,
        transient_s: DT_MAX / 10.0,
        transient_safety: DT_SAFETY / 10.0,
    };
    let cases = [
        (
            plant_cases::with_design(&[("output_piston_mm", 8.0)]),
            Mode::ActiveActive,
        ),
        (
            plant_cases::with_design(&[("gear_ratio", 3.0), ("lead_mm", 1.5)]),
            Mode::ActiveActive,
        ),
        (plant_cases::prototype(), Mode::ActiveDamped),
    ];
    let tracked: Vec<_> = cases
        .iter()
        .map(|((s, z), m)| tracking(s, z, *m).unwrap())
        .collect();
    let jobs: Vec<BandwidthJob<'_>> = cases
        .iter()
        .zip(&tracked)
        .map(|(((spec, sizing), mode), t)| BandwidthJob {
            spec,
            sizing,
            mode: *mode,
            gains: resolve_gains(spec, sizing, *mode, None).unwrap(),
            tracking: Some(t),
            nonlinear: true,
        })
        .collect();
    let fine: Vec<BandwidthJob<'_>> = jobs
        .iter()
        .map(|j| BandwidthJob {
            tracking: None,
            ..*j
        })
        .collect();
    let got = response::bandwidths_many(&jobs);
    let limit = response::bandwidths_many_at(&fine, |_| Some(tenth));
    for ((g, r), j) in got.iter().zip(&limit).zip(&jobs) {
        let (g, r) = (g.as_ref().unwrap(), r.as_ref().unwrap());
        for (a, b) in [
            (g.small_signal.unwrap(), r.small_signal.unwrap()),
            (g.large_signal.unwrap(), r.large_signal.unwrap()),
        ] {
            let d = (a.bandwidth_hz / b.bandwidth_hz - 1.0).abs();
            eprintln!(
                "{:?} piston {} mm, gear {}: {:.4} Hz against {:.4} Hz at dt/10: {:.3} %",
                j.mode,
                j.spec.design.output_piston_mm,
                j.spec.design.gear_ratio,
                a.bandwidth_hz,
                b.bandwidth_hz,
                100.0 * d
            );
            assert!(d < 5e-3, "{:?}: {a:?} vs {b:?}", j.mode);
        }
    }
}

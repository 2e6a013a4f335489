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

/// The spread's lever-18 mm design with lead 1.5 mm, gear 2 and 5 mm output pistons, still
/// settling after 0.2 s at ±20° (its ±20° lag at the bandwidth: 45.05° in the first period,
/// 51.14° in the next; active-damped 45.11° → 51.19°; at earlier steps 64.4° / 67.6° after
/// seven periods).
fn settling_design() -> Spec {
    let mut spec = Spec::prototype();
    spec.design.lead_mm = 1.5;
    spec.design.gear_ratio = 2.0;
    spec.design.output_piston_mm = 5.0;
    spec.design.shaft_mm = 2.5;
    spec.design.lever_mm = 18.0;
    spec
}

/// The searches close to 1 %: lo meets the criterion, hi fails it, hi/lo ≤ 1.01 and the
/// reported bandwidth lies between them (checked by scalar runs at lo and hi at the
/// searches' own steps, [`response::search_steps`]: the batch's lanes give the scalar
/// bits, so these are the runs the search saw).
#[test]
fn searches_bracket_the_bandwidth_to_one_percent() {
    let spec = settling_design();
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

    let spec = settling_design();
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
/// 8 mm pistons active-active at ±4° (0.248 % then; round seven's 2e-4 s steps: 0.038 %;
/// round eight's 3e-4 s ±4° transient: 0.056 %), gear 3 with lead 1.5 mm active-active at
/// ±20° (0.225 %; 0.022 %; round eight's 3e-4 / 4e-4 s ±20° steps: 0.063 %) — and the
/// prototype active-damped (0.112 % / 0.131 %; 0.086 % / 0.062 %; 0.109 % / 0.037 %). The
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

/// Every `every`-th design of `examples/quick.toml`'s grid (the prototype with its six design
/// axes; `shaft`/`levers`: only those values, as the tuning cut of docs/MODEL.md "How the
/// search steps") that sizes and is feasible (the explorer's `ok` rows are simulated).
fn quick_cut(every: usize, shaft: Option<f64>, levers: &[f64]) -> Vec<(Spec, Sizing)> {
    meha_tests::quick_grid(every, |[_, _, _, _, sh, lever]| {
        shaft.is_none_or(|s| (s - sh).abs() <= 1e-9)
            && (levers.is_empty() || levers.contains(&lever))
    })
}

/// The study's setting `k` from the environment, else `d`.
fn env_or(k: &str, d: f64) -> f64 {
    std::env::var(k)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(d)
}

/// Issue 16's study of the searches' scouts (docs/MODEL.md, "How the search steps"): the
/// production searches (`bandwidths_many`'s jobs, the tracking run as the ±20° search's
/// first point) of a cut of `examples/quick.toml` — by default the tuning cut (shaft 3 mm,
/// levers 21.5/25/30 mm, every `QUICK_EVERY`-th, default 1), with `SPREAD=1` the bench's
/// spread, with `DESIGNS` the designs listed — unscouted and scouted (`TR4`, `COARSE4`, `BRACKET4` and `TR20`, `COARSE20`,
/// `BRACKET20`: the [`response::Scouts`] at ±4° and ±20°, default the adopted ones): runs
/// and plant steps per search, the searches' change of bandwidth (median, p99, max), and
/// that every final bracket is within 1 % with its bandwidth inside (asserted).
/// `cargo test --release --test frequency_response scouts_study -- --ignored --nocapture`.
#[test]
#[ignore = "a study (≈ 1 min in release): run with --ignored --nocapture"]
fn scouts_study() {
    // `DESIGNS`: explicit designs instead, "lead,gear,input,output,shaft,lever;…".
    let designs = if let Ok(list) = std::env::var("DESIGNS") {
        meha_tests::designs_listed(&list)
    } else if std::env::var_os("SPREAD").is_some() {
        meha_tests::spread(80)
            .into_iter()
            .filter_map(|s| {
                let z = meha_core::size(&s).ok()?;
                Some((s, z))
            })
            .collect()
    } else {
        quick_cut(
            env_or("QUICK_EVERY", 1.0) as usize,
            Some(3.0),
            &[21.5, 25.0, 30.0],
        )
    };
    let modes = [Mode::ActiveActive, Mode::ActiveDamped];
    let jobs: Vec<(&Spec, &Sizing, Mode)> = designs
        .iter()
        .flat_map(|(s, z)| modes.map(|m| (s, z, m)))
        .collect();
    let tracked = meha_core::scenario::tracking_many(&jobs);
    let bj: Vec<BandwidthJob<'_>> = jobs
        .iter()
        .zip(&tracked)
        .filter_map(|(&(spec, sizing, mode), t)| {
            Some(BandwidthJob {
                spec,
                sizing,
                mode,
                gains: resolve_gains(spec, sizing, mode, None).ok()?,
                tracking: Some(t.as_ref().ok()?),
                nonlinear: true,
            })
        })
        .collect();
    let (s4, s20) = (response::SMALL_SIGNAL_SCOUTS, response::LARGE_SIGNAL_SCOUTS);
    let small = response::Scouts {
        transient_s: env_or("TR4", s4.transient_s),
        base: s4.base,
        coarsen: env_or("COARSE4", s4.coarsen),
        safety: env_or("SAFETY4", s4.safety),
        bracket: env_or("BRACKET4", s4.bracket),
        shift: env_or("SHIFT4", s4.shift),
        step: std::env::var("STEP4")
            .ok()
            .and_then(|v| v.parse().ok())
            .or(s4.step),
    };
    let large = response::Scouts {
        transient_s: env_or("TR20", s20.transient_s),
        base: s20.base,
        coarsen: env_or("COARSE20", s20.coarsen),
        safety: env_or("SAFETY20", s20.safety),
        bracket: env_or("BRACKET20", s20.bracket),
        shift: env_or("SHIFT20", s20.shift),
        step: std::env::var("STEP20")
            .ok()
            .and_then(|v| v.parse().ok())
            .or(s20.step),
    };
    let scouts = |a: f64| {
        if (a - 20.0).abs() < 1e-9 {
            Some(large).filter(|s| s.transient_s > 0.0)
        } else {
            Some(small).filter(|s| s.transient_s > 0.0)
        }
    };
    if std::env::var_os("BIAS").is_some() {
        // The ±4° searches alone, traced: where the scouts put the crossing (the centre of
        // the first two definition runs) against the search's bandwidth.
        let sj: Vec<response::SearchJob<'_>> = bj
            .iter()
            .map(|j| {
                let lin = linear_bandwidth(
                    &response::linear_loop(j.spec, j.sizing, j.mode, j.gains).unwrap(),
                );
                let sat =
                    response::saturation_hz(j.spec, j.sizing, j.mode, SMALL_SIGNAL_AMPLITUDE_DEG)
                        .unwrap();
                let l = response::LINEAR_GUESS * lin.bandwidth_hz;
                response::SearchJob {
                    spec: j.spec,
                    sizing: j.sizing,
                    mode: j.mode,
                    gains: j.gains,
                    amplitude_deg: SMALL_SIGNAL_AMPLITUDE_DEG,
                    guess_hz: if sat > 0.0 {
                        l.min(response::SMALL_GUESS * sat)
                    } else {
                        l
                    },
                    step: response::GUESS_STEP,
                    known: None,
                    slope: None,
                    steps: response::search_steps(SMALL_SIGNAL_AMPLITUDE_DEG),
                }
            })
            .collect();
        let mut e: Vec<f64> = response::search_many_traced(&sj, |_| Some(small))
            .iter()
            .filter_map(|(r, t)| {
                let r = r.as_ref().ok()?;
                let d: Vec<f64> = t
                    .iter()
                    .filter(|x| !x.scout)
                    .map(|x| x.frequency_hz)
                    .collect();
                (d.len() >= 2 && r.bandwidth_hz > 0.0)
                    .then(|| 100.0 * (r.bandwidth_hz / (d[0] * d[1]).sqrt()).ln())
            })
            .collect();
        e.sort_by(f64::total_cmp);
        let q = |p: f64| e[((e.len() - 1) as f64 * p).round() as usize];
        eprintln!(
            "±4° bandwidth / scouts' crossing − 1 (%): p1 {:.3}, p10 {:.3}, p25 {:.3}, median {:.3}, p75 {:.3}, p90 {:.3}, p99 {:.3}",
            q(0.01),
            q(0.1),
            q(0.25),
            q(0.5),
            q(0.75),
            q(0.9),
            q(0.99)
        );
    }
    let base = response::bandwidths_many_scouted(&bj, response::search_steps, |_| None);
    let new = response::bandwidths_many_scouted(&bj, response::search_steps, scouts);
    eprintln!(
        "{} (design, mode); scouts ±4° {small:?}, ±20° {large:?}",
        bj.len()
    );
    for (k, name) in ["±4°", "±20°"].iter().enumerate() {
        let (mut runs, mut steps, mut n) = ([0usize; 2], [0usize; 2], 0usize);
        let (mut scouts, mut hist, mut shist) = (0usize, [0usize; 12], [0usize; 12]);
        let mut d = Vec::new();
        let mut status = 0;
        for (b, s) in base.iter().zip(&new) {
            let (Ok(b), Ok(s)) = (b, s) else {
                assert_eq!(b.is_ok(), s.is_ok());
                continue;
            };
            let pick = |x: &Bandwidths| {
                if k == 0 {
                    x.small_signal
                } else {
                    x.large_signal
                }
            };
            let (Some(b), Some(s)) = (pick(b), pick(s)) else {
                continue;
            };
            n += 1;
            scouts += s.scouts;
            hist[(s.runs - s.scouts).min(11)] += 1;
            shist[s.scouts.min(11)] += 1;
            for (i, r) in [b, s].iter().enumerate() {
                runs[i] += r.runs;
                steps[i] += r.steps;
                if r.lo_hz > 0.0 && r.hi_hz < response::CEILING_HZ {
                    assert!(r.hi_hz / r.lo_hz <= BRACKET, "{r:?}");
                    assert!(r.lo_hz <= r.bandwidth_hz && r.bandwidth_hz <= r.hi_hz);
                }
            }
            if (b.bandwidth_hz > 0.0) != (s.bandwidth_hz > 0.0)
                || (b.bandwidth_hz >= response::CEILING_HZ)
                    != (s.bandwidth_hz >= response::CEILING_HZ)
            {
                status += 1;
            }
            if b.bandwidth_hz > 0.0 {
                d.push((s.bandwidth_hz / b.bandwidth_hz - 1.0).abs());
            }
        }
        d.sort_by(f64::total_cmp);
        let q = |p: f64| 100.0 * d[((d.len() - 1) as f64 * p).round() as usize];
        let per = |x: usize| x as f64 / n.max(1) as f64;
        eprintln!(
            "{name}: {n} searches; runs {:.2} → {:.2}, plant steps {:.0} → {:.0} ({:+.1} %); \
             bandwidth change median {:.3} %, p99 {:.3} %, max {:.3} %; {status} changed floor/ceiling; \
             {:.2} scouts per search ({}), definition runs {}",
            per(runs[0]),
            per(runs[1]),
            per(steps[0]),
            per(steps[1]),
            100.0 * (steps[1] as f64 / steps[0] as f64 - 1.0),
            q(0.5),
            q(0.99),
            q(1.0),
            per(scouts),
            shist
                .iter()
                .enumerate()
                .filter(|x| *x.1 > 0)
                .map(|(r, c)| format!("{r}: {:.1} %", 100.0 * *c as f64 / n as f64))
                .collect::<Vec<_>>()
                .join(", "),
            hist.iter()
                .enumerate()
                .filter(|x| *x.1 > 0)
                .map(|(r, c)| format!("{r}: {:.1} %", 100.0 * *c as f64 / n as f64))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
}

/// A scouted search (issue 16, [`response::Scouts`]) ends on a bracket of *definition* runs:
/// lo and hi are frequencies of runs with the definition's 0.2 s transient at the search's
/// steps (the scouts never become an end), lo meets and hi fails, hi/lo ≤ 1.01, the
/// bandwidth inside; the scouts ran first, each cheaper than any definition run of its
/// search (coarser steps), and `runs`, `scouts` and `steps` count every run, scouts
/// included; at ±4° the second scout is the scouts' own first step ([`response::Scouts::step`])
/// from the guess. On the prototype and the spread's settling design, both modes, ±4° and ±20°.
/// Exact checks (counts and frequencies compared bit for bit).
#[test]
fn scouted_searches_end_on_definition_runs_and_count_their_scouts() {
    let specs = [Spec::prototype(), settling_design()];
    let sized: Vec<(Spec, Sizing)> = specs
        .iter()
        .map(|s| (s.clone(), meha_core::size(s).unwrap()))
        .collect();
    let mut jobs = Vec::new();
    for (spec, sizing) in &sized {
        for mode in [Mode::ActiveActive, Mode::ActiveDamped] {
            let gains = resolve_gains(spec, sizing, mode, None).unwrap();
            let lin = linear_bandwidth(&response::linear_loop(spec, sizing, mode, gains).unwrap());
            for (amplitude, guess, slope) in [
                (SMALL_SIGNAL_AMPLITUDE_DEG, 0.95, None),
                (20.0, 0.4, Some(response::LARGE_SIGNAL_SLOPE)),
            ] {
                jobs.push(response::SearchJob {
                    spec,
                    sizing,
                    mode,
                    gains,
                    amplitude_deg: amplitude,
                    guess_hz: guess * lin.bandwidth_hz,
                    step: response::GUESS_STEP,
                    known: None,
                    slope,
                    steps: response::search_steps(amplitude),
                });
            }
        }
    }
    for (j, (r, trace)) in jobs
        .iter()
        .zip(response::search_many_traced(&jobs, response::search_scouts))
    {
        let r = r.unwrap();
        let what = format!("{:?} ±{}°: {r:?}", j.mode, j.amplitude_deg);
        assert_eq!(r.runs, trace.len(), "{what}");
        assert_eq!(r.scouts, trace.iter().filter(|t| t.scout).count(), "{what}");
        assert_eq!(
            r.steps,
            trace.iter().map(|t| t.steps).sum::<usize>(),
            "{what}"
        );
        assert!(r.scouts > 0 && trace[0].scout, "{what}");
        if let Some(step) = response::search_scouts(j.amplitude_deg).and_then(|s| s.step) {
            // The scouts' own first step from the guess (round nine: ×1.03 at ±4°, their
            // bracket), up or down; 1e-12: ln and exp of the factor.
            let r = (trace[1].frequency_hz / trace[0].frequency_hz).ln().abs();
            assert!(
                trace[1].scout && (r / step.ln() - 1.0).abs() < 1e-12,
                "{what}"
            );
        }
        let (scouts, defs): (Vec<&response::SearchRun>, Vec<_>) =
            trace.iter().partition(|t| t.scout);
        let cheapest_def = defs.iter().map(|t| t.steps).min().unwrap();
        assert!(scouts.iter().all(|t| t.steps < cheapest_def), "{what}");
        let end = |f: f64| {
            defs.iter()
                .find(|t| t.frequency_hz.to_bits() == f.to_bits())
                .and_then(|t| t.point)
                .unwrap_or_else(|| panic!("{f} Hz is no definition run: {what}"))
        };
        assert!(end(r.lo_hz).meets_criterion(), "{what}");
        assert!(!end(r.hi_hz).meets_criterion(), "{what}");
        assert!(r.hi_hz / r.lo_hz <= BRACKET, "{what}");
        assert!(
            r.lo_hz <= r.bandwidth_hz && r.bandwidth_hz <= r.hi_hz,
            "{what}"
        );
    }
}

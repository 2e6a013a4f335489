//! Validation of the nonlinear closed-loop plant against the thesis (issue 3, tests 1–9)
//! and the step-size convergence study of docs/MODEL.md. Every tolerance is stated and
//! justified where it is asserted. Run in release: `cargo test --release --test plant_validation`.

use meha_core::params::Mode;
use meha_core::plant::{Gains, INCREMENTS_PER_REV};
use meha_core::scenario::{
    self, CommandUnit, GainsChoice, Metrics, Run, Scenario, SineStart, Trace,
};
use meha_core::{SimError, Sizing, Spec};
use meha_tests::plant_cases::{self, EXTREMES};
use std::f64::consts::PI;
use std::fmt::Write as _;

fn sine(amplitude: f64, f: f64, duration: Option<f64>, start: SineStart) -> Scenario {
    Scenario::Sine {
        amplitude,
        unit: CommandUnit::Deg,
        frequency_hz: f,
        duration_s: duration,
        start,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn traced(spec: &Spec, sizing: &Sizing, run: &Run) -> (Metrics, Trace) {
    let mut tr = Trace {
        every: 1,
        ..Trace::default()
    };
    let m = scenario::simulate(spec, sizing, run, Some(&mut tr)).expect("run");
    (m, tr)
}

/// Test 1: Table 6-7, the prototype in the vice (Fig. 6-3), a step of 18333 increments.
#[test]
fn table_6_7_step_response() {
    let (spec, sizing) = plant_cases::prototype_in_vice();
    let mut run = Run::new(
        Scenario::Step {
            amplitude: 18333.0,
            unit: CommandUnit::Increments,
            at_s: 0.0,
            duration_s: Some(0.4),
        },
        Mode::Single,
    );
    run.gains = Some(plant_cases::table_6_7_gains());
    let m = scenario::simulate(&spec, &sizing, &run, None).unwrap();
    eprintln!("Table 6-7 (model column 43 ms / 200 inc / 140 ms): {m:#?}");
    // The tolerance: 25 % of the thesis model's values (the thesis's own model and
    // prototype differ by 14–28 %, and the gains are not printed).
    let rise = m.rise_time_s.unwrap();
    let over = m.overshoot_increments.unwrap();
    let settle = m.settling_time_s.unwrap();
    assert!(rel(rise, 0.043) < 0.25, "rise {rise}");
    assert!(rel(over, 200.0) < 0.25, "overshoot {over}");
    assert!(rel(settle, 0.140) < 0.25, "settling {settle}");
    // Increments and degrees report the same overshoot (via N at the output).
    let od = m.overshoot_deg.unwrap();
    let n = sizing.reduction_ratio_nominal;
    assert!(rel(od, (over * 2.0 * PI / INCREMENTS_PER_REV / n).to_degrees()) < 1e-9);

    // With the test load (4 Nm at 20°, 0.015 kg·m²) the same gains still settle; the
    // hinge moment costs ~1.2 A of the 28 V budget, so the voltage-limited rise is slower
    // (bounded by the rise at the no-load speed and twice the no-load rise).
    let (spec, sizing) = plant_cases::prototype();
    let ml = scenario::simulate(&spec, &sizing, &run, None).unwrap();
    eprintln!("with load: {ml:#?}");
    let rise_l = ml.rise_time_s.unwrap();
    assert!(rise_l > rise && rise_l < 2.0 * rise, "loaded rise {rise_l}");
    assert!(ml.settling_time_s.is_some(), "loaded step settles");
    assert!(ml.steady_error_deg.unwrap().abs() < 0.02 * 20.0);
}

/// Test 2: the incompressible, frictionless, leakage-free limit is the simplified model of
/// sec. 3.3: the peak motor speed in steady tracking is N δ_max 2πf (Table 4-2's column).
#[test]
fn simplified_limit_peak_motor_speed() {
    let (spec, sizing) = plant_cases::simplified(Spec::prototype());
    let mut run = Run::new(sine(20.0, 3.0, None, SineStart::Crest), Mode::Single);
    // Tight tracking gains so the controller's amplitude ratio is within 0.5 % of 1.
    run.gains = Some(GainsChoice::Explicit(Gains {
        kp_position: 400.0,
        ki_position: 0.0,
        kp_speed: 0.2,
        ki_speed: 120.0,
    }));
    let (m, tr) = traced(&spec, &sizing, &run);
    let peak = tr
        .t_s
        .iter()
        .zip(&tr.motor_speed_rad_per_s)
        .filter(|(t, _)| **t > scenario::run::TRANSIENT_S)
        .fold(0.0_f64, |a, (_, w)| a.max(w.abs()));
    let n = sizing.reduction_ratio_nominal;
    let ideal = n * 20f64.to_radians() * 2.0 * PI * 3.0;
    let table_rpm = 6928.0; // Table 4-2, N = 110
    let peak_rpm = peak * 60.0 / (2.0 * PI);
    eprintln!(
        "peak {peak_rpm:.0} rpm, N δ ω = {:.0} rpm, Table 4-2 {table_rpm}; {m:?}",
        ideal * 60.0 / (2.0 * PI)
    );
    // 2 %: the tolerance (Table 4-2 itself is 0.25 % above N δ ω).
    assert!(rel(peak_rpm, table_rpm) < 0.02);
    assert!(rel(peak, ideal) < 0.02);
}

/// Test 3: Table 4-2's sweep N = 70…140 with the simplified model, in steady tracking.
#[test]
fn table_4_2_trends() {
    let mut rows = Vec::new();
    // Columns: load inertia 0.015 (sec. 5.4) crest start | 0.015 rest start | 0.0015
    // (Table 2-2) crest | 0.0015 rest; each "window V, I (whole-run V, I) peak rpm".
    eprintln!("   N  per column: V I (whole-run V I) rpm            [Table 4-2: V I rpm]");
    let table = [
        (70.0, 30.0, 3.0, 4500.0),
        (80.0, 28.6, 1.88, 5020.0),
        (90.0, 27.65, 1.64, 5670.0),
        (100.0, 27.2, 1.43, 6265.0),
        (110.0, 28.03, 1.27, 6928.0),
        (120.0, 29.96, 1.12, 7555.0),
        (130.0, 30.0, 1.18, 8170.0),
        (140.0, 30.0, 2.4, 8760.0),
    ];
    for (n, tv, ti, tw) in table {
        let mut line = format!("{n:5.0}");
        for (inertia, start) in [
            (0.015, SineStart::Crest),
            (0.015, SineStart::Rest),
            (0.0015, SineStart::Crest),
            (0.0015, SineStart::Rest),
        ] {
            let mut spec = Spec::prototype();
            spec.design.gear_ratio = 2.0 * n / 109.99;
            spec.load.inertia_kg_m2 = inertia;
            let (spec, sizing) = plant_cases::simplified(spec);
            let run = Run::new(sine(20.0, 3.0, Some(1.1), start), Mode::Single);
            let (m, tr) = traced(&spec, &sizing, &run);
            let w = tr
                .motor_speed_rad_per_s
                .iter()
                .fold(0.0_f64, |a, w| a.max(w.abs()))
                * 60.0
                / (2.0 * PI);
            let iall = tr.current_a.iter().fold(0.0_f64, |a, w| a.max(w.abs()));
            let vall = tr.voltage_v.iter().fold(0.0_f64, |a, w| a.max(w.abs()));
            let _ = write!(
                line,
                " | {:5.2} {:5.3} ({vall:5.2} {iall:5.3}) {w:5.0}",
                m.peak_voltage_v, m.peak_current_a
            );
            if inertia < 0.01 && start == SineStart::Crest {
                rows.push((n, m.peak_voltage_v, m.peak_current_a));
            }
        }
        eprintln!("{line}     [{tv} {ti} {tw}]");
    }
    // Peak current falls with N until the voltage saturates (N ≤ 120 in Table 4-2).
    for w in rows.windows(2).filter(|w| w[1].0 <= 120.0) {
        assert!(w[1].2 < w[0].2, "current must fall with N: {w:?}");
    }
    // Asserted on the 0.0015 kg·m² load of Table 2-2 (the benchmark of sec. 4.2): with sec.
    // 5.4's 0.015 the surface inertia cancels half the hinge spring at 3 Hz (K − Iω² = 6.1 of
    // 11.5 Nm/rad) and the voltage rises monotonically with N (printed above).
    // Peak voltage is U-shaped with its minimum inside 80…120 and reaches the supply limit
    // (28 V) at the high end (1e-9: the limit is a clamp, hit exactly). Table 4-2's 3 A / 30 V
    // at N = 70 are start-up transients (the rest-start whole-run maxima show them), not
    // steady tracking.
    let (n_min, v_min, _) = rows
        .iter()
        .copied()
        .fold((0.0, f64::MAX, 0.0), |a, r| if r.1 < a.1 { r } else { a });
    assert!(
        (80.0..=120.0).contains(&n_min),
        "voltage minimum at N = {n_min}"
    );
    assert!(rows[0].1 > v_min && rows[rows.len() - 1].1 > v_min);
    assert!(
        rows[rows.len() - 1].1 >= 28.0 - 1e-9,
        "N = 140 reaches the supply limit"
    );
}

/// Test 4: holding 4 Nm at 20° (sec. 6.2): the current lies within the static friction band
/// around eq. 6-7's 1.16 A, and that band is wide enough to explain the measured ≈ 1 A.
#[test]
fn holding_current_within_friction_bounds() {
    use meha_core::plant::seals;
    for model in [1.0, 0.0] {
        let (mut spec, _) = plant_cases::prototype();
        spec.design.friction_model = model;
        let sizing = meha_core::size(&spec).unwrap();
        let run = Run::new(
            Scenario::Step {
                amplitude: 20.0,
                unit: CommandUnit::Deg,
                at_s: 0.0,
                duration_s: Some(1.0),
            },
            Mode::Single,
        );
        let (_, tr) = traced(&spec, &sizing, &run);
        let i = *tr.current_a.last().unwrap();
        let d = &spec.design;
        let kt = spec.motor.torque_constant_nm_per_a;
        let screw = sizing.lead_m_per_rad / sizing.gear_ratio;
        // Static friction of the input side (at the motor) and of the output piston (referred
        // to the motor by volume continuity, × 2A_ip·screw/A), at the final pressures (at rest:
        // the input chambers at their nodes), as a motor current.
        let (pa, pb) = (*tr.p_a_pa.last().unwrap(), *tr.p_b_pa.last().unwrap());
        let fm = seals::motor(d, screw, sizing.gear_ratio).at(pa.abs() + pb.abs(), 0.0);
        let fo = seals::output(d).at(pa.abs() + pb.abs(), (pa - pb).abs());
        let i_fric =
            (fm.fs + fo.fs * sizing.area_input_side_m2 * screw / sizing.area_output_m2) / kt;
        let eq_6_7 = sizing.holding_current_a; // T/(N K_t) with the nominal N
        // The exact moment arm at the end position (sin θ < 1) needs slightly more current.
        let deflection = tr.deflection_deg.last().unwrap().to_radians();
        let arm = meha_core::sizing::transmission::lever_kinematics(
            sizing.lever_m,
            sizing.neutral_length_m,
            deflection,
        )
        .unwrap()
        .1;
        let exact =
            sizing.hinge_moment_slope_nm_per_rad * deflection * screw * sizing.area_input_side_m2
                / (sizing.area_output_m2 * arm)
                / kt;
        eprintln!(
            "friction model {model}: holding current {i:.3} A; eq. 6-7 {eq_6_7:.3} A; exact arm \
             {exact:.3} A; static friction ±{i_fric:.3} A at {:.2} / {:.2} MPa; measured ≈ 1 A",
            pa / 1e6,
            pb / 1e6
        );
        assert!((eq_6_7 - 1.16).abs() < 0.01); // eq. 6-7 printed to 3 digits
        assert!((i - exact).abs() <= i_fric, "{i} vs {exact} ± {i_fric}");
        assert!((i - eq_6_7).abs() <= i_fric + (exact - eq_6_7).abs());
        // The thesis's "about 1 A" (Fig. 6-8) lies within the band: friction helps to hold.
        assert!((1.0 - exact).abs() <= i_fric);
    }
}

/// Test 4b: sec. 6.2's combined friction test through the plant: the whole MEHA in the vice
/// driven at a constant motor speed draws eq. 6-4's steady current, 0.33 A (130 N at the nut):
/// input seals, drivetrain, the output piston's seals on the ΔP that moves it, channel drops.
#[test]
fn combined_friction_test_current_of_eq_6_4() {
    for (model, rpm) in [(1.0, 1000.0), (1.0, 3000.0), (0.0, 1000.0)] {
        let (mut spec, _) = plant_cases::prototype_in_vice();
        spec.design.friction_model = model;
        let sizing = meha_core::size(&spec).unwrap();
        // A ramp of the motor angle at `rpm` from 0.05 s, for 2.5 mm of the nut (6.7 mm of
        // the output piston's 8.5 mm stroke), in increments.
        let screw = sizing.lead_m_per_rad / sizing.gear_ratio;
        let rate = rpm / 60.0 * INCREMENTS_PER_REV;
        let t_ramp = 2.5e-3 / (rpm / 60.0 * 2.0 * PI * screw);
        let run = Run::new(
            Scenario::Series {
                t_s: vec![0.0, 0.05, 0.05 + t_ramp],
                values: vec![0.0, 0.0, t_ramp * rate],
                unit: CommandUnit::Increments,
            },
            Mode::Single,
        );
        let (_, tr) = traced(&spec, &sizing, &run);
        // The steady part: the last half of the ramp.
        let (mut sum, mut n, mut w) = (0.0, 0.0, 0.0);
        for k in 0..tr.t_s.len() {
            if tr.t_s[k] > 0.05 + 0.5 * t_ramp && tr.t_s[k] <= 0.05 + t_ramp {
                sum += tr.current_a[k];
                w += tr.motor_speed_rad_per_s[k];
                n += 1.0;
            }
        }
        let (i, w) = (sum / n, w / n * 60.0 / (2.0 * PI));
        let at_nut = i * spec.motor.torque_constant_nm_per_a / screw;
        eprintln!(
            "friction model {model}, {w:.0} rpm: steady current {i:.4} A = {at_nut:.1} N at the nut \
             (eq. 6-4: 0.33 A, 130 N)"
        );
        assert!((w - rpm).abs() < 0.01 * rpm, "speed {w}");
        // Eq. 6-4's current is printed to 0.01 A (±0.005 A) and the test's readings scatter
        // ±0.01 A over speed (Table 6-4); the model adds the channel drops at the test speed
        // (≈ 1 N at the nut at 1000 rpm, 3 N at 3000 rpm): 0.015 A.
        assert!((i - 0.33).abs() < 0.015, "{i} A");
    }
}

/// Test 5: leakage creep with the motor held and the load held by pressure reproduces Table
/// 6-6's rates.
#[test]
fn leakage_creep_matches_table_6_6() {
    // (ΔP MPa, leakage rate m³/s) of Table 6-6.
    for (dp_mpa, rate) in [
        (2.0, 4.12e-13),
        (4.0, 7.66e-13),
        (6.0, 1.18e-12),
        (8.0, 1.59e-12),
    ] {
        let mut spec = Spec::prototype();
        // Table 6-6's coefficient is the total measured creep; the external path is off so
        // the modelled creep is the internal leakage alone, and the output piston's static
        // friction is off (the fixed model with zero output force: its seals' 16 N at 8 MPa,
        // a 0.75 MPa band, would hold the piston for minutes).
        spec.design.external_leakage_m3_per_pa_s = 0.0;
        spec.design.friction_model = 0.0;
        spec.design.output_static_friction_n = 0.0;
        spec.design.output_kinetic_friction_n = 0.0;
        let delta0 = 10f64.to_radians();
        let sizing0 = meha_core::size(&spec).unwrap();
        let arm0 = meha_core::sizing::transmission::lever_kinematics(
            sizing0.lever_m,
            sizing0.neutral_length_m,
            delta0,
        )
        .unwrap()
        .1;
        let slope = dp_mpa * 1e6 * sizing0.area_output_m2 * arm0 / delta0; // Nm/rad
        spec.load.hinge_moment_slope_nm_per_deg = slope.to_radians();
        let sizing = meha_core::size(&spec).unwrap();
        let run = Run::new(
            Scenario::Series {
                t_s: vec![0.0, 3.0],
                values: vec![10.0, 10.0],
                unit: CommandUnit::Deg,
            },
            Mode::Single,
        );
        let (_, tr) = traced(&spec, &sizing, &run);
        let at = |t: f64| tr.t_s.iter().position(|x| *x >= t).unwrap();
        let (i1, i2) = (at(1.0), tr.t_s.len() - 1);
        let ddelta = (tr.deflection_deg[i1] - tr.deflection_deg[i2]).to_radians();
        let q = sizing.area_output_m2 * arm0 * ddelta / (tr.t_s[i2] - tr.t_s[i1]);
        let dp = tr.p_a_pa[i2] - tr.p_b_pa[i2];
        eprintln!(
            "ΔP {dp_mpa} MPa (model {:.3}): creep flow {q:.3e} m³/s, Table 6-6 {rate:.3e}",
            dp / 1e6
        );
        // 10 %: the tolerance; Table 6-6's rows scatter ±4 % around their average
        // coefficient, which the model uses.
        assert!(rel(q, rate) < 0.10, "{q} vs {rate}");
    }
}

/// Test 6: over whole periods, electrical energy in = mechanical work + resistive, friction,
/// throttling and refeed losses + the change of the stored energy (kinetic, magnetic,
/// hydraulic, accumulator).
#[test]
fn energy_balance_over_whole_periods() {
    let (spec, sizing) = plant_cases::prototype();
    for mode in Mode::ALL {
        let mut run = Run::new(
            sine(20.0, 3.0, Some(0.1 + 3.0 / 3.0), SineStart::Crest),
            mode,
        );
        run.dt_s = Some(2.5e-5);
        let mut tr = Trace::with_max_points(10);
        let (_, e) = scenario::simulate_with_energy(&spec, &sizing, &run, Some(&mut tr)).unwrap();
        assert_eq!(e, tr.energy);
        eprintln!(
            "{mode:?}: {e:?}; residual {:.4} % of the input",
            100.0 * e.residual_j() / e.electrical_j
        );
        // 0.02 %: the residue is the O(dt) splitting of the scheme (controller, electrics and
        // mechanics advance in sequence within a step); measured ≤ 0.0006 % at dt = 2.5e-5 s
        // (≤ 0.033 % while the hinge work was booked at the step's mean rate, test 6c).
        assert!(e.residual_j().abs() < 2e-4 * e.electrical_j);
        assert!(e.friction_input_j > 0.0 && e.resistive_j > 0.0 && e.throttling_j > 0.0);
    }
}

/// Test 6b: the budget closes on a step response too, where the stored energy does not
/// return to its start (the loaded lever ends at 20° holding 4 Nm by pressure; the unloaded
/// prototype refeeds its low side while the output piston's friction is overcome), and it is
/// computed without a trace exactly as with one.
#[test]
fn energy_balance_closes_on_a_step() {
    for (name, (spec, sizing)) in [
        ("loaded", plant_cases::prototype()),
        ("in the vice", plant_cases::prototype_in_vice()),
    ] {
        for mode in Mode::ALL {
            let run = Run::new(
                Scenario::Step {
                    amplitude: 20.0,
                    unit: CommandUnit::Deg,
                    at_s: 0.0,
                    duration_s: Some(0.4),
                },
                mode,
            );
            let (m, e) = scenario::simulate_with_energy(&spec, &sizing, &run, None).unwrap();
            let mut tr = Trace::with_max_points(50);
            let (m2, e2) =
                scenario::simulate_with_energy(&spec, &sizing, &run, Some(&mut tr)).unwrap();
            assert_eq!((m, e), (m2, e2), "a trace changes nothing");
            let stored = e.stored_kinetic_j
                + e.stored_magnetic_j
                + e.stored_hydraulic_j
                + e.stored_accumulator_j;
            eprintln!(
                "step 20° {name} {mode:?}: in {:.4} J, stored {stored:.5} J, refeed {:.2e} J, \
                 residual {:.4} % ({e:?})",
                e.electrical_j,
                e.refeed_j,
                100.0 * e.residual_j() / e.electrical_j
            );
            assert!(e.electrical_j > 0.0);
            // 0.02 %: O(dt) splitting of the scheme over a run dominated by one acceleration
            // and one stop (measured ≤ 0.0066 % at the default step; ≤ 0.016 % while the
            // hinge work was booked at the step's mean rate, test 6c).
            assert!(
                e.residual_j().abs() < 2e-4 * e.electrical_j,
                "{name} {mode:?}: residual {} J of {} J",
                e.residual_j(),
                e.electrical_j
            );
        }
    }
}

/// Test 6c: the budget closes at the default step of a tracking run (±20° at 3 Hz, the
/// scenario `meha.simulate` runs by default) on the prototype with levers 20/25/30 mm in every
/// mode, the runs whose residue (0.056–0.131 % of the input) was found by the Python test in
/// round four of issue 16. It was the hinge work booked at the step's mean rate instead of as
/// the change of the hinge spring's ½ k δ², ½ k dt ∫δ̇² dt too much (docs/MODEL.md,
/// "Integrator and step size").
#[test]
fn energy_balance_closes_on_tracking_at_the_default_step() {
    for lever_mm in [20.0, 25.0, 30.0] {
        let (spec, sizing) = plant_cases::with_design(&[("lever_mm", lever_mm)]);
        for mode in Mode::ALL {
            let run = Run::new(sine(20.0, 3.0, None, SineStart::Crest), mode);
            let (m, e) = scenario::simulate_with_energy(&spec, &sizing, &run, None).unwrap();
            let residue = e.residual_j() / e.electrical_j;
            eprintln!(
                "lever {lever_mm} mm {mode:?}, dt {:.3e} s: residual {:.4} % of {:.4} J",
                m.dt_s,
                100.0 * residue,
                e.electrical_j
            );
            assert!(
                (0.9 * scenario::run::DT_MAX..=scenario::run::DT_MAX).contains(&m.dt_s),
                "the default step: {}",
                m.dt_s
            );
            // 0.02 %: the scheme's remaining O(dt) splitting error, measured 0.0011–0.0023 %
            // on these runs; the hinge work booked at the mean rate gave 0.056–0.131 %, so this
            // bound tells the two apart.
            assert!(
                residue.abs() < 2e-4,
                "lever {lever_mm} mm {mode:?}: residual {:.4} %",
                100.0 * residue
            );
        }
    }
}

/// Issue 15 item 2: the two channel-loss forms on the saturated design of the issue (lead 2 mm,
/// output piston 8 mm, lever 30 mm). Both match the CFD point; the laminar form drops less at
/// this design's higher flows, so the damped partner brakes less and the error is smaller.
#[test]
fn channel_loss_models_compared_on_a_fast_design() {
    let mut rms = [[0.0; 3]; 2];
    for (mi, model) in [0.0, 1.0].into_iter().enumerate() {
        let (mut spec, _) = plant_cases::with_design(&[
            ("lead_mm", 2.0),
            ("output_piston_mm", 8.0),
            ("lever_mm", 30.0),
        ]);
        spec.design.channel_loss_model = model;
        let sizing = meha_core::size(&spec).unwrap();
        let q = sizing.max_flow_m3_per_s;
        eprintln!(
            "channel_loss_model {model}: Q_max {q:.3e} m³/s (Re {:.0}), channel drop {:.1} kPa, \
             bypass drop {:.1} kPa at Q_max",
            meha_core::sizing::channels::reynolds(q, 2e-3, 870.0, 0.02784),
            sizing.channel_drop_pa / 1e3,
            sizing.bypass_drop_pa / 1e3
        );
        for (k, mode) in Mode::ALL.into_iter().enumerate() {
            let m = scenario::tracking(&spec, &sizing, mode).unwrap();
            eprintln!(
                "  {:13} rms {:.3}° amplitude {:.3} lag {:.1}° saturated {:.3} input min {:.3} MPa",
                mode.name(),
                m.rms_error_deg,
                m.amplitude_ratio.unwrap(),
                m.phase_lag_deg.unwrap(),
                m.saturated_fraction,
                m.input_min_pressure_pa / 1e6
            );
            rms[mi][k] = m.rms_error_deg;
        }
    }
    // Active-damped (index 2) pushes the bypass flow of the partner: the laminar form's
    // smaller drop at 2.2× the CFD flow lowers the error by more than 1 % (a property of
    // the comparison, not a tolerance).
    assert!(rms[1][2] < 0.99 * rms[0][2], "{rms:?}");
}

/// Issue 15 item 3: a design whose connecting channels are too narrow for its flow draws its
/// low-side input chambers below ambient (cavitation), while the prototype keeps them above.
#[test]
fn cavitation_on_a_design_that_sucks_its_input_side() {
    use meha_core::scenario::metrics::GAS_RELEASE_PRESSURE_PA;
    let (spec, sizing) = plant_cases::prototype();
    let m = scenario::tracking(&spec, &sizing, Mode::Single).unwrap();
    eprintln!(
        "prototype: input min {:.3} MPa",
        m.input_min_pressure_pa / 1e6
    );
    assert!(m.input_min_pressure_pa > GAS_RELEASE_PRESSURE_PA);
    let (spec, sizing) = plant_cases::with_design(&[("channel_mm", 1.0), ("lead_mm", 1.5)]);
    for mode in Mode::ALL {
        let m = scenario::tracking(&spec, &sizing, mode).unwrap();
        eprintln!(
            "1 mm channels, lead 1.5 mm, {}: input min {:.3} MPa, node min {:.3} MPa, \
             channel drop at Q_max {:.3} MPa, P_ac {:.3} MPa",
            mode.name(),
            m.input_min_pressure_pa / 1e6,
            m.min_pressure_pa / 1e6,
            sizing.channel_drop_pa / 1e6,
            sizing.accumulator_pressure_pa / 1e6
        );
        assert!(m.input_min_pressure_pa < GAS_RELEASE_PRESSURE_PA);
    }
    // The explorer keeps such a design with its reason (status `rejected`), in every mode
    // (the default modes: active-active and active-damped).
    let grid = meha_explore::Grid::from_toml_str(
        "[design]\nchannel_mm = [1.0, 2.0]\nlead_mm = 1.5\n",
        "cavitation",
    )
    .unwrap();
    let narrow = meha_explore::evaluate(&grid, 0).unwrap();
    eprintln!("{:?}: {:?}", narrow.status, narrow.reasons);
    assert_eq!(narrow.status, meha_explore::Status::Rejected);
    assert!(
        narrow
            .reasons
            .iter()
            .any(|r| r.starts_with("active_active_input_min_pressure_pa = -")
                && r.ends_with("(must be >= 0)")),
        "{:?}",
        narrow.reasons
    );
    let wide = meha_explore::evaluate(&grid, 1).unwrap();
    assert!(
        !wide
            .reasons
            .iter()
            .any(|r| r.contains("input_min_pressure_pa")),
        "{:?}",
        wide.reasons
    );
}

/// Test 7: the accumulator keeps the minimum chamber pressure at the accumulator pressure
/// (Fig. 5-45), through the start-up of a rest-started sine.
#[test]
fn accumulator_keeps_minimum_pressure() {
    let (spec, sizing) = plant_cases::prototype();
    for mode in Mode::ALL {
        let run = Run::new(
            sine(20.0, 3.0, Some(3.0 / 3.0 * 3.0), SineStart::Rest),
            mode,
        );
        let (m, tr) = traced(&spec, &sizing, &run);
        let mut touched = false;
        for k in 0..tr.t_s.len() {
            let lo = tr.p_a_pa[k].min(tr.p_b_pa[k]);
            // The check valve lifts a side exactly to P_ac (1e-9 relative: rounding).
            assert!(
                lo >= tr.p_acc_pa[k] * (1.0 - 1e-9),
                "t {} p {lo} < p_acc {}",
                tr.t_s[k],
                tr.p_acc_pa[k]
            );
            touched |= lo <= tr.p_acc_pa[k] * (1.0 + 1e-9);
        }
        assert!(touched, "the check valves act");
        // The accumulator stays within its designed pressure range (eqs. 3-37, 3-38).
        let (lo, hi) = tr
            .p_acc_pa
            .iter()
            .fold((f64::MAX, 0.0_f64), |a, p| (a.0.min(*p), a.1.max(*p)));
        assert!(lo > sizing.accumulator_pressure_min_pa && hi < sizing.accumulator_pressure_max_pa);
        // The input chambers sit below their nodes by at most the connecting channel's drop
        // at the maximum flow (the run stays below it); over the whole run (the rest start
        // included) they go below the accumulator pressure.
        assert!(m.input_min_pressure_pa < lo);
        assert!(m.input_min_pressure_pa >= lo - sizing.channel_drop_pa);
    }
}

/// Test 8: active-active draws less current per motor than single; active-damped tracks
/// within the 1.8 A / 28 V limits of sec. 5.5.
#[test]
fn redundancy_modes() {
    let (spec, sizing) = plant_cases::prototype();
    let single = scenario::tracking(&spec, &sizing, Mode::Single).unwrap();
    let aa = scenario::tracking(&spec, &sizing, Mode::ActiveActive).unwrap();
    eprintln!("single {single:?}\nactive-active {aa:?}");
    assert!(aa.peak_current_a < single.peak_current_a);
    assert!(aa.energy_per_period_j.unwrap() < single.energy_per_period_j.unwrap());

    let mut limited = spec.clone();
    limited.limits.current_limit_a = 1.8;
    limited.limits.supply_voltage_v = 28.0;
    let sizing_l = meha_core::size(&limited).unwrap();
    let ad = scenario::tracking(&limited, &sizing_l, Mode::ActiveDamped).unwrap();
    eprintln!("active-damped at 1.8 A / 28 V {ad:?}");
    assert!(ad.peak_current_a <= 1.8 * (1.0 + 1e-12) && ad.peak_voltage_v <= 28.0 * (1.0 + 1e-12));
    // "Tracks": amplitude within 5 % and the error no more than 25 % above single mode's.
    assert!((ad.amplitude_ratio.unwrap() - 1.0).abs() < 0.05);
    assert!(ad.rms_error_deg < 1.25 * single.rms_error_deg);

    // Fault: active-active → active-damped at 0.25 s: a bounded transient deviation.
    let mut run = Run::new(
        sine(20.0, 3.0, Some(0.1 + 2.0 / 3.0), SineStart::Crest),
        Mode::ActiveActive,
    );
    run.fault_at_s = Some(0.25);
    let f = scenario::simulate(&spec, &sizing, &run, None).unwrap();
    eprintln!("fault at 0.25 s: {f:?}");
    let dev = f.fault_deviation_deg.unwrap();
    assert!(dev > 0.0 && dev < 2.0, "deviation {dev} deg");
}

/// Test 9: same inputs → bitwise same outputs (and recording a trace changes nothing).
#[test]
fn bitwise_determinism() {
    let (spec, sizing) = plant_cases::prototype();
    for mode in Mode::ALL {
        let a = scenario::tracking(&spec, &sizing, mode).unwrap();
        let b = scenario::tracking(&spec, &sizing, mode).unwrap();
        assert_eq!(format!("{a:?}"), format!("{b:?}")); // Debug prints the shortest exact repr
        let run = Run::new(
            sine(20.0, 3.0, spec.simulation.duration_s, SineStart::Crest),
            mode,
        );
        let mut tr = Trace::with_max_points(100);
        let c = scenario::simulate(&spec, &sizing, &run, Some(&mut tr)).unwrap();
        assert_eq!(format!("{a:?}"), format!("{c:?}"));
    }
}

#[test]
fn step_above_the_stability_limit_is_rejected() {
    let (spec, sizing) = plant_cases::prototype_in_vice();
    let mut run = Run::new(
        Scenario::Step {
            amplitude: 20.0,
            unit: CommandUnit::Deg,
            at_s: 0.0,
            duration_s: Some(0.1),
        },
        Mode::Single,
    );
    run.dt_s = Some(1e-3);
    match scenario::simulate(&spec, &sizing, &run, None) {
        Err(SimError::StepTooLarge {
            dt,
            limit,
            eigenvalue,
        }) => {
            assert!(limit < dt && eigenvalue > 0.0);
            // Just below the limit it runs (the scheme is stable up to 2/|λ|).
            run.dt_s = Some(0.5 * limit);
            let m = scenario::simulate(&spec, &sizing, &run, None);
            assert!(m.is_ok() || matches!(m, Err(SimError::Diverged { .. })));
        }
        other => panic!("expected StepTooLarge, got {other:?}"),
    }
}

#[test]
fn divergence_is_an_error_naming_time_and_state() {
    use meha_core::plant::{self, Partner, Plant};
    let (spec, sizing) = plant_cases::prototype();
    let g = scenario::resolve_gains(&spec, &sizing, Mode::Single, None).unwrap();
    let p = Plant::new(&spec, &sizing, g, 4e-5, 0.6).unwrap();
    let acc = sizing.accumulator_compression_m;
    // A non-finite pressure is reported with the time and the variable, not carried on.
    let mut s = p.state_at_rest(0.0, 0.0, Partner::None, acc);
    s.t = 0.25;
    s.p_a = f64::NAN;
    match plant::step(&p, &mut s, 0.0) {
        Err(SimError::Diverged { t, state, value }) => {
            // The NaN propagates into the lever within the step, which is checked first.
            assert!(
                ["p_a_pa", "deflection_rad"].contains(&state) && value.is_nan() && t > 0.25 - 1e-12,
                "{state} {t}"
            );
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    // A piston at its end stop: the nut 0.1 mm beyond its designed 5 mm stroke, then the
    // output piston beyond its 8.5 mm (the lever turned to 23°, the nut held at neutral).
    let mut s = p.state_at_rest(0.0, 0.0, Partner::None, acc);
    s.theta = (sizing.input_stroke_m + 1e-4) / p.screw;
    let hold = s.theta;
    match plant::step(&p, &mut s, hold) {
        Err(SimError::Diverged {
            state: "input_stroke_m",
            value,
            ..
        }) => assert!(
            (value - sizing.input_stroke_m - 1e-4).abs() < 1e-6,
            "{value}"
        ),
        other => panic!("expected the input end stop, got {other:?}"),
    }
    let mut s = p.state_at_rest(23f64.to_radians(), 0.0, Partner::None, acc);
    s.theta = 0.0;
    match plant::step(&p, &mut s, 0.0) {
        Err(SimError::Diverged {
            state: "output_stroke_m",
            value,
            ..
        }) => assert!(value > sizing.output_stroke_m, "{value}"),
        other => panic!("expected the output end stop, got {other:?}"),
    }
    // Just inside both strokes nothing trips.
    let mut s = p.state_at_rest(20f64.to_radians(), 0.0, Partner::None, acc);
    let hold = s.theta;
    assert!(plant::step(&p, &mut s, hold).is_ok());
    // A deflection beyond the fitted lever range.
    let mut s = p.state_at_rest(0.0, 0.0, Partner::None, acc);
    s.delta = 10.0;
    assert!(matches!(
        plant::step(&p, &mut s, 0.0),
        Err(SimError::Diverged {
            state: "deflection_rad",
            ..
        })
    ));
}

fn metric_changes(a: &Metrics, b: &Metrics) -> Vec<(&'static str, f64)> {
    vec![
        (
            "amplitude_ratio",
            rel(a.amplitude_ratio.unwrap(), b.amplitude_ratio.unwrap()),
        ),
        (
            "phase_lag_deg",
            rel(a.phase_lag_deg.unwrap(), b.phase_lag_deg.unwrap()),
        ),
        ("rms_error_deg", rel(a.rms_error_deg, b.rms_error_deg)),
        ("max_error_deg", rel(a.max_error_deg, b.max_error_deg)),
        ("peak_current_a", rel(a.peak_current_a, b.peak_current_a)),
        ("peak_voltage_v", rel(a.peak_voltage_v, b.peak_voltage_v)),
        (
            "peak_pressure_pa",
            rel(a.peak_pressure_pa, b.peak_pressure_pa),
        ),
        ("min_pressure_pa", rel(a.min_pressure_pa, b.min_pressure_pa)),
        (
            "input_peak_pressure_pa",
            rel(a.input_peak_pressure_pa, b.input_peak_pressure_pa),
        ),
        (
            "input_min_pressure_pa",
            rel(a.input_min_pressure_pa, b.input_min_pressure_pa),
        ),
        (
            "energy_per_period_j",
            rel(
                a.energy_per_period_j.unwrap(),
                b.energy_per_period_j.unwrap(),
            ),
        ),
        // A fraction of steps: compared absolutely (0.005 = 0.5 % of the window).
        (
            "saturated_fraction",
            (a.saturated_fraction - b.saturated_fraction).abs(),
        ),
    ]
}

/// Run `pair` (a reference run and a run to compare with it) in every mode on the prototype
/// and the extreme designs; every metric must change by < 0.5 % (`metric_changes`).
fn study(what: &str, pair: impl Fn(&str, &Spec, &Sizing, Mode) -> (Metrics, Metrics)) {
    let mut cases: Vec<(&str, Spec, Sizing)> = Vec::new();
    let (s, z) = plant_cases::prototype();
    cases.push(("prototype", s, z));
    for (name, kv) in EXTREMES {
        let (s, z) = plant_cases::with_design(kv);
        cases.push((name, s, z));
    }
    let mut worst = (0.0, String::new());
    let mut failures = Vec::new();
    for (name, spec, sizing) in &cases {
        for mode in Mode::ALL {
            let (a, b) = pair(name, spec, sizing, mode);
            for (metric, d) in metric_changes(&a, &b) {
                eprintln!(
                    "{name:24} {:13} {metric:20} dt {:.2e}: {:.4} %",
                    mode.name(),
                    a.dt_s,
                    100.0 * d
                );
                if d > worst.0 {
                    worst = (d, format!("{name} {mode:?} {metric}"));
                }
                if d >= 0.005 {
                    failures.push(format!("{name} {mode:?} {metric}: {:.3} %", 100.0 * d));
                }
            }
        }
    }
    eprintln!(
        "worst change {what}: {:.3} % ({})",
        100.0 * worst.0,
        worst.1
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The convergence study of docs/MODEL.md: halving the default step changes every metric of
/// `tracking` by < 0.5 % (the criterion), on the prototype and the extreme designs.
#[test]
fn default_step_is_converged() {
    study("on halving dt", |name, spec, sizing, mode| {
        let base = match scenario::tracking(spec, sizing, mode) {
            Ok(m) => m,
            Err(e) => panic!("{name} {mode:?}: {e}"),
        };
        let mut run = Run::new(
            sine(
                spec.requirement.amplitude_deg,
                spec.requirement.frequency_hz,
                None,
                SineStart::Crest,
            ),
            mode,
        );
        run.dt_s = Some(base.dt_s / 2.0);
        let half = scenario::simulate(spec, sizing, &run, None).unwrap();
        (base, half)
    });
}

/// The issue-16 form of the convergence study (docs/MODEL.md): the default run is within
/// 0.5 % of the dt → 0 limit on every metric, the limit taken as the run at a tenth of the
/// default step throughout (1.4e-5 s since issue 16's round nine, which is within 0.022 %
/// of the run at 2.5e-6 s on every metric of these designs; the default run's worst change
/// is 0.339 % against 1.4e-5 s, 0.344 % against 5e-6 s and 0.346 % against 2.5e-6 s, so it
/// stands in for the limit to far better than the 0.5 % bound; round eight at 1.2e-4 s:
/// 0.364 / 0.390 / 0.395 %).
#[test]
fn default_step_is_within_the_bound_of_the_dt_limit() {
    study(
        "against the dt → 0 limit (dt/10)",
        |_, spec, sizing, mode| {
            let base = scenario::tracking(spec, sizing, mode).unwrap();
            let mut run = Run::new(
                sine(
                    spec.requirement.amplitude_deg,
                    spec.requirement.frequency_hz,
                    None,
                    SineStart::Crest,
                ),
                mode,
            );
            run.dt_s = Some(base.dt_s / 10.0);
            let fine = scenario::simulate(spec, sizing, &run, None).unwrap();
            (base, fine)
        },
    );
}

/// Transient study of issue 6 (docs/MODEL.md): the default run's transient at
/// `TRANSIENT_DT_FACTOR` × dt (coarser than the window until issue 16's round three, finer
/// in round four: 8e-5 s against 1e-4 s; the window's own step in round seven; 1.25 × it,
/// 1.5e-4 s in round eight and 1.75e-4 s since round nine, lowered to divide 0.2 s while the
/// window's divides the period, with the velocity update of the hand-over spanning their
/// mean) changes every metric by < 0.5 % against the same run with
/// the window's step throughout (`simulate_fixed_step`), on the convergence study's designs.
#[test]
fn coarse_transient_matches_the_fixed_step_run() {
    study(
        "of the coarse transient against the fixed step",
        |_, spec, sizing, mode| {
            let coarse = scenario::tracking(spec, sizing, mode).unwrap();
            let fixed = scenario::tracking_fixed_step(spec, sizing, mode).unwrap();
            assert_eq!(coarse.dt_s.to_bits(), fixed.dt_s.to_bits());
            (coarse, fixed)
        },
    );
}

/// Issue 16, round seven (docs/MODEL.md "Integrator and step size"): the run starts the
/// leapfrog with half a velocity update (`plant::step::advance_kicked`). The lever-35/piston-5
/// design, active-damped, crest start: the side that the start unloads sits on its check
/// valve for the first 5 ms, and the fluid refed there (the accumulator's pressure drop by
/// 10 ms) is what the peak detector keeps for the whole run. With a whole first update (the
/// velocities half a step off) it was 5.0 % too large at 1e-4 s and 2.4 % at 5e-5 s; with the
/// half update 0.68 % and 0.31 %, and 0.40 % and 0.17 % since round eight (the motor's
/// friction at its predicted speed, a breakaway's kick at the Stribeck friction of its mean
/// speed, `plant::step::advance_kicked`), 0.143 % and 0.084 % since round nine (the PI's
/// integrals by the trapezoid rule, the output flow at the mid-step arm). Asserted: within
/// 1.5 % at 1e-4 s against the run at
/// 5e-6 s (a third of the old start's error), and smaller at 5e-5 s; and within 0.6 % at
/// 1e-4 s, between round eight's 0.40 % and round seven's 0.68 % (its friction at the stored
/// speed and breakaways kicked at F_s), so that round eight's friction is held to.
#[test]
fn crest_start_refeed_is_not_half_a_step_off() {
    let kv = EXTREMES
        .iter()
        .find(|(n, _)| *n == "lever 35 mm, piston 5")
        .unwrap()
        .1;
    let (spec, sizing) = plant_cases::with_design(kv);
    let refed = |dt: f64| {
        let mut run = Run::new(sine(20.0, 3.0, None, SineStart::Crest), Mode::ActiveDamped);
        run.dt_s = Some(dt);
        let mut tr = Trace {
            every: 1,
            ..Trace::default()
        };
        scenario::simulate(&spec, &sizing, &run, Some(&mut tr)).unwrap();
        let k = tr.t_s.iter().position(|&t| t >= 0.01).unwrap();
        tr.p_acc_pa[0] - tr.p_acc_pa[k]
    };
    let (r, a, b) = (refed(5e-6), refed(1e-4), refed(5e-5));
    let (ea, eb) = ((a - r).abs() / r, (b - r).abs() / r);
    eprintln!(
        "accumulator drop by 10 ms: {r:.2} Pa at 5e-6 s, {a:.2} Pa at 1e-4 s ({:.3} %), \
         {b:.2} Pa at 5e-5 s ({:.3} %)",
        100.0 * ea,
        100.0 * eb
    );
    assert!(ea < 0.015, "{:.3} %", 100.0 * ea);
    assert!(
        ea < 0.006,
        "round seven's friction again? {:.3} %",
        100.0 * ea
    );
    assert!(eb < ea, "{eb} against {ea}");
}

//! The prototype through the public API and the `size --json` report: the values an engineer
//! would check against the thesis. Per-equation reproductions live beside each equation in
//! `meha-core/src/sizing/*` (see the README's "Reproducing the thesis").

use meha_core::{Spec, size};
use serde_json::Value;

fn report() -> Value {
    let spec = meha_tests::prototype();
    meha_explore::sizing_report::sizing_json(&size(&spec).unwrap())
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("missing numeric key {key}"))
}

#[test]
fn size_json_has_every_documented_key() {
    let r = report();
    for key in [
        "reduction_ratio_nominal",
        "reduction_ratio_min",
        "ballscrew_force_n",
        "max_pressure_pa",
        "output_force_n",
        "stall_torque_nm",
        "output_stroke_m",
        "input_stroke_m",
        "max_flow_m3_per_s",
        "max_output_speed_m_per_s",
        "no_load_speed_deg_per_s",
        "bypass_drop_pa",
        "channel_drop_pa",
        "accumulator_pressure_pa",
        "accumulator_pressure_min_pa",
        "accumulator_pressure_max_pa",
        "time_constant_s",
        "bandwidth_hz",
        "peak_power_w",
        "volume_m3",
        "mass_kg",
        "power_density_w_per_m3",
    ] {
        let v = num(&r, key);
        assert!(v.is_finite(), "{key} = {v}");
    }
    assert_eq!(r["feasible"], Value::Bool(true));
    assert_eq!(r["violations"], Value::Array(vec![]));
}

/// `num(r, key) / thesis − 1`.
fn err(r: &Value, key: &str, thesis: f64) -> f64 {
    num(r, key) / thesis - 1.0
}

/// Calibration pins: each of these numbers has a parameter fitted to it (the README's
/// "calibrated" rows), so matching it proves only that the fit holds. Asserted at the fit's
/// real error (measured, rounded up), so that any change that moves a calibrated value shows.
#[test]
fn prototype_calibration_pins() {
    let r = report();
    for (key, thesis, what, tol) in [
        // x_o = 89 mm (never printed) is chosen so that eq. 3-3 gives sec. 4.6's 103.9:
        // −0.054 % (N = 109.94 itself is 0.05 % below 110).
        ("reduction_ratio_extension", 103.9, "sec. 4.6, x_o", 6e-4),
        // Stroke margins 1.94 / 0.01 mm: −0.12 % / +0.017 % of sec. 4.3's 5 mm and sec. 4.9's
        // 8.5 mm.
        ("input_stroke_m", 5.0e-3, "sec. 4.3, margin", 1.3e-3),
        ("output_stroke_m", 8.5e-3, "sec. 4.9, margin", 2e-4),
        // Envelope: fixed parts of each dimension fitted to Table 6-8's 64 × 40.5 × 56 mm
        // (−0.019 %, 0, 0) and its 1.45e-4 m³ (+0.086 %).
        ("length_m", 64e-3, "Table 6-8, envelope", 2e-4),
        ("width_m", 40.5e-3, "Table 6-8, envelope", 1e-9),
        ("height_m", 56e-3, "Table 6-8, envelope", 1e-9),
        ("volume_m3", 1.45e-4, "Table 6-8, envelope", 9e-4),
        // The 125.5 g of bearings, seals, fasteners, spring and valve is fitted to 350 g:
        // +0.0006 %.
        ("mass_kg", 0.350, "Table 6-8, misc. mass", 1e-5),
    ] {
        let e = err(&r, key, thesis);
        eprintln!("calibrated {key:22} {what:22} {:+.4} %", 100.0 * e);
        assert!(e.abs() < tol, "{key}: {e}");
    }
}

/// Predictions: outputs no parameter was fitted to (the README's "predicted" rows), each
/// against the thesis at its real error, with the reason for the error.
#[test]
fn prototype_predictions() {
    let r = report();
    for (key, thesis, why, tol) in [
        // Eq. 3-2 with the thesis's geometry: −0.055 % (the lever is 23.33 mm).
        ("reduction_ratio_nominal", 110.0, "sec. 4.2, eq. 3-2", 6e-4),
        // The thesis rounds the stall torque K_t × 3 A = 0.0942 Nm to 0.094 Nm: +0.16..0.23 %.
        ("ballscrew_force_n", 1181.0, "Table 4-3, rounding", 2.5e-3),
        ("max_pressure_pa", 20.9e6, "eq. 4-8, rounding", 2e-3),
        ("output_force_n", 443.2, "Table 4-5, rounding", 2e-3),
        ("stall_torque_nm", 10.34, "sec. 4.6, rounding", 2e-3),
        ("motor_peak_power_w", 21.9, "Table 4-1, 3 digits", 1.5e-3),
        // Eq. 4-13's Q (3.77e-6 from 0.067 m/s rounded): −0.002 %.
        ("max_flow_m3_per_s", 3.77e-6, "eq. 4-13", 1e-4),
        // Sec. 6.2's 439 °/s uses eq. 4-12's rounded 0.179 m/s: −0.55 %.
        ("no_load_speed_deg_per_s", 439.0, "sec. 6.2, rounding", 6e-3),
        // Eqs. 4-13, 4-14 print 3 digits: −0.54 % / −0.31 %.
        (
            "bypass_drop_laminar_pa",
            0.0395e6,
            "eq. 4-13, 3 digits",
            6e-3,
        ),
        (
            "channel_drop_laminar_pa",
            0.0126e6,
            "eq. 4-14, 3 digits",
            3.5e-3,
        ),
        // Eq. 5-5 prints 23.2 ms from Table 5-8's doubled total 8.56e-8 kg·m²; the component
        // sum (4.21e-8 with the disc model) gives 22.68 ms: −2.25 %; eq. 5-6's 6.86 Hz the
        // same +2.3 % (docs/MODEL.md).
        ("time_constant_s", 23.2e-3, "eq. 5-5, Table 5-8 sum", 2.3e-2),
        ("bandwidth_hz", 6.86, "eq. 5-6, Table 5-8 sum", 2.4e-2),
        // Eq. 6-7, 3 digits: −0.11 %.
        ("holding_current_a", 1.16, "eq. 6-7, 3 digits", 1.2e-3),
        // Eq. 3-36 on the formula's V (3.61e-7 m³, the printed 4.45e-7 is a 10.5 mm stroke):
        // −1.7 % of the printed 0.62 MPa.
        (
            "accumulator_pressure_pa",
            0.62e6,
            "eq. 4-19, eq. 4-16 slip",
            1.7e-2,
        ),
        // Table 6-8's 143 987 W/m³ uses the measured 461 °/s; the predicted no-load speed
        // (436.6 °/s) gives −5.6 %.
        (
            "power_density_w_per_m3",
            143_987.0,
            "Table 6-8, 461 °/s",
            5.7e-2,
        ),
    ] {
        let e = err(&r, key, thesis);
        eprintln!("predicted  {key:26} {why:26} {:+.4} %", 100.0 * e);
        assert!(e.abs() < tol, "{key}: {e}");
    }
    // The simplified model's 6.83 Hz (sec. 5.4, Fig. 5-40) is a different quantity (the
    // position loop's bandwidth); eq. 5-6 is the one `bandwidth_hz` computes.
}

#[test]
fn prototype_file_is_the_prototype() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/prototype.toml");
    let spec = meha_explore::load_spec(&path).unwrap();
    assert_eq!(spec, Spec::prototype());
}

/// Table 6-5 through the plant: the MEHA in the vice (no load) driven from one end of its output
/// stroke to the other at full speed. The thesis times the motion (start to stop of the motor),
/// divides the 2 × 8.5 mm travel by it and doubles the average for the peak. Predicted, not
/// calibrated: the model's motion is voltage-limited (28 V less the friction current's drop),
/// not the triangular profile the thesis's doubling assumes.
#[test]
fn table_6_5_output_speed_test() {
    use meha_core::params::Mode;
    use meha_core::scenario::{self, CommandUnit, Run, Scenario, Trace};
    let (spec, sizing) = meha_tests::plant_cases::prototype_in_vice();
    // End to end: the exact lever reaches the 8.5 mm stroke at ±21.3°; ±20° keeps the
    // overshoot (≈ 0.3°) inside it.
    let end = 20.0;
    let mut run = Run::new(
        Scenario::Series {
            t_s: vec![0.0, 0.05, 0.050_001, 0.6],
            values: vec![-end, -end, end, end],
            unit: CommandUnit::Deg,
        },
        Mode::Single,
    );
    run.gains = Some(meha_tests::plant_cases::table_6_7_gains());
    let mut tr = Trace {
        every: 1,
        ..Trace::default()
    };
    scenario::simulate(&spec, &sizing, &run, Some(&mut tr)).unwrap();
    // The motor turns (|ω| > 1 rad/s, ≈ 10 rpm) from t0 to t1; the piston's speed follows from
    // the motor's by volume continuity (2A_ip/A × lead/(2π Gr)).
    let moving: Vec<usize> = (0..tr.t_s.len())
        .filter(|&k| tr.motor_speed_rad_per_s[k].abs() > 1.0)
        .collect();
    let (k0, k1) = (moving[0], *moving.last().unwrap());
    let time = tr.t_s[k1] - tr.t_s[k0];
    let x = |deg: f64| {
        meha_core::sizing::transmission::lever_kinematics(
            sizing.lever_m,
            sizing.neutral_length_m,
            deg.to_radians(),
        )
        .unwrap()
        .0
    };
    let travel = x(tr.deflection_deg[k1]) - x(tr.deflection_deg[k0]);
    let screw = sizing.lead_m_per_rad / sizing.gear_ratio;
    let to_piston = screw * sizing.area_input_side_m2 / sizing.area_output_m2;
    let peak = tr
        .motor_speed_rad_per_s
        .iter()
        .fold(0.0_f64, |a, w| a.max(w.abs()))
        * to_piston;
    let average = travel / time;
    eprintln!(
        "Table 6-5 in the model: {:.1} mm in {time:.4} s, average {average:.4} m/s, peak \
         {peak:.4} m/s (thesis: 17 mm in 0.181 s, average 0.0935 m/s, \"peak\" 0.188 m/s; \
         eq. 4-12: 0.1778 m/s at the 8000 rpm limit)",
        travel * 1e3
    );
    // Predicted, asserted at its measured error: the average speed over the thesis's timing
    // (start to stop of the motor) is 0.0884 m/s against Table 6-5's 0.0935 m/s (−5.4 %):
    // within 10 %.
    assert!((average / 0.0935 - 1.0).abs() < 0.10, "average {average}");
    // The peak is capped by the supply (K_m ω = 28 V − R I), below eq. 4-12's speed limit;
    // Table 6-5's "peak" 0.188 m/s is its average doubled (a triangular profile the model's
    // voltage-limited motion does not have: 0.160 m/s, −15 %).
    assert!(
        peak > average && peak < sizing.max_output_speed_m_per_s,
        "{peak}"
    );
}

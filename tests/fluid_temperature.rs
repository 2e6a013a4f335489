//! The fluid at an operating temperature, end to end: the closed-loop runs follow the fluid
//! state (and only with a temperature), the lanes agree with the scalar path at any
//! temperature, and the CLI's `--temperature-c` / `--supply-voltage-v` report and refuse as
//! documented.

use meha_core::params::{Condition, Mode};
use meha_core::scenario::{Metrics, tracking, tracking_many};
use meha_core::{Spec, size};
use meha_tests::{meha_explore_bin, prototype, workspace_root};
use serde_json::Value;
use std::process::{Command, Output};

fn at(spec: &Spec, t_c: f64) -> Spec {
    Condition::new()
        .temperature_c(t_c)
        .and_then(|c| c.apply(spec))
        .unwrap()
}

fn track(spec: &Spec, mode: Mode) -> Metrics {
    tracking(spec, &size(spec).unwrap(), mode).unwrap()
}

#[test]
fn without_temperature_the_new_fluid_keys_leave_the_run_unchanged() {
    // The Walther points, the pour point and the bulk-modulus coefficient act only with a
    // temperature: the prototype's run is bit for bit the same with other values.
    let base = prototype();
    let mut other = prototype();
    other.fluid.viscosity_40c_mm2_per_s = 68.0;
    other.fluid.viscosity_100c_mm2_per_s = 8.6;
    other.fluid.pour_point_c = 50.0;
    other.fluid.bulk_modulus_temperature_coefficient_per_k = 1e-3;
    for mode in [Mode::Single, Mode::ActiveDamped] {
        assert_eq!(track(&base, mode), track(&other, mode), "{mode:?}");
    }
}

#[test]
fn damped_mode_dissipates_more_the_colder_the_oil() {
    // The active-damped mode drags the bypassed MEHA's oil through its bypass: its laminar
    // drop scales with μ(T), so the energy per period and the peak current fall as the oil
    // warms (μ: 2.0 Pa·s at −20 °C, 0.057 at 25 °C, 0.0094 at 70 °C).
    let runs: Vec<Metrics> = [-20.0, 0.0, 25.0, 70.0]
        .iter()
        .map(|&t| track(&at(&prototype(), t), Mode::ActiveDamped))
        .collect();
    for w in runs.windows(2) {
        let (cold, warm) = (&w[0], &w[1]);
        assert!(
            cold.energy_per_period_j.unwrap() > warm.energy_per_period_j.unwrap(),
            "{cold:?} vs {warm:?}"
        );
        // The peak current falls too, strictly while the bypass drop matters (−20 → 0 →
        // 25 °C); from 25 to 70 °C the drop is a few per cent of the load and the peak is set
        // by inertia, hinge and stick–slip timing, which move it by a few tenths of a per
        // cent (the convergence study's 0.3–0.7 %; with issue 11's gains +0.14 % here).
        assert!(
            cold.peak_current_a > warm.peak_current_a * (1.0 - 5e-3),
            "{} vs {}",
            cold.peak_current_a,
            warm.peak_current_a
        );
    }
}

#[test]
fn lanes_equal_the_scalar_path_at_any_temperature() {
    // The lanes take the fluid state from Sizing as the scalar path does: bitwise equal
    // results for designs at different temperatures sharing lanes.
    let jobs: Vec<(Spec, Mode)> = [-20.0, 0.0, 25.0, 40.0, 55.0, 70.0, 10.0, 30.0]
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let mode = if i % 2 == 0 {
                Mode::Single
            } else {
                Mode::ActiveDamped
            };
            (at(&prototype(), t), mode)
        })
        .collect();
    let sized: Vec<_> = jobs.iter().map(|(s, _)| size(s).unwrap()).collect();
    let refs: Vec<_> = jobs
        .iter()
        .zip(&sized)
        .map(|((s, m), z)| (s, z, *m))
        .collect();
    let many = tracking_many(&refs);
    for ((spec, mode), got) in jobs.iter().zip(many) {
        assert_eq!(
            got.unwrap(),
            track(spec, *mode),
            "{:?}",
            spec.fluid.temperature_c
        );
    }
}

fn mx(args: &[&str]) -> Output {
    Command::new(meha_explore_bin())
        .args(args)
        .current_dir(workspace_root())
        .output()
        .expect("run meha-explore")
}

#[test]
fn size_reports_the_fluid_state_at_the_temperature() {
    let r = mx(&[
        "size",
        "examples/prototype.toml",
        "--json",
        "--temperature-c",
        "70",
        "--supply-voltage-v",
        "32",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let v: Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["temperature_c"], Value::from(70.0));
    let spec = at(&prototype(), 70.0);
    let s = size(&spec).unwrap();
    for (key, want) in [
        (
            "kinematic_viscosity_mm2_per_s",
            s.kinematic_viscosity_mm2_per_s,
        ),
        ("viscosity_pa_s", s.viscosity_pa_s),
        ("density_kg_per_m3", s.density_kg_per_m3),
        ("bulk_modulus_pa", s.bulk_modulus_pa),
        ("channel_drop_pa", s.channel_drop_pa),
        ("bypass_drop_pa", s.bypass_drop_pa),
        (
            "accumulator_pressure_at_temperature_pa",
            s.accumulator_pressure_at_temperature_pa,
        ),
    ] {
        // JSON prints the shortest round-trip text: the same f64.
        assert_eq!(v[key].as_f64().unwrap().to_bits(), want.to_bits(), "{key}");
    }
    // Without the flag: the fixed state, `temperature_c` null.
    let r = mx(&["size", "examples/prototype.toml", "--json"]);
    let v: Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(v["temperature_c"], Value::Null);
    assert_eq!(v["viscosity_pa_s"], Value::from(0.02784));
}

#[test]
fn bad_condition_flags_are_exit_2_naming_flag_value_and_range() {
    for (cmd, flag, value, range) in [
        ("size", "--temperature-c", "-300", "(-273.15, 200]"),
        ("simulate", "--temperature-c", "-273.15", "(-273.15, 200]"),
        ("size", "--supply-voltage-v", "0", "[0.1, 10000]"),
        ("simulate", "--supply-voltage-v", "-24", "[0.1, 10000]"),
    ] {
        let mut args = vec![cmd, "examples/prototype.toml", flag, value];
        if cmd == "simulate" {
            args.extend(["--scenario", "sine"]);
        }
        let r = mx(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        assert!(
            err.contains(&format!("{flag} {value}")) && err.contains(range),
            "{err}"
        );
        // A flag has no file:line; the message names the key instead.
        assert!(!err.contains(".toml:"), "{err}");
        assert!(err.contains("temperature_c") || err.contains("supply_voltage_v"));
    }
}

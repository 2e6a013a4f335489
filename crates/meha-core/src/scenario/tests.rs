#![allow(clippy::format_push_string)]
use super::*;
use crate::plant::Gains;
use crate::sizing::size;

fn seed_gains() -> GainsChoice {
    GainsChoice::Explicit(Gains {
        kp_position: 100.0,
        ki_position: 0.0,
        kp_speed: 0.04,
        ki_speed: 6.0,
    })
}

#[test]
#[ignore = "exploration printout"]
fn explore_print() {
    let mut spec = Spec::prototype();
    spec.load.inertia_kg_m2 = 0.0;
    spec.load.hinge_moment_slope_nm_per_deg = 0.0;
    let sz = size(&spec).unwrap();
    for g in [Some(seed_gains()), Some(GainsChoice::Auto)] {
        for dt in [None, Some(5e-6), Some(2.5e-6)] {
            let mut run = Run::new(
                Scenario::Step {
                    amplitude: 18333.0,
                    unit: CommandUnit::Increments,
                    at_s: 0.0,
                    duration_s: Some(0.4),
                },
                Mode::Single,
            );
            run.gains = g;
            run.dt_s = dt;
            let m = simulate(&spec, &sz, &run, None);
            eprintln!("step {g:?} {dt:?}: {m:?}");
        }
    }
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    for mode in Mode::ALL {
        for dt in [None, Some(5e-5), Some(2.5e-5)] {
            let mut run = Run::new(
                Scenario::Sine {
                    amplitude: 20.0,
                    unit: CommandUnit::Deg,
                    frequency_hz: 3.0,
                    duration_s: None,
                    start: SineStart::Crest,
                },
                mode,
            );
            run.dt_s = dt;
            eprintln!(
                "sine {mode:?} {dt:?}: {:?}",
                simulate(&spec, &sz, &run, None)
            );
        }
    }
}

#[test]
#[ignore = "timing printout"]
fn explore_speed() {
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    for mode in Mode::ALL {
        let t = std::time::Instant::now();
        let n = 200;
        let mut acc = 0.0;
        for _ in 0..n {
            acc += tracking(&spec, &sz, mode).unwrap().rms_error_deg;
        }
        eprintln!(
            "{mode:?}: {:.3} ms/sim ({acc})",
            t.elapsed().as_secs_f64() * 1e3 / f64::from(n)
        );
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

fn worst_change(a: &Metrics, b: &Metrics) -> (f64, &'static str) {
    let pairs = [
        (
            "amplitude_ratio",
            a.amplitude_ratio.unwrap(),
            b.amplitude_ratio.unwrap(),
        ),
        ("phase", a.phase_lag_deg.unwrap(), b.phase_lag_deg.unwrap()),
        ("rms", a.rms_error_deg, b.rms_error_deg),
        ("max_e", a.max_error_deg, b.max_error_deg),
        ("peak_i", a.peak_current_a, b.peak_current_a),
        ("peak_v", a.peak_voltage_v, b.peak_voltage_v),
        ("p_max", a.peak_pressure_pa, b.peak_pressure_pa),
        ("p_min", a.min_pressure_pa, b.min_pressure_pa),
        (
            "energy",
            a.energy_per_period_j.unwrap(),
            b.energy_per_period_j.unwrap(),
        ),
    ];
    let mut w = (0.0, "");
    for (n, x, y) in pairs {
        if rel(x, y) > w.0 {
            w = (rel(x, y), n);
        }
    }
    w
}

#[test]
#[ignore = "convergence printout"]
fn explore_convergence() {
    let designs: [(&str, &[(&str, f64)]); 7] = [
        ("prototype", &[]),
        ("lead0.5", &[("lead_mm", 0.5)]),
        ("lead2", &[("lead_mm", 2.0), ("gear_ratio", 1.0)]),
        ("gr1", &[("gear_ratio", 1.0)]),
        ("gr3", &[("gear_ratio", 3.0), ("lead_mm", 1.5)]),
        ("lever18", &[("lever_mm", 18.0), ("output_piston_mm", 8.0)]),
        (
            "lever35_op5",
            &[
                ("lever_mm", 35.0),
                ("output_piston_mm", 5.0),
                ("shaft_mm", 2.5),
            ],
        ),
    ];
    for (name, kv) in designs {
        let mut spec = Spec::prototype();
        for (k, v) in kv {
            spec.set("design", k, *v);
        }
        let sz = size(&spec).unwrap();
        for mode in Mode::ALL {
            let run_dt = |dt: Option<f64>, dur: Option<f64>| {
                let mut run = Run::new(
                    Scenario::Sine {
                        amplitude: 20.0,
                        unit: CommandUnit::Deg,
                        frequency_hz: 3.0,
                        duration_s: dur,
                        start: SineStart::Crest,
                    },
                    mode,
                );
                run.dt_s = dt;
                simulate(&spec, &sz, &run, None)
            };
            let base = run_dt(None, None);
            let Ok(base) = base else {
                eprintln!("{name} {mode:?}: {base:?}");
                continue;
            };
            let half = run_dt(Some(base.dt_s / 2.0), None).unwrap();
            let dbl = run_dt(Some(base.dt_s * 2.0), None);
            let quad = run_dt(Some(base.dt_s * 4.0), None);
            let long = run_dt(None, Some(0.1 + 4.0 / 3.0)).unwrap();
            let longer = run_dt(None, Some(0.4 + 1.0 / 3.0)).unwrap();
            eprintln!(
                "{name:12} {mode:?}: dt {:.2e} half {:?} dbl {:?} quad {:?} long4 {:?} tr0.4 {:?} sat {:.4}/{:.4} N {:.1} ar {:.4} rms {:.3} I {:.3} V {:.2}",
                base.dt_s,
                worst_change(&base, &half),
                dbl.map(|d| worst_change(&d, &base)),
                quad.map(|d| worst_change(&d, &base)),
                worst_change(&base, &long),
                worst_change(&base, &longer),
                base.saturated_fraction,
                half.saturated_fraction,
                sz.reduction_ratio_nominal,
                base.amplitude_ratio.unwrap(),
                base.rms_error_deg,
                base.peak_current_a,
                base.peak_voltage_v
            );
        }
    }
}

#[test]
#[ignore = "pressure history printout"]
fn explore_pressure_history() {
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    for start in [SineStart::Crest, SineStart::Rest] {
        let run = Run::new(
            Scenario::Sine {
                amplitude: 20.0,
                unit: CommandUnit::Deg,
                frequency_hz: 3.0,
                duration_s: Some(0.1 + 8.0 / 3.0),
                start,
            },
            Mode::ActiveActive,
        );
        let mut tr = Trace {
            every: 1,
            ..Trace::default()
        };
        let m = simulate(&spec, &sz, &run, Some(&mut tr)).unwrap();
        eprintln!("{start:?} p_acc0 {:.0} {m:?}", sz.accumulator_pressure_pa);
        let per = tr.t_s.len() / 8;
        for k in 0..8 {
            let r = k * per..(k + 1) * per;
            let mx = |v: &[f64]| v[r.clone()].iter().copied().fold(f64::MIN, f64::max);
            let mn = |v: &[f64]| v[r.clone()].iter().copied().fold(f64::MAX, f64::min);
            let dp: Vec<f64> = tr
                .p_a_pa
                .iter()
                .zip(&tr.p_b_pa)
                .map(|(a, b)| a - b)
                .collect();
            eprintln!(
                "  period {k}: pa {:.0}..{:.0} pb {:.0}..{:.0} dp {:.0}..{:.0} pacc {:.0} I {:.3}",
                mn(&tr.p_a_pa),
                mx(&tr.p_a_pa),
                mn(&tr.p_b_pa),
                mx(&tr.p_b_pa),
                mn(&dp),
                mx(&dp),
                mn(&tr.p_acc_pa),
                mx(&tr.current_a)
            );
        }
    }
}

#[test]
#[ignore = "eigenvalue printout"]
fn explore_eigen() {
    let spec = Spec::prototype();
    let sz = size(&spec).unwrap();
    for mode in [Mode::Single, Mode::ActiveActive] {
        let g = resolve_gains(&spec, &sz, mode, None).unwrap();
        let p = crate::plant::Plant::new(&spec, &sz, g, 1e-4, 0.6).unwrap();
        let m = crate::plant::stability::matrix(&p, crate::plant::Partner::of(mode));
        eprintln!("{mode:?} {g:?}\n {:?}", m.complex_eigenvalues());
    }
}

#[test]
#[ignore = "gain rule damping printout"]
fn explore_damping() {
    let designs: [(&str, &[(&str, f64)]); 8] = [
        ("prototype", &[]),
        ("noload", &[]),
        ("lead0.5", &[("lead_mm", 0.5)]),
        ("lead2", &[("lead_mm", 2.0), ("gear_ratio", 1.0)]),
        ("gr1", &[("gear_ratio", 1.0)]),
        ("gr3", &[("gear_ratio", 3.0), ("lead_mm", 1.5)]),
        ("lever18", &[("lever_mm", 18.0), ("output_piston_mm", 8.0)]),
        (
            "lever35_op5",
            &[
                ("lever_mm", 35.0),
                ("output_piston_mm", 5.0),
                ("shaft_mm", 2.5),
            ],
        ),
    ];
    for (name, kv) in designs {
        let mut spec = Spec::prototype();
        for (k, v) in kv {
            spec.set("design", k, *v);
        }
        if name == "noload" {
            spec.load.inertia_kg_m2 = 0.0;
            spec.load.hinge_moment_slope_nm_per_deg = 0.0;
        }
        let sz = size(&spec).unwrap();
        for mode in Mode::ALL {
            let partner = crate::plant::Partner::of(mode);
            let j = crate::plant::Plant::reflected_inertia(&spec, &sz, partner);
            let mut line = format!("{name:12} {mode:?} J {j:.2e}:");
            for w in [150.0, 220.0, 300.0, 450.0] {
                let g = Gains::auto_with(w, 100.0, j, 12.4, 0.0314, 0.0314);
                let p = crate::plant::Plant::new(&spec, &sz, g, 1e-4, 0.6).unwrap();
                let ev = crate::plant::stability::matrix(&p, partner).complex_eigenvalues();
                let mut zmin: f64 = 1.0;
                let mut slow: f64 = f64::MAX;
                for l in ev.iter() {
                    if l.norm() > 1e-2 {
                        zmin = zmin.min(-l.re / l.norm());
                        slow = slow.min(-l.re);
                    }
                }
                line.push_str(&format!(" w{w}: z {zmin:.2} slow {slow:.0} |"));
            }
            eprintln!("{line}");
        }
    }
}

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

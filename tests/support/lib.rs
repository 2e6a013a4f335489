//! Reference cases shared by the integration tests and the benches: one constructor per case,
//! so every test and bench means the same design when it says "prototype".

use meha_core::Spec;

/// The thesis prototype (Faulhaber 2232BX4, lead 1 mm, gear ratio 2, 6/3 mm output piston,
/// 23.33 mm lever) with its test load.
pub fn prototype() -> Spec {
    Spec::prototype()
}

/// A spread of designs around the prototype (lead, gear ratio, output piston, shaft, lever),
/// deterministic, for benches and sweeps.
pub fn spread(n: usize) -> Vec<Spec> {
    let leads = [0.5, 1.0, 1.5, 2.0];
    let ratios = [1.0, 1.5, 2.0, 2.5, 3.0];
    let pistons = [5.0, 6.0, 7.0, 8.0];
    let levers = [18.0, 23.33, 28.0, 35.0];
    (0..n)
        .map(|i| {
            let mut s = Spec::prototype();
            s.design.lead_mm = leads[i % leads.len()];
            s.design.gear_ratio = ratios[(i / 4) % ratios.len()];
            s.design.output_piston_mm = pistons[(i / 20) % pistons.len()];
            s.design.shaft_mm = s.design.output_piston_mm / 2.0;
            s.design.lever_mm = levers[(i / 80) % levers.len()];
            s
        })
        .collect()
}

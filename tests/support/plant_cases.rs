//! Reference cases of the plant tests and benches: the thesis prototype in its test setups.

use meha_core::plant::Gains;
use meha_core::scenario::GainsChoice;
use meha_core::{Sizing, Spec};

/// The prototype with its load (Table 2-2 slope, sec. 5.4 inertia) and its sizing.
pub fn prototype() -> (Spec, Sizing) {
    let spec = Spec::prototype();
    let sizing = meha_core::size(&spec).expect("prototype sizes");
    (spec, sizing)
}

/// The prototype in the vice of Fig. 6-3 (no test load): the setup of Table 6-7.
pub fn prototype_in_vice() -> (Spec, Sizing) {
    let mut spec = Spec::prototype();
    spec.load.inertia_kg_m2 = 0.0;
    spec.load.hinge_moment_slope_nm_per_deg = 0.0;
    let sizing = meha_core::size(&spec).expect("prototype sizes");
    (spec, sizing)
}

/// The gains documented for Table 6-7 (SEED-NOTES): P 100 1/s on motor angle over a speed PI
/// of 0.04 V·s/rad and 6 V/rad.
pub fn table_6_7_gains() -> GainsChoice {
    GainsChoice::Explicit(Gains {
        kp_position: 100.0,
        ki_position: 0.0,
        kp_speed: 0.04,
        ki_speed: 6.0,
    })
}

/// Extreme designs of the example grid's axes (name, `[design]` overrides).
pub const EXTREMES: [(&str, &[(&str, f64)]); 8] = [
    ("lead 0.5 mm", &[("lead_mm", 0.5)]),
    (
        "lead 2 mm, gear 1",
        &[("lead_mm", 2.0), ("gear_ratio", 1.0)],
    ),
    ("gear ratio 1", &[("gear_ratio", 1.0)]),
    (
        "gear ratio 3, lead 1.5",
        &[("gear_ratio", 3.0), ("lead_mm", 1.5)],
    ),
    (
        "lever 18 mm, piston 8",
        &[("lever_mm", 18.0), ("output_piston_mm", 8.0)],
    ),
    (
        "lever 35 mm, piston 5",
        &[
            ("lever_mm", 35.0),
            ("output_piston_mm", 5.0),
            ("shaft_mm", 2.5),
        ],
    ),
    (
        "piston 5 mm",
        &[("output_piston_mm", 5.0), ("shaft_mm", 2.5)],
    ),
    ("piston 8 mm", &[("output_piston_mm", 8.0)]),
];

/// The prototype with `[design]` overrides.
pub fn with_design(overrides: &[(&str, f64)]) -> (Spec, Sizing) {
    let mut spec = Spec::prototype();
    for (k, v) in overrides {
        assert!(spec.set("design", k, *v), "no key {k}");
    }
    let sizing = meha_core::size(&spec).expect("sizes");
    (spec, sizing)
}

/// The simplified model of sec. 3.3 as a limit of the nonlinear plant: no friction, no
/// leakage, no channel losses, a (nearly) rigid fluid, and only the rotor and load inertias.
pub fn simplified(mut spec: Spec) -> (Spec, Sizing) {
    let d = &mut spec.design;
    d.friction_model = 0.0; // "fixed", with every force zero
    d.input_static_friction_n = 0.0;
    d.input_kinetic_friction_n = 0.0;
    d.output_static_friction_n = 0.0;
    d.output_kinetic_friction_n = 0.0;
    d.internal_leakage_m3_per_pa_s = 0.0;
    d.external_leakage_m3_per_pa_s = 0.0;
    d.channel_loss_coefficient = 0.0;
    d.bypass_loss_coefficient = 0.0;
    // The lowest viscosity the spec accepts; the laminar resistances are then zeroed below.
    spec.fluid.viscosity_pa_s = 1e-5;
    spec.fluid.bulk_modulus_pa = 1e11;
    let mut s = meha_core::size(&spec).expect("sizes");
    s.channel_resistance_pa_s_per_m3 = 0.0;
    s.bypass_resistance_pa_s_per_m3 = 0.0;
    s.inertia_gear_train_kg_m2 = 0.0;
    s.inertia_ballscrew_kg_m2 = 0.0;
    s.inertia_input_pistons_kg_m2 = 0.0;
    s.output_piston_mass_kg = 0.0;
    (spec, s)
}

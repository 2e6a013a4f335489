//! Prototype end to end through `size()`, and properties over random designs.

use super::*;
use crate::params::Spec;
use approx::assert_relative_eq;
use proptest::prelude::*;

fn proto() -> Sizing {
    size(&Spec::prototype()).unwrap()
}

#[test]
fn prototype_is_feasible() {
    let s = proto();
    assert!(s.feasible(), "{:?}", s.violations);
}

#[test]
fn prototype_transmission() {
    let s = proto();
    // Sec. 4.2: N = 110; sec. 4.6: 103.9 at extension (3–4 digits → 0.1 %).
    assert_relative_eq!(s.reduction_ratio_nominal, 110.0, max_relative = 1e-3);
    assert_relative_eq!(s.reduction_ratio_extension, 103.9, max_relative = 1e-3);
    assert!(s.reduction_ratio_min < s.reduction_ratio_extension);
    // Table 4-3 prints 1181 N from the rounded 0.094 Nm; K_t I = 0.0942 Nm → 1184 N (0.3 %).
    assert_relative_eq!(s.ballscrew_force_n, 1181.0, max_relative = 3e-3);
    assert_relative_eq!(s.input_stroke_nominal_m, 3.06e-3, max_relative = 2e-3);
    assert_relative_eq!(s.input_stroke_m, 5.0e-3, max_relative = 2e-3); // sec. 4.3: 5 mm
    assert_relative_eq!(s.output_stroke_m, 8.5e-3, max_relative = 1e-3); // sec. 4.9: 8.5 mm
    // Eq. 4-8: 20.9 MPa (with the rounded torque; 0.3 % as above).
    assert_relative_eq!(s.max_pressure_pa, 20.9e6, max_relative = 3e-3);
    assert_relative_eq!(s.output_force_n, 443.2, max_relative = 3e-3);
    // Sec. 4.6: 10.34 Nm stall torque; Table 6-8: 20.8 Nm for two (0.094 × 110 × 2 = 20.7).
    assert_relative_eq!(s.stall_torque_nm, 10.34, max_relative = 3e-3);
    assert_relative_eq!(2.0 * s.stall_torque_nm, 20.8, max_relative = 5e-3);
    // Holding current eq. 6-7: 1.16 A at 4 Nm (0.2 Nm/° × 20°).
    assert_relative_eq!(s.required_torque_nm, 4.0, max_relative = 1e-12);
    assert_relative_eq!(s.holding_current_a, 1.16, max_relative = 2e-3);
}

#[test]
fn prototype_flow_channels_accumulator() {
    let s = proto();
    assert_relative_eq!(s.max_flow_m3_per_s, 3.77e-6, max_relative = 2e-3); // eq. 4-13's Q
    assert_relative_eq!(s.max_output_speed_m_per_s, 0.1777, max_relative = 2e-3); // 0.179 printed from 3.79e-6
    // Predicted no-load output speed 439 °/s (sec. 6.2) with the printed 0.179 m/s and 23.35 mm;
    // the unrounded chain gives 436 °/s (0.6 %).
    assert_relative_eq!(
        s.no_load_speed_rad_per_s.to_degrees(),
        439.0,
        max_relative = 8e-3
    );
    assert_relative_eq!(s.bypass_drop_laminar_pa, 0.0395e6, max_relative = 6e-3); // eq. 4-13
    assert_relative_eq!(s.channel_drop_laminar_pa, 0.0126e6, max_relative = 6e-3); // eq. 4-14
    // With the CFD minor losses: the finest meshes of Tables 5-6 / 5-7 (88.3 / 403.7 kPa at
    // the CFD's 3.79e-6 m³/s); here at the formula's Q_max 3.77e-6 (the laminar-consistent
    // form is near linear in Q there): −0.52 % / −0.54 %, asserted 0.6 %.
    assert_relative_eq!(s.channel_drop_pa, 88.325e3, max_relative = 6e-3);
    assert_relative_eq!(s.bypass_drop_pa, 403.7e3, max_relative = 6e-3);
    assert_relative_eq!(s.input_chambers_volume_m3, 5.65e-7, max_relative = 2e-3); // eq. 4-15
    // Eq. 4-16 prints 4.45e-7; the formula with 8.5 mm gives 3.61e-7 (used here).
    assert_relative_eq!(s.output_chambers_volume_m3, 3.61e-7, max_relative = 2e-3);
    // Accumulator with the formula volume: x_a,max 6.4 mm (7 mm printed from 4.45e-7),
    // P_a 0.61 MPa (eq. 4-19 prints 0.62: −1.7 %), P_a,max 0.647 (0.66), P_a,min 0.556
    // (0.57): 2.5 %.
    assert_relative_eq!(s.accumulator_pressure_pa, 0.62e6, max_relative = 2e-2);
    assert_relative_eq!(s.accumulator_pressure_max_pa, 0.66e6, max_relative = 2.5e-2);
    assert_relative_eq!(s.accumulator_pressure_min_pa, 0.57e6, max_relative = 2.5e-2);
    assert!(s.accumulator_pressure_min_pa < s.accumulator_pressure_pa);
    assert!(s.accumulator_pressure_pa < s.accumulator_pressure_max_pa);
}

#[test]
fn prototype_inertia_structure_envelope() {
    let s = proto();
    // Table 5-8 component sum 4.28e-8 (the model gives 4.21e-8: motor gear without hub, 7800 kg/m³ shaft).
    assert_relative_eq!(s.inertia_transmission_kg_m2, 4.28e-8, max_relative = 2e-2);
    // Eq. 5-5's formula on Table 5-8's component sum gives 22.7 ms (`inertia::tests`; the
    // model's own sum, 4.21e-8, 22.68 ms); eq. 5-5 *prints* 23.2 ms, from the doubled total
    // 8.56e-8 (−2.25 %). Eq. 5-6's formula then gives 7.02 Hz; eq. 5-6 prints 6.86 Hz, from
    // 23.2 ms (+2.3 %). Asserted: the component-sum route at 0.2 %, and f = 1/(2πτ) exactly.
    assert_relative_eq!(s.time_constant_s, 22.7e-3, max_relative = 2e-3);
    assert_relative_eq!(s.time_constant_s, 23.2e-3, max_relative = 2.3e-2);
    assert_relative_eq!(
        s.bandwidth_hz,
        1.0 / (2.0 * std::f64::consts::PI * s.time_constant_s),
        max_relative = 1e-12
    );
    assert_relative_eq!(s.bandwidth_hz, 6.86, max_relative = 2.4e-2);
    // Masses of Table 5-8: 12.7 g input pistons, 5.28 g output piston. Calibration pins (the
    // piston lands are fitted): asserted at the fit's real error.
    assert_relative_eq!(s.input_pistons_mass_kg, 12.7e-3, max_relative = 1e-3);
    assert_relative_eq!(s.output_piston_mass_kg, 5.28e-3, max_relative = 1e-3);
    // Eq. 5-3 (F = 443 N, 23.33 mm): 30.1 MPa.
    assert_relative_eq!(s.lever_stress_pa, 30.1e6, max_relative = 6e-3);
    // Envelope 64 × 40.5 × 56 mm = 1.45e-4 m³ and mass 350 g: calibration pins (the fixed
    // parts and the miscellaneous mass are fitted to them), asserted at the fit's real error
    // (+0.086 % volume, −0.019 % length, 0 / 0, +0.0006 % mass).
    assert_relative_eq!(s.volume_m3, 1.45e-4, max_relative = 9e-4);
    assert_relative_eq!(s.length_m, 64e-3, max_relative = 2e-4);
    assert_relative_eq!(s.width_m, 40.5e-3, max_relative = 1e-9);
    assert_relative_eq!(s.height_m, 56e-3, max_relative = 1e-9);
    assert_relative_eq!(s.mass_kg, 0.350, max_relative = 1e-5);
    // Motor peak power 21.9 W (Table 4-1).
    assert_relative_eq!(s.motor_peak_power_w, 21.9, max_relative = 5e-3);
    // Power density: Table 6-8's 143,987 W/m³ uses the *measured* 461 °/s; with the
    // predicted 436 °/s the same formula gives 136e3 (5.7 % lower): both shown.
    let measured = s.stall_torque_nm * 461f64.to_radians() / 4.0 / s.volume_m3;
    assert_relative_eq!(measured, 143_987.0, max_relative = 0.01);
    assert_relative_eq!(s.power_density_w_per_m3, 136e3, max_relative = 0.01);
}

#[test]
fn eq_5_7_stiffness() {
    // Eq. 5-7: ΔV = 20.9 MPa / 1.3e9 × V_o = 1.62e-8 m³ with the printed V_o = 1.01e-6.
    let dv: f64 = 20.9e6 / 1.3e9 * (4.45e-7 + 5.65e-7);
    assert_relative_eq!(dv, 1.62e-8, max_relative = 3e-3);
    // Over the annulus and lever this is 1.88°; the printed 0.9° needs one side's half.
    let a: f64 = 21.21e-6;
    let full = (dv / a / 23.33e-3).to_degrees();
    assert_relative_eq!(full / 2.0, 0.94, max_relative = 1e-2);
    // meha compresses one side's volume (with channels): ≈ 1.0° for the prototype.
    let s = proto();
    assert!(
        (0.7..1.3).contains(&s.compliance_rad.to_degrees()),
        "{}",
        s.compliance_rad.to_degrees()
    );
}

#[test]
fn every_violation_is_named() {
    let mut spec = Spec::prototype();
    spec.design.shaft_mm = 6.0; // shaft as wide as the piston
    spec.design.lead_mm = 0.25; // ballscrew overloaded
    let s = size(&spec).unwrap();
    let names: Vec<_> = s.violations.iter().map(|v| v.quantity).collect();
    assert!(names.contains(&"shaft_mm"), "{names:?}");
    assert!(names.contains(&"ballscrew_force_n"), "{names:?}");
    let v = s
        .violations
        .iter()
        .find(|v| v.quantity == "ballscrew_force_n")
        .unwrap();
    assert!(v.value > v.limit);
}

fn design_strategy() -> impl Strategy<Value = Spec> {
    (
        0.5f64..3.0,
        0.5f64..4.0,
        4.0f64..10.0,
        0.0f64..0.8,
        15.0f64..40.0,
        4.0f64..8.0,
    )
        .prop_map(|(lead, gr, dp, shaft_frac, lever, dip)| {
            let mut s = Spec::prototype();
            s.design.lead_mm = lead;
            s.design.gear_ratio = gr;
            s.design.output_piston_mm = dp;
            s.design.shaft_mm = dp * shaft_frac;
            s.design.lever_mm = lever;
            s.design.input_piston_mm = dip;
            s
        })
}

proptest! {
    #[test]
    fn n_grows_with_gear_ratio_and_lever_and_falls_with_lead(spec in design_strategy(), k in 1.01f64..2.0) {
        let base = size(&spec).unwrap().reduction_ratio_nominal;
        let mut s = spec.clone(); s.design.gear_ratio *= k;
        prop_assert!(size(&s).unwrap().reduction_ratio_nominal > base);
        let mut s = spec.clone(); s.design.lever_mm *= k;
        prop_assert!(size(&s).unwrap().reduction_ratio_nominal > base);
        let mut s = spec.clone(); s.design.lead_mm *= k;
        prop_assert!(size(&s).unwrap().reduction_ratio_nominal < base);
    }

    #[test]
    fn pressure_times_area_is_force(spec in design_strategy()) {
        let s = size(&spec).unwrap();
        // Identities of eqs. 3-21 and 3-22: exact to rounding (1e-12).
        prop_assert!((s.max_pressure_pa * s.area_input_side_m2 / s.ballscrew_force_n - 1.0).abs() < 1e-12);
        prop_assert!((s.max_pressure_pa * s.area_output_m2 / s.output_force_n - 1.0).abs() < 1e-12);
    }

    #[test]
    fn power_density_finite_positive(spec in design_strategy()) {
        let s = size(&spec).unwrap();
        prop_assert!(s.power_density_w_per_m3.is_finite() && s.power_density_w_per_m3 > 0.0);
        prop_assert!(s.mass_kg.is_finite() && s.mass_kg > 0.0);
    }

    #[test]
    fn envelope_is_monotone(spec in design_strategy(), k in 1.0f64..1.5) {
        let base = size(&spec).unwrap();
        // Keys whose increase makes no part smaller (a wider *input* piston shortens the
        // nut stroke it needs, so it is covered by the envelope-level property below).
        for key in ["output_piston_mm", "lever_mm", "input_stroke_margin_mm", "output_stroke_margin_mm", "accumulator_piston_mm", "casing_wall_mm"] {
            let mut s = spec.clone();
            let v = s.design.get(key).unwrap();
            s.design.set(key, v * k + 1e-3);
            let bigger = size(&s).unwrap();
            prop_assert!(bigger.volume_m3 >= base.volume_m3, "{key}");
            prop_assert!(bigger.mass_kg >= base.mass_kg * (1.0 - 1e-12), "{key}");
        }
    }

    #[test]
    fn envelope_model_is_monotone_in_every_stroke_and_diameter(v in proptest::collection::vec(1e-3f64..0.05, 11), idx in 0usize..11, k in 1.0f64..2.0) {
        let mk = |v: &[f64]| envelope::EnvelopeInputs {
            input_stroke: v[0], output_stroke: v[1], accumulator_travel: v[2], motor_diameter: v[3],
            ballscrew_gear_tip: v[4], input_piston: v[5], input_pistons_per_side: 1.0 + (v[6] * 100.0).floor(),
            output_piston: v[7], accumulator_piston: v[8], wall: v[9], lever: v[10],
        };
        let base = envelope::envelope(&mk(&v)).volume();
        let mut w = v.clone();
        w[idx] *= k;
        prop_assert!(envelope::envelope(&mk(&w)).volume() >= base);
    }

    #[test]
    fn invalid_design_is_an_error_never_nan(spec in design_strategy(), bad in prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), Just(f64::INFINITY)], idx in 0usize..10) {
        let keys = ["lead_mm", "gear_ratio", "input_piston_mm", "output_piston_mm", "lever_mm", "neutral_length_mm", "channel_mm", "bypass_mm", "accumulator_piston_mm", "gear_module_mm"];
        let mut s = spec.clone();
        s.design.set(keys[idx], bad);
        let err = size(&s).unwrap_err().to_string();
        prop_assert!(err.contains(keys[idx]), "{err}");
    }
}

proptest! {
    /// Issue 12's ties: lead and gear ratio only scale the transmission (N ∝ gear ratio / lead),
    /// so two designs that differ only in them have the same input stroke, envelope length and
    /// — above the ballscrew speed limit's gear ratio, where the motor runs at its no-load
    /// speed — the same peak power, to the bit: equal physics, equal objectives (the front
    /// then keeps only the one that tracks best, not near-duplicates a few ulps apart).
    #[test]
    fn lead_and_gear_ratio_do_not_move_stroke_length_or_peak_power_by_an_ulp(
        spec in design_strategy(), lead in 0.3f64..3.0, gr in 1.0f64..4.0,
    ) {
        let mut other = spec.clone();
        other.design.lead_mm = lead;
        other.design.gear_ratio = gr;
        let (a, b) = (size_unchecked(&spec), size_unchecked(&other));
        prop_assert_eq!(a.input_stroke_nominal_m.to_bits(), b.input_stroke_nominal_m.to_bits());
        prop_assert_eq!(a.input_stroke_m.to_bits(), b.input_stroke_m.to_bits());
        prop_assert_eq!(a.length_m.to_bits(), b.length_m.to_bits());
        let limit_ratio = |s: &Spec| s.motor.no_load_speed_rpm / s.limits.ballscrew_speed_limit_rpm;
        if spec.design.gear_ratio >= limit_ratio(&spec) && gr >= limit_ratio(&other) {
            prop_assert_eq!(a.peak_power_w.to_bits(), a.motor_peak_power_w.to_bits());
            prop_assert_eq!(a.peak_power_w.to_bits(), b.peak_power_w.to_bits());
        }
        // The cancelled forms equal the thesis's N-based ones to rounding: eq. 3-13 via N
        // and sec. 2.1's N T_stall × no-load output speed / 4, within 1e-14 relative (a
        // dozen roundings of 1.1e-16 each).
        let via_n = transmission::input_stroke_nominal(
            b.reduction_ratio_nominal, gr, crate::units::deg(other.requirement.amplitude_deg),
            crate::units::mm(lead),
        );
        prop_assert!((via_n / b.input_stroke_nominal_m - 1.0).abs() < 1e-14);
        let via_output = b.stall_torque_nm * b.no_load_speed_rad_per_s / 4.0;
        prop_assert!((via_output / b.peak_power_w - 1.0).abs() < 1e-14);
    }
}

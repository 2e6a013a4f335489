//! The sizing report: the JSON object of `meha-explore size --json` (and `meha.size()`), and
//! the human-readable table.

use meha_core::Sizing;
use meha_core::units::{to_deg, to_mm};
use serde_json::{Map, Value};
use std::fmt::Write as _;

/// Every field of [`Sizing`] (SI, unit in the key) plus `feasible` and the user-unit
/// conveniences `no_load_speed_deg_per_s` and `compliance_deg`. Non-finite values (a lever
/// geometry with no real sin θ) are `null`.
pub fn sizing_json(s: &Sizing) -> Value {
    let mut map = match serde_json::to_value(s) {
        Ok(Value::Object(m)) => m,
        _ => Map::new(),
    };
    map.insert(
        "no_load_speed_deg_per_s".into(),
        num(to_deg(s.no_load_speed_rad_per_s)),
    );
    map.insert("compliance_deg".into(), num(to_deg(s.compliance_rad)));
    map.insert("feasible".into(), Value::Bool(s.feasible()));
    Value::Object(map)
}

fn num(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// A readable table of the quantities an actuator engineer checks first, in user units.
pub fn sizing_table(s: &Sizing) -> String {
    let rows: [(&str, f64, &str); 35] = [
        (
            "reduction ratio N (nominal)",
            s.reduction_ratio_nominal,
            "–",
        ),
        (
            "reduction ratio N (min over stroke)",
            s.reduction_ratio_min,
            "–",
        ),
        ("motor stall torque", s.motor_stall_torque_nm, "Nm"),
        (
            "motor speed limit",
            meha_core::units::to_rpm(s.motor_speed_limit_rad_per_s),
            "rpm",
        ),
        ("ballscrew force at stall", s.ballscrew_force_n, "N"),
        ("max pressure ΔP", s.max_pressure_pa / 1e6, "MPa"),
        ("output force", s.output_force_n, "N"),
        ("stall torque (nominal)", s.stall_torque_nm, "Nm"),
        (
            "stall torque (min over stroke)",
            s.stall_torque_min_nm,
            "Nm",
        ),
        ("required hinge moment", s.required_torque_nm, "Nm"),
        ("input stroke (designed)", to_mm(s.input_stroke_m), "mm"),
        ("output stroke (designed)", to_mm(s.output_stroke_m), "mm"),
        ("max flow", s.max_flow_m3_per_s * 1e6, "cm³/s"),
        ("max output-piston speed", s.max_output_speed_m_per_s, "m/s"),
        (
            "no-load output speed",
            to_deg(s.no_load_speed_rad_per_s),
            "deg/s",
        ),
        (
            "fluid kinematic viscosity",
            s.kinematic_viscosity_mm2_per_s,
            "mm²/s",
        ),
        ("fluid dynamic viscosity", s.viscosity_pa_s, "Pa·s"),
        ("fluid density", s.density_kg_per_m3, "kg/m³"),
        ("fluid bulk modulus", s.bulk_modulus_pa / 1e9, "GPa"),
        ("channel drop at Q_max", s.channel_drop_pa / 1e3, "kPa"),
        ("bypass drop at Q_max", s.bypass_drop_pa / 1e3, "kPa"),
        (
            "accumulator pressure (nominal)",
            s.accumulator_pressure_pa / 1e6,
            "MPa",
        ),
        (
            "accumulator pressure (cold)",
            s.accumulator_pressure_min_pa / 1e6,
            "MPa",
        ),
        (
            "accumulator pressure (hot)",
            s.accumulator_pressure_max_pa / 1e6,
            "MPa",
        ),
        (
            "accumulator pressure (at temperature)",
            s.accumulator_pressure_at_temperature_pa / 1e6,
            "MPa",
        ),
        (
            "transmission inertia J_t",
            s.inertia_transmission_kg_m2,
            "kg·m²",
        ),
        ("time constant τ", s.time_constant_s * 1e3, "ms"),
        ("bandwidth", s.bandwidth_hz, "Hz"),
        ("hydraulic compliance", to_deg(s.compliance_rad), "deg"),
        ("envelope", to_mm(s.length_m), "mm long"),
        ("volume", s.volume_m3 * 1e6, "cm³"),
        ("mass", s.mass_kg * 1e3, "g"),
        ("peak power", s.peak_power_w, "W"),
        ("power density", s.power_density_w_per_m3, "W/m³"),
        ("lever stress (eq. 3-39)", s.lever_stress_pa / 1e6, "MPa"),
    ];
    let mut out = String::new();
    match s.temperature_c {
        Some(t) => {
            let _ = writeln!(out, "{:<38} {t:>14.6} °C", "fluid temperature");
        }
        None => {
            let _ = writeln!(
                out,
                "{:<38} {:>14} (fixed [fluid] values)",
                "fluid temperature", "-"
            );
        }
    }
    for (name, v, unit) in rows {
        if v != 0.0 && v.abs() < 1e-3 {
            let _ = writeln!(out, "{name:<38} {v:>14.4e} {unit}");
        } else {
            let _ = writeln!(out, "{name:<38} {v:>14.6} {unit}");
        }
    }
    let _ = writeln!(
        out,
        "{:<38} {:>14} {}x{}x{} mm",
        "envelope box",
        "",
        fmt1(to_mm(s.length_m)),
        fmt1(to_mm(s.width_m)),
        fmt1(to_mm(s.height_m))
    );
    if s.feasible() {
        let _ = writeln!(out, "\nfeasible: yes");
    } else {
        let _ = writeln!(
            out,
            "\nfeasible: no — {} violated limit(s):",
            s.violations.len()
        );
        for v in &s.violations {
            let _ = writeln!(out, "  {v}");
        }
    }
    out
}

fn fmt1(v: f64) -> String {
    format!("{v:.1}")
}

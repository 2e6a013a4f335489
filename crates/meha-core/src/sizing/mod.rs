//! Analytical sizing of a MEHA (thesis chapters 3–4): [`size`] turns a [`Spec`] (user units)
//! into a [`Sizing`] (SI), with a feasibility verdict naming every violated limit.
//!
//! One concept per file: [`transmission`] (N, sin θ, ballscrew), [`gears`], [`pistons`],
//! [`flow`], [`channels`], [`accumulator`], [`structure`], [`inertia`], [`envelope`],
//! [`aero`], [`characterisation`] (chapter 6 identification), [`feasibility`], [`studies`],
//! [`leakage`] (leakage coefficients at the fluid's viscosity). The fluid state itself comes
//! from [`crate::fluid`].

pub mod accumulator;
pub mod aero;
pub mod channels;
pub mod characterisation;
pub mod envelope;
pub mod feasibility;
pub mod flow;
pub mod gears;
pub mod inertia;
pub mod leakage;
pub mod pistons;
pub mod structure;
pub mod studies;
pub mod transmission;

pub use feasibility::{Bound, Violation};

use crate::error::ParamError;
use crate::params::Spec;
use crate::units::{circle_area, deg, g, mm, mpa, n_per_mm, nm_per_deg, rpm};
use serde::Serialize;
use std::f64::consts::PI;

/// Every derived quantity of one design, in SI. The plant takes its areas, volumes, inertias,
/// ratios and resistances from here and nowhere else.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(missing_docs)] // each field is documented by its unit suffix and the comment above it
pub struct Sizing {
    // --- transmission (eqs. 3-2..3-4, 3-10..3-13) ---
    /// Gear ratio N_b/N_e (–).
    pub gear_ratio: f64,
    /// Ballscrew lead per revolution (m/rev).
    pub lead_m_per_rev: f64,
    /// Ballscrew lead per radian L/(2π) (m/rad).
    pub lead_m_per_rad: f64,
    /// Lever length l_l (m).
    pub lever_m: f64,
    /// Neutral output-piston length x_o (m).
    pub neutral_length_m: f64,
    /// Maximum deflection δ_max (rad).
    pub deflection_max_rad: f64,
    /// One input piston's area (m²).
    pub area_one_input_piston_m2: f64,
    /// Total input-piston area on one side of the nut (m²): the A_ip of eq. 3-2.
    pub area_input_side_m2: f64,
    /// Output-piston annulus A (m²).
    pub area_output_m2: f64,
    /// sin θ at full extension (eq. 3-3) and retraction (eq. 3-4) (–).
    pub sin_theta_extension: f64,
    pub sin_theta_retraction: f64,
    /// Total reduction ratio at neutral (sin θ = 1), eq. 3-2 (–).
    pub reduction_ratio_nominal: f64,
    /// At full extension / retraction and the smallest over the stroke (–).
    pub reduction_ratio_extension: f64,
    pub reduction_ratio_retraction: f64,
    pub reduction_ratio_min: f64,
    /// Motor stall torque K_t I_max (Nm).
    pub motor_stall_torque_nm: f64,
    /// Motor no-load speed (rad/s).
    pub motor_no_load_speed_rad_per_s: f64,
    /// Motor speed limit: no-load or ballscrew limit × ratio (rad/s), sec. 4.3.
    pub motor_speed_limit_rad_per_s: f64,
    /// Ballscrew shaft torque at stall (Nm), eq. 3-10.
    pub ballscrew_torque_nm: f64,
    /// Nut force at stall (N), eq. 3-11.
    pub ballscrew_force_n: f64,
    /// Motor rotation for δ_max (rad), eq. 3-12.
    pub motor_angle_max_rad: f64,
    /// Nominal nut stroke (m), eq. 3-13; designed stroke = nominal + margin (m).
    pub input_stroke_nominal_m: f64,
    pub input_stroke_m: f64,
    /// Nut stroke from volume continuity, eq. 3-24 (m).
    pub input_stroke_from_volume_m: f64,
    // --- gears (eqs. 3-14..3-20) ---
    pub motor_gear_diameter_m: f64,
    pub idler_gear_diameter_m: f64,
    pub ballscrew_gear_diameter_m: f64,
    /// Contact ratios as eqs. 3-17/3-18 print them (–).
    pub contact_ratio_motor_thesis: f64,
    pub contact_ratio_ballscrew_thesis: f64,
    /// Textbook contact ratios, used for feasibility (–).
    pub contact_ratio_motor: f64,
    pub contact_ratio_ballscrew: f64,
    /// Tooth force T/(d_e/2) (N), eq. 3-20, and AGMA bending stress (Pa), eq. 3-19.
    pub gear_force_n: f64,
    pub gear_bending_stress_pa: f64,
    // --- pistons (eqs. 3-21..3-24) ---
    /// ΔP_max above the accumulator pressure (Pa), eq. 3-21.
    pub max_pressure_pa: f64,
    /// Output force at ΔP_max (N), eq. 3-22.
    pub output_force_n: f64,
    /// Output stall torque at neutral (Nm), eqs. 3-9 / 3-23.
    pub stall_torque_nm: f64,
    /// Smallest stall torque over the stroke (Nm): at the smallest sin θ.
    pub stall_torque_min_nm: f64,
    /// Nominal output stroke l_l tan δ_max (m); designed = nominal + margin (m).
    pub output_stroke_nominal_m: f64,
    pub output_stroke_m: f64,
    // --- flow (eqs. 3-25, 3-26, 4-10..4-12) ---
    pub max_nut_speed_m_per_s: f64,
    pub max_flow_m3_per_s: f64,
    pub max_output_speed_m_per_s: f64,
    /// No-load output speed ẋ_max / l_l (rad/s).
    pub no_load_speed_rad_per_s: f64,
    // --- fluid state (crate::fluid; the fixed `[fluid]` values without `temperature_c`) ---
    /// Operating temperature (°C); `None`: the fixed state of `[fluid]`.
    pub temperature_c: Option<f64>,
    /// Kinematic viscosity (mm²/s), dynamic viscosity (Pa·s), density (kg/m³) and bulk
    /// modulus (Pa) at the operating temperature: what the channels, plant and stiffness use.
    pub kinematic_viscosity_mm2_per_s: f64,
    pub viscosity_pa_s: f64,
    pub density_kg_per_m3: f64,
    pub bulk_modulus_pa: f64,
    /// Internal and external leakage coefficients at that viscosity (m³/(Pa·s)).
    pub internal_leakage_m3_per_pa_s: f64,
    pub external_leakage_m3_per_pa_s: f64,
    // --- channels (eqs. 3-27..3-31 + CFD minor losses) ---
    /// Linear (Pa·s/m³: Hagen–Poiseuille plus the laminar minor losses) and quadratic
    /// (Pa·s²/m⁶) coefficients of one side's connecting channel, Δp = R Q + K Q|Q|.
    pub channel_resistance_pa_s_per_m3: f64,
    pub channel_quadratic_pa_s2_per_m6: f64,
    /// Same for the bypass path.
    pub bypass_resistance_pa_s_per_m3: f64,
    pub bypass_quadratic_pa_s2_per_m6: f64,
    /// Drops at Q_max: the straight channel's Hagen–Poiseuille drop only (eqs. 4-13, 4-14)
    /// and with the CFD minor losses (Pa).
    pub channel_drop_laminar_pa: f64,
    pub bypass_drop_laminar_pa: f64,
    pub channel_drop_pa: f64,
    pub bypass_drop_pa: f64,
    // --- volumes and accumulator (eqs. 3-32..3-38) ---
    /// All input chambers V_ip (eq. 3-32) and both output chambers V (eq. 3-33) (m³).
    pub input_chambers_volume_m3: f64,
    pub output_chambers_volume_m3: f64,
    /// Connecting-channel volume of one side (m³).
    pub channel_volume_m3: f64,
    /// Fluid volume of one side at neutral, the V_o of eq. 3-55 (m³).
    pub side_volume_m3: f64,
    /// One side's volume of a bypassed MEHA (output chamber + half the bypass) (m³), eq. 3-59.
    pub damped_side_volume_m3: f64,
    pub thermal_volume_change_m3: f64,
    pub accumulator_area_m2: f64,
    pub accumulator_spring_n_per_m: f64,
    pub accumulator_stroke_m: f64,
    /// Spring compression at the nominal temperature x_a,max + x_a0 (m).
    pub accumulator_compression_m: f64,
    pub accumulator_pressure_pa: f64,
    pub accumulator_pressure_min_pa: f64,
    pub accumulator_pressure_max_pa: f64,
    /// Spring compression (m) and accumulator pressure (Pa) at the operating temperature
    /// (eqs. 3-36..3-38 at T); the nominal ones without `temperature_c`.
    pub accumulator_compression_at_temperature_m: f64,
    pub accumulator_pressure_at_temperature_pa: f64,
    /// Peak chamber pressure: ΔP_max over the hot accumulator pressure (Pa).
    pub peak_static_pressure_pa: f64,
    // --- structure ---
    pub lever_stress_pa: f64,
    pub lever_stress_beam_pa: f64,
    pub hoop_stress_pa: f64,
    pub ballscrew_static_margin: f64,
    pub bearing_load_n: f64,
    pub bearing_margin: f64,
    /// Nut force while holding the required hinge moment (N), checked against the dynamic rating.
    pub holding_nut_force_n: f64,
    // --- inertia (eqs. 3-40..3-44, 2-11, 2-12) ---
    pub inertia_gear_train_kg_m2: f64,
    pub inertia_ballscrew_kg_m2: f64,
    pub inertia_input_pistons_kg_m2: f64,
    pub inertia_output_piston_kg_m2: f64,
    /// J_t of eq. 3-44 (without the motor rotor) (kg·m²).
    pub inertia_transmission_kg_m2: f64,
    /// Load inertia at the motor I/N² (kg·m²).
    pub inertia_load_reflected_kg_m2: f64,
    pub time_constant_s: f64,
    pub bandwidth_hz: f64,
    // --- masses (kg) ---
    pub nut_mass_kg: f64,
    pub input_pistons_mass_kg: f64,
    pub output_piston_mass_kg: f64,
    // --- stiffness (eq. 5-7) ---
    /// Compressed volume of one side at ΔP_max (m³) and the output rotation it allows (rad).
    pub compliance_volume_m3: f64,
    pub compliance_rad: f64,
    // --- load and requirement ---
    /// Hinge-moment slope (Nm/rad): `[load]` or eq. 2-7 from `[aero]`.
    pub hinge_moment_slope_nm_per_rad: f64,
    pub load_inertia_kg_m2: f64,
    /// Hinge moment at δ_max (Nm).
    pub required_torque_nm: f64,
    /// Friction-free holding current at δ_max (A), eq. 6-7.
    pub holding_current_a: f64,
    /// Peak motor speed to track ±δ_max at f (rad/s) and the ballscrew speed it means (rad/s).
    pub required_motor_speed_rad_per_s: f64,
    pub required_ballscrew_speed_rad_per_s: f64,
    // --- envelope, power ---
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    pub volume_m3: f64,
    pub mass_kg: f64,
    /// Motor peak power (W) and actuator peak power T_stall ω_no-load/4 (W), sec. 2.1, at
    /// the output: N T_stall · (ω_limit / N) / 4 = T_stall ω_limit / 4.
    pub motor_peak_power_w: f64,
    pub peak_power_w: f64,
    pub power_density_w_per_m3: f64,
    // --- verdict ---
    pub violations: Vec<Violation>,
}

impl Sizing {
    /// No limit is violated.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }
}

/// Size one design: every derived quantity of chapters 3–4 and its feasibility.
///
/// Invalid input (non-finite, non-positive sizes, out-of-range values) is an error naming the
/// field; a design that is merely infeasible is a `Sizing` with its violations.
pub fn size(spec: &Spec) -> Result<Sizing, ParamError> {
    spec.validate()?;
    Ok(size_unchecked(spec))
}

/// [`size`] without validation; for callers that validated the spec already (the explorer's
/// hot loop). The result of an invalid spec is unspecified (but never a panic).
pub fn size_unchecked(spec: &Spec) -> Sizing {
    let d = &spec.design;
    let m = &spec.motor;
    let f = &spec.fluid;
    let fl = crate::fluid::state(f);
    let lim = &spec.limits;
    let req = &spec.requirement;

    // Transmission.
    let gear_ratio = d.gear_ratio;
    let lead = mm(d.lead_mm);
    let lead_rad = lead / (2.0 * PI);
    let lever = mm(d.lever_mm);
    let x_o = mm(d.neutral_length_mm);
    let delta_max = deg(req.amplitude_deg);
    let a_one = circle_area(mm(d.input_piston_mm));
    let a_in = d.input_pistons_per_side * a_one;
    let a_out = pistons::output_area(mm(d.output_piston_mm), mm(d.shaft_mm));
    let s_ext = transmission::sin_theta(lever, x_o, delta_max).unwrap_or(f64::NAN);
    let s_ret = transmission::sin_theta(lever, x_o, -delta_max).unwrap_or(f64::NAN);
    let s_min = s_ext.min(s_ret);
    let n_nom = transmission::reduction_ratio(a_out, a_in, gear_ratio, lever, lead, 1.0); // eq. 3-2
    let t_stall = m.torque_constant_nm_per_a * lim.current_limit_a; // eq. 2-10 at the limit
    let w_no_load = rpm(m.no_load_speed_rpm);
    let w_limit =
        flow::motor_speed_limit(w_no_load, rpm(lim.ballscrew_speed_limit_rpm), gear_ratio);
    let f_b = transmission::ballscrew_force(gear_ratio, lead, t_stall); // eq. 3-11
    // Eq. 3-13 with N (eq. 3-2) substituted: gear ratio and lead cancel, so designs that differ
    // only in them get bitwise the same stroke (and envelope).
    let x_ip_nom = transmission::input_stroke_nominal_cancelled(a_out, a_in, lever, delta_max);
    let x_ip = x_ip_nom + mm(d.input_stroke_margin_mm);

    // Gears.
    let module = mm(d.gear_module_mm);
    let ne = d.motor_gear_teeth;
    let nb = gear_ratio * ne;
    let ni = d.idler_gear_teeth;
    let de = gears::pitch_diameter(module, ne); // eq. 3-14
    let db = gears::pitch_diameter(module, nb); // eq. 3-15
    let di = gears::pitch_diameter(module, ni); // eq. 3-16
    // Without idlers the motor gear meshes the ballscrew gear directly.
    let (mate_e, mate_b) = if d.idler_count > 0.0 {
        (di, di)
    } else {
        (db, de)
    };
    let gear_force = gears::tooth_force(t_stall, de); // eq. 3-20
    let w = mm(d.gear_face_width_mm);

    // Pistons.
    let dp = pistons::max_pressure(f_b, a_in); // eq. 3-21
    let f_out = pistons::output_force(dp, a_out); // eq. 3-22
    let x_out_nom = pistons::output_stroke_nominal(lever, delta_max);
    let x_out = x_out_nom + mm(d.output_stroke_margin_mm);

    // Flow.
    let v_nut = flow::nut_speed(w_limit, gear_ratio, lead); // eq. 3-25
    let q_max = flow::flow(a_in, v_nut); // eq. 3-26
    let v_out = flow::output_speed(q_max, a_out); // eq. 4-12

    // Channels, at the fluid state: the straight channel's laminar drop (eqs. 3-30, 3-31)
    // plus the minor losses fitted to the CFD points (`channels::minor_losses`,
    // `channel_loss_model`).
    let hp_c =
        channels::laminar_resistance(fl.viscosity_pa_s, mm(d.channel_length_mm), mm(d.channel_mm));
    let (lin_c, k_c) = channels::minor_losses(
        d.channel_loss_coefficient,
        d.channel_losses(),
        fl.density_kg_per_m3,
        fl.viscosity_pa_s,
        mm(d.channel_mm),
    );
    let r_c = hp_c + lin_c;
    let hp_by =
        channels::laminar_resistance(fl.viscosity_pa_s, mm(d.bypass_length_mm), mm(d.bypass_mm));
    let (lin_by, k_by) = channels::minor_losses(
        d.bypass_loss_coefficient,
        d.channel_losses(),
        fl.density_kg_per_m3,
        fl.viscosity_pa_s,
        mm(d.bypass_mm),
    );
    let r_by = hp_by + lin_by;
    let (leak_i, leak_e) = match fl.temperature_c {
        None => (
            d.internal_leakage_m3_per_pa_s,
            d.external_leakage_m3_per_pa_s,
        ),
        Some(_) => (
            leakage::at_viscosity(
                d.internal_leakage_m3_per_pa_s,
                f.viscosity_pa_s,
                fl.viscosity_pa_s,
            ),
            leakage::at_viscosity(
                d.external_leakage_m3_per_pa_s,
                f.viscosity_pa_s,
                fl.viscosity_pa_s,
            ),
        ),
    };

    // Volumes and accumulator.
    let v_ip = accumulator::input_chambers_volume(a_in, x_ip); // eq. 3-32
    let v_op = accumulator::output_chambers_volume(a_out, x_out); // eq. 3-33
    let v_total = v_ip + v_op;
    let v_channel = circle_area(mm(d.channel_mm)) * mm(d.channel_length_mm);
    let v_bypass = circle_area(mm(d.bypass_mm)) * mm(d.bypass_length_mm);
    let side_volume = 0.5 * v_total + v_channel;
    let damped_side_volume = 0.5 * v_op + v_channel + 0.5 * v_bypass;
    let cold = lim.temperature_nominal_c - lim.temperature_min_c;
    let hot = lim.temperature_max_c - lim.temperature_nominal_c;
    let dv = accumulator::thermal_volume_change(f.thermal_expansion_per_k, v_total, cold); // eq. 3-34
    let a_ac = circle_area(mm(d.accumulator_piston_mm));
    let k_ac = n_per_mm(d.accumulator_spring_n_per_mm);
    let x_a = accumulator::stroke(d.accumulator_safety_factor, dv, a_ac); // eq. 3-35
    let comp = x_a + mm(d.accumulator_precompression_mm);
    let p_a = accumulator::pressure(k_ac, a_ac, comp); // eq. 3-36
    let dv_hot = accumulator::thermal_volume_change(f.thermal_expansion_per_k, v_total, hot);
    let p_a_max = accumulator::pressure(k_ac, a_ac, comp + dv_hot / a_ac); // eq. 3-37, sign corrected
    let p_a_min = accumulator::pressure(k_ac, a_ac, comp - dv / a_ac); // eq. 3-38
    // At the operating temperature: eqs. 3-37/3-38 with T in place of T_max / T_min (the
    // same expressions, so T = T_max gives P_a,max and T = T_min gives P_a,min bit for bit).
    let (comp_t, p_a_t) = match fl.temperature_c {
        None => (comp, p_a),
        Some(t) => {
            let dv_t = accumulator::thermal_volume_change(
                f.thermal_expansion_per_k,
                v_total,
                t - lim.temperature_nominal_c,
            );
            let c = comp + dv_t / a_ac;
            (c, accumulator::pressure(k_ac, a_ac, c))
        }
    };

    // Masses.
    let rho_s = d.steel_density_kg_per_m3;
    let m_nut = g(d.nut_mass_g);
    let n_ip_total = 2.0 * d.input_pistons_per_side;
    let m_ip = n_ip_total
        * envelope::rod_mass(
            rho_s,
            mm(d.input_piston_mm),
            x_ip + envelope::INPUT_PISTON_LAND,
        );
    let m_op = envelope::rod_mass(rho_s, mm(d.output_piston_mm), envelope::OUTPUT_PISTON_HEAD)
        + envelope::rod_mass(
            rho_s,
            mm(d.shaft_mm),
            2.0 * (x_out + envelope::OUTPUT_ROD_EXTRA),
        );

    // Inertia.
    let j_me = gears::disc_inertia(rho_s, w, de);
    let j_i = gears::disc_inertia(rho_s, w, di);
    let j_bg = gears::disc_inertia(rho_s, w, db);
    let m_shaft = envelope::rod_mass(
        rho_s,
        mm(d.ballscrew_shaft_mm),
        mm(d.ballscrew_shaft_length_mm),
    );
    // Solid shaft: J = m r²/2.
    let j_bs = m_shaft * (mm(d.ballscrew_shaft_mm) / 2.0).powi(2) / 2.0;
    let j_g = inertia::gear_train(j_me, j_i, d.idler_count, j_bg, ne, ni, nb); // eq. 3-40
    let j_b = inertia::ballscrew(j_bs, m_nut, gear_ratio, lead_rad); // eq. 3-41
    let j_ip = inertia::input_pistons(m_ip, gear_ratio, lead_rad); // eq. 3-42
    let j_op = inertia::output_piston(m_op, gear_ratio, lead_rad, a_in, a_out); // eq. 3-43
    let j_t = j_g + j_b + j_ip + j_op; // eq. 3-44
    let j_load = spec.load.inertia_kg_m2;
    let tau = inertia::time_constant(
        m.resistance_ohm,
        m.inertia_kg_m2,
        j_t,
        j_load,
        n_nom,
        m.torque_constant_nm_per_a,
        m.back_emf_v_s_per_rad,
    ); // eq. 2-12

    // Load and requirement.
    let slope = match &spec.aero {
        Some(a) => aero::hinge_moment_slope(a, delta_max), // eq. 2-7
        None => nm_per_deg(spec.load.hinge_moment_slope_nm_per_deg),
    };
    let t_req = slope * delta_max;
    let w_req = n_nom * delta_max * 2.0 * PI * req.frequency_hz;
    let holding_nut = transmission::ballscrew_force(gear_ratio, lead, t_req / n_nom);

    // Stiffness (eq. 5-7, one side's volume compressed; SEED-NOTES).
    let dv_comp = dp / fl.bulk_modulus_pa * side_volume;
    let compliance = dv_comp / a_out / lever;

    // Envelope and power.
    let env = envelope::envelope(&envelope::EnvelopeInputs {
        input_stroke: x_ip,
        output_stroke: x_out,
        accumulator_travel: comp,
        motor_diameter: mm(m.diameter_mm),
        ballscrew_gear_tip: db + 2.0 * module,
        input_piston: mm(d.input_piston_mm),
        input_pistons_per_side: d.input_pistons_per_side,
        output_piston: mm(d.output_piston_mm),
        accumulator_piston: mm(d.accumulator_piston_mm),
        wall: mm(d.casing_wall_mm),
        lever,
    });
    let volume = env.volume();
    let m_gears = gears::disc_mass(rho_s, w, de)
        + d.idler_count * gears::disc_mass(rho_s, w, di)
        + gears::disc_mass(rho_s, w, db);
    let m_lever = rho_s
        * mm(d.lever_breadth_mm)
        * mm(d.lever_height_mm)
        * lever
        * envelope::LEVER_SOLID_FRACTION;
    // The fluid's mass is what was filled at T_0 (conserved as it expands).
    let rho_fill = match fl.temperature_c {
        None => f.density_kg_per_m3,
        Some(_) => crate::fluid::state_at(f, lim.temperature_nominal_c).density_kg_per_m3,
    };
    let m_fluid = rho_fill * (2.0 * side_volume + a_ac * x_a);
    let m_casing = d.casing_density_kg_per_m3 * envelope::CASING_SOLID_FRACTION * volume;
    let mass = g(m.mass_g)
        + m_nut
        + m_shaft
        + m_gears
        + m_ip
        + m_op
        + m_lever
        + m_fluid
        + m_casing
        + envelope::MISC_MASS;
    let stall = n_nom * t_stall; // eq. 3-9, = ΔP A l_l (eq. 3-23 at sin θ = 1)
    let no_load = v_out / lever;
    // Sec. 2.1 at the output, P = (N T_stall)(ω_limit/N)/4: the lossless transmission cancels
    // N, so P is the motor's line at its speed limit, computed without N so that designs that
    // differ only in lead and gear ratio get bitwise the same power (issue 12's ties).
    let p_peak = envelope::peak_power(t_stall, w_limit);

    // Structure.
    let lever_stress =
        structure::lever_stress(f_out, lever, mm(d.lever_breadth_mm), mm(d.lever_height_mm)); // eq. 3-39
    let hoop = structure::hoop_stress(
        dp + p_a_max,
        mm(d.output_piston_mm).max(mm(d.input_piston_mm)),
        mm(d.casing_wall_mm),
    ); // eq. 4-22
    let bearing = structure::bearing_load(f_b); // eq. 4-6

    let mut s = Sizing {
        gear_ratio,
        lead_m_per_rev: lead,
        lead_m_per_rad: lead_rad,
        lever_m: lever,
        neutral_length_m: x_o,
        deflection_max_rad: delta_max,
        area_one_input_piston_m2: a_one,
        area_input_side_m2: a_in,
        area_output_m2: a_out,
        sin_theta_extension: s_ext,
        sin_theta_retraction: s_ret,
        reduction_ratio_nominal: n_nom,
        reduction_ratio_extension: n_nom * s_ext,
        reduction_ratio_retraction: n_nom * s_ret,
        reduction_ratio_min: n_nom * s_min,
        motor_stall_torque_nm: t_stall,
        motor_no_load_speed_rad_per_s: w_no_load,
        motor_speed_limit_rad_per_s: w_limit,
        ballscrew_torque_nm: transmission::ballscrew_torque(gear_ratio, t_stall),
        ballscrew_force_n: f_b,
        motor_angle_max_rad: transmission::motor_angle_max(n_nom, delta_max),
        input_stroke_nominal_m: x_ip_nom,
        input_stroke_m: x_ip,
        input_stroke_from_volume_m: pistons::input_stroke_from_volume(a_out, x_out_nom, a_in),
        motor_gear_diameter_m: de,
        idler_gear_diameter_m: di,
        ballscrew_gear_diameter_m: db,
        contact_ratio_motor_thesis: gears::contact_ratio_thesis(module, de, mate_e),
        contact_ratio_ballscrew_thesis: gears::contact_ratio_thesis(module, db, mate_b),
        contact_ratio_motor: gears::contact_ratio(module, de, mate_e),
        contact_ratio_ballscrew: gears::contact_ratio(module, db, mate_b),
        gear_force_n: gear_force,
        gear_bending_stress_pa: gears::bending_stress(gear_force, module, w),
        max_pressure_pa: dp,
        output_force_n: f_out,
        stall_torque_nm: stall,
        stall_torque_min_nm: stall * s_min,
        output_stroke_nominal_m: x_out_nom,
        output_stroke_m: x_out,
        max_nut_speed_m_per_s: v_nut,
        max_flow_m3_per_s: q_max,
        max_output_speed_m_per_s: v_out,
        no_load_speed_rad_per_s: no_load,
        temperature_c: fl.temperature_c,
        kinematic_viscosity_mm2_per_s: fl.kinematic_viscosity_mm2_per_s,
        viscosity_pa_s: fl.viscosity_pa_s,
        density_kg_per_m3: fl.density_kg_per_m3,
        bulk_modulus_pa: fl.bulk_modulus_pa,
        internal_leakage_m3_per_pa_s: leak_i,
        external_leakage_m3_per_pa_s: leak_e,
        channel_resistance_pa_s_per_m3: r_c,
        channel_quadratic_pa_s2_per_m6: k_c,
        bypass_resistance_pa_s_per_m3: r_by,
        bypass_quadratic_pa_s2_per_m6: k_by,
        channel_drop_laminar_pa: hp_c * q_max,
        bypass_drop_laminar_pa: hp_by * q_max,
        channel_drop_pa: channels::pressure_drop(r_c, k_c, q_max),
        bypass_drop_pa: channels::pressure_drop(r_by, k_by, q_max),
        input_chambers_volume_m3: v_ip,
        output_chambers_volume_m3: v_op,
        channel_volume_m3: v_channel,
        side_volume_m3: side_volume,
        damped_side_volume_m3: damped_side_volume,
        thermal_volume_change_m3: dv,
        accumulator_area_m2: a_ac,
        accumulator_spring_n_per_m: k_ac,
        accumulator_stroke_m: x_a,
        accumulator_compression_m: comp,
        accumulator_pressure_pa: p_a,
        accumulator_pressure_min_pa: p_a_min,
        accumulator_pressure_max_pa: p_a_max,
        accumulator_compression_at_temperature_m: comp_t,
        accumulator_pressure_at_temperature_pa: p_a_t,
        peak_static_pressure_pa: dp + p_a_max,
        lever_stress_pa: lever_stress,
        lever_stress_beam_pa: structure::lever_stress_beam(
            f_out,
            lever,
            mm(d.lever_breadth_mm),
            mm(d.lever_height_mm),
        ),
        hoop_stress_pa: hoop,
        ballscrew_static_margin: structure::margin(lim.ballscrew_static_load_n, f_b), // eq. 4-1
        bearing_load_n: bearing,
        bearing_margin: structure::margin(lim.bearing_static_load_n, bearing), // eq. 4-7
        holding_nut_force_n: holding_nut,
        inertia_gear_train_kg_m2: j_g,
        inertia_ballscrew_kg_m2: j_b,
        inertia_input_pistons_kg_m2: j_ip,
        inertia_output_piston_kg_m2: j_op,
        inertia_transmission_kg_m2: j_t,
        inertia_load_reflected_kg_m2: j_load / (n_nom * n_nom),
        time_constant_s: tau,
        bandwidth_hz: inertia::bandwidth(tau), // eq. 2-11
        nut_mass_kg: m_nut,
        input_pistons_mass_kg: m_ip,
        output_piston_mass_kg: m_op,
        compliance_volume_m3: dv_comp,
        compliance_rad: compliance,
        hinge_moment_slope_nm_per_rad: slope,
        load_inertia_kg_m2: j_load,
        required_torque_nm: t_req,
        holding_current_a: characterisation::holding_current(
            t_req,
            n_nom,
            m.torque_constant_nm_per_a,
        ), // eq. 6-7
        required_motor_speed_rad_per_s: w_req,
        required_ballscrew_speed_rad_per_s: w_req / gear_ratio,
        length_m: env.length,
        width_m: env.width,
        height_m: env.height,
        volume_m3: volume,
        mass_kg: mass,
        motor_peak_power_w: envelope::peak_power(t_stall, w_no_load),
        peak_power_w: p_peak,
        power_density_w_per_m3: p_peak / volume,
        violations: Vec::new(),
    };
    s.violations = check(spec, &s);
    s
}

/// Every limit of `[limits]` and every geometric condition.
fn check(spec: &Spec, s: &Sizing) -> Vec<Violation> {
    let d = &spec.design;
    let lim = &spec.limits;
    let mut c = feasibility::Checker::default();
    // Geometry.
    c.max("shaft_mm", d.shaft_mm, d.output_piston_mm * (1.0 - 1e-9));
    c.min(
        "sin_theta_min",
        s.sin_theta_extension.min(s.sin_theta_retraction),
        f64::MIN_POSITIVE,
    );
    c.min("lever_mm", d.lever_mm, lim.min_lever_mm);
    c.min(
        "accumulator_pressure_min_pa",
        s.accumulator_pressure_min_pa,
        0.0,
    );
    // Ballscrew and bearing.
    c.max(
        "ballscrew_force_n",
        s.ballscrew_force_n,
        lim.ballscrew_static_load_n,
    );
    c.max(
        "holding_nut_force_n",
        s.holding_nut_force_n,
        lim.ballscrew_dynamic_load_n,
    );
    c.max(
        "bearing_load_n",
        s.bearing_load_n,
        lim.bearing_static_load_n,
    );
    c.max(
        "required_ballscrew_speed_rpm",
        crate::units::to_rpm(s.required_ballscrew_speed_rad_per_s),
        lim.ballscrew_speed_limit_rpm,
    );
    c.max(
        "required_motor_speed_rpm",
        crate::units::to_rpm(s.required_motor_speed_rad_per_s),
        crate::units::to_rpm(s.motor_speed_limit_rad_per_s),
    );
    // Pressure and stresses.
    c.max(
        "peak_static_pressure_pa",
        s.peak_static_pressure_pa,
        mpa(lim.seal_pressure_mpa),
    );
    c.max(
        "hoop_stress_pa",
        s.hoop_stress_pa,
        mpa(lim.casing_strength_mpa),
    );
    c.max(
        "lever_stress_pa",
        s.lever_stress_pa,
        mpa(lim.lever_strength_mpa),
    );
    c.max(
        "gear_bending_stress_pa",
        s.gear_bending_stress_pa,
        mpa(lim.gear_strength_mpa),
    );
    // Gears.
    c.min(
        "contact_ratio_motor",
        s.contact_ratio_motor,
        lim.min_contact_ratio,
    );
    c.min(
        "contact_ratio_ballscrew",
        s.contact_ratio_ballscrew,
        lim.min_contact_ratio,
    );
    // Torque.
    c.min(
        "stall_torque_min_nm",
        s.stall_torque_min_nm,
        s.required_torque_nm,
    );
    // The fluid at the operating temperature: liquid (above its pour point), within D341's
    // basic form, within the rated range the accumulator is sized for, accumulator not empty.
    if let Some(t) = s.temperature_c {
        let f = &spec.fluid;
        c.min("temperature_minus_pour_point_c", t - f.pour_point_c, 0.0);
        c.min(
            "kinematic_viscosity_mm2_per_s",
            s.kinematic_viscosity_mm2_per_s,
            crate::fluid::walther::MIN_VISCOSITY_MM2_PER_S,
        );
        c.min("temperature_c", t, lim.temperature_min_c);
        c.max("temperature_c", t, lim.temperature_max_c);
        c.min(
            "accumulator_compression_at_temperature_m",
            s.accumulator_compression_at_temperature_m,
            mm(d.accumulator_precompression_mm),
        );
    }
    c.violations
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod temperature_tests;

//! The actuator's geometry and hardware: transmission, pistons, lever, channels, accumulator,
//! structure, friction and leakage. Config section `[design]`, user units in every key.

crate::param_struct! {
    /// One MEHA design, in user units (the unit is in each key). Defaults are the thesis
    /// prototype (chapter 4); values the thesis never gives are documented in docs/MODEL.md.
    Design, section = "design" {
        /// Ballscrew lead per revolution (mm/rev, default 1.0; KSS SG0601, sec. 4.3).
        lead_mm: 1.0, (ge 0.05, 50.0, real);
        /// Gear-train ratio N_b/N_e (–, default 2.0; Table 4-3). The ballscrew gear has
        /// `gear_ratio × motor_gear_teeth` teeth (kept continuous for sweeps).
        gear_ratio: 2.0, (ge 0.05, 20.0, real);
        /// Teeth on the motor-shaft gear N_e (–, default 12; sec. 4.4).
        motor_gear_teeth: 12.0, (ge 6.0, 200.0, int);
        /// Teeth on each idler gear N_i (–, default 19; sec. 4.4).
        idler_gear_teeth: 19.0, (ge 6.0, 200.0, int);
        /// Number of idler gears between motor and ballscrew gears (–, default 2; Table 5-8
        /// only sums with two).
        idler_count: 2.0, (ge 0.0, 6.0, int);
        /// Gear module m (mm, default 0.5; sec. 4.4).
        gear_module_mm: 0.5, (ge 0.05, 5.0, real);
        /// Gear face width w (mm, default 3.0; reproduces eq. 4-5's 70.6 MPa, never printed).
        gear_face_width_mm: 3.0, (ge 0.1, 50.0, real);
        /// Diameter of one input piston (mm, default 6.0; sec. 4.6).
        input_piston_mm: 6.0, (ge 0.5, 50.0, real);
        /// Input pistons on each side of the ballscrew nut (–, default 2; sec. 4.6).
        input_pistons_per_side: 2.0, (ge 1.0, 8.0, int);
        /// Output piston diameter d_p (mm, default 6.0; Table 4-5).
        output_piston_mm: 6.0, (ge 0.5, 100.0, real);
        /// Output piston-rod (shaft) diameter d_shaft (mm, default 3.0; Table 4-5).
        shaft_mm: 3.0, (ge 0.0, 100.0, real);
        /// Lever-arm length l_l (mm, default 23.33; Table 4-5).
        lever_mm: 23.33, (ge 1.0, 500.0, real);
        /// Output-piston length x_o from lever pivot line at zero deflection (mm, default 89;
        /// never printed: 89 mm reproduces the 103.9 of sec. 4.6 with eq. 3-3).
        neutral_length_mm: 89.0, (ge 1.0, 2000.0, real);
        /// Designed input stroke beyond the nominal one of eq. 3-13 (mm, default 1.94:
        /// the prototype's 5 mm over its nominal 3.06 mm, sec. 4.3).
        input_stroke_margin_mm: 1.94, (ge 0.0, 100.0, real);
        /// Designed output stroke beyond the nominal `l_l tan δ_max` (mm, default 0.01: the
        /// prototype's 8.5 mm over 8.49 mm, sec. 4.9).
        output_stroke_margin_mm: 0.01, (ge 0.0, 100.0, real);
        /// Connecting-channel length l_c, input to output pistons (mm, default 47; eq. 4-14).
        channel_length_mm: 47.0, (ge 1.0, 2000.0, real);
        /// Connecting-channel diameter d_c (mm, default 2; sec. 4.8).
        channel_mm: 2.0, (ge 0.1, 50.0, real);
        /// Bypass-channel length l_by (mm, default 147; sec. 4.8).
        bypass_length_mm: 147.0, (ge 1.0, 5000.0, real);
        /// Bypass-channel diameter d_by (mm, default 2; Table 4-6).
        bypass_mm: 2.0, (ge 0.1, 50.0, real);
        /// Minor-loss coefficient ζ of the connecting channels at the CFD point, Δp = ζ ρ v²/2
        /// on top of the straight channel's laminar drop (–, default 119.6: 88.3 kPa at
        /// 3.79e-6 m³/s, Table 5-6's finest mesh 76×98×74). How it extrapolates to other
        /// flows is `channel_loss_model`.
        channel_loss_coefficient: 119.6, (ge 0.0, 1e5, real);
        /// Minor-loss coefficient ζ of the bypass path at the CFD point (–, default 575.3:
        /// 403.7 kPa at 3.79e-6 m³/s, Table 5-7's finest mesh 56×78×54; its chosen 36×58×34
        /// mesh gives 400.6 kPa, ζ = 570.3).
        bypass_loss_coefficient: 575.3, (ge 0.0, 1e5, real);
        /// How the CFD minor losses follow the flow (default "laminar"): "laminar" = Hooper's
        /// 2-K form K = K₁/Re + K_∞ of equivalent standard elbows matched at the CFD point
        /// (linear in Q at the channels' Re ≈ 75, quadratic only as Re grows; docs/MODEL.md);
        /// "quadratic" = ζ ρ v²/2 at every flow (the model before issue 15).
        channel_loss_model: 1.0, (ge 0.0, 1.0, choice ["quadratic", "laminar"]);
        /// Accumulator piston diameter (mm, default 5; sec. 4.9).
        accumulator_piston_mm: 5.0, (ge 0.5, 100.0, real);
        /// Accumulator spring stiffness k_ac (N/mm, default 0.49; eq. 4-19).
        accumulator_spring_n_per_mm: 0.49, (ge 1e-3, 1e4, real);
        /// Accumulator spring pre-compression x_a0 (mm, default 18; eq. 4-19).
        accumulator_precompression_mm: 18.0, (ge 0.0, 1000.0, real);
        /// Accumulator stroke safety factor s_a (–, default 3; eq. 4-18).
        accumulator_safety_factor: 3.0, (ge 1.0, 100.0, real);
        /// Lever-arm cross-section breadth b_l (mm, default 18; eq. 5-3).
        lever_breadth_mm: 18.0, (ge 0.5, 500.0, real);
        /// Lever-arm cross-section height h_l (mm, default 17.5; eq. 5-3).
        lever_height_mm: 17.5, (ge 0.5, 500.0, real);
        /// Effective casing wall thickness around the bores t_p (mm, default 1; eq. 4-22).
        casing_wall_mm: 1.0, (ge 0.05, 100.0, real);
        /// Ballscrew shaft diameter (mm, default 6; SG0601).
        ballscrew_shaft_mm: 6.0, (ge 0.5, 100.0, real);
        /// Ballscrew shaft length (mm, default 47.7: gives Table 5-8's 4.76e-8 kg·m² in steel).
        ballscrew_shaft_length_mm: 47.7, (ge 1.0, 2000.0, real);
        /// Ballscrew nut mass m_nut (g, default 28; Table 5-8).
        nut_mass_g: 28.0, (ge 0.01, 10000.0, real);
        /// Density of the steel of gears, shaft, pistons and lever (kg/m³, default 7800, PH17-4).
        steel_density_kg_per_m3: 7800.0, (ge 100.0, 25000.0, real);
        /// Density of the casings (kg/m³, default 7800: stainless steel PH17-4, sec. 6.3).
        casing_density_kg_per_m3: 7800.0, (ge 100.0, 25000.0, real);
        /// Friction model (default "seals"): "seals" = per-seal o-ring friction growing with
        /// seal perimeter and pressure (Parker O-Ring Handbook's F = f_c L_p + f_h A_p form)
        /// plus a drivetrain drag torque, identified from sec. 6.2's test sequence
        /// (docs/MODEL.md); "fixed" = the measured forces `input_*_friction_n` /
        /// `output_*_friction_n` for every design (the model before issue 15).
        friction_model: 1.0, (ge 0.0, 1.0, choice ["fixed", "seals"]);
        /// Seal breakout friction per mm of seal circumference at zero pressure, the f_c of
        /// F = f_c π d (N/mm, default 0.1079: identified from eqs. 6-5/6-3, the output assembly
        /// at the accumulator pressure, docs/MODEL.md).
        seal_static_friction_n_per_mm: 0.1079, (ge 0.0, 1e3, real);
        /// Seal running friction per mm of circumference at zero pressure (N/mm, default
        /// 0.07192: identified from eqs. 6-6/6-4).
        seal_kinetic_friction_n_per_mm: 0.07192, (ge 0.0, 1e3, real);
        /// Pressure friction per mm of seal circumference per MPa across the seal, F_h = f_p p π d
        /// (N/(mm·MPa), default 0.05: μ b with μ ≈ 0.1 and a contact band b ≈ 0.5 mm; the
        /// thesis's tests, all at ≤ 0.6 MPa, cannot resolve it, docs/MODEL.md).
        seal_pressure_friction_n_per_mm_mpa: 0.05, (ge 0.0, 1e3, real);
        /// Drivetrain drag at the ballscrew shaft, breakout (gear meshes, ballscrew, bearings,
        /// piston misalignment) (mN·m, default 21.31: Table 6-3's 142 N at the nut less the four
        /// input seals).
        drivetrain_static_torque_mnm: 21.31, (ge 0.0, 1e5, real);
        /// Drivetrain drag at the ballscrew shaft, running (mN·m, default 17.92: Table 6-3's
        /// 118 N less the input seals).
        drivetrain_kinetic_torque_mnm: 17.92, (ge 0.0, 1e5, real);
        /// Static friction of the input pistons referred to the nut F_s (N, default 142; Table
        /// 6-3). Used by `friction_model = "fixed"`.
        input_static_friction_n: 142.0, (ge 0.0, 1e5, real);
        /// Kinetic friction of the input pistons referred to the nut F_c (N, default 118; Table 6-3).
        input_kinetic_friction_n: 118.0, (ge 0.0, 1e5, real);
        /// Static friction at the output piston itself (N, default 6.0 = eq. 6-5's 16 N at the
        /// nut × A/(2A_ip)).
        output_static_friction_n: 6.0, (ge 0.0, 1e5, real);
        /// Kinetic friction at the output piston itself (N, default 4.5 = eq. 6-6's 12 N at the
        /// nut × A/(2A_ip)).
        output_kinetic_friction_n: 4.5, (ge 0.0, 1e5, real);
        /// Stribeck velocity v_s of eq. 3-51 (m/s, default 1e-4: the 10000 of eq. 3-51).
        stribeck_velocity_m_per_s: 1e-4, (ge 1e-7, 10.0, real);
        /// Internal leakage coefficient across the output piston C_lossi (m³/(Pa·s), default
        /// 1.98e-19; Table 6-6).
        internal_leakage_m3_per_pa_s: 1.98e-19, (ge 0.0, 1e-9, real);
        /// External leakage coefficient across each check valve C_losse (m³/(Pa·s), default
        /// 2e-20; never given, a tenth of the internal one).
        external_leakage_m3_per_pa_s: 2e-20, (ge 0.0, 1e-9, real);
    }
}

/// `[design] friction_model`: how friction follows the design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionModel {
    /// The measured forces of Table 6-3 and eqs. 6-5/6-6 for every design (value 0).
    Fixed,
    /// Per-seal o-ring friction (circumference, pressure) plus drivetrain drag (value 1).
    Seals,
}

/// `[design] channel_loss_model`: how the CFD minor losses follow the flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelLossModel {
    /// ζ ρ v²/2 at every flow (value 0).
    Quadratic,
    /// Hooper's 2-K K = K₁/Re + K_∞, matched at the CFD point (value 1).
    Laminar,
}

impl Design {
    /// The friction model of `friction_model` (an invalid value, rejected by `validate`,
    /// reads as the default).
    pub fn friction(&self) -> FrictionModel {
        if self.friction_model == 0.0 {
            FrictionModel::Fixed
        } else {
            FrictionModel::Seals
        }
    }

    /// The channel-loss model of `channel_loss_model`.
    pub fn channel_losses(&self) -> ChannelLossModel {
        if self.channel_loss_model == 0.0 {
            ChannelLossModel::Quadratic
        } else {
            ChannelLossModel::Laminar
        }
    }
}

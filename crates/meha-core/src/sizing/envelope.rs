//! Envelope volume, mass, peak power and power density (sec. 2.1, Table 6-8).
//!
//! The thesis gives one envelope, 64 × 40.5 × 56 mm and 350 g for the prototype, and no rule
//! for other designs. This is a parametric box model: each dimension is a fixed part
//! (bearings, covers, seal lands, fasteners — calibrated on the prototype) plus the parts that
//! grow with the design's strokes and diameters. Every term is non-decreasing in every stroke
//! and diameter, so a bigger design never gets a smaller envelope. Assumptions: docs/MODEL.md.

use std::f64::consts::PI;

/// Fixed axial length of the input assembly besides the two nut strokes (nut, seal lands,
/// bearings, gear housing) (m). Calibrated: 54.0 mm + 2 × 5 mm = 64 mm.
pub const INPUT_FIXED_LENGTH: f64 = 54.0e-3;
/// Fixed axial length of the output assembly besides its two strokes (piston head, covers) (m).
pub const OUTPUT_FIXED_LENGTH: f64 = 26.0e-3;
/// Solid (fully compressed) accumulator spring and end walls (m).
pub const ACCUMULATOR_FIXED_LENGTH: f64 = 12.0e-3;
/// Fixed width besides the widest of motor / ballscrew gear / input-piston row and the
/// accumulator bore (m). Calibrated: 22 + 7 + 11.5 = 40.5 mm.
pub const WIDTH_FIXED: f64 = 11.5e-3;
/// Fixed height besides the output bore and the lever (m). Calibrated: 8 + 23.33 + 24.67 = 56 mm.
pub const HEIGHT_FIXED: f64 = 24.67e-3;

/// Extra length of each input piston beyond its stroke (seal land, nut seat) (m). Calibrated
/// so four 6 mm pistons over a 5 mm stroke weigh Table 5-8's 12.7 g.
pub const INPUT_PISTON_LAND: f64 = 9.40e-3;
/// Output-piston head length (m).
pub const OUTPUT_PISTON_HEAD: f64 = 6.0e-3;
/// Rod length on each side of the output piston beyond the stroke (m). Calibrated so the
/// 6/3 mm piston over an 8.5 mm stroke weighs Table 5-8's 5.28 g.
pub const OUTPUT_ROD_EXTRA: f64 = 27.39e-3;
/// Solid fraction of the lever-arm bar b × h × l (pocketed lever) (–).
pub const LEVER_SOLID_FRACTION: f64 = 0.3;
/// Solid fraction of the envelope taken by the casings (–): Table 4-7's chosen casings
/// (steel input and centre casing, aluminium covers, PEEK accumulator) ≈ 97 g in 145 cm³.
pub const CASING_SOLID_FRACTION: f64 = 0.0857;
/// Bearings, seals, fasteners, spring, bypass valve and wiring (kg), calibrated so the
/// prototype totals 350 g (Table 6-8).
pub const MISC_MASS: f64 = 0.1255;

/// Box dimensions of one MEHA (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Along the ballscrew and output-piston axes (m).
    pub length: f64,
    /// Across the motor, gear train and accumulator (m).
    pub width: f64,
    /// Output bore plus lever (m).
    pub height: f64,
}

impl Envelope {
    /// Volume (m³).
    pub fn volume(&self) -> f64 {
        self.length * self.width * self.height
    }
}

/// Inputs of the envelope model, SI.
#[derive(Debug, Clone, Copy)]
pub struct EnvelopeInputs {
    /// Designed input stroke each way (m).
    pub input_stroke: f64,
    /// Designed output stroke each way (m).
    pub output_stroke: f64,
    /// Accumulator stroke + pre-compression (m).
    pub accumulator_travel: f64,
    /// Motor diameter (m).
    pub motor_diameter: f64,
    /// Ballscrew-gear tip diameter (m).
    pub ballscrew_gear_tip: f64,
    /// One input-piston diameter (m).
    pub input_piston: f64,
    /// Input pistons per side (–).
    pub input_pistons_per_side: f64,
    /// Output-piston diameter (m).
    pub output_piston: f64,
    /// Accumulator piston diameter (m).
    pub accumulator_piston: f64,
    /// Casing wall (m).
    pub wall: f64,
    /// Lever length (m).
    pub lever: f64,
}

/// The box model.
pub fn envelope(i: &EnvelopeInputs) -> Envelope {
    let t2 = 2.0 * i.wall;
    let input_len = INPUT_FIXED_LENGTH + 2.0 * i.input_stroke;
    let output_len = OUTPUT_FIXED_LENGTH + 2.0 * i.output_stroke;
    let acc_len = ACCUMULATOR_FIXED_LENGTH + i.accumulator_travel;
    let row = i.input_pistons_per_side * (i.input_piston + t2);
    let core = i.motor_diameter.max(i.ballscrew_gear_tip + t2).max(row);
    Envelope {
        length: input_len.max(output_len).max(acc_len),
        width: core + (i.accumulator_piston + t2) + WIDTH_FIXED,
        height: (i.output_piston + t2) + i.lever + HEIGHT_FIXED,
    }
}

/// Mass of a steel cylinder (kg).
#[inline]
pub fn rod_mass(density: f64, diameter: f64, length: f64) -> f64 {
    density * PI / 4.0 * diameter * diameter * length
}

/// Peak power of a linear torque–speed line P = T_stall ω_no-load / 4 (W), sec. 2.1.
#[inline]
pub fn peak_power(stall_torque: f64, no_load_speed: f64) -> f64 {
    stall_torque * no_load_speed / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn table_6_8_power_density_and_ema_benchmark() {
        // Table 6-8 computes the MEHA's 41.8 W from the *measured* 461 °/s and 20.8 Nm
        // (active-active); over 2 × 1.45e-4 m³ that is 143,987 W/m³ (4 digits → 0.2 %).
        let p = peak_power(20.8, 461f64.to_radians());
        assert_relative_eq!(p, 41.8, max_relative = 2e-3);
        assert_relative_eq!(p / (2.0 * 1.45e-4), 143_987.0, max_relative = 2e-3);
        assert_relative_eq!(64e-3 * 40.5e-3 * 56e-3, 1.45e-4, max_relative = 2e-3);
        // EMA benchmark (Tables 2-2, 4-1): 25 Nm × 160 °/s / 4 = 17.5 W; 17.5 W / 7.81e-4 m³.
        let ema = peak_power(25.0, 160f64.to_radians());
        assert_relative_eq!(ema, 17.5, max_relative = 3e-3);
        assert_relative_eq!(17.5 / 7.81e-4, 22_409.0, max_relative = 2e-3);
        // Table 4-1: the motor's 21.9 W = 0.094 Nm × 8890 rpm / 4.
        assert_relative_eq!(
            peak_power(0.094, crate::units::rpm(8890.0)),
            21.9,
            max_relative = 2e-3
        );
    }
}

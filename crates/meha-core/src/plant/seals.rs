//! Friction that scales with the design (issue 15): o-ring seal friction per seal, growing
//! with its circumference and with the pressure it holds, plus a drivetrain drag torque.
//!
//! Per seal of diameter d holding pressure p (Parker O-Ring Handbook, ORD 5700, sec. 5.11
//! "Friction": F = F_C + F_H with F_C = f_c L_p, the compression friction per length of
//! rubbing surface L_p = π d, and F_H = f_h A_p, the pressure friction on the seal's projected
//! area): F = π d (f_c + f_p |p|), where f_p |p| is f_h A_p per unit circumference, linear in
//! the pressure (the contact stress of an elastomer seal rises by the fluid pressure over its
//! contact band; the same linear form as Simscape's cylinder friction F_C = F_pr + f (p_A +
//! p_B)). Breakout and running friction have their own f_c; f_p is common to both.
//!
//! Seals of one MEHA (sec. 4.6, eq. 3-33: a double-rod output piston):
//! * the input pistons, `2 × input_pistons_per_side` seals of `input_piston_mm`, each holding
//!   the pressure of its own input chamber (node ± channel drop);
//! * the output piston seal of `output_piston_mm`, holding |P_A − P_B|;
//! * two rod seals of `shaft_mm`, holding P_A and P_B.
//!
//! Plus the drivetrain (gear meshes, ballscrew, bearings, piston misalignment): a drag torque
//! at the ballscrew shaft, referred to the motor through the gear ratio. Pressures are the
//! plant's, over ambient (the spring side of the accumulator is vented, eq. 3-36).
//!
//! Coefficients: identified from sec. 6.2's test sequence
//! (`sizing::characterisation::identify_seal_friction`, docs/MODEL.md).
//! `friction_model = "fixed"` gives the measured forces of Table 6-3 / eqs. 6-5, 6-6 to every
//! design instead (no pressure term), bitwise the friction of the model before issue 15.
#![allow(clippy::inline_always)] // the lane kernels get AVX only where they are inlined

use super::friction::Stribeck;
use crate::lanes::Real;
use crate::params::{Design, FrictionModel};
use crate::units::mm;
use std::f64::consts::PI;

/// Friction of one degree of freedom whose magnitude depends on the pressures its seals hold:
/// breakout/running at zero pressure plus `per_pa_sides` × (|p₁| + |p₂|) + `per_pa_across` ×
/// |p₁ − p₂| (N or Nm). `R` is `f64`, or lanes of several designs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SealFriction<R = f64> {
    /// Zero-pressure breakout (`fs`) and running (`fc`) friction and 1/v_s of the DOF.
    pub base: Stribeck<R>,
    /// Friction per Pa of the pressures held against ambient (N/Pa or Nm/Pa).
    pub per_pa_sides: R,
    /// Friction per Pa of the pressure difference across a piston (N/Pa).
    pub per_pa_across: R,
}

impl<R: Real> SealFriction<R> {
    /// The Stribeck curve at sum of side pressures `sides` = |p₁| + |p₂| and difference
    /// `across` = |p₁ − p₂| (Pa). With both slopes zero it is `base` bitwise. Each term is
    /// added by a fused multiply–add, the sides' last (issue 16, round eleven: two on the
    /// step's chain from the pressures instead of a multiply and two adds), so that with
    /// `across` = 0 it is bitwise `plant::step`'s motor friction, which leaves the zero term
    /// out.
    #[inline(always)]
    pub fn at(&self, sides: R, across: R) -> Stribeck<R> {
        Stribeck {
            fs: self
                .per_pa_sides
                .mul_add(sides, self.per_pa_across.mul_add(across, self.base.fs)),
            fc: self
                .per_pa_sides
                .mul_add(sides, self.per_pa_across.mul_add(across, self.base.fc)),
            inv_vs: self.base.inv_vs,
        }
    }
}

impl<L: Real> SealFriction<L> {
    /// The friction laws of `K::N` designs as lanes of kind `k`.
    pub fn lanes<K: crate::lanes::Pack<L = L>>(k: K, f: &[&SealFriction]) -> Self {
        Self {
            base: Stribeck {
                fs: k.gather(f, |f| f.base.fs),
                fc: k.gather(f, |f| f.base.fc),
                inv_vs: k.gather(f, |f| f.base.inv_vs),
            },
            per_pa_sides: k.gather(f, |f| f.per_pa_sides),
            per_pa_across: k.gather(f, |f| f.per_pa_across),
        }
    }
}

/// Friction of one seal of diameter `diameter` (m) with friction per unit circumference
/// `per_m` (N/m) at zero pressure and `per_m_pa` (N/(m·Pa)) per pascal held, at pressure
/// `pressure` (Pa): π d (f_c + f_p |p|) (N).
#[inline]
pub fn seal_force(per_m: f64, per_m_pa: f64, diameter: f64, pressure: f64) -> f64 {
    PI * diameter * (per_m + per_m_pa * pressure.abs())
}

/// The seal coefficients of `d` in SI: (breakout f_c, running f_c) in N/m and f_p in N/(m·Pa).
pub fn coefficients(d: &Design) -> (f64, f64, f64) {
    // N/mm → N/m; N/(mm·MPa) → N/(m·Pa).
    (
        d.seal_static_friction_n_per_mm * 1e3,
        d.seal_kinetic_friction_n_per_mm * 1e3,
        d.seal_pressure_friction_n_per_mm_mpa * 1e-3,
    )
}

/// The motor DOF's friction (Nm at the motor): input-piston seals (each input chamber's
/// pressure) and drivetrain drag, or the fixed force at the nut. `screw` is the nut travel per
/// motor radian L/(2π Gr) (m/rad), `gear_ratio` N_b/N_e.
pub fn motor(d: &Design, screw: f64, gear_ratio: f64) -> SealFriction {
    let inv_vs = 1.0 / (d.stribeck_velocity_m_per_s * (1.0 / screw));
    match d.friction() {
        FrictionModel::Fixed => SealFriction {
            base: Stribeck {
                fs: d.input_static_friction_n * screw,
                fc: d.input_kinetic_friction_n * screw,
                inv_vs,
            },
            per_pa_sides: 0.0,
            per_pa_across: 0.0,
        },
        FrictionModel::Seals => {
            let (fs, fc, fp) = coefficients(d);
            let dip = mm(d.input_piston_mm);
            let n = 2.0 * d.input_pistons_per_side;
            // Drivetrain torque at the ballscrew shaft (mN·m) → Nm at the motor.
            let ts = d.drivetrain_static_torque_mnm * 1e-3 / gear_ratio;
            let tc = d.drivetrain_kinetic_torque_mnm * 1e-3 / gear_ratio;
            SealFriction {
                base: Stribeck {
                    fs: screw * n * seal_force(fs, 0.0, dip, 0.0) + ts,
                    fc: screw * n * seal_force(fc, 0.0, dip, 0.0) + tc,
                    inv_vs,
                },
                // Half the pistons on each side: Σ over seals of π d f_p |p| = per side count
                // × π d f_p × (|p_A,in| + |p_B,in|).
                per_pa_sides: screw * d.input_pistons_per_side * PI * dip * fp,
                per_pa_across: 0.0,
            }
        }
    }
}

/// One output piston's friction (N at the piston, before the moment arm): piston seal
/// (|P_A − P_B|) and two rod seals (P_A, P_B), or the fixed force.
pub fn output(d: &Design) -> SealFriction {
    let inv_vs = 1.0 / d.stribeck_velocity_m_per_s;
    match d.friction() {
        FrictionModel::Fixed => SealFriction {
            base: Stribeck {
                fs: d.output_static_friction_n,
                fc: d.output_kinetic_friction_n,
                inv_vs,
            },
            per_pa_sides: 0.0,
            per_pa_across: 0.0,
        },
        FrictionModel::Seals => {
            let (fs, fc, fp) = coefficients(d);
            let (dp, ds) = (mm(d.output_piston_mm), mm(d.shaft_mm));
            let perimeter = PI * (dp + 2.0 * ds);
            SealFriction {
                base: Stribeck {
                    fs: perimeter * fs,
                    fc: perimeter * fc,
                    inv_vs,
                },
                per_pa_sides: PI * ds * fp,
                per_pa_across: PI * dp * fp,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn seals() -> Design {
        Design::prototype()
    }

    #[test]
    fn seal_friction_grows_with_diameter_and_pressure() {
        // Parker's form: linear in the circumference and in |p| (a property: exact up to
        // rounding, 1e-12).
        let (fs, _, fp) = coefficients(&seals());
        let f = |d: f64, p: f64| seal_force(fs, fp, d, p);
        assert_relative_eq!(f(0.008, 0.0), f(0.004, 0.0) * 2.0, max_relative = 1e-12);
        assert!(f(0.006, 5e6) > f(0.006, 1e6) && f(0.006, 1e6) > f(0.006, 0.0));
        assert_relative_eq!(
            f(0.006, 4e6) - f(0.006, 2e6),
            f(0.006, 2e6) - f(0.006, 0.0),
            max_relative = 1e-12
        );
        // Suction holds the seal as hard as pressure does.
        assert_relative_eq!(f(0.006, -1e5), f(0.006, 1e5));

        // Through the plant's laws: a larger input piston, more pistons, a larger output
        // piston or shaft all raise the friction at zero and at working pressure.
        let screw = 1e-3 / (2.0 * PI) / 2.0;
        let base = motor(&seals(), screw, 2.0);
        for (key, v) in [("input_piston_mm", 8.0), ("input_pistons_per_side", 3.0)] {
            let mut d = seals();
            assert!(d.set(key, v));
            let m = motor(&d, screw, 2.0);
            assert!(
                m.base.fs > base.base.fs && m.per_pa_sides > base.per_pa_sides,
                "{key}"
            );
        }
        let out = output(&seals());
        for (key, v) in [("output_piston_mm", 8.0), ("shaft_mm", 4.0)] {
            let mut d = seals();
            assert!(d.set(key, v));
            let o = output(&d);
            assert!(o.at(2e6, 1e6).fs > out.at(2e6, 1e6).fs, "{key}");
        }
        assert!(out.at(1.6e7, 8e6).fs > out.at(1.2e6, 0.0).fs);
    }

    #[test]
    fn prototype_reproduces_table_6_3_without_pressure() {
        // Table 6-3 (input assembly, no fluid pressure): 142 / 118 N at the nut. Calibrated
        // (the drivetrain torque is its residue after the four input seals): asserted at the
        // 4-digit rounding of the defaults, 5e-4.
        let d = seals();
        let screw = 1e-3 / (2.0 * PI) / 2.0;
        let m = motor(&d, screw, 2.0).at(0.0, 0.0);
        assert_relative_eq!(m.fs / screw, 142.0, max_relative = 5e-4);
        assert_relative_eq!(m.fc / screw, 118.0, max_relative = 5e-4);
        // The four input seals alone are 8.1 N of the 142 N (Table 6-3's "predicted" 14 N is
        // four times Table 6-1's 3.5 N): the drivetrain carries the rest.
        let seal = 4.0 * seal_force(coefficients(&d).0, 0.0, 6e-3, 0.0);
        assert!(seal > 7.0 && seal < 9.0, "{seal}");
    }

    #[test]
    fn fixed_model_is_the_measured_force_at_any_pressure() {
        let mut d = seals();
        d.friction_model = 0.0;
        let screw = 7.96e-5;
        let m = motor(&d, screw, 2.0);
        // Bitwise: the fixed model adds exactly zero for any pressure.
        assert_eq!(m.at(2e7, 0.0).fs.to_bits(), (142.0 * screw).to_bits());
        assert_eq!(output(&d).at(2e7, 1e7).fc.to_bits(), 4.5_f64.to_bits());
    }
}

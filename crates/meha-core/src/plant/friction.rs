//! Stribeck friction (eq. 3-51, with the negative exponent of SEED-NOTES) and a Karnopp
//! stick–slip update for one degree of freedom at fixed step.
//!
//! Why Karnopp: the set-valued Coulomb force at v = 0 cannot be integrated with a smooth
//! approximation (tanh(v/ε)) without either a tiny step (stiffness F_s/ε) or a creeping
//! "stuck" state. Karnopp's formulation makes *stuck* an explicit state: a stuck body stays
//! at rest while the net driving force is within ±F_s (the friction force then equals minus
//! the driving force exactly), and breaks away when it exceeds F_s. A moving body whose
//! velocity would change sign within a step is stopped at zero instead (friction cannot
//! reverse motion), so the update never chatters, whatever the step.

/// Static/kinetic friction of one sliding contact, in the units of its degree of freedom
/// (force or torque), and the inverse Stribeck velocity in that DOF's velocity units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stribeck {
    /// Static (breakaway) friction F_s (N or Nm).
    pub fs: f64,
    /// Kinetic friction F_c (N or Nm).
    pub fc: f64,
    /// 1 / v_s (s/m or s/rad).
    pub inv_vs: f64,
}

impl Stribeck {
    /// Friction magnitude at speed `v` (eq. 3-51): F_c + (F_s − F_c) exp(−|v|/v_s).
    #[inline]
    pub fn magnitude(&self, v: f64) -> f64 {
        let r = v.abs() * self.inv_vs;
        // exp(−40) < 5e-18: skip the transcendental outside the Stribeck band.
        if r > 40.0 {
            self.fc
        } else {
            self.fc + (self.fs - self.fc) * (-r).exp()
        }
    }

    /// Scale to another DOF: forces × `force`, velocities × `velocity`
    /// (e.g. nut → motor: force × lead/(2π Gr), velocity likewise).
    #[must_use]
    pub fn scaled(&self, force: f64, velocity: f64) -> Self {
        Self {
            fs: self.fs * force,
            fc: self.fc * force,
            inv_vs: self.inv_vs / velocity,
        }
    }
}

/// One Karnopp step: velocity `v` (with `stuck` flag), net driving force `drive` (all forces
/// but this friction), `dt_m` = step / inertia (s/kg or s/(kg·m²)). Returns (new velocity, new stuck flag, the
/// friction force actually applied over the step, used for the energy budget).
#[inline]
pub fn karnopp(f: &Stribeck, v: f64, stuck: bool, drive: f64, dt_m: f64) -> (f64, bool, f64) {
    if stuck {
        if drive.abs() <= f.fs {
            return (0.0, true, -drive);
        }
        // Breakaway: friction at v = 0 is F_s (eq. 3-51 at v = 0).
        let fr = -f.fs.copysign(drive);
        return (dt_m * (drive + fr), false, fr);
    }
    let fr = -f.magnitude(v).copysign(v);
    let v1 = v + dt_m * (drive + fr);
    if v1 * v <= 0.0 {
        // Would reverse within the step: stop at rest; the applied friction is what stops it.
        (0.0, true, -v / dt_m - drive)
    } else {
        (v1, false, fr)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const F: Stribeck = Stribeck {
        fs: 142.0,
        fc: 118.0,
        inv_vs: 1e4,
    };

    #[test]
    fn stribeck_curve_has_the_negative_exponent() {
        assert_relative_eq!(F.magnitude(0.0), 142.0);
        assert_relative_eq!(F.magnitude(1e-4), 118.0 + 24.0 / std::f64::consts::E);
        assert_relative_eq!(F.magnitude(-1.0), 118.0);
    }

    #[test]
    fn stuck_below_breakaway_slips_above() {
        assert_eq!(karnopp(&F, 0.0, true, 141.0, 1e-3), (0.0, true, -141.0));
        let (v, stuck, fr) = karnopp(&F, 0.0, true, 150.0, 1e-3);
        assert!(!stuck && v > 0.0);
        assert_relative_eq!(fr, -142.0);
    }

    #[test]
    fn decelerating_body_stops_instead_of_chattering() {
        // Kinetic friction decelerates v = 0.05 m/s at 118 m/s² (m = 1): stops within 1 step
        // of 1e-3 s at the latest and stays stuck (no sign flips) for 100 more steps.
        let (mut v, mut stuck) = (0.05, false);
        let mut stopped_at = None;
        for k in 0..200 {
            let (v1, s1, _) = karnopp(&F, v, stuck, 0.0, 1e-3);
            assert!(v1 >= 0.0);
            v = v1;
            stuck = s1;
            if stuck && stopped_at.is_none() {
                stopped_at = Some(k);
            }
        }
        let k = stopped_at.unwrap();
        assert!((0.05_f64 / 118.0 / 1e-3 - f64::from(k)).abs() < 1.5, "{k}");
        assert!(stuck);
    }
}

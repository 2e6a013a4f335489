//! Redundancy modes as the plant sees them (sec. 3.12, 5.5).

use crate::lanes::Real;

/// What the second MEHA on the lever does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Partner {
    /// No second MEHA (`single`).
    None,
    /// An identical active MEHA with the same command: its state is bitwise equal to the
    /// first one's, so it is not integrated twice; its force doubles the first (eq. 3-58).
    Mirror,
    /// Bypass open (eqs. 3-59..3-61): only its output piston (mass, friction) and the bypass
    /// drop act on the lever; its input side and motor are decoupled.
    Damped,
}

impl Partner {
    /// The partner for a configured mode.
    pub fn of(mode: crate::params::Mode) -> Self {
        match mode {
            crate::params::Mode::Single => Partner::None,
            crate::params::Mode::ActiveActive => Partner::Mirror,
            crate::params::Mode::ActiveDamped => Partner::Damped,
        }
    }

    /// Active MEHAs driving the lever (–).
    #[inline]
    pub fn active(self) -> f64 {
        match self {
            Partner::Mirror => 2.0,
            Partner::None | Partner::Damped => 1.0,
        }
    }

    /// Output pistons on the lever (–).
    #[inline]
    pub fn pistons(self) -> f64 {
        match self {
            Partner::None => 1.0,
            Partner::Mirror | Partner::Damped => 2.0,
        }
    }
}

/// What the plant step needs of the partner, as numbers and a mask (lanes may mix modes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roles<R: Real = f64> {
    /// Active MEHAs driving the lever (–), [`Partner::active`].
    pub active: R,
    /// Output pistons on the lever (–), [`Partner::pistons`].
    pub pistons: R,
    /// The partner is damped (its bypass acts on the lever).
    pub damped: R::Mask,
}

impl Roles {
    /// The roles of `partner`.
    pub fn of(partner: Partner) -> Self {
        Self {
            active: partner.active(),
            pistons: partner.pistons(),
            damped: partner == Partner::Damped,
        }
    }
}

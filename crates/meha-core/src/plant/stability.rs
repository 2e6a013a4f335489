//! Largest stable step: the fastest eigenvalue of the plant linearised at neutral
//! ([`super::linear`]).

use super::linear::Linear;
use super::{Partner, Plant};

/// Magnitude of the fastest eigenvalue (1/s) of the closed loop linearised at neutral, rest,
/// without friction (a constant force in slip) and with the current quasi-static (the
/// electrical pole is integrated exactly and excluded); see [`Linear`].
pub fn fastest_eigenvalue(p: &Plant, partner: Partner) -> f64 {
    let mut fastest = 0.0_f64;
    Linear::new(p, partner).for_each_eigenvalue(|l| fastest = fastest.max(l.norm()));
    fastest
}

/// Largest stable step (s) of the semi-implicit Euler scheme: 2/|λ|max (explicit Euler on a
/// real mode and symplectic Euler on an oscillatory one are both stable below it).
pub fn step_limit(p: &Plant, partner: Partner) -> (f64, f64) {
    let l = fastest_eigenvalue(p, partner);
    (2.0 / l, l)
}

//! Largest stable step: the fastest eigenvalue of the plant linearised at neutral.

use super::{Partner, Plant};
use nalgebra::SMatrix;

/// Magnitude of the fastest eigenvalue (1/s) of the closed loop linearised at neutral, rest,
/// without friction (a constant force in slip) and with the current quasi-static (the
/// electrical pole is integrated exactly and excluded). States: θ, ω, P_A, P_B, δ, δ̇, ∫e_ω.
pub fn fastest_eigenvalue(p: &Plant, partner: Partner) -> f64 {
    matrix(p, partner)
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

/// The linearised closed-loop system matrix (see [`fastest_eigenvalue`]).
pub fn matrix(p: &Plant, partner: Partner) -> SMatrix<f64, 7, 7> {
    let c = &p.circuit;
    let e = &p.electrics;
    let g = &p.gains;
    let (r, kt, ke) = (e.resistance, e.torque_constant, e.back_emf);
    let (_, arm, _) = p.lever.eval(0.0);
    let n_act = partner.active();
    let j_l = p.load.inertia + partner.pistons() * p.load.piston_mass * arm * arm;
    let kq = c.bulk_modulus / c.side_volume;
    let s = p.screw;
    let mut m = SMatrix::<f64, 7, 7>::zeros();
    // θ̇ = ω
    m[(0, 1)] = 1.0;
    // J ω̇ = K_t (V − K_m ω)/R − s A_in (P_A − P_B) − channel damping, V = K_pω(−K_pθ θ − ω) + z
    let jm = p.inertia_motor;
    m[(1, 0)] = kt / r * (-g.kp_speed * g.kp_position) / jm;
    m[(1, 1)] = (kt / r * (-g.kp_speed - ke) - 2.0 * (s * c.area_input).powi(2) * c.channel_r) / jm;
    m[(1, 2)] = -s * c.area_input / jm;
    m[(1, 3)] = s * c.area_input / jm;
    m[(1, 6)] = kt / r / jm;
    // Pressures, eqs. 3-55, 3-56.
    let leak = c.internal_leakage + c.external_leakage;
    m[(2, 1)] = kq * c.area_input * s;
    m[(2, 2)] = -kq * leak;
    m[(2, 3)] = kq * c.internal_leakage;
    m[(2, 5)] = -kq * c.area_output * arm;
    m[(3, 1)] = -kq * c.area_input * s;
    m[(3, 2)] = kq * c.internal_leakage;
    m[(3, 3)] = -kq * leak;
    m[(3, 5)] = kq * c.area_output * arm;
    // Lever, eq. 3-58.
    m[(4, 5)] = 1.0;
    m[(5, 2)] = n_act * c.area_output * arm / j_l;
    m[(5, 3)] = -n_act * c.area_output * arm / j_l;
    m[(5, 4)] = -p.load.hinge_slope / j_l;
    if partner == Partner::Damped {
        m[(5, 5)] = -(c.area_output * arm).powi(2) * p.bypass_r / j_l;
    }
    // ż = K_iω (−K_pθ θ − ω)
    m[(6, 0)] = -g.ki_speed * g.kp_position;
    m[(6, 1)] = -g.ki_speed;
    m
}

/// Largest stable step (s) of the semi-implicit Euler scheme: 2/|λ|max (explicit Euler on a
/// real mode and symplectic Euler on an oscillatory one are both stable below it).
pub fn step_limit(p: &Plant, partner: Partner) -> (f64, f64) {
    let l = fastest_eigenvalue(p, partner);
    (2.0 / l, l)
}

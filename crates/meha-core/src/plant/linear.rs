//! The plant linearised at neutral: one model for the step limit ([`super::stability`]), the
//! `auto` gain rule (damping, phase and gain margins) and the linear frequency response.
//!
//! States x = (θ, ω, P_A, P_B, δ, δ̇, z_ω, z_θ): motor angle and speed, chamber pressures,
//! deflection and its rate, speed- and position-loop integrators. Linearised at neutral, at
//! rest: friction is a constant force in slip (it drops out), the channel drop is its laminar
//! term, the current is quasi-static (the electrical pole, 35 µs for the prototype, is
//! integrated exactly by the plant and lies far above any loop), the check valves are closed
//! and the speed and voltage limits are not reached. Input: the motor-angle command θ_cmd;
//! outputs: θ (the position loop's feedback) and δ.
//!
//! * closed loop ẋ = A x + b θ_cmd; the deflection command maps to θ_cmd by the slope of the
//!   exact volume-continuity map at neutral, [`Linear::theta_per_delta`];
//! * open loop (position loop broken at the error): A_ol = A + b e_θᵀ, so that
//!   L(s) = e_θᵀ (sI − A_ol)⁻¹ b and θ/θ_cmd = L/(1 + L);
//! * frequency responses: [`Transfer`], through the real Schur form of the balanced A, a
//!   back-substitution per frequency on the stack (no allocation).

use super::{Partner, Plant};
use nalgebra::{Complex, SMatrix, SVector};

mod transfer;
pub use transfer::{HessenbergTransfer, MAX_COUPLING, Transfer};

/// Number of states (–).
pub const STATES: usize = 8;
/// Index of θ in the state vector.
pub const THETA: usize = 0;
/// Index of δ in the state vector.
pub const DELTA: usize = 4;
/// Index of the position-loop integrator z_θ.
const Z_THETA: usize = 7;

/// A real state matrix.
pub type Matrix = SMatrix<f64, STATES, STATES>;
/// A real state vector.
pub type Vector = SVector<f64, STATES>;

/// The linearised closed loop of one design, mode and set of gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    /// Closed-loop system matrix A.
    pub a: Matrix,
    /// Input vector b = ∂ẋ/∂θ_cmd (per rad of motor-angle command).
    pub b: Vector,
    /// dθ/dδ of the exact command map at neutral (rad of motor per rad of output): the
    /// deflection command's gain into θ_cmd.
    pub theta_per_delta: f64,
    /// The position loop has an integrator (K_i,pos > 0): the 8th state is dynamic.
    pub position_integrator: bool,
}

impl Linear {
    /// Linearise `p` (its gains included) in the mode of `partner`.
    #[allow(clippy::similar_names)]
    pub fn new(p: &Plant, partner: Partner) -> Self {
        let c = &p.circuit;
        let e = &p.electrics;
        let g = &p.gains;
        let (r, kt, ke) = (e.resistance, e.torque_constant, e.back_emf);
        let (_, arm, _) = p.lever.eval(0.0);
        let n_act = partner.active();
        let j_l = p.load.inertia + partner.pistons() * p.load.piston_mass * arm * arm;
        let kq = c.bulk_modulus / c.side_volume;
        let s = p.screw;
        let jm = p.inertia_motor;
        let mut m = Matrix::zeros();
        let mut b = Vector::zeros();
        // θ̇ = ω
        m[(0, 1)] = 1.0;
        // J ω̇ = K_t (V − K_m ω)/R − s A_in (P_A − P_B) − channel damping,
        // V = K_pω (K_pθ (θ_cmd − θ) + z_θ − ω) + z_ω
        m[(1, 0)] = kt / r * (-g.kp_speed * g.kp_position) / jm;
        m[(1, 1)] =
            (kt / r * (-g.kp_speed - ke) - 2.0 * (s * c.area_input).powi(2) * c.channel_r) / jm;
        m[(1, 2)] = -s * c.area_input / jm;
        m[(1, 3)] = s * c.area_input / jm;
        m[(1, 6)] = kt / r / jm;
        m[(1, Z_THETA)] = kt / r * g.kp_speed / jm;
        b[1] = kt / r * (g.kp_speed * g.kp_position) / jm;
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
        // ż_ω = K_iω (K_pθ (θ_cmd − θ) + z_θ − ω)
        m[(6, 0)] = -g.ki_speed * g.kp_position;
        m[(6, 1)] = -g.ki_speed;
        m[(6, Z_THETA)] = g.ki_speed;
        b[6] = g.ki_speed * g.kp_position;
        // ż_θ = K_iθ (θ_cmd − θ)
        m[(Z_THETA, 0)] = -g.ki_position;
        b[Z_THETA] = g.ki_position;
        Self {
            a: m,
            b,
            theta_per_delta: arm * p.motor_per_piston,
            position_integrator: g.ki_position != 0.0,
        }
    }

    /// The closed loop without the position integrator's state (θ, ω, P_A, P_B, δ, δ̇, z_ω):
    /// with K_i,pos = 0 that state is a constant (an eigenvalue at 0) and these are the
    /// other seven eigenvalues.
    pub fn reduced(&self) -> SMatrix<f64, 7, 7> {
        self.a.fixed_view::<7, 7>(0, 0).into_owned()
    }

    /// Call `f` with every closed-loop eigenvalue (1/s): the seven of [`Linear::reduced`]
    /// without a position integrator, all eight with one. No allocation.
    pub fn for_each_eigenvalue(&self, mut f: impl FnMut(Complex<f64>)) {
        if self.position_integrator {
            self.a.complex_eigenvalues().iter().for_each(|l| f(*l));
        } else {
            self.reduced()
                .complex_eigenvalues()
                .iter()
                .for_each(|l| f(*l));
        }
    }

    /// The open-loop matrix A_ol = A + b e_θᵀ (position feedback removed).
    pub fn open_loop_matrix(&self) -> Matrix {
        let mut m = self.a;
        for i in 0..STATES {
            m[(i, THETA)] += self.b[i];
        }
        m
    }

    /// The closed-loop deflection response δ/δ_cmd (–) as a [`Transfer`].
    pub fn closed_loop(&self) -> Transfer<1> {
        let mut c = Vector::zeros();
        c[DELTA] = self.theta_per_delta;
        Transfer::new(&self.a, &self.b, [c], self.dynamic_states())
    }

    /// States the transfers need: without a position integrator its state is never excited
    /// (ż_θ = 0) and is left out.
    pub(crate) fn dynamic_states(&self) -> usize {
        if self.position_integrator {
            STATES
        } else {
            Z_THETA
        }
    }

    /// The position loop broken at its error e = θ_cmd − θ (–), as a [`Transfer`] with two
    /// outputs: the open loop L = θ/e (θ/θ_cmd = L/(1 + L)) and the deflection δ/e in units
    /// of the deflection command (δ/δ_cmd = (δ/e)/(1 + L)).
    pub fn open_loop(&self) -> Transfer<2> {
        let mut a_ol = self.a;
        for i in 0..STATES {
            a_ol[(i, THETA)] += self.b[i];
        }
        let mut c_theta = Vector::zeros();
        c_theta[THETA] = 1.0;
        let mut c_delta = Vector::zeros();
        c_delta[DELTA] = self.theta_per_delta;
        Transfer::new(&a_ol, &self.b, [c_theta, c_delta], self.dynamic_states())
    }
}

/// The closed-loop deflection response δ/δ_cmd (–) of one design, mode and set of gains,
/// evaluated on the imaginary axis in the form that shares the most work (docs/MODEL.md,
/// *Linear model*).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeflectionLoop {
    /// A proportional position loop (K_i,pos = 0): δ/δ_cmd = K G_δ/(1 + K G) from the open
    /// loop at unit position gain, `open` = (G, G_δ) — the transfer the `auto` rule decomposes
    /// ([`super::tuning::auto_rule`]), so the rule's gains and this response share one Schur
    /// form. Exact: the closed loop is A_ol − K b₁ e_θᵀ with input K b₁ (b₁ the input at
    /// unit gain; the position gain enters nowhere else).
    Proportional {
        /// The open loop at K_p,pos = 1, outputs θ/e and δ/e ([`Linear::open_loop`]).
        open: Transfer<2>,
        /// K_p,pos (1/s).
        kp: f64,
    },
    /// With a position integrator: the closed loop itself ([`Linear::closed_loop`]).
    Closed(Transfer<1>),
}

impl DeflectionLoop {
    /// δ/δ_cmd of `p` (its gains) in the mode of `partner`.
    pub fn new(p: &Plant, partner: Partner) -> Self {
        let g = p.gains;
        if g.ki_position == 0.0 {
            let unit = Plant {
                gains: super::Gains {
                    kp_position: 1.0,
                    ..g
                },
                ..*p
            };
            Self::Proportional {
                open: Linear::new(&unit, partner).open_loop(),
                kp: g.kp_position,
            }
        } else {
            Self::Closed(Linear::new(p, partner).closed_loop())
        }
    }

    /// δ/δ_cmd at ω (rad/s).
    #[inline]
    pub fn eval(&self, w: f64) -> Complex<f64> {
        match self {
            Self::Proportional { open, kp } => {
                let [g, gd] = open.eval(w);
                gd * *kp / (g * *kp + 1.0)
            }
            Self::Closed(t) => t.eval(w)[0],
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::params::Mode;

    fn prototype(mode: Mode) -> Linear {
        let spec = crate::Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let g = crate::scenario::resolve_gains(&spec, &sizing, mode, None).unwrap();
        let p = Plant::new(&spec, &sizing, g, 4e-5, 0.5).unwrap();
        Linear::new(&p, Partner::of(mode))
    }

    /// The Hessenberg evaluation equals a dense complex LU solve of (jωI − A) x = b
    /// (relative 1e-9: both are backward-stable solves of the same system; the matrix mixes
    /// pressures in Pa with angles in rad, so its condition number is large and the two
    /// orderings of the arithmetic agree to about 1e-12 here).
    #[test]
    fn hessenberg_response_equals_dense_lu() {
        for mode in Mode::ALL {
            let lin = prototype(mode);
            let t = lin.closed_loop();
            for hz in [0.1, 1.0, 3.0, 10.0, 30.0, 100.0, 1000.0] {
                let w = 2.0 * std::f64::consts::PI * hz;
                let m = SMatrix::<Complex<f64>, STATES, STATES>::from_fn(|i, j| {
                    Complex::new(-lin.a[(i, j)], if i == j { w } else { 0.0 })
                });
                let x = m.lu().solve(&lin.b.map(|v| Complex::new(v, 0.0))).unwrap();
                let dense = x[DELTA] * lin.theta_per_delta;
                let [fast] = t.eval(w);
                assert!(
                    (dense - fast).norm() <= 1e-9 * dense.norm(),
                    "{mode:?} {hz} Hz: {dense} vs {fast}"
                );
            }
        }
    }

    /// At low frequency the motor follows the command and the output lags it only by the
    /// fluid spring under the hinge load: |δ/δ_cmd| = k_h/(k_h + K) with the hydraulic
    /// stiffness at the output k_h = n·2(B/V)(A a)² (eq. 5-7's compression) and the hinge
    /// slope K (leakage creeps at ≈ 1e-5 rad/s, far below 0.01 Hz). Tolerance 1e-3: the
    /// residual dynamic terms at 0.01 Hz are of order (ω/K_p,pos)² ≈ 4e-8 and the lag of
    /// the hinge-load creep ≈ 1e-5/0.06 rad. The open loop is an integrator there (−90°).
    #[test]
    fn low_frequency_limits() {
        let spec = crate::Spec::prototype();
        let sizing = crate::size(&spec).unwrap();
        let lin = prototype(Mode::ActiveDamped);
        let w = 2.0 * std::f64::consts::PI * 0.01;
        let [h] = lin.closed_loop().eval(w);
        let aa = sizing.area_output_m2 * sizing.lever_m;
        let k_h = 2.0 * spec.fluid.bulk_modulus_pa / sizing.side_volume_m3 * aa * aa;
        let k = sizing.hinge_moment_slope_nm_per_rad;
        let want = k_h / (k_h + k);
        assert!(want < 0.995, "the hinge load compresses the fluid: {want}");
        assert!(
            (h.norm() - want).abs() < 1e-3 && h.arg().abs() < 1e-2,
            "{h} vs {want}"
        );
        let [l, _] = lin.open_loop().eval(w);
        assert!((l.arg().to_degrees() + 90.0).abs() < 1.0, "{l}");
    }

    /// Random designs around the example grids' axes (lead, gear ratio, output piston and
    /// shaft, lever, load inertia, fluid volume through the channel length), deterministic.
    pub(crate) fn random_designs(n: usize, seed: u64) -> Vec<(crate::Spec, crate::Sizing)> {
        let mut x = seed;
        let mut u = move || {
            // SplitMix64 → [0, 1)
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = Vec::new();
        while out.len() < n {
            let mut s = crate::Spec::prototype();
            s.design.lead_mm = 0.5 + 2.0 * u();
            s.design.gear_ratio = 1.0 + 2.5 * u();
            s.design.output_piston_mm = 5.0 + 3.0 * u();
            s.design.shaft_mm = (0.35 + 0.3 * u()) * s.design.output_piston_mm;
            s.design.lever_mm = 18.0 + 17.0 * u();
            s.load.inertia_kg_m2 = [0.0, 0.005, 0.015, 0.04][(4.0 * u()) as usize];
            if let Ok(z) = crate::size(&s) {
                out.push((s, z));
            }
        }
        out
    }

    /// The fast path (balanced real Schur form) against a dense complex LU with partial
    /// pivoting of (jωI − A) x = b in the model's own basis, and against the Hessenberg path it
    /// replaced, on 60 random designs × 3 modes, at the auto gains and at 3× the auto position
    /// gain with a position integrator (8 states), for G = θ/e, G_δ = δ/e and δ/δ_cmd, on 400
    /// log-spaced frequencies over 10 … 1e5 rad/s plus each lightly damped pole's frequency.
    /// The error is relative to |H(jω)|, or to 1e-4 of the transfer's peak where it is smaller
    /// (at 1e5 rad/s δ/e falls to 1e-11 of its peak: every solver in an orthogonal basis
    /// loses relative digits there to cancellation, and no rule reads it).
    /// Tolerances: 2e-9 to the dense LU (measured 6.3e-10: two backward-stable solves of one
    /// system); 1e-7 to the Hessenberg path (measured 4.7e-8, on δ/e above 1e3 rad/s: that
    /// path works on the unbalanced matrix, entries 1e-5 … 1e9, and is the less accurate
    /// one — the fast path and the LU agree 70× closer).
    #[test]
    fn schur_transfer_matches_a_dense_lu_and_the_hessenberg_path() {
        const FLOOR: f64 = 1e-4;
        const TOL_LU: f64 = 2e-9;
        const TOL_H: f64 = 1e-7;
        let (mut worst_lu, mut worst_h) = (0.0_f64, 0.0_f64);
        let (mut sections, mut transfers) = (0_usize, 0_usize);
        for (spec, sizing) in random_designs(60, 16) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let g = crate::scenario::resolve_gains(&spec, &sizing, mode, None).unwrap();
                let hot = crate::plant::Gains {
                    kp_position: 3.0 * g.kp_position,
                    ki_position: 2.0 * g.kp_position,
                    ..g
                };
                for gains in [g, hot] {
                    let p = Plant::new(&spec, &sizing, gains, 4e-5, 0.5).unwrap();
                    let lin = Linear::new(&p, partner);
                    let n = lin.dynamic_states();
                    let ol = lin.open_loop();
                    let cl = lin.closed_loop();
                    let dl = DeflectionLoop::new(&p, partner);
                    assert!(ol.is_schur() && cl.is_schur());
                    sections += usize::from(ol.is_sections()) + usize::from(cl.is_sections());
                    transfers += 2;
                    let mut a_ol = lin.a;
                    for i in 0..STATES {
                        a_ol[(i, THETA)] += lin.b[i];
                    }
                    let mut c_theta = Vector::zeros();
                    c_theta[THETA] = 1.0;
                    let mut c_delta = Vector::zeros();
                    c_delta[DELTA] = lin.theta_per_delta;
                    let ol_ref = HessenbergTransfer::new(&a_ol, &lin.b, [c_theta, c_delta], n);
                    let cl_ref = HessenbergTransfer::new(&lin.a, &lin.b, [c_delta], n);
                    let mut ws: Vec<f64> = (0..400)
                        .map(|i| 10.0 * 1e4_f64.powf(f64::from(i) / 399.0))
                        .collect();
                    ol.for_each_pole(|l| {
                        if l.im > 10.0 && -l.re < 0.3 * l.norm() {
                            ws.push(l.im);
                        }
                    });
                    // (fast, Hessenberg, dense LU) of G = θ/e, G_δ = δ/e and δ/δ_cmd, and
                    // δ/δ_cmd as the linear bandwidth reads it (`DeflectionLoop`).
                    let mut vals = [const { Vec::new() }; 4];
                    for &w in &ws {
                        // Dense complex LU with partial pivoting of (jωI − A) x = b.
                        let lu = |a: &Matrix| {
                            let m = SMatrix::<Complex<f64>, STATES, STATES>::from_fn(|i, j| {
                                if i < n && j < n {
                                    Complex::new(-a[(i, j)], if i == j { w } else { 0.0 })
                                } else {
                                    Complex::new(f64::from(u8::from(i == j)), 0.0)
                                }
                            });
                            m.lu().solve(&lin.b.map(|v| Complex::new(v, 0.0))).unwrap()
                        };
                        let (xo, xc) = (lu(&a_ol), lu(&lin.a));
                        let dense = [
                            xo[THETA],
                            xo[DELTA] * lin.theta_per_delta,
                            xc[DELTA] * lin.theta_per_delta,
                            xc[DELTA] * lin.theta_per_delta,
                        ];
                        let got = ol.eval(w).into_iter().chain(cl.eval(w)).chain([dl.eval(w)]);
                        let hess = ol_ref
                            .eval(w)
                            .into_iter()
                            .chain(cl_ref.eval(w))
                            .chain(cl_ref.eval(w));
                        for (k, ((a, h), d)) in got.zip(hess).zip(dense).enumerate() {
                            vals[k].push((a, h, d));
                        }
                    }
                    for v in &vals {
                        let peak = v.iter().fold(0.0_f64, |m, x| m.max(x.2.norm()));
                        for (&(a, h, d), &w) in v.iter().zip(&ws) {
                            let floor = FLOOR * peak;
                            let e_lu = (a - d).norm() / d.norm().max(floor);
                            let e_h = (a - h).norm() / h.norm().max(floor);
                            worst_lu = worst_lu.max(e_lu);
                            worst_h = worst_h.max(e_h);
                            assert!(e_lu <= TOL_LU, "{mode:?} {gains:?} ω {w}: {a} vs LU {d}");
                            assert!(e_h <= TOL_H, "{mode:?} {gains:?} ω {w}: {a} vs {h}");
                        }
                    }
                }
            }
        }
        eprintln!(
            "worst difference: {worst_lu:.2e} to the dense LU, {worst_h:.2e} to the Hessenberg path; \
             {sections} of {transfers} transfers in sections"
        );
    }
}

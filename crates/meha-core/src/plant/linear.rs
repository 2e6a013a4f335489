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
//! * frequency responses solve (jωI − A) x = b by complex LU on the stack (no allocation).

use super::{Partner, Plant};
use nalgebra::{Complex, SMatrix, SVector};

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
    fn dynamic_states(&self) -> usize {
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

/// Transfer functions H_k(s) = c_kᵀ (sI − A)⁻¹ b of the linear model (`K` outputs, one
/// input), evaluated on the imaginary axis in O(n²) per frequency: A is reduced once to
/// Hessenberg form H = Qᵀ A Q (Householder, nalgebra), so H_k(jω) = (Qᵀc_k)ᵀ (jωI − H)⁻¹
/// (Qᵀb) needs one Hessenberg solve (Gaussian elimination with partial pivoting between
/// adjacent rows). No allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer<const K: usize> {
    /// States used (the leading `n` of the model's, 7 or 8).
    n: usize,
    /// −H, row-major (the real part of jωI − H).
    neg_h: [[f64; STATES]; STATES],
    b: [f64; STATES],
    c: [[f64; STATES]; K],
}

impl<const K: usize> Transfer<K> {
    /// c_kᵀ (sI − A)⁻¹ b for each `c_k`, on the leading `n` states (7 or 8) of `a`, `b`, `c`.
    pub fn new(a: &Matrix, b: &Vector, c: [Vector; K], n: usize) -> Self {
        let mut q = [[0.0; STATES]; STATES];
        let mut neg_h = [[0.0; STATES]; STATES];
        if n == STATES {
            let (qm, h) = a.hessenberg().unpack();
            for i in 0..n {
                for j in 0..n {
                    q[i][j] = qm[(i, j)];
                    neg_h[i][j] = -h[(i, j)];
                }
            }
        } else {
            assert_eq!(n, Z_THETA, "a transfer uses 7 or 8 states");
            let (qm, h) = a
                .fixed_view::<7, 7>(0, 0)
                .into_owned()
                .hessenberg()
                .unpack();
            for i in 0..n {
                for j in 0..n {
                    q[i][j] = qm[(i, j)];
                    neg_h[i][j] = -h[(i, j)];
                }
            }
        }
        // Qᵀ v on the leading n states.
        let qt = |v: &Vector| -> [f64; STATES] {
            std::array::from_fn(|j| {
                if j < n {
                    (0..n).map(|i| q[i][j] * v[i]).sum()
                } else {
                    0.0
                }
            })
        };
        Self {
            n,
            neg_h,
            b: qt(b),
            c: c.map(|c| qt(&c)),
        }
    }

    /// H_k(jω) at ω (rad/s); infinite when jω is a pole.
    pub fn eval(&self, w: f64) -> [Complex<f64>; K] {
        let n = self.n;
        // jωI − H in split real/imaginary rows; the right-hand side is real at first.
        let mut re = self.neg_h;
        let mut im = [[0.0; STATES]; STATES];
        for (i, row) in im.iter_mut().enumerate().take(n) {
            row[i] = w;
        }
        let (mut xr, mut xi) = (self.b, [0.0; STATES]);
        let pole = [Complex::new(f64::INFINITY, 0.0); K];
        // Forward elimination: only row k + 1 has an entry below the diagonal of column k.
        for k in 0..n - 1 {
            if re[k + 1][k] * re[k + 1][k] + im[k + 1][k] * im[k + 1][k]
                > re[k][k] * re[k][k] + im[k][k] * im[k][k]
            {
                re.swap(k, k + 1);
                im.swap(k, k + 1);
                xr.swap(k, k + 1);
                xi.swap(k, k + 1);
            }
            let d = re[k][k] * re[k][k] + im[k][k] * im[k][k];
            if d == 0.0 {
                return pole;
            }
            // f = m[k+1][k] / m[k][k]
            let (ar, ai) = (re[k + 1][k], im[k + 1][k]);
            let fr = (ar * re[k][k] + ai * im[k][k]) / d;
            let fi = (ai * re[k][k] - ar * im[k][k]) / d;
            for j in k..n {
                let (vr, vi) = (re[k][j], im[k][j]);
                re[k + 1][j] -= fr * vr - fi * vi;
                im[k + 1][j] -= fr * vi + fi * vr;
            }
            let (vr, vi) = (xr[k], xi[k]);
            xr[k + 1] -= fr * vr - fi * vi;
            xi[k + 1] -= fr * vi + fi * vr;
        }
        for i in (0..n).rev() {
            let (mut ar, mut ai) = (xr[i], xi[i]);
            for j in i + 1..n {
                ar -= re[i][j] * xr[j] - im[i][j] * xi[j];
                ai -= re[i][j] * xi[j] + im[i][j] * xr[j];
            }
            let d = re[i][i] * re[i][i] + im[i][i] * im[i][i];
            if d == 0.0 {
                return pole;
            }
            xr[i] = (ar * re[i][i] + ai * im[i][i]) / d;
            xi[i] = (ai * re[i][i] - ar * im[i][i]) / d;
        }
        self.c.map(|c| {
            let (mut r, mut m) = (0.0, 0.0);
            for i in 0..n {
                r += c[i] * xr[i];
                m += c[i] * xi[i];
            }
            Complex::new(r, m)
        })
    }
}

#[cfg(test)]
mod tests {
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
}

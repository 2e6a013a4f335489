//! The `auto` gain rule (docs/MODEL.md, "Auto gain rule"): the speed PI from the design's
//! two-inertia model (motor DOF against the lever on the fluid spring), then the largest
//! position gain that keeps the linearised loop's phase margin ≥ 45°, its gain margin ≥ 6 dB
//! and the closed-loop output peak |δ/δ_cmd| ≤ 1.3. Every step is a continuous function of
//! the design: no candidate list, no switching.

use super::linear::{DeflectionLoop, Linear, Transfer};
use super::{Gains, Partner, Plant};
pub(crate) use grid::{DECIDE_MARGIN_DEG, approx_arg_deg};
use grid::{crossing, grid};
use nalgebra::Complex;

mod grid;

/// Phase margin the position gain keeps (deg).
pub const PHASE_MARGIN_DEG: f64 = 45.0;
/// Gain margin the position gain keeps (dB).
pub const GAIN_MARGIN_DB: f64 = 6.0;
/// Largest closed-loop output gain max_ω |δ/δ_cmd| the position gain allows (–): the
/// textbook resonance peak M_r ≤ 1.3 (2.3 dB, ζ ≈ 0.42 for a second-order loop). The
/// margins alone do not bound it: the loop closes on the motor angle, the lever rides on
/// the fluid spring outside the loop (docs/MODEL.md).
pub const PEAK_MAX: f64 = 1.3;
/// Fastest speed loop the rule places (rad/s): the radius ω₀ of the speed-loop poles is
/// min(ω_a, this). It binds only for light loads, whose lever antiresonance ω_a is far
/// above the speed loops of small servo drives (the thesis prototype's tuning, SEED-NOTES'
/// 0.04 V·s/rad, is ≈ 300 rad/s on its unloaded inertia).
pub const SPEED_LOOP_MAX_RAD_PER_S: f64 = 1000.0;
/// Least damping ratio of the speed-loop pole pairs (–): the two-inertia placement gives
/// ζ = √R′/2, which vanishes for a light load (R′ → 0); with this floor the rigid limit is
/// a speed loop of damping 2 × 0.35 = 0.7.
pub const SPEED_LOOP_MIN_DAMPING: f64 = 0.35;
/// The output-peak condition covers frequencies up to this multiple of the speed-loop
/// radius ω₀ (–): the resonances the loop interacts with (for a loaded design the lever's
/// antiresonance is ω₀ itself). A nearly unloaded lever's fluid resonance lies far above
/// (19 000 rad/s unloaded, against ω₀ = 1000 rad/s); the linear model leaves it undamped (its
/// only damping is the output piston's Coulomb friction) and no command reaches it.
pub const PEAK_BAND: f64 = 3.0;
/// Largest position gain the rule returns (1/s): a bound for loops whose phase never
/// reaches the margins' limits.
pub const MAX_POSITION_GAIN: f64 = 1e4;
/// Frequency grid of the margin and peak searches (rad/s): log-spaced, [`GRID_POINTS`]
/// points (20 per decade). Every crossover and resonance of the examples lies inside it
/// (crossovers 60–600 rad/s, lever resonances 200–3000 rad/s, 20 000 rad/s unloaded); at
/// its lower end the position loop is an integrator (∠ within a few degrees of −90°).
pub const GRID_RANGE: (f64, f64) = (10.0, 1e5);
/// Points of the frequency grid (–).
pub const GRID_POINTS: usize = 81;

/// The design as a two-inertia system in the motor frame, per motor: the motor DOF
/// J_m (rotor + gears + ballscrew + input pistons) coupled by the fluid spring k to the
/// lever's share J_L, which the hinge spring K_g holds (all referred to the motor through
/// the neutral command map dθ/dδ, for the active motors sharing the load).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoInertia {
    /// Motor-DOF inertia J_m (kg·m²).
    pub j_motor: f64,
    /// Lever inertia per motor in the motor frame J_L (kg·m²).
    pub j_load: f64,
    /// Fluid spring between motor and lever in the motor frame, 2 (B/V) (2A_ip s)² (Nm/rad).
    pub k_fluid: f64,
    /// Hinge spring per motor in the motor frame K_g (Nm/rad).
    pub k_ground: f64,
}

impl TwoInertia {
    /// The two-inertia model of `p` in the mode of `partner`.
    pub fn of(p: &Plant, partner: Partner) -> Self {
        let c = &p.circuit;
        let (_, arm, _) = p.lever.eval(0.0);
        let n = arm * p.motor_per_piston; // dθ/dδ at neutral
        let share = partner.active() * n * n;
        let j_lever = p.load.inertia + partner.pistons() * p.load.piston_mass * arm * arm;
        let ks = c.area_input * p.screw;
        Self {
            j_motor: p.inertia_motor,
            j_load: j_lever / share,
            k_fluid: 2.0 * c.bulk_modulus / c.side_volume * ks * ks,
            k_ground: p.load.hinge_slope / share,
        }
    }

    /// Antiresonance ω_a = √((k + K_g)/J_L) (rad/s): the lever's natural frequency on the
    /// fluid and hinge springs with the motor held.
    pub fn antiresonance(&self) -> f64 {
        ((self.k_fluid + self.k_ground) / self.j_load).sqrt()
    }

    /// Radius ω₀ of the speed-loop poles [`TwoInertia::speed_pi`] places (rad/s):
    /// min(ω_a, [`SPEED_LOOP_MAX_RAD_PER_S`]).
    pub fn speed_loop_radius(&self) -> f64 {
        self.antiresonance().min(SPEED_LOOP_MAX_RAD_PER_S)
    }

    /// Inertia ratio R′ = k² J_L / ((k + K_g)² J_m) (–): J_L/J_m, corrected for the hinge.
    pub fn inertia_ratio(&self) -> f64 {
        let (k, kg) = (self.k_fluid, self.k_ground);
        k * k * self.j_load / ((k + kg) * (k + kg) * self.j_motor)
    }

    /// The speed PI on the motor torque: K_p (N·m·s/rad) and K_i (N·m/rad), placing the four
    /// poles of the speed loop of this two-inertia system on one circle of radius
    /// ω₀ = ω_a, as two pairs of equal damping ζ = √R′/2.
    ///
    /// With J_m θ̈ = −C(s) θ̇ − k (θ − θ_L), J_L θ̈_L = k (θ − θ_L) − K_g θ_L and
    /// C(s) = K_p + K_i/s the characteristic polynomial is
    /// s⁴ + (K_p/J_m) s³ + (ω_a² + (K_i + k)/J_m) s² + (K_p/J_m) ω_a² s +
    /// (K_i ω_a² + k K_g/J_L)/J_m. Matched to (s² + 2ζω₀s + ω₀²)², its s³ and s¹
    /// coefficients give ω₀ = ω_a, its s⁰ coefficient K_i = J_m ω_a² − k K_g/(k + K_g),
    /// its s² coefficient ζ² = R′/4, and K_p = 4 ζ ω_a J_m — the "identical radius"
    /// placement for two-inertia speed loops (Zhang & Furusho, IEEE Trans. Ind. Electron.
    /// 47(3), 2000). Bounds: ω₀ ≤ [`SPEED_LOOP_MAX_RAD_PER_S`], ζ ≥
    /// [`SPEED_LOOP_MIN_DAMPING`], K_i ≥ 0 (then the placement is approximate).
    pub fn speed_pi(&self) -> (f64, f64) {
        let (k, kg, jm) = (self.k_fluid, self.k_ground, self.j_motor);
        let w0 = self.speed_loop_radius();
        let zeta = (self.inertia_ratio().sqrt() / 2.0).max(SPEED_LOOP_MIN_DAMPING);
        (
            4.0 * zeta * w0 * jm,
            (jm * w0 * w0 - k * kg / (k + kg)).max(0.0),
        )
    }
}

/// Phase and gain margins of a position loop, from its open loop L(jω).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Margins {
    /// Phase margin 180° + ∠L at the first gain crossover |L| = 1 (deg; 180 when |L| never
    /// crosses 1 in [`GRID_RANGE`]).
    pub phase_margin_deg: f64,
    /// Gain crossover frequency (Hz; 0 when there is none).
    pub crossover_hz: f64,
    /// Gain margin −20 log|L| at the first phase crossover ∠L = −180° (dB; 999 when the
    /// phase never reaches −180° in [`GRID_RANGE`]).
    pub gain_margin_db: f64,
    /// Phase crossover frequency (Hz; 0 when there is none).
    pub phase_crossover_hz: f64,
}

/// The largest position gain K_p,pos (1/s) such that every gain up to it keeps, for
/// L = K_p,pos G (`t` = the open loop at K_p,pos = 1, no position integrator):
/// * the phase margin ≥ [`PHASE_MARGIN_DEG`] and the gain margin ≥ [`GAIN_MARGIN_DB`]:
///   K ≤ 1 / max |G| where ∠G ≤ −180° + PM and K ≤ 10^(−GM/20) / max |G| where
///   ∠G ≤ −180°, the maxima over every frequency of the grid (a resonance past the first
///   crossover counts too) and at the refined crossings;
/// * the closed-loop output peak |K G_δ/(1 + K G)| ≤ [`PEAK_MAX`] at every frequency up to
///   `peak_band_rad_per_s` (see [`PEAK_BAND`]): per
///   frequency the first violating K is the smallest positive root of a quadratic
///   (`first_peak_violation`), minimised over the grid and 17 points across each lightly
///   damped pole of `resonances` (ζ < 0.3; the open loop's), then refined between the
///   points around the minimum;
///
/// capped at [`MAX_POSITION_GAIN`]. Every term is a minimum of continuous functions of the
/// design.
#[allow(clippy::similar_names)]
pub fn largest_position_gain(
    t: &Transfer<2>,
    resonances: &[Complex<f64>],
    peak_band_rad_per_s: f64,
) -> f64 {
    let pts = grid(t);
    let pm_level = -180.0 + PHASE_MARGIN_DEG;
    let (mut max_pm, mut max_gm) = (0.0_f64, 0.0_f64);
    for (a, b) in pts.iter().zip(&pts[1..]) {
        for (level, max) in [(pm_level, &mut max_pm), (-180.0, &mut max_gm)] {
            if a.phase_le(level) != b.phase_le(level) {
                let c = crossing(t, a.sample(), b.sample(), |s| s.phase - level);
                raise_to_norm(max, c.g);
            }
            if b.phase_le(level) {
                raise_to_norm(max, b.g);
            }
        }
    }
    let mut kp = MAX_POSITION_GAIN;
    if max_pm > 0.0 {
        kp = kp.min(1.0 / max_pm);
    }
    if max_gm > 0.0 {
        kp = kp.min(10f64.powf(-GAIN_MARGIN_DB / 20.0) / max_gm);
    }
    // The output peak: the first violating gain per frequency, minimised over the grid and
    // around each lightly damped resonance (whose peak may fall between grid points), then
    // refined between the points around the minimum (Brent's minimiser in log ω, [`minimise`]), so that the
    // result does not depend on where the points fall on a resonance.
    let mut best = (f64::INFINITY, 0.0, 0.0); // (K, ω below, ω above)
    for (i, s) in pts.iter().enumerate() {
        if s.w > peak_band_rad_per_s {
            break;
        }
        let k = first_peak_violation(s.g, s.gd);
        if k < best.0 {
            let lo = pts[i.saturating_sub(1)].w;
            let hi = pts[(i + 1).min(GRID_POINTS - 1)].w;
            best = (k, lo, hi);
        }
    }
    for l in resonances {
        let (w, zeta) = (l.im.abs(), -l.re / l.norm());
        if !(zeta < 0.3 && w > GRID_RANGE.0 && w < GRID_RANGE.1.min(peak_band_rad_per_s)) {
            continue;
        }
        // 17 points across ±4 half-power widths of the resonance.
        let step = (0.5 * zeta).max(1e-4);
        for j in -8_i32..=8 {
            let x = w * (1.0 + step * f64::from(j));
            let k = peak_violation_at(t, x);
            if k < best.0 {
                best = (k, x * (1.0 - step), x * (1.0 + step));
            }
        }
    }
    if best.0.is_finite() {
        let (_, k) = minimise(
            |x| peak_violation_at(t, x.exp()),
            best.1.ln(),
            best.2.ln(),
            PEAK_TOLERANCE_LN_W,
        );
        kp = kp.min(best.0.min(k));
    }
    kp
}

/// `max` ← max(`max`, |z|), |z| by `hypot` only where it may be the larger: a |z|² below
/// (1 − 1e-10) max² leaves `max` as it is (hypot is accurate to an ulp, 1e-16), so the result
/// is bitwise max(max, hypot) — a NaN ignored as `f64::max` ignores it.
fn raise_to_norm(max: &mut f64, z: Complex<f64>) {
    if z.norm_sqr() >= *max * *max * (1.0 - 1e-10) {
        *max = max.max(z.norm());
    }
}

/// Where the output-peak refinement stops (in ln ω): the gain at a minimum is flat to second
/// order, K(x* + Δ) ≈ K* (1 + Δ²/(2ζ²)) for a resonance of damping ζ, so 1e-8 leaves K within
/// 5e-13 relative even at ζ = 0.01 (the golden section before issue 16 stopped at a bracket of
/// ≈ 1e-7, within 5e-11).
pub const PEAK_TOLERANCE_LN_W: f64 = 1e-8;

/// Brent's minimiser (Brent 1973, ch. 5: golden section with parabolic steps) of `f` on
/// [a, b] to `tol` in x; the point and value found. A non-finite value only ever takes
/// golden-section steps.
fn minimise(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    const C: f64 = 0.381_966_011_250_105_1; // (3 − √5)/2
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + C * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        let t2 = 2.0 * tol;
        if (x - m).abs() <= t2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol {
            // Parabola through (v, fv), (w, fw), (x, fx).
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < t2 || b - u < t2 {
                    d = tol.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = C * e;
        }
        let u = x + if d.abs() >= tol { d } else { tol.copysign(d) };
        let fu = f(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            #[allow(clippy::float_cmp)] // the points themselves, as Brent's rule compares them
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, fx)
}

/// [`first_peak_violation`] of `t` at ω (no phase needed).
fn peak_violation_at(t: &Transfer<2>, w: f64) -> f64 {
    let [g, gd] = t.eval(w);
    first_peak_violation(g, gd)
}

/// The smallest positive gain K at which |K G_δ/(1 + K G)| reaches [`PEAK_MAX`] at the
/// frequency of `g` = G, `gd` = G_δ (infinite when it never does): the smallest positive
/// root of K² (|G_δ|² − M²|G|²) − 2M² Re G K − M² = 0, in the form without cancellation.
#[allow(clippy::similar_names)]
fn first_peak_violation(g: Complex<f64>, gd: Complex<f64>) -> f64 {
    let m2 = PEAK_MAX * PEAK_MAX;
    let a = gd.norm_sqr() - m2 * g.norm_sqr();
    let bh = m2 * g.re; // the quadratic is a K² − 2 bh K − M², negative at K = 0
    let d = bh * bh + a * m2;
    // No positive root when the parabola opens downwards with both roots negative or
    // complex.
    if d >= 0.0 && (a > 0.0 || bh < 0.0) {
        m2 / (d.sqrt() - bh)
    } else {
        f64::INFINITY
    }
}

/// Phase and gain margins of the open loop `t` (its first output; first crossings in
/// [`GRID_RANGE`]).
pub fn margins(t: &Transfer<2>) -> Margins {
    let pts = grid(t);
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut m = Margins {
        phase_margin_deg: 180.0,
        crossover_hz: 0.0,
        gain_margin_db: 999.0,
        phase_crossover_hz: 0.0,
    };
    if let Some((a, b)) = pts
        .iter()
        .zip(&pts[1..])
        .find(|(a, b)| (a.g.norm() >= 1.0) != (b.g.norm() >= 1.0))
    {
        let c = crossing(t, a.sample(), b.sample(), |s| s.g.norm().ln());
        m.phase_margin_deg = 180.0 + c.phase;
        m.crossover_hz = c.w / two_pi;
    }
    if let Some((a, b)) = pts
        .iter()
        .zip(&pts[1..])
        .find(|(a, b)| a.phase_le(-180.0) != b.phase_le(-180.0))
    {
        let c = crossing(t, a.sample(), b.sample(), |s| s.phase + 180.0);
        m.gain_margin_db = -20.0 * c.g.norm().log10();
        m.phase_crossover_hz = c.w / two_pi;
    }
    m
}

/// The `auto` gains of plant `p` (its own gains are ignored) in the mode of `partner`:
/// the speed PI of [`TwoInertia::speed_pi`] in volts — the back-EMF and the channel's
/// laminar drop already damp the motor, so K_p,ω = (K_p − K_t K_m/R − c_ch) R/K_t (at least
/// 0.1 K_m) and K_i,ω = K_i R/K_t — then K_p,pos = [`largest_position_gain`] of the
/// linearised loop with that speed loop; K_i,pos = 0.
pub fn auto_gains(p: &Plant, partner: Partner) -> Gains {
    auto_rule(p, partner).0
}

/// [`auto_gains`] and the closed-loop deflection response at those gains, from the open loop
/// the rule decomposed ([`DeflectionLoop::Proportional`]): bitwise the
/// [`DeflectionLoop::new`] of `p` with the returned gains.
pub fn auto_rule(p: &Plant, partner: Partner) -> (Gains, DeflectionLoop) {
    let e = &p.electrics;
    let (r, kt, ke) = (e.resistance, e.torque_constant, e.back_emf);
    let ti = TwoInertia::of(p, partner);
    let (kp_t, ki_t) = ti.speed_pi();
    let ks = p.circuit.area_input * p.screw;
    let c_channel = 2.0 * ks * ks * p.circuit.channel_r;
    let kp_speed = ((kp_t - kt * ke / r - c_channel) * r / kt).max(0.1 * ke);
    let ki_speed = ki_t * r / kt;
    let unit = Plant {
        gains: Gains {
            kp_position: 1.0,
            ki_position: 0.0,
            kp_speed,
            ki_speed,
        },
        ..*p
    };
    let lin = Linear::new(&unit, partner);
    let open = lin.open_loop();
    // The open loop's poles (speed loop closed, position loop open): its resonances, from
    // the Schur form the transfer evaluates through.
    let mut poles = [Complex::new(0.0, 0.0); super::linear::STATES];
    let mut n = 0;
    open.for_each_pole(|l| {
        if l.im > 0.0 && n < poles.len() {
            poles[n] = l;
            n += 1;
        }
    });
    let kp = largest_position_gain(&open, &poles[..n], PEAK_BAND * ti.speed_loop_radius());
    (
        Gains {
            kp_position: kp,
            ki_position: 0.0,
            kp_speed,
            ki_speed,
        },
        DeflectionLoop::Proportional { open, kp },
    )
}

#[cfg(test)]
mod reference;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Mode;
    use crate::{Spec, size};

    fn plant(spec: &Spec) -> Plant {
        let sizing = size(spec).unwrap();
        Plant::new(spec, &sizing, Gains::default(), 4e-5, 0.5).unwrap()
    }

    /// Designs around the prototype on the example grids' axes (lead, gear ratio, output
    /// piston, lever, load inertia).
    fn designs() -> Vec<Spec> {
        let mut v = vec![Spec::prototype()];
        for (key, value) in [
            ("lead_mm", 0.5),
            ("lead_mm", 2.0),
            ("gear_ratio", 1.0),
            ("gear_ratio", 3.0),
            ("output_piston_mm", 8.0),
            ("lever_mm", 30.0),
            ("lever_mm", 20.0),
        ] {
            let mut s = Spec::prototype();
            assert!(s.set("design", key, value));
            v.push(s);
        }
        let mut s = Spec::prototype();
        s.load.inertia_kg_m2 = 0.0;
        v.push(s);
        v
    }

    /// max |δ/δ_cmd| on 4000 log-spaced frequencies from [`GRID_RANGE`]'s start to `hi`
    /// (spacing ≤ 0.23 %: a resonance of damping 0.1 is resolved to < 1e-5 of its peak).
    fn closed_loop_peak(t: &Transfer<1>, hi: f64) -> f64 {
        let lo = GRID_RANGE.0;
        let n = 4000;
        let ratio = (hi / lo).powf(1.0 / f64::from(n - 1));
        (0..n)
            .map(|i| t.eval(lo * ratio.powi(i))[0].norm())
            .fold(0.0, f64::max)
    }

    /// The derivation of [`TwoInertia::speed_pi`]: on the two-inertia model itself the four
    /// speed-loop poles lie on the circle of radius ω_a as two pairs of damping √R′/2
    /// (prototype, every mode; tolerance 1e-6 relative: the polynomial is scaled to s/ω_a so
    /// its companion matrix is balanced, and its double pair splits by ~√ε ≈ 1e-8).
    #[test]
    fn speed_pi_places_the_two_inertia_poles_on_one_circle() {
        for mode in Mode::ALL {
            let ti = TwoInertia::of(&plant(&Spec::prototype()), Partner::of(mode));
            let (kp, ki) = ti.speed_pi();
            let (jm, jl, k, kg) = (ti.j_motor, ti.j_load, ti.k_fluid, ti.k_ground);
            let wa = ti.antiresonance();
            assert!(wa < SPEED_LOOP_MAX_RAD_PER_S && ti.inertia_ratio() > 0.49);
            // s⁴ + c3 s³ + c2 s² + c1 s + c0 in u = s/ω_a
            let c3 = kp / jm / wa;
            let c2 = ((k + kg) / jl + (ki + k) / jm) / (wa * wa);
            let c1 = kp / jm * (k + kg) / jl / (wa * wa * wa);
            let c0 = (ki * (k + kg) / jl + k * kg / jl) / jm / (wa * wa * wa * wa);
            let m = nalgebra::Matrix4::new(
                -c3, -c2, -c1, -c0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
            );
            let zeta = ti.inertia_ratio().sqrt() / 2.0;
            for l in m.complex_eigenvalues().iter() {
                assert!(
                    (l.norm() - 1.0).abs() < 1e-6,
                    "{mode:?} {l} (in units of ω_a)"
                );
                assert!(
                    (-l.re / l.norm() - zeta).abs() < 1e-6,
                    "{mode:?} {l} ζ {zeta}"
                );
            }
        }
    }

    /// On the full linearised plant (fluid compressibility, channels, bypass, hinge, no
    /// position loop) the four speed-loop poles stay near that circle: within 5 % of ω_a
    /// (the channel's laminar drop and the damped partner's bypass add damping the
    /// two-inertia model lacks) and better damped than 0.9 × √R′/2.
    #[test]
    fn speed_pi_on_the_full_plant() {
        for mode in Mode::ALL {
            let partner = Partner::of(mode);
            let p = plant(&Spec::prototype());
            let g = auto_gains(&p, partner);
            let ti = TwoInertia::of(&p, partner);
            let open = Plant {
                gains: Gains {
                    kp_position: 0.0,
                    ..g
                },
                ..p
            };
            let mut fast = Vec::new();
            Linear::new(&open, partner).for_each_eigenvalue(|l| {
                if l.norm() > 0.5 * ti.antiresonance() {
                    fast.push(l);
                }
            });
            assert_eq!(fast.len(), 4, "{mode:?} {fast:?}");
            for l in fast {
                assert!(
                    (l.norm() / ti.antiresonance() - 1.0).abs() < 0.05,
                    "{mode:?} {l}"
                );
                assert!(-l.re / l.norm() > 0.9 * ti.inertia_ratio().sqrt() / 2.0);
            }
        }
    }

    /// The position gain is the largest that meets all three conditions: at the chosen
    /// gain each holds (tolerance 1e-4°/dB for the margins, whose crossings are refined to
    /// 1e-9 in frequency, and 1e-4 relative for the peak, sampled on 4000 frequencies) and
    /// one of them is active — raising the gain by 1 % breaks it.
    #[test]
    fn position_gain_is_the_largest_meeting_the_margins_and_the_peak() {
        for spec in designs() {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let p = plant(&spec);
                let g = auto_gains(&p, partner);
                assert!(g.kp_position > 10.0 && g.kp_position < MAX_POSITION_GAIN);
                let check = |kp: f64| {
                    let q = Plant {
                        gains: Gains {
                            kp_position: kp,
                            ..g
                        },
                        ..p
                    };
                    let lin = Linear::new(&q, partner);
                    let m = margins(&lin.open_loop());
                    let band = PEAK_BAND * TwoInertia::of(&p, partner).speed_loop_radius();
                    let peak = closed_loop_peak(&lin.closed_loop(), band);
                    (m, peak)
                };
                let (m, peak) = check(g.kp_position);
                let what = format!(
                    "{mode:?} lead {} gear {} piston {} lever {} load {}: {g:?} {m:?} peak {peak}",
                    spec.design.lead_mm,
                    spec.design.gear_ratio,
                    spec.design.output_piston_mm,
                    spec.design.lever_mm,
                    spec.load.inertia_kg_m2
                );
                assert!(m.phase_margin_deg >= PHASE_MARGIN_DEG - 1e-4, "{what}");
                assert!(m.gain_margin_db >= GAIN_MARGIN_DB - 1e-4, "{what}");
                assert!(peak <= PEAK_MAX * (1.0 + 1e-4), "{what}");
                let (m1, peak1) = check(1.01 * g.kp_position);
                assert!(
                    m1.phase_margin_deg < PHASE_MARGIN_DEG
                        || m1.gain_margin_db < GAIN_MARGIN_DB
                        || peak1 > PEAK_MAX,
                    "{what}: 1 % more still meets every condition ({m1:?}, {peak1})"
                );
            }
        }
    }

    /// Continuity (issue 11): the gains are continuous functions of the design. Over a lever
    /// sweep 24–26 mm in 0.05 mm steps (where the old candidate rule switched its speed-loop
    /// bandwidth between 24.5 and 25 mm, changing K_p,ω by 40–60 % in one step) no step
    /// changes a gain by more than 0.5 % (the smooth trend is ≈ 0.1 % per step). The
    /// position gain has kinks where its active condition or the grid frequency of the
    /// output peak changes (it is a minimum of continuous bounds), never jumps.
    #[test]
    fn gains_are_continuous_in_the_lever() {
        for mode in Mode::ALL {
            let gains: Vec<Gains> = (0..=40)
                .map(|i| {
                    let mut s = Spec::prototype();
                    s.design.lever_mm = 24.0 + 0.05 * f64::from(i);
                    auto_gains(&plant(&s), Partner::of(mode))
                })
                .collect();
            for get in [
                |g: &Gains| g.kp_position,
                |g: &Gains| g.kp_speed,
                |g: &Gains| g.ki_speed,
            ] {
                let d: Vec<f64> = gains
                    .windows(2)
                    .map(|w| (get(&w[1]) / get(&w[0])).ln())
                    .collect();
                let worst = d.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
                assert!(worst < 5e-3, "{mode:?}: steps {d:?}");
            }
        }
    }

    /// Trends: more load inertia lowers the lever antiresonance and with it the position
    /// gain the rule allows (prototype, 0.005 … 0.03 kg·m²; the peak condition is active).
    #[test]
    fn more_load_inertia_lowers_the_position_gain() {
        for mode in Mode::ALL {
            let mut last = f64::INFINITY;
            for inertia in [0.005, 0.01, 0.015, 0.02, 0.03] {
                let mut s = Spec::prototype();
                s.load.inertia_kg_m2 = inertia;
                let kp = auto_gains(&plant(&s), Partner::of(mode)).kp_position;
                assert!(kp < last, "{mode:?} {inertia}: {kp} ≥ {last}");
                last = kp;
            }
        }
    }

    /// Issue 16: the fast rule (balanced Schur evaluation, poles from its Schur form, Brent's
    /// minimiser for the output peak, no phase where none is needed) chooses the gains of the
    /// rule before it (`reference`: the Hessenberg evaluation, nalgebra's eigenvalues, 30
    /// golden-section steps) on 200 random designs × 3 modes: the speed gains bitwise (the same
    /// code), K_p,pos within 1e-9 relative. Where that comes from: the two evaluations agree
    /// to ≤ 1e-7 (`plant::linear` tests; ≤ 1e-10 below 1e3 rad/s, where the crossovers and
    /// the lever resonance lie), the crossings are refined to 1e-9 in ln ω, and at the peak's
    /// minimum K is flat to second order (both refinements leave it within 1e-10). Measured
    /// worst 2.6e-11 (these designs), 6e-12 on the bench's spread of 80 designs × 2 modes.
    #[test]
    fn the_fast_rule_chooses_the_gains_of_the_reference_rule() {
        let mut worst = 0.0_f64;
        for (spec, sizing) in crate::plant::linear::tests::random_designs(200, 11) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let Ok(p) = Plant::new(&spec, &sizing, Gains::default(), 5e-5, 0.5) else {
                    continue;
                };
                let (new, old) = (auto_gains(&p, partner), reference::auto_gains(&p, partner));
                assert!(
                    new.kp_speed.to_bits() == old.kp_speed.to_bits()
                        && new.ki_speed.to_bits() == old.ki_speed.to_bits(),
                    "{mode:?}: {new:?} vs {old:?}"
                );
                let e = (new.kp_position / old.kp_position - 1.0).abs();
                worst = worst.max(e);
                assert!(e <= 1e-9, "{mode:?}: {new:?} vs {old:?}");
            }
        }
        eprintln!("worst relative change of K_p,pos: {worst:.2e}");
    }
}

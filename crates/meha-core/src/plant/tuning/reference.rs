//! The rule before issue 16, for the tests only: the same algorithm on the reference
//! evaluation ([`HessenbergTransfer`]), the open loop's poles from nalgebra's eigenvalues of
//! the unbalanced matrix, and the output peak refined by 30 golden-section steps — the code
//! as it was, so that the fast rule can be checked against it (`tuning::tests`).
#![allow(clippy::similar_names)]

use super::super::linear::{DELTA, HessenbergTransfer, Linear, STATES, THETA, Vector};
use super::super::{Gains, Partner, Plant};
use super::{
    GAIN_MARGIN_DB, GRID_POINTS, GRID_RANGE, MAX_POSITION_GAIN, PEAK_BAND, PEAK_MAX,
    PHASE_MARGIN_DEG, TwoInertia,
};
use nalgebra::Complex;

/// The `auto` gains as the rule before issue 16 computed them.
pub(crate) fn auto_gains(p: &Plant, partner: Partner) -> Gains {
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
    let open = Linear {
        a: lin.open_loop_matrix(),
        ..lin
    };
    let mut poles = [Complex::new(0.0, 0.0); STATES];
    let mut n = 0;
    open.for_each_eigenvalue(|l| {
        if l.im > 0.0 && n < poles.len() {
            poles[n] = l;
            n += 1;
        }
    });
    let mut c_theta = Vector::zeros();
    c_theta[THETA] = 1.0;
    let mut c_delta = Vector::zeros();
    c_delta[DELTA] = lin.theta_per_delta;
    let t = HessenbergTransfer::new(&open.a, &lin.b, [c_theta, c_delta], lin.dynamic_states());
    Gains {
        kp_position: largest_position_gain(&t, &poles[..n], PEAK_BAND * ti.speed_loop_radius()),
        ki_position: 0.0,
        kp_speed,
        ki_speed,
    }
}

/// The open loop L (θ/e) and the output δ/e on the search grid, per unit position gain.
#[derive(Debug, Clone, Copy)]
struct Sample {
    w: f64,
    g: Complex<f64>,
    gd: Complex<f64>,
    /// ∠G unwrapped from the lowest frequency (deg).
    phase: f64,
}

/// `t` at ω with the phase of its first output unwrapped next to `near` (deg).
fn sample(t: &HessenbergTransfer<2>, w: f64, near: f64) -> Sample {
    let [g, gd] = t.eval(w);
    let mut phase = g.arg().to_degrees();
    phase += 360.0 * ((near - phase) / 360.0).round();
    Sample { w, g, gd, phase }
}

/// The grid of [`GRID_RANGE`]: the lowest point's phase is taken as it is (there the
/// position loop is an integrator, ∠ ≈ −90°), the others unwrapped along the grid.
fn grid(t: &HessenbergTransfer<2>) -> [Sample; GRID_POINTS] {
    let (lo, hi) = GRID_RANGE;
    let ratio = (hi / lo).powf(1.0 / (GRID_POINTS - 1) as f64);
    let mut near = t.eval(lo)[0].arg().to_degrees();
    std::array::from_fn(|i| {
        let s = sample(t, lo * ratio.powi(i as i32), near);
        near = s.phase;
        s
    })
}

/// Where `f` (continuous along the grid) crosses 0 between `a` and `b`: regula falsi in
/// log ω with the Illinois modification (an end kept twice has its value halved), to 1e-9
/// relative in ω or |f| < 1e-12; the sample there.
fn crossing(t: &HessenbergTransfer<2>, a: Sample, b: Sample, f: impl Fn(&Sample) -> f64) -> Sample {
    let (mut lo, mut hi) = (a, b);
    let (mut flo, mut fhi) = (f(&a), f(&b));
    let mut side = 0_i8;
    for _ in 0..60 {
        let (x0, x1) = (lo.w.ln(), hi.w.ln());
        if x1 - x0 < 1e-9 {
            break;
        }
        let x = if (flo - fhi).abs() > 0.0 {
            (x0 - flo * (x1 - x0) / (fhi - flo)).clamp(x0, x1)
        } else {
            0.5 * (x0 + x1)
        };
        let m = sample(t, x.exp(), lo.phase);
        let fm = f(&m);
        if fm.abs() < 1e-12 {
            return m;
        }
        if fm * flo > 0.0 {
            lo = m;
            flo = fm;
            if side == 1 {
                fhi *= 0.5;
            }
            side = 1;
        } else {
            hi = m;
            fhi = fm;
            if side == -1 {
                flo *= 0.5;
            }
            side = -1;
        }
    }
    sample(t, (lo.w * hi.w).sqrt(), lo.phase)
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
fn largest_position_gain(
    t: &HessenbergTransfer<2>,
    resonances: &[Complex<f64>],
    peak_band_rad_per_s: f64,
) -> f64 {
    let pts = grid(t);
    let pm_level = -180.0 + PHASE_MARGIN_DEG;
    let (mut max_pm, mut max_gm) = (0.0_f64, 0.0_f64);
    for (a, b) in pts.iter().zip(&pts[1..]) {
        for (level, max) in [(pm_level, &mut max_pm), (-180.0, &mut max_gm)] {
            if (a.phase <= level) != (b.phase <= level) {
                let c = crossing(t, *a, *b, |s| s.phase - level);
                *max = max.max(c.g.norm());
            }
            if b.phase <= level {
                *max = max.max(b.g.norm());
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
    // refined between the points around the minimum (golden section in log ω), so that the
    // result does not depend on where the points fall on a resonance.
    let mut best = (f64::INFINITY, 0.0, 0.0, 0.0); // (K, ω below, ω above, phase near)
    for (i, s) in pts.iter().enumerate() {
        if s.w > peak_band_rad_per_s {
            break;
        }
        let k = first_peak_violation(s);
        if k < best.0 {
            let lo = pts[i.saturating_sub(1)].w;
            let hi = pts[(i + 1).min(GRID_POINTS - 1)].w;
            best = (k, lo, hi, s.phase);
        }
    }
    for l in resonances {
        let (w, zeta) = (l.im.abs(), -l.re / l.norm());
        if !(zeta < 0.3 && w > GRID_RANGE.0 && w < GRID_RANGE.1.min(peak_band_rad_per_s)) {
            continue;
        }
        // 17 points across ±4 half-power widths of the resonance.
        let step = (0.5 * zeta).max(1e-4);
        let near = pts[pts.partition_point(|p| p.w < w).min(GRID_POINTS - 1)].phase;
        for j in -8_i32..=8 {
            let x = w * (1.0 + step * f64::from(j));
            let k = first_peak_violation(&sample(t, x, near));
            if k < best.0 {
                best = (k, x * (1.0 - step), x * (1.0 + step), near);
            }
        }
    }
    if best.0.is_finite() {
        let (mut a, mut b) = (best.1.ln(), best.2.ln());
        let near = best.3;
        let at = |x: f64| first_peak_violation(&sample(t, x.exp(), near));
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
        let (mut fc, mut fd) = (at(c), at(d));
        for _ in 0..30 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - r * (b - a);
                fc = at(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + r * (b - a);
                fd = at(d);
            }
        }
        kp = kp.min(best.0.min(fc).min(fd));
    }
    kp
}

/// The smallest positive gain K at which |K G_δ/(1 + K G)| reaches [`PEAK_MAX`] at the
/// frequency of `s` (infinite when it never does): the smallest positive root of
/// K² (|G_δ|² − M²|G|²) − 2M² Re G K − M² = 0, in the form without cancellation.
#[allow(clippy::similar_names)]
fn first_peak_violation(s: &Sample) -> f64 {
    let m2 = PEAK_MAX * PEAK_MAX;
    let a = s.gd.norm_sqr() - m2 * s.g.norm_sqr();
    let bh = m2 * s.g.re; // the quadratic is a K² − 2 bh K − M², negative at K = 0
    let d = bh * bh + a * m2;
    // No positive root when the parabola opens downwards with both roots negative or
    // complex.
    if d >= 0.0 && (a > 0.0 || bh < 0.0) {
        m2 / (d.sqrt() - bh)
    } else {
        f64::INFINITY
    }
}

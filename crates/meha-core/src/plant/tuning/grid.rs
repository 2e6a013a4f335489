//! The frequency grid of the `auto` rule's margin and peak searches and the refinement of its
//! phase crossings (docs/MODEL.md, "Auto gain rule").
//!
//! The unwrapped phase ∠G is what the margins compare with their levels (−135°, −180°), but
//! on most grid points only the comparison is read, never the value. So (issue 16, round
//! four) a grid point keeps its branch (the whole turns the unwrapping added) and a cheap
//! phase estimate ([`approx_arg_deg`], within [`APPROX_ERROR_DEG`]); a comparison or an
//! unwrapping step is decided on the estimate when it lies more than [`DECIDE_MARGIN_DEG`]
//! from the decision's boundary, else on the exact phase (`atan2`), computed as before. The
//! exact phase of a point, where a crossing is refined, is fl(∠G + 360° k) with the branch
//! k the exact unwrapping would have chosen: every decision and every value bitwise those of
//! the grid that evaluated `atan2` on every point (tested).

use super::super::linear::Transfer;
use super::{GRID_POINTS, GRID_RANGE};
use nalgebra::Complex;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Largest error of [`approx_arg_deg`] (deg): the approximation's bound on atan over [0, 1],
/// 1.5e-3 rad = 0.086° (Rajan et al. 2006; the test's sweep of 2·10⁶ directions measures
/// 0.0865°).
pub const APPROX_ERROR_DEG: f64 = 0.09;

/// A decision taken on the phase estimate needs it this far from the boundary (deg): more
/// than ten times [`APPROX_ERROR_DEG`] (an unwrapping step compares two estimates, 2 × 0.09°,
/// and the exact value's round-off is ≈ 360° × 1e-16). Within it (measured: 0.5 % of the
/// comparisons at levels every 5°) the exact phase decides.
pub const DECIDE_MARGIN_DEG: f64 = 1.0;
const _: () = assert!(DECIDE_MARGIN_DEG > 10.0 * APPROX_ERROR_DEG);

/// ∠z (deg) to within [`APPROX_ERROR_DEG`] (NaN for z = 0 or a non-finite z): octant reduction
/// and atan(a) ≈ π/4 a − a (a − 1)(0.2447 + 0.0663 a) on a ∈ [0, 1] (Rajan, Wang, Inkol &
/// Joyal, "Efficient approximations for the arctangent function", IEEE Signal Process. Mag.
/// 23(3), 2006), with `atan2`'s branch: (−180°, 180°], the sign of a zero imaginary part kept.
#[inline]
pub fn approx_arg_deg(z: Complex<f64>) -> f64 {
    let (ax, ay) = (z.re.abs(), z.im.abs());
    let a = ax.min(ay) / ax.max(ay);
    let mut r = FRAC_PI_4 * a - a * (a - 1.0) * (0.2447 + 0.0663 * a);
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if z.re < 0.0 {
        r = PI - r;
    }
    if z.im.is_sign_negative() {
        r = -r;
    }
    r.to_degrees()
}

/// A grid point: the open loop G (θ/e) and the output G_δ (δ/e) per unit position gain, the
/// branch of its unwrapped phase and an estimate of that phase.
#[derive(Debug, Clone, Copy)]
pub(super) struct Point {
    pub w: f64,
    ln_w: f64,
    pub g: Complex<f64>,
    pub gd: Complex<f64>,
    /// Whole turns the unwrapping adds to ∠G (as a float: 360 × this is exact).
    turns: f64,
    /// Estimate of ∠G in (−180°, 180°] (deg), within [`APPROX_ERROR_DEG`].
    raw: f64,
}

impl Point {
    /// The unwrapped phase ∠G (deg), exactly as the `atan2` grid computed it.
    pub fn phase(&self) -> f64 {
        self.g.arg().to_degrees() + 360.0 * self.turns
    }

    /// Whether the unwrapped phase is ≤ `level` (deg): on the estimate when it is decided by
    /// it, else on the exact phase.
    pub fn phase_le(&self, level: f64) -> bool {
        let approx = self.raw + 360.0 * self.turns;
        if approx < level - DECIDE_MARGIN_DEG {
            true
        } else if approx > level + DECIDE_MARGIN_DEG {
            false
        } else {
            self.phase() <= level
        }
    }

    /// The exact sample of this point (for a crossing's refinement).
    pub fn sample(&self) -> Sample {
        Sample {
            w: self.w,
            ln_w: self.ln_w,
            g: self.g,
            phase: self.phase(),
        }
    }
}

/// The grid's frequencies ω_i = ω_lo r^i (rad/s, r = (ω_hi/ω_lo)^(1/80)) and their logarithms:
/// the same for every design, computed once.
fn frequencies() -> &'static [(f64, f64); GRID_POINTS] {
    static GRID: std::sync::OnceLock<[(f64, f64); GRID_POINTS]> = std::sync::OnceLock::new();
    GRID.get_or_init(|| {
        let (lo, hi) = GRID_RANGE;
        let ratio = (hi / lo).powf(1.0 / (GRID_POINTS - 1) as f64);
        std::array::from_fn(|i| {
            let w = lo * ratio.powi(i as i32);
            (w, w.ln())
        })
    })
}

/// Whole turns of the unwrapped phase at a point whose phase estimate is `raw` (in
/// (−180°, 180°]) next to the previous point `p`: round((near − ∠G)/360) as the `atan2` grid
/// takes it, read from the estimates unless they are within the margin of a half turn apart
/// (or not finite), then from the exact values.
fn turns_next_to(p: &Point, raw: f64, g: Complex<f64>) -> f64 {
    // (near − ∠G)/360 = turns(p) + (∠G_p − ∠G)/360.
    let d = p.raw - raw;
    if d.abs() < 180.0 - DECIDE_MARGIN_DEG {
        p.turns
    } else if d > 180.0 + DECIDE_MARGIN_DEG {
        p.turns + 1.0
    } else if d < -180.0 - DECIDE_MARGIN_DEG {
        p.turns - 1.0
    } else {
        ((p.phase() - g.arg().to_degrees()) / 360.0).round()
    }
}

/// The grid of [`GRID_RANGE`] ([`GRID_POINTS`] log-spaced points): the lowest point's phase is
/// taken as it is (there the position loop is an integrator, ∠ ≈ −90°), the others unwrapped
/// along the grid — each next to the previous one's, as `sample` does.
pub(super) fn grid(t: &Transfer<2>) -> [Point; GRID_POINTS] {
    let ws = frequencies();
    // The transfer at every point first, four frequencies at a time (bitwise one at a time,
    // `Transfer::eval4`; issue 16, round eleven).
    let mut h = [[Complex::new(0.0, 0.0); 2]; GRID_POINTS];
    for (hs, w4) in h.chunks_exact_mut(4).zip(ws.chunks_exact(4)) {
        hs.copy_from_slice(&t.eval4([w4[0].0, w4[1].0, w4[2].0, w4[3].0]));
    }
    for i in GRID_POINTS / 4 * 4..GRID_POINTS {
        h[i] = t.eval(ws[i].0);
    }
    let mut prev: Option<Point> = None;
    std::array::from_fn(|i| {
        let (w, ln_w) = ws[i];
        let [g, gd] = h[i];
        let raw = approx_arg_deg(g);
        let turns = match &prev {
            // The first point: near = its own phase, round(0) = 0.
            None => 0.0,
            Some(p) => turns_next_to(p, raw, g),
        };
        let pt = Point {
            w,
            ln_w,
            g,
            gd,
            turns,
            raw,
        };
        prev = Some(pt);
        pt
    })
}

/// The open loop at one frequency with its exact unwrapped phase.
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    pub w: f64,
    /// ln ω, kept so that a refinement takes each point's logarithm once.
    ln_w: f64,
    pub g: Complex<f64>,
    /// ∠G unwrapped (deg).
    pub phase: f64,
}

/// `t` at ω with the phase of its first output unwrapped next to `near` (deg).
fn sample(t: &Transfer<2>, w: f64, near: f64) -> Sample {
    let g = t.eval_first(w);
    let mut phase = g.arg().to_degrees();
    phase += 360.0 * ((near - phase) / 360.0).round();
    Sample {
        w,
        ln_w: w.ln(),
        g,
        phase,
    }
}

/// Where `f` (continuous along the grid) crosses 0 between `a` and `b`: regula falsi in
/// log ω with the Illinois modification (an end kept twice has its value halved), to 1e-9
/// relative in ω or |f| < 1e-12; the sample there.
pub(super) fn crossing(
    t: &Transfer<2>,
    a: Sample,
    b: Sample,
    f: impl Fn(&Sample) -> f64,
) -> Sample {
    let (mut lo, mut hi) = (a, b);
    let (mut flo, mut fhi) = (f(&a), f(&b));
    let mut side = 0_i8;
    for _ in 0..60 {
        let (x0, x1) = (lo.ln_w, hi.ln_w);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Mode;
    use crate::plant::linear::Linear;
    use crate::plant::{Gains, Partner, Plant};

    /// The estimate's error bound: on 2 × 10⁶ directions over the full circle (and the axes,
    /// both signs of zero, radii 1e-300 … 1e300) |approx − atan2| ≤ [`APPROX_ERROR_DEG`];
    /// the published bound of the approximation is 1.5e-3 rad = 0.086°.
    #[test]
    fn approx_arg_is_within_its_bound() {
        let mut worst = 0.0_f64;
        let n = 2_000_000;
        for i in 0..n {
            let th = -PI + 2.0 * PI * (f64::from(i) + 0.5) / f64::from(n);
            for r in [1e-300, 1e-5, 1.0, 3e7, 1e300] {
                let z = Complex::new(r * th.cos(), r * th.sin());
                let e = (approx_arg_deg(z) - z.arg().to_degrees()).abs();
                worst = worst.max(e);
            }
        }
        for z in [
            Complex::new(1.0, 0.0),
            Complex::new(1.0, -0.0),
            Complex::new(-1.0, 0.0),
            Complex::new(-1.0, -0.0),
            Complex::new(0.0, 1.0),
            Complex::new(-0.0, -1.0),
            Complex::new(2.0, 2.0),
            Complex::new(-2.0, -2.0),
        ] {
            worst = worst.max((approx_arg_deg(z) - z.arg().to_degrees()).abs());
        }
        eprintln!("worst error of the phase estimate: {worst:.3e}°");
        assert!(worst <= APPROX_ERROR_DEG, "{worst}");
        assert!(approx_arg_deg(Complex::new(0.0, 0.0)).is_nan());
    }

    /// The grid that evaluated `atan2` on every point, as the rule did before round four.
    fn exact_grid(t: &Transfer<2>) -> [Sample; GRID_POINTS] {
        let (lo, hi) = GRID_RANGE;
        let ratio = (hi / lo).powf(1.0 / (GRID_POINTS - 1) as f64);
        let mut near = t.eval(lo)[0].arg().to_degrees();
        std::array::from_fn(|i| {
            let s = sample(t, lo * ratio.powi(i as i32), near);
            near = s.phase;
            s
        })
    }

    /// Bitwise neutrality: on 200 random designs × 3 modes, at the auto speed gains, each
    /// point's exact phase equals the `atan2` grid's bit for bit (the branch cut at ±180° is
    /// crossed on every design: the phase falls below −180° towards 1e5 rad/s) and every
    /// comparison with the rule's levels, and with levels every 5° from −400° to 40°, comes
    /// out the same.
    #[test]
    fn the_grid_decides_as_the_atan2_grid() {
        let mut fallbacks = 0_usize;
        let mut decisions = 0_usize;
        for (spec, sizing) in crate::plant::linear::tests::random_designs(200, 23) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let Ok(p) = Plant::new(&spec, &sizing, Gains::default(), 5e-5, 0.5) else {
                    continue;
                };
                let g = super::super::auto_gains(&p, partner);
                let unit = Plant {
                    gains: Gains {
                        kp_position: 1.0,
                        ..g
                    },
                    ..p
                };
                let open = Linear::new(&unit, partner).open_loop();
                let (new, old) = (grid(&open), exact_grid(&open));
                for (a, b) in new.iter().zip(&old) {
                    assert_eq!(a.w.to_bits(), b.w.to_bits());
                    assert_eq!(a.phase().to_bits(), b.phase.to_bits(), "{mode:?} ω {}", a.w);
                    for level in (0..=88).map(|j| -400.0 + 5.0 * f64::from(j)) {
                        decisions += 1;
                        if (a.raw + 360.0 * a.turns - level).abs() <= DECIDE_MARGIN_DEG {
                            fallbacks += 1;
                        }
                        assert_eq!(a.phase_le(level), b.phase <= level, "{mode:?} {level}");
                    }
                    for level in [-135.0, -180.0] {
                        assert_eq!(a.phase_le(level), b.phase <= level);
                    }
                    let s = a.sample();
                    assert_eq!(s.phase.to_bits(), b.phase.to_bits());
                    assert_eq!(s.ln_w.to_bits(), b.ln_w.to_bits());
                }
            }
        }
        eprintln!("{fallbacks} of {decisions} comparisons on the exact phase");
    }
}

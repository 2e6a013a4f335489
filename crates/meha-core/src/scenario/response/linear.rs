//! The linear bandwidth (sec. 2.2's criterion on the linearised loop, docs/MODEL.md
//! "Linear model").
//!
//! Issue 16, round four: the same scan and the same refinements as before, with the work no
//! result reads left out — bitwise the same bandwidths (tested against the code before):
//! * on the scan the lag is compared with 45° on an estimate ([`approx_arg_deg`]) where that
//!   decides it (more than [`DECIDE_MARGIN_DEG`] away), and unwrapped by the branch (whole
//!   turns) the estimate gives unless it is within the margin of a half turn: `atan2` only
//!   where the exact lag is needed; the gain is compared as |H|/0.707 < 1 (⟺ its logarithm
//!   < 0);
//! * the gain's refinement evaluates no lag (it returns a frequency, and a lag there only
//!   ever served as the next point's unwrapping reference), the lag's no amplitude;
//! * each point's ln f is taken once.

use super::{
    Deflection, GAIN_LIMIT, LAG_LIMIT_DEG, LINEAR_END_HZ, LINEAR_ROOT_TOLERANCE, LINEAR_START_HZ,
    LinearBandwidth,
};
use crate::plant::tuning::{DECIDE_MARGIN_DEG, approx_arg_deg};
use nalgebra::Complex;
use std::f64::consts::PI;

/// A point of the scan: δ/δ_cmd, its amplitude, the branch of its unwrapped lag and an
/// estimate of −∠H.
#[derive(Debug, Clone, Copy)]
struct Point {
    f: f64,
    ln_f: f64,
    h: Complex<f64>,
    amp: f64,
    /// Whole turns the unwrapping adds to −∠H.
    turns: f64,
    /// Estimate of −∠H in [−180°, 180°) (deg), within the estimate's error.
    raw: f64,
}

impl Point {
    /// The lag (deg) as [`super::linear_point`] computes it next to the previous point's.
    fn lag(&self) -> f64 {
        -self.h.arg().to_degrees() + 360.0 * self.turns
    }

    /// Whether the lag exceeds 45° (⟺ the lag condition (45° − lag)/45° < 0).
    fn lags(&self) -> bool {
        let approx = self.raw + 360.0 * self.turns;
        if approx > LAG_LIMIT_DEG + DECIDE_MARGIN_DEG {
            true
        } else if approx < LAG_LIMIT_DEG - DECIDE_MARGIN_DEG {
            false
        } else {
            LAG_LIMIT_DEG - self.lag() < 0.0
        }
    }

    /// Whether the gain is below 1/√2 (⟺ ln(|H|/0.707) < 0).
    fn falls(&self) -> bool {
        self.amp / GAIN_LIMIT < 1.0
    }
}

/// The scan's frequencies f_i = f_{i−1} × 10^(1/10) from [`LINEAR_START_HZ`] up to
/// [`LINEAR_END_HZ`] (Hz; the product taken as the scan took it) and their logarithms: the
/// same for every design, computed once.
fn frequencies() -> &'static [(f64, f64)] {
    static SCAN: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    SCAN.get_or_init(|| {
        let ratio = 10f64.powf(1.0 / 10.0);
        let mut f = LINEAR_START_HZ;
        let mut v = Vec::new();
        while f <= LINEAR_END_HZ {
            v.push((f, f.ln()));
            f *= ratio;
        }
        v
    })
}

/// The scan's point at (`f`, `ln_f`), its lag unwrapped next to `prev`'s (next to 0 for the
/// first point): round((near − lag)/360) read from the estimates unless they are within the
/// margin of a half turn apart (or not finite), then from the exact values.
fn point<T: Deflection + ?Sized>(t: &T, (f, ln_f): (f64, f64), prev: Option<&Point>) -> Point {
    let h = t.deflection(2.0 * PI * f);
    let raw = -approx_arg_deg(h);
    // (near − lag)/360 = turns(prev) + (raw(prev) − raw)/360.
    let (base, d) = prev.map_or((0.0, -raw), |p| (p.turns, p.raw - raw));
    let turns = if d.abs() < 180.0 - DECIDE_MARGIN_DEG {
        base
    } else if d > 180.0 + DECIDE_MARGIN_DEG {
        base + 1.0
    } else if d < -180.0 - DECIDE_MARGIN_DEG {
        base - 1.0
    } else {
        let near = prev.map_or(0.0, Point::lag);
        ((near + h.arg().to_degrees()) / 360.0).round()
    };
    Point {
        f,
        ln_f,
        h,
        amp: h.norm(),
        turns,
        raw,
    }
}

/// One end of a refinement: ln f, f, the condition's value and (for the lag's) the lag.
#[derive(Debug, Clone, Copy)]
struct End {
    ln_f: f64,
    f: f64,
    value: f64,
    lag: f64,
}

/// Regula falsi (Illinois) in log f between `lo` (condition ≥ 0) and `hi` (< 0) to 1e-9
/// relative or a condition value within [`LINEAR_ROOT_TOLERANCE`] of 0; `eval(f, near)` is
/// the condition and the lag at f, unwrapped next to `near`.
fn refine(mut lo: End, mut hi: End, eval: impl Fn(f64, f64) -> (f64, f64)) -> f64 {
    let mut side = 0_i8;
    for _ in 0..60 {
        let (x0, x1) = (lo.ln_f, hi.ln_f);
        if x1 - x0 < 1e-9 {
            break;
        }
        let x = if lo.value > hi.value {
            (x0 + lo.value * (x1 - x0) / (lo.value - hi.value)).clamp(x0, x1)
        } else {
            0.5 * (x0 + x1)
        };
        let f = x.exp();
        let (value, lag) = eval(f, lo.lag);
        if value.abs() < LINEAR_ROOT_TOLERANCE {
            // At the root to round-off: the bracket may no longer shrink (the next step
            // lands on this end again), so its midpoint would not be the root.
            return f;
        }
        let m = End {
            ln_f: f.ln(),
            f,
            value,
            lag,
        };
        if value >= 0.0 {
            lo = m;
            if side == 1 {
                hi.value *= 0.5;
            }
            side = 1;
        } else {
            hi = m;
            if side == -1 {
                lo.value *= 0.5;
            }
            side = -1;
        }
    }
    (lo.f * hi.f).sqrt()
}

/// The gain condition ln(|H|/0.707) (–).
fn gain_of(amp: f64) -> f64 {
    (amp / GAIN_LIMIT).ln()
}

/// The lag condition (45° − lag)/45° (–).
fn lag_of(lag: f64) -> f64 {
    (LAG_LIMIT_DEG - lag) / LAG_LIMIT_DEG
}

/// The linear bandwidth of the deflection transfer `t` (sec. 2.2's criterion): a scan of
/// 10 points per decade from [`LINEAR_START_HZ`] (lag unwrapped along it) to the first
/// failure of each condition, refined by regula falsi (Illinois) in log f to 1e-9 relative
/// or a condition value within [`LINEAR_ROOT_TOLERANCE`] of 0.
/// A condition that fails at the start reports 0; one that never fails up to
/// [`LINEAR_END_HZ`] reports that frequency.
pub fn linear_bandwidth<T: Deflection + ?Sized>(t: &T) -> LinearBandwidth {
    let scan = frequencies();
    let first = point(t, scan[0], None);
    let gain_end = |p: &Point| End {
        ln_f: p.ln_f,
        f: p.f,
        value: gain_of(p.amp),
        lag: 0.0,
    };
    let lag_end = |p: &Point| {
        let lag = p.lag();
        End {
            ln_f: p.ln_f,
            f: p.f,
            value: lag_of(lag),
            lag,
        }
    };
    let gain_at = |f: f64, _: f64| (gain_of(t.deflection(2.0 * PI * f).norm()), 0.0);
    let lag_at = |f: f64, near: f64| {
        let mut lag = -t.deflection(2.0 * PI * f).arg().to_degrees();
        lag += 360.0 * ((near - lag) / 360.0).round();
        (lag_of(lag), lag)
    };
    let mut gain_hz = first.falls().then_some(0.0);
    let mut phase_hz = first.lags().then_some(0.0);
    let mut prev = first;
    for &fl in &scan[1..] {
        if gain_hz.is_some() && phase_hz.is_some() {
            break;
        }
        let p = point(t, fl, Some(&prev));
        if gain_hz.is_none() && p.falls() {
            gain_hz = Some(refine(gain_end(&prev), gain_end(&p), gain_at));
        }
        if phase_hz.is_none() && p.lags() {
            phase_hz = Some(refine(lag_end(&prev), lag_end(&p), lag_at));
        }
        prev = p;
    }
    let gain_hz = gain_hz.unwrap_or(LINEAR_END_HZ);
    let phase_hz = phase_hz.unwrap_or(LINEAR_END_HZ);
    LinearBandwidth {
        bandwidth_hz: gain_hz.min(phase_hz),
        gain_hz,
        phase_hz,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ResponsePoint, linear_point};
    use super::*;
    use crate::params::Mode;
    use crate::plant::linear::{DeflectionLoop, Linear};
    use crate::plant::{Gains, Partner, Plant};

    /// The linear bandwidth before round four (the scan and refinements on `linear_point`).
    fn reference<T: Deflection + ?Sized>(t: &T) -> LinearBandwidth {
        let ratio = 10f64.powf(1.0 / 10.0);
        let first = linear_point(t, LINEAR_START_HZ, 0.0);
        let gain = |p: &ResponsePoint| (p.amplitude_ratio / GAIN_LIMIT).ln();
        let phase = |p: &ResponsePoint| (LAG_LIMIT_DEG - p.phase_lag_deg) / LAG_LIMIT_DEG;
        let refine = |lo: ResponsePoint, hi: ResponsePoint, g: &dyn Fn(&ResponsePoint) -> f64| {
            let (mut lo, mut hi) = (lo, hi);
            let (mut glo, mut ghi) = (g(&lo), g(&hi));
            let mut side = 0_i8;
            for _ in 0..60 {
                let (x0, x1) = (lo.frequency_hz.ln(), hi.frequency_hz.ln());
                if x1 - x0 < 1e-9 {
                    break;
                }
                let x = if glo > ghi {
                    (x0 + glo * (x1 - x0) / (glo - ghi)).clamp(x0, x1)
                } else {
                    0.5 * (x0 + x1)
                };
                let m = linear_point(t, x.exp(), lo.phase_lag_deg);
                let gm = g(&m);
                if gm.abs() < LINEAR_ROOT_TOLERANCE {
                    // At the root to round-off: the bracket may no longer shrink (the next
                    // step lands on this end again), so its midpoint would not be the root.
                    return m.frequency_hz;
                }
                if gm >= 0.0 {
                    lo = m;
                    glo = gm;
                    if side == 1 {
                        ghi *= 0.5;
                    }
                    side = 1;
                } else {
                    hi = m;
                    ghi = gm;
                    if side == -1 {
                        glo *= 0.5;
                    }
                    side = -1;
                }
            }
            (lo.frequency_hz * hi.frequency_hz).sqrt()
        };
        let mut gain_hz = (gain(&first) < 0.0).then_some(0.0);
        let mut phase_hz = (phase(&first) < 0.0).then_some(0.0);
        let mut prev = first;
        while gain_hz.is_none() || phase_hz.is_none() {
            let f = prev.frequency_hz * ratio;
            if f > LINEAR_END_HZ {
                break;
            }
            let p = linear_point(t, f, prev.phase_lag_deg);
            if gain_hz.is_none() && gain(&p) < 0.0 {
                gain_hz = Some(refine(prev, p, &gain));
            }
            if phase_hz.is_none() && phase(&p) < 0.0 {
                phase_hz = Some(refine(prev, p, &phase));
            }
            prev = p;
        }
        let gain_hz = gain_hz.unwrap_or(LINEAR_END_HZ);
        let phase_hz = phase_hz.unwrap_or(LINEAR_END_HZ);
        LinearBandwidth {
            bandwidth_hz: gain_hz.min(phase_hz),
            gain_hz,
            phase_hz,
        }
    }

    /// Bitwise neutrality: on 150 random designs × 3 modes, at the auto gains (the gain rule's
    /// shared response) and at 3× the position gain with a position integrator (the closed
    /// loop, 8 states), and with the response scaled by 0.5 and 2 (so that the gain condition
    /// fails at the start or late), the bandwidth and both conditions equal the code before
    /// round four (the scan and refinements on `linear_point`) bit for bit.
    #[test]
    fn the_linear_bandwidth_is_bitwise_the_atan2_one() {
        struct Scaled<'a>(&'a DeflectionLoop, f64);
        impl Deflection for Scaled<'_> {
            fn deflection(&self, w: f64) -> Complex<f64> {
                self.0.eval(w) * self.1
            }
        }
        let mut n = 0;
        for (spec, sizing) in crate::plant::linear::tests::random_designs(150, 31) {
            for mode in Mode::ALL {
                let partner = Partner::of(mode);
                let Ok(p) = Plant::new(&spec, &sizing, Gains::default(), 5e-5, 0.5) else {
                    continue;
                };
                let (g, shared) = crate::plant::tuning::auto_rule(&p, partner);
                let hot = Gains {
                    kp_position: 3.0 * g.kp_position,
                    ki_position: 2.0 * g.kp_position,
                    ..g
                };
                let q = Plant { gains: hot, ..p };
                let closed = DeflectionLoop::Closed(Linear::new(&q, partner).closed_loop());
                for l in [&shared, &closed] {
                    for scale in [1.0, 0.5, 2.0] {
                        let s = Scaled(l, scale);
                        let (new, old) = (linear_bandwidth(&s), reference(&s));
                        for (a, b) in [
                            (new.bandwidth_hz, old.bandwidth_hz),
                            (new.gain_hz, old.gain_hz),
                            (new.phase_hz, old.phase_hz),
                        ] {
                            assert_eq!(
                                a.to_bits(),
                                b.to_bits(),
                                "{mode:?} {scale}: {new:?} {old:?}"
                            );
                        }
                        n += 1;
                    }
                }
            }
        }
        assert!(n > 2000, "{n}");
    }
}

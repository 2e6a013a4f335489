//! Unit conversions between the user-facing units of configs (mm, deg, rpm, MPa, g) and SI.
//! Nothing else lives here: every other module works in SI only.

use std::f64::consts::PI;

/// Millimetres → metres.
#[inline]
pub const fn mm(v: f64) -> f64 {
    v * 1e-3
}
/// Metres → millimetres.
#[inline]
pub const fn to_mm(v: f64) -> f64 {
    v * 1e3
}
/// Degrees → radians.
#[inline]
pub fn deg(v: f64) -> f64 {
    v.to_radians()
}
/// Radians → degrees.
#[inline]
pub fn to_deg(v: f64) -> f64 {
    v.to_degrees()
}
/// Revolutions per minute → rad/s.
#[inline]
pub fn rpm(v: f64) -> f64 {
    v * 2.0 * PI / 60.0
}
/// rad/s → revolutions per minute.
#[inline]
pub fn to_rpm(v: f64) -> f64 {
    v * 60.0 / (2.0 * PI)
}
/// Megapascals → pascals.
#[inline]
pub const fn mpa(v: f64) -> f64 {
    v * 1e6
}
/// Grams → kilograms.
#[inline]
pub const fn g(v: f64) -> f64 {
    v * 1e-3
}
/// N/mm → N/m.
#[inline]
pub const fn n_per_mm(v: f64) -> f64 {
    v * 1e3
}
/// Nm/deg → Nm/rad.
#[inline]
pub fn nm_per_deg(v: f64) -> f64 {
    v * 180.0 / PI
}
/// Area of a circle of diameter `d` (m → m²).
#[inline]
pub fn circle_area(d: f64) -> f64 {
    PI / 4.0 * d * d
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn round_trips() {
        // Exact-by-construction conversions; 1e-15 is f64 rounding.
        assert_relative_eq!(to_rpm(rpm(8890.0)), 8890.0, max_relative = 1e-15);
        assert_relative_eq!(to_deg(deg(20.0)), 20.0, max_relative = 1e-15);
        assert_relative_eq!(rpm(8000.0), 837.758, max_relative = 1e-6); // eq. 4-10 prints 837.76
        assert_relative_eq!(circle_area(mm(6.0)), 28.274e-6, max_relative = 1e-4);
    }
}

//! Accumulator sizing over temperature (eqs. 3-32..3-38).

/// Fluid volume of all input-piston chambers V_ip = 2 x_ip,max (2 A_ip) (m³), eq. 3-32
/// (`area_input_side` = 2 A_ip, `stroke` the designed stroke each way).
#[inline]
pub fn input_chambers_volume(area_input_side: f64, stroke: f64) -> f64 {
    2.0 * stroke * area_input_side
}

/// Fluid volume of both output-piston chambers V = 2 A x_max (m³), eq. 3-33.
#[inline]
pub fn output_chambers_volume(area_output: f64, stroke: f64) -> f64 {
    2.0 * area_output * stroke
}

/// Thermal volume change ΔV = α_v V_total ΔT (m³), eq. 3-34 (ΔT = T_0 − T_min for the
/// contraction the accumulator must refill).
#[inline]
pub fn thermal_volume_change(alpha: f64, volume: f64, delta_t: f64) -> f64 {
    alpha * volume * delta_t
}

/// Accumulator stroke x_a,max = s_a ΔV / A_ac (m), eq. 3-35.
#[inline]
pub fn stroke(safety: f64, dv: f64, area: f64) -> f64 {
    safety * dv / area
}

/// Spring pressure P = k (x_a,max + x_a0 + extra) / A_ac (Pa): eq. 3-36 with `extra = 0`,
/// eq. 3-37 with `extra = α_v V (T_max − T_0)/A_ac` (sign corrected, SEED-NOTES) and eq. 3-38
/// with `extra = −α_v V (T_0 − T_min)/A_ac`.
#[inline]
pub fn pressure(spring: f64, area: f64, compression: f64) -> f64 {
    spring * compression / area
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{circle_area, mm};
    use approx::assert_relative_eq;

    #[test]
    fn eqs_4_15_to_4_21() {
        let aip = 2.0 * circle_area(mm(6.0));
        let v_ip = input_chambers_volume(aip, mm(5.0));
        assert_relative_eq!(v_ip, 5.65e-7, max_relative = 2e-3); // eq. 4-15
        let a = circle_area(mm(6.0)) - circle_area(mm(3.0));
        // Eq. 4-16 prints 4.45e-7 (a 10.5 mm stroke); its own formula with 8.5 mm gives
        // 3.61e-7. Both shown; meha uses the formula.
        let v = output_chambers_volume(a, mm(8.5));
        assert_relative_eq!(v, 3.61e-7, max_relative = 2e-3);
        assert_relative_eq!(
            output_chambers_volume(a, mm(10.5)),
            4.45e-7,
            max_relative = 2e-3
        );
        // Eq. 4-17 (with the printed 4.45e-7): 4.6e-8 m³ (2 digits → 1 %).
        let dv = thermal_volume_change(7e-4, 4.45e-7 + 5.65e-7, 65.0);
        assert_relative_eq!(dv, 4.6e-8, max_relative = 1e-2);
        let aac = circle_area(mm(5.0));
        let x = stroke(3.0, dv, aac);
        assert_relative_eq!(x, mm(7.0), max_relative = 1e-2); // eq. 4-18: 7 mm
        let k = 490.0;
        assert_relative_eq!(pressure(k, aac, x + mm(18.0)), 0.62e6, max_relative = 1e-2); // 4-19
        // Eq. 4-20: 0.66 MPa needs (T_max − T_0) = +45 K (sign slip in eq. 3-37).
        let hot = thermal_volume_change(7e-4, 4.45e-7 + 5.65e-7, 45.0) / aac;
        assert_relative_eq!(
            pressure(k, aac, x + mm(18.0) + hot),
            0.66e6,
            max_relative = 1e-2
        );
        // As printed, (T_0 − T_max) = −45 K would give 0.58 MPa, not 0.66.
        assert!(pressure(k, aac, x + mm(18.0) - hot) < 0.6e6);
        // Eq. 4-21: 0.57 MPa.
        let cold = dv / aac;
        assert_relative_eq!(
            pressure(k, aac, x + mm(18.0) - cold),
            0.57e6,
            max_relative = 1e-2
        );
    }
}

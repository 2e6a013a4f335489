//! The thesis's parametric studies: Table 4-3 (ballscrew force and stroke over lead × gear
//! ratio), Table 4-5 (lever length for a target torque, goal function, chosen row), Table 4-6
//! (bypass drop over channel diameter).

use super::{channels, pistons, transmission};
use crate::units::{circle_area, mm};

/// One row of Table 4-3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallscrewRow {
    /// Lead (mm/rev).
    pub lead_mm: f64,
    /// Gear ratio N_b/N_e.
    pub gear_ratio: f64,
    /// Nut force at stall (N), eq. 3-11.
    pub force_n: f64,
    /// Nominal ± nut stroke (mm), eq. 3-13.
    pub stroke_mm: f64,
}

/// Table 4-3 for every (lead, ratio) pair, at motor stall torque `t_stall` and ratio `n`.
pub fn table_4_3(
    leads_mm: &[f64],
    ratios: &[f64],
    t_stall: f64,
    n: f64,
    delta_max: f64,
) -> Vec<BallscrewRow> {
    let mut out = Vec::with_capacity(leads_mm.len() * ratios.len());
    for &lead_mm in leads_mm {
        for &gear_ratio in ratios {
            out.push(BallscrewRow {
                lead_mm,
                gear_ratio,
                force_n: transmission::ballscrew_force(gear_ratio, mm(lead_mm), t_stall),
                stroke_mm: transmission::input_stroke_nominal(
                    n,
                    gear_ratio,
                    delta_max,
                    mm(lead_mm),
                ) * 1e3,
            });
        }
    }
    out
}

/// One row of Table 4-5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeverRow {
    /// Output piston diameter (mm).
    pub piston_mm: f64,
    /// Shaft diameter (mm).
    pub shaft_mm: f64,
    /// Annulus area (mm²).
    pub area_mm2: f64,
    /// Force at ΔP (N).
    pub force_n: f64,
    /// Lever length for the target torque (mm).
    pub lever_mm: f64,
    /// Nominal ± stroke l tan δ (mm).
    pub stroke_mm: f64,
    /// Goal function d_p² x (mm³), eq. 4-9.
    pub goal: f64,
}

/// Table 4-5: for each (piston, shaft) pair, the lever that gives `torque` at pressure `dp`,
/// its stroke and goal function; rows sorted by the goal function (the first is the chosen one).
pub fn table_4_5(pairs_mm: &[(f64, f64)], dp: f64, torque: f64, delta_max: f64) -> Vec<LeverRow> {
    let mut rows: Vec<LeverRow> = pairs_mm
        .iter()
        .map(|&(p, s)| {
            let a = pistons::output_area(mm(p), mm(s));
            let f = pistons::output_force(dp, a);
            let lever = torque / f;
            let x = pistons::output_stroke_nominal(lever, delta_max) * 1e3;
            LeverRow {
                piston_mm: p,
                shaft_mm: s,
                area_mm2: a * 1e6,
                force_n: f,
                lever_mm: lever * 1e3,
                stroke_mm: x,
                goal: pistons::goal_function(p, x),
            }
        })
        .collect();
    rows.sort_by(|a, b| a.goal.total_cmp(&b.goal));
    rows
}

/// Table 4-6: laminar bypass drop (Pa) at flow `q` for each channel diameter (mm).
pub fn table_4_6(diameters_mm: &[f64], viscosity: f64, length: f64, q: f64) -> Vec<(f64, f64)> {
    diameters_mm
        .iter()
        .map(|&d| {
            (
                d,
                channels::laminar_resistance(viscosity, length, mm(d)) * q,
            )
        })
        .collect()
}

/// The piston/shaft pairs of Table 4-5 (mm).
pub const TABLE_4_5_PAIRS: [(f64, f64); 19] = [
    (6.0, 3.0),
    (6.0, 3.5),
    (6.5, 4.0),
    (7.0, 4.5),
    (6.0, 4.0),
    (6.5, 4.5),
    (7.0, 5.0),
    (7.5, 5.5),
    (6.0, 4.5),
    (6.5, 5.0),
    (7.0, 5.5),
    (7.5, 6.0),
    (6.0, 5.0),
    (6.5, 5.5),
    (7.0, 6.0),
    (7.5, 6.5),
    (6.5, 6.0),
    (7.0, 6.5),
    (7.5, 7.0),
];

/// Sec. 4.6's pressure for Table 4-5: 1181 N over two 6 mm pistons (Pa).
pub fn table_4_5_pressure() -> f64 {
    pistons::max_pressure(1181.0, 2.0 * circle_area(mm(6.0)))
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // rows are looked up by the exact literals they were built from
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn table_4_5_every_row_and_the_choice() {
        // (d_p, d_s, A mm², F N, l_l mm, x mm, goal) as printed; 3–5 digits → 0.5 %
        // (the goal function prints 3 digits).
        let printed = [
            (6.0, 3.0, 21.21, 443.20, 23.33, 8.49, 306.0),
            (6.0, 3.5, 18.65, 389.85, 26.52, 9.65, 348.0),
            (6.5, 4.0, 20.62, 430.89, 24.00, 8.73, 369.0),
            (7.0, 4.5, 22.58, 471.93, 21.91, 7.97, 391.0),
            (6.0, 4.0, 15.71, 328.30, 31.50, 11.46, 413.0),
            (6.5, 4.5, 17.28, 361.13, 28.63, 10.42, 440.0),
            (7.0, 5.0, 18.85, 393.96, 26.25, 9.55, 468.0),
            (7.5, 5.5, 20.42, 426.79, 24.23, 8.82, 496.0),
            (6.0, 4.5, 12.37, 258.53, 39.99, 14.56, 524.0),
            (6.5, 5.0, 13.55, 283.16, 36.52, 13.29, 562.0),
            (7.0, 5.5, 14.73, 307.78, 33.60, 12.23, 599.0),
            (7.5, 6.0, 15.90, 332.40, 31.11, 11.32, 637.0),
            (6.0, 5.0, 8.64, 180.56, 57.27, 20.84, 750.0),
            (6.5, 5.5, 9.42, 196.98, 52.49, 19.11, 807.0),
            (7.0, 6.0, 10.21, 213.39, 48.46, 17.64, 864.0),
            (7.5, 6.5, 11.00, 229.81, 44.99, 16.38, 921.0),
            (6.5, 6.0, 4.91, 102.59, 100.79, 36.68, 1550.0),
            (7.0, 6.5, 5.30, 110.80, 93.32, 33.97, 1664.0),
            (7.5, 7.0, 5.69, 119.01, 86.89, 31.62, 1779.0),
        ];
        let rows = table_4_5(
            &TABLE_4_5_PAIRS,
            table_4_5_pressure(),
            10.34,
            20f64.to_radians(),
        );
        for p in printed {
            let r = rows
                .iter()
                .find(|r| r.piston_mm == p.0 && r.shaft_mm == p.1)
                .unwrap();
            assert_relative_eq!(r.area_mm2, p.2, max_relative = 5e-3);
            assert_relative_eq!(r.force_n, p.3, max_relative = 5e-3);
            assert_relative_eq!(r.lever_mm, p.4, max_relative = 5e-3);
            assert_relative_eq!(r.stroke_mm, p.5, max_relative = 5e-3);
            assert_relative_eq!(r.goal, p.6, max_relative = 5e-3);
        }
        // The chosen row minimises the goal function: 6 mm / 3 mm / 23.33 mm.
        assert_eq!((rows[0].piston_mm, rows[0].shaft_mm), (6.0, 3.0));
    }

    #[test]
    fn table_4_3_and_4_6_helpers() {
        let t = table_4_3(
            &[0.5, 1.0, 1.5, 2.0],
            &[2.0, 1.5, 1.0, 0.5],
            0.094,
            110.0,
            20f64.to_radians(),
        );
        assert_eq!(t.len(), 16);
        let proto = t
            .iter()
            .find(|r| r.lead_mm == 1.0 && r.gear_ratio == 2.0)
            .unwrap();
        assert_relative_eq!(proto.force_n, 1181.0, max_relative = 2e-3);
        assert_relative_eq!(proto.stroke_mm, 3.06, max_relative = 2e-3);
        // Force falls with lead and rises with ratio (monotone).
        for w in t.windows(2) {
            if w[0].lead_mm == w[1].lead_mm {
                assert!(w[1].force_n < w[0].force_n);
            }
        }
        let b = table_4_6(&[1.0, 2.0, 3.0], 0.02784, 0.147, 3.79e-6);
        assert!(b[0].1 > b[1].1 && b[1].1 > b[2].1);
        assert_relative_eq!(b[1].1, 39_500.0, max_relative = 1e-2);
    }
}

//! Engineering display units for column names: `power_density_w_per_m3` is shown as
//! "power density" in kW/m³, `max_pressure_pa` in MPa, `mass_kg` in g, a `_rad` angle in
//! degrees. Files keep SI (and the key keeps its unit); only what a person reads is scaled.

use meha_core::params::Mode;

/// How one column is shown: a readable label, the display unit and the factor from the
/// column's (SI or user) unit to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    /// Readable name (`power density`, `RMS error (active-damped)`).
    pub label: String,
    /// Display unit (`kW/m³`, `°`, `MPa`; empty when dimensionless).
    pub unit: &'static str,
    /// Multiply the column's value by this to get the display value.
    pub factor: f64,
}

impl Display {
    /// `label (unit)`, or the label alone when dimensionless.
    pub fn title(&self) -> String {
        if self.unit.is_empty() {
            self.label.clone()
        } else {
            format!("{} ({})", self.label, self.unit)
        }
    }
}

/// Column-name suffix → (display unit, factor), longest suffixes first so that
/// `_m3_per_s` wins over `_s`.
const SUFFIXES: &[(&str, &str, f64)] = &[
    ("_w_per_m3", "kW/m³", 1e-3),
    ("_m3_per_s", "cm³/s", 1e6),
    ("_rad_per_s", "°/s", 180.0 / std::f64::consts::PI),
    ("_deg_per_s", "°/s", 1.0),
    ("_m_per_s", "mm/s", 1e3),
    ("_kg_m2", "g·cm²", 1e7),
    ("_rpm", "rpm", 1.0),
    ("_deg", "°", 1.0),
    ("_rad", "°", 180.0 / std::f64::consts::PI),
    ("_hz", "Hz", 1.0),
    ("_pa", "MPa", 1e-6),
    ("_kg", "g", 1e3),
    ("_m3", "cm³", 1e6),
    ("_mm", "mm", 1.0),
    ("_nm", "N·m", 1.0),
    ("_m", "mm", 1e3),
    ("_s", "ms", 1e3),
    ("_a", "A", 1.0),
    ("_v", "V", 1.0),
    ("_w", "W", 1.0),
    ("_n", "N", 1.0),
    ("_j", "J", 1.0),
    ("_c", "°C", 1.0),
];

/// The display of a column name (an axis key, a sizing output, a metric, a per-mode metric).
pub fn display(name: &str) -> Display {
    let (mode, base) = Mode::ALL
        .iter()
        .find_map(|m| {
            name.strip_prefix(m.column())
                .and_then(|r| r.strip_prefix('_'))
                .map(|r| (Some(m.name()), r))
        })
        .unwrap_or((None, name));
    let (stem, unit, factor) = SUFFIXES
        .iter()
        .find_map(|&(suf, unit, factor)| {
            base.strip_suffix(suf)
                .filter(|s| !s.is_empty())
                .map(|s| (s, unit, factor))
        })
        .unwrap_or((base, "", 1.0));
    let mut label = stem.replace('_', " ");
    for (word, with) in [("rms ", "RMS "), ("ok ", "OK ")] {
        if label.starts_with(word) {
            label = format!("{with}{}", &label[word.len()..]);
        }
    }
    if let Some(m) = mode {
        label = format!("{label} ({m})");
    }
    Display {
        label,
        unit,
        factor,
    }
}

/// `v` rounded to `digits` significant digits (for plot data: a shorter file, no visible
/// change). Non-finite values pass through (callers drop them).
pub fn sig(v: f64, digits: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let e = v.abs().log10().floor() as i32;
    let p = 10f64.powi(digits - 1 - e);
    if p.is_finite() && p > 0.0 {
        let r = (v * p).round() / p;
        if r.is_finite() { r } else { v }
    } else {
        v
    }
}

/// A number for a table cell: up to `digits` significant digits, thousands kept plain
/// (`156.2`, `0.0412`, `12500`), never e-notation within 1e-4..1e9.
pub fn cell(v: f64, digits: i32) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..9).contains(&e) {
        return format!("{:.*e}", (digits - 1).max(0) as usize, v);
    }
    let decimals = (digits - 1 - e).max(0) as usize;
    let s = format!("{:.*}", decimals, sig(v, digits));
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// `1505790` → `1,505,790`.
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_units_for_the_explorers_columns() {
        let d = display("power_density_w_per_m3");
        assert_eq!(
            (d.label.as_str(), d.unit, d.factor),
            ("power density", "kW/m³", 1e-3)
        );
        assert_eq!(display("rms_error_deg").title(), "RMS error (°)");
        assert_eq!(
            display("active_damped_phase_lag_deg").title(),
            "phase lag (active-damped) (°)"
        );
        assert_eq!(display("max_flow_m3_per_s").unit, "cm³/s");
        assert_eq!(display("max_pressure_pa").unit, "MPa");
        assert_eq!(display("mass_kg").unit, "g");
        assert_eq!(display("time_constant_s").unit, "ms");
        assert_eq!(display("lead_mm").title(), "lead (mm)");
        assert_eq!(display("gear_ratio").title(), "gear ratio");
        assert_eq!(display("bandwidth_large_signal_hz").unit, "Hz");
        // compliance_rad: 1 rad is 180/π degrees (exact conversion).
        assert!((display("compliance_rad").factor - 57.29577951308232).abs() < 1e-12);
    }

    #[test]
    fn cells_and_rounding_are_plain_decimals() {
        assert_eq!(cell(156205.08, 4), "156200");
        assert_eq!(cell(156205.08, 6), "156205");
        assert_eq!(cell(0.041234, 3), "0.0412");
        assert_eq!(cell(23.33, 4), "23.33");
        assert_eq!(cell(20.0, 4), "20");
        assert_eq!(cell(1.5e-6, 3), "1.50e-6");
        assert_eq!(sig(0.123456, 3).to_bits(), 0.123_f64.to_bits());
        assert_eq!(sig(98765.0, 2).to_bits(), 99000_f64.to_bits());
        assert!(sig(f64::NAN, 3).is_nan());
    }
}

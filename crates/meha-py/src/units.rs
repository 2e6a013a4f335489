//! `display_unit(name)`: the engineering display unit of a column name, the same as the
//! CLI's report.html and pareto.svg use (for `Exploration.plot()` and `_repr_html_`).

use pyo3::prelude::*;

/// `(label, unit, factor)` for a column name: multiply the column's value by `factor` to
/// show it in `unit` (`power_density_w_per_m3` → `("power density", "kW/m³", 0.001)`).
#[pyfunction]
pub fn display_unit(name: &str) -> (String, &'static str, f64) {
    let d = meha_explore::units::display(name);
    (d.label, d.unit, d.factor)
}

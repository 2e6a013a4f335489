//! How designs are judged: `[objectives]` (`output = "max" | "min"`) and `[[constraint]]`
//! (`output`, `min`, `max`, inclusive). Every output name is checked against the file's
//! [`Layout`] (its modes and operating conditions).

use super::source::{Source, entries, hint};
use crate::error::ConfigError;
use crate::layout::Layout;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Whether an objective is to be minimised or maximised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Smaller is better.
    Min,
    /// Larger is better.
    Max,
}

impl Direction {
    /// `"min"` or `"max"`.
    pub const fn name(self) -> &'static str {
        match self {
            Direction::Min => "min",
            Direction::Max => "max",
        }
    }
}

/// One objective: an output name (see [`crate::outputs`]) and its direction.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Objective {
    /// Output name with unit (`power_density_w_per_m3`); also its CSV column.
    pub name: String,
    /// Direction.
    pub direction: Direction,
}

/// A bound on an output, inclusive: `min <= value <= max`. A bound on a headline (a
/// worst-mode metric, or with operating conditions any output over them) applies in every
/// simulated mode at every condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Output name (see [`crate::outputs`]).
    pub output: String,
    /// Lower bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
}

/// The objectives of a file without `[objectives]`: power density against tracking error.
pub fn default_objectives() -> Vec<Objective> {
    vec![
        Objective {
            name: "power_density_w_per_m3".into(),
            direction: Direction::Max,
        },
        Objective {
            name: "rms_error_deg".into(),
            direction: Direction::Min,
        },
    ]
}

/// The cavitation criterion (issue 15), in every simulated mode: `input_min_pressure_pa >=`
/// [`meha_core::scenario::metrics::GAS_RELEASE_PRESSURE_PA`] (0: the input chambers stay above
/// ambient, where the oil would release its dissolved air; docs/MODEL.md).
pub fn cavitation_criterion() -> Constraint {
    Constraint {
        output: "input_min_pressure_pa".into(),
        min: Some(meha_core::scenario::metrics::GAS_RELEASE_PRESSURE_PA),
        max: None,
    }
}

/// The thesis's bandwidth criterion (sec. 2.1) at the required frequency, in every simulated
/// mode: `amplitude_ratio >= 0.707`, `phase_lag_deg <= 45`.
pub fn bandwidth_criterion() -> [Constraint; 2] {
    [
        Constraint {
            output: "amplitude_ratio".into(),
            min: Some(0.707),
            max: None,
        },
        Constraint {
            output: "phase_lag_deg".into(),
            min: None,
            max: Some(45.0),
        },
    ]
}

/// Check that `name` is an output of `layout`.
fn output_name(
    src: &Source<'_>,
    at: usize,
    key: &str,
    name: &str,
    layout: &Layout,
    shown: Option<String>,
) -> Result<(), ConfigError> {
    if layout.resolve(name).is_some() {
        return Ok(());
    }
    let rest = if name.contains(crate::layout::REST_PEAK_PRESSURE) && !layout.rest() {
        "; the rest-start pressure needs [simulation] rest_start = true"
    } else {
        ""
    };
    Err(src.err(
        at,
        key,
        shown,
        format!(
            "unknown output{}{rest} (outputs: {}; see docs/MODEL.md)",
            hint(name, layout.names().iter().map(String::as_str)),
            layout.short()
        ),
    ))
}

/// `[objectives]`, in file order (at least one).
pub(crate) fn objectives(
    src: &Source<'_>,
    table: &DeTable<'_>,
    at: usize,
    layout: &Layout,
) -> Result<Vec<Objective>, ConfigError> {
    let mut out = Vec::new();
    for (key, value) in entries(table) {
        let name = key.get_ref().as_ref();
        let kat = key.span().start;
        let full = format!("[objectives] {name}");
        output_name(src, kat, &full, name, layout, None)?;
        let direction = match value.get_ref() {
            DeValue::String(s) if s.as_ref() == "max" => Direction::Max,
            DeValue::String(s) if s.as_ref() == "min" => Direction::Min,
            _ => {
                return Err(src.err(
                    kat,
                    full,
                    Some(src.shown(value.span())),
                    "expected \"max\" or \"min\"",
                ));
            }
        };
        out.push(Objective {
            name: name.to_owned(),
            direction,
        });
    }
    if out.is_empty() {
        return Err(src.err(
            at,
            "[objectives]",
            None,
            "at least one objective is needed (e.g. power_density_w_per_m3 = \"max\")",
        ));
    }
    Ok(out)
}

/// One `[[constraint]]` table.
pub(crate) fn constraint(
    src: &Source<'_>,
    item: &Spanned<DeValue<'_>>,
    layout: &Layout,
) -> Result<Constraint, ConfigError> {
    let at = item.span().start;
    let DeValue::Table(t) = item.get_ref() else {
        return Err(src.err(
            at,
            "[[constraint]]",
            None,
            "each constraint is a table with `output` and `min` and/or `max`",
        ));
    };
    let t = src.table("[[constraint]]", t, &["output", "min", "max"])?;
    let Some(output) = t.string("output")? else {
        return Err(src.err(
            at,
            "[[constraint]]",
            None,
            "a constraint needs `output` (the name of an output)",
        ));
    };
    if let Some((k, v)) = t.get("output") {
        let shown = Some(src.shown(v.span()));
        output_name(
            src,
            k.span().start,
            &t.key("output"),
            &output,
            layout,
            shown,
        )?;
    }
    let min = t.finite("min", "a number")?;
    let max = t.finite("max", "a number")?;
    let key = format!("[[constraint]] output = {output}");
    match (min, max) {
        (None, None) => Err(src.err(at, key, None, "a constraint needs `min` and/or `max`")),
        (Some(lo), Some(hi)) if lo > hi => Err(src.err(
            at,
            key,
            Some(format!("min {lo}, max {hi}")),
            "min is above max: no design can pass",
        )),
        _ => Ok(Constraint { output, min, max }),
    }
}

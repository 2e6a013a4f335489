//! The sections that are not parameters of the design: `[grid]` (`name`, `description`,
//! `bandwidth_criterion`, `cavitation_criterion`), `[controller]`, `[simulation]` (`dt_s`,
//! `duration_s`, `modes`, `bandwidth`, `rest_start`) and `[output]` (`directory`, `designs_csv`).

use super::source::{Source, hint};
use crate::error::ConfigError;
use meha_core::params::{Controller, GainRule, Mode, Simulation};
use std::path::PathBuf;
use toml::de::{DeTable, DeValue};

/// The `[grid]` section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GridSection {
    /// Name (default: the file stem); names the default output directory.
    pub name: Option<String>,
    /// Free text.
    pub description: String,
    /// Whether the thesis's bandwidth criterion is a constraint (default true).
    pub bandwidth_criterion: bool,
    /// Whether the cavitation criterion is a constraint (default true).
    pub cavitation_criterion: bool,
}

/// The `[output]` section.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputConfig {
    /// Output directory (default `meha-out/<grid name>/`; `--out` overrides).
    pub directory: Option<PathBuf>,
    /// Whether `designs.csv` (every design) is written (default true; `--pareto-only`
    /// turns it off).
    pub designs_csv: bool,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            directory: None,
            designs_csv: true,
        }
    }
}

/// `[grid]`.
pub(crate) fn grid(src: &Source<'_>, table: &DeTable<'_>) -> Result<GridSection, ConfigError> {
    let t = src.table(
        "[grid]",
        table,
        &[
            "name",
            "description",
            "bandwidth_criterion",
            "cavitation_criterion",
        ],
    )?;
    let name = t.string("name")?;
    if let Some(s) = &name
        && (s.is_empty() || s.contains(['/', '\\']) || s.starts_with('.'))
    {
        return Err(t.err(
            "name",
            "a grid name must be non-empty, not start with `.` and contain no `/` (it names \
             the output directory)",
        ));
    }
    Ok(GridSection {
        name,
        description: t.string("description")?.unwrap_or_default(),
        bandwidth_criterion: t.boolean("bandwidth_criterion")?.unwrap_or(true),
        cavitation_criterion: t.boolean("cavitation_criterion")?.unwrap_or(true),
    })
}

/// `[output]`.
pub(crate) fn output(src: &Source<'_>, table: &DeTable<'_>) -> Result<OutputConfig, ConfigError> {
    let t = src.table("[output]", table, &["directory", "designs_csv"])?;
    let directory = t.string("directory")?;
    if directory.as_deref() == Some("") {
        return Err(t.err("directory", "must not be empty"));
    }
    Ok(OutputConfig {
        directory: directory.map(PathBuf::from),
        designs_csv: t.boolean("designs_csv")?.unwrap_or(true),
    })
}

/// `[controller]`: `gains = "auto" | "explicit"` and the explicit gains (each >= 0).
pub(crate) fn controller(src: &Source<'_>, table: &DeTable<'_>) -> Result<Controller, ConfigError> {
    const GAINS: [&str; 4] = [
        "kp_position_per_s",
        "ki_position_per_s2",
        "kp_speed_v_s_per_rad",
        "ki_speed_v_per_rad",
    ];
    let mut keys = vec!["gains"];
    keys.extend(GAINS);
    let t = src.table("[controller]", table, &keys)?;
    let mut c = Controller::default();
    if let Some(s) = t.string("gains")? {
        c.gains = Some(match s.as_str() {
            "auto" => GainRule::Auto,
            "explicit" => GainRule::Explicit,
            _ => return Err(t.err("gains", "expected \"auto\" or \"explicit\"")),
        });
    }
    for key in GAINS {
        let Some(x) = t.finite(key, "a number")? else {
            continue;
        };
        if x < 0.0 {
            return Err(t.err(key, "a gain must be >= 0"));
        }
        *match key {
            "kp_position_per_s" => &mut c.kp_position_per_s,
            "ki_position_per_s2" => &mut c.ki_position_per_s2,
            "kp_speed_v_s_per_rad" => &mut c.kp_speed_v_s_per_rad,
            _ => &mut c.ki_speed_v_per_rad,
        } = Some(x);
    }
    Ok(c)
}

/// `[simulation]`: `dt_s`, `duration_s` in (0, 10000], `modes` (at least one, no repeats),
/// `bandwidth` (search the small- and large-signal bandwidths, default true) and
/// `rest_start` (the explorer's: also run every mode from rest and report the rest-start
/// pressure, docs/MODEL.md "History of the pressures"; default false).
pub(crate) fn simulation(
    src: &Source<'_>,
    table: &DeTable<'_>,
) -> Result<(Simulation, bool), ConfigError> {
    let t = src.table(
        "[simulation]",
        table,
        &["dt_s", "duration_s", "modes", "bandwidth", "rest_start"],
    )?;
    let rest_start = t.boolean("rest_start")?.unwrap_or(false);
    let mut sim = Simulation::default();
    if let Some(b) = t.boolean("bandwidth")? {
        sim.bandwidth = b;
    }
    for (key, slot) in [("dt_s", &mut sim.dt_s), ("duration_s", &mut sim.duration_s)] {
        if let Some(x) = t.finite(key, "a number")? {
            if !(x > 0.0 && x <= 1e4) {
                return Err(t.err(key, "outside the allowed range (0, 10000]"));
            }
            *slot = Some(x);
        }
    }
    let Some((_, value)) = t.get("modes") else {
        return Ok((sim, rest_start));
    };
    let names: Vec<&str> = Mode::ALL.iter().map(|m| m.name()).collect();
    let allowed = names.join(", ");
    let full = t.key("modes");
    let DeValue::Array(items) = value.get_ref() else {
        return Err(t.err("modes", format!("expected a list of modes ({allowed})")));
    };
    if items.is_empty() {
        return Err(t.err("modes", format!("at least one mode is needed ({allowed})")));
    }
    let mut modes = Vec::new();
    for item in items {
        let at = item.span().start;
        let shown = Some(src.shown(item.span()));
        let DeValue::String(s) = item.get_ref() else {
            return Err(src.err(at, full, shown, format!("expected a mode name ({allowed})")));
        };
        let Some(m) = Mode::parse(s) else {
            return Err(src.err(
                at,
                full,
                shown,
                format!(
                    "unknown mode{} (modes: {allowed})",
                    hint(s, names.iter().copied())
                ),
            ));
        };
        if modes.contains(&m) {
            return Err(src.err(at, full, shown, "a mode is listed twice"));
        }
        modes.push(m);
    }
    sim.modes = modes;
    Ok((sim, rest_start))
}

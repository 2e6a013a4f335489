//! Simulation settings (config section `[simulation]`) and the redundancy modes.

use serde::{Deserialize, Serialize};

/// How many MEHAs drive the lever and in which state (sec. 3.12, 5.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// One MEHA alone against the load.
    Single,
    /// Two identical MEHAs summed on one lever (eq. 3-58).
    ActiveActive,
    /// One active MEHA driving the load and a second whose bypass is open (eqs. 3-59..3-61).
    ActiveDamped,
}

impl Mode {
    /// Every mode.
    pub const ALL: [Mode; 3] = [Mode::Single, Mode::ActiveActive, Mode::ActiveDamped];

    /// The config / CSV name (`active-active`).
    pub const fn name(self) -> &'static str {
        match self {
            Mode::Single => "single",
            Mode::ActiveActive => "active-active",
            Mode::ActiveDamped => "active-damped",
        }
    }

    /// The CSV column prefix (`active_active`).
    pub const fn column(self) -> &'static str {
        match self {
            Mode::Single => "single",
            Mode::ActiveActive => "active_active",
            Mode::ActiveDamped => "active_damped",
        }
    }

    /// Parse a config name.
    pub fn parse(s: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.name() == s)
    }
}

/// Simulation settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Simulation {
    /// Fixed integration step (s, default: chosen per design, see docs/MODEL.md).
    pub dt_s: Option<f64>,
    /// Simulated duration of a sine run (s, default: transient + whole periods, see docs/MODEL.md).
    pub duration_s: Option<f64>,
    /// Modes a design is simulated in (default `["active-active", "active-damped"]`); the
    /// design is scored on its worst mode.
    pub modes: Vec<Mode>,
    /// Search the small- and large-signal bandwidths of every simulated design (default
    /// true; `scenario::response`). The linear bandwidth is always computed.
    pub bandwidth: bool,
}

impl Default for Simulation {
    fn default() -> Self {
        Self {
            dt_s: None,
            duration_s: None,
            modes: vec![Mode::ActiveActive, Mode::ActiveDamped],
            bandwidth: true,
        }
    }
}

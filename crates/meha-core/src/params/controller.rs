//! The cascade controller's settings (config section `[controller]`, Fig. 3-10).

use serde::{Deserialize, Serialize};

/// How the controller gains are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GainRule {
    /// Derive the gains of every design and mode from its linearised plant
    /// (`meha_core::plant::tuning::auto_gains`, docs/MODEL.md): the speed PI from the
    /// two-inertia model (motor against the lever on the fluid spring, poles on the circle
    /// of the lever's antiresonance), then the largest position gain with phase margin
    /// ≥ 45°, gain margin ≥ 6 dB and closed-loop output peak ≤ 1.3.
    #[default]
    Auto,
    /// Use the gains given explicitly in this section.
    Explicit,
}

/// Controller settings. Either `gains = "auto"` (default) or the three explicit gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Controller {
    /// `"auto"` or `"explicit"` (default: auto, or explicit when any gain key is given).
    pub gains: Option<GainRule>,
    /// Position-loop proportional gain on motor angle (1/s, default: auto).
    pub kp_position_per_s: Option<f64>,
    /// Position-loop integral gain (1/s², default 0).
    pub ki_position_per_s2: Option<f64>,
    /// Speed-loop proportional gain (V·s/rad, default: auto).
    pub kp_speed_v_s_per_rad: Option<f64>,
    /// Speed-loop integral gain (V/rad, default: auto).
    pub ki_speed_v_per_rad: Option<f64>,
}

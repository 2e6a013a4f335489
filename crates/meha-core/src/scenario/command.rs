//! Commands: step, sine and a user series, at the output (deg) or at the motor (encoder
//! increments, 3000 per revolution, sec. 6.1).

use serde::{Deserialize, Serialize};

/// Where a command is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CommandUnit {
    /// Deflection at the output (deg); mapped to the motor angle by the exact lever geometry
    /// and volume continuity, θ = x(δ) A / (2A_ip L/(2π Gr)).
    #[default]
    Deg,
    /// Motor encoder increments (3000 per motor revolution, sec. 6.1).
    Increments,
}

/// How a sine run starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SineStart {
    /// The command is A cos(2πft): it starts at its crest with the plant at rest there,
    /// holding the crest's quasi-steady lever torque (K − J ω²) δ by pressure, the low side at
    /// the accumulator pressure. Shortest transient (the explorer's `tracking`).
    #[default]
    Crest,
    /// The command is A sin(2πft) from neutral with the plant at rest (the thesis's runs).
    Rest,
}

/// A scenario: what is commanded and for how long.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scenario {
    /// A step of `amplitude` at `at_s` (s) from neutral; simulated for `duration_s`
    /// (s, default `at_s` + 0.5 s).
    Step {
        /// Step size (deg or increments).
        amplitude: f64,
        /// Unit of `amplitude`.
        unit: CommandUnit,
        /// Step time (s, default 0).
        at_s: f64,
        /// Simulated duration (s).
        duration_s: Option<f64>,
    },
    /// A sine of `amplitude` at `frequency_hz`; scored over whole periods after the transient
    /// (docs/MODEL.md); `duration_s` default: transient + one period.
    Sine {
        /// Amplitude (deg or increments).
        amplitude: f64,
        /// Unit of `amplitude`.
        unit: CommandUnit,
        /// Frequency (Hz).
        frequency_hz: f64,
        /// Simulated duration (s).
        duration_s: Option<f64>,
        /// Crest (default) or rest start.
        start: SineStart,
    },
    /// A user series: command `values` at times `t_s` (s, strictly increasing), linearly
    /// interpolated and held after the last sample; simulated until the last time.
    Series {
        /// Sample times (s).
        t_s: Vec<f64>,
        /// Command samples (deg or increments).
        values: Vec<f64>,
        /// Unit of `values`.
        unit: CommandUnit,
    },
}

impl Scenario {
    /// The unit of the command.
    pub fn unit(&self) -> CommandUnit {
        match self {
            Scenario::Step { unit, .. }
            | Scenario::Sine { unit, .. }
            | Scenario::Series { unit, .. } => *unit,
        }
    }
}

/// Linear interpolation in a series at time `t` with a moving cursor (amortised O(1)).
#[inline]
pub fn interpolate(t_s: &[f64], values: &[f64], cursor: &mut usize, t: f64) -> f64 {
    while *cursor + 1 < t_s.len() && t_s[*cursor + 1] <= t {
        *cursor += 1;
    }
    let i = *cursor;
    if i + 1 >= t_s.len() || t <= t_s[0] {
        return if t <= t_s[0] { values[0] } else { values[i] };
    }
    let w = (t - t_s[i]) / (t_s[i + 1] - t_s[i]);
    values[i] + w * (values[i + 1] - values[i])
}

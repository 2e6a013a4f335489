//! The outputs of a design: the names objectives, constraints and CSV columns use, and where
//! each value comes from. Adding an output is one line: a sizing quantity in
//! [`SIZING_OUTPUTS`], or a tracking metric (then written per mode and scored on the worst
//! mode) in [`METRICS`]; the CSV columns, the name checks of the file format and the
//! Python columns follow from these two tables.
//!
//! Names:
//! * a sizing quantity, SI, unit in the name ([`SIZING_OUTPUTS`]: `mass_kg`,
//!   `power_density_w_per_m3`, `stall_torque_nm`, `bandwidth_hz`, …);
//! * a tracking metric of the ±amplitude / f closed-loop run, scored on the **worst** mode
//!   ([`METRICS`]: `rms_error_deg`, `phase_lag_deg`, `amplitude_ratio`, …; "worst" is the
//!   [`Worst`] end of each metric);
//! * the same metric in one mode, prefixed by the mode's column name
//!   (`active_damped_rms_error_deg`).

use meha_core::params::Mode;
use meha_core::scenario::Metrics;
use meha_core::sizing::Sizing;

/// Accessor of one sizing output.
pub type SizingGetter = fn(&Sizing) -> f64;
/// Accessor of one metric.
pub type MetricGetter = fn(&Metrics) -> Option<f64>;

macro_rules! sizing_outputs {
    ($($f:ident),* $(,)?) => {
        /// The sizing quantities written to the CSV and usable as objectives and constraints
        /// (SI, the unit in the name; the same values as `meha-explore size --json`), in
        /// column order. One line per output: the field of [`Sizing`] is the name.
        pub const SIZING_OUTPUTS: &[(&str, SizingGetter)] = &[
            $( (stringify!($f), |s: &Sizing| s.$f), )*
        ];
    };
}

sizing_outputs![
    power_density_w_per_m3,
    peak_power_w,
    mass_kg,
    volume_m3,
    length_m,
    width_m,
    height_m,
    stall_torque_nm,
    stall_torque_min_nm,
    required_torque_nm,
    reduction_ratio_nominal,
    reduction_ratio_min,
    bandwidth_hz,
    time_constant_s,
    no_load_speed_rad_per_s,
    max_pressure_pa,
    peak_static_pressure_pa,
    output_force_n,
    ballscrew_force_n,
    holding_current_a,
    max_flow_m3_per_s,
    max_output_speed_m_per_s,
    channel_drop_pa,
    bypass_drop_pa,
    accumulator_pressure_pa,
    compliance_rad,
    lever_stress_pa,
    hoop_stress_pa,
    gear_bending_stress_pa,
    input_stroke_m,
    output_stroke_m,
    inertia_transmission_kg_m2,
];

/// Which end of a metric is the bad one (for worst-mode scoring).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Worst {
    /// The largest value over the modes is the worst.
    Largest,
    /// The smallest value is the worst.
    Smallest,
}

impl Worst {
    /// The worse of `a` and `b`.
    #[inline]
    pub fn pick(self, a: f64, b: f64) -> f64 {
        match self {
            Worst::Largest => a.max(b),
            Worst::Smallest => a.min(b),
        }
    }
}

/// The tracking metrics written per mode and scored on the worst mode, in column order. One
/// line per metric: name, accessor, which end is worst.
pub const METRICS: &[(&str, MetricGetter, Worst)] = &[
    ("amplitude_ratio", |m| m.amplitude_ratio, Worst::Smallest),
    ("phase_lag_deg", |m| m.phase_lag_deg, Worst::Largest),
    ("rms_error_deg", |m| Some(m.rms_error_deg), Worst::Largest),
    ("max_error_deg", |m| Some(m.max_error_deg), Worst::Largest),
    ("peak_current_a", |m| Some(m.peak_current_a), Worst::Largest),
    ("peak_voltage_v", |m| Some(m.peak_voltage_v), Worst::Largest),
    (
        "saturated_fraction",
        |m| Some(m.saturated_fraction),
        Worst::Largest,
    ),
    (
        "peak_pressure_pa",
        |m| Some(m.peak_pressure_pa),
        Worst::Largest,
    ),
    (
        "min_pressure_pa",
        |m| Some(m.min_pressure_pa),
        Worst::Smallest,
    ),
    (
        "input_peak_pressure_pa",
        |m| Some(m.input_peak_pressure_pa),
        Worst::Largest,
    ),
    (
        "input_min_pressure_pa",
        |m| Some(m.input_min_pressure_pa),
        Worst::Smallest,
    ),
    (
        "energy_per_period_j",
        |m| m.energy_per_period_j,
        Worst::Largest,
    ),
    // Issue 11: bandwidths (`meha_core::scenario::response`; the nonlinear two only with
    // `[simulation] bandwidth = true`) and the gains the run used. The headline of a gain is
    // the smallest over the modes (the slowest loop).
    (
        "bandwidth_linear_hz",
        |m| m.bandwidth_linear_hz,
        Worst::Smallest,
    ),
    (
        "bandwidth_small_signal_hz",
        |m| m.bandwidth_small_signal_hz,
        Worst::Smallest,
    ),
    (
        "bandwidth_large_signal_hz",
        |m| m.bandwidth_large_signal_hz,
        Worst::Smallest,
    ),
    ("tracking_margin", |m| m.tracking_margin, Worst::Smallest),
    (
        "kp_position_per_s",
        |m| Some(m.kp_position_per_s),
        Worst::Smallest,
    ),
    (
        "kp_speed_v_s_per_rad",
        |m| Some(m.kp_speed_v_s_per_rad),
        Worst::Smallest,
    ),
    (
        "ki_speed_v_per_rad",
        |m| Some(m.ki_speed_v_per_rad),
        Worst::Smallest,
    ),
];

/// The name of metric `METRICS[i]` in `mode` (`active_damped_rms_error_deg`).
pub fn mode_metric_name(mode: Mode, i: usize) -> String {
    format!("{}_{}", mode.column(), METRICS[i].0)
}

/// Every output name valid for these modes, in CSV column order: sizing outputs, worst-mode
/// metrics, per-mode metrics.
pub fn output_names(modes: &[Mode]) -> Vec<String> {
    let mut v: Vec<String> = SIZING_OUTPUTS
        .iter()
        .map(|(n, _)| (*n).to_owned())
        .collect();
    v.extend(METRICS.iter().map(|(n, _, _)| (*n).to_owned()));
    for &m in modes {
        v.extend((0..METRICS.len()).map(|i| mode_metric_name(m, i)));
    }
    v
}

/// A readable summary of [`output_names`] for error messages.
pub fn output_names_short(modes: &[Mode]) -> String {
    let mut s: Vec<&str> = SIZING_OUTPUTS.iter().map(|(n, _)| *n).collect();
    s.extend(METRICS.iter().map(|(n, _, _)| *n));
    let prefixes: Vec<String> = modes.iter().map(|m| format!("{}_", m.column())).collect();
    format!(
        "{}, and a metric prefixed by a mode ({})",
        s.join(", "),
        prefixes.join(", ")
    )
}

/// Where an output's value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputRef {
    /// `SIZING_OUTPUTS[i]`.
    Sizing(usize),
    /// `METRICS[i]`, worst over the modes.
    Worst(usize),
    /// `METRICS[i]` in the `m`-th simulated mode: `Mode(m, i)`. With operating conditions
    /// `m` is a slot, `condition × modes + mode` ([`crate::layout`]).
    Mode(usize, usize),
    /// `SIZING_OUTPUTS[i]` at the `c`-th operating condition: `SizingAt(c, i)`.
    SizingAt(usize, usize),
    /// A metric, worst over the slots `first`, `first + step`, … (`count` of them): one
    /// condition's modes, or one mode's conditions ([`crate::layout`]).
    Among {
        /// First slot.
        first: usize,
        /// Distance between slots.
        step: usize,
        /// Number of slots.
        count: usize,
        /// The metric (a [`METRICS`] index, or the rest-start pressure after them).
        metric: usize,
    },
}

impl OutputRef {
    /// Resolve an output name for the given modes (`None`: not an output).
    pub fn resolve(name: &str, modes: &[Mode]) -> Option<OutputRef> {
        if let Some(i) = SIZING_OUTPUTS.iter().position(|(n, _)| *n == name) {
            return Some(OutputRef::Sizing(i));
        }
        if let Some(i) = METRICS.iter().position(|(n, _, _)| *n == name) {
            return Some(OutputRef::Worst(i));
        }
        for (mi, m) in modes.iter().enumerate() {
            if let Some(rest) = name
                .strip_prefix(m.column())
                .and_then(|r| r.strip_prefix('_'))
                && let Some(i) = METRICS.iter().position(|(n, _, _)| *n == rest)
            {
                return Some(OutputRef::Mode(mi, i));
            }
        }
        None
    }

    /// Whether the output is a sizing quantity (known before any simulation).
    pub fn is_sizing(self) -> bool {
        matches!(self, OutputRef::Sizing(_) | OutputRef::SizingAt(..))
    }

    /// Every output of a row without operating conditions, in CSV column order (after the
    /// design's own columns); [`crate::layout::Layout::refs`] in general.
    pub fn all(n_modes: usize) -> impl Iterator<Item = OutputRef> {
        (0..SIZING_OUTPUTS.len())
            .map(OutputRef::Sizing)
            .chain((0..METRICS.len()).map(OutputRef::Worst))
            .chain(
                (0..n_modes).flat_map(|m| (0..METRICS.len()).map(move |i| OutputRef::Mode(m, i))),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_resolves_to_its_column_and_back() {
        // The property adding an output relies on: the name list, the resolver and the
        // column order agree for every output of every mode set.
        for modes in [&Mode::ALL[..], &[Mode::ActiveDamped][..]] {
            let names = output_names(modes);
            let refs: Vec<OutputRef> = OutputRef::all(modes.len()).collect();
            assert_eq!(names.len(), refs.len());
            for (n, r) in names.iter().zip(refs) {
                assert_eq!(OutputRef::resolve(n, modes), Some(r), "{n}");
            }
        }
        assert_eq!(
            OutputRef::resolve("single_rms_error_deg", &[Mode::ActiveActive]),
            None
        );
        assert_eq!(OutputRef::resolve("power_density", &Mode::ALL), None);
    }
}

//! The outputs of one file: every output name, in column order, and where each value is
//! found in a [`Row`](crate::evaluate::Row) — for its modes, its operating conditions
//! (`[conditions]`) and the rest-start pressure (`[simulation] rest_start`).
//!
//! A row holds one tracking run per **slot**: condition-major, `slot = c × modes + m`
//! (without `[conditions]` one implicit condition, so slot = mode, as before conditions
//! existed). Names, in column order:
//! * the sizing quantities of [`SIZING_OUTPUTS`] — with conditions the **worst over the
//!   conditions** ([`sizing_worst`]);
//! * every metric, worst over every slot (`rms_error_deg`);
//! * every metric per mode (`active_damped_rms_error_deg`) — with conditions the worst over
//!   the conditions in that mode;
//! * with conditions, per condition `c`: its sizing (`c_channel_drop_pa`), its metrics worst
//!   over the modes (`c_rms_error_deg`) and per mode (`c_active_damped_rms_error_deg`).
//!
//! Without conditions and rest start the names and their order are exactly
//! [`output_names`](crate::outputs::output_names) (tested). A constraint on a name that
//! covers several values (a headline) holds for each of them: [`Layout::atoms`].

use crate::outputs::{METRICS, OutputRef, SIZING_OUTPUTS, Worst};
use meha_core::params::Mode;
use std::collections::HashMap;

/// The rest-start pressure metric (`[simulation] rest_start = true`): the highest chamber
/// pressure of a whole run started from rest (docs/MODEL.md "History of the pressures").
pub const REST_PEAK_PRESSURE: &str = "rest_peak_pressure_pa";

/// Sizing outputs whose **smallest** value over the conditions is the worst (capabilities
/// and margins); every other sizing output is worst at its largest (loads, pressures,
/// stresses, drops, sizes, times).
const SIZING_SMALLEST_WORST: &[&str] = &[
    "power_density_w_per_m3",
    "peak_power_w",
    "stall_torque_nm",
    "stall_torque_min_nm",
    "reduction_ratio_nominal",
    "reduction_ratio_min",
    "bandwidth_hz",
    "no_load_speed_rad_per_s",
    "output_force_n",
    "max_flow_m3_per_s",
    "max_output_speed_m_per_s",
    "accumulator_pressure_pa",
    "input_stroke_m",
    "output_stroke_m",
];

/// Which end of sizing output `SIZING_OUTPUTS[i]` is the worst over operating conditions.
pub fn sizing_worst(i: usize) -> Worst {
    if SIZING_SMALLEST_WORST.contains(&SIZING_OUTPUTS[i].0) {
        Worst::Smallest
    } else {
        Worst::Largest
    }
}

/// Which end of metric `i` of a layout (a [`METRICS`] index, or the rest-start pressure
/// after them) is the worst.
pub fn metric_worst(i: usize) -> Worst {
    METRICS.get(i).map_or(Worst::Largest, |m| m.2)
}

/// The name of metric `i` of a layout.
pub fn metric_name(i: usize) -> &'static str {
    METRICS.get(i).map_or(REST_PEAK_PRESSURE, |m| m.0)
}

/// The outputs of one file.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    modes: Vec<Mode>,
    conditions: Vec<String>,
    rest: bool,
    names: Vec<String>,
    refs: Vec<OutputRef>,
    by_name: HashMap<String, usize>,
}

impl Layout {
    /// The outputs for `modes`, the named conditions (empty: none) and, with `rest`, the
    /// rest-start pressure.
    pub fn new(modes: &[Mode], conditions: Vec<String>, rest: bool) -> Layout {
        let mut l = Layout {
            modes: modes.to_vec(),
            conditions,
            rest,
            names: Vec::new(),
            refs: Vec::new(),
            by_name: HashMap::new(),
        };
        let (nm, nc) = (l.modes.len(), l.conditions.len());
        let metrics = l.metrics();
        let mut out: Vec<(String, OutputRef)> = Vec::new();
        for (i, (n, _)) in SIZING_OUTPUTS.iter().enumerate() {
            out.push(((*n).to_owned(), OutputRef::Sizing(i)));
        }
        for i in 0..metrics {
            out.push((metric_name(i).to_owned(), OutputRef::Worst(i)));
        }
        for (m, mode) in l.modes.iter().enumerate() {
            for i in 0..metrics {
                let r = if nc == 0 {
                    OutputRef::Mode(m, i)
                } else {
                    OutputRef::Among {
                        first: m,
                        step: nm,
                        count: nc,
                        metric: i,
                    }
                };
                out.push((format!("{}_{}", mode.column(), metric_name(i)), r));
            }
        }
        for (c, cname) in l.conditions.iter().enumerate() {
            for (i, (n, _)) in SIZING_OUTPUTS.iter().enumerate() {
                out.push((format!("{cname}_{n}"), OutputRef::SizingAt(c, i)));
            }
            for i in 0..metrics {
                out.push((
                    format!("{cname}_{}", metric_name(i)),
                    OutputRef::Among {
                        first: c * nm,
                        step: 1,
                        count: nm,
                        metric: i,
                    },
                ));
            }
            for (m, mode) in l.modes.iter().enumerate() {
                for i in 0..metrics {
                    out.push((
                        format!("{cname}_{}_{}", mode.column(), metric_name(i)),
                        OutputRef::Mode(c * nm + m, i),
                    ));
                }
            }
        }
        for (k, (n, r)) in out.into_iter().enumerate() {
            l.by_name.entry(n.clone()).or_insert(k);
            l.names.push(n);
            l.refs.push(r);
        }
        l
    }

    /// The simulated modes.
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// The names of the operating conditions (empty without `[conditions]`).
    pub fn conditions(&self) -> &[String] {
        &self.conditions
    }

    /// Whether the rest-start pressure is computed.
    pub fn rest(&self) -> bool {
        self.rest
    }

    /// Conditions a design is run at: the named ones, or the design itself (1).
    pub fn runs(&self) -> usize {
        self.conditions.len().max(1)
    }

    /// Tracking runs per design: runs × modes.
    pub fn slots(&self) -> usize {
        self.runs() * self.modes.len()
    }

    /// Metrics per slot: [`METRICS`], and the rest-start pressure after them when on.
    pub fn metrics(&self) -> usize {
        METRICS.len() + usize::from(self.rest)
    }

    /// Every output name, in column order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Where each output of [`Layout::names`] comes from, in the same order.
    pub fn refs(&self) -> &[OutputRef] {
        &self.refs
    }

    /// The output of a name (`None`: not an output of this file).
    pub fn resolve(&self, name: &str) -> Option<OutputRef> {
        self.by_name.get(name).map(|&k| self.refs[k])
    }

    /// A name given to two outputs (a condition name that makes another output's name),
    /// if any.
    pub fn duplicate(&self) -> Option<&str> {
        self.names
            .iter()
            .enumerate()
            .find(|(k, n)| self.by_name.get(n.as_str()) != Some(k))
            .map(|(_, n)| n.as_str())
    }

    /// The prefix of slot `k`'s per-run names: `active_damped`, or `cold_active_damped`.
    pub fn slot_name(&self, k: usize) -> String {
        let nm = self.modes.len();
        let mode = self.modes[k % nm].column();
        if self.conditions.is_empty() {
            mode.to_owned()
        } else {
            format!("{}_{mode}", self.conditions[k / nm])
        }
    }

    /// The prefix of a reason about run `c` (`cold: `), empty without conditions.
    pub fn run_prefix(&self, c: usize) -> String {
        self.conditions
            .get(c)
            .map_or_else(String::new, |n| format!("{n}: "))
    }

    /// The single values a constraint on `r` (named `name`) must hold for, each with its
    /// name: a headline holds at every condition and in every mode, each its own reason.
    pub fn atoms(&self, name: &str, r: OutputRef) -> Vec<(String, OutputRef)> {
        let metric = |k: usize, i: usize| {
            (
                format!("{}_{}", self.slot_name(k), metric_name(i)),
                OutputRef::Mode(k, i),
            )
        };
        match r {
            OutputRef::Sizing(i) if !self.conditions.is_empty() => self
                .conditions
                .iter()
                .enumerate()
                .map(|(c, n)| {
                    (
                        format!("{n}_{}", SIZING_OUTPUTS[i].0),
                        OutputRef::SizingAt(c, i),
                    )
                })
                .collect(),
            OutputRef::Worst(i) => (0..self.slots()).map(|k| metric(k, i)).collect(),
            OutputRef::Among {
                first,
                step,
                count,
                metric: i,
            } => (0..count).map(|j| metric(first + j * step, i)).collect(),
            other => vec![(name.to_owned(), other)],
        }
    }

    /// A readable summary of the names for error messages.
    pub fn short(&self) -> String {
        let mut s: Vec<&str> = SIZING_OUTPUTS.iter().map(|(n, _)| *n).collect();
        s.extend((0..self.metrics()).map(metric_name));
        let mut prefixes: Vec<String> = self
            .modes
            .iter()
            .map(|m| format!("{}_", m.column()))
            .collect();
        prefixes.extend(self.conditions.iter().map(|c| format!("{c}_")));
        format!(
            "{}, and an output prefixed by a mode or a condition ({})",
            s.join(", "),
            prefixes.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outputs::output_names;

    #[test]
    fn without_conditions_the_names_are_those_of_before() {
        // The columns of a file without [conditions] must not move (designs.csv stays
        // byte-identical).
        for modes in [&Mode::ALL[..], &[Mode::ActiveDamped][..]] {
            let l = Layout::new(modes, Vec::new(), false);
            assert_eq!(l.names(), output_names(modes));
            let refs: Vec<OutputRef> = OutputRef::all(modes.len()).collect();
            assert_eq!(l.refs(), &refs[..]);
            assert_eq!(l.duplicate(), None);
        }
    }

    #[test]
    fn every_name_resolves_to_its_column_and_headlines_cover_every_run() {
        let modes = [Mode::ActiveActive, Mode::ActiveDamped];
        let l = Layout::new(&modes, vec!["cold".into(), "hot".into()], true);
        assert_eq!(l.slots(), 4);
        for (k, n) in l.names().iter().enumerate() {
            assert_eq!(l.resolve(n), Some(l.refs()[k]), "{n}");
        }
        assert_eq!(l.duplicate(), None);
        let atoms = |n: &str| -> Vec<String> {
            l.atoms(n, l.resolve(n).unwrap())
                .into_iter()
                .map(|(a, _)| a)
                .collect()
        };
        assert_eq!(
            atoms("phase_lag_deg"),
            [
                "cold_active_active_phase_lag_deg",
                "cold_active_damped_phase_lag_deg",
                "hot_active_active_phase_lag_deg",
                "hot_active_damped_phase_lag_deg"
            ]
        );
        assert_eq!(
            atoms("active_damped_rest_peak_pressure_pa"),
            [
                "cold_active_damped_rest_peak_pressure_pa",
                "hot_active_damped_rest_peak_pressure_pa"
            ]
        );
        assert_eq!(
            atoms("hot_rms_error_deg"),
            [
                "hot_active_active_rms_error_deg",
                "hot_active_damped_rms_error_deg"
            ]
        );
        assert_eq!(
            atoms("channel_drop_pa"),
            ["cold_channel_drop_pa", "hot_channel_drop_pa"]
        );
        // Every atom is itself an output of the layout.
        for n in l.names() {
            for (a, r) in l.atoms(n, l.resolve(n).unwrap()) {
                assert_eq!(l.resolve(&a), Some(r), "{a}");
            }
        }
        // A condition named like a mode's prefix makes a name twice.
        let l = Layout::new(&modes, vec!["active_active".into()], false);
        assert!(l.duplicate().is_some());
    }

    #[test]
    fn every_sizing_output_has_a_considered_worst_end() {
        // Adding a sizing output must decide which end is worst over conditions: this list
        // is every output whose largest value is the worst; the rest are in
        // SIZING_SMALLEST_WORST. A new output fails here until it is put in one of them.
        const LARGEST: &[&str] = &[
            "mass_kg",
            "volume_m3",
            "length_m",
            "width_m",
            "height_m",
            "required_torque_nm",
            "time_constant_s",
            "max_pressure_pa",
            "peak_static_pressure_pa",
            "ballscrew_force_n",
            "holding_current_a",
            "channel_drop_pa",
            "bypass_drop_pa",
            "compliance_rad",
            "lever_stress_pa",
            "hoop_stress_pa",
            "gear_bending_stress_pa",
            "inertia_transmission_kg_m2",
        ];
        for (i, (n, _)) in SIZING_OUTPUTS.iter().enumerate() {
            let smallest = SIZING_SMALLEST_WORST.contains(n);
            assert!(smallest != LARGEST.contains(n), "{n}: classify it");
            assert_eq!(sizing_worst(i) == Worst::Smallest, smallest);
        }
        assert_eq!(
            SIZING_OUTPUTS.len(),
            SIZING_SMALLEST_WORST.len() + LARGEST.len()
        );
    }
}

//! The `robust` object of `summary.json`: what a Monte Carlo run of `meha-explore robust`
//! sampled and what came out (per design: `robust.csv`). Everything but its `run` object is
//! a function of the file, the designs, the samples and the seed — the same for any thread
//! count.

use super::summary::Counts;
use serde::{Deserialize, Serialize};

/// One uncertain parameter as sampled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParameterInfo {
    /// `section.key`.
    pub key: String,
    /// `"normal"` or `"uniform"`.
    pub distribution: String,
    /// σ of a normal draw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Lower bound of a uniform draw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Upper bound of a uniform draw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// x(1 + d) rather than x + d.
    pub relative: bool,
    /// The shared draw's name, when shared.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shared: Option<String>,
}

/// Timing of a Monte Carlo run (differs between runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct RobustRunInfo {
    /// Worker threads.
    pub threads: Option<usize>,
    /// Wall time (s).
    pub wall_time_s: f64,
    /// Samples (designs × samples) per second.
    pub samples_per_s: f64,
    /// Closed-loop simulations per second (simulated samples × modes × conditions, × 2
    /// with the rest start).
    pub simulations_per_s: f64,
}

/// The `robust` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustSummary {
    /// SHA-256 of the file the samples were judged with.
    pub sha256: String,
    /// Where the designs came from: `pareto.csv`, or the list given.
    pub designs_from: String,
    /// Number of designs.
    pub designs: u64,
    /// Samples per design.
    pub samples: u64,
    /// Seed of the samples.
    pub seed: u64,
    /// The uncertain parameters.
    pub parameters: Vec<ParameterInfo>,
    /// Samples by status, over every design.
    pub counts: Counts,
    /// Samples that were simulated at every condition in every mode.
    pub simulated: u64,
    /// Smallest, median and largest yield over the designs (`null` without designs).
    pub yield_min: Option<f64>,
    /// Median yield (type-7 quantile).
    pub yield_median: Option<f64>,
    /// Largest yield.
    pub yield_max: Option<f64>,
    /// Designs whose every sample met every constraint (yield 1).
    pub designs_all_ok: u64,
    /// Timing.
    pub run: RobustRunInfo,
}

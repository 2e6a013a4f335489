//! `summary.json`: what was run and what came out. Everything but the `run` object (threads,
//! wall time, rates) is a function of the grid file and the evaluated range, so two runs of
//! the same grid — any thread count, sharded and merged or not — agree on it byte for byte.

use crate::error::ExploreError;
use crate::evaluate::Status;
use crate::grid::Grid;
use crate::schema::Schema;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Design count by status. `ok + infeasible + rejected + diverged + error` is the number of
/// designs evaluated, always.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Status `ok`.
    pub ok: u64,
    /// Status `infeasible`.
    pub infeasible: u64,
    /// Status `rejected`.
    pub rejected: u64,
    /// Status `diverged`.
    pub diverged: u64,
    /// Status `error`.
    pub error: u64,
}

impl Counts {
    /// Count one design.
    pub fn add(&mut self, s: Status) {
        *match s {
            Status::Ok => &mut self.ok,
            Status::Infeasible => &mut self.infeasible,
            Status::Rejected => &mut self.rejected,
            Status::Diverged => &mut self.diverged,
            Status::Error => &mut self.error,
        } += 1;
    }

    /// Add another count.
    pub fn merge(&mut self, o: &Counts) {
        self.ok += o.ok;
        self.infeasible += o.infeasible;
        self.rejected += o.rejected;
        self.diverged += o.diverged;
        self.error += o.error;
    }

    /// The sum over every status.
    pub fn total(&self) -> u64 {
        self.ok + self.infeasible + self.rejected + self.diverged + self.error
    }
}

/// The grid a summary belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GridInfo {
    /// Grid name.
    pub name: String,
    /// The grid file as given on the command line.
    pub file: String,
    /// SHA-256 of the grid file.
    pub sha256: String,
    /// Number of designs in the whole grid.
    pub designs: u64,
    /// Axes as `section.key` and their lengths, in index order.
    pub axes: Vec<(String, u64)>,
}

/// An objective and its direction.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObjectiveInfo {
    /// Output name.
    pub name: String,
    /// `"min"` or `"max"`.
    pub direction: String,
}

/// A constraint as applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstraintInfo {
    /// Output name.
    pub output: String,
    /// Lower bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
}

/// One operating condition of `[conditions]`, as applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionInfo {
    /// Its name: the prefix of its columns.
    pub name: String,
    /// `[section.key, value]` pairs, in canonical key order.
    pub settings: Vec<(String, f64)>,
}

/// The operating conditions of `schema`'s `[conditions]` as `summary.json` lists them (none
/// without the section).
pub fn condition_infos(schema: &Schema) -> Vec<ConditionInfo> {
    schema.conditions().map_or_else(Vec::new, |c| {
        c.list
            .iter()
            .map(|n| ConditionInfo {
                name: n.name.clone(),
                settings: n
                    .condition
                    .settings
                    .iter()
                    .map(|x| (format!("{}.{}", x.section, x.field.key), x.value))
                    .collect(),
            })
            .collect()
    })
}

/// Run-specific figures: excluded when comparing runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct RunInfo {
    /// Worker threads (for a merge: `null`).
    pub threads: Option<usize>,
    /// Wall time (s); for a merge, the sum over the shards.
    pub wall_time_s: f64,
    /// Designs evaluated per second of wall time.
    pub designs_per_s: f64,
    /// Designs simulated per second of wall time.
    pub simulated_designs_per_s: f64,
    /// Closed-loop simulations per second of wall time: simulated designs × modes ×
    /// operating conditions (× 2 with `[simulation] rest_start`: the rest-start runs).
    #[serde(default)]
    pub simulations_per_s: f64,
    /// Number of shards merged (0 for a direct run).
    pub merged_shards: u64,
    /// Wall time of writing `report.html` at the end of the run (s; 0 without a report),
    /// not included in `wall_time_s`.
    #[serde(default)]
    pub report_s: f64,
    /// Of which the analysis of the front designs: traces, sensitivities and Bode plots (s).
    #[serde(default)]
    pub front_analysis_s: f64,
    /// Of which, within the front analysis, the frequency responses of the Bode plots (s).
    #[serde(default)]
    pub bode_s: f64,
}

impl RunInfo {
    /// The figures of a run of `summary`'s designs in `wall_time_s` seconds on `threads`
    /// threads (`None` for a merge) from `merged_shards` shards (0 for a direct run).
    pub fn measured(
        summary: &Summary,
        threads: Option<usize>,
        wall_time_s: f64,
        merged_shards: u64,
    ) -> RunInfo {
        let simulated = summary.simulated as f64;
        let per_design = summary.modes.len() as u64
            * summary.conditions.len().max(1) as u64
            * if summary.rest_start { 2 } else { 1 };
        RunInfo {
            threads,
            wall_time_s,
            designs_per_s: summary.counts.total() as f64 / wall_time_s,
            simulated_designs_per_s: simulated / wall_time_s,
            simulations_per_s: (summary.simulated * per_design) as f64 / wall_time_s,
            merged_shards,
            report_s: 0.0,
            front_analysis_s: 0.0,
            bode_s: 0.0,
        }
    }
}

/// The content of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The meha version that wrote it.
    pub meha_version: String,
    /// `false` while the run is in progress or when it was interrupted.
    pub complete: bool,
    /// The grid.
    pub grid: GridInfo,
    /// `[k, n]` for `--shard k/n` (1-based), `null` for a whole run or a merge.
    pub shard: Option<(u64, u64)>,
    /// Evaluated index range `[start, end)`.
    pub range: (u64, u64),
    /// Design count by status; sums to `range.1 - range.0` when complete.
    pub counts: Counts,
    /// Designs that were simulated (in at least one mode).
    pub simulated: u64,
    /// Designs on the Pareto front (`pareto.csv` rows).
    pub pareto_size: u64,
    /// Objectives, in order.
    pub objectives: Vec<ObjectiveInfo>,
    /// Constraints applied (including the default bandwidth criterion).
    pub constraints: Vec<ConstraintInfo>,
    /// Simulated modes.
    pub modes: Vec<String>,
    /// The operating conditions of `[conditions]` (absent without them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub conditions: Vec<ConditionInfo>,
    /// Whether every mode also ran from rest (`[simulation] rest_start`; absent when not).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub rest_start: bool,
    /// Index of the thesis prototype in the grid, if it is on it.
    pub prototype_index: Option<u64>,
    /// Files written next to this one.
    pub files: Vec<String>,
    /// Timing (differs between runs).
    pub run: RunInfo,
    /// The Monte Carlo of `meha-explore robust` over this run's designs (absent until run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust: Option<super::robust::RobustSummary>,
    /// A search's settings, hypervolume and history (absent for a grid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<super::search_summary::SearchInfo>,
}

impl Summary {
    /// A summary of nothing evaluated yet over `range` of `grid`.
    pub fn new(grid: &Grid, shard: Option<(u64, u64)>, range: (u64, u64)) -> Summary {
        let axes = grid
            .axes()
            .iter()
            .map(|a| (format!("{}.{}", a.section, a.key), a.values.len() as u64))
            .collect();
        Summary {
            prototype_index: grid.prototype_index(),
            ..Summary::of_schema(grid.schema(), grid.len(), axes, shard, range)
        }
    }

    /// A summary of nothing evaluated yet over `range` of a run of `schema` (a grid's or a
    /// search's): `designs` in the whole grid (a search: its budget of evaluations), `axes`
    /// its variables as `section.key` with their number of levels (0: continuous), no
    /// prototype index. The one constructor of both paths ([`Summary::new`] for a grid,
    /// [`crate::search_run::disk::skeleton`] for a search).
    pub fn of_schema(
        schema: &Schema,
        designs: u64,
        axes: Vec<(String, u64)>,
        shard: Option<(u64, u64)>,
        range: (u64, u64),
    ) -> Summary {
        Summary {
            meha_version: env!("CARGO_PKG_VERSION").to_owned(),
            complete: false,
            grid: GridInfo {
                name: schema.name().to_owned(),
                file: schema.path().display().to_string(),
                sha256: schema.sha256().to_owned(),
                designs,
                axes,
            },
            shard,
            range,
            counts: Counts::default(),
            simulated: 0,
            pareto_size: 0,
            objectives: schema
                .objectives()
                .iter()
                .map(|o| ObjectiveInfo {
                    name: o.name.clone(),
                    direction: o.direction.name().to_owned(),
                })
                .collect(),
            constraints: schema
                .constraints()
                .iter()
                .map(|c| ConstraintInfo {
                    output: c.output.clone(),
                    min: c.min,
                    max: c.max,
                })
                .collect(),
            modes: schema.modes().iter().map(|m| m.name().to_owned()).collect(),
            conditions: condition_infos(schema),
            rest_start: schema.layout().rest(),
            prototype_index: None,
            files: Vec::new(),
            run: RunInfo::default(),
            robust: None,
            search: None,
        }
    }

    /// Pretty JSON, newline-terminated (non-finite timing figures become 0).
    pub fn to_json(&self) -> String {
        let mut s = self.clone();
        for v in [
            &mut s.run.wall_time_s,
            &mut s.run.designs_per_s,
            &mut s.run.simulated_designs_per_s,
            &mut s.run.simulations_per_s,
            &mut s.run.report_s,
            &mut s.run.front_analysis_s,
            &mut s.run.bode_s,
        ] {
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        serde_json::to_string_pretty(&s).unwrap_or_default() + "\n"
    }

    /// Write `dir/summary.json` atomically (temp file + rename).
    pub fn write(&self, dir: &Path) -> Result<(), ExploreError> {
        super::write_atomic(dir, super::SUMMARY_JSON, self.to_json()).map(drop)
    }

    /// Read `dir/summary.json`.
    pub fn read(dir: &Path) -> Result<Summary, ExploreError> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(ExploreError::io(&path))?;
        serde_json::from_str(&text).map_err(|e| {
            ExploreError::Refused(format!("{}: not a meha summary: {e}", path.display()))
        })
    }
}

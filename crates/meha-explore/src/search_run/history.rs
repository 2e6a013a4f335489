//! What a search run keeps between generations: the counts, the front of all evaluations
//! (with its `pareto.csv` lines), the points that entered the front and when (enough to
//! measure the hypervolume of the front after any generation, in a convention fixed only at
//! the end), the plot sample, and one record per generation.
//!
//! # Hypervolume convention
//! The objectives are normalised by the **ideal and nadir of the final front of all
//! evaluations** (per objective its best and worst value on `pareto.csv`), `z' = (z −
//! ideal)/(nadir − ideal)`, so the ideal is 0 and the nadir 1 for a maximised objective too;
//! the reference point is `(1.1, …, 1.1)` in those units ([`crate::search::Hypervolume`]).
//! The value after generation `g` is that of the front of the evaluations up to `g`, in the
//! same convention (so the history is comparable along the run and its last value is the
//! run's). Between runs, compare fronts in one convention (e.g. `meha.hypervolume` with a
//! common ideal and nadir): each run's own is fitted to its own front. With an empty front,
//! or one of no extent in some objective (ideal = nadir), the hypervolume is undefined
//! (`null`).
//!
//! The front after generation `g` is the front of the points that entered it up to `g`: a
//! point dominated when it is evaluated stays dominated, so only entering points matter.

use crate::evaluate::{Row, Status};
use crate::output::Counts;
use crate::output::search_summary::{GenerationInfo, HypervolumeInfo};
use crate::run::{FrontEntry, reduce_front};
use crate::search::Hypervolume;
use crate::search::hypervolume::DEFAULT_REFERENCE;
use serde::{Deserialize, Serialize};

/// Largest number of `ok` designs sampled for the plot's cloud (as for a grid).
pub use crate::run::CLOUD_POINTS;

/// One generation's record (the hypervolume is measured at the end, see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Record {
    /// Generation (0 is the initial population).
    pub generation: u64,
    /// Evaluations so far.
    pub evaluations: u64,
    /// `ok` designs of this generation.
    pub ok: u64,
    /// Front of all evaluations so far.
    pub front_size: u64,
    /// Feasible members of the population after survival.
    pub feasible_in_population: u64,
    /// How many points had entered the front by the end of this generation.
    pub entered: u64,
}

/// A search run's state outside the search itself (see the module docs).
#[derive(Debug, Clone)]
pub struct Tracker {
    maximize: Vec<bool>,
    stride: u64,
    /// Counts by status.
    pub counts: Counts,
    /// Designs simulated in at least one mode.
    pub simulated: u64,
    front: Vec<FrontEntry>,
    /// `(generation, objectives)` of every point that entered the front, in order.
    entered: Vec<(u64, Vec<f64>)>,
    records: Vec<Record>,
    cloud: Vec<(u64, f64, f64)>,
}

/// [`Tracker`] as a checkpoint stores it: floats as IEEE bits.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrackerState {
    maximize: Vec<bool>,
    stride: u64,
    counts: Counts,
    simulated: u64,
    front: Vec<(u64, Vec<u64>, String)>,
    entered: Vec<(u64, Vec<u64>)>,
    records: Vec<Record>,
    cloud: Vec<(u64, u64, u64)>,
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn floats(v: &[u64]) -> Vec<f64> {
    v.iter().map(|&x| f64::from_bits(x)).collect()
}

impl Tracker {
    /// A tracker for objectives of directions `maximize` and a budget of `max_evaluations`
    /// (the cloud samples every `⌈max_evaluations / 20000⌉`-th evaluation).
    pub fn new(maximize: Vec<bool>, max_evaluations: u64) -> Tracker {
        Tracker {
            maximize,
            stride: max_evaluations.div_ceil(CLOUD_POINTS).max(1),
            counts: Counts::default(),
            simulated: 0,
            front: Vec::new(),
            entered: Vec::new(),
            records: Vec::new(),
            cloud: Vec::new(),
        }
    }

    /// Take in one generation's rows (their indices are evaluation numbers) and, when the
    /// run writes files, each row's `pareto.csv` line (`lines[i]` for `rows[i]`). The
    /// generation's record is complete once [`Tracker::survived`] has given it the count of
    /// feasible survivors (the search's, found while this runs).
    pub fn absorb(&mut self, generation: u64, rows: &[Row], lines: Option<&[Vec<u8>]>) {
        let mut candidates = std::mem::take(&mut self.front);
        let mut ok = 0;
        for (i, row) in rows.iter().enumerate() {
            self.counts.add(row.status);
            if row.metrics.iter().any(Option::is_some) {
                self.simulated += 1;
            }
            let (Status::Ok, Some(obj)) = (row.status, &row.objectives) else {
                continue;
            };
            ok += 1;
            if row.index % self.stride == 0
                && let [x, y, ..] = obj[..]
            {
                self.cloud.push((row.index, x, y));
            }
            candidates.push(FrontEntry {
                index: row.index,
                objectives: obj.clone(),
                line: lines.and_then(|l| l.get(i)).cloned().unwrap_or_default(),
            });
        }
        let first_index = rows.first().map_or(u64::MAX, |r| r.index);
        self.front = reduce_front(candidates, &self.maximize);
        // Entries keep index order, and this generation's indices follow every earlier one.
        self.entered.extend(
            self.front
                .iter()
                .filter(|e| e.index >= first_index)
                .map(|e| (generation, e.objectives.clone())),
        );
        self.records.push(Record {
            generation,
            evaluations: self.counts.total(),
            ok,
            front_size: self.front.len() as u64,
            feasible_in_population: 0,
            entered: self.entered.len() as u64,
        });
    }

    /// The feasible members of the population after the survival of the generation last
    /// absorbed, for its record.
    pub fn survived(&mut self, feasible_in_population: u64) {
        if let Some(r) = self.records.last_mut() {
            r.feasible_in_population = feasible_in_population;
        }
    }

    /// The front of all evaluations so far, in index order.
    pub(crate) fn front(&self) -> &[FrontEntry] {
        &self.front
    }

    /// Designs on the front of all evaluations so far.
    pub fn front_size(&self) -> usize {
        self.front.len()
    }

    /// The evaluation numbers of the front of all evaluations so far, in the order of
    /// `pareto.csv` ([`crate::pareto::csv_order`]).
    pub fn pareto_indices(&self) -> Vec<u64> {
        let mut front = self.front.clone();
        crate::run::sort_front(&mut front);
        front.into_iter().map(|e| e.index).collect()
    }

    /// The per-generation records.
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// The plot sample `(index, x, y)` of `ok` designs.
    pub fn cloud(&self) -> &[(u64, f64, f64)] {
        &self.cloud
    }

    /// The hypervolume convention of the current front (`None` when undefined: see the
    /// module docs).
    pub fn convention(&self) -> Option<Hypervolume> {
        let m = self.maximize.len();
        let first = self.front.first()?;
        let mut ideal = first.objectives.clone();
        let mut nadir = first.objectives.clone();
        for e in &self.front {
            for j in 0..m {
                let (lo, hi) = (
                    e.objectives[j].min(ideal[j].min(nadir[j])),
                    e.objectives[j].max(ideal[j].max(nadir[j])),
                );
                (ideal[j], nadir[j]) = if self.maximize[j] { (hi, lo) } else { (lo, hi) };
            }
        }
        Hypervolume::new(self.maximize.clone(), ideal, nadir).ok()
    }

    /// The convention and the hypervolume after each generation in it (`None` entries when
    /// it is undefined).
    pub fn hypervolumes(&self) -> (HypervolumeInfo, Vec<Option<f64>>) {
        let m = self.maximize.len();
        let Some(hv) = self.convention() else {
            let info = HypervolumeInfo {
                normalisation: NORMALISATION.to_owned(),
                ideal: None,
                nadir: None,
                reference: vec![DEFAULT_REFERENCE; m],
                reference_in_units: None,
                value: None,
            };
            return (info, vec![None; self.records.len()]);
        };
        let flat: Vec<f64> = self
            .entered
            .iter()
            .flat_map(|(_, o)| o.iter().copied())
            .collect();
        let of = |n: u64| hv.of(&flat[..n as usize * m]).ok();
        let history: Vec<Option<f64>> = self.records.iter().map(|r| of(r.entered)).collect();
        let info = HypervolumeInfo {
            normalisation: NORMALISATION.to_owned(),
            ideal: Some(hv.ideal().to_vec()),
            nadir: Some(hv.nadir().to_vec()),
            reference: hv.reference().to_vec(),
            reference_in_units: Some(hv.reference_in_units()),
            value: of(self.entered.len() as u64),
        };
        (info, history)
    }

    /// The history as `summary.json` holds it.
    pub fn history(&self) -> (HypervolumeInfo, Vec<GenerationInfo>) {
        let (info, hvs) = self.hypervolumes();
        let history = self
            .records
            .iter()
            .zip(hvs)
            .map(|(r, hypervolume)| GenerationInfo {
                generation: r.generation,
                evaluations: r.evaluations,
                ok: r.ok,
                front_size: r.front_size,
                feasible_in_population: r.feasible_in_population,
                hypervolume,
            })
            .collect();
        (info, history)
    }

    /// The state for a checkpoint.
    pub fn state(&self) -> TrackerState {
        TrackerState {
            maximize: self.maximize.clone(),
            stride: self.stride,
            counts: self.counts,
            simulated: self.simulated,
            front: self
                .front
                .iter()
                .map(|e| {
                    (
                        e.index,
                        bits(&e.objectives),
                        String::from_utf8_lossy(&e.line).into_owned(),
                    )
                })
                .collect(),
            entered: self.entered.iter().map(|(g, o)| (*g, bits(o))).collect(),
            records: self.records.clone(),
            cloud: self
                .cloud
                .iter()
                .map(|&(i, x, y)| (i, x.to_bits(), y.to_bits()))
                .collect(),
        }
    }

    /// A tracker restored from a checkpoint.
    pub fn from_state(s: TrackerState) -> Tracker {
        Tracker {
            maximize: s.maximize,
            stride: s.stride,
            counts: s.counts,
            simulated: s.simulated,
            front: s
                .front
                .into_iter()
                .map(|(index, o, line)| FrontEntry {
                    index,
                    objectives: floats(&o),
                    line: line.into_bytes(),
                })
                .collect(),
            entered: s
                .entered
                .into_iter()
                .map(|(g, o)| (g, floats(&o)))
                .collect(),
            records: s.records,
            cloud: s
                .cloud
                .into_iter()
                .map(|(i, x, y)| (i, f64::from_bits(x), f64::from_bits(y)))
                .collect(),
        }
    }
}

/// The convention, in words, for `summary.json`.
pub const NORMALISATION: &str = "each objective normalised as (z - ideal)/(nadir - ideal), \
    ideal and nadir the best and worst values of the final front of all evaluations \
    (pareto.csv), so 0 is the ideal and 1 the nadir also for a maximised objective; reference \
    point 1.1 in every normalised objective; the value is a fraction of that box, comparable \
    along this run (every generation is measured in the final convention) but not between \
    runs with other fronts";

//! Monte Carlo robustness (`meha-explore robust`, `meha.robustness`): every design is
//! evaluated at `samples` perturbations of its parameters drawn from `[uncertainty]`
//! ([`sample`]), each sample through the same evaluator as a grid's designs — sizing,
//! feasibility, every condition × mode through the lanes, constraints, objectives.
//!
//! Per design ([`RobustRow`], one row of `robust.csv`):
//! * **yield**: the fraction of samples with status `ok` — feasible, meeting every
//!   constraint in every mode at every condition, objectives finite;
//! * the samples by status; a sample that breaks a cross-field rule (kinetic above static
//!   friction) or leaves a key's range is counted as `error` with its reason, never dropped;
//! * the 5th, 50th and 95th percentile of each objective over the samples where every
//!   objective has a value (`scored`: sized and simulated, whatever the constraints said);
//! * the failure reasons grouped without their values ([`stats::reason_key`]), with counts.
//!
//! Deterministic for a seed whatever the thread count: sample `s` is a pure function of
//! `(seed, s)`, each row a pure function of the design and its sample, and the rows are
//! gathered in (design, sample) order.

pub mod dir;
pub mod sample;
pub mod stats;
pub mod table;

use crate::error::ExploreError;
use crate::evaluate::{Candidate, Evaluator, Status};
use crate::output::robust::{ParameterInfo, RobustRunInfo, RobustSummary};
use crate::output::summary::Counts;
use crate::perturb::Perturbation;
use crate::schema::{Distribution, Schema, Uncertainty};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::time::Instant;

/// (design, sample) jobs per unit of parallel work: the explorer's chunk.
const CHUNK: usize = crate::run::CHUNK as usize;

/// Jobs held in memory at a time (their outcomes, before they are reduced per design).
const WINDOW: usize = 65_536;

/// The result of one design's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustRow {
    /// The design's index (as given: a grid index, a row of `pareto.csv`).
    pub index: u64,
    /// Its value per variable.
    pub values: Vec<f64>,
    /// Samples.
    pub samples: u64,
    /// Samples by status.
    pub counts: Counts,
    /// Samples with every objective available.
    pub scored: u64,
    /// Per objective: its 5th, 50th and 95th percentile over the scored samples (`None`
    /// without scored samples).
    pub percentiles: Vec<Option<[f64; 3]>>,
    /// Failure reasons without their values, with the number of samples giving each, most
    /// frequent first (ties by name).
    pub failures: Vec<(String, u64)>,
}

impl RobustRow {
    /// Fraction of the samples with status `ok`.
    pub fn yield_fraction(&self) -> f64 {
        self.counts.ok as f64 / self.samples as f64
    }
}

/// The samples and seed of a run: `[uncertainty]`'s unless overridden.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Overrides {
    /// Samples per design.
    pub samples: Option<u64>,
    /// Seed.
    pub seed: Option<u64>,
}

/// A Monte Carlo run: its rows and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Robust {
    /// One row per design, in the order given.
    pub rows: Vec<RobustRow>,
    /// The `robust` object of `summary.json`.
    pub summary: RobustSummary,
}

/// What is kept of one sample.
struct Outcome {
    status: Status,
    keys: Vec<String>,
    objectives: Option<Vec<f64>>,
    simulated: bool,
}

/// The `[uncertainty]` of `schema` with `overrides`, or an error saying to add one.
pub fn settings(schema: &Schema, overrides: Overrides) -> Result<Uncertainty, ExploreError> {
    let Some(u) = schema.uncertainty() else {
        return Err(ExploreError::Refused(format!(
            "{}: no [uncertainty] section: add one with the uncertain parameters, e.g. \
             `input_static_friction_n = {{ normal = 0.2, relative = true }}`, `samples` and \
             `seed` (docs/MODEL.md, \"Uncertainty\")",
            schema.path().display()
        )));
    };
    let mut u = u.clone();
    if let Some(n) = overrides.samples {
        if !(1..=crate::schema::MAX_SAMPLES).contains(&n) {
            return Err(ExploreError::Argument(format!(
                "--samples {n}: outside the allowed range [1, {}]",
                crate::schema::MAX_SAMPLES
            )));
        }
        u.samples = n;
    }
    if let Some(s) = overrides.seed {
        u.seed = s;
    }
    Ok(u)
}

/// Evaluate every design of `designs` at the samples of `u`, on `threads` threads (0 = one
/// per core); `designs_from` names their source in the summary.
pub fn evaluate(
    schema: &Schema,
    designs: &[Candidate],
    u: &Uncertainty,
    threads: usize,
    designs_from: &str,
) -> Result<Robust, ExploreError> {
    let t0 = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ExploreError::Refused(format!("cannot start {threads} threads: {e}")))?;
    let perturbations: Vec<Perturbation> = (0..u.samples)
        .map(|s| sample::sample(u, u.seed, s))
        .collect();
    let ev = Evaluator::new(schema);
    let refs: Vec<_> = schema
        .objectives()
        .iter()
        .map(|o| {
            schema
                .layout()
                .resolve(&o.name)
                .unwrap_or(crate::outputs::OutputRef::Sizing(0))
        })
        .collect();
    let samples = u.samples as usize;
    // Designs per window: whole designs, at least one.
    let per_window = (WINDOW / samples.max(1)).max(1);
    let mut rows = Vec::with_capacity(designs.len());
    let mut simulated = 0u64;
    for group in designs.chunks(per_window) {
        let jobs: Vec<(usize, usize)> = (0..group.len())
            .flat_map(|d| (0..samples).map(move |s| (d, s)))
            .collect();
        let outcomes: Vec<Vec<Outcome>> = pool.install(|| {
            jobs.par_chunks(CHUNK)
                .map(|chunk| {
                    let batch: Vec<(Candidate, &Perturbation)> = chunk
                        .iter()
                        .map(|&(d, s)| (group[d].clone(), &perturbations[s]))
                        .collect();
                    ev.evaluate_perturbed(batch)
                        .into_iter()
                        .map(|row| Outcome {
                            status: row.status,
                            keys: row.reasons.iter().map(|r| stats::reason_key(r)).collect(),
                            objectives: refs
                                .iter()
                                .map(|&r| row.output(r).filter(|v| v.is_finite()))
                                .collect(),
                            simulated: row.metrics.iter().all(Option::is_some),
                        })
                        .collect()
                })
                .collect()
        });
        let mut outcomes = outcomes.into_iter().flatten();
        for design in group {
            let mine: Vec<Outcome> = outcomes.by_ref().take(samples).collect();
            simulated += mine.iter().filter(|o| o.simulated).count() as u64;
            rows.push(reduce(design, &mine, refs.len()));
        }
    }
    let summary = summarise(schema, u, &rows, designs_from, simulated, &pool, t0);
    Ok(Robust { rows, summary })
}

/// One design's row from its samples' outcomes.
fn reduce(design: &Candidate, outcomes: &[Outcome], n_objectives: usize) -> RobustRow {
    let mut counts = Counts::default();
    let mut failures: BTreeMap<&str, u64> = BTreeMap::new();
    let mut scored: Vec<&[f64]> = Vec::new();
    for o in outcomes {
        counts.add(o.status);
        let mut seen: Vec<&str> = Vec::new();
        for k in &o.keys {
            if !seen.contains(&k.as_str()) {
                seen.push(k);
                *failures.entry(k).or_default() += 1;
            }
        }
        if let Some(obj) = &o.objectives {
            scored.push(obj);
        }
    }
    let percentiles = (0..n_objectives)
        .map(|j| {
            let mut x: Vec<f64> = scored.iter().map(|o| o[j]).collect();
            if x.is_empty() {
                return None;
            }
            x.sort_by(f64::total_cmp);
            Some([0.05, 0.5, 0.95].map(|p| stats::quantile(&x, p)))
        })
        .collect();
    let mut failures: Vec<(String, u64)> = failures
        .into_iter()
        .map(|(k, n)| (k.to_owned(), n))
        .collect();
    failures.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    RobustRow {
        index: design.index,
        values: design.values.clone(),
        samples: outcomes.len() as u64,
        counts,
        scored: scored.len() as u64,
        percentiles,
        failures,
    }
}

fn summarise(
    schema: &Schema,
    u: &Uncertainty,
    rows: &[RobustRow],
    designs_from: &str,
    simulated: u64,
    pool: &rayon::ThreadPool,
    t0: Instant,
) -> RobustSummary {
    let mut counts = Counts::default();
    for r in rows {
        counts.merge(&r.counts);
    }
    let mut yields: Vec<f64> = rows.iter().map(RobustRow::yield_fraction).collect();
    yields.sort_by(f64::total_cmp);
    let layout = schema.layout();
    let per_sample = (layout.slots() * if layout.rest() { 2 } else { 1 }) as f64;
    let wall = t0.elapsed().as_secs_f64();
    RobustSummary {
        sha256: schema.sha256().to_owned(),
        designs_from: designs_from.to_owned(),
        designs: rows.len() as u64,
        samples: u.samples,
        seed: u.seed,
        parameters: u
            .parameters
            .iter()
            .map(|p| {
                let (sigma, min, max) = match p.distribution {
                    Distribution::Normal { sigma } => (Some(sigma), None, None),
                    Distribution::Uniform { min, max } => (None, Some(min), Some(max)),
                };
                ParameterInfo {
                    key: p.name(),
                    distribution: p.distribution.name().to_owned(),
                    sigma,
                    min,
                    max,
                    relative: p.relative,
                    shared: p.shared.clone(),
                }
            })
            .collect(),
        counts,
        simulated,
        yield_min: yields.first().copied(),
        yield_median: (!yields.is_empty()).then(|| stats::quantile(&yields, 0.5)),
        yield_max: yields.last().copied(),
        designs_all_ok: rows.iter().filter(|r| r.counts.ok == r.samples).count() as u64,
        run: RobustRunInfo {
            threads: Some(pool.current_num_threads()),
            wall_time_s: wall,
            samples_per_s: counts.total() as f64 / wall,
            simulations_per_s: simulated as f64 * per_sample / wall,
        },
    }
}

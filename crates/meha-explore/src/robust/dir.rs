//! `meha-explore robust OUT_DIR`: the Monte Carlo of a finished run's designs, written next
//! to its files — `robust.csv`, the `robust` object of its `summary.json`, and its section
//! of `report.html` (rewritten when the run has one and the file is the run's).
//!
//! The file is the run's (`summary.json`'s `grid.file`, or `--grid`): its `[uncertainty]`,
//! conditions, constraints and objectives judge the samples; its variables name the
//! columns the designs are read from. The designs are the run's front (`pareto.csv`), the
//! rows of any CSV with the variables' columns (a filtered `designs.csv`, a hand-written
//! list; `index` kept when present, else the row number), or grid indices.

use super::{Overrides, Robust, evaluate, settings};
use crate::error::ExploreError;
use crate::evaluate::Candidate;
use crate::grid::Grid;
use crate::output::{self, Summary};
use crate::schema::Schema;
use std::path::{Path, PathBuf};

/// Which designs to sample.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Designs {
    /// The run's `pareto.csv`.
    Pareto,
    /// The rows of a CSV file with a column per variable.
    Csv(PathBuf),
    /// Indices of the grid.
    Indices(Vec<u64>),
}

/// How to run the Monte Carlo of a run directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DirOptions {
    /// The file to judge with (default: the run's, from `summary.json`).
    pub grid: Option<PathBuf>,
    /// The designs.
    pub designs: Designs,
    /// Samples and seed instead of `[uncertainty]`'s.
    pub overrides: Overrides,
    /// Worker threads (0 = one per core). The results do not depend on it.
    pub threads: usize,
}

/// The designs of a CSV with a column per variable of `schema`.
pub fn read_designs(schema: &Schema, path: &Path) -> Result<Vec<Candidate>, ExploreError> {
    let refuse = |why: String| ExploreError::Refused(format!("{}: {why}", path.display()));
    let mut rd = csv::Reader::from_path(path).map_err(|e| refuse(format!("cannot read: {e}")))?;
    let header = rd
        .headers()
        .map_err(|e| refuse(format!("cannot read the header: {e}")))?
        .clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let mut columns = Vec::new();
    for v in schema.variables() {
        columns.push(col(v.key).ok_or_else(|| {
            refuse(format!(
                "no column `{}`: the designs need a column per variable of {} ({})",
                v.key,
                schema.path().display(),
                schema
                    .variables()
                    .iter()
                    .map(|v| v.key)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?);
    }
    let index = col("index");
    let mut out = Vec::new();
    for (n, rec) in rd.records().enumerate() {
        let line = n + 2;
        let rec = rec.map_err(|e| refuse(format!("line {line}: {e}")))?;
        let cell = |c: usize, what: &str| -> Result<f64, ExploreError> {
            let text = rec.get(c).unwrap_or("");
            text.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| refuse(format!("line {line}: {what} = {text:?} is not a number")))
        };
        let values = columns
            .iter()
            .zip(schema.variables())
            .map(|(&c, v)| cell(c, v.key))
            .collect::<Result<Vec<f64>, _>>()?;
        let idx = match index {
            Some(c) => {
                let text = rec.get(c).unwrap_or("");
                text.trim().parse::<u64>().map_err(|_| {
                    refuse(format!(
                        "line {line}: index = {text:?} is not a whole number"
                    ))
                })?
            }
            None => n as u64,
        };
        out.push(Candidate { index: idx, values });
    }
    Ok(out)
}

/// The Monte Carlo of the run in `dir`: writes `dir/robust.csv` and the `robust` object of
/// `dir/summary.json` (holding the directory's lock meanwhile).
pub fn run_dir(dir: &Path, opts: &DirOptions) -> Result<Robust, ExploreError> {
    let mut summary = Summary::read(dir).map_err(|_| {
        ExploreError::Refused(format!(
            "{}: no summary.json of a meha run there (run the grid first, e.g. `meha-explore \
             GRID.toml --out {}`)",
            dir.display(),
            dir.display()
        ))
    })?;
    if !summary.complete {
        return Err(ExploreError::Refused(format!(
            "{}: the run is not complete (finish it with --resume first)",
            dir.display()
        )));
    }
    let file = opts
        .grid
        .clone()
        .unwrap_or_else(|| PathBuf::from(&summary.grid.file));
    if !file.exists() {
        return Err(ExploreError::Refused(format!(
            "{}: the run's file {} (from summary.json) is not there: give it with --grid",
            dir.display(),
            file.display()
        )));
    }
    let schema = Schema::from_path(&file)?;
    let u = settings(&schema, opts.overrides)?;
    let (designs, from) = match &opts.designs {
        Designs::Pareto => (
            read_designs(&schema, &dir.join(output::PARETO_CSV))?,
            output::PARETO_CSV.to_owned(),
        ),
        Designs::Csv(p) => (read_designs(&schema, p)?, p.display().to_string()),
        Designs::Indices(ix) => {
            let grid = Grid::from_schema(schema.clone())?;
            let designs = ix
                .iter()
                .map(|&i| {
                    Ok(Candidate {
                        index: i,
                        values: grid.values_at(i)?,
                    })
                })
                .collect::<Result<Vec<_>, ExploreError>>()?;
            (designs, "grid indices".to_owned())
        }
    };
    let _lock = crate::run::lock_dir(dir)?;
    let robust = evaluate(&schema, &designs, &u, opts.threads, &from)?;
    output::write_atomic(
        dir,
        output::ROBUST_CSV,
        super::table::write(&schema, &robust.rows),
    )?;
    summary.robust = Some(robust.summary.clone());
    if !summary.files.iter().any(|f| f == output::ROBUST_CSV) {
        let at = summary.files.len().saturating_sub(1);
        summary.files.insert(at, output::ROBUST_CSV.to_owned());
    }
    summary.write(dir)?;
    // The run's report gains its robustness section (when it has a report and the samples
    // were judged with the run's own file: the report rebuilds the front from it).
    if summary.files.iter().any(|f| f == output::REPORT_HTML)
        && schema.sha256() == summary.grid.sha256
        && let Ok(grid) = Grid::from_schema(schema.clone())
    {
        crate::report::write_for(
            dir,
            &grid,
            &crate::report::ReportOptions {
                grid: None,
                threads: opts.threads,
            },
        )?;
    }
    Ok(robust)
}

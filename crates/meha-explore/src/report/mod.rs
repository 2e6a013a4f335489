//! `report.html`: one self-contained page a designer reads in a browser, written into every
//! run's output directory (a grid run, a merge, a search) and regenerated from the files by
//! `meha-explore report OUT_DIR`.
//!
//! The page works offline: plotly.js is embedded from the `plotly` crate (feature
//! `plotly_embed_js`, about 4.6 MB of the file), the figures and data are JSON in the page,
//! and nothing is fetched. Sections appear when their data exists (a `designs.csv` for the
//! density view and the failure analysis; further columns as later features add them).
//!
//! What is read: `summary.json` (which names the grid or search file and its SHA-256), that
//! file itself (refused if it changed: the front designs' specs are rebuilt from it),
//! `pareto.csv`, and `designs.csv` in one parallel streaming pass ([`scan`]). What is
//! computed: the tracking traces and the sensitivities of the front designs ([`front`]),
//! their frequency responses ([`bode`]) and the thesis prototype's row. Nothing else of the
//! run is re-evaluated.
//!
//! A grid's designs are its indices; a search's are the values in its rows ([`space`]). A
//! search's report adds its history ([`history`]).

pub mod bode;
pub mod bounds;
pub mod details;
pub mod envelope;
pub mod figures;
pub mod front;
pub mod history;
pub mod html;
pub mod scan;
pub mod space;
pub mod table;

use crate::error::ExploreError;
use crate::grid::Grid;
use crate::output::{self, Summary};
use crate::schema::{Method, Schema};
use space::Space;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use crate::output::REPORT_HTML;

/// Front designs analysed (trace, sensitivity) at most; more are sampled evenly along the
/// front.
pub const MAX_DETAILS: usize = 60;

/// How to write a report.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// The grid file (default: the one `summary.json` names).
    pub grid: Option<PathBuf>,
    /// Worker threads for the scan and the analysis (0 = one per core).
    pub threads: usize,
}

/// What [`write()`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportInfo {
    /// The file written.
    pub path: PathBuf,
    /// Its size (bytes).
    pub bytes: u64,
    /// Wall time of the whole report (s).
    pub seconds: f64,
    /// Of which the analysis of the front designs: traces, sensitivities, Bode plots (s).
    pub front_analysis_s: f64,
    /// Of which, within the front analysis, the frequency responses (s).
    pub bode_s: f64,
    /// Of which the pass over `designs.csv` (s).
    pub scan_s: f64,
}

impl ReportInfo {
    /// Put the report's timings into a run's `summary.json` record (`report_s`,
    /// `front_analysis_s`, `bode_s`).
    pub fn record(&self, run: &mut crate::output::summary::RunInfo) {
        run.report_s = self.seconds;
        run.front_analysis_s = self.front_analysis_s;
        run.bode_s = self.bode_s;
    }
}

/// Significant digits of every number in the page's tables (the front table, the envelope
/// and Monte Carlo tables, a front design's details, which `report.js` formats alike): one
/// rule for a quantity wherever it is shown — 5, the digits that tell two front designs
/// apart without implying more than the model holds.
pub const TABLE_DIGITS: i32 = 5;

/// Everything the page shows.
pub struct Model<'a> {
    /// The run's summary.
    pub summary: &'a Summary,
    /// The searched space: the grid (re-read, same SHA-256) or the search's variables.
    pub grid: &'a Space<'a>,
    /// `pareto.csv`.
    pub front: &'a table::Table,
    /// The pass over `designs.csv`, when the run wrote it.
    pub scan: Option<&'a scan::Scan>,
    /// Analysed front designs; `detail_rows[k]` is the pareto row of `details[k]`.
    pub details: &'a [front::Details],
    /// Frequency responses of the analysed designs, `bode[k]` of `details[k]`.
    pub bode: &'a [bode::DesignBode],
    /// Time of the frequency responses (s; part of `front_analysis_s`).
    pub bode_s: f64,
    /// Pareto rows of the analysed designs.
    pub detail_rows: &'a [usize],
    /// The prototype's row (its axes on this grid's base design).
    pub prototype: Option<&'a crate::evaluate::Row>,
    /// Time of the front analysis (s).
    pub front_analysis_s: f64,
    /// `robust.csv`, when a Monte Carlo of this run wrote it.
    pub robust: Option<&'a table::Table>,
}

/// Why the page has no pass over `designs.csv`, naming what turned it off: the file's
/// `[output] designs_csv = false` (which holds whatever the flags), else `--pareto-only`
/// (or the library's `designs_csv = false`); or that the file listed in `summary.json` is
/// missing from the directory.
pub fn no_designs_csv(summary: &Summary, grid: &Space<'_>) -> &'static str {
    if summary.files.iter().any(|f| f == output::DESIGNS_CSV) {
        "designs.csv is missing from the directory"
    } else if !grid.schema().output().designs_csv {
        "designs.csv was not written ([output] designs_csv = false in the file)"
    } else {
        "designs.csv was not written (--pareto-only)"
    }
}

/// Read the grid file a summary names (or `path`), refusing one whose SHA-256 differs.
pub fn load_grid(summary: &Summary, path: Option<&Path>) -> Result<Grid, ExploreError> {
    Ok(Grid::from_schema(load_schema(summary, path)?)?)
}

/// Read the file (grid or search) a summary names (or `path`), refusing one whose SHA-256
/// differs.
pub fn load_schema(summary: &Summary, path: Option<&Path>) -> Result<Schema, ExploreError> {
    let p = path.map_or_else(|| PathBuf::from(&summary.grid.file), Path::to_path_buf);
    if !p.is_file() {
        return Err(ExploreError::Refused(format!(
            "summary.json names the grid file {} (sha256 {}), which is not found from {}; \
             pass its path with --grid (or skip the report with --no-report)",
            p.display(),
            summary.grid.sha256,
            std::env::current_dir().map_or_else(|_| "here".into(), |d| d.display().to_string())
        )));
    }
    let grid = Schema::from_path(&p)?;
    if grid.sha256() != summary.grid.sha256 {
        return Err(ExploreError::Refused(format!(
            "grid file {} changed since the run (sha256 now {}, the run's {}): the report \
             rebuilds the front designs from it; restore that file (or pass it with --grid) \
             or rerun the grid",
            p.display(),
            grid.sha256(),
            summary.grid.sha256
        )));
    }
    Ok(grid)
}

/// Rows `0..n` sampled evenly to at most `max` (first and last kept).
pub fn even_sample(n: usize, max: usize) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    let mut v: Vec<usize> = (0..max)
        .map(|k| (k as f64 * (n - 1) as f64 / (max - 1).max(1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

/// Write `dir/report.html` from the files of the run in `dir` (the grid or search file
/// re-read from the path `summary.json` names, or `opts.grid`).
pub fn write(dir: &Path, opts: &ReportOptions) -> Result<ReportInfo, ExploreError> {
    let summary = Summary::read(dir)?;
    if summary.search.is_some() {
        let schema = load_schema(&summary, opts.grid.as_deref())?;
        return write_for_search(dir, &schema, opts);
    }
    let grid = load_grid(&summary, opts.grid.as_deref())?;
    write_for(dir, &grid, opts)
}

/// [`write()`] with the grid in hand (a run's own grid, which may come from text and have no
/// file); refused when it is not the grid of the run in `dir`.
pub fn write_for(
    dir: &Path,
    grid: &Grid,
    opts: &ReportOptions,
) -> Result<ReportInfo, ExploreError> {
    write_space(dir, &Space::of_grid(grid), opts, None)
}

/// [`write_for`] with the pass over `designs.csv` already made: `scan` must be the scan of the
/// file in `dir` (a run builds it from the rows it writes, [`scan::RowScan`]).
pub(crate) fn write_for_scanned(
    dir: &Path,
    grid: &Grid,
    opts: &ReportOptions,
    scan: scan::Scan,
) -> Result<ReportInfo, ExploreError> {
    write_space(dir, &Space::of_grid(grid), opts, Some(scan))
}

/// [`write()`] for a search's directory with its file in hand; refused when `schema` is not
/// a search's file or not the file of the run in `dir`.
pub fn write_for_search(
    dir: &Path,
    schema: &Schema,
    opts: &ReportOptions,
) -> Result<ReportInfo, ExploreError> {
    if schema.search().method == Method::Grid {
        return Err(ExploreError::Refused(format!(
            "{}: describes a grid, not a search",
            schema.path().display()
        )));
    }
    write_space(dir, &Space::of_search(schema), opts, None)
}

fn write_space(
    dir: &Path,
    grid: &Space<'_>,
    opts: &ReportOptions,
    scanned: Option<scan::Scan>,
) -> Result<ReportInfo, ExploreError> {
    let t0 = Instant::now();
    let summary = Summary::read(dir)?;
    if summary.search.is_some() != grid.is_search() {
        return Err(ExploreError::Refused(format!(
            "{}: a {} run, not a {}",
            dir.display(),
            if grid.is_search() { "grid" } else { "search" },
            if grid.is_search() { "search" } else { "grid" }
        )));
    }
    if grid.sha256() != summary.grid.sha256 {
        return Err(ExploreError::Refused(format!(
            "{}: a run of another grid (sha256 {}, not {})",
            dir.display(),
            summary.grid.sha256,
            grid.sha256()
        )));
    }
    let front = table::Table::read(&dir.join(output::PARETO_CSV))?;
    let designs = dir.join(output::DESIGNS_CSV);
    let t_scan = Instant::now();
    let scan = if !(designs.is_file() && summary.files.iter().any(|f| f == output::DESIGNS_CSV)) {
        None
    } else if scanned.is_some() {
        scanned
    } else {
        Some(scan::scan(&designs, grid, opts.threads)?)
    };
    let scan_s = t_scan.elapsed().as_secs_f64();
    let t_front = Instant::now();
    let detail_rows = even_sample(front.rows.len(), MAX_DETAILS);
    let mut indices = Vec::new();
    let mut values = Vec::new();
    let mut base = Vec::new();
    for &r in &detail_rows {
        let bad = || {
            ExploreError::Refused(format!(
                "{}: row {} has no index or objective value",
                dir.join(output::PARETO_CSV).display(),
                r + 2
            ))
        };
        let i = front.index(r).ok_or_else(bad)?;
        let row_values = grid
            .axes()
            .iter()
            .map(|a| front.num(r, a.key))
            .collect::<Option<Vec<f64>>>();
        values.push(grid.values(i, row_values).ok_or_else(bad)?);
        indices.push(i);
        base.push(
            grid.objectives()
                .iter()
                .map(|o| front.num(r, &o.name))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(bad)?,
        );
    }
    let details = front::analyse(grid, &indices, &values, &base, opts.threads)?;
    let t_bode = Instant::now();
    let bode = bode::analyse(grid, &front, &detail_rows, &indices, &values, opts.threads)?;
    let bode_s = t_bode.elapsed().as_secs_f64();
    let prototype = front::prototype(grid);
    let front_analysis_s = t_front.elapsed().as_secs_f64();
    let robust_csv = dir.join(output::ROBUST_CSV);
    let robust = if summary.robust.is_some() && robust_csv.is_file() {
        Some(table::Table::read(&robust_csv)?)
    } else {
        None
    };
    let model = Model {
        summary: &summary,
        grid,
        front: &front,
        scan: scan.as_ref(),
        details: &details,
        bode: &bode,
        bode_s,
        detail_rows: &detail_rows,
        prototype: prototype.as_ref(),
        front_analysis_s,
        robust: robust.as_ref(),
    };
    let page = html::page(&model);
    let path = crate::output::write_atomic(dir, REPORT_HTML, &page)?;
    Ok(ReportInfo {
        path,
        bytes: page.len() as u64,
        seconds: t0.elapsed().as_secs_f64(),
        front_analysis_s,
        bode_s,
        scan_s,
    })
}

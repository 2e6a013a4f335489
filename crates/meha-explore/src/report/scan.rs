//! One streaming pass over `designs.csv` for the report: the objectives of every `ok`
//! design (for the density view and the parallel coordinates), the rejected designs that
//! have both plotted objectives (by reason), and the count of each violated limit or failed
//! constraint over every value of every axis ("where each limit bites").
//!
//! The file is split into byte ranges at line starts and the ranges are read in parallel
//! (rayon, csv `ByteRecord`s, no row kept): 1.3 GB and 1.5 M rows for `examples/grid.toml`.
//! Ranges are merged in file order, so the result does not depend on the thread count.
//! A grid's axis positions come from the index column (the grid's mixed radix), not from
//! parsing the value cells; a search's from its value cells ([`Positions`]), and a search's
//! scan also keeps every `ok` design's values and generation (its budget is small).
//!
//! A grid run that writes every row of its `designs.csv` itself (not resumed, not a shard)
//! makes the same scan from the rows in memory as it writes them (`RowScan`: the same
//! per-row count, `Part::add`, fed the values the written cells read back as), so its report
//! does not read the 1.3 GB back; `meha-explore report DIR` and merges read the file.

use super::space::{Positions, Space};
use crate::error::ExploreError;
use crate::evaluate::Row;
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::Path;

/// Bytes per parallel range (the last one is shorter).
const RANGE_BYTES: u64 = 32 << 20;

/// What kind of failure a limit is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum FailKind {
    /// A sizing limit (status `infeasible`).
    Limit,
    /// A `[[constraint]]` or the bandwidth criterion (status `rejected`).
    Constraint,
    /// The simulation diverged.
    Diverged,
    /// An error (invalid combination, non-finite value, panic).
    Error,
}

impl FailKind {
    /// Display name.
    pub fn name(self) -> &'static str {
        match self {
            FailKind::Limit => "sizing limit",
            FailKind::Constraint => "constraint",
            FailKind::Diverged => "diverged",
            FailKind::Error => "error",
        }
    }
}

/// One violated limit or failed constraint, over the scanned designs.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The quantity and the side of its bound (`required_motor_speed_rpm <=`).
    pub key: String,
    /// The smallest and largest bound met (a limit may depend on the design, e.g. the
    /// motor speed limit on the gear ratio).
    pub bound: Option<(f64, f64)>,
    /// Its kind.
    pub kind: FailKind,
    /// Designs that violate it (a design may violate several).
    pub designs: u64,
    /// Per axis, per value position: designs that violate it.
    pub per_axis: Vec<Vec<u64>>,
}

/// The result of [`scan`].
#[derive(Debug, Clone, Default)]
pub struct Scan {
    /// Rows read.
    pub rows: u64,
    /// Per axis, per value position: designs read.
    pub per_axis: Vec<Vec<u64>>,
    /// Index of every `ok` design, in file order.
    pub ok_index: Vec<u64>,
    /// Objectives of every `ok` design, `ok_index.len() × n_objectives`, row-major.
    pub ok_objectives: Vec<f64>,
    /// A search's: variable values of every `ok` design, `ok_index.len() × n_variables`,
    /// row-major (empty for a grid, whose values follow from the index).
    pub ok_values: Vec<f64>,
    /// A search's: the generation of every `ok` design (empty for a grid).
    pub ok_generation: Vec<u64>,
    /// Rejected designs with both plotted objectives: (index, failure position in
    /// `failures` of its first reason, x, y).
    pub rejected: Vec<(u64, usize, f64, f64)>,
    /// Every violated limit / failed constraint, most frequent first.
    pub failures: Vec<Failure>,
}

/// A limit's key from a reason: `q = v (must be <= b)` → `q <= b`; other reasons up to
/// their first `:` or ` is `.
pub fn limit_key(reason: &str) -> String {
    if let Some((q, rest)) = reason.split_once(" = ")
        && let Some(b) = rest
            .split_once("(must be ")
            .and_then(|(_, b)| b.strip_suffix(')'))
    {
        return format!("{q} {b}");
    }
    let r = reason.split(" is ").next().unwrap_or(reason);
    r.split(':').next().unwrap_or(r).to_owned()
}

impl Failure {
    /// `q <= b`, or `q <= b1…b2` when the bound varies over the designs.
    pub fn label(&self) -> String {
        match self.bound {
            Some((lo, hi)) if lo.to_bits() == hi.to_bits() => {
                format!("{} {}", self.key, crate::units::cell(lo, 6))
            }
            Some((lo, hi)) => format!(
                "{} {}…{}",
                self.key,
                crate::units::cell(lo, 6),
                crate::units::cell(hi, 6)
            ),
            None => self.key.clone(),
        }
    }
}

/// `q = v (must be <= b)` → (`q <=`, b); other reasons whole, without a bound.
fn split_bound(key: String) -> (String, Option<f64>) {
    if let Some((head, b)) = key.rsplit_once(' ')
        && (head.ends_with(" <=") || head.ends_with(" >="))
        && let Ok(b) = b.parse::<f64>()
    {
        return (head.to_owned(), Some(b));
    }
    (key, None)
}

/// Where the reason's quantity ends and what its bound is: `q = v (must be <= b)` → `q <= b`.
fn failure_key(reason: &str, status: &[u8]) -> (String, FailKind) {
    match status {
        b"infeasible" | b"rejected" => {
            let kind = if status == b"infeasible" {
                FailKind::Limit
            } else {
                FailKind::Constraint
            };
            (limit_key(reason), kind)
        }
        b"diverged" => {
            let mode = reason.split(':').next().unwrap_or("");
            (format!("diverged in {mode}"), FailKind::Diverged)
        }
        _ => {
            let what = reason.split(':').next().unwrap_or(reason);
            let what: String = what.chars().take(60).collect();
            (format!("error: {what}"), FailKind::Error)
        }
    }
}

/// One range's (or one chunk's) partial result; parts merge in file order ([`Merger`]).
#[derive(Default)]
pub(crate) struct Part {
    rows: u64,
    per_axis: Vec<Vec<u64>>,
    ok_index: Vec<u64>,
    ok_objectives: Vec<f64>,
    ok_values: Vec<f64>,
    ok_generation: Vec<u64>,
    rejected: Vec<(u64, String, f64, f64)>,
    failures: HashMap<String, PartFailure>,
}

impl Part {
    fn new(radix: &[u64]) -> Part {
        Part {
            per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
            ..Part::default()
        }
    }

    /// Count one design: its index, axis positions, status, reasons (`; `-separated, as in
    /// the CSV cell) and its cells' finite values by column (`cell`), and a search's
    /// generation.
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        layout: &Layout,
        index: u64,
        pos: &[usize],
        status: &[u8],
        reasons: &str,
        cell: impl Fn(usize) -> Option<f64>,
        generation: Option<u64>,
    ) {
        self.rows += 1;
        for (a, &p) in pos.iter().enumerate() {
            self.per_axis[a][p] += 1;
        }
        if status == b"ok" {
            self.ok_index.push(index);
            for &c in &layout.objectives {
                self.ok_objectives.push(cell(c).unwrap_or(f64::NAN));
            }
            for &c in &layout.values {
                self.ok_values.push(cell(c).unwrap_or(f64::NAN));
            }
            self.ok_generation.extend(generation);
            return;
        }
        let radix = &layout.radix;
        let mut first: Option<String> = None;
        for reason in reasons.split("; ").filter(|r| !r.is_empty()) {
            let (key, kind) = failure_key(reason, status);
            let (key, bound) = split_bound(key);
            let e = self
                .failures
                .entry(key.clone())
                .or_insert_with(|| PartFailure {
                    kind,
                    designs: 0,
                    per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
                    first: index,
                    last: index,
                    bound: None,
                });
            if let Some(b) = bound {
                e.bound = Some(e.bound.map_or((b, b), |(lo, hi)| (lo.min(b), hi.max(b))));
            }
            // A design listing the same limit twice (two modes) counts once.
            if e.last != index || e.designs == 0 {
                e.designs += 1;
                for (a, &p) in pos.iter().enumerate() {
                    e.per_axis[a][p] += 1;
                }
                e.last = index;
            }
            first.get_or_insert(key);
        }
        if status == b"rejected"
            && let (Some(k), [cx, cy, ..]) = (first, layout.objectives.as_slice())
            && let (Some(x), Some(y)) = (cell(*cx), cell(*cy))
        {
            self.rejected.push((index, k, x, y));
        }
    }
}

/// A failure's count within one range.
struct PartFailure {
    kind: FailKind,
    designs: u64,
    per_axis: Vec<Vec<u64>>,
    /// The first design that has it (orders the keys deterministically).
    first: u64,
    /// The last design counted (a design listing it twice counts once).
    last: u64,
    /// Smallest and largest bound.
    bound: Option<(f64, f64)>,
}

/// Column positions the scan needs.
struct Layout {
    status: usize,
    reasons: usize,
    objectives: Vec<usize>,
    /// Positions per axis.
    radix: Vec<u64>,
    /// A search's: the columns of the variables, how their values become positions, and
    /// the generation column (empty / `None` for a grid).
    values: Vec<usize>,
    positions: Vec<Positions>,
    generation: Option<usize>,
}

impl Layout {
    /// The columns of `grid`'s `designs.csv` the scan reads.
    fn of(grid: &Space<'_>, bad: &dyn Fn(String) -> ExploreError) -> Result<Layout, ExploreError> {
        let names = grid.header();
        let col = |n: &str| names.iter().position(|c| c == n);
        Ok(Layout {
            status: col("status").unwrap_or(0),
            reasons: col("reasons").unwrap_or(0),
            objectives: grid
                .objectives()
                .iter()
                .map(|o| col(&o.name).ok_or_else(|| bad(format!("no column {}", o.name))))
                .collect::<Result<_, _>>()?,
            radix: grid.positions().iter().map(|p| p.len() as u64).collect(),
            values: if grid.is_search() {
                grid.axes()
                    .iter()
                    .map(|a| col(a.key).ok_or_else(|| bad(format!("no column {}", a.key))))
                    .collect::<Result<_, _>>()?
            } else {
                Vec::new()
            },
            positions: grid.positions().to_vec(),
            generation: if grid.is_search() {
                col(crate::search_run::csv::GENERATION)
            } else {
                None
            },
        })
    }

    /// The axis positions of the design `index` whose row is `rec`.
    fn positions(&self, index: u64, rec: &csv::ByteRecord, out: &mut [usize]) {
        if self.values.is_empty() {
            grid_positions(&self.radix, index, out);
        } else {
            for ((slot, &c), p) in out.iter_mut().zip(&self.values).zip(&self.positions) {
                *slot = p.of(parse_f64(&rec[c]).unwrap_or(f64::NAN));
            }
        }
    }
}

/// A grid design's axis positions: its index in the grid's mixed radix (last axis fastest).
fn grid_positions(radix: &[u64], mut index: u64, out: &mut [usize]) {
    for (slot, &n) in out.iter_mut().zip(radix).rev() {
        *slot = (index % n) as usize;
        index /= n;
    }
}

fn parse_f64(cell: &[u8]) -> Option<f64> {
    std::str::from_utf8(cell)
        .ok()?
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

fn read_range(
    path: &Path,
    layout: &Layout,
    start: u64,
    end: u64,
    bad: &(dyn Fn(String) -> ExploreError + Sync),
) -> Result<Part, ExploreError> {
    let mut f = std::fs::File::open(path).map_err(ExploreError::io(path))?;
    f.seek(SeekFrom::Start(start))
        .map_err(ExploreError::io(path))?;
    let mut rd = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(BufReader::with_capacity(1 << 20, f.take(end - start)));
    let mut part = Part::new(&layout.radix);
    let mut pos = vec![0usize; layout.radix.len()];
    let mut rec = csv::ByteRecord::new();
    let need = layout
        .reasons
        .max(layout.objectives.iter().copied().max().unwrap_or(0))
        + 1;
    loop {
        match rd.read_byte_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(bad(format!("unreadable row: {e}"))),
        }
        if rec.len() < need {
            // A torn last row of an interrupted run: not a design.
            continue;
        }
        let index: u64 = std::str::from_utf8(&rec[0])
            .ok()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| {
                bad(format!(
                    "row with index cell {:?}",
                    String::from_utf8_lossy(&rec[0])
                ))
            })?;
        layout.positions(index, &rec, &mut pos);
        let generation = layout.generation.map(|c| {
            std::str::from_utf8(&rec[c])
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(0)
        });
        part.add(
            layout,
            index,
            &pos,
            &rec[layout.status],
            &String::from_utf8_lossy(&rec[layout.reasons]),
            |c| parse_f64(&rec[c]),
            generation,
        );
    }
    Ok(part)
}

/// Scan `path` (a `designs.csv` of `grid`, a grid's or a search's) with `threads` threads
/// (0 = one per core). Refuses a file whose header is not the run's.
pub fn scan(path: &Path, grid: &Space<'_>, threads: usize) -> Result<Scan, ExploreError> {
    let bad = |why: String| ExploreError::Refused(format!("{}: {why}", path.display()));
    let f = std::fs::File::open(path).map_err(ExploreError::io(path))?;
    let len = f.metadata().map_err(ExploreError::io(path))?.len();
    let mut r = BufReader::new(f);
    let mut header = Vec::new();
    r.read_until(b'\n', &mut header)
        .map_err(ExploreError::io(path))?;
    let expected = grid.header_line();
    if header != expected {
        return Err(bad(
            "its header is not the columns of this grid (another grid or meha version)".into(),
        ));
    }
    let layout = Layout::of(grid, &bad)?;
    // Range starts at line starts: the first line that starts at or after each cut.
    let body = header.len() as u64;
    let mut starts = vec![body];
    let mut cut = body + RANGE_BYTES;
    while cut < len {
        r.seek(SeekFrom::Start(cut - 1))
            .map_err(ExploreError::io(path))?;
        let mut skip = Vec::new();
        let n = r
            .read_until(b'\n', &mut skip)
            .map_err(ExploreError::io(path))? as u64;
        let s = cut - 1 + n;
        if s < len && s > *starts.last().unwrap_or(&0) {
            starts.push(s);
        }
        cut = s.max(cut) + RANGE_BYTES;
    }
    starts.push(len);
    let ranges: Vec<(u64, u64)> = starts.windows(2).map(|w| (w[0], w[1])).collect();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ExploreError::Refused(format!("cannot start {threads} threads: {e}")))?;
    let parts: Vec<Part> = pool.install(|| {
        ranges
            .par_iter()
            .map(|&(s, e)| read_range(path, &layout, s, e, &bad))
            .collect::<Result<_, _>>()
    })?;
    Ok(merge(parts, &layout.radix))
}

/// Merge the ranges' parts in file order.
fn merge(parts: Vec<Part>, radix: &[u64]) -> Scan {
    let mut m = Merger::new(radix);
    for p in parts {
        m.push(p);
    }
    m.finish()
}

/// Parts merged one at a time, in file order, into a [`Scan`] (the same result however the
/// rows were cut into parts).
pub(crate) struct Merger {
    out: Scan,
    radix: Vec<u64>,
    order: Vec<String>,
    acc: HashMap<String, Failure>,
    rejected: Vec<(u64, String, f64, f64)>,
}

impl Merger {
    fn new(radix: &[u64]) -> Merger {
        Merger {
            out: Scan {
                per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
                ..Scan::default()
            },
            radix: radix.to_vec(),
            order: Vec::new(),
            acc: HashMap::new(),
            rejected: Vec::new(),
        }
    }

    /// Add the part that follows the parts pushed so far in the file.
    pub(crate) fn push(&mut self, p: Part) {
        let out = &mut self.out;
        out.rows += p.rows;
        for (a, v) in p.per_axis.iter().enumerate() {
            for (i, c) in v.iter().enumerate() {
                out.per_axis[a][i] += c;
            }
        }
        out.ok_index.extend(p.ok_index);
        out.ok_objectives.extend(p.ok_objectives);
        out.ok_values.extend(p.ok_values);
        out.ok_generation.extend(p.ok_generation);
        // Keys in the order of their first design (deterministic for any split).
        let mut keys: Vec<(&String, &PartFailure)> = p.failures.iter().collect();
        keys.sort_by_key(|(_, v)| v.first);
        for (k, pf) in keys {
            let e = self.acc.entry(k.clone()).or_insert_with(|| {
                self.order.push(k.clone());
                Failure {
                    key: k.clone(),
                    bound: None,
                    kind: pf.kind,
                    designs: 0,
                    per_axis: self.radix.iter().map(|&n| vec![0; n as usize]).collect(),
                }
            });
            e.designs += pf.designs;
            if let Some((lo, hi)) = pf.bound {
                e.bound = Some(e.bound.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
            }
            for (a, v) in pf.per_axis.iter().enumerate() {
                for (i, c) in v.iter().enumerate() {
                    e.per_axis[a][i] += c;
                }
            }
        }
        self.rejected.extend(p.rejected);
    }

    /// The scan of every part pushed.
    pub(crate) fn finish(mut self) -> Scan {
        let mut failures: Vec<Failure> = self
            .order
            .iter()
            .filter_map(|k| self.acc.remove(k))
            .collect();
        failures.sort_by(|a, b| b.designs.cmp(&a.designs).then(a.key.cmp(&b.key)));
        let pos: HashMap<&str, usize> = failures
            .iter()
            .enumerate()
            .map(|(i, f)| (f.key.as_str(), i))
            .collect();
        self.out.rejected = self
            .rejected
            .into_iter()
            .map(|(i, k, x, y)| (i, pos.get(k.as_str()).copied().unwrap_or(0), x, y))
            .collect();
        self.out.failures = failures;
        self.out
    }
}

/// The scan of a grid's `designs.csv` made from its rows while a run writes them, so that the
/// run's report need not read the file back (≈ 5 % of a bandwidth-off `examples/grid.toml`).
/// A row counts exactly as its written line does: the same reasons text, and each cell the
/// value that the written digits read back as (`designs.csv` writes the shortest round trip
/// of `v + 0.0`; a cell left empty, i.e. a missing or non-finite value, reads as none).
pub(crate) struct RowScan {
    layout: Layout,
    /// Variables before `status`; output columns after `reasons` in `refs` order.
    variables: usize,
    refs: Vec<crate::outputs::OutputRef>,
}

impl RowScan {
    /// For the rows of `grid` (a grid, not a search).
    pub(crate) fn new(grid: &crate::grid::Grid) -> Result<RowScan, ExploreError> {
        let space = Space::of_grid(grid);
        let bad = |why: String| ExploreError::Refused(format!("designs.csv: {why}"));
        Ok(RowScan {
            layout: Layout::of(&space, &bad)?,
            variables: grid.schema().variables().len(),
            refs: grid.schema().layout().refs().to_vec(),
        })
    }

    /// An empty part.
    pub(crate) fn part(&self) -> Part {
        Part::new(&self.layout.radix)
    }

    /// The value that column `c` of `row`'s written line reads back as.
    fn cell(&self, row: &Row, c: usize) -> Option<f64> {
        let v = if (1..=self.variables).contains(&c) {
            row.values.get(c - 1).copied()
        } else if c > self.layout.reasons {
            self.refs
                .get(c - self.layout.reasons - 1)
                .and_then(|&r| row.output(r))
        } else {
            None
        };
        v.filter(|v| v.is_finite()).map(|v| v + 0.0)
    }

    /// Count `row` into `part` (rows in file order).
    pub(crate) fn add(&self, part: &mut Part, row: &Row) {
        let mut pos = vec![0usize; self.layout.radix.len()];
        grid_positions(&self.layout.radix, row.index, &mut pos);
        // The reasons cell as the CSV reader returns it (`write_row` turns line breaks into
        // spaces; its quoting reads back as the text).
        let reasons = row.reasons.join("; ").replace(['\n', '\r'], " ");
        part.add(
            &self.layout,
            row.index,
            &pos,
            row.status.name().as_bytes(),
            &reasons,
            |c| self.cell(row, c),
            None,
        );
    }

    /// A merger for the parts of this run's rows.
    pub(crate) fn merger(&self) -> Merger {
        Merger::new(&self.layout.radix)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::Status;
    use crate::grid::Grid;
    use crate::output::csv as out_csv;

    #[test]
    fn reasons_become_limit_keys() {
        assert_eq!(
            failure_key(
                "required_motor_speed_rpm = 5089.01 (must be <= 5000)",
                b"infeasible"
            ),
            (
                "required_motor_speed_rpm <= 5000".to_owned(),
                FailKind::Limit
            )
        );
        assert_eq!(
            split_bound("required_motor_speed_rpm <= 5000".to_owned()),
            ("required_motor_speed_rpm <=".to_owned(), Some(5000.0))
        );
        let f = Failure {
            key: "q <=".into(),
            bound: Some((4000.0, 8890.0)),
            kind: FailKind::Limit,
            designs: 1,
            per_axis: vec![],
        };
        assert_eq!(f.label(), "q <= 4000…8890");
        assert_eq!(
            failure_key(
                "active_damped_phase_lag_deg = 52.1 (must be <= 45)",
                b"rejected"
            ),
            (
                "active_damped_phase_lag_deg <= 45".to_owned(),
                FailKind::Constraint
            )
        );
        assert_eq!(
            failure_key("active-active: simulation diverged at t = 0.1", b"diverged").0,
            "diverged in active-active"
        );
    }

    /// The scan's counts are those of the CSV read whole, for any thread count and any
    /// cut of the file (ranges of 32 MB would give one range here, so the file is also
    /// scanned cut at every line by `read_range` directly).
    #[test]
    fn scan_counts_match_the_file_for_any_threads() {
        let g = Grid::parse(
            "[design]\nlead_mm = [0.5, 1.0, 2.0, 3.0]\nshaft_mm = [2.5, 3.0, 6.0]\nlever_mm = [20.0, 23.33]\n",
            Path::new("s.toml"),
        )
        .unwrap();
        let rows = crate::run::evaluate_range(&g, 0..g.len(), 1).unwrap();
        let mut text = out_csv::header_line(g.schema());
        let mut starts = Vec::new();
        for r in &rows {
            starts.push(text.len() as u64);
            out_csv::write_row(g.schema(), r, &mut text);
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("designs.csv");
        std::fs::write(&p, &text).unwrap();
        let space = Space::of_grid(&g);
        let a = scan(&p, &space, 1).unwrap();
        let b = scan(&p, &space, 3).unwrap();
        assert_eq!(a.rows, g.len());
        assert_eq!(a.ok_index, b.ok_index);
        let ok = rows
            .iter()
            .filter(|r| r.status == crate::Status::Ok)
            .count();
        assert_eq!(a.ok_index.len(), ok);
        assert_eq!(a.ok_objectives.len(), ok * 2);
        let infeasible = rows
            .iter()
            .filter(|r| r.status == crate::Status::Infeasible)
            .count() as u64;
        assert!(infeasible > 0, "the test grid must have infeasible designs");
        // Every infeasible design lists at least one limit; a limit's per-axis counts sum to
        // its design count on every axis.
        let limited: u64 = a.failures.iter().map(|f| f.designs).sum();
        assert!(limited >= infeasible);
        for f in &a.failures {
            for v in &f.per_axis {
                assert_eq!(v.iter().sum::<u64>(), f.designs, "{}", f.key);
            }
        }
        // Cut at every line: the same result as one range.
        let layout = Layout {
            status: 4,
            reasons: 5,
            objectives: vec![6, 6 + crate::outputs::SIZING_OUTPUTS.len() + 2],
            radix: vec![4, 3, 2],
            values: Vec::new(),
            positions: Vec::new(),
            generation: None,
        };
        let bad = |s: String| ExploreError::Refused(s);
        let mut parts = Vec::new();
        starts.push(text.len() as u64);
        for w in starts.windows(2) {
            parts.push(read_range(&p, &layout, w[0], w[1], &bad).unwrap());
        }
        let c = merge(parts, &layout.radix);
        assert_eq!(c.rows, a.rows);
        assert_eq!(c.ok_index, a.ok_index);
        assert_eq!(
            c.ok_objectives
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            a.ok_objectives
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        );
        assert_eq!(c.failures, a.failures);
        assert_eq!(c.per_axis, a.per_axis);
    }

    /// The scan a run builds from its rows in memory is the scan of the file it writes, bit
    /// for bit, however the rows are cut into parts: ok, infeasible and rejected rows (a
    /// constraint between the designs' RMS errors), two objectives of which one is a metric.
    #[test]
    fn rows_in_memory_scan_as_the_written_file() {
        let g = Grid::parse(
            "[design]\nlead_mm = [0.5, 1.0, 2.0, 3.0]\nshaft_mm = [2.5, 3.0, 6.0]\n\
             lever_mm = [20.0, 23.33]\n[[constraint]]\noutput = \"rms_error_deg\"\nmax = 3.0\n",
            Path::new("s.toml"),
        )
        .unwrap();
        let rows = crate::run::evaluate_range(&g, 0..g.len(), 1).unwrap();
        let mut text = out_csv::header_line(g.schema());
        for r in &rows {
            out_csv::write_row(g.schema(), r, &mut text);
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("designs.csv");
        std::fs::write(&p, &text).unwrap();
        let file = scan(&p, &Space::of_grid(&g), 2).unwrap();
        for status in [Status::Ok, Status::Infeasible, Status::Rejected] {
            assert!(
                rows.iter().any(|r| r.status == status),
                "the test grid must have {status:?} designs"
            );
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let rej = |s: &Scan| {
            s.rejected
                .iter()
                .map(|&(i, k, x, y)| (i, k, x.to_bits(), y.to_bits()))
                .collect::<Vec<_>>()
        };
        for part_rows in [1, 5, rows.len()] {
            let rs = RowScan::new(&g).unwrap();
            let mut m = rs.merger();
            for chunk in rows.chunks(part_rows) {
                let mut part = rs.part();
                for r in chunk {
                    rs.add(&mut part, r);
                }
                m.push(part);
            }
            let mem = m.finish();
            assert_eq!(mem.rows, file.rows);
            assert_eq!(mem.per_axis, file.per_axis);
            assert_eq!(mem.ok_index, file.ok_index);
            assert_eq!(bits(&mem.ok_objectives), bits(&file.ok_objectives));
            assert_eq!(mem.failures, file.failures);
            assert_eq!(rej(&mem), rej(&file));
            assert!(!mem.rejected.is_empty());
        }
    }
}

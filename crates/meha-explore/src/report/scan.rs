//! One streaming pass over `designs.csv` for the report: the objectives of every `ok`
//! design (for the density view and the parallel coordinates), the rejected designs that
//! have both plotted objectives (by reason), and the count of each violated limit or failed
//! constraint over every value of every axis ("where each limit bites").
//!
//! The file is split into byte ranges at line starts and the ranges are read in parallel
//! (rayon, csv `ByteRecord`s, no row kept): 1.3 GB and 1.5 M rows for `examples/grid.toml`.
//! Ranges are merged in file order, so the result does not depend on the thread count.
//! Axis positions come from the index column (the grid's mixed radix), not from parsing
//! the value cells.

use crate::error::ExploreError;
use crate::grid::Grid;
use crate::output::csv as out_csv;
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

/// One range's partial result.
#[derive(Default)]
struct Part {
    rows: u64,
    per_axis: Vec<Vec<u64>>,
    ok_index: Vec<u64>,
    ok_objectives: Vec<f64>,
    rejected: Vec<(u64, String, f64, f64)>,
    failures: HashMap<String, PartFailure>,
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
    radix: Vec<u64>,
}

impl Layout {
    fn positions(&self, mut index: u64, out: &mut [usize]) {
        for (slot, &n) in out.iter_mut().zip(&self.radix).rev() {
            *slot = (index % n) as usize;
            index /= n;
        }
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
    let radix = &layout.radix;
    let mut part = Part {
        per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
        ..Part::default()
    };
    let mut pos = vec![0usize; radix.len()];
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
        part.rows += 1;
        layout.positions(index, &mut pos);
        for (a, &p) in pos.iter().enumerate() {
            part.per_axis[a][p] += 1;
        }
        let status = &rec[layout.status];
        if status == b"ok" {
            part.ok_index.push(index);
            for &c in &layout.objectives {
                part.ok_objectives
                    .push(parse_f64(&rec[c]).unwrap_or(f64::NAN));
            }
            continue;
        }
        let reasons = String::from_utf8_lossy(&rec[layout.reasons]);
        let mut first: Option<String> = None;
        for reason in reasons.split("; ").filter(|r| !r.is_empty()) {
            let (key, kind) = failure_key(reason, status);
            let (key, bound) = split_bound(key);
            let e = part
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
            && let (Some(x), Some(y)) = (parse_f64(&rec[*cx]), parse_f64(&rec[*cy]))
        {
            part.rejected.push((index, k, x, y));
        }
    }
    Ok(part)
}

/// Scan `path` (a `designs.csv` of `grid`) with `threads` threads (0 = one per core).
/// Refuses a file whose header is not the grid's.
pub fn scan(path: &Path, grid: &Grid, threads: usize) -> Result<Scan, ExploreError> {
    let bad = |why: String| ExploreError::Refused(format!("{}: {why}", path.display()));
    let f = std::fs::File::open(path).map_err(ExploreError::io(path))?;
    let len = f.metadata().map_err(ExploreError::io(path))?.len();
    let mut r = BufReader::new(f);
    let mut header = Vec::new();
    r.read_until(b'\n', &mut header)
        .map_err(ExploreError::io(path))?;
    let expected = out_csv::header_line(grid.schema());
    if header != expected {
        return Err(bad(
            "its header is not the columns of this grid (another grid or meha version)".into(),
        ));
    }
    let names = out_csv::header(grid.schema());
    let col = |n: &str| names.iter().position(|c| c == n);
    let layout = Layout {
        status: col("status").unwrap_or(0),
        reasons: col("reasons").unwrap_or(0),
        objectives: grid
            .objectives()
            .iter()
            .map(|o| col(&o.name).ok_or_else(|| bad(format!("no column {}", o.name))))
            .collect::<Result<_, _>>()?,
        radix: grid.axes().iter().map(|a| a.values.len() as u64).collect(),
    };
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
    let mut out = Scan {
        per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
        ..Scan::default()
    };
    let mut order: Vec<String> = Vec::new();
    let mut acc: HashMap<String, Failure> = HashMap::new();
    let mut rejected = Vec::new();
    for p in parts {
        out.rows += p.rows;
        for (a, v) in p.per_axis.iter().enumerate() {
            for (i, c) in v.iter().enumerate() {
                out.per_axis[a][i] += c;
            }
        }
        out.ok_index.extend(p.ok_index);
        out.ok_objectives.extend(p.ok_objectives);
        // Keys in the order of their first design (deterministic for any split).
        let mut keys: Vec<(&String, &PartFailure)> = p.failures.iter().collect();
        keys.sort_by_key(|(_, v)| v.first);
        for (k, pf) in keys {
            let (kind, n, per_axis) = (&pf.kind, pf.designs, &pf.per_axis);
            let bound = pf.bound;
            let e = acc.entry(k.clone()).or_insert_with(|| {
                order.push(k.clone());
                Failure {
                    key: k.clone(),
                    bound: None,
                    kind: *kind,
                    designs: 0,
                    per_axis: radix.iter().map(|&n| vec![0; n as usize]).collect(),
                }
            });
            e.designs += n;
            if let Some((lo, hi)) = bound {
                e.bound = Some(e.bound.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
            }
            for (a, v) in per_axis.iter().enumerate() {
                for (i, c) in v.iter().enumerate() {
                    e.per_axis[a][i] += c;
                }
            }
        }
        rejected.extend(p.rejected);
    }
    let mut failures: Vec<Failure> = order.iter().filter_map(|k| acc.remove(k)).collect();
    failures.sort_by(|a, b| b.designs.cmp(&a.designs).then(a.key.cmp(&b.key)));
    let pos: HashMap<&str, usize> = failures
        .iter()
        .enumerate()
        .map(|(i, f)| (f.key.as_str(), i))
        .collect();
    out.rejected = rejected
        .into_iter()
        .map(|(i, k, x, y)| (i, pos.get(k.as_str()).copied().unwrap_or(0), x, y))
        .collect();
    out.failures = failures;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let a = scan(&p, &g, 1).unwrap();
        let b = scan(&p, &g, 3).unwrap();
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
}

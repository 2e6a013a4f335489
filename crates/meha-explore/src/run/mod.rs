//! Running a grid: fixed-size index chunks evaluated in parallel with rayon, written in index
//! order, so the output is byte-identical for any thread count.
//!
//! Memory does not grow with the grid: a batch of chunks is evaluated, its rows are formatted
//! (in parallel, inside the chunk), then appended whole to `designs.csv` in chunk order and
//! dropped. The Pareto front is kept incrementally — front(A ∪ B) = front(front(A) ∪ front(B))
//! — so only the front's rows, a bounded sample of `ok` designs for the plot and the counts
//! stay in memory. Because whole chunks are appended in index order, an interrupted run's
//! `designs.csv` is always a prefix of the full one at a chunk boundary (the basis for resume).

use crate::error::ExploreError;
use crate::evaluate::{Candidate, Evaluator, Row, Status};
use crate::grid::Grid;
use crate::output::{self, Counts, PlotData, Summary, csv as out_csv};
use crate::outputs::OutputRef;
use crate::pareto;
use crate::report::scan::{Part, RowScan};
use crate::schema::Direction;
use rayon::prelude::*;
use std::io::Write;
use std::ops::Range;
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

mod dir;
pub use dir::{LOCK_FILE, lock_dir};
pub(crate) use dir::{
    finish, first_files, front_points, open, open_designs, write_checkpoint, write_first_summary,
    write_pareto, write_plot,
};

/// Designs per chunk: the unit of parallel work and of writing. Fixed (never derived from
/// the thread count) so that nothing about the output depends on scheduling.
pub const CHUNK: u64 = 256;

/// Default designs per batch: evaluated in parallel between two writes and checkpoints.
pub const DEFAULT_BATCH_DESIGNS: u64 = 65_536;

/// The checkpoint of an unfinished run (removed when the run completes).
pub const CHECKPOINT_JSON: &str = ".checkpoint.json";

/// Largest number of `ok` designs sampled for the plot's cloud.
pub const CLOUD_POINTS: u64 = 20_000;

/// Default cap on the designs of one run without `--yes`.
pub const DEFAULT_MAX_DESIGNS: u64 = 10_000_000;

/// How to run a grid to disk.
#[derive(Debug, Clone)]
#[allow(clippy::struct_excessive_bools)] // independent switches, each a CLI flag
pub struct RunOptions {
    /// Output directory (created if needed).
    pub out_dir: PathBuf,
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    /// Write `designs.csv` (every design). `pareto.csv`, `summary.json`, `pareto.svg` are
    /// always written.
    pub designs_csv: bool,
    /// Draw a progress bar on stderr (the binary sets it when stderr is a terminal and
    /// `--quiet` is not given).
    pub progress: bool,
    /// Overwrite an output directory that holds a different run.
    pub force: bool,
    /// Designs allowed without `yes`.
    pub max_designs: u64,
    /// Allow more than `max_designs`.
    pub yes: bool,
    /// `Some((k, n))`: evaluate only the k-th (1-based) of n contiguous index ranges.
    pub shard: Option<(u64, u64)>,
    /// Set to stop after the batch in flight (Ctrl-C): the outputs are flushed, the summary
    /// is marked incomplete and [`ExploreError::Interrupted`] is returned.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Continue an interrupted run in `out_dir` from its checkpoint instead of starting over;
    /// the final files are byte-identical to an uninterrupted run's.
    pub resume: bool,
    /// Designs per batch (rounded up to whole chunks): the unit of writing and
    /// checkpointing. Does not change any output. A search checkpoints after the
    /// generation that completes this many evaluations since its last checkpoint.
    pub batch_designs: u64,
    /// Stop as if interrupted after this many batches of this session (time-boxed runs on a
    /// shared machine, and tests of resume); for a search, generations.
    pub stop_after_batches: Option<u64>,
    /// Write `report.html` when the run completes (not for a shard: its merge writes it).
    pub report: bool,
}

impl RunOptions {
    /// Defaults: every core, `designs.csv` on, no progress bar, no force, the default cap.
    pub fn new(out_dir: impl Into<PathBuf>) -> RunOptions {
        RunOptions {
            out_dir: out_dir.into(),
            threads: 0,
            designs_csv: true,
            progress: false,
            force: false,
            max_designs: DEFAULT_MAX_DESIGNS,
            yes: false,
            shard: None,
            cancel: None,
            resume: false,
            batch_designs: DEFAULT_BATCH_DESIGNS,
            stop_after_batches: None,
            report: true,
        }
    }
}

/// `meha-out/<grid name>/` or the grid's `[output] directory`; a shard's default is the
/// `shard-K-of-N/` directory inside it.
pub fn default_out_dir(grid: &Grid, shard: Option<(u64, u64)>) -> PathBuf {
    let base = grid
        .output()
        .directory
        .clone()
        .unwrap_or_else(|| Path::new("meha-out").join(grid.name()));
    match shard {
        Some((k, n)) => base.join(format!("shard-{k}-of-{n}")),
        None => base,
    }
}

/// Index range `[start, end)` of shard `k` (1-based) of `n` over `len` designs.
pub fn shard_range(len: u64, k: u64, n: u64) -> Result<Range<u64>, ExploreError> {
    if n == 0 || k == 0 || k > n {
        return Err(ExploreError::Refused(format!(
            "--shard {k}/{n}: K must be in 1..=N and N at least 1"
        )));
    }
    let at = |i: u64| (u128::from(len) * u128::from(i) / u128::from(n)) as u64;
    Ok(at(k - 1)..at(k))
}

pub(crate) fn pool(threads: usize) -> Result<rayon::ThreadPool, ExploreError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| ExploreError::Refused(format!("cannot start {threads} threads: {e}")))
}

fn chunks(range: &Range<u64>) -> Vec<Range<u64>> {
    let mut v = Vec::new();
    let mut s = range.start;
    while s < range.end {
        let e = (s + CHUNK).min(range.end);
        v.push(s..e);
        s = e;
    }
    v
}

/// Evaluate `range` of `grid` in memory on `threads` threads (0 = one per core), rows in
/// index order; the same rows for any thread count. For Dask-style chunked use from Python.
pub fn evaluate_range(
    grid: &Grid,
    range: Range<u64>,
    threads: usize,
) -> Result<Vec<Row>, ExploreError> {
    if range.end > grid.len() || range.start > range.end {
        return Err(ExploreError::IndexOutOfRange {
            index: range.end.max(range.start),
            len: grid.len(),
        });
    }
    let ev = Evaluator::new(grid.schema());
    let parts: Vec<Vec<Row>> = pool(threads)?.install(|| {
        chunks(&range)
            .into_par_iter()
            .map(|c| ev.evaluate_batch(c.map(|i| Candidate::of_grid(grid, i)).collect()))
            .collect()
    });
    Ok(parts.into_iter().flatten().collect())
}

/// A front member with its formatted CSV line.
#[derive(Debug, Clone)]
pub(crate) struct FrontEntry {
    pub(crate) index: u64,
    pub(crate) objectives: Vec<f64>,
    pub(crate) line: Vec<u8>,
}

/// front(entries), keeping index order.
pub(crate) fn reduce_front(entries: Vec<FrontEntry>, maximize: &[bool]) -> Vec<FrontEntry> {
    if entries.len() <= 1 {
        return entries;
    }
    let flat: Vec<f64> = entries
        .iter()
        .flat_map(|e| e.objectives.iter().copied())
        .collect();
    let keep = pareto::front(&flat, maximize);
    let mut entries: Vec<Option<FrontEntry>> = entries.into_iter().map(Some).collect();
    keep.into_iter().filter_map(|i| entries[i].take()).collect()
}

/// Sort the final front in the order of `pareto.csv` ([`pareto::csv_cmp`]).
pub(crate) fn sort_front(front: &mut [FrontEntry]) {
    front.sort_by(|a, b| pareto::csv_cmp((a.objectives[0], a.index), (b.objectives[0], b.index)));
}

/// Stride of the deterministic cloud sample over a grid of `len` designs.
pub(crate) fn cloud_stride(len: u64) -> u64 {
    len.div_ceil(CLOUD_POINTS).max(1)
}

/// The chunks of one batch, in order (`None`: skipped after Ctrl-C).
type BatchOut = Vec<Option<ChunkOut>>;

struct ChunkOut {
    bytes: Vec<u8>,
    counts: Counts,
    simulated: u64,
    front: Vec<FrontEntry>,
    cloud: Vec<(u64, f64, f64)>,
    prototype: Option<(f64, f64)>,
    /// The report's count of these rows (when the run builds it, [`Ctx::scan`]).
    scan: Option<Part>,
}

struct Ctx<'g> {
    grid: &'g Grid,
    ev: Evaluator<'g>,
    maximize: Vec<bool>,
    plot_refs: Option<(OutputRef, OutputRef)>,
    stride: u64,
    prototype: Option<u64>,
    designs_csv: bool,
    /// Set when this run's report will read every row of `designs.csv` from this run:
    /// the report's pass over the file is then made here, from the rows in memory.
    scan: Option<RowScan>,
}

impl Ctx<'_> {
    fn chunk(&self, r: Range<u64>) -> ChunkOut {
        let mut out = ChunkOut {
            bytes: Vec::with_capacity(if self.designs_csv {
                1200 * CHUNK as usize
            } else {
                0
            }),
            counts: Counts::default(),
            simulated: 0,
            front: Vec::new(),
            cloud: Vec::new(),
            prototype: None,
            scan: self.scan.as_ref().map(RowScan::part),
        };
        let designs = r.map(|i| Candidate::of_grid(self.grid, i)).collect();
        for row in self.ev.evaluate_batch(designs) {
            let i = row.index;
            out.counts.add(row.status);
            if row.metrics.iter().any(Option::is_some) {
                out.simulated += 1;
            }
            let start = out.bytes.len();
            if self.designs_csv {
                out_csv::write_row(self.grid.schema(), &row, &mut out.bytes);
            }
            if let (Some(s), Some(p)) = (&self.scan, out.scan.as_mut()) {
                s.add(p, &row);
            }
            if let Some((rx, ry)) = self.plot_refs {
                let xy = || Some((row.output(rx)?, row.output(ry)?));
                if Some(i) == self.prototype {
                    out.prototype = xy().filter(|(x, y)| x.is_finite() && y.is_finite());
                }
                if row.status == Status::Ok
                    && i % self.stride == 0
                    && let Some((x, y)) = xy()
                {
                    out.cloud.push((i, x, y));
                }
            }
            if row.status == Status::Ok
                && let Some(obj) = row.objectives.clone()
            {
                // The row's line in designs.csv when that was just written (the same bytes:
                // formatting a row again was ≈ 1/6 of write_row's instructions in a shard).
                let line = if self.designs_csv {
                    out.bytes[start..].to_vec()
                } else {
                    let mut line = Vec::new();
                    out_csv::write_row(self.grid.schema(), &row, &mut line);
                    line
                };
                out.front.push(FrontEntry {
                    index: i,
                    objectives: obj,
                    line,
                });
            }
        }
        out.front = reduce_front(std::mem::take(&mut out.front), &self.maximize);
        out
    }
}

/// Shard-local plot data, stored as `shard.json` so that `merge` can redraw the plot.
/// Floats are stored as their IEEE bits: a JSON round trip must not move them by an ulp.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(crate) struct ShardData {
    pub(crate) cloud: Vec<(u64, u64, u64)>,
    pub(crate) prototype: Option<(u64, u64)>,
}

impl ShardData {
    pub(crate) fn from_plot(p: &PlotData) -> ShardData {
        ShardData {
            cloud: p
                .cloud
                .iter()
                .map(|&(i, x, y)| (i, x.to_bits(), y.to_bits()))
                .collect(),
            prototype: p.prototype.map(|(x, y)| (x.to_bits(), y.to_bits())),
        }
    }

    pub(crate) fn cloud(&self) -> impl Iterator<Item = (u64, f64, f64)> + '_ {
        self.cloud
            .iter()
            .map(|&(i, x, y)| (i, f64::from_bits(x), f64::from_bits(y)))
    }

    pub(crate) fn prototype(&self) -> Option<(f64, f64)> {
        self.prototype
            .map(|(x, y)| (f64::from_bits(x), f64::from_bits(y)))
    }
}

/// Everything needed to continue a run after its last whole batch.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Checkpoint {
    sha256: String,
    shard: Option<(u64, u64)>,
    range: (u64, u64),
    chunk: u64,
    designs_csv: bool,
    /// First index not yet evaluated (a chunk boundary).
    next_index: u64,
    /// Length of `designs.csv` up to `next_index`.
    designs_bytes: u64,
    counts: Counts,
    simulated: u64,
    /// Front so far: index, objective bits, CSV line.
    front: Vec<(u64, Vec<u64>, String)>,
    plot: ShardData,
}

impl Checkpoint {
    fn write(&self, dir: &Path) -> Result<(), ExploreError> {
        write_checkpoint(dir, self)
    }
}

#[allow(clippy::too_many_arguments)]
fn checkpoint_now(
    grid: &Grid,
    opts: &RunOptions,
    range: &Range<u64>,
    designs_csv: bool,
    next_index: u64,
    designs_bytes: u64,
    summary: &Summary,
    front: &[FrontEntry],
    plot: &PlotData,
) -> Checkpoint {
    Checkpoint {
        sha256: grid.sha256().to_owned(),
        shard: opts.shard,
        range: (range.start, range.end),
        chunk: CHUNK,
        designs_csv,
        next_index,
        designs_bytes,
        counts: summary.counts,
        simulated: summary.simulated,
        front: front
            .iter()
            .map(|e| {
                (
                    e.index,
                    e.objectives.iter().map(|v| v.to_bits()).collect(),
                    String::from_utf8_lossy(&e.line).into_owned(),
                )
            })
            .collect(),
        plot: ShardData::from_plot(plot),
    }
}

/// Load the checkpoint of an interrupted run of this grid, shard and range in `dir`.
fn load_checkpoint(
    dir: &Path,
    grid: &Grid,
    opts: &RunOptions,
    range: &Range<u64>,
    designs_csv: bool,
) -> Result<Checkpoint, ExploreError> {
    let refuse =
        |why: &str| ExploreError::Refused(format!("cannot resume in {}: {why}", dir.display()));
    let s = Summary::read(dir).map_err(|_| refuse("no summary.json of a run there"))?;
    if s.grid.sha256 != grid.sha256()
        || s.shard != opts.shard
        || s.range != (range.start, range.end)
    {
        return Err(refuse(
            "it holds a run of another grid file, shard or range",
        ));
    }
    if s.complete {
        return Err(refuse("that run is complete (nothing to resume)"));
    }
    let p = dir.join(CHECKPOINT_JSON);
    let text = std::fs::read_to_string(&p).map_err(|_| refuse("no checkpoint"))?;
    let c: Checkpoint = serde_json::from_str(&text).map_err(|_| refuse("damaged checkpoint"))?;
    if c.chunk != CHUNK || c.designs_csv != designs_csv || c.sha256 != grid.sha256() {
        return Err(refuse(
            "the checkpoint was written with other settings (--pareto-only or version)",
        ));
    }
    Ok(c)
}

/// Evaluate a grid (or one shard of it) to disk: `designs.csv` (unless turned off),
/// `pareto.csv`, `summary.json`, `pareto.svg` (with two or more objectives) and, for a
/// shard, `shard.json`. Every check (cap, directory) happens before any file is written.
pub fn run(grid: &Grid, opts: &RunOptions) -> Result<Summary, ExploreError> {
    let t0 = Instant::now();
    let range = match opts.shard {
        Some((k, n)) => shard_range(grid.len(), k, n)?,
        None => 0..grid.len(),
    };
    let count = range.end - range.start;
    if count > opts.max_designs && !opts.yes {
        return Err(ExploreError::Refused(format!(
            "{count} designs is more than the cap of {} without --yes (a grid of {} designs: \
             check the axes, or pass --yes, --max-designs N or --shard K/N)",
            opts.max_designs,
            grid.len()
        )));
    }
    let pool = pool(opts.threads)?;
    let dir = &opts.out_dir;
    let designs_csv = opts.designs_csv && grid.output().designs_csv;
    // The lock is held until the run returns.
    let (checkpoint, _lock) = open(opts, grid.sha256(), &range, || {
        load_checkpoint(dir, grid, opts, &range, designs_csv)
    })?;
    let mut summary = Summary::new(grid, opts.shard, (range.start, range.end));
    write_first_summary(dir, &summary)?;

    let maximize: Vec<bool> = grid
        .objectives()
        .iter()
        .map(|o| o.direction == Direction::Max)
        .collect();
    let plot_refs = (grid.objectives().len() >= 2).then(|| {
        let r = |i: usize| {
            grid.schema()
                .layout()
                .resolve(&grid.objectives()[i].name)
                .unwrap_or(OutputRef::Sizing(0))
        };
        (r(0), r(1))
    });
    let ctx = Ctx {
        grid,
        ev: Evaluator::new(grid.schema()),
        maximize: maximize.clone(),
        plot_refs,
        stride: cloud_stride(grid.len()),
        prototype: grid.prototype_index(),
        designs_csv,
        // A resumed run's designs.csv holds rows of an earlier process: the report reads it.
        // (RowScan::new fails only where the file's scan would fail too, with the reason.)
        scan: (designs_csv && opts.report && opts.shard.is_none() && checkpoint.is_none())
            .then(|| RowScan::new(grid).ok())
            .flatten(),
    };
    let mut scanned = ctx.scan.as_ref().map(RowScan::merger);

    let designs_path = dir.join(output::DESIGNS_CSV);
    let mut designs_bytes: u64 = 0;
    let mut designs = if designs_csv {
        let (w, len) = open_designs(
            &designs_path,
            &out_csv::header_line(grid.schema()),
            checkpoint.as_ref().map(|c| c.designs_bytes),
        )?;
        designs_bytes = len;
        Some(w)
    } else {
        None
    };

    let bar = progress_bar(
        opts.progress,
        count,
        "{elapsed_precise} [{bar:40}] {human_pos}/{human_len} designs  {per_sec}  ETA {eta}",
    );

    let start = checkpoint.as_ref().map_or(range.start, |c| c.next_index);
    let all = chunks(&(start..range.end));
    let mut front: Vec<FrontEntry> = Vec::new();
    let mut plot = PlotData {
        x_name: grid
            .objectives()
            .first()
            .map(|o| o.name.clone())
            .unwrap_or_default(),
        y_name: grid
            .objectives()
            .get(1)
            .map(|o| o.name.clone())
            .unwrap_or_default(),
        ..PlotData::default()
    };
    if let Some(c) = checkpoint {
        summary.counts = c.counts;
        summary.simulated = c.simulated;
        front = c
            .front
            .into_iter()
            .map(|(index, obj, line)| FrontEntry {
                index,
                objectives: obj.into_iter().map(f64::from_bits).collect(),
                line: line.into_bytes(),
            })
            .collect();
        plot.cloud = c.plot.cloud().collect();
        plot.prototype = c.plot.prototype();
        if let Some(b) = &bar {
            b.set_position(summary.counts.total());
        }
    }
    if start == range.start {
        checkpoint_now(
            grid,
            opts,
            &range,
            designs_csv,
            start,
            designs_bytes,
            &summary,
            &front,
            &plot,
        )
        .write(dir)?;
    }
    // A row holds every condition's columns: fewer designs per batch keep the batch's
    // memory (its formatted rows) what it is without conditions. No output depends on it.
    let runs = grid.schema().layout().runs() as u64;
    let batch_chunks = (opts.batch_designs.div_ceil(CHUNK) / runs).max(1) as usize;
    let mut interrupted = false;
    // Absorb one evaluated batch: rows to designs.csv, counts, front, plot, then the
    // checkpoint that points just past what is on disk. Returns whether the batch was cut
    // short by Ctrl-C (only its prefix of finished chunks is kept).
    let mut absorb =
        |batch: &[Range<u64>], outs: Vec<Option<ChunkOut>>| -> Result<bool, ExploreError> {
            let done = outs.iter().take_while(|o| o.is_some()).count();
            let mut candidates = std::mem::take(&mut front);
            for o in outs.into_iter().take(done).flatten() {
                if let Some(w) = designs.as_mut() {
                    w.write_all(&o.bytes)
                        .map_err(ExploreError::io(&designs_path))?;
                    designs_bytes += o.bytes.len() as u64;
                }
                summary.counts.merge(&o.counts);
                summary.simulated += o.simulated;
                if let (Some(m), Some(p)) = (scanned.as_mut(), o.scan) {
                    m.push(p);
                }
                candidates.extend(o.front);
                plot.cloud.extend(o.cloud);
                if o.prototype.is_some() {
                    plot.prototype = o.prototype;
                }
            }
            front = reduce_front(candidates, &maximize);
            // Whole batch on disk, then the checkpoint that points just past it.
            if let Some(w) = designs.as_mut() {
                w.flush().map_err(ExploreError::io(&designs_path))?;
            }
            let next = match batch.get(done) {
                Some(c) => c.start,
                None => batch.last().map_or(start, |c| c.end),
            };
            checkpoint_now(
                grid,
                opts,
                &range,
                designs_csv,
                next,
                designs_bytes,
                &summary,
                &front,
                &plot,
            )
            .write(dir)?;
            Ok(done < batch.len())
        };
    // Chunks are evaluated by the pool in a sliding window, in any order, and absorbed here in
    // index order a batch at a time (write + checkpoint): no core waits at a batch boundary
    // for the last chunk of the batch or for the disk. At most about one batch of finished
    // chunks is held (the window), whatever the grid size.
    let todo: &[Range<u64>] = match opts.stop_after_batches {
        Some(n) if (n as usize).saturating_mul(batch_chunks) < all.len() => {
            interrupted = true;
            &all[..n as usize * batch_chunks]
        }
        _ => &all,
    };
    // Set when the run stops early (I/O error, Ctrl-C): the chunks still queued return at once.
    let stop = AtomicBool::new(false);
    let cancelled = || {
        stop.load(Ordering::SeqCst)
            || opts
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::SeqCst))
    };
    let window = batch_chunks.max(4 * pool.current_num_threads());
    let mut failure: Option<ExploreError> = None;
    let mut panicked = None;
    pool.in_place_scope(|scope| {
        let (tx, rx) = std::sync::mpsc::channel::<(usize, std::thread::Result<Option<ChunkOut>>)>();
        let spawn = |i: usize| {
            let tx = tx.clone();
            let (ctx, bar, c) = (&ctx, &bar, todo[i].clone());
            scope.spawn(move |_| {
                // A chunk not started when Ctrl-C arrives is skipped; only the prefix of
                // finished chunks is kept, so the files stay a prefix of the full ones. A
                // panic outside the per-design guard is handed to the receiver, which would
                // otherwise wait for this chunk forever.
                let o = std::panic::catch_unwind(AssertUnwindSafe(|| {
                    (!cancelled()).then(|| ctx.chunk(c))
                }));
                if let (Some(b), Ok(Some(o))) = (bar, &o) {
                    b.inc(o.counts.total());
                }
                let _ = tx.send((i, o));
            });
        };
        let mut next = 0;
        while next < todo.len() && next < window {
            spawn(next);
            next += 1;
        }
        let mut waiting: std::collections::BTreeMap<usize, Option<ChunkOut>> =
            std::collections::BTreeMap::new();
        let mut batch: BatchOut = Vec::with_capacity(batch_chunks);
        let (mut batch_start, mut absorbed) = (0, 0);
        'receive: while absorbed < todo.len() {
            let Ok((i, o)) = rx.recv() else { break };
            let o = match o {
                Ok(o) => o,
                Err(payload) => {
                    panicked = Some(payload);
                    break 'receive;
                }
            };
            waiting.insert(i, o);
            while let Some(o) = waiting.remove(&absorbed) {
                batch.push(o);
                absorbed += 1;
                if next < todo.len() {
                    spawn(next);
                    next += 1;
                }
                if batch.len() == batch_chunks || absorbed == todo.len() {
                    match absorb(&todo[batch_start..absorbed], std::mem::take(&mut batch)) {
                        Ok(false) => batch_start = absorbed,
                        Ok(true) => {
                            interrupted = true;
                            break 'receive;
                        }
                        Err(e) => {
                            failure = Some(e);
                            break 'receive;
                        }
                    }
                }
            }
        }
        stop.store(true, Ordering::SeqCst);
    });
    if let Some(payload) = panicked {
        std::panic::resume_unwind(payload);
    }
    if let Some(e) = failure {
        return Err(e);
    }
    if let Some(mut w) = designs.take() {
        w.flush().map_err(ExploreError::io(&designs_path))?;
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    sort_front(&mut front);
    let mut files = first_files(designs_csv);
    write_pareto(dir, out_csv::header_line(grid.schema()), &front, &mut files)?;
    plot.front = front_points(&front);
    if opts.shard.is_some() {
        let data = ShardData::from_plot(&plot);
        let p = dir.join(output::SHARD_JSON);
        std::fs::write(&p, serde_json::to_string(&data).unwrap_or_default() + "\n")
            .map_err(ExploreError::io(&p))?;
        files.push(output::SHARD_JSON.to_owned());
    }
    write_plot(
        dir,
        output::PARETO_SVG,
        output::plot::render(&plot),
        &mut files,
    )?;
    summary.pareto_size = front.len() as u64;
    let threads = pool.current_num_threads();
    let report = (opts.report && !interrupted && opts.shard.is_none()).then_some(|| {
        let o = crate::report::ReportOptions {
            grid: None,
            threads,
        };
        match scanned {
            Some(m) => crate::report::write_for_scanned(dir, grid, &o, m.finish()),
            None => crate::report::write_for(dir, grid, &o),
        }
    });
    finish(dir, summary, files, report, interrupted, threads, t0, count)
}

/// A progress bar on stderr of `len` steps drawn with `template`, when `show`.
pub(crate) fn progress_bar(show: bool, len: u64, template: &str) -> Option<indicatif::ProgressBar> {
    show.then(|| {
        let b = indicatif::ProgressBar::with_draw_target(
            Some(len),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    })
}

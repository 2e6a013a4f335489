//! The output directory of a run to disk, grid or search: opening it (refused while another
//! run holds its lock or when it holds another run; cleared, or reopened for `--resume`),
//! `designs.csv` opened for appending, and the end of the run — `pareto.csv`, the plots,
//! `summary.json` with its timings, `report.html` and the checkpoint's removal — in one
//! place for both paths ([`super::run`], [`crate::search_run::disk::run`]).

use super::{CHECKPOINT_JSON, FrontEntry, RunOptions};
use crate::error::ExploreError;
use crate::output::{self, Summary, summary::RunInfo};
use crate::report::ReportInfo;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::Range;
use std::path::Path;
use std::time::Instant;

/// The lock file of an output directory: held (an OS file lock) by the run or merge writing
/// into it, so that a second one is refused instead of interleaving its files. Left in place
/// (removing it would race with a run that has just opened it); the lock, not the file, is
/// what counts.
pub const LOCK_FILE: &str = ".meha.lock";

/// Hold the lock of output directory `dir` (which must exist) until the returned file is
/// dropped; refused while another run or merge holds it.
pub fn lock_dir(dir: &Path) -> Result<std::fs::File, ExploreError> {
    let p = dir.join(LOCK_FILE);
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&p)
        .map_err(|e| {
            ExploreError::Refused(format!(
                "cannot lock output directory {}: {e}",
                dir.display()
            ))
        })?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(std::fs::TryLockError::WouldBlock) => Err(ExploreError::Refused(format!(
            "output directory {} is in use by another meha run or merge (it holds the lock              {}); wait for it to finish, or choose another --out",
            dir.display(),
            p.display()
        ))),
        Err(std::fs::TryLockError::Error(e)) => Err(ExploreError::Refused(format!(
            "cannot lock output directory {}: {e}",
            dir.display()
        ))),
    }
}

/// Refuse an output directory that holds a different run (unless `force`), create it, lock
/// it, and clear the files of a previous run of the same file (SHA-256 `sha256`; a grid or
/// a search). Returns the held lock.
fn prepare_dir(
    dir: &Path,
    sha256: &str,
    opts: &RunOptions,
    range: &Range<u64>,
) -> Result<std::fs::File, ExploreError> {
    let ours = [
        output::DESIGNS_CSV,
        output::PARETO_CSV,
        output::SUMMARY_JSON,
        output::PARETO_SVG,
        output::CONVERGENCE_SVG,
        output::REPORT_HTML,
        output::SHARD_JSON,
        output::ROBUST_CSV,
        CHECKPOINT_JSON,
    ];
    if dir.exists() && !opts.force {
        if !dir.is_dir() {
            return Err(ExploreError::Refused(format!(
                "output path {} exists and is not a directory",
                dir.display()
            )));
        }
        if dir.join(output::SUMMARY_JSON).exists() {
            let same = Summary::read(dir).ok().filter(|s| {
                s.grid.sha256 == sha256
                    && s.shard == opts.shard
                    && s.range == (range.start, range.end)
            });
            if same.is_none() {
                return Err(ExploreError::Refused(format!(
                    "output directory {} holds a different run (another grid file, shard or \
                     version); choose another --out or pass --force to overwrite it",
                    dir.display()
                )));
            }
        } else if let Some(f) = ours.iter().find(|f| dir.join(f).exists()) {
            return Err(ExploreError::Refused(format!(
                "output directory {} holds {f} but no summary.json (not a meha run, or a \
                 damaged one); choose another --out or pass --force",
                dir.display()
            )));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        ExploreError::Refused(format!(
            "cannot create output directory {}: {e}",
            dir.display()
        ))
    })?;
    let lock = lock_dir(dir)?;
    for f in ours {
        let p = dir.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| {
                ExploreError::Refused(format!("cannot replace {}: {e}", p.display()))
            })?;
        }
    }
    Ok(lock)
}

/// Open `opts.out_dir` for a run over `range` of the file with SHA-256 `sha256`. With
/// `opts.resume`: lock the directory (when it exists) and `load` its checkpoint; otherwise
/// [`prepare_dir`] (refuse, create, lock, clear). Returns the checkpoint (`None` for a fresh
/// run) and the lock, held until it is dropped.
pub(crate) fn open<C>(
    opts: &RunOptions,
    sha256: &str,
    range: &Range<u64>,
    load: impl FnOnce() -> Result<C, ExploreError>,
) -> Result<(Option<C>, Option<File>), ExploreError> {
    let dir = &opts.out_dir;
    if opts.resume {
        let lock = if dir.is_dir() {
            Some(lock_dir(dir)?)
        } else {
            None
        };
        Ok((Some(load()?), lock))
    } else {
        Ok((None, Some(prepare_dir(dir, sha256, opts, range)?)))
    }
}

/// Write `checkpoint` (a grid's or a search's) as `dir/.checkpoint.json`, atomically.
pub(crate) fn write_checkpoint(
    dir: &Path,
    checkpoint: &impl serde::Serialize,
) -> Result<(), ExploreError> {
    output::write_atomic(
        dir,
        CHECKPOINT_JSON,
        serde_json::to_string(checkpoint).unwrap_or_default(),
    )
    .map(drop)
}

/// Write the first `summary.json` of a run (nothing evaluated yet): the test that the
/// directory is writable, before any design.
pub(crate) fn write_first_summary(dir: &Path, summary: &Summary) -> Result<(), ExploreError> {
    summary.write(dir).map_err(|e| {
        ExploreError::Refused(format!(
            "output directory {} is not writable: {e}",
            dir.display()
        ))
    })
}

/// `designs.csv` at `path` opened for appending, flushed, and its length: with `resume_at`
/// (the checkpoint's length) truncated to it — whatever a killed run wrote after its last
/// checkpoint is dropped — else created with `header`.
pub(crate) fn open_designs(
    path: &Path,
    header: &[u8],
    resume_at: Option<u64>,
) -> Result<(BufWriter<File>, u64), ExploreError> {
    let (mut w, len) = if let Some(len) = resume_at {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(ExploreError::io(path))?;
        f.set_len(len).map_err(ExploreError::io(path))?;
        let mut w = BufWriter::with_capacity(1 << 20, f);
        std::io::Seek::seek(&mut w, std::io::SeekFrom::End(0)).map_err(ExploreError::io(path))?;
        (w, len)
    } else {
        let f = File::create(path).map_err(ExploreError::io(path))?;
        let mut w = BufWriter::with_capacity(1 << 20, f);
        w.write_all(header).map_err(ExploreError::io(path))?;
        (w, header.len() as u64)
    };
    w.flush().map_err(ExploreError::io(path))?;
    Ok((w, len))
}

/// The files a finished run lists first: `designs.csv` when it was written.
pub(crate) fn first_files(designs_csv: bool) -> Vec<String> {
    if designs_csv {
        vec![output::DESIGNS_CSV.to_owned()]
    } else {
        Vec::new()
    }
}

/// Write `pareto.csv`: `header`, then the sorted front's lines; listed in `files`.
pub(crate) fn write_pareto(
    dir: &Path,
    header: Vec<u8>,
    front: &[FrontEntry],
    files: &mut Vec<String>,
) -> Result<(), ExploreError> {
    let p = dir.join(output::PARETO_CSV);
    let mut bytes = header;
    for e in front {
        bytes.extend_from_slice(&e.line);
    }
    std::fs::write(&p, bytes).map_err(ExploreError::io(&p))?;
    files.push(output::PARETO_CSV.to_owned());
    Ok(())
}

/// Write `dir/name` (a plot; nothing when there is none to draw) and list it in `files`.
pub(crate) fn write_plot(
    dir: &Path,
    name: &str,
    svg: Option<String>,
    files: &mut Vec<String>,
) -> Result<(), ExploreError> {
    if let Some(svg) = svg {
        let p = dir.join(name);
        std::fs::write(&p, svg).map_err(ExploreError::io(&p))?;
        files.push(name.to_owned());
    }
    Ok(())
}

/// The front's first two objectives, the points of `pareto.svg`.
pub(crate) fn front_points(front: &[FrontEntry]) -> Vec<(f64, f64)> {
    front
        .iter()
        .filter_map(|e| Some((*e.objectives.first()?, *e.objectives.get(1)?)))
        .collect()
}

/// The end of a run of `total` designs (a grid's range, a search's budget) begun at `t0`
/// on `threads` threads, its result files written and listed in `files`: `summary.json`
/// (complete unless `interrupted`, with the run's timings) and, when `report` is given (not
/// for an interrupted run or a shard), `report.html` written by it from the files, its time
/// recorded in `summary.json` but not in `wall_time_s`. An interrupted run returns
/// [`ExploreError::Interrupted`] and keeps its checkpoint; a complete one removes it.
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish(
    dir: &Path,
    mut summary: Summary,
    mut files: Vec<String>,
    report: Option<impl FnOnce() -> Result<ReportInfo, ExploreError>>,
    interrupted: bool,
    threads: usize,
    t0: Instant,
    total: u64,
) -> Result<Summary, ExploreError> {
    if report.is_some() {
        files.push(output::REPORT_HTML.to_owned());
    }
    files.push(output::SUMMARY_JSON.to_owned());
    summary.files = files;
    summary.complete = !interrupted;
    let wall = t0.elapsed().as_secs_f64();
    summary.run = RunInfo::measured(&summary, Some(threads), wall, 0);
    summary.write(dir)?;
    if let Some(write) = report {
        write()?.record(&mut summary.run);
        summary.write(dir)?;
    }
    if interrupted {
        return Err(ExploreError::Interrupted {
            done: summary.counts.total(),
            total,
        });
    }
    let p = dir.join(CHECKPOINT_JSON);
    if p.exists() {
        std::fs::remove_file(&p).map_err(ExploreError::io(&p))?;
    }
    Ok(summary)
}

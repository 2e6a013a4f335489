//! `merge`: combine the directories of `--shard 1/N … N/N` into exactly the files one run
//! writes (`summary.json` differs only in its `run` timing object).
//!
//! `designs.csv` is the shards' bodies concatenated in shard order (the shards are
//! contiguous index ranges); `pareto.csv` is the front of the union of the shard fronts
//! (front(A ∪ B) = front(front(A) ∪ front(B))), re-sorted; the plot is redrawn from the
//! shards' `shard.json` samples, which use the same global sampling as a single run.

use crate::error::ExploreError;
use crate::output::{self, PlotData, Summary};
use crate::run::{FrontEntry, ShardData, reduce_front, sort_front};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

fn refused(msg: String) -> ExploreError {
    ExploreError::Refused(msg)
}

/// Merge shard directories into `out` (refused if `out` holds a different run, unless
/// `force`). Every shard must be complete, of the same grid file, and together cover
/// `1/N … N/N` exactly once.
/// No `report.html` (the CLI's `merge` writes one: [`merge_with`]).
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<Summary, ExploreError> {
    merge_with(dirs, out, force, None)
}

/// [`merge`], and `report.html` written with `report` (`None`: no report); the report
/// re-reads the grid file the shards' `summary.json` names (or `report.grid`).
pub fn merge_with(
    dirs: &[PathBuf],
    out: &Path,
    force: bool,
    report: Option<&crate::report::ReportOptions>,
) -> Result<Summary, ExploreError> {
    if dirs.is_empty() {
        return Err(refused("merge needs at least one shard directory".into()));
    }
    let mut shards: Vec<(Summary, &PathBuf)> = Vec::new();
    for d in dirs {
        let s = Summary::read(d)?;
        if !s.complete {
            return Err(refused(format!(
                "{}: the shard is incomplete (summary.json says \"complete\": false); rerun it",
                d.display()
            )));
        }
        if s.shard.is_none() {
            return Err(refused(format!(
                "{}: not a shard directory (no --shard)",
                d.display()
            )));
        }
        shards.push((s, d));
    }
    shards.sort_by_key(|(s, _)| s.shard);
    let first = shards[0].0.clone();
    let n = first.shard.map_or(0, |s| s.1);
    for (i, (s, d)) in shards.iter().enumerate() {
        if s.grid.sha256 != first.grid.sha256 {
            return Err(refused(format!(
                "{}: a shard of another grid file (sha256 {} vs {})",
                d.display(),
                s.grid.sha256,
                first.grid.sha256
            )));
        }
        if s.shard != Some((i as u64 + 1, n)) {
            let have: Vec<String> = shards
                .iter()
                .filter_map(|(s, _)| s.shard.map(|(k, n)| format!("{k}/{n}")))
                .collect();
            return Err(refused(format!(
                "shards must be 1/{n} … {n}/{n}, each once; got {}",
                have.join(", ")
            )));
        }
        if s.files.contains(&output::DESIGNS_CSV.to_owned())
            != first.files.contains(&output::DESIGNS_CSV.to_owned())
        {
            return Err(refused(format!(
                "{}: some shards have designs.csv and some do not (--pareto-only)",
                d.display()
            )));
        }
    }
    if shards.len() as u64 != n {
        let have: Vec<String> = shards
            .iter()
            .filter_map(|(s, _)| s.shard.map(|(k, n)| format!("{k}/{n}")))
            .collect();
        return Err(refused(format!(
            "shards must be 1/{n} … {n}/{n}, each once; got {} ({} missing)",
            have.join(", "),
            n - shards.len() as u64
        )));
    }
    if out.join(output::SUMMARY_JSON).exists() && !force {
        let same = Summary::read(out)
            .ok()
            .filter(|s| s.grid.sha256 == first.grid.sha256 && s.shard.is_none());
        if same.is_none() {
            return Err(refused(format!(
                "output directory {} holds a different run; choose another --out or pass --force",
                out.display()
            )));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| {
        refused(format!(
            "cannot create output directory {}: {e}",
            out.display()
        ))
    })?;
    // Held until the merge returns.
    let _lock = crate::run::lock_dir(out)?;
    for f in [
        output::DESIGNS_CSV,
        output::PARETO_CSV,
        output::PARETO_SVG,
        output::REPORT_HTML,
        output::SHARD_JSON,
    ] {
        let p = out.join(f);
        if p.exists() {
            std::fs::remove_file(&p).map_err(ExploreError::io(&p))?;
        }
    }

    let mut files = Vec::new();
    // designs.csv: header once, bodies in shard order.
    if first.files.contains(&output::DESIGNS_CSV.to_owned()) {
        let dst = out.join(output::DESIGNS_CSV);
        let mut w = std::io::BufWriter::with_capacity(
            1 << 20,
            std::fs::File::create(&dst).map_err(ExploreError::io(&dst))?,
        );
        let mut header0: Option<String> = None;
        for (_, d) in &shards {
            let src = d.join(output::DESIGNS_CSV);
            let mut r = BufReader::with_capacity(
                1 << 20,
                std::fs::File::open(&src).map_err(ExploreError::io(&src))?,
            );
            let mut header = String::new();
            r.read_line(&mut header).map_err(ExploreError::io(&src))?;
            match &header0 {
                None => {
                    w.write_all(header.as_bytes())
                        .map_err(ExploreError::io(&dst))?;
                    header0 = Some(header);
                }
                Some(h) if *h != header => {
                    return Err(refused(format!(
                        "{}: header differs from shard 1",
                        src.display()
                    )));
                }
                Some(_) => {}
            }
            std::io::copy(&mut r, &mut w).map_err(ExploreError::io(&dst))?;
        }
        w.flush().map_err(ExploreError::io(&dst))?;
        files.push(output::DESIGNS_CSV.to_owned());
    }

    // pareto.csv: front of the union of fronts.
    let maximize: Vec<bool> = first
        .objectives
        .iter()
        .map(|o| o.direction == "max")
        .collect();
    let mut header0: Option<String> = None;
    let mut candidates: Vec<FrontEntry> = Vec::new();
    for (_, d) in &shards {
        let src = d.join(output::PARETO_CSV);
        let text = std::fs::read_to_string(&src).map_err(ExploreError::io(&src))?;
        let mut lines = text.split_inclusive('\n');
        let header = lines.next().unwrap_or("").to_owned();
        let names: Vec<&str> = header.trim_end().split(',').collect();
        let cols: Vec<usize> = first
            .objectives
            .iter()
            .map(|o| {
                names
                    .iter()
                    .position(|n| *n == o.name)
                    .ok_or_else(|| refused(format!("{}: no column {}", src.display(), o.name)))
            })
            .collect::<Result<_, _>>()?;
        if header0.get_or_insert_with(|| header.clone()) != &header {
            return Err(refused(format!(
                "{}: header differs from shard 1",
                src.display()
            )));
        }
        for line in lines {
            // Front rows are `ok`: their reasons cell is empty, so no cell is quoted.
            let cells: Vec<&str> = line.trim_end().split(',').collect();
            let bad = || refused(format!("{}: malformed row {line:?}", src.display()));
            let index: u64 = cells.first().and_then(|c| c.parse().ok()).ok_or_else(bad)?;
            let objectives = cols
                .iter()
                .map(|&c| cells.get(c).and_then(|v| v.parse::<f64>().ok()))
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(bad)?;
            candidates.push(FrontEntry {
                index,
                objectives,
                line: line.as_bytes().to_vec(),
            });
        }
    }
    let mut front = reduce_front(candidates, &maximize);
    sort_front(&mut front);
    let mut bytes = header0.unwrap_or_default().into_bytes();
    for e in &front {
        bytes.extend_from_slice(&e.line);
    }
    let p = out.join(output::PARETO_CSV);
    std::fs::write(&p, bytes).map_err(ExploreError::io(&p))?;
    files.push(output::PARETO_CSV.to_owned());

    // The plot, from the shards' samples.
    let mut plot = PlotData {
        x_name: first
            .objectives
            .first()
            .map(|o| o.name.clone())
            .unwrap_or_default(),
        y_name: first
            .objectives
            .get(1)
            .map(|o| o.name.clone())
            .unwrap_or_default(),
        ..PlotData::default()
    };
    for (_, d) in &shards {
        let src = d.join(output::SHARD_JSON);
        let text = std::fs::read_to_string(&src).map_err(ExploreError::io(&src))?;
        let data: ShardData =
            serde_json::from_str(&text).map_err(|e| refused(format!("{}: {e}", src.display())))?;
        plot.cloud.extend(data.cloud());
        if data.prototype.is_some() {
            plot.prototype = data.prototype();
        }
    }
    plot.front = front
        .iter()
        .filter_map(|e| Some((*e.objectives.first()?, *e.objectives.get(1)?)))
        .collect();
    if first.objectives.len() >= 2
        && let Some(svg) = output::plot::render(&plot)
    {
        let p = out.join(output::PARETO_SVG);
        std::fs::write(&p, svg).map_err(ExploreError::io(&p))?;
        files.push(output::PARETO_SVG.to_owned());
    }
    if report.is_some() {
        files.push(output::REPORT_HTML.to_owned());
    }
    files.push(output::SUMMARY_JSON.to_owned());

    let mut summary = first.clone();
    summary.shard = None;
    summary.range = (0, first.grid.designs);
    summary.counts = output::Counts::default();
    summary.simulated = 0;
    let mut wall = 0.0;
    for (s, _) in &shards {
        summary.counts.merge(&s.counts);
        summary.simulated += s.simulated;
        wall += s.run.wall_time_s;
    }
    summary.pareto_size = front.len() as u64;
    summary.files = files;
    summary.complete = true;
    summary.run = output::summary::RunInfo::measured(&summary, None, wall, shards.len() as u64);
    summary.write(out)?;
    if let Some(opts) = report {
        let r = crate::report::write(out, opts)?;
        r.record(&mut summary.run);
        summary.write(out)?;
    }
    Ok(summary)
}

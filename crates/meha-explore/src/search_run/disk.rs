//! A search run to an output directory: the files of a grid run (`designs.csv` with a
//! `generation` column, `pareto.csv`, `summary.json` with its `search` object, `pareto.svg`,
//! `report.html` with the search's history) and `convergence.svg`, the hypervolume over the
//! evaluations.
//!
//! **Checkpoints.** Before the first generation, after the generation that completes
//! [`RunOptions::batch_designs`] evaluations since the last checkpoint, and when the run
//! stops early, `.checkpoint.json` records the search's state (its population and its
//! random streams' positions are functions of the seed and the generation), the front, the
//! history, the plot sample and the length of `designs.csv` there. `designs.csv` is flushed
//! after every generation. Ctrl-C / SIGTERM (the `cancel` flag) lets the generation in flight
//! finish, then checkpoints at that generation boundary and returns
//! [`ExploreError::Interrupted`]; `--resume` truncates `designs.csv` to the checkpoint, restores
//! the state and goes on, so the final files equal an uninterrupted run's byte for byte
//! (`summary.json` but for its `run` timing object).

use super::problem::{self, Overrides};
use super::{SearchRun, SearchState, csv};
use crate::error::ExploreError;
use crate::output::summary::{ConstraintInfo, GridInfo, ObjectiveInfo, RunInfo};
use crate::output::{self, Counts, PlotData, Summary};
use crate::run::{self, CHECKPOINT_JSON, RunOptions, lock_dir, prepare_dir, sort_front};
use crate::schema::Schema;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// What `.checkpoint.json` holds for a search.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Checkpoint {
    /// Always `"nsga2"`: a grid's checkpoint is refused.
    method: String,
    sha256: String,
    designs_csv: bool,
    /// Length of `designs.csv` at this generation boundary.
    designs_bytes: u64,
    state: SearchState,
}

impl Checkpoint {
    fn write(&self, dir: &Path) -> Result<(), ExploreError> {
        output::write_atomic(
            dir,
            CHECKPOINT_JSON,
            serde_json::to_string(self).unwrap_or_default(),
        )
        .map(drop)
    }
}

/// The summary of a search of `schema` with a budget of `budget` evaluations, before any.
pub fn skeleton(schema: &Schema, budget: u64) -> Summary {
    let p = problem::problem(schema).ok();
    Summary {
        meha_version: env!("CARGO_PKG_VERSION").to_owned(),
        complete: false,
        grid: GridInfo {
            name: schema.name().to_owned(),
            file: schema.path().display().to_string(),
            sha256: schema.sha256().to_owned(),
            designs: budget,
            axes: schema
                .variables()
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let levels = p
                        .as_ref()
                        .and_then(|p| p.variables().get(i)?.levels())
                        .unwrap_or(0);
                    (format!("{}.{}", v.section, v.key), levels)
                })
                .collect(),
        },
        shard: None,
        range: (0, budget),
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
        conditions: output::summary::condition_infos(schema),
        rest_start: schema.layout().rest(),
        prototype_index: None,
        files: Vec::new(),
        run: RunInfo::default(),
        robust: None,
        search: None,
    }
}

/// Fill `summary`'s counts, front size and `search` object from `search`.
pub fn fill(summary: &mut Summary, search: &SearchRun<'_>) {
    let t = search.tracker();
    summary.counts = t.counts;
    summary.simulated = t.simulated;
    summary.pareto_size = t.front().len() as u64;
    summary.search = Some(search.info());
}

/// Load the checkpoint of an interrupted search of `schema` in `dir`.
fn load_checkpoint(
    dir: &Path,
    schema: &Schema,
    budget: u64,
    designs_csv: bool,
) -> Result<Checkpoint, ExploreError> {
    let refuse =
        |why: &str| ExploreError::Refused(format!("cannot resume in {}: {why}", dir.display()));
    let s = Summary::read(dir).map_err(|_| refuse("no summary.json of a run there"))?;
    if s.grid.sha256 != schema.sha256() || s.shard.is_some() || s.range != (0, budget) {
        return Err(refuse("it holds a run of another file"));
    }
    if s.complete {
        return Err(refuse("that run is complete (nothing to resume)"));
    }
    let p = dir.join(CHECKPOINT_JSON);
    let text = std::fs::read_to_string(&p).map_err(|_| refuse("no checkpoint"))?;
    let c: Checkpoint = serde_json::from_str(&text).map_err(|_| refuse("damaged checkpoint"))?;
    if c.method != crate::schema::Method::Nsga2.name()
        || c.designs_csv != designs_csv
        || c.sha256 != schema.sha256()
    {
        return Err(refuse(
            "the checkpoint was written with other settings (--pareto-only or version)",
        ));
    }
    Ok(c)
}

/// Run the search of `schema` (`[search] method = "nsga2"`) into `opts.out_dir`. Every
/// check (shard, cap, directory) happens before any file is written.
pub fn run(schema: &Schema, opts: &RunOptions) -> Result<Summary, ExploreError> {
    let t0 = Instant::now();
    if let Some((k, n)) = opts.shard {
        return Err(ExploreError::Refused(format!(
            "--shard {k}/{n}: a search cannot be sharded (each generation is bred from the \
             one before, so its designs are not known in advance); run it whole with \
             --threads, or split the question into several search files"
        )));
    }
    let settings = problem::settings(schema, Overrides::default())?;
    let budget = settings.max_evaluations();
    if budget > opts.max_designs && !opts.yes {
        return Err(ExploreError::Refused(format!(
            "a budget of {budget} evaluations is more than the cap of {} without --yes \
             (check [search] generations / evaluations, or pass --yes or --max-designs N)",
            opts.max_designs
        )));
    }
    let pool = run::pool(opts.threads)?;
    let dir = &opts.out_dir;
    let designs_csv = opts.designs_csv && schema.output().designs_csv;
    let (checkpoint, _lock) = if opts.resume {
        let lock = if dir.is_dir() {
            Some(lock_dir(dir)?)
        } else {
            None
        };
        (
            Some(load_checkpoint(dir, schema, budget, designs_csv)?),
            lock,
        )
    } else {
        (
            None,
            Some(prepare_dir(dir, schema.sha256(), opts, &(0..budget))?),
        )
    };
    let (mut search, designs_bytes) = match checkpoint {
        Some(c) => (
            SearchRun::from_state(schema, c.state, true)
                .map_err(|e| ExploreError::Refused(format!("cannot resume: {e}")))?,
            Some(c.designs_bytes),
        ),
        None => (SearchRun::new(schema, Overrides::default(), true)?, None),
    };
    let mut summary = skeleton(schema, budget);
    fill(&mut summary, &search);
    summary.write(dir).map_err(|e| {
        ExploreError::Refused(format!(
            "output directory {} is not writable: {e}",
            dir.display()
        ))
    })?;

    let designs_path = dir.join(output::DESIGNS_CSV);
    let mut written: u64 = 0;
    let mut designs = if designs_csv {
        let mut w = if let Some(len) = designs_bytes {
            // Drop whatever was written after the last checkpoint (a killed run).
            let f = std::fs::OpenOptions::new()
                .write(true)
                .open(&designs_path)
                .map_err(ExploreError::io(&designs_path))?;
            f.set_len(len).map_err(ExploreError::io(&designs_path))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
            std::io::Seek::seek(&mut w, std::io::SeekFrom::End(0))
                .map_err(ExploreError::io(&designs_path))?;
            written = len;
            w
        } else {
            let f =
                std::fs::File::create(&designs_path).map_err(ExploreError::io(&designs_path))?;
            let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
            let h = csv::header_line(schema);
            w.write_all(&h).map_err(ExploreError::io(&designs_path))?;
            written = h.len() as u64;
            w
        };
        w.flush().map_err(ExploreError::io(&designs_path))?;
        Some(w)
    } else {
        None
    };
    let checkpoint = |search: &SearchRun<'_>, written: u64| {
        Checkpoint {
            method: crate::schema::Method::Nsga2.name().to_owned(),
            sha256: schema.sha256().to_owned(),
            designs_csv,
            designs_bytes: written,
            state: search.state(),
        }
        .write(dir)
    };
    if designs_bytes.is_none() {
        checkpoint(&search, written)?;
    }

    let bar = opts.progress.then(|| {
        let b = indicatif::ProgressBar::with_draw_target(
            Some(budget),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {human_pos}/{human_len} evaluations  {per_sec}  \
             ETA {eta}  {msg}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_position(search.nsga2().evaluations());
        b
    });
    let cancelled = || {
        opts.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::SeqCst))
    };
    let mut since_checkpoint: u64 = 0;
    let mut session: u64 = 0;
    let mut interrupted = false;
    while !search.is_done() {
        if cancelled() || opts.stop_after_batches.is_some_and(|n| session >= n) {
            interrupted = true;
            break;
        }
        let Some(g) = search.step(&pool)? else { break };
        session += 1;
        since_checkpoint += g.rows.len() as u64;
        if let (Some(w), Some(lines)) = (designs.as_mut(), &g.lines) {
            for l in lines {
                w.write_all(l).map_err(ExploreError::io(&designs_path))?;
                written += l.len() as u64;
            }
            w.flush().map_err(ExploreError::io(&designs_path))?;
        }
        if let Some(b) = &bar {
            b.set_position(search.nsga2().evaluations());
            b.set_message(format!(
                "generation {}, front {}",
                g.generation,
                search.tracker().front().len()
            ));
        }
        if since_checkpoint >= opts.batch_designs && !search.is_done() {
            checkpoint(&search, written)?;
            since_checkpoint = 0;
        }
    }
    if let Some(mut w) = designs.take() {
        w.flush().map_err(ExploreError::io(&designs_path))?;
    }
    if interrupted {
        checkpoint(&search, written)?;
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    let mut front = search.tracker().front().to_vec();
    sort_front(&mut front);
    let mut files = Vec::new();
    if designs_csv {
        files.push(output::DESIGNS_CSV.to_owned());
    }
    let p = dir.join(output::PARETO_CSV);
    let mut bytes = csv::header_line(schema);
    for e in &front {
        bytes.extend_from_slice(&e.line);
    }
    std::fs::write(&p, bytes).map_err(ExploreError::io(&p))?;
    files.push(output::PARETO_CSV.to_owned());
    let name = |i: usize| {
        schema
            .objectives()
            .get(i)
            .map(|o| o.name.clone())
            .unwrap_or_default()
    };
    let plot = PlotData {
        x_name: name(0),
        y_name: name(1),
        cloud: search.tracker().cloud().to_vec(),
        front: front
            .iter()
            .filter_map(|e| Some((*e.objectives.first()?, *e.objectives.get(1)?)))
            .collect(),
        prototype: None,
    };
    if schema.objectives().len() >= 2
        && let Some(svg) = output::plot::render(&plot)
    {
        let p = dir.join(output::PARETO_SVG);
        std::fs::write(&p, svg).map_err(ExploreError::io(&p))?;
        files.push(output::PARETO_SVG.to_owned());
    }
    fill(&mut summary, &search);
    if let Some(info) = &summary.search
        && let Some(svg) = output::convergence::render(info)
    {
        let p = dir.join(output::CONVERGENCE_SVG);
        std::fs::write(&p, svg).map_err(ExploreError::io(&p))?;
        files.push(output::CONVERGENCE_SVG.to_owned());
    }
    let report = opts.report && !interrupted;
    if report {
        files.push(output::REPORT_HTML.to_owned());
    }
    files.push(output::SUMMARY_JSON.to_owned());
    summary.files = files;
    summary.complete = !interrupted;
    let wall = t0.elapsed().as_secs_f64();
    summary.run = RunInfo::measured(&summary, Some(pool.current_num_threads()), wall, 0);
    summary.write(dir)?;
    if report {
        // As a grid's: from the files just written, its time not in `wall_time_s`.
        let r = crate::report::write_for_search(
            dir,
            schema,
            &crate::report::ReportOptions {
                grid: None,
                threads: pool.current_num_threads(),
            },
        )?;
        r.record(&mut summary.run);
        summary.write(dir)?;
    }
    if interrupted {
        return Err(ExploreError::Interrupted {
            done: summary.counts.total(),
            total: budget,
        });
    }
    let p = dir.join(CHECKPOINT_JSON);
    if p.exists() {
        std::fs::remove_file(&p).map_err(ExploreError::io(&p))?;
    }
    Ok(summary)
}

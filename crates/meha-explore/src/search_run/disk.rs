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
use crate::output::{self, PlotData, Summary};
use crate::run::{self, CHECKPOINT_JSON, RunOptions, sort_front};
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
        run::write_checkpoint(dir, self)
    }
}

/// The summary of a search of `schema` with a budget of `budget` evaluations, before any.
pub fn skeleton(schema: &Schema, budget: u64) -> Summary {
    let p = problem::problem(schema).ok();
    let axes = schema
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
        .collect();
    Summary::of_schema(schema, budget, axes, None, (0, budget))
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
    let (checkpoint, _lock) = run::open(opts, schema.sha256(), &(0..budget), || {
        load_checkpoint(dir, schema, budget, designs_csv)
    })?;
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
    run::write_first_summary(dir, &summary)?;

    let designs_path = dir.join(output::DESIGNS_CSV);
    let mut written: u64 = 0;
    let mut designs = if designs_csv {
        let (w, len) = run::open_designs(&designs_path, &csv::header_line(schema), designs_bytes)?;
        written = len;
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

    let bar = run::progress_bar(
        opts.progress,
        budget,
        "{elapsed_precise} [{bar:40}] {human_pos}/{human_len} evaluations  {per_sec}  \
         ETA {eta}  {msg}",
    );
    if let Some(b) = &bar {
        b.set_position(search.nsga2().evaluations());
    }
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
    let mut files = run::first_files(designs_csv);
    run::write_pareto(dir, csv::header_line(schema), &front, &mut files)?;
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
        front: run::front_points(&front),
        prototype: None,
    };
    if schema.objectives().len() >= 2 {
        run::write_plot(
            dir,
            output::PARETO_SVG,
            output::plot::render(&plot),
            &mut files,
        )?;
    }
    fill(&mut summary, &search);
    let convergence = summary
        .search
        .as_ref()
        .and_then(output::convergence::render);
    run::write_plot(dir, output::CONVERGENCE_SVG, convergence, &mut files)?;
    let threads = pool.current_num_threads();
    // As a grid's: from the files just written, its time not in `wall_time_s`.
    let report = (opts.report && !interrupted).then_some(|| {
        let o = crate::report::ReportOptions {
            grid: None,
            threads,
        };
        crate::report::write_for_search(dir, schema, &o)
    });
    run::finish(
        dir,
        summary,
        files,
        report,
        interrupted,
        threads,
        t0,
        budget,
    )
}

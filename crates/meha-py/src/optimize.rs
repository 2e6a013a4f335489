//! `optimize_run`: a search of a file's variables (NSGA-II, the explorer's
//! [`SearchRun`]) in memory — what `meha.optimize` returns as an `Optimization`.

use crate::convert::summary_to_py;
use crate::errors::{Error, detach};
use crate::explore::{column_array, source_text};
use meha_explore::output::Column;
use meha_explore::schema::{Budget, Schema};
use meha_explore::search_run::{SearchRun, csv, disk, problem::Overrides};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::time::Instant;

/// Run the search of a file (`source`: path, dict, `meha.Grid` or `text=`) in memory:
/// NSGA-II over its variables with its objectives and constraints, every generation one
/// batch through the explorer's evaluation. `population`, `generations` / `evaluations`
/// and `seed` replace the file's `[search]` values (a grid file's variables are searched
/// with the defaults). Returns `(designs, simulated, pareto_rows, summary, history)`:
/// the rows of every evaluation as numpy columns named as `designs.csv` (with
/// `generation`), the number simulated, the positions of `pareto.csv`'s rows in its order,
/// `summary.json` as a dict and the per-generation history as numpy columns.
#[pyfunction]
#[pyo3(signature = (source=None, *, text=None, path=None, population=None, generations=None,
    evaluations=None, seed=None, threads=None, progress=false))]
#[allow(clippy::too_many_arguments)] // keyword arguments of one Python call
#[allow(clippy::type_complexity)]
pub fn optimize_run<'py>(
    py: Python<'py>,
    source: Option<&Bound<'py, PyAny>>,
    text: Option<String>,
    path: Option<PathBuf>,
    population: Option<u64>,
    generations: Option<u64>,
    evaluations: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
    progress: bool,
) -> Result<
    (
        Bound<'py, PyDict>,
        u64,
        Bound<'py, PyAny>,
        Bound<'py, PyAny>,
        Bound<'py, PyDict>,
    ),
    Error,
> {
    let (text, path) = source_text("optimize", source, text, path)?;
    let budget = match (generations, evaluations) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "optimize: give generations= or evaluations= (the budget), not both",
            )
            .into());
        }
        (Some(g), None) => Some(Budget::Generations(g)),
        (None, Some(e)) => Some(Budget::Evaluations(e)),
        (None, None) => None,
    };
    let overrides = Overrides {
        population,
        budget,
        seed,
    };
    let schema = Schema::parse(&text, &path)?;
    let t0 = Instant::now();
    let threads = threads.unwrap_or(0);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyValueError::new_err(format!("optimize: cannot start threads: {e}")))?;
    let mut search = SearchRun::new(&schema, overrides, false)?;
    let budget = search.nsga2().settings().max_evaluations();
    let stderr = if progress {
        Some(py.import("sys")?.getattr("stderr")?)
    } else {
        None
    };
    let mut rows = Vec::new();
    let mut generation_of = Vec::new();
    loop {
        let step = detach(py, || search.step(&pool))??;
        let Some(g) = step else { break };
        generation_of.extend(std::iter::repeat_n(g.generation, g.rows.len()));
        rows.extend(g.rows);
        py.check_signals()?;
        if let Some(err) = &stderr {
            let done = search.nsga2().evaluations();
            let end = if search.is_done() { "\n" } else { "" };
            err.call_method1(
                "write",
                (format!(
                    "\rmeha: generation {}, {done}/{budget} evaluations, front {}{end}",
                    g.generation,
                    search.tracker().front_size()
                ),),
            )?;
            err.call_method0("flush")?;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let mut summary = disk::skeleton(&schema, budget);
    disk::fill(&mut summary, &search);
    summary.complete = true;
    summary.run = meha_explore::output::summary::RunInfo::measured(
        &summary,
        Some(pool.current_num_threads()),
        wall,
        0,
    );
    let simulated = summary.simulated;
    let history = search.info().history;
    let pareto: Vec<i64> = search
        .tracker()
        .pareto_indices()
        .into_iter()
        .map(|i| i as i64)
        .collect();
    let cols = detach(py, || {
        let cols = pool.install(|| csv::columns(&schema, &rows, &generation_of));
        // Freeing every row's vectors costs a few milliseconds: on the pool, while the
        // columns become numpy arrays (the pool outlives a spawned job).
        pool.spawn(move || drop(rows));
        cols
    })?;
    let designs = PyDict::new(py);
    for (name, col) in cols {
        designs.set_item(name, column_array(py, col))?;
    }
    let h = PyDict::new(py);
    let int = |f: &dyn Fn(&meha_explore::output::search_summary::GenerationInfo) -> u64| {
        Column::Index(history.iter().map(f).collect())
    };
    h.set_item("generation", column_array(py, int(&|g| g.generation)))?;
    h.set_item("evaluations", column_array(py, int(&|g| g.evaluations)))?;
    h.set_item("ok", column_array(py, int(&|g| g.ok)))?;
    h.set_item("front_size", column_array(py, int(&|g| g.front_size)))?;
    h.set_item(
        "feasible_in_population",
        column_array(py, int(&|g| g.feasible_in_population)),
    )?;
    h.set_item(
        "hypervolume",
        column_array(
            py,
            Column::Float(
                history
                    .iter()
                    .map(|g| g.hypervolume.unwrap_or(f64::NAN))
                    .collect(),
            ),
        ),
    )?;
    let summary_py = summary_to_py(py, &summary)?;
    Ok((
        designs,
        simulated,
        pareto.into_pyarray(py).into_any(),
        summary_py,
        h,
    ))
}

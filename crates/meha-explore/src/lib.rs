//! # meha-explore
//!
//! The design-space explorer of meha: the file format, grids, parallel evaluation, Pareto
//! fronts and CSV/JSON/SVG outputs, shard and merge. The `meha-explore` binary is a thin clap
//! layer over this library; the Python bindings use it too.
//!
//! ## Modules, in dependency order (each uses only those above it)
//!
//! * [`error`] — [`ConfigError`], [`ExploreError`].
//! * [`outputs`] — the output names (sizing quantities, metrics per mode, worst-mode rules).
//! * [`layout`] — a file's output names over its modes and operating conditions, and where
//!   each value is found in a row.
//! * [`schema`] — the file format read into plain data: base design, variables, objectives,
//!   constraints, `[conditions]`, `[uncertainty]`, `[search]`, `[output]`.
//! * [`grid`] — a schema's lattice: linear index ↔ design. [`config`] — design files.
//! * [`perturb`] — a Monte Carlo sample's changes; [`rest_start`] — the rest-start pressure;
//!   `runs` — a design at each of its operating conditions.
//! * [`evaluate`](mod@evaluate) — designs (grid indices or any values per variable, perturbed
//!   or not) → rows, at every operating condition.
//! * [`pareto`], [`output`], [`run`](mod@run), [`merge`], [`single`], [`report`].
//! * [`robust`] — the Monte Carlo of `[uncertainty]` (`meha-explore robust`): yield and
//!   percentiles per design.
//! * [`search`] — NSGA-II and the hypervolume, pure (no I/O, no schema).
//! * [`search_run`] — searches run by the explorer: a [`schema::Schema`] as a search
//!   problem, each generation one batch through [`evaluate`](mod@evaluate), the violation
//!   measure, the files (with checkpoints) of a search.
//!
//! ## API for bindings
//!
//! * [`grid::Grid`] — [`Grid::from_path`](grid::Grid::from_path),
//!   [`Grid::from_toml_str(text, name)`](grid::Grid::from_toml_str),
//!   [`len()`](grid::Grid::len), [`values_at(i)`](grid::Grid::values_at),
//!   [`spec_at(i)`](grid::Grid::spec_at), [`axes()`](grid::Grid::axes),
//!   [`objectives()`](grid::Grid::objectives), [`prototype_index()`](grid::Grid::prototype_index),
//!   [`schema()`](grid::Grid::schema).
//! * [`evaluate::evaluate(&grid, i) -> Result<Row, _>`](evaluate::evaluate): one design;
//!   [`evaluate::Evaluator::evaluate_batch`]: any designs; [`evaluate::Row`] has the status,
//!   reasons, values, sizing values, metrics per mode, objectives.
//! * [`robust::evaluate(&schema, &designs, &uncertainty, threads, from)`](robust::evaluate):
//!   the Monte Carlo in memory ([`robust::table::columns`]: `robust.csv`'s columns);
//!   [`robust::dir::run_dir`]: on a run's directory.
//! * [`run::evaluate_range(&grid, start..end, threads) -> Result<Vec<Row>, _>`](run::evaluate_range):
//!   in memory, index order, identical for any thread count (for Dask chunks).
//! * [`run::run(&grid, &RunOptions) -> Result<Summary, _>`](run::run): to disk (streamed).
//! * [`merge::merge(dirs, out, force)`](merge::merge): combine `--shard` directories
//!   ([`merge::merge_with`] also writes `report.html`).
//! * [`report::write(dir, &ReportOptions)`](report::write): `report.html` of a run's output
//!   directory (every run calls it: grids, searches, merges).
//! * [`pareto::front(points, maximize) -> Vec<usize>`](pareto::front): `points` is `n × m`
//!   row-major, indices ascending; [`pareto::csv_order`]: the rows of `pareto.csv`, in order.
//! * [`output::columns(&schema, &rows)`](output::columns): `(name, Column)` pairs with
//!   exactly the CSV's column names, for numpy arrays / DataFrames (missing cells are NaN
//!   there).
//! * [`single::SimulateRequest`]: one closed-loop run with the CLI `simulate` defaults.
//! * [`search_run::SearchRun`]: a search of a schema in memory, a generation per
//!   [`step`](search_run::SearchRun::step) (`meha.optimize`); [`search_run::disk::run`]:
//!   to disk (`meha-explore SEARCH.toml`).
//! * [`response`]: a design's frequency response as the CLI prints it
//!   ([`response::to_json`], [`response::columns`], [`response::log_space`]).
//! * [`search`]: NSGA-II as ask/tell ([`search::Nsga2`]: `ask() -> Option<&Batch>`,
//!   `tell(&[Outcome]) -> Result<Progress, _>`), serialisable for checkpoints, and the exact
//!   hypervolume ([`search::Hypervolume`]). Pure: the caller evaluates each batch.
//! * Errors: [`ExploreError`] — `Config` → `meha.ConfigError`, `Design` / `IndexOutOfRange`
//!   → `meha.DesignError`, `Simulation` → `meha.SimulationError`, `Argument` →
//!   `meha.ConfigError`, `Io`, `Refused`, `Interrupted` → `OSError` / `KeyboardInterrupt`.
//!   Per-design simulation failures are not errors: they are rows with status `diverged`.
//!
//! Every function here is free of global state, prints nothing, and never panics on user
//! input (a panic inside the model is caught per design and recorded as status `error`).

pub mod config;
pub mod error;
pub mod evaluate;
pub mod grid;
pub mod layout;
pub mod merge;
pub mod output;
pub mod outputs;
pub mod pareto;
pub mod perturb;
pub mod report;
pub mod response;
pub mod rest_start;
pub mod robust;
pub mod run;
mod runs;
pub mod schema;
pub mod search;
pub mod search_run;
pub mod single;
pub mod sizing_report;
pub mod units;

pub use config::load_spec;
pub use error::{ConfigError, ExploreError};
pub use evaluate::{Candidate, Row, Status, evaluate};
pub use grid::Grid;
pub use run::{RunOptions, evaluate_range, run};
pub use schema::Schema;

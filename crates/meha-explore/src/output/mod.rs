//! The files of a run: `designs.csv`, `pareto.csv` ([`csv`]), `summary.json` ([`summary`]),
//! `pareto.svg` ([`plot`]), `report.html` (written by the `report` module); and `shard.json`
//! in a `--shard` directory (what `merge` needs to redraw the plot); `robust.csv` after
//! `meha-explore robust` ([`robust`], [`crate::robust`]).

pub mod csv;
pub mod plot;
pub mod robust;
pub mod summary;

pub use csv::{Column, columns, header};
pub use plot::PlotData;
pub use summary::{Counts, Summary};

/// Every design, in index order.
pub const DESIGNS_CSV: &str = "designs.csv";
/// The non-dominated `ok` designs, sorted by the first objective.
pub const PARETO_CSV: &str = "pareto.csv";
/// Run summary.
pub const SUMMARY_JSON: &str = "summary.json";
/// The front over the cloud of `ok` designs.
pub const PARETO_SVG: &str = "pareto.svg";
/// The report page.
pub const REPORT_HTML: &str = "report.html";
/// The Monte Carlo of `meha-explore robust`: yield and percentiles per design.
pub const ROBUST_CSV: &str = "robust.csv";
/// Plot data of one shard (only in `--shard` directories).
pub const SHARD_JSON: &str = "shard.json";

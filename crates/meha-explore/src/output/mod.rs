//! The files of a run: `designs.csv`, `pareto.csv` ([`csv`]), `summary.json` ([`summary`]),
//! `pareto.svg` ([`plot`]), `report.html` (written by the `report` module); and `shard.json`
//! in a `--shard` directory (what `merge` needs to redraw the plot); `robust.csv` after
//! `meha-explore robust` ([`robust`], [`crate::robust`]). [`bode`] draws the Bode plot of
//! `meha-explore response --svg`.

pub mod bode;
pub mod convergence;
pub mod csv;
pub mod plot;
pub mod robust;
pub mod search_summary;
pub mod summary;

pub use csv::{Column, columns, header};
pub use plot::PlotData;
pub use summary::{Counts, Summary};

/// Write `dir/name` atomically: the bytes go to the hidden `dir/.name.tmp` (`name` itself when
/// it is hidden already), which is then renamed over the file, so a reader (or a run killed
/// mid-write) never sees half a file.
pub fn write_atomic(
    dir: &std::path::Path,
    name: &str,
    bytes: impl AsRef<[u8]>,
) -> Result<std::path::PathBuf, crate::error::ExploreError> {
    use crate::error::ExploreError;
    let path = dir.join(name);
    let tmp = dir.join(format!(".{}.tmp", name.trim_start_matches('.')));
    std::fs::write(&tmp, bytes).map_err(ExploreError::io(&tmp))?;
    std::fs::rename(&tmp, &path).map_err(ExploreError::io(&path))?;
    Ok(path)
}

/// Every design, in index order.
pub const DESIGNS_CSV: &str = "designs.csv";
/// The non-dominated `ok` designs, sorted by the first objective.
pub const PARETO_CSV: &str = "pareto.csv";
/// Run summary.
pub const SUMMARY_JSON: &str = "summary.json";
/// The front over the cloud of `ok` designs.
pub const PARETO_SVG: &str = "pareto.svg";
/// A search's hypervolume over its evaluations.
pub const CONVERGENCE_SVG: &str = "convergence.svg";
/// The report page.
pub const REPORT_HTML: &str = "report.html";
/// The Monte Carlo of `meha-explore robust`: yield and percentiles per design.
pub const ROBUST_CSV: &str = "robust.csv";
/// Plot data of one shard (only in `--shard` directories).
pub const SHARD_JSON: &str = "shard.json";

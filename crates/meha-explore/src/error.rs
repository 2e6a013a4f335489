//! The error type of the explorer library. The Python layer maps [`ExploreError::Config`] to
//! `meha.ConfigError`, [`ExploreError::Design`] to `meha.DesignError`,
//! [`ExploreError::Simulation`] to `meha.SimulationError` and [`ExploreError::Io`] /
//! [`ExploreError::Refused`] to `OSError`.

use crate::config::ConfigError;
use meha_core::{ParamError, SimError};
use std::path::PathBuf;
use thiserror::Error;

/// Anything the explorer library can fail with. Bad input (config, cap, output directory) is
/// exit code 2 in the binary.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExploreError {
    /// A grid or design file that cannot be used (file, line, key, value, what is allowed).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// One design of a grid is not a valid design (e.g. its kinetic friction exceeds its
    /// static friction), or the index is outside the grid.
    #[error("design {index}: {source}")]
    Design {
        /// Linear index of the design in its grid.
        index: u64,
        /// What is wrong with it.
        source: ParamError,
    },
    /// An index outside `0..len`.
    #[error("design index {index} is outside the grid of {len} designs")]
    IndexOutOfRange {
        /// The requested index.
        index: u64,
        /// The grid size.
        len: u64,
    },
    /// A simulation failure surfaced to the caller (the explorer records these as rows with
    /// status `diverged`; only single-design APIs return it).
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// The run was refused before any work: a grid above the cap without `--yes`, an output
    /// directory holding another run without `--force`, shards that do not fit together.
    #[error("{0}")]
    Refused(String),
    /// The run was stopped (Ctrl-C) after `done` of `total` designs; the outputs hold whole
    /// chunks and `summary.json` says `"complete": false`.
    #[error(
        "interrupted after {done} of {total} designs (outputs flushed, summary marked incomplete)"
    )]
    Interrupted {
        /// Designs evaluated and written.
        done: u64,
        /// Designs of the run.
        total: u64,
    },
    /// Reading or writing an output file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl ExploreError {
    /// Attach a path to an I/O error.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> ExploreError {
        let path = path.into();
        move |source| ExploreError::Io { path, source }
    }

    /// Whether the error is the user's input (exit code 2) rather than a failure while
    /// running (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(
            self,
            ExploreError::Io { .. }
                | ExploreError::Simulation(_)
                | ExploreError::Interrupted { .. }
        )
    }
}

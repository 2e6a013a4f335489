//! Config-file errors, and reading design files into a [`Spec`].
//!
//! A design file is a grid file whose every value is a single number: it goes through the
//! same parser ([`crate::grid`]), so `meha-explore size` and the explorer report bad input
//! with the same messages (file, line, key, value and what is allowed).

use meha_core::{ParamError, Spec};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A config file that cannot be used. Every variant names the file; parse and value errors
/// carry the line.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax error (the message has line and column).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said, with location.
        message: String,
    },
    /// A value outside its allowed range, or a design that contradicts itself.
    #[error("{path}: {source}")]
    Param {
        /// The file.
        path: PathBuf,
        /// Field, value and range.
        source: ParamError,
    },
    /// An unknown section or key, a wrong type, an empty or reversed range, an unknown
    /// objective…: names the file, line, key and value and says what is allowed.
    #[error("{path}:{line}: {key}{value}: {message}", value = value_text(value.as_deref()))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// 1-based line of the offending key or value (0 when unknown).
        line: usize,
        /// `[section] key` as written in the file.
        key: String,
        /// The value as written, when there is one.
        value: Option<String>,
        /// What is wrong and what is allowed.
        message: String,
    },
}

fn value_text(v: Option<&str>) -> String {
    v.map_or_else(String::new, |v| format!(" = {v}"))
}

/// Read a design file; keys not given keep the prototype's values.
pub fn load_spec(path: &Path) -> Result<Spec, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_spec(&text, path)
}

/// Parse design-file text (`path` is only used in messages). Every value must be a single
/// number: a list or a range is an error that points at the explorer.
pub fn parse_spec(text: &str, path: &Path) -> Result<Spec, ConfigError> {
    let grid = crate::grid::Grid::parse(text, path)?;
    if let Some(axis) = grid.axes().iter().find(|a| a.values.len() > 1) {
        return Err(ConfigError::Invalid {
            path: path.to_owned(),
            line: axis.line,
            key: format!("[{}] {}", axis.section, axis.key),
            value: None,
            message: format!(
                "a design file takes single values, this is an axis of {} values \
                 (explore it with `meha-explore {}`)",
                axis.values.len(),
                path.display()
            ),
        });
    }
    let spec = grid.spec_at(0).map_err(|e| match e {
        crate::ExploreError::Design { source, .. } => ConfigError::Param {
            path: path.to_owned(),
            source,
        },
        other => ConfigError::Parse {
            path: path.to_owned(),
            message: other.to_string(),
        },
    })?;
    Ok(spec)
}

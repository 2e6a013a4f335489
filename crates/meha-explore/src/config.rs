//! Reading design files (`[design]`, `[motor]`, … with single values) into a [`Spec`].

use meha_core::{ParamError, Spec};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A config file that cannot be used. Every variant names the file; parse errors carry the
/// line and column.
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
    /// TOML syntax error, unknown key or wrong type (the message has line and column).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said, with location.
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{path}: {source}")]
    Param {
        /// The file.
        path: PathBuf,
        /// Field, value and range.
        source: ParamError,
    },
}

/// Read a design file; keys not given keep the prototype's values.
pub fn load_spec(path: &Path) -> Result<Spec, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_spec(&text, path)
}

/// Parse design-file text (`path` is only used in messages).
pub fn parse_spec(text: &str, path: &Path) -> Result<Spec, ConfigError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    spec.validate().map_err(|source| ConfigError::Param {
        path: path.to_owned(),
        source,
    })?;
    Ok(spec)
}

//! Design files: one design, for `meha-explore size` / `simulate` and `meha.size` / `simulate`.
//!
//! A design file is a file of the [schema](crate::schema) whose every value is a single
//! number: it goes through the same parser, so `size` and the explorer report bad input with
//! the same messages (file, line, key, value and what is allowed).

use crate::error::ConfigError;
use crate::schema::{Domain, Schema};
use meha_core::Spec;
use std::path::Path;

/// Read a design file; keys not given keep the prototype's values.
pub fn load_spec(path: &Path) -> Result<Spec, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_spec(&text, path)
}

/// Parse design-file text (`path` is only used in messages). Every value must be a single
/// number: a variable is an error that points at the explorer.
pub fn parse_spec(text: &str, path: &Path) -> Result<Spec, ConfigError> {
    let schema = Schema::parse(text, path)?;
    let mut values = Vec::with_capacity(schema.variables().len());
    for v in schema.variables() {
        // A list of one value is that value.
        let axis = match &v.domain {
            Domain::Values(_) | Domain::Lattice { .. } => v.domain.values(),
            Domain::Continuous { .. } | Domain::Integer { .. } => None,
        };
        if let Some([x]) = axis.as_deref() {
            values.push(*x);
            continue;
        }
        let what = match axis {
            Some(values) => format!("an axis of {} values", values.len()),
            None => "a range to search".to_owned(),
        };
        return Err(ConfigError::Invalid {
            path: path.to_owned(),
            line: v.line,
            key: format!("[{}] {}", v.section, v.key),
            value: None,
            message: format!(
                "a design file takes single values, this is {what} (explore it with \
                 `meha-explore {}`)",
                path.display()
            ),
        });
    }
    // Validated when the file was read (the design of every variable's first value).
    Ok(schema.spec_with(&values))
}

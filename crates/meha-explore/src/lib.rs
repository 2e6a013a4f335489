//! # meha-explore
//!
//! The design-space explorer of meha: grid files, parallel evaluation, Pareto fronts and
//! CSV/JSON/SVG outputs, shard and merge. The `meha-explore` binary is a thin clap layer over
//! this library; the Python bindings use it too.

pub mod config;
pub mod report;

pub use config::{ConfigError, load_spec};

//! Error types of meha-core, layered by stage: parameters → sizing → simulation.

use thiserror::Error;

/// A parameter outside its allowed range (or not finite). Names the field, the value and the range.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// The value is NaN or infinite.
    #[error("[{section}] {key} = {value}: must be a finite number (allowed {range})")]
    NotFinite {
        /// Config section, e.g. `design`.
        section: &'static str,
        /// Config key, e.g. `lead_mm`.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// Human-readable allowed range.
        range: String,
    },
    /// The value is outside the allowed range.
    #[error("[{section}] {key} = {value}: outside the allowed range {range}")]
    OutOfRange {
        /// Config section.
        section: &'static str,
        /// Config key.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// Human-readable allowed range.
        range: String,
    },
    /// A count (teeth, pistons) that must be a whole number.
    #[error("[{section}] {key} = {value}: must be a whole number (allowed {range})")]
    NotInteger {
        /// Config section.
        section: &'static str,
        /// Config key.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// Human-readable allowed range.
        range: String,
    },
    /// Two parameters that are individually valid but contradict each other.
    #[error("[{section}] {key} = {value}: {reason}")]
    Inconsistent {
        /// Config section.
        section: &'static str,
        /// Config key.
        key: &'static str,
        /// The offending value.
        value: f64,
        /// What is wrong.
        reason: String,
    },
    /// A key that no parameter struct has.
    #[error("unknown key `{key}` in [{section}]{suggestion}")]
    UnknownKey {
        /// Config section.
        section: String,
        /// The unknown key.
        key: String,
        /// ", did you mean `...`?" or empty.
        suggestion: String,
    },
}

/// Errors of the dynamic simulation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The state became non-finite or left its physical bounds.
    #[error("simulation diverged at t = {t} s: {state} = {value}")]
    Diverged {
        /// Simulated time of the failure (s).
        t: f64,
        /// Name of the offending state variable.
        state: &'static str,
        /// Its value.
        value: f64,
    },
    /// The requested time step exceeds the stability limit of this design.
    #[error(
        "dt = {dt} s exceeds the stability limit {limit} s of this design (fastest eigenvalue {eigenvalue} 1/s)"
    )]
    StepTooLarge {
        /// Requested step (s).
        dt: f64,
        /// Largest stable step (s).
        limit: f64,
        /// Magnitude of the fastest eigenvalue of the linearised plant (1/s).
        eigenvalue: f64,
    },
    /// An invalid scenario or simulation setting.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// Any error of meha-core.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum Error {
    /// Invalid parameters.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Simulation failure.
    #[error(transparent)]
    Sim(#[from] SimError),
}

//! Shared support for the integration tests and benches.

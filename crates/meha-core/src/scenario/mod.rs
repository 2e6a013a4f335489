//! Scenarios and metrics (to come).

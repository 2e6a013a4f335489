//! Nonlinear plant of section 3.12 (to come).

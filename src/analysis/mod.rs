//! Analyses of a run's outputs (the dissertation's measures).

pub mod heating;
pub mod mixing;

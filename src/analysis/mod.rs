//! Analyses of a run's outputs (the dissertation's measures).

pub mod bond;
pub mod contacts;
pub mod flow_aid;
pub mod heating;
pub mod janus;
pub mod khakhar;
pub mod mixing;
pub mod profiles;
pub mod repose;

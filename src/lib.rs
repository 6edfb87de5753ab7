//! kiln: GPU particle dynamics (DEM) for fine, adhesive, heated powders.
//!
//! Data flows one way: a scenario file → a validated [`scene::Scene`] → the initial
//! [`state::SimState`] ([`setup`]) → a simulation on the GPU ([`gpu::GpuSimulation`]) or the
//! f64 CPU reference ([`cpu::CpuSimulation`]) → statistics and state files ([`run`]).

pub mod bench;
pub mod cpu;
pub mod gpu;
pub mod laws;
pub mod model;
pub mod run;
pub mod scene;
pub mod setup;
pub mod state;
pub mod stats;

//! The GPU side: device, buffers, kernels, and the batched step.

pub mod context;
pub mod kernels;
pub mod params;
pub mod simulation;
pub mod state;

pub use context::{GpuContext, GpuError};
pub use simulation::{GpuSimulation, ListCounters, StepError};

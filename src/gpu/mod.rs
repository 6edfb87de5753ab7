//! The GPU side: device, buffers, kernels, and the batched step.
//!
//! `context` opens the device; `buffers` names every buffer and its role; `state` uploads a
//! host state into them and downloads it back; `kernels` composes and compiles the WGSL passes
//! and binds them; `simulation` runs batches of steps and its guards; `params` mirrors the
//! WGSL structs; `readback` copies buffers to the host.

pub mod buffers;
pub mod context;
pub mod cost;
pub mod frame;
pub mod kernels;
pub mod memory;
pub mod mirrors;
pub mod params;
pub mod readback;
pub mod replicas;
pub mod simulation;
pub mod state;

pub use buffers::Buffer;
pub use context::{GpuContext, GpuError};
pub use simulation::{GpuSimulation, ListCounters, StepError};

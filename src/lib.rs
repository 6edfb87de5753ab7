//! kiln: GPU particle dynamics (DEM) for fine, adhesive, heated powders.
//!
//! Data flows one way: a scenario file → a validated [`scene::Scene`] → the initial
//! [`state::SimState`] ([`setup`]) → a simulation on the GPU ([`gpu::GpuSimulation`]) or the
//! f64 CPU reference ([`cpu::CpuSimulation`]) → statistics and state files ([`run`]).
//!
//! ```
//! use std::path::Path;
//! use kiln::{cpu::CpuSimulation, scene::parse_scene, setup::initial_particles, state::SimState};
//!
//! let text = r#"
//! name = "two spheres"
//! [[material]]
//! name = "quartz"
//! young = 7.0e10
//! poisson = 0.3
//! density = 2650.0
//! friction = 0.35
//! [[species]]
//! name = "sphere"
//! material = "quartz"
//! radius = 1.0e-4
//! [container]
//! kind = "collision"
//! speed = 0.5
//! gap = 0.0002
//! [time]
//! dt = "auto"
//! duration = 3.0e-6
//! stats_interval = 1.0e-7
//! "#;
//! let scene = parse_scene(text, Path::new("example.toml")).unwrap();
//! let state = SimState { particles: initial_particles(&scene).unwrap(), ..Default::default() };
//! let mut sim = CpuSimulation::new(&scene, &state);
//! sim.advance_to(scene.time.total_steps);
//! // An elastic head-on impact: the spheres bounce back with the speed they came in with.
//! let p = &sim.state().particles;
//! let v = (p.velocity[0] - p.velocity[1]).x;
//! assert!((v + 0.5).abs() < 1e-3, "rebound speed {v}");
//! ```

pub mod accuracy;
pub mod analysis;
pub mod bench;
pub mod cpu;
pub mod gpu;
pub mod laws;
pub mod materials;
pub mod model;
pub mod render;
pub mod run;
pub mod scene;
pub mod setup;
pub mod state;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod vtk;

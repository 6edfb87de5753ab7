//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod quartz;

use std::path::Path;

use kiln::gpu::GpuContext;
use kiln::scene::{parse_scene, Scene};
use kiln::setup::initial_particles;
use kiln::state::SimState;

/// A GPU device; tests that need one fail (not skip) without it, so CI cannot pass silently.
pub fn gpu() -> GpuContext {
    GpuContext::new()
        .unwrap_or_else(|e| panic!("GPU tests need an adapter (CI installs lavapipe): {e}"))
}

pub fn scene(text: &str) -> Scene {
    parse_scene(text, Path::new("<test>")).unwrap_or_else(|e| panic!("test scene refused: {e}"))
}

pub fn initial_state(scene: &Scene) -> SimState {
    SimState {
        step: 0,
        particles: initial_particles(scene).expect("fill"),
        contacts: Vec::new(),
        plane_contacts: Vec::new(),
        grid: None,
    }
}

/// The soft bead material of the small test drums (E = 10 MPa keeps dt = 1e-5 s stable); tests
/// append their own extra keys (yield stress, conductivity) right after it.
pub const SOFT_BEAD: &str = "[[material]]\nname = \"bead\"\nyoung = 1.0e7\npoisson = 0.3\ndensity = 1000.0\nfriction = 0.35\ndamping = 5.0e-5\n";

/// Two 100 µm quartz-like spheres of the reference's collision tests (section 2.1.1.3).
pub fn collision_text(
    speed: f64,
    angle_deg: f64,
    yield_stress: Option<f64>,
    friction: f64,
    dt: &str,
) -> String {
    let yield_line = yield_stress
        .map(|y| format!("yield_stress = {y:e}"))
        .unwrap_or_default();
    format!(
        r#"
name = "collision"
[[material]]
name = "quartz"
young = 7.0e10
poisson = 0.3
density = 2650.0
friction = {friction}
{yield_line}
[[species]]
name = "p"
material = "quartz"
radius = 1.0e-4
[container]
kind = "collision"
speed = {speed}
angle_deg = {angle_deg}
gap = 0.0002
[time]
dt = {dt}
duration = 2.0e-6
stats_interval = 1.0e-7
"#
    )
}

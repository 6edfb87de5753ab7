//! Every shipped collision scenario, run to its end on the GPU and on the f64 CPU reference.
//!
//! Tolerances: f32 positions of ~1e-4 m carry ~1e-11 m of rounding, ~1e-3 of the 1e-8 m
//! overlaps of these impacts; over a few thousand contact steps the outcome (rebound velocity)
//! moves by a few 1e-3 of the impact speed, more where the outcome hinges on a neck's last
//! steps (adhesive breaks) or on a stuck pair's residual oscillation. Measured: at most
//! 2.2e-4 of the impact speed without adhesion (limit 5e-3), 6e-3 for the stuck, damped pair
//! (limit 5e-2), positions within 1e-4 of the radius (limit 1e-3).

mod common;

use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;

#[test]
fn gpu_equals_the_cpu_reference_on_every_collision_scenario() {
    let ctx = common::gpu();
    let mut paths: Vec<_> = std::fs::read_dir("scenarios")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("collision_")
        })
        .collect();
    paths.sort();
    assert!(paths.len() >= 5, "collision scenarios: {paths:?}");
    for path in paths {
        let text = std::fs::read_to_string(&path).unwrap();
        let scene = kiln::scene::parse_scene(&text, &path).unwrap();
        let kiln::scene::Container::Collision { speed, .. } = scene.container else {
            panic!("{path:?} is not a collision rig")
        };
        let state = common::initial_state(&scene);
        let mut cpu = CpuSimulation::new(&scene, &state);
        let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
        let steps = scene.time.total_steps;
        cpu.advance_to(steps);
        gpu.advance_to(steps).unwrap();
        let (c, g) = (
            cpu.state().particles.clone(),
            gpu.read_state().unwrap().particles,
        );
        let dv = (0..2)
            .map(|i| (c.velocity[i] - g.velocity[i]).length())
            .fold(0.0, f64::max)
            / speed;
        let dw = (0..2)
            .map(|i| (c.omega[i] - g.omega[i]).length() * c.radius[i])
            .fold(0.0, f64::max)
            / speed;
        let dx = (0..2)
            .map(|i| (c.position[i] - g.position[i]).length())
            .fold(0.0, f64::max)
            / c.radius[0];
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        eprintln!("{name}: {steps} steps, velocity {dv:.2e}, surface speed of spin {dw:.2e} (of the impact speed), position {dx:.2e} (of the radius)");
        let limit = if scene.materials.iter().any(|m| m.surface_energy > 0.0) {
            5e-2
        } else {
            5e-3
        };
        assert!(
            dv < limit && dw < limit,
            "{name}: velocity {dv:e}, spin {dw:e} (limit {limit})"
        );
        assert!(dx < 1e-3, "{name}: position {dx:e}");
    }
}

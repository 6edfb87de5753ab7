//! f32 on the GPU against the f64 CPU reference on a small drum: how the difference of
//! positions, velocities and contact forces grows with the number of steps.
//!
//! Both start from the same state, rounded to f32 as the GPU holds it, so the difference is the
//! GPU's f32 arithmetic alone. A control pair of CPU runs, one from the unrounded state, shows
//! what a perturbation of that size (1e-8 of the coordinates) does by itself: granular flow is
//! chaotic, and any two runs part once collisions amplify their differences.

use super::rigs;
use super::{Point, Study};
use crate::cpu::CpuSimulation;
use crate::gpu::{GpuContext, GpuSimulation};
use crate::state::Particles;

/// (position / d, velocity / largest speed, acceleration / g) differences, largest over
/// particles.
fn differences(
    cpu: (&Particles, &Particles),
    gpu: (&Particles, &Particles),
    dt: f64,
    g: f64,
) -> (f64, f64, f64) {
    let (c0, c1) = cpu;
    let (g0, g1) = gpu;
    let d = 2.0 * c0.radius[0];
    let v_scale = (0..c0.n_free)
        .map(|i| c0.velocity[i].length())
        .fold(1e-9, f64::max);
    let (mut dx, mut dv, mut da) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..c0.n_free {
        dx = dx.max((c0.position[i] - g0.position[i]).length() / d);
        dv = dv.max((c0.velocity[i] - g0.velocity[i]).length() / v_scale);
        let (ac, ag) = (
            (c1.velocity[i] - c0.velocity[i]) / dt,
            (g1.velocity[i] - g0.velocity[i]) / dt,
        );
        da = da.max((ac - ag).length() / g);
    }
    (dx, dv, da)
}

pub fn precision_study(
    ctx: &GpuContext,
    checkpoints: &[u64],
) -> Result<Study, crate::gpu::StepError> {
    let last = checkpoints.iter().copied().max().unwrap_or(1);
    let probe = rigs::drum_scene(0.05, 3.0e7, "", "", 0.0, 1.0);
    let scene = rigs::drum_scene(0.05, 3.0e7, "", "", 0.0, (last + 2) as f64 * probe.time.dt);
    let exact = rigs::initial_state(&scene);
    let mut state = exact.clone();
    let round = |v: &mut glam::DVec3| *v = v.as_vec3().as_dvec3();
    state
        .particles
        .position
        .iter_mut()
        .chain(state.particles.velocity.iter_mut())
        .for_each(round);
    let mut cpu = CpuSimulation::new(&scene, &state);
    let mut control = CpuSimulation::new(&scene, &exact);
    let mut gpu = GpuSimulation::new(ctx, &scene, &state)?;
    let mut points = Vec::new();
    for &n in checkpoints {
        eprintln!("  precision: to step {n}");
        cpu.advance_to(n);
        gpu.advance_to(n)?;
        let (c0, g0) = (cpu.state().particles.clone(), gpu.read_state()?.particles);
        cpu.advance_to(n + 1);
        gpu.advance_to(n + 1)?;
        let (c1, g1) = (cpu.state().particles.clone(), gpu.read_state()?.particles);
        let (dx, dv, da) = differences(
            (&c0, &c1),
            (&g0, &g1),
            scene.time.dt,
            scene.gravity.length(),
        );
        control.advance_to(n);
        let k0 = control.state().particles.clone();
        control.advance_to(n + 1);
        let (cx, _, _) = differences(
            (&c0, &c1),
            (&k0, &control.state().particles),
            scene.time.dt,
            scene.gravity.length(),
        );
        points.push(Point {
            knob: n as f64,
            cost: rigs::Cost::default(),
            errors: vec![
                ("position", dx),
                ("velocity", dv),
                ("contact_force", da),
                ("position_f64_perturbed", cx),
            ],
        });
    }
    Ok(Study {
        name: "precision",
        title: "f32 GPU against f64 CPU",
        knob: "steps",
        error_meaning: "largest difference: position / d, velocity / largest speed, contact force / (m g); control: two f64 runs 1e-8 apart",
        points,
        guard: None,
        failure: None,
    })
}

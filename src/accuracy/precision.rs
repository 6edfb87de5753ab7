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

/// A head-on elastic–plastic impact of the two 100 µm quartz spheres at 0.5 m/s (v/v_y ≈ 5),
/// 10 nm apart, centred `centre` m from the origin along x, dt the fraction `dt_fraction` of
/// the Hertz contact time, run 12 contact times past touch.
fn placed_impact(centre: f64, dt_fraction: f64) -> (crate::scene::Scene, crate::state::SimState) {
    let text = |duration: f64| {
        format!(
            "name = \"impact\"\n[[material]]\nname = \"quartz\"\nyoung = 7.0e10\npoisson = 0.3\n\
             density = 2650.0\nfriction = 0.35\nyield_stress = 4.7e8\n[[species]]\nname = \"p\"\n\
             material = \"quartz\"\nradius = 1.0e-4\n[container]\nkind = \"collision\"\n\
             speed = 0.5\nangle_deg = 0\ngap = 1.0e-8\n[time]\ndt = \"auto\"\n\
             dt_fraction = {dt_fraction:e}\nduration = {duration:e}\nstats_interval = 1.0e-7\n"
        )
    };
    let probe = rigs::scene(&text(1.0e-6), "impact");
    let scene = rigs::scene(&text(1.0e-8 / 0.5 + 120.0 * probe.time.dt_limit), "impact");
    let mut state = rigs::initial_state(&scene);
    let by = glam::DVec3::new(centre, 0.0, 0.0);
    state.particles.position.iter_mut().for_each(|x| *x += by);
    (scene, state)
}

/// (GPU restitution / CPU restitution − 1, GPU peak-to-end kinetic energy ratio − CPU's).
fn placed_impact_errors(
    ctx: &GpuContext,
    centre: f64,
    dt_fraction: f64,
) -> Result<(f64, f64), crate::gpu::StepError> {
    let (scene, state) = placed_impact(centre, dt_fraction);
    let v = |s: &crate::state::SimState| s.particles.velocity[0] - s.particles.velocity[1];
    let ke = |s: &crate::state::SimState| {
        s.particles.velocity[..2]
            .iter()
            .map(|v| v.length_squared())
            .sum::<f64>()
    };
    let mut cpu = CpuSimulation::new(&scene, &state);
    cpu.advance_to(scene.time.total_steps);
    let mut gpu = GpuSimulation::new(ctx, &scene, &state)?;
    gpu.advance_to(scene.time.total_steps)?;
    let g = gpu.read_state()?;
    let (v_in, c) = (v(&state).x, cpu.state());
    let (e_cpu, e_gpu) = (-v(c).x / v_in, -v(&g).x / v_in);
    Ok((e_gpu / e_cpu - 1.0, (ke(&g) - ke(c)) / ke(&state)))
}

/// GPU against CPU on an impact placed ever further from the origin (at t_c/100): with
/// positions kept as a voxel and an offset, the distance must not matter.
pub fn impact_position_study(
    ctx: &GpuContext,
    centres: &[f64],
) -> Result<Study, crate::gpu::StepError> {
    let mut points = Vec::new();
    for &centre in centres {
        eprintln!("  precision: impact {centre} m from the origin");
        let (de, dk) = placed_impact_errors(ctx, centre, 0.01)?;
        points.push(Point {
            knob: centre,
            cost: rigs::Cost::default(),
            errors: vec![("restitution", de.abs()), ("kinetic_energy", dk.abs())],
        });
    }
    Ok(Study {
        name: "precision_distance",
        title: "GPU vs CPU, impact placed out",
        knob: "distance from the origin [m]",
        error_meaning: "relative difference of the restitution; difference of the final kinetic energy / initial (elastic-plastic impact, dt = t_c/100)",
        points,
        guard: None,
        failure: None,
    })
}

/// GPU against CPU on the impact 0.5 m from the origin as dt shrinks: f32 positions that keep
/// slow motions make the two converge together.
pub fn impact_timestep_study(
    ctx: &GpuContext,
    fractions: &[f64],
) -> Result<Study, crate::gpu::StepError> {
    let mut points = Vec::new();
    for &fraction in fractions {
        eprintln!("  precision: impact at dt = t_c × {fraction}");
        let (de, dk) = placed_impact_errors(ctx, 0.5, fraction)?;
        points.push(Point {
            knob: fraction,
            cost: rigs::Cost::default(),
            errors: vec![("restitution", de.abs()), ("kinetic_energy", dk.abs())],
        });
    }
    Ok(Study {
        name: "precision_timestep",
        title: "GPU vs CPU, impact 0.5 m out",
        knob: "dt / Hertz contact time",
        error_meaning: "relative difference of the restitution; difference of the final kinetic energy / initial (elastic-plastic impact 0.5 m from the origin)",
        points,
        guard: None,
        failure: None,
    })
}

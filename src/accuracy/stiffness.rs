//! Stiffness reduction (the reference's practice of lowering E to speed tumbler runs): what it
//! gains in speed and what it changes in the dynamic angle of repose, the Intensity of
//! Segregation curve and the heating curve of a heated drum, against the stiffest run.

use super::rigs;
use super::{Point, Study};
use crate::analysis::{mixing::mixing, repose::dynamic_angle};
use crate::gpu::{GpuContext, GpuSimulation};

/// What one drum run produced.
struct DrumRun {
    cost: rigs::Cost,
    angle_deg: f64,
    /// (t, IS) and (t, ⟨T⟩) at the sample times.
    segregation: Vec<f64>,
    temperature: Vec<f64>,
}

fn drum_run(
    ctx: &GpuContext,
    young: f64,
    settle: f64,
    duration: f64,
    samples: usize,
) -> Result<DrumRun, crate::gpu::StepError> {
    let scene = rigs::drum_scene(
        0.05,
        young,
        "conductivity = 1.0\nheat_capacity = 840.0",
        "[heat]\ninitial_temperature = 300.0\nwall_temperature = 400.0",
        settle,
        duration,
    );
    let state = rigs::initial_state(&scene);
    let mut sim = GpuSimulation::new(ctx, &scene, &state)?;
    let t = &scene.time;
    sim.advance_to(t.settle_steps)?;
    let scale = scene.mixing_scale;
    let (mut segregation, mut temperature, mut angles) = (Vec::new(), Vec::new(), Vec::new());
    let start = std::time::Instant::now();
    let span = t.total_steps - t.settle_steps;
    for k in 1..=samples {
        sim.advance_to(t.settle_steps + span * k as u64 / samples as u64)?;
        let stats = sim.stats();
        temperature.push(stats.mean_temperature.unwrap_or(f64::NAN));
        let p = sim.read_state()?.particles;
        segregation
            .push(mixing(&p, (0, 1), &scale).map_or(f64::NAN, |m| m.intensity_of_segregation));
        // The dynamic angle of repose: the fitted free surface, averaged over the second half.
        if 2 * k > samples {
            angles.push(
                dynamic_angle(&p, drum_diameter(&scene), 2.0 * scene.max_radius())
                    .map_or(f64::NAN, |f| f.angle_deg.abs()),
            );
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let angle_deg = angles.iter().sum::<f64>() / angles.len().max(1) as f64;
    let n_free = state.particles.n_free as f64;
    let cost = rigs::Cost {
        particle_steps_per_second: n_free * span as f64 / seconds,
        wall_per_simulated: seconds / (span as f64 * t.dt),
    };
    Ok(DrumRun {
        cost,
        angle_deg,
        segregation,
        temperature,
    })
}

/// Runs the drum at each Young's modulus (stiffest first: the reference of the others).
pub fn stiffness_study(
    ctx: &GpuContext,
    moduli: &[f64],
    settle: f64,
    duration: f64,
) -> Result<Study, crate::gpu::StepError> {
    let samples = 10;
    let mut runs: Vec<(f64, DrumRun)> = Vec::new();
    for (k, &e) in moduli.iter().enumerate() {
        eprintln!("  stiffness: E = {e:.1e} Pa ({}/{})", k + 1, moduli.len());
        runs.push((e, drum_run(ctx, e, settle, duration, samples)?));
    }
    let reference = &runs[0].1;
    let rms = |a: &[f64], b: &[f64], scale: f64| {
        (a.iter()
            .zip(b)
            .map(|(x, y)| ((x - y) / scale).powi(2))
            .sum::<f64>()
            / a.len() as f64)
            .sqrt()
    };
    let rise = |t: &[f64]| t.last().copied().unwrap_or(300.0) - 300.0;
    let points = runs
        .iter()
        .map(|(e, r)| Point {
            knob: *e,
            cost: r.cost,
            errors: vec![
                (
                    "angle_of_repose_deg",
                    (r.angle_deg - reference.angle_deg).abs(),
                ),
                (
                    "segregation_curve",
                    rms(&r.segregation, &reference.segregation, 1.0),
                ),
                (
                    "heating_curve",
                    rms(
                        &r.temperature,
                        &reference.temperature,
                        rise(&reference.temperature).abs().max(1e-9),
                    ),
                ),
                ("angle_deg", r.angle_deg),
            ],
        })
        .collect();
    Ok(Study {
        name: "stiffness",
        title: "stiffness reduction",
        knob: "Young's modulus [Pa]",
        error_meaning: "change against the stiffest run: angle of repose [deg], IS curve (RMS), heating curve (RMS over the stiffest run's rise)",
        points,
        guard: None,
        failure: None,
    })
}

fn drum_diameter(scene: &crate::scene::Scene) -> f64 {
    match scene.container {
        crate::scene::Container::Tumbler { diameter, .. } => diameter,
        _ => 0.0,
    }
}

//! Time step against error: contact laws (fractions of the Hertz contact time) and heat
//! (fractions of eq. 2.35's ratio), each point with its GPU cost measured in the same run.

use super::rigs::{self, Cost};
use super::{Point, Study};
use crate::cpu::CpuSimulation;
use crate::gpu::GpuContext;
use crate::laws::timestep::hertz_max_overlap;

/// The two quartz spheres of the impact rig.
pub const IMPACT_SPEED: f64 = 0.5;
pub const YIELD_PRESSURE: f64 = 4.0e8;

/// (m*, R*, E*) of the impact rig.
pub fn impact_constants() -> (f64, f64, f64) {
    let m = 2650.0 * 4.0 / 3.0 * std::f64::consts::PI * 1.0e-12;
    (m / 2.0, 5.0e-5, 7.0e10 / (2.0 * (1.0 - 0.09)))
}

/// Contact time-step fractions: errors of impacts and of an undamped bed, cost of a drum.
pub fn contact_study(
    ctx: &GpuContext,
    fractions: &[f64],
    bed_duration: f64,
    cost_steps: u64,
) -> Result<Study, crate::gpu::StepError> {
    let (m, r, e) = impact_constants();
    let overlap_exact = hertz_max_overlap(m, r, e, IMPACT_SPEED);
    let plastic_exact = rigs::thornton_restitution(m, r, e, YIELD_PRESSURE, IMPACT_SPEED);
    let mut points = Vec::new();
    for &f in fractions {
        eprintln!("  timestep: dt = {f} t_Hertz");
        let elastic = rigs::impact(&rigs::impact_scene(IMPACT_SPEED, None, f));
        let plastic = rigs::impact(&rigs::impact_scene(IMPACT_SPEED, Some(YIELD_PRESSURE), f));
        let bed = rigs::bed_scene(f, bed_duration);
        let drift = rigs::bed_energy_drift(&bed, (bed.time.total_steps / 50).max(1));
        let drum = rigs::drum_scene(f, 3.0e7, "", "", 0.0, 1.0);
        let cost = rigs::gpu_cost(ctx, &drum, 100, cost_steps)?;
        points.push(Point {
            knob: f,
            cost,
            errors: vec![
                (
                    "peak_overlap",
                    (elastic.peak_overlap / overlap_exact - 1.0).abs(),
                ),
                ("elastic_restitution", (elastic.restitution - 1.0).abs()),
                (
                    "plastic_restitution",
                    (plastic.restitution - plastic_exact).abs(),
                ),
                ("bed_energy_drift", drift),
            ],
        });
    }
    Ok(Study {
        name: "timestep",
        title: "contact time step",
        knob: "dt / Hertz contact time",
        error_meaning: "relative error (impacts against Hertz and Thornton closed forms; bed: energy drift over its releasable energy)",
        points,
        guard: Some(0.1),
        failure: None,
    })
}

/// Relative error of the temperature difference of two conducting spheres after `e_folds`
/// e-folds, against exp(−e_folds), on the CPU reference; infinite if it went non-finite.
pub fn conduction_error(ratio: f64, e_folds: f64) -> (f64, bool) {
    let (scene, state, rate) = rigs::conduction_pair(ratio, e_folds);
    let mut sim = CpuSimulation::new(&scene, &state);
    let mut overshoot = false;
    let mut step = 0;
    while step < scene.time.total_steps {
        step += 1;
        sim.advance_to(step);
        let t = &sim.state().particles.temperature;
        overshoot |= t[0] < t[1];
    }
    let t = &sim.state().particles.temperature;
    let exact = 100.0 * (-rate * scene.time.total_steps as f64 * scene.time.dt).exp();
    let err = ((t[0] - t[1]) / exact - 1.0).abs();
    (if err.is_finite() { err } else { f64::INFINITY }, overshoot)
}

/// Heat time-step fractions of eq. 2.35's ratio: relaxation error of two spheres. No cost
/// column: in a drum the contact step binds long before heat does (`contact_bound_ratio`).
pub fn thermal_study(ratios: &[f64]) -> Study {
    let points = ratios
        .iter()
        .map(|&r| Point {
            knob: r,
            cost: Cost::default(),
            errors: vec![("relaxation", conduction_error(r, 1.0).0)],
        })
        .collect();
    Study {
        name: "thermal_timestep",
        title: "heat time step",
        knob: "dt ΣHc / C (eq. 2.35)",
        error_meaning:
            "relative error of the temperature difference of two spheres after one e-fold",
        points,
        guard: Some(crate::laws::timestep::THERMAL_RATIO_LIMIT),
        failure: None,
    }
}

/// The ratio dt·ΣHc/C (12 Hertz-deep contacts) of a heated drum of 4 mm beads at the default
/// contact step (0.05 of the Hertz time), for conductivity `k` and heat capacity `c`.
pub fn contact_bound_ratio(k: f64, c: f64) -> f64 {
    let drum = rigs::drum_scene(
        0.05,
        3.0e7,
        &format!("conductivity = {k:e}\nheat_capacity = {c:e}"),
        "[heat]\ninitial_temperature = 300.0\nwall_temperature = 400.0",
        0.0,
        1.0,
    );
    let limit = drum.time.thermal_dt_limit.expect("heated");
    crate::laws::timestep::THERMAL_RATIO_LIMIT * drum.time.dt / limit
}

//! Stability limits found by experiment: the time step is raised until the integration fails,
//! and the failure point is set against the guard kiln applies (the contact guard refuses
//! dt > t_Hertz/10 at load; the heat guard stops a run whose dt·ΣHc/C exceeds 0.2).

use super::rigs::{self, Cost};
use super::timestep::{conduction_error, IMPACT_SPEED};
use super::{Point, Study};

/// A contact time step fails when an elastic impact gains or loses more than 1 % of its energy
/// (|e − 1| > 0.005), when the undamped bed's energy drifts by more than 5 % of what it can
/// release, or when either goes non-finite.
pub const RESTITUTION_FAILURE: f64 = 0.005;
pub const BED_DRIFT_FAILURE: f64 = 0.05;

pub fn contact_stability(fractions: &[f64], bed_duration: f64) -> Study {
    let mut points = Vec::new();
    let mut failure = None;
    for &f in fractions {
        let impact = rigs::impact(&rigs::impact_scene(IMPACT_SPEED, None, f));
        let restitution_error = if impact.finite {
            (impact.restitution - 1.0).abs()
        } else {
            f64::INFINITY
        };
        let bed = rigs::bed_scene(f, bed_duration);
        let drift = rigs::bed_energy_drift(&bed, (bed.time.total_steps / 50).max(1));
        let failed = !(restitution_error <= RESTITUTION_FAILURE && drift <= BED_DRIFT_FAILURE);
        if failed && failure.is_none() {
            failure = Some(f);
        }
        points.push(Point {
            knob: f,
            cost: Cost::default(),
            errors: vec![
                ("elastic_restitution", restitution_error),
                ("bed_energy_drift", drift),
                ("failed", if failed { 1.0 } else { 0.0 }),
            ],
        });
    }
    Study {
        name: "stability_contact",
        title: "contact stability",
        knob: "dt / Hertz contact time",
        error_meaning: "|e - 1| of an elastic impact; bed energy drift (fails above 0.005 / 0.05)",
        points,
        guard: Some(0.1),
        failure,
    }
}

/// A heat time step fails when two conducting spheres overshoot (the hotter one becomes the
/// colder at some step: explicit Euler's factor 1 − 2r has turned negative, r > 0.5), or their
/// difference grows (r > 1) or goes non-finite. By Gershgorin's bound the same holds for any
/// contact network: no overshoot while dt·ΣHc/C ≤ 0.5 for every particle, stable below 1.
pub fn thermal_stability(ratios: &[f64]) -> Study {
    let mut points = Vec::new();
    let mut failure = None;
    for &r in ratios {
        let (err, overshoot) = conduction_error(r, 3.0);
        let failed = overshoot || !err.is_finite();
        if failed && failure.is_none() {
            failure = Some(r);
        }
        points.push(Point {
            knob: r,
            cost: Cost::default(),
            errors: vec![
                ("relaxation", err.min(1e6)),
                ("failed", if failed { 1.0 } else { 0.0 }),
            ],
        });
    }
    Study {
        name: "stability_heat",
        title: "heat stability",
        knob: "dt ΣHc / C (eq. 2.35)",
        error_meaning: "relative error after three e-folds (fails on overshoot or growth)",
        points,
        guard: Some(crate::laws::timestep::THERMAL_RATIO_LIMIT),
        failure,
    }
}

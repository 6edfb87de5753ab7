//! Runs that go wrong stop with a message naming what went wrong.

mod common;

use kiln::gpu::{GpuSimulation, StepError};

#[test]
fn a_non_finite_contact_stops_the_run_naming_the_pair() {
    let scene = common::scene(&common::collision_text(0.5, 30.0, None, 0.35, "1.0e-9"));
    let mut state = common::initial_state(&scene);
    // Touching spheres, one with a corrupted (NaN) spin: its contact's tangential force is NaN.
    let p = &mut state.particles;
    p.position[1] = p.position[0] + glam::DVec3::new(1.999e-4, 0.0, 0.0);
    p.omega[0] = glam::DVec3::new(0.0, 0.0, f64::NAN);
    let ctx = common::gpu();
    let mut sim = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    match sim.advance_to(10) {
        Err(e @ StepError::NonFiniteContact { i: 0, j: 1, .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("particles 0 and 1") && msg.contains("step"),
                "{msg}"
            );
        }
        other => panic!("expected a non-finite contact error for pair (0, 1), got {other:?}"),
    }
}

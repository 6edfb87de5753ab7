//! `kiln bench --profile`: every pass of a small bench drum timed, on the host and, where the
//! adapter writes timestamps (lavapipe does), between the pass's timestamps on the device.

mod common;

use kiln::bench::{drum_scene_text, Physics};
use kiln::gpu::GpuSimulation;

#[test]
fn every_pass_is_timed_on_the_host_and_the_device() {
    let ctx = common::gpu();
    let scene = common::scene(&drum_scene_text(12, 3, Physics::Heat, 50, 100));
    let state = common::initial_state(&scene);
    let mut sim = GpuSimulation::new(&ctx, &scene, &state).expect("simulation");
    sim.advance_to(100).expect("run");
    let times = sim.profile_passes(3).expect("profile");
    let passes: Vec<&str> = times.iter().map(|t| t.pass).collect();
    assert_eq!(
        passes,
        [
            "rebuild: count",
            "rebuild: list",
            "contact_forces",
            "integrate",
            "reduce_partial",
            "reduce_final"
        ]
    );
    for t in &times {
        assert!(t.host_s > 0.0 && t.host_s.is_finite(), "{t:?}");
        if t.pass.starts_with("rebuild") || !ctx.timestamps {
            assert!(t.device_s.is_none(), "{t:?}");
        } else {
            let device = t.device_s.expect("the adapter writes timestamps");
            // The device's interval lies within the host's wait for it (plus a tick's slack).
            assert!(device > 0.0 && device <= t.host_s * 1.01 + 1e-6, "{t:?}");
        }
    }
}

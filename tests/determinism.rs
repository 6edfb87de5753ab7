//! Identical runs give identical statistics files, and a run stopped at step k and resumed
//! from its state file gives the same statistics as one that ran straight through.

mod common;

use std::path::Path;

use kiln::run::{read_state_file, run_scene, Resume, RunOptions};

fn tiny_drum(output: &Path) -> kiln::scene::Scene {
    let mut scene = common::TinyDrum::new("determinism")
        .material("yield_stress = 1.0e6")
        .shape("square")
        .time(0.01, 0.02, 0.002)
        .scene();
    scene.output = output.to_owned();
    scene
}

#[test]
fn identical_runs_write_identical_statistics() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run_scene(&ctx, &tiny_drum(&a), &RunOptions::default()).unwrap();
    run_scene(&ctx, &tiny_drum(&b), &RunOptions::default()).unwrap();
    let (sa, sb) = (
        std::fs::read(a.join("stats.csv")).unwrap(),
        std::fs::read(b.join("stats.csv")).unwrap(),
    );
    assert!(String::from_utf8_lossy(&sa).lines().count() > 10);
    assert_eq!(sa, sb, "two identical runs wrote different statistics");
    assert_eq!(
        std::fs::read(a.join("state.json")).unwrap(),
        std::fs::read(b.join("state.json")).unwrap()
    );
}

#[test]
fn stopped_and_resumed_run_equals_straight_run() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let (straight, split) = (dir.path().join("straight"), dir.path().join("split"));
    let full = run_scene(&ctx, &tiny_drum(&straight), &RunOptions::default()).unwrap();
    assert!(full.complete);
    // Stop between two statistics rows, mid-rotation.
    let k = 1733;
    let first = run_scene(
        &ctx,
        &tiny_drum(&split),
        &RunOptions {
            stop_at_step: Some(k),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!first.complete);
    let saved = read_state_file(&split.join("state.json"), None).unwrap();
    assert_eq!(saved.state.step, k);
    assert!(!saved.complete);
    assert!(
        !saved.state.contacts.is_empty(),
        "the stopped state should carry contact histories"
    );
    let resume = || {
        run_scene(
            &ctx,
            &tiny_drum(&split),
            &RunOptions {
                resume: Some(Resume::File(split.join("state.json"))),
                ..Default::default()
            },
        )
        .unwrap()
    };
    let resumed = resume();
    assert!(resumed.complete);
    // Its throughput is over the steps it ran, not the run's whole length.
    assert_eq!(resumed.first_step, k);
    let summary = kiln::run::Observables::read(&split).unwrap();
    let rate = resumed.particles as f64 * (resumed.steps - k) as f64 / resumed.wall_seconds;
    assert_eq!(summary.particle_steps_per_s, rate);
    // The whole run's wall time adds the sessions (wall_time.csv keeps them to the ms).
    assert_eq!(first.run_wall_seconds, Some(first.wall_seconds));
    let total = resumed.run_wall_seconds.unwrap();
    assert!(
        (total - (first.wall_seconds + resumed.wall_seconds)).abs() < 1e-3,
        "run wall time {total} s, sessions {} + {} s",
        first.wall_seconds,
        resumed.wall_seconds
    );
    assert_eq!(summary.run_wall_s, Some(total));
    let a = std::fs::read_to_string(straight.join("stats.csv")).unwrap();
    let b = std::fs::read_to_string(split.join("stats.csv")).unwrap();
    assert_eq!(a, b, "resumed statistics differ from the straight run");
    assert_eq!(
        std::fs::read(straight.join("state.json")).unwrap(),
        std::fs::read(split.join("state.json")).unwrap()
    );
    // Resumed once more at its end the run is only analysed again (as by a newer kiln): its
    // summary stays as it was, wall time and throughput of the steps it ran included.
    resume();
    assert_eq!(kiln::run::Observables::read(&split).unwrap(), summary);
}

/// An open box (its bed's top sets no grid bound any more) with a tilted planar wall: a run
/// stopped with wall contacts open and resumed equals the straight run bit for bit.
#[test]
fn a_box_with_a_planar_wall_resumes_bit_for_bit() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        r#"
name = "ramp"
{bead}
[[species]]
name = "bead"
material = "bead"
radius = 0.001
[container]
kind = "box"
width_d = 10
height_d = 10
length_d = 3
[fill]
level = 0.3
placement = "random"
[[wall]]
name = "ramp"
point = [0.0, 0.004, 0.0]
normal = [-0.3, 1.0, 0.0]
size = [0.008, 0.012]
axis = [1.0, 0.3, 0.0]
[time]
dt = 2.0e-6
duration = 0.03
stats_interval = 0.002
"#,
        bead = common::SOFT_BEAD
    );
    let scene = |out: &Path| {
        let mut s = common::scene(&text);
        s.output = out.to_owned();
        s
    };
    let (straight, split) = (dir.path().join("straight"), dir.path().join("split"));
    run_scene(&ctx, &scene(&straight), &RunOptions::default()).unwrap();
    let stop = RunOptions {
        stop_at_step: Some(9_123),
        ..Default::default()
    };
    run_scene(&ctx, &scene(&split), &stop).unwrap();
    let saved = read_state_file(&split.join("state.json"), None).unwrap();
    assert!(
        !saved.state.plane_contacts.is_empty(),
        "the stopped state should carry wall contacts"
    );
    let resume = RunOptions {
        resume: Some(Resume::Latest),
        ..Default::default()
    };
    run_scene(&ctx, &scene(&split), &resume).unwrap();
    for file in ["stats.csv", "state.json"] {
        assert!(
            std::fs::read(straight.join(file)).unwrap() == std::fs::read(split.join(file)).unwrap(),
            "{file} differs after resume"
        );
    }
}

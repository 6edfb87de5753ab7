//! Identical runs give identical statistics files, and a run stopped at step k and resumed
//! from its state file gives the same statistics as one that ran straight through.

mod common;

use std::path::Path;

use kiln::run::{read_state_file, run_scene, Resume, RunOptions};

fn tiny_drum(output: &Path) -> kiln::scene::Scene {
    let mut scene = common::scene(&format!(
        r#"
name = "determinism"
{bead}yield_stress = 1.0e6
[[species]]
name = "bead"
material = "bead"
radius = 0.001
[container]
kind = "tumbler"
shape = "square"
diameter_d = 10
length_d = 3
rpm = 30
[fill]
level = 0.4
[time]
dt = 1.0e-5
settle = 0.01
duration = 0.02
stats_interval = 0.002
"#,
        bead = common::SOFT_BEAD
    ));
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
    let resumed = run_scene(
        &ctx,
        &tiny_drum(&split),
        &RunOptions {
            resume: Some(Resume::File(split.join("state.json"))),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(resumed.complete);
    let a = std::fs::read_to_string(straight.join("stats.csv")).unwrap();
    let b = std::fs::read_to_string(split.join("stats.csv")).unwrap();
    assert_eq!(a, b, "resumed statistics differ from the straight run");
    assert_eq!(
        std::fs::read(straight.join("state.json")).unwrap(),
        std::fs::read(split.join("state.json")).unwrap()
    );
}

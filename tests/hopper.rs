//! The hopper of planar walls (Fig. 32): nothing leaves before the gate opens, then the bed
//! drains through the orifice into the catch basin; the stop criterion ends a run whose flow
//! has stopped; bad hoppers are refused.

mod common;

use std::path::Path;

fn hopper_text(extra_container: &str, duration: f64) -> String {
    format!(
        r#"
name = "hopper_test"
{bead}
[[species]]
name = "bead"
material = "bead"
radius = 0.002
[container]
kind = "hopper"
width_d = 10
height_d = 8
length_d = 3
orifice_d = 4
opens_at = 0.05
{extra_container}
[fill]
level = 0.3
placement = "random"
[time]
dt = 1.5e-5
duration = {duration:?}
stats_interval = 0.005
"#,
        bead = common::SOFT_BEAD
    )
}

#[test]
fn a_hopper_drains_once_its_gate_opens() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let mut scene = common::scene(&hopper_text("", 0.35));
    scene.output = dir.path().to_owned();
    let summary = kiln::run::run_scene(&ctx, &scene, &Default::default()).unwrap();
    let hopper = summary.hopper.expect("a hopper summary");
    let csv = std::fs::read_to_string(dir.path().join("discharge.csv")).unwrap();
    let rows: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let (t, f) = l.split_once(',').unwrap();
            (t.parse().unwrap(), f.parse().unwrap())
        })
        .collect();
    for w in rows.windows(2) {
        assert!(
            w[1].1 >= w[0].1,
            "a grain came back up through the floor: {w:?}"
        );
    }
    // Poured and settled on the closed gate: nothing below the floor.
    assert!(
        rows.iter().filter(|r| r.0 <= 0.05).all(|r| r.1 == 0.0),
        "{rows:?}"
    );
    assert!(
        hopper.discharged > 0.3,
        "only {} discharged",
        hopper.discharged
    );
    assert_eq!(hopper.discharged, rows.last().unwrap().1);
    // The observables, for scripts: summary.json.
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join(kiln::run::SUMMARY_FILE)).unwrap(),
    )
    .unwrap();
    assert_eq!(json["scene"], "hopper_test");
    assert_eq!(json["discharged"].as_f64(), Some(hopper.discharged));
    assert_eq!(json["steps"].as_u64(), Some(summary.steps));
    assert!(json["h_t"].is_null(), "an unheated run has no h_T: {json}");
}

#[test]
fn the_flow_counts_as_stopped_when_the_discharge_levels_off() {
    let stopped = |rows: &[(f64, f64)]| kiln::run::flow_stopped(rows, 0.05);
    let flowing: Vec<(f64, f64)> = (0..60)
        .map(|k| (k as f64 * 0.01, k as f64 * 0.01))
        .collect();
    assert!(!stopped(&flowing));
    let mut levelled = flowing.clone();
    levelled.extend((60..90).map(|k| (k as f64 * 0.01, 0.6)));
    assert!(stopped(&levelled));
    // Not before the gate has been open for two windows.
    let early: Vec<(f64, f64)> = (0..20).map(|k| (k as f64 * 0.01, 0.0)).collect();
    assert!(!stopped(&early));
}

#[test]
fn bad_hoppers_are_refused() {
    let err = kiln::scene::parse_scene(
        &hopper_text("", 0.35).replace("orifice_d = 4", "orifice_d = 12"),
        Path::new("hopper.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("container.orifice_d") && err.contains("narrower"),
        "{err}"
    );
    let err = kiln::scene::parse_scene(
        &hopper_text("", 0.35).replace("opens_at = 0.05", "opens_at = -1.0"),
        Path::new("hopper.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("container.opens_at"), "{err}");
    let err = kiln::scene::parse_scene(
        &hopper_text("", 0.35).replace("opens_at = 0.05", "opens_at = 1.0"),
        Path::new("hopper.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("container.opens_at") && err.contains("within"),
        "{err}"
    );
}

//! `kiln study`'s cases: from a Janus scenario, the Janus system as given, the adhesive binary
//! system without the Janus species (the pair's shares scaled to the whole bed), and the
//! free-flowing counterpart without any surface energy; each a valid scene, with the
//! prediction its Bond numbers give.

use std::path::Path;

use kiln::study::{prediction, study_cases};

#[test]
fn a_janus_scenario_yields_its_free_flowing_adhesive_and_janus_cases() {
    let path = Path::new("scenarios/janus/system_b.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let cases = study_cases(&text).unwrap();
    let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    assert_eq!(names, ["free-flowing", "adhesive", "janus"]);
    let scenes: Vec<_> = cases
        .iter()
        .map(|c| {
            kiln::scene::parse_scene(&c.text, path).unwrap_or_else(|e| panic!("{}: {e}", c.name))
        })
        .collect();
    let (free, adhesive, janus) = (&scenes[0], &scenes[1], &scenes[2]);
    // The Janus species is gone from both counterparts; the pair fills the bed in the same
    // proportion (equal volumes).
    assert_eq!(janus.species.len(), 3);
    for s in [free, adhesive] {
        assert_eq!(s.species.len(), 2);
        assert!(!s.pairs.has_janus());
        assert!(
            (s.species[0].share - 0.5).abs() < 1e-3,
            "{}",
            s.species[0].share
        );
    }
    assert!(free.pairs.pairs().iter().all(|p| p.surface_energy == 0.0));
    assert!(adhesive.pairs.pair(0, 0).surface_energy > 0.0);
    // System b: the binary system mixes (R1, R2 < 1), its extractant makes it segregate.
    assert_eq!(prediction(free), None);
    assert!(
        prediction(adhesive).unwrap().starts_with("mixed"),
        "{:?}",
        prediction(adhesive)
    );
    let p = prediction(janus).unwrap();
    assert!(
        p.starts_with("segregated") && p.contains("extractant"),
        "{p}"
    );
    // Names keep the cases' outputs apart.
    assert_eq!(janus.name, "janus_system_b_janus");
}

#[test]
fn a_binary_scenario_yields_two_cases_and_a_single_species_is_refused() {
    let text = std::fs::read_to_string("scenarios/mixing/case_c.toml").unwrap();
    let cases = study_cases(&text).unwrap();
    assert_eq!(cases.len(), 2);
    let scene = kiln::scene::parse_scene(&cases[1].text, Path::new("case_c.toml")).unwrap();
    // Case c: the small particles' own bond is strongest: predicted segregated (E).
    assert!(prediction(&scene).unwrap().starts_with("segregated"));
    let one = std::fs::read_to_string("scenarios/hopper_small.toml").unwrap();
    let err = study_cases(&one).unwrap_err();
    assert!(err.contains("two plain species"), "{err}");
}

#[test]
fn a_short_janus_drum_run_records_the_pair_and_every_species_pair() {
    // System b in a small drum for a few hundred steps: the run follows the binary pair's IS
    // (mixing.csv, its asymptotic value in summary.json) and each species pair's.
    let dir = tempfile::tempdir().unwrap();
    let path = Path::new("scenarios/janus/system_b.toml");
    let sets: Vec<kiln::scene::Override> = [
        "container.diameter_d=16",
        "container.length_d=3",
        "time.settle=0.002",
        "time.revolutions=0.002",
        "time.stats_interval=0.0005",
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let mut scene = kiln::scene::load_scene_with(path, &sets).unwrap();
    scene.output = dir.path().to_owned();
    scene.images.clear();
    let ctx = kiln::gpu::GpuContext::new().expect("GPU tests need an adapter");
    kiln::run::run_scene(&ctx, &scene, &kiln::run::RunOptions::default()).unwrap();
    let pairs = std::fs::read_to_string(dir.path().join("mixing_pairs.csv")).unwrap();
    assert!(
        pairs.starts_with("time_s,is_small_large,is_small_janus,is_large_janus\n"),
        "{pairs}"
    );
    assert!(pairs.lines().count() > 3, "{pairs}");
    let (asymptotic, curve) = kiln::study::measured(dir.path());
    assert!(!curve.is_empty());
    // Left/right start: the pair is still segregated (cells pure: IS near 0.5).
    let is = asymptotic.expect("asymptotic IS in summary.json");
    assert!(is > 0.4 && is < 0.6, "{is}");
}

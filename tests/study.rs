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

//! Bad scenario input is refused at load with the file, the key and the allowed range.

mod common;

use std::path::Path;

use kiln::scene::parse_scene;

const GOOD: &str = r#"
name = "ok"
[[material]]
name = "m"
young = 1.0e7
poisson = 0.3
density = 1000.0
friction = 0.35
[[species]]
name = "s"
material = "m"
radius = 0.001
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 10
[fill]
level = 0.4
[time]
dt = 1.0e-5
duration = 0.01
stats_interval = 0.001
"#;

fn refused(from: &str, to: &str) -> String {
    let text = GOOD.replacen(from, to, 1);
    assert_ne!(text, GOOD, "the test edit `{from}` did not apply");
    match parse_scene(&text, Path::new("scenarios/bad.toml")) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_good_scene_loads() {
    parse_scene(GOOD, Path::new("good.toml")).unwrap();
}

#[test]
fn negative_radius_is_refused_with_key_and_range() {
    let msg = refused("radius = 0.001", "radius = -0.001");
    assert!(
        msg.contains("scenarios/bad.toml")
            && msg.contains("species[0].radius")
            && msg.contains("positive"),
        "{msg}"
    );
}

#[test]
fn poisson_ratio_of_one_half_is_refused() {
    let msg = refused("poisson = 0.3", "poisson = 0.5");
    assert!(
        msg.contains("material[0].poisson") && msg.contains("(-1, 0.5)"),
        "{msg}"
    );
}

#[test]
fn fill_level_outside_unit_interval_is_refused() {
    let msg = refused("level = 0.4", "level = 1.2");
    assert!(
        msg.contains("fill.level") && msg.contains("(0, 1)"),
        "{msg}"
    );
}

#[test]
fn unknown_key_is_refused_with_its_name_and_line() {
    let msg = refused("friction = 0.35", "friction = 0.35\nfrixion = 0.2");
    assert!(msg.contains("frixion") && msg.contains("line"), "{msg}");
}

#[test]
fn unknown_material_names_the_known_ones() {
    let msg = refused("material = \"m\"", "material = \"steel\"");
    assert!(
        msg.contains("species[0].material") && msg.contains("defined: m"),
        "{msg}"
    );
}

#[test]
fn time_step_above_the_stability_limit_is_refused_with_the_limit() {
    let scene = common::scene(&GOOD.replace("dt = 1.0e-5", "dt = 1.0e-3"));
    let err = kiln::run::check_time_step(&scene, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("stability limit")
            && err.contains(&format!("{:.3e}", scene.time.dt_limit))
            && err.contains("--unsafe-dt"),
        "{err}"
    );
    // The explicit override lets it through.
    kiln::run::check_time_step(&scene, true).unwrap();
}

#[test]
fn every_shipped_scenario_loads_and_fills() {
    let mut seen = 0;
    let mut paths = Vec::new();
    for entry in std::fs::read_dir("scenarios").unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            paths.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
        } else {
            paths.push(path);
        }
    }
    // A scenario with a [sweep] table: each of its variants.
    let scenes = |path: &std::path::Path| -> Vec<kiln::scene::Scene> {
        let text = std::fs::read_to_string(path).unwrap();
        if text.contains("[sweep") {
            let plan = kiln::sweep::SweepPlan::load(path).unwrap_or_else(|e| panic!("{e}"));
            let root = std::env::temp_dir();
            let variants = plan.scenes(&root).unwrap_or_else(|e| panic!("{e}"));
            variants.into_iter().map(|(_, scene, _)| scene).collect()
        } else {
            vec![kiln::scene::load_scene(path).unwrap_or_else(|e| panic!("{e}"))]
        }
    };
    for path in paths {
        if path.extension().is_some_and(|e| e == "toml") {
            for scene in scenes(&path) {
                kiln::run::check_time_step(&scene, false)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                let p = kiln::setup::initial_particles(&scene)
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                assert!(p.n_free >= 2, "{}", path.display());
                // The fill starts without overlaps (free–free and free–wall; z periodic).
                let period = scene.container.periodic_length();
                for i in 0..p.n_free {
                    for j in i + 1..p.len() {
                        let mut d = p.position[j] - p.position[i];
                        if let Some(l) = period {
                            d.z -= l * (d.z / l).round();
                        }
                        assert!(
                            d.length() >= p.radius[i] + p.radius[j],
                            "{}: particles {i} and {j} overlap at the start",
                            path.display()
                        );
                    }
                }
                seen += 1;
            }
        }
    }
    assert!(seen >= 4);
}

const JANUS: &str = "[species.janus]\nface_a = { surface_energy = 0.5 }\nface_b = { surface_energy = 0.05 }\n[container]";

#[test]
fn bad_janus_species_are_refused_with_key_and_reason() {
    // The good Janus scene loads.
    let good = GOOD.replacen("[container]", JANUS, 1);
    let scene = parse_scene(&good, Path::new("janus.toml")).unwrap();
    assert!(scene.pairs.has_janus() && scene.tracks_orientation());
    let msg = refused(
        "[container]",
        "[species.janus]\nface_a = { surface_energy = 0.5 }\n[container]",
    );
    assert!(
        msg.contains("species[0].janus.face_b") && msg.contains("both faces"),
        "{msg}"
    );
    let msg = refused(
        "[container]",
        &JANUS.replace(
            "face_a = { surface_energy = 0.5 }",
            "face_a = { friction = 0.2 }",
        ),
    );
    assert!(
        msg.contains("species[0].janus.face_a.surface_energy") && msg.contains("missing"),
        "{msg}"
    );
    let msg = refused("[container]", &JANUS.replace("0.05", "-0.05"));
    assert!(
        msg.contains("species[0].janus.face_b.surface_energy") && msg.contains(">= 0"),
        "{msg}"
    );
    let msg = refused(
        "[container]",
        &JANUS.replace("0.5 }", "0.0 }").replace("0.05", "0.0"),
    );
    assert!(
        msg.contains("species[0].janus") && msg.contains("adheres"),
        "{msg}"
    );
    let msg = refused(
        "[container]",
        &format!(
            "{}\naxis = [0, 0, 0]\n[container]",
            JANUS.trim_end_matches("[container]")
        ),
    );
    assert!(msg.contains("species[0].janus.axis"), "{msg}");
    // Janus fractions: the shares are fractions of the bed and must add up to 1.
    let two = GOOD.replacen(
        "radius = 0.001\n",
        "radius = 0.001\nshare = 0.7\n[[species]]\nname = \"j\"\nmaterial = \"m\"\nradius = 0.001\nshare = 0.2\n",
        1,
    );
    let two = two.replacen("[container]", JANUS, 1);
    let msg = match parse_scene(&two, Path::new("scenarios/bad.toml")) {
        Ok(_) => panic!("shares of 0.9 in all were accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        msg.contains("share") && msg.contains("add up to 1"),
        "{msg}"
    );
    parse_scene(
        &two.replace("share = 0.2", "share = 0.3"),
        Path::new("ok.toml"),
    )
    .unwrap();
}

#[test]
fn a_sampling_cell_smaller_than_a_particle_is_refused() {
    let msg = refused("[time]", "[output]\nmixing_cell_d = 0.5\n[time]");
    assert!(
        msg.contains("output.mixing_cell_d") && msg.contains("at least 1 diameter"),
        "{msg}"
    );
    let msg = refused("[time]", "[output]\nmixing_min_particles = 1\n[time]");
    assert!(msg.contains("output.mixing_min_particles"), "{msg}");
}

const IMAGE: &str = "\n[[output.image]]\nevery = 0.005\ncolor = \"species\"\n";

fn refused_image(from: &str, to: &str) -> String {
    let text = format!("{GOOD}{IMAGE}").replacen(from, to, 1);
    match parse_scene(&text, Path::new("scenarios/bad.toml")) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn an_image_series_loads() {
    let scene = parse_scene(&format!("{GOOD}{IMAGE}"), Path::new("good.toml")).unwrap();
    assert_eq!(scene.images[0].steps, vec![500, 1000]);
}

#[test]
fn unknown_colouring_is_refused() {
    let msg = refused_image("color = \"species\"", "color = \"rainbow\"");
    assert!(
        msg.contains("output.image[0].color") && msg.contains("species, speed, orientation"),
        "{msg}"
    );
}

#[test]
fn zero_and_enormous_image_sizes_are_refused() {
    let msg = refused_image("color = \"species\"", "color = \"species\"\nwidth = 0");
    assert!(
        msg.contains("output.image[0].width") && msg.contains("64..=8192"),
        "{msg}"
    );
    let msg = refused_image(
        "color = \"species\"",
        "color = \"species\"\nheight = 100000",
    );
    assert!(msg.contains("output.image[0].height"), "{msg}");
}

#[test]
fn snapshot_time_beyond_the_run_is_refused() {
    let msg = refused_image("every = 0.005", "at = [0.005, 0.5]");
    assert!(
        msg.contains("output.image[0].at") && msg.contains("within the run"),
        "{msg}"
    );
}

#[test]
fn unwritable_output_folder_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, b"not a folder").unwrap();
    let mut scene = common::scene(GOOD);
    scene.output = blocker.join("out");
    let ctx = common::gpu();
    let err = kiln::run::run_scene(&ctx, &scene, &kiln::run::RunOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("out"), "{err}");
    assert!(!scene.output.exists());
}

#[test]
fn an_overlap_scale_below_the_f32_spacing_of_overlaps_is_refused_with_the_numbers() {
    // Metre-sized, very stiff, nearly weightless spheres: Hertz overlaps of about 1 µm against
    // an f32 overlap spacing of 0.24 µm.
    let text = GOOD
        .replacen("young = 1.0e7", "young = 1.0e12", 1)
        .replacen("density = 1000.0", "density = 1.0e-6", 1)
        .replacen("radius = 0.001", "radius = 1.0", 1);
    let e = match parse_scene(&text, Path::new("scenarios/bad.toml")) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("smallest overlap scale") && e.contains("resolves overlaps"),
        "{e}"
    );
}

#[test]
fn a_misspelt_key_is_reported_at_its_own_line() {
    // In the tagged [container] table the TOML reader would point at the table's header.
    let msg = refused("rpm = 10", "rmp = 10");
    assert!(
        msg.contains("line 18: unknown key `rmp`") && msg.contains("`rpm`"),
        "{msg}"
    );
    let msg = refused("friction = 0.35", "frictoin = 0.35");
    assert!(msg.contains("line 8") && msg.contains("frictoin"), "{msg}");
}

#[test]
fn output_checkpoints_and_vtk_are_checked() {
    let msg = refused("[time]", "[output]\ncheckpoint_every = -1.0\n[time]");
    assert!(
        msg.contains("output.checkpoint_every") && msg.contains("positive"),
        "{msg}"
    );
    let msg = refused("[time]", "[output]\ncheckpoint_every_minutes = 0\n[time]");
    assert!(msg.contains("output.checkpoint_every_minutes"), "{msg}");
    let msg = refused(
        "[time]",
        "[[output.vtk]]\nname = \"a b\"\nevery = 0.001\n[time]",
    );
    assert!(msg.contains("output.vtk[0].name"), "{msg}");
    let msg = refused("[time]", "[[output.vtk]]\nat = [5.0]\n[time]");
    assert!(
        msg.contains("output.vtk[0].at") && msg.contains("within the run"),
        "{msg}"
    );
    let msg = refused("diameter_d = 10", "diameter_d = 1000000");
    assert!(msg.contains("100000"), "the upper bound is stated: {msg}");
}

#[test]
fn bad_planar_walls_are_refused_with_key_and_reason() {
    let wall = |keys: &str| format!("[[wall]]\n{keys}\n[time]");
    let cases = [
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 0.0]", "wall[0].normal", "non-zero"),
        ("point = [0.0, nan, 0.0]\nnormal = [0.0, 1.0, 0.0]", "wall[0].point", "finite"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nsize = [0.01, 0.01]\naxis = [0.0, 1.0, 0.0]", "wall[0].axis", "in the plane"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nsize = [0.01, 0.01]", "wall[0].axis", "needs"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\ntemperature = 400.0", "wall[0].temperature", "[heat]"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nvelocity = [0.1, 0.0, 0.0]\nmoves_from = 5.0", "wall[0].moves_from", "run ends"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]", "wall[0].normal", "periodic"),
        ("point = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"steel\"", "wall[0].material", "no such material"),
    ];
    for (keys, key, reason) in cases {
        let msg = refused("[time]", &wall(keys));
        assert!(msg.contains(key) && msg.contains(reason), "{keys}: {msg}");
    }
}

#[test]
fn a_wall_that_starts_inside_the_bed_is_refused() {
    // A horizontal plane through the middle of the initial bed.
    let text = GOOD.replacen(
        "[time]",
        "[[wall]]\nname = \"shelf\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n[time]",
        1,
    );
    let scene = parse_scene(&text, Path::new("shelf.toml")).unwrap();
    let err = kiln::setup::initial_particles(&scene)
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"shelf\" starts inside the bed"), "{err}");
}

#[test]
fn a_random_fill_places_non_overlapping_particles_inside_the_drum() {
    use kiln::setup::initial_particles;
    let random = GOOD.replacen("level = 0.4", "level = 0.4\nplacement = \"random\"", 1);
    let scene = parse_scene(&random, Path::new("random.toml")).unwrap();
    let p = initial_particles(&scene).unwrap();
    let lattice = initial_particles(&parse_scene(GOOD, Path::new("good.toml")).unwrap()).unwrap();
    assert_eq!(
        p.n_free, lattice.n_free,
        "the same count as the lattice fill"
    );
    let (d, drum, length) = (0.002, 0.02, 0.006);
    for i in 0..p.n_free {
        let x = p.position[i];
        assert!(
            x.x.hypot(x.y) <= drum / 2.0 - 0.5 * d,
            "particle {i} outside the drum"
        );
        assert!((0.0..length).contains(&x.z));
        for j in 0..i {
            let mut s = p.position[j] - x;
            s.z -= length * (s.z / length).round();
            assert!(s.length() >= d, "particles {i} and {j} overlap");
        }
    }
    // Spread over the whole drum (to be poured), not stacked from the bottom.
    assert!(p.position[..p.n_free].iter().any(|x| x.y > drum / 4.0));
    // Deterministic by seed.
    assert_eq!(initial_particles(&scene).unwrap(), p);
    let other = parse_scene(
        &random.replacen("level = 0.4", "level = 0.4\nseed = 7", 1),
        Path::new("r.toml"),
    )
    .unwrap();
    assert_ne!(initial_particles(&other).unwrap().position, p.position);
    // Past random packing's jamming point: refused with the count placed.
    let full = random.replacen("level = 0.4", "level = 0.9", 1);
    let err = initial_particles(&parse_scene(&full, Path::new("full.toml")).unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("random placement found room for only"),
        "{err}"
    );
    let msg = refused("level = 0.4", "level = 0.4\nplacement = \"heap\"");
    assert!(msg.contains("fill.placement"), "{msg}");
}

#[test]
fn area_shares_outside_zero_to_one_or_mixed_with_volume_shares_are_refused() {
    let path = std::path::Path::new("scenarios/flow_aids/hopper_aid_D.toml");
    let refused = |set: &[&str]| {
        let o: Vec<kiln::scene::Override> = set.iter().map(|s| s.parse().unwrap()).collect();
        kiln::scene::load_scene_with(path, &o)
            .unwrap_err()
            .to_string()
    };
    let e = refused(&["species.aid.area_share=1.5"]);
    assert!(
        e.contains("hopper_aid_D.toml")
            && e.contains("species[1].area_share")
            && e.contains("[0, 1]"),
        "{e}"
    );
    let e = refused(&["species.aid.area_share=-0.1"]);
    assert!(
        e.contains("species[1].area_share") && e.contains("[0, 1]"),
        "{e}"
    );
    let e = refused(&["species.host.area_share=0.9"]);
    assert!(e.contains("more than 1"), "{e}");
    let e = refused(&["species.host.area_share=0.5"]);
    assert!(e.contains("add up to 1"), "{e}");
    let e = refused(&["species.host.share=1.0"]);
    assert!(
        e.contains("species[0].share") && e.contains("area_share"),
        "{e}"
    );
    let e = refused(&["species.host.area_share=0", "species.aid.area_share=0"]);
    assert!(e.contains("add up to 1"), "{e}");
    // A key that no table has is refused by the scene's own check.
    let e = refused(&["container.width=3"]);
    assert!(e.contains("unknown") && e.contains("width"), "{e}");
}

#[test]
fn a_walls_temperature_scale_needs_walls_held_at_a_temperature() {
    let msg = refused_image(
        "color = \"species\"",
        "color = \"species\"\ntemperature_scale = \"walls\"",
    );
    assert!(
        msg.contains("output.image[0].temperature_scale") && msg.contains("wall_temperature"),
        "{msg}"
    );
    let msg = refused_image(
        "color = \"species\"",
        "color = \"species\"\ntemperature_scale = \"kelvin\"",
    );
    assert!(msg.contains("bed") && msg.contains("walls"), "{msg}");
    // The top of the walls' scale: in (0, 1], and only with that scale.
    let msg = refused_image(
        "color = \"species\"",
        "color = \"species\"\nscaled_top = 1.5",
    );
    assert!(
        msg.contains("output.image[0].scaled_top") && msg.contains("(0, 1]"),
        "{msg}"
    );
    let msg = refused_image(
        "color = \"species\"",
        "color = \"species\"\nscaled_top = 0.5",
    );
    assert!(
        msg.contains("output.image[0].scaled_top") && msg.contains("temperature_scale = \"walls\""),
        "{msg}"
    );
    let heated = std::fs::read_to_string("scenarios/drum_heated.toml")
        .unwrap()
        .replacen(
            "color = \"temperature\"",
            "color = \"temperature\"\ntemperature_scale = \"walls\"\nscaled_top = 0.02",
            1,
        );
    let scene = parse_scene(&heated, Path::new("scenarios/drum_heated.toml")).unwrap();
    assert_eq!(scene.images[0].options.scaled_top, 0.02);
}

#[test]
fn a_companion_field_needs_a_positive_factor_and_a_file_name_label() {
    let heated = std::fs::read_to_string("scenarios/drum_heated.toml").unwrap();
    let with = |table: &str| {
        let text = heated.replacen("[time]", &format!("{table}\n[time]"), 1);
        parse_scene(&text, Path::new("scenarios/drum_heated.toml"))
    };
    let scene = with("[heat.companion]\nlabel = \"al\"\nconductivity_factor = 1000.0").unwrap();
    assert_eq!(scene.companion().unwrap().conductivity_factor, 1000.0);
    for (table, key, why) in [
        (
            "[heat.companion]\nlabel = \"al\"\nconductivity_factor = 0.0",
            "heat.companion.conductivity_factor",
            "positive",
        ),
        (
            "[heat.companion]\nlabel = \"al\"\nconductivity_factor = -2.0",
            "heat.companion.conductivity_factor",
            "positive",
        ),
        (
            "[heat.companion]\nlabel = \"al/../x\"\nconductivity_factor = 2.0",
            "heat.companion.label",
            "letters, digits",
        ),
        (
            "[heat.companion]\nlabel = \"\"\nconductivity_factor = 2.0",
            "heat.companion.label",
            "letters, digits",
        ),
    ] {
        let msg = with(table).map(|_| ()).unwrap_err().to_string();
        assert!(msg.contains(key) && msg.contains(why), "{table}: {msg}");
    }
    // A key it does not know, with the ones it does.
    let msg = with("[heat.companion]\nlabel = \"al\"\nfactor = 2.0")
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("factor") && msg.contains("conductivity_factor"),
        "{msg}"
    );
}

#[test]
fn schedules_that_cannot_be_meant_are_refused_before_anything_is_listed() {
    for bad in ["-1.0", "0.0", "-inf", "nan"] {
        let msg = refused_image("every = 0.005", &format!("every_revolutions = {bad}"));
        assert!(
            msg.contains("output.image[0].every_revolutions") && msg.contains("positive"),
            "{bad}: {msg}"
        );
    }
    // One image a step over 1e6 steps: refused with the count, not written for hours.
    let text = format!("{GOOD}{IMAGE}")
        .replacen("duration = 0.01", "duration = 10.0", 1)
        .replacen("every = 0.005", "every = 1.0e-5", 1);
    let msg = parse_scene(&text, Path::new("bad.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("output.image[0].every") && msg.contains("1000000 snapshots"),
        "{msg}"
    );
    let msg = refused_image("color = \"species\"", "color = \"species\"\nname = \"a/b\"");
    assert!(
        msg.contains("output.image[0].name") && msg.contains("file name stem"),
        "{msg}"
    );
}

#[test]
fn values_past_any_material_are_refused_with_the_reason() {
    for (from, to, key) in [
        (
            "friction = 0.35",
            "friction = 1e300",
            "material[0].friction",
        ),
        (
            "friction = 0.35",
            "friction = 0.35\nsurface_energy = 1e300",
            "material[0].surface_energy",
        ),
        (
            "friction = 0.35",
            "friction = 0.35\ndamping = 4e9",
            "material[0].damping",
        ),
        ("young = 1.0e7", "young = 1.0e14", "material[0].young"),
        (
            "radius = 0.001",
            "radius = 0.001\nshare = 1e300",
            "species[0].share",
        ),
    ] {
        let msg = refused(from, to);
        assert!(
            msg.contains(key) && (msg.contains("at most") || msg.contains("below")),
            "{to}: {msg}"
        );
        assert!(
            !msg.contains("00000000000"),
            "{to}: the value is written out digit by digit: {msg}"
        );
    }
    // A time step that would wrap the step counter.
    let msg = refused("dt = 1.0e-5", "dt = 1.0e-30");
    assert!(msg.contains("`time`") && msg.contains("steps"), "{msg}");
}

#[test]
fn a_set_that_breaks_the_scenario_is_named_not_a_line_of_the_rewritten_text() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.toml");
    std::fs::write(&path, GOOD).unwrap();
    let set = |s: &str| s.parse::<kiln::scene::Override>().unwrap();
    let err = kiln::scene::load_scene_with(
        &path,
        &[set("container.rpm=5"), set("material.m.friction=abc")],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("--set material.m.friction = \"abc\"")
            && err.contains("expected f64")
            && !err.contains("line"),
        "{err}"
    );
    let err = kiln::scene::load_scene_with(&path, &[set("container.rpmm=5")])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--set container.rpmm") && err.contains("unknown field"),
        "{err}"
    );
}

#[test]
fn a_value_of_the_wrong_type_in_a_tagged_table_is_named_by_its_key_and_line() {
    // [container] is a tagged table: the TOML reader reports at its header, without the key.
    let msg = refused("rpm = 10", "rpm = \"fast\"");
    assert!(
        msg.contains("`rpm` = \"fast\"") && msg.contains("line 18") && msg.contains("expected f64"),
        "{msg}"
    );
}

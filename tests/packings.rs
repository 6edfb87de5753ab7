//! Packings: a run's initial packing exported to CSV (or VTK, or its state file) and imported as
//! `fill.file` reproduces the run bit for bit; a bed laid twice along the periodic axis moves as
//! the bed it was copied from; a collision rig starts from exact positions (two spheres touching at rest);
//! bad packings are refused with the file, the row and the reason, before the first step.

mod common;

use std::path::Path;

use kiln::run::{run_scene, RunOptions};
use kiln::scene::{load_scene, Scene};

fn drum_text(fill: &str) -> String {
    format!(
        r#"
name = "packing"
{bead}
[[species]]
name = "small"
material = "bead"
radius = 0.001
[[species]]
name = "large"
material = "bead"
radius = 0.0012
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 30
[fill]
level = 0.4
{fill}
[time]
dt = 1.0e-5
settle = 0.005
duration = 0.01
stats_interval = 0.001
"#,
        bead = common::SOFT_BEAD
    )
}

fn scene_in(dir: &Path, name: &str, text: &str, output: &str) -> Scene {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let mut scene = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.output = dir.join(output);
    scene
}

#[test]
fn an_exported_packing_reproduces_its_run_bit_for_bit() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let original = scene_in(
        dir.path(),
        "a.toml",
        &drum_text("arrangement = \"left_right\""),
        "a",
    );
    // The initial state as the GPU holds it, then its particles as CSV.
    run_scene(
        &ctx,
        &original,
        &RunOptions {
            stop_at_step: Some(0),
            ..Default::default()
        },
    )
    .unwrap();
    let start = kiln::run::read_state_file(&dir.path().join("a/state.json"), None).unwrap();
    let csv = kiln::setup::packing::packing_csv(&original, &start.state);
    std::fs::write(dir.path().join("packing.csv"), &csv).unwrap();
    assert_eq!(csv.lines().count(), 1 + start.state.particles.n_free);

    // The same packing as VTK and as the state file itself.
    kiln::vtk::write_particles(
        &dir.path().join("packing.vtp"),
        &start.state,
        kiln::vtk::Part::Free,
    )
    .unwrap();
    std::fs::copy(
        dir.path().join("a/state.json"),
        dir.path().join("packing.json"),
    )
    .unwrap();

    let full = run_scene(&ctx, &original, &RunOptions::default()).unwrap();
    let stats = |d: &str| std::fs::read(dir.path().join(d).join("stats.csv")).unwrap();
    let state = |d: &str| {
        kiln::run::read_state_file(&dir.path().join(d).join("state.json"), None)
            .unwrap()
            .state
    };
    for (k, file) in ["packing.csv", "packing.vtp", "packing.json"]
        .iter()
        .enumerate()
    {
        let out = format!("b{k}");
        let imported = scene_in(
            dir.path(),
            &format!("b{k}.toml"),
            &drum_text(&format!("file = \"{file}\"")),
            &out,
        );
        let again = run_scene(&ctx, &imported, &RunOptions::default()).unwrap();
        assert_eq!(full.steps, again.steps);
        assert!(
            stats("a") == stats(&out),
            "statistics differ after the round trip through {file}"
        );
        assert!(
            state("a") == state(&out),
            "final states differ after the round trip through {file}"
        );
    }
}

/// `kiln export --repeat-axial`: a bed settled in a 4 d slice, laid twice into an 8 d drum, moves
/// as the slice does. By periodicity the doubled drum's exact motion is the slice's, each copy
/// offset by one period; the runs differ only in float rounding (each particle's pairs are
/// summed in a different order), which a few hundred steps of a slowly shearing bed keep to
/// nanometres. The tolerance, 1e-4 d, is far below what a copy laid at a wrong offset, an
/// overlapping seam or wall particles that do not repeat would show (tens of micrometres:
/// the bed's overlaps). The slice has an even number of wall rows (4), so that the long drum's
/// alternating rows repeat the slice's.
#[test]
fn a_bed_laid_twice_along_the_axis_moves_as_its_slice() {
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let slice_text = |fill: &str| drum_text(fill).replace("length_d = 3", "length_d = 4");
    let slice = scene_in(dir.path(), "slice.toml", &slice_text(""), "slice");
    run_scene(&ctx, &slice, &RunOptions::default()).unwrap();
    let settled = kiln::run::read_state_file(&dir.path().join("slice/state.json"), None)
        .unwrap()
        .state;
    let n = settled.particles.n_free;
    let csv =
        |copies| kiln::setup::packing::repeated_packing_csv(&slice, &settled, copies).unwrap();
    std::fs::write(dir.path().join("one.csv"), csv(1)).unwrap();
    std::fs::write(dir.path().join("two.csv"), csv(2)).unwrap();
    assert_eq!(csv(2).lines().count(), 1 + 2 * n);
    assert!(kiln::setup::packing::repeated_packing_csv(&slice, &settled, 0).is_err());
    // A slice of 3 d has 3 wall rows, alternately shifted: its copies' walls would not line up.
    let odd = scene_in(dir.path(), "odd.toml", &drum_text(""), "odd");
    let refused = kiln::setup::packing::repeated_packing_csv(&odd, &settled, 2).unwrap_err();
    assert!(refused.contains("3 rows"), "{refused}");

    let once = scene_in(
        dir.path(),
        "once.toml",
        &slice_text("file = \"one.csv\""),
        "once",
    );
    let twice_text = drum_text("file = \"two.csv\"").replace("length_d = 3", "length_d = 8");
    let twice = scene_in(dir.path(), "twice.toml", &twice_text, "twice");
    for scene in [&once, &twice] {
        run_scene(&ctx, scene, &RunOptions::default()).unwrap();
    }
    let end = |d: &str| {
        kiln::run::read_state_file(&dir.path().join(d).join("state.json"), None)
            .unwrap()
            .state
            .particles
    };
    let (a, b) = (end("once"), end("twice"));
    assert_eq!(b.n_free, 2 * n);
    let length = slice.container.periodic_length().unwrap();
    let d = 2.0 * slice.max_radius();
    let mut worst = 0.0f64;
    for copy in 0..2 {
        for i in 0..n {
            let expected = a.position[i];
            let got = b.position[copy * n + i];
            // Axial distance on the slice's period (both copies wrap onto the slice).
            let dz = (got.z - expected.z).rem_euclid(length);
            let dz = dz.min(length - dz);
            let miss =
                ((got.x - expected.x).powi(2) + (got.y - expected.y).powi(2) + dz * dz).sqrt();
            worst = worst.max(miss);
        }
    }
    assert!(
        worst < 1e-4 * d,
        "the doubled bed left its slice's motion: worst miss {worst:e} m ({:.2e} d)",
        worst / d
    );
    println!(
        "worst miss {worst:e} m ({:.2e} d) over {n} particles x 2",
        worst / d
    );
}

#[test]
fn a_collision_rig_starts_from_two_spheres_touching_at_rest() {
    let dir = tempfile::tempdir().unwrap();
    let r = 1.0e-4;
    // Touching exactly, at rest: a legal start, which stays at rest (no force at zero overlap).
    std::fs::write(
        dir.path().join("pair.csv"),
        format!(
            "x,y,z,radius,species,vx,vy,vz\n{:?},0,0,{r:?},p,0,0,0\n{r:?},0,0,{r:?},p,0,0,0\n",
            -r
        ),
    )
    .unwrap();
    let text = common::collision_text(0.01, 0.0, None, 0.3, "1.0e-9")
        .replace("name = \"collision\"", "name = \"touching\"")
        .replace("[container]", "[fill]\nfile = \"pair.csv\"\n[container]");
    let scene = scene_in(dir.path(), "pair.toml", &text, "out");
    let start = common::initial_state(&scene);
    assert_eq!(start.particles.position[0].x, -r);
    assert_eq!(start.particles.position[1].x, r);
    assert_eq!(start.particles.velocity[1], glam::DVec3::ZERO);
    let ctx = common::gpu();
    let summary = run_scene(&ctx, &scene, &RunOptions::default()).unwrap();
    assert!(summary.complete);
    assert_eq!(summary.last.kinetic_translational, 0.0);
    // A rig has no periodic axis to lay copies along.
    let refused = kiln::setup::packing::repeated_packing_csv(&scene, &start, 2).unwrap_err();
    assert!(refused.contains("no periodic axis"), "{refused}");
    let end = kiln::run::read_state_file(&dir.path().join("out/state.json"), None).unwrap();
    let gap = (end.state.particles.position[1] - end.state.particles.position[0]).length();
    assert!(
        (gap - 2.0 * r).abs() < 1e-12,
        "the pair moved: centre distance {gap:e} m"
    );
}

/// Refusals of bad packing files, each naming the row and the reason.
#[test]
fn bad_packings_are_refused_with_row_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str); 10] = [
        (
            "x,y,z,radius,species\n0,0,NaN,0.001,small\n",
            "row 2",
            "not finite",
        ),
        (
            "x,y,z,radius,species\n0,0,0.001,-0.001,small\n",
            "row 2",
            "radius -0.001 is not a positive",
        ),
        (
            "x,y,radius,species\n0,0,0.001,small\n",
            "row 1",
            "missing column \"z\"",
        ),
        (
            "x,y,z,radius,species,vx\n0,0,0.001,0.001,small,1\n",
            "row 1",
            "give all of the columns vx, vy, vz",
        ),
        (
            "x,y,z,radius,species\n0,0,0.001,0.001,sand\n",
            "row 2",
            "species \"sand\"",
        ),
        (
            "x,y,z,radius,species\n0,0,0.001,0.002,small\n",
            "row 2",
            "species \"small\" has radius",
        ),
        (
            "x,y,z,radius,species\n0,0.5,0.001,0.001,small\n",
            "row 2",
            "inside the container",
        ),
        (
            "x,y,z,radius,species\n0,0,0.001,0.001,small\n0.001,0,0.001,0.001,small\n",
            "row 3",
            "overlaps row 2",
        ),
        (
            "x,y,z,radius,species\n0,-0.0118,0.0012,0.001,small\n",
            "row 2",
            "overlaps the wall particle at",
        ),
        (
            "x,y,z,radius,species,colour\n0,0,0.001,0.001,small,red\n",
            "row 1",
            "unknown column \"colour\"",
        ),
    ];
    for (k, (csv, row, reason)) in cases.iter().enumerate() {
        let file = format!("bad{k}.csv");
        std::fs::write(dir.path().join(&file), csv).unwrap();
        let scene = scene_in(
            dir.path(),
            &format!("bad{k}.toml"),
            &drum_text(&format!("file = \"{file}\"")),
            "out",
        );
        let err = kiln::setup::initial_particles(&scene)
            .expect_err(&format!("case {k} should be refused"))
            .to_string();
        assert!(
            err.contains(&file) && err.contains(row) && err.contains(reason),
            "case {k}: expected {row} and \"{reason}\", got: {err}"
        );
    }
    // A missing file is refused when the scene loads, naming the key.
    let path = dir.path().join("missing.toml");
    std::fs::write(&path, drum_text("file = \"nowhere.csv\"")).unwrap();
    let err = load_scene(&path).unwrap_err().to_string();
    assert!(
        err.contains("fill.file") && err.contains("no such file"),
        "{err}"
    );
}

/// Packings as spreadsheets and pandas write them: a byte-order mark, CRLF line ends, quoted
/// fields and a leading index column are read as the plain file.
#[test]
fn spreadsheet_and_pandas_csv_read_as_the_plain_file() {
    let dir = tempfile::tempdir().unwrap();
    let plain = "x,y,z,radius,species\n0,0,0.001,0.001,small\n0.003,0,0.001,0.001,small\n";
    let variants = [
        ("plain.csv", plain.to_owned()),
        ("bom.csv", format!("\u{feff}{}", plain.replace('\n', "\r\n"))),
        (
            "pandas.csv",
            ",x,y,z,radius,species\n0,0,0,0.001,0.001,small\n1,0.003,0,0.001,0.001,small\n".into(),
        ),
        (
            "quoted.csv",
            "\"x\",\"y\",\"z\",\"radius\",\"species\"\n0,0,0.001,0.001,\"small\"\n0.003,0,0.001,0.001,\"small\"\n".into(),
        ),
    ];
    let mut read = Vec::new();
    for (file, text) in &variants {
        std::fs::write(dir.path().join(file), text).unwrap();
        let scene = scene_in(
            dir.path(),
            &format!("{file}.toml"),
            &drum_text(&format!("file = \"{file}\"")),
            "out",
        );
        let p = kiln::setup::initial_particles(&scene).unwrap_or_else(|e| panic!("{file}: {e}"));
        read.push((p.position[..p.n_free].to_vec(), p.body[..p.n_free].to_vec()));
    }
    for (k, r) in read.iter().enumerate().skip(1) {
        assert_eq!(r, &read[0], "{} differs from the plain file", variants[k].0);
    }
}

/// A state exported after the drum turned seeds a new run (README: exports read back): a
/// circle's walls start where they stood, so the bed nests between them as it did; a turned
/// square is refused with how to get a packing it takes.
#[test]
fn a_turned_drums_state_seeds_a_new_run_with_its_walls_where_they_stood() {
    let dir = tempfile::tempdir().unwrap();
    // 30 rpm for 0.01 s after settling: the walls turn by 1.8 degrees, several times the
    // overlap the import accepts at the wall.
    let first = scene_in(
        dir.path(),
        "first.toml",
        &drum_text("arrangement = \"left_right\""),
        "first",
    );
    let ctx = common::gpu();
    run_scene(&ctx, &first, &RunOptions::default()).unwrap();
    let state_path = first.output.join("state.json");
    let turned = kiln::run::read_state_file(&state_path, None)
        .unwrap()
        .state
        .particles;
    let second = scene_in(
        dir.path(),
        "second.toml",
        &drum_text(&format!("file = \"{}\"", state_path.display())),
        "second",
    );
    let start = kiln::setup::initial_particles(&second).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(start.n_free, turned.n_free);
    assert_eq!(
        start.position[start.n_free..],
        turned.position[turned.n_free..]
    );
    assert_eq!(
        start.wall_reference,
        start.position[start.n_free..].to_vec()
    );
    // The same drum square, turned: refused, saying why.
    let square = |fill: &str| drum_text(fill).replace("shape = \"circle\"", "shape = \"square\"");
    let first = scene_in(
        dir.path(),
        "sq.toml",
        &square("arrangement = \"left_right\""),
        "sq",
    );
    run_scene(&ctx, &first, &RunOptions::default()).unwrap();
    let second = scene_in(
        dir.path(),
        "sq2.toml",
        &square(&format!(
            "file = \"{}\"",
            first.output.join("state.json").display()
        )),
        "sq2",
    );
    let err = kiln::setup::initial_particles(&second)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("a drum that turned") && err.contains("--resume"),
        "{err}"
    );
}

/// A LAMMPS dump of a state's free particles: `snapshots` copies (only the last counts),
/// atoms listed last to first, the columns in LIGGGHTS' order or without `radius`.
fn dump_text(scene: &Scene, state: &kiln::state::SimState, with_radius: bool) -> String {
    let p = &state.particles;
    let l = scene.container.periodic_length().unwrap();
    let mut out = String::new();
    for snapshot in 0..2 {
        out.push_str(&format!(
            "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff pp\n-0.02 0.02\n-0.02 0.02\n0 {l:?}\n",
            snapshot * 1000,
            p.n_free
        ));
        out.push_str(if with_radius {
            "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n"
        } else {
            "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz\n"
        });
        for i in (0..p.n_free).rev() {
            let (x, v, w) = (p.position[i], p.velocity[i], p.omega[i]);
            // The first snapshot is elsewhere: only the last one is read.
            let shift = if snapshot == 0 { 1e-4 } else { 0.0 };
            out.push_str(&format!(
                "{} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                i + 1,
                p.body[i] + 1,
                x.x + shift,
                x.y,
                x.z,
                v.x,
                v.y,
                v.z,
                w.x,
                w.y,
                w.z
            ));
            if with_radius {
                out.push_str(&format!(" {:?}", p.radius[i]));
            }
            out.push('\n');
        }
    }
    out
}

#[test]
fn lammps_data_files_and_dumps_read_as_packings_and_kiln_writes_what_they_read() {
    use kiln::setup::lammps::lammps_data;
    use kiln::setup::packing::read_packing;
    let dir = tempfile::tempdir().unwrap();
    let original = scene_in(
        dir.path(),
        "a.toml",
        &drum_text("arrangement = \"left_right\""),
        "a",
    );
    let mut state = common::initial_state(&original);
    // Moving particles, so that velocities and spins are carried too.
    for i in 0..state.particles.n_free {
        state.particles.velocity[i] = glam::DVec3::new(0.01 * i as f64, -0.02, 0.003);
        state.particles.omega[i] = glam::DVec3::new(1.0, 2.0, -0.5 * i as f64);
    }
    let p = &state.particles;
    let same = |scene_file: &str, fill: &str, file_text: &str, file: &str| {
        std::fs::write(dir.path().join(file), file_text).unwrap();
        let scene = scene_in(dir.path(), scene_file, &drum_text(fill), "b");
        read_packing(&scene, scene.fill.file.as_ref().unwrap())
    };

    // kiln's data file, read back: every value exact (floats written to round-trip).
    let data = lammps_data(&original, &state);
    assert!(data.contains("Atoms # granular") && data.contains("2 atom types"));
    let read = same("b.toml", "file = \"bed.data\"", &data, "bed.data").unwrap();
    assert_eq!(read.particles.len(), p.n_free);
    for (i, q) in read.particles.iter().enumerate() {
        assert_eq!(q.position, p.position[i], "atom {}", i + 1);
        assert_eq!(q.species, p.body[i]);
        assert_eq!((q.velocity, q.omega), (p.velocity[i], p.omega[i]));
    }

    // A dump (the last of two snapshots, atoms in any order): the same particles.
    let read = same(
        "c.toml",
        "file = \"bed.dump\"",
        &dump_text(&original, &state, true),
        "bed.dump",
    )
    .unwrap();
    for (i, q) in read.particles.iter().enumerate() {
        assert_eq!(q.position, p.position[i], "atom {}", i + 1);
        assert_eq!(
            (q.species, q.velocity, q.omega),
            (p.body[i], p.velocity[i], p.omega[i])
        );
    }

    // Types numbered the other way round, mapped by fill.types; without the map the radii
    // are the wrong species' and the file is refused.
    let swapped: String = data
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split(' ').collect();
            if w.len() == 7 && l.contains(" 1000.0 ") {
                let t = if w[1] == "1" { "2" } else { "1" };
                format!("{} {t} {}\n", w[0], w[2..].join(" "))
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let read = same(
        "d.toml",
        "file = \"swapped.data\"\ntypes = [\"large\", \"small\"]",
        &swapped,
        "swapped.data",
    )
    .unwrap();
    assert!(read
        .particles
        .iter()
        .zip(&p.body)
        .all(|(q, &b)| q.species == b));
    let e = same(
        "e.toml",
        "file = \"swapped.data\"",
        &swapped,
        "swapped.data",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("but species \"large\" has radius"),
        "{e}"
    );

    // Refused, naming the file, the line and atom where there is one, and the reason.
    let refused = |fill: &str, text: &str, file: &str, expect: &str| {
        let e = same("f.toml", fill, text, file).unwrap_err().to_string();
        assert!(
            e.contains(file) && e.contains(expect),
            "expected \"{expect}\":\n{e}"
        );
    };
    refused(
        "file = \"r.dump\"",
        &dump_text(&original, &state, false),
        "r.dump",
        "have no radius or diameter",
    );
    let third_type = data.replacen("\n1 1 ", "\n1 3 ", 1);
    refused(
        "file = \"t.data\"",
        &third_type,
        "t.data",
        "(atom 1): atom type 3, but the scene maps types 1 to 2",
    );
    // The data file with the header line ending in `ending` replaced by `line`.
    let with_header = |ending: &str, line: &str| -> String {
        data.lines()
            .map(|l| if l.ends_with(ending) { line } else { l })
            .collect::<Vec<_>>()
            .join("\n")
    };
    refused(
        "file = \"n.data\"",
        &with_header("xlo xhi", "-0.001 0.001 xlo xhi"),
        "n.data",
        "which does not hold the container",
    );
    let short = with_header("zlo zhi", "0.0 0.001 zlo zhi");
    refused(
        "file = \"s.data\"",
        &short,
        "s.data",
        "the container's periodic length",
    );
    refused(
        "file = \"c.data\"",
        &data.replacen(" atoms\n", " atoms_\n", 1).replacen(
            &format!("{} atoms_", p.n_free),
            &format!("{} atoms", p.n_free + 1),
            1,
        ),
        "c.data",
        &format!(
            "its header says {} atoms, its Atoms section has {}",
            p.n_free + 1,
            p.n_free
        ),
    );

    // The map itself is checked with the scene.
    std::fs::write(dir.path().join("bed2.data"), &data).unwrap();
    for (fill, expect) in [
        ("file = \"bed2.data\"\ntypes = [\"huge\"]", "fill.types[0]"),
        (
            "arrangement = \"mixed\"\ntypes = [\"small\"]",
            "LAMMPS/LIGGGHTS fill.file",
        ),
    ] {
        let path = dir.path().join("g.toml");
        std::fs::write(&path, drum_text(fill)).unwrap();
        let e = load_scene(&path).unwrap_err().to_string();
        assert!(e.contains(expect), "expected \"{expect}\":\n{e}");
    }
}

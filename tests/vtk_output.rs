//! kiln's VTK series read back by an independent reader: VTK's own `vtkXMLPolyDataReader`
//! (Python `vtk`, what ParaView uses), compared with the state file of the same step.
//!
//! Needs `python3` with the `vtk` package (`.ci/run` installs it and sets
//! KILN_REQUIRE_VTK_READER=1, so CI fails rather than skips without it).

mod common;

use std::process::Command;

fn reader_available() -> bool {
    Command::new("python3")
        .args(["-c", "import vtkmodules.vtkIOXML"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn vtk_series_reads_back_in_vtk() {
    if !reader_available() {
        assert!(
            std::env::var_os("KILN_REQUIRE_VTK_READER").is_none(),
            "python3 with the vtk package is required (python3 -m pip install vtk)"
        );
        eprintln!("SKIPPED: no python3 vtk package (python3 -m pip install vtk)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut scene = common::TinyDrum::new("vtk")
        .material("conductivity = 1.0\nheat_capacity = 400.0")
        .species(&["a", "b"])
        .left_right()
        .heated(350.0, 300.0)
        .time(0.005, 0.01, 0.005)
        .extra("[[output.vtk]]\nevery = 0.005\ncontacts = true")
        .scene();
    scene.output = dir.path().to_owned();
    let ctx = common::gpu();
    let summary = kiln::run::run_scene(&ctx, &scene, &Default::default()).unwrap();
    assert_eq!(summary.vtk, vec![dir.path().join("particles.pvd")]);
    let out = Command::new("python3")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/tools/read_vtk.py"
        ))
        .arg(dir.path().join("particles.pvd"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let entries = read["entries"].as_array().unwrap();
    assert_eq!(entries.len(), 3, "frames at 0.005, 0.01, 0.015 s");
    assert!((entries[2][0].as_f64().unwrap() - 0.015).abs() < 1e-12);

    let state = kiln::run::read_state_file(&dir.path().join("state.json"), None).unwrap();
    let p = &state.state.particles;
    assert_eq!(read["vertices"].as_u64(), Some(p.n_free as u64));
    let points = read["points"].as_array().unwrap();
    let arrays = &read["arrays"];
    // The state's values are f32 on the GPU; the files hold them as Float64, so "to f32
    // precision" is met exactly here (a reader that lost bits would show differences).
    let f32_close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-7 * scale.max(a.abs());
    for i in 0..p.n_free {
        for (c, x) in points[i].as_array().unwrap().iter().enumerate() {
            let x = x.as_f64().unwrap();
            assert!(
                f32_close(x, p.position[i][c], 0.01),
                "particle {i}: position {x} against {}",
                p.position[i][c]
            );
        }
        let r = arrays["radius"][i].as_f64().unwrap();
        assert!(f32_close(r, p.radius[i], 0.0), "radius {r}");
        let t = arrays["temperature"][i].as_f64().unwrap();
        assert!(f32_close(t, p.temperature[i], 300.0), "temperature {t}");
        assert_eq!(arrays["species"][i].as_u64(), Some(p.body[i] as u64));
        let v = arrays["velocity"][i][1].as_f64().unwrap();
        assert!(f32_close(v, p.velocity[i].y, 1.0), "velocity {v}");
    }
    let heated = p.temperature[..p.n_free]
        .iter()
        .filter(|&&t| t > 300.0)
        .count();
    assert!(heated > 0, "the wall should have heated some particles");
    for name in ["angular_velocity", "orientation_axis", "contacts", "id"] {
        assert!(arrays.get(name).is_some(), "no {name} array");
    }
    // The wall particles have their own series.
    assert!(dir.path().join("particles_walls.pvd").exists());

    // Contacts as lines: one per open contact of the state, each with its overlap, a
    // repulsive normal force where the spheres overlap, and a heat flow down the gradient.
    let lines = read_with_vtk(&dir.path().join("particles_contacts.pvd"));
    let contacts = &state.state.contacts;
    assert!(contacts.len() > 50, "{} contacts", contacts.len());
    assert_eq!(lines["lines"].as_u64(), Some(contacts.len() as u64));
    let cells = &lines["cell_arrays"];
    for (k, c) in contacts.iter().enumerate() {
        assert_eq!(cells["i"][k].as_u64(), Some(c.i as u64));
        assert_eq!(cells["j"][k].as_u64(), Some(c.j as u64));
        let (i, j) = (c.i as usize, c.j as usize);
        let mut d = p.position[j] - p.position[i];
        d.z -= 0.006 * (d.z / 0.006).round();
        let overlap = p.radius[i] + p.radius[j] - d.length();
        let read = cells["overlap"][k].as_f64().unwrap();
        assert!(
            (read - overlap).abs() < 1e-12,
            "contact {k}: overlap {read:e} against {overlap:e}"
        );
        let force = cells["normal_force"][k].as_f64().unwrap();
        assert!(
            overlap <= 0.0 || force > 0.0,
            "contact {k}: overlap {overlap:e}, force {force:e}"
        );
        let q = cells["heat_flow"][k].as_f64().unwrap();
        let dt = p.temperature[j] - p.temperature[i];
        assert!(
            q * dt >= 0.0,
            "contact {k}: heat {q:e} W against a difference of {dt:e} K"
        );
    }
}

/// The last file of a `.pvd` collection as VTK reads it (tests/tools/read_vtk.py).
fn read_with_vtk(pvd: &std::path::Path) -> serde_json::Value {
    let out = Command::new("python3")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/tools/read_vtk.py"
        ))
        .arg(pvd)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn planar_walls_are_written_as_their_own_vtk_series() {
    if !reader_available() {
        assert!(std::env::var_os("KILN_REQUIRE_VTK_READER").is_none());
        eprintln!("SKIPPED: no python3 vtk package (python3 -m pip install vtk)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let text = common::collision_text(0.5, 0.0, None, 0.3, "1.0e-9")
        .replace("duration = 2.0e-6", "duration = 1.0e-7")
        + "[[wall]]\nname = \"plate\"\npoint = [0.01, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]\nsize = [0.002, 0.001]\naxis = [0.0, 1.0, 0.0]\n[[output.vtk]]\nat = [1.0e-7]\n";
    let mut scene = common::scene(&text);
    scene.output = dir.path().to_owned();
    let ctx = common::gpu();
    kiln::run::run_scene(&ctx, &scene, &Default::default()).unwrap();
    let planes = read_with_vtk(&dir.path().join("particles_planes.pvd"));
    assert_eq!(planes["polys"].as_u64(), Some(1));
    let corners = planes["points"].as_array().unwrap();
    assert_eq!(corners.len(), 4);
    for c in corners {
        let c: Vec<f64> = c
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!(
            (c[0] - 0.01).abs() < 1e-12,
            "corner {c:?} off the plane x = 0.01"
        );
        assert!(
            (c[1].abs() - 0.001).abs() < 1e-12 && (c[2].abs() - 0.0005).abs() < 1e-12,
            "corner {c:?}"
        );
    }
    assert_eq!(planes["cell_arrays"]["wall"][0].as_i64(), Some(0));
}

/// A run resumed in another folder (its state copied there, its earlier frames not) lists in
/// its `.pvd` the frames that folder holds, so the collection still opens.
#[test]
fn a_run_resumed_elsewhere_lists_only_the_frames_it_holds() {
    let first = tempfile::tempdir().unwrap();
    let moved = tempfile::tempdir().unwrap();
    let mut scene = common::TinyDrum::new("vtk_moved")
        .time(0.005, 0.01, 0.005)
        .extra("[[output.vtk]]\nevery = 0.005")
        .scene();
    scene.output = first.path().to_owned();
    let ctx = common::gpu();
    let stop = (0.01 / scene.time.dt).round() as u64;
    let options = kiln::run::RunOptions {
        stop_at_step: Some(stop),
        ..Default::default()
    };
    kiln::run::run_scene(&ctx, &scene, &options).unwrap();
    let frames = |dir: &std::path::Path| -> Vec<String> {
        let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
        pvd.split("file=\"")
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap().to_owned())
            .collect()
    };
    let before = frames(first.path());
    assert_eq!(before.len(), 2, "frames at 0.005 and 0.01 s: {before:?}");

    std::fs::copy(
        first.path().join("state.json"),
        moved.path().join("state.json"),
    )
    .unwrap();
    scene.output = moved.path().to_owned();
    let options = kiln::run::RunOptions {
        resume: Some(kiln::run::Resume::File(moved.path().join("state.json"))),
        ..Default::default()
    };
    kiln::run::run_scene(&ctx, &scene, &options).unwrap();
    let after = frames(moved.path());
    assert!(!after.is_empty(), "the resumed run wrote no frame");
    for f in &after {
        assert!(
            moved.path().join(f).exists(),
            "particles.pvd names {f}, which the folder does not hold ({after:?})"
        );
        assert!(!before.contains(f), "{f} was written before the move");
    }
    // Resumed in its own folder, a run keeps every frame listed.
    scene.output = first.path().to_owned();
    let options = kiln::run::RunOptions {
        resume: Some(kiln::run::Resume::Latest),
        ..Default::default()
    };
    kiln::run::run_scene(&ctx, &scene, &options).unwrap();
    let all = frames(first.path());
    assert_eq!(all.len(), before.len() + after.len(), "{all:?}");
}

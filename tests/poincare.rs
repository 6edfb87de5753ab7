//! `kiln poincare` as a user runs it: a section written as PNG and CSV (one row per tracer and
//! period), and bad shapes refused with what is allowed.

use std::process::Command;

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

#[test]
fn a_section_is_written_as_png_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ellipse.png");
    let status = Command::new(KILN)
        .args(["poincare", "--shape", "ellipse", "--aspect", "0.6"])
        .args(["--tracers", "20", "--periods", "5", "--tilt", "35", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let img = image::open(&out).unwrap();
    // The 900 px plot with its title band and axes' margins.
    assert_eq!((img.width(), img.height()), (96 + 900 + 16, 28 + 900 + 76));
    let csv = std::fs::read_to_string(dir.path().join("ellipse.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    let tracers: std::collections::BTreeSet<&str> =
        rows.iter().map(|r| r.split(',').next().unwrap()).collect();
    assert_eq!(rows.len(), tracers.len() * 6, "seed + 5 periods per tracer");
    assert!(tracers.len() >= 10, "{} tracers", tracers.len());
}

#[test]
fn bad_sections_are_refused() {
    let refused = |args: &[&str]| {
        let o = Command::new(KILN)
            .arg("poincare")
            .args(args)
            .output()
            .unwrap();
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    assert!(refused(&["--shape", "blob"]).contains("circle, ellipse, square or rectangle"));
    assert!(refused(&["--shape", "ellipse"]).contains("--aspect"));
    assert!(refused(&["--shape", "ellipse", "--aspect", "1.5"]).contains("(0, 1]"));
    assert!(refused(&["--kappa", "0"]).contains("(0, 0.5]"));
    assert!(refused(&["--kappa", "0.6"]).contains("(0, 0.5]"));
    // A scenario filled to 0.4 (drum_small) is outside the model.
    let e = refused(&["--scenario", "scenarios/drum_small.toml"]);
    assert!(e.contains("fill.level") && e.contains("half-filled"), "{e}");
}

#[test]
fn a_heated_half_full_state_gives_fig_44s_panel_set() {
    // A small heated drum run briefly, then its panels: Poincaré section (572 px square plus
    // its title band) | temperature snapshot | depth-averaged map (800 × 600 each).
    let dir = tempfile::tempdir().unwrap();
    let run = Command::new(KILN)
        .args(["run", "scenarios/drum_heated.toml", "--quiet", "--output"])
        .arg(dir.path())
        .args([
            "--set",
            "container.diameter_d=10",
            "--set",
            "time.settle=0.01",
        ])
        .args(["--set", "time.revolutions=0.01"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let out = dir.path().join("fig44.png");
    let panels = Command::new(KILN)
        .args(["poincare", "--tracers", "10", "--periods", "3", "--state"])
        .arg(dir.path().join("state.json"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        panels.status.success(),
        "{}",
        String::from_utf8_lossy(&panels.stderr)
    );
    let img = image::open(&out).unwrap();
    // The section's plot sized so that its image, axes included, is as tall as the others.
    let plot = 600 - 28 - 76;
    assert_eq!(
        (img.width(), img.height()),
        (96 + plot + 16 + 800 + 800, 600)
    );
}

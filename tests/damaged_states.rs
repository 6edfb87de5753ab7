//! Damaged, inconsistent or foreign state files fed to `kiln render` and `kiln run --resume`
//! (the real binary): each is refused with a message naming what is wrong, and none panics.

use std::path::Path;
use std::process::Command;

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

mod common;

/// The drum whose state files are damaged (no settling: 2000 steps).
fn scene_text() -> String {
    common::TinyDrum::new("damaged")
        .time(0.0, 0.02, 0.01)
        .text()
}

/// Runs kiln; returns (exit code, stderr).
fn kiln(args: &[&std::ffi::OsStr]) -> (Option<i32>, String) {
    let out = Command::new(KILN).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn refused(what: &str, expect: &str, dir: &Path, scenario: &Path, state: &Path) {
    let (code, err) = kiln(&["render".as_ref(), state.as_os_str()]);
    assert_eq!(code, Some(1), "render of {what}: status {code:?}\n{err}");
    assert!(
        err.contains("error:") && err.contains(expect) && !err.contains("panicked"),
        "render of {what}: expected a message with \"{expect}\", got\n{err}"
    );
    let (code, err) = kiln(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--output".as_ref(),
        dir.join("resumed").as_os_str(),
        "--resume".as_ref(),
        state.as_os_str(),
    ]);
    assert_eq!(code, Some(1), "resume from {what}: status {code:?}\n{err}");
    assert!(
        err.contains("error:") && err.contains(expect) && !err.contains("panicked"),
        "resume from {what}: expected a message with \"{expect}\", got\n{err}"
    );
}

#[test]
fn damaged_state_files_are_refused_with_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("damaged.toml");
    std::fs::write(&scenario, scene_text()).unwrap();
    let out = dir.path().join("run");
    let (code, err) = kiln(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--output".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, Some(0), "{err}");
    let good = std::fs::read_to_string(out.join("state.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&good).unwrap();

    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    // Edited files drop their digest (else each would be refused as changed, below), so that
    // the checks behind it are reached.
    let edited = |name: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = json.clone();
        v.as_object_mut().unwrap().remove("checksum");
        edit(&mut v);
        write(name, &serde_json::to_string(&v).unwrap())
    };

    let truncated = write("truncated.json", &good[..good.len() / 2]);
    refused(
        "a truncated file",
        "truncated",
        dir.path(),
        &scenario,
        &truncated,
    );

    let n_free = edited("n_free.json", &|v| {
        v["state"]["particles"]["n_free"] = 100_000.into();
    });
    refused(
        "n_free beyond the arrays",
        "n_free = 100000",
        dir.path(),
        &scenario,
        &n_free,
    );

    let short = edited("short.json", &|v| {
        v["state"]["particles"]["radius"]
            .as_array_mut()
            .unwrap()
            .pop();
    });
    refused(
        "a short radius array",
        "radius has",
        dir.path(),
        &scenario,
        &short,
    );

    let negative = edited("negative.json", &|v| {
        v["state"]["particles"]["radius"][3] = (-0.001).into();
    });
    refused(
        "a negative radius",
        "particle 3: radius -0.001",
        dir.path(),
        &scenario,
        &negative,
    );

    // JSON has no NaN: serde writes null for it, which is refused as not a number.
    let nan = edited("nan.json", &|v| {
        v["state"]["particles"]["position"][2][1] = serde_json::Value::Null;
    });
    refused("a NaN position", "null", dir.path(), &scenario, &nan);
    let nan_text = write(
        "nan_text.json",
        &good.replacen("\"velocity\":[[", "\"velocity\":[[NaN,", 1),
    );
    refused(
        "a NaN literal",
        "not JSON",
        dir.path(),
        &scenario,
        &nan_text,
    );

    let version = edited("version.json", &|v| {
        v["format"] = "kiln-state-1".into();
    });
    refused(
        "another format version",
        "kiln-state-1",
        dir.path(),
        &scenario,
        &version,
    );

    let contact = edited("contact.json", &|v| {
        let c = &mut v["state"]["contacts"][0];
        c["j"] = 9_999_999.into();
    });
    refused(
        "a contact beyond the particles",
        "contact 0 joins",
        dir.path(),
        &scenario,
        &contact,
    );

    let species = edited("species.json", &|v| {
        v["state"]["particles"]["body"][0] = 7.into();
    });
    refused(
        "an unknown species",
        "species 7",
        dir.path(),
        &scenario,
        &species,
    );

    // Another scene's state: render draws it with its own scenario, but resume refuses it.
    let other = edited("other.json", &|v| {
        v["scene"] = "elsewhere".into();
        v["scenario"] = v["scenario"]
            .as_str()
            .unwrap()
            .replace("name = \"damaged\"", "name = \"elsewhere\"")
            .into();
    });
    let (code, err) = kiln(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--output".as_ref(),
        dir.path().join("resumed").as_os_str(),
        "--resume".as_ref(),
        other.as_os_str(),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("written by scene \"elsewhere\""), "{err}");

    let wall = edited("wall.json", &|v| {
        let mut c = v["state"]["contacts"][0].clone();
        c["j"] = 3.into();
        v["state"]["plane_contacts"] = serde_json::Value::Array(vec![c]);
    });
    refused(
        "a contact with a missing wall",
        "names wall 3",
        dir.path(),
        &scenario,
        &wall,
    );

    // One changed digit deep in the positions: a whole, valid file that the digest refuses.
    let at = good.find("\"position\":[[").unwrap() + 500;
    let digit = at + good[at..].find(|c: char| c.is_ascii_digit()).unwrap();
    let mut changed = good.clone();
    let d = changed.as_bytes()[digit];
    changed.replace_range(digit..=digit, if d == b'7' { "3" } else { "7" });
    let changed = write("changed.json", &changed);
    refused(
        "a changed digit",
        "checksum mismatch",
        dir.path(),
        &scenario,
        &changed,
    );
    // The digest also refuses the same file reformatted.
    let reordered = write(
        "reordered.json",
        &serde_json::to_string_pretty(&json).unwrap(),
    );
    refused(
        "a reformatted file",
        "checksum mismatch",
        dir.path(),
        &scenario,
        &reordered,
    );

    let far = edited("far.json", &|v| {
        v["state"]["particles"]["position"][5][0] = 1e30.into();
    });
    refused(
        "a particle far away",
        "outside the run's grid",
        dir.path(),
        &scenario,
        &far,
    );
    // Particle 5 set down on particle 4: a whole, plausible file, but no run leaves a pair a
    // radius deep in each other.
    let stacked = edited("stacked.json", &|v| {
        let on = v["state"]["particles"]["position"][4].clone();
        v["state"]["particles"]["position"][5] = on;
    });
    refused(
        "a particle set on another",
        "particle 5 overlaps particle 4 by 200.0 %",
        dir.path(),
        &scenario,
        &stacked,
    );
    let fast = edited("fast.json", &|v| {
        v["state"]["particles"]["velocity"][5][1] = (-1e30).into();
    });
    refused(
        "a particle at -1e30 m/s",
        "more than its radius",
        dir.path(),
        &scenario,
        &fast,
    );
    let radius = edited("radius.json", &|v| {
        v["state"]["particles"]["radius"][4] = 0.0031.into();
    });
    refused(
        "a radius not its species'",
        "particle 4 has radius",
        dir.path(),
        &scenario,
        &radius,
    );

    // A whole state of an unheated run has no temperatures to colour by.
    let (code, err) = kiln(&[
        "render".as_ref(),
        out.join("state.json").as_os_str(),
        "--color".as_ref(),
        "temperature".as_ref(),
        "--out".as_ref(),
        dir.path().join("t.png").as_os_str(),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("holds no temperatures"), "{err}");
    assert!(!dir.path().join("t.png").exists(), "nothing written");

    let not_json = write("garbage.json", "\u{1}\u{2}binary");
    refused("garbage", "not JSON", dir.path(), &scenario, &not_json);
}

#[test]
fn an_unwritable_checkpoint_folder_is_refused_before_the_first_step() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("unwritable.toml");
    // A folder below a regular file cannot be created, even by root.
    let blocker = dir.path().join("a_file");
    std::fs::write(&blocker, "").unwrap();
    let folder = blocker.join("checkpoints");
    std::fs::write(
        &scenario,
        format!(
            "{}[output]\ncheckpoint_every = 0.001\ncheckpoint_folder = \"{}\"\n",
            scene_text(),
            folder.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("run");
    let (code, err) = kiln(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--output".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains(&folder.display().to_string()), "{err}");
    assert!(
        !out.join("stats.csv").exists(),
        "refused before the first step, nothing written"
    );
}

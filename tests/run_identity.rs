//! A run stays one run (real `kiln run` child processes): a resume with a changed scenario is
//! refused naming the key, the printed "resume with:" line (its `--set`s quoted) resumes to the
//! uninterrupted run's files byte for byte, a second run into a live folder is refused at
//! once, and a resume killed while it replaces `stats.csv` loses no row.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

/// A drum of 4 000 steps (no settling), statistics every 0.001 s (100 steps).
fn scene_text() -> String {
    common::TinyDrum::new("identity")
        .time(0.0, 0.04, 0.001)
        .text()
}

/// Runs kiln; returns (exit code, stdout, stderr).
fn kiln(args: &[&str]) -> (Option<i32>, String, String) {
    kiln_env(args, None)
}

fn kiln_env(args: &[&str], env: Option<(&str, &str)>) -> (Option<i32>, String, String) {
    let mut c = Command::new(KILN);
    c.args(args);
    if let Some((k, v)) = env {
        c.env(k, v);
    }
    let out = c.output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_resume_with_another_scenario_is_refused_and_the_printed_line_resumes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("identity.toml");
    std::fs::write(&scenario, scene_text()).unwrap();
    let set = ["--set", "material.bead.friction=0.5"];
    let straight = dir.path().join("straight");
    let (code, _, err) = kiln(
        &[
            &["run", s(&scenario), "--quiet", "--output", s(&straight)][..],
            &set,
        ]
        .concat(),
    );
    assert_eq!(code, Some(0), "{err}");

    // A folder with a space, so the printed line must quote it.
    let stopped = dir.path().join("stopped run");
    let (code, out, err) = kiln(
        &[
            &[
                "run",
                s(&scenario),
                "--quiet",
                "--output",
                s(&stopped),
                "--stop-at-step",
                "1500",
            ][..],
            &set,
        ]
        .concat(),
    );
    assert_eq!(code, Some(0), "{err}");
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("resume with: "))
        .unwrap_or_else(|| panic!("no resume line in\n{out}"));
    assert!(line.contains("--set material.bead.friction=0.5"), "{line}");

    // Without the --set, and with another rpm: refused, naming the key and the --set that
    // restores the run's value; nothing of the run is touched.
    let stats_before = std::fs::read(stopped.join("stats.csv")).unwrap();
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&stopped),
        "--resume",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("material.bead.friction = 0.5 in the run, 0.35 now")
            && err.contains("--set material.bead.friction=0.5"),
        "{err}"
    );
    let (code, _, err) = kiln(
        &[
            &[
                "run",
                s(&scenario),
                "--quiet",
                "--output",
                s(&stopped),
                "--resume",
                "--set",
                "container.rpm=10",
            ][..],
            &set,
        ]
        .concat(),
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("container.rpm = 30.0 in the run, 10 now"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(stopped.join("stats.csv")).unwrap(),
        stats_before
    );

    // The printed line, through a shell, as a user would paste it.
    let status = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "{} {} --quiet",
            KILN,
            line.strip_prefix("kiln ").unwrap()
        ))
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "{line}: {status}");
    for name in ["stats.csv", "state.json"] {
        assert!(
            std::fs::read(straight.join(name)).unwrap()
                == std::fs::read(stopped.join(name)).unwrap(),
            "{name} differs from the uninterrupted run's"
        );
    }
}

#[test]
fn a_second_run_into_a_live_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("identity.toml");
    // Long enough to still run while the second one starts.
    let text = scene_text().replace("duration = 0.04", "duration = 4.0");
    std::fs::write(&scenario, text).unwrap();
    let folder = dir.path().join("run");
    let mut first = Command::new(KILN)
        .args(["run", s(&scenario), "--quiet", "--output", s(&folder)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let lock = folder.join(".kiln.lock");
    let started = Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|t| !t.is_empty()) {
        assert!(
            first.try_wait().unwrap().is_none(),
            "the first run ended early"
        );
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no lock after 120 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&folder),
        "--set",
        "container.rpm=20",
    ]);
    let _ = first.kill();
    let _ = first.wait();
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("is in use by another kiln run")
            && err.contains(&format!("process {}", first.id())),
        "{err}"
    );
    // The dead run's lock is taken over, with a line.
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&folder),
        "--stop-at-step",
        "10",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("no longer running") && err.contains("taken over"),
        "{err}"
    );
}

#[test]
fn a_resume_killed_while_replacing_its_statistics_loses_no_row() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("identity.toml");
    std::fs::write(&scenario, scene_text()).unwrap();
    let straight = dir.path().join("straight");
    let (code, _, err) = kiln(&["run", s(&scenario), "--quiet", "--output", s(&straight)]);
    assert_eq!(code, Some(0), "{err}");
    let stopped = dir.path().join("stopped");
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&stopped),
        "--stop-at-step",
        "1500",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let rows = std::fs::read(stopped.join("stats.csv")).unwrap();
    // Killed the instant before the kept rows replace the file.
    let (code, _, _) = kiln_env(
        &[
            "run",
            s(&scenario),
            "--quiet",
            "--output",
            s(&stopped),
            "--resume",
        ],
        Some((kiln::run::CRASH_BEFORE_RENAME, "stats.csv")),
    );
    assert_ne!(code, Some(0), "the injected crash did not happen");
    assert_eq!(
        std::fs::read(stopped.join("stats.csv")).unwrap(),
        rows,
        "the kill left stats.csv other than the stopped run's"
    );
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&stopped),
        "--resume",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        std::fs::read(straight.join("stats.csv")).unwrap()
            == std::fs::read(stopped.join("stats.csv")).unwrap(),
        "stats.csv differs from the uninterrupted run's"
    );
}

#[test]
fn a_messagepack_state_resumes_bit_for_bit_and_converts_to_json_and_back() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("identity.toml");
    std::fs::write(
        &scenario,
        scene_text() + "[output]\nstate_format = \"msgpack\"\n",
    )
    .unwrap();
    let straight = dir.path().join("straight");
    let (code, _, err) = kiln(&["run", s(&scenario), "--quiet", "--output", s(&straight)]);
    assert_eq!(code, Some(0), "{err}");
    let end = std::fs::read(straight.join("state.msgpack")).unwrap();
    assert!(end.starts_with(kiln::run::MSGPACK_MAGIC));
    let stopped = dir.path().join("stopped");
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&stopped),
        "--stop-at-step",
        "1500",
    ]);
    assert_eq!(code, Some(0), "{err}");
    // Through JSON and back: floats exact both ways, so the run goes on as if never stopped.
    let json = dir.path().join("at1500.json");
    let back = dir.path().join("at1500.msgpack");
    let (code, _, err) = kiln(&[
        "export",
        s(&stopped.join("state.msgpack")),
        "--state-to",
        s(&json),
    ]);
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = kiln(&["export", s(&json), "--state-to", s(&back)]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        std::fs::read(&back).unwrap() == std::fs::read(stopped.join("state.msgpack")).unwrap(),
        "MessagePack -> JSON -> MessagePack changed the state"
    );
    std::fs::remove_file(stopped.join("state.msgpack")).unwrap();
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&stopped),
        "--resume",
        s(&json),
    ]);
    assert_eq!(code, Some(0), "{err}");
    for name in ["stats.csv", "state.msgpack"] {
        assert!(
            std::fs::read(straight.join(name)).unwrap()
                == std::fs::read(stopped.join(name)).unwrap(),
            "{name} differs from the uninterrupted run's"
        );
    }
    // One flipped byte deep in the MessagePack: refused by its digest.
    let mut damaged = end.clone();
    let k = damaged.len() / 2;
    damaged[k] ^= 0x01;
    let path = dir.path().join("damaged.msgpack");
    std::fs::write(&path, damaged).unwrap();
    let (code, _, err) = kiln(&["render", s(&path)]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("checksum mismatch"), "{err}");
}

#[test]
fn a_restart_from_a_state_runs_the_changed_scenario_afresh_and_says_what_changed() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("identity.toml");
    std::fs::write(&scenario, scene_text()).unwrap();
    let first = dir.path().join("first");
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&first),
        "--stop-at-step",
        "1500",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let state = first.join("state.json");
    // Resuming with a change is refused and points at the restart.
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&first),
        "--resume",
        "--set",
        "container.rpm=10",
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("--restart-from"), "{err}");
    // Into the state's own folder: refused.
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&first),
        "--restart-from",
        s(&state),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("own --output"), "{err}");
    let second = dir.path().join("second");
    let (code, _, err) = kiln(&[
        "run",
        s(&scenario),
        "--quiet",
        "--output",
        s(&second),
        "--restart-from",
        s(&state),
        "--set",
        "container.rpm=10",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("a new run from") && err.contains("container.rpm = 30.0 in the run, 10 now"),
        "{err}"
    );
    // Statistics from step 0 again, the particles the state's.
    let stats = std::fs::read_to_string(second.join("stats.csv")).unwrap();
    let first_row: u64 = stats
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        first_row <= 100,
        "the restart's statistics start at step {first_row}"
    );
    let a = kiln::run::read_state_file(&state, None).unwrap();
    let b = kiln::run::read_state_file(&second.join("state.json"), None).unwrap();
    assert_eq!(a.state.particles.n_free, b.state.particles.n_free);
    assert!(
        b.scenario.contains("rpm = 10"),
        "the change is recorded in the new run's scenario"
    );
}

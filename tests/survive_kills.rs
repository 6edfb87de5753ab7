//! A real `kiln run` child process killed mid-interval (SIGKILL) or stopped (SIGTERM), then
//! resumed with `--resume`, ends with files byte-identical to a run that was never stopped:
//! statistics, the final state, and the end-of-run analyses of a heated two-species tumbler
//! (heating curve, mixing, wall contacts, radial profiles).

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

/// A heated two-species drum, about 22 000 steps (a few seconds on lavapipe), checkpointed
/// every 0.01 s simulated (1 000 steps), statistics every 0.005 s.
const SCENE: &str = r#"
name = "survive"
[[material]]
name = "glass"
young = 5.45e7
poisson = 0.33
density = 1000.0
friction = 0.35
damping = 1.3e-5
conductivity = 1.0
heat_capacity = 385.0
[[species]]
name = "core"
material = "glass"
radius = 0.002
[[species]]
name = "periphery"
material = "glass"
radius = 0.002
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 12
length_d = 3
rpm = 10
[fill]
level = 0.5
arrangement = "core_periphery"
[heat]
initial_temperature = 300.0
wall_temperature = 400.0
[time]
dt = 1.0e-5
settle = 0.02
duration = 0.2
stats_interval = 0.005
[output]
checkpoint_every = 0.01
"#;

/// Files that must come out identical.
const OUTPUTS: [&str; 6] = [
    "stats.csv",
    "state.json",
    "heating.csv",
    "mixing.csv",
    "wall_contacts.csv",
    "profiles.csv",
];

fn kiln(scenario: &Path, output: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(KILN);
    c.arg("run")
        .arg(scenario)
        .arg("--output")
        .arg(output)
        .arg("--quiet")
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn run_to_end(scenario: &Path, output: &Path, extra: &[&str]) {
    let out = kiln(scenario, output, extra).output().unwrap();
    assert!(
        out.status.success(),
        "kiln run {extra:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Starts a run and signals it once its second checkpoint exists and a little more has run,
/// so that the signal falls between checkpoints and between statistics rows.
fn start_and_signal(scenario: &Path, output: &Path, signal: &str) -> std::process::ExitStatus {
    let mut child: Child = kiln(scenario, output, &[]).spawn().unwrap();
    let checkpoint = output.join("checkpoint.json");
    let started = Instant::now();
    let mut seen = 0;
    let mut last_modified = None;
    while seen < 2 {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the run ended ({status}) before it could be signalled; lengthen SCENE");
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no checkpoint after 300 s"
        );
        let modified = std::fs::metadata(&checkpoint)
            .and_then(|m| m.modified())
            .ok();
        if modified.is_some() && modified != last_modified {
            seen += 1;
            last_modified = modified;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(150));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run ended before it could be signalled; lengthen SCENE"
    );
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(sent.success());
    child.wait().unwrap()
}

fn assert_same_outputs(straight: &Path, resumed: &Path, how: &str) {
    for name in OUTPUTS {
        let a = std::fs::read(straight.join(name)).unwrap();
        let b = std::fs::read(resumed.join(name))
            .unwrap_or_else(|e| panic!("{how}: {name} missing after resume: {e}"));
        assert!(a == b, "{how}: {name} differs from the uninterrupted run's");
    }
}

#[test]
fn killed_or_stopped_runs_resume_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("survive.toml");
    std::fs::write(&scenario, SCENE).unwrap();
    let straight = dir.path().join("straight");
    run_to_end(&scenario, &straight, &[]);
    let stats = std::fs::read_to_string(straight.join("stats.csv")).unwrap();
    assert_eq!(
        stats.lines().count(),
        1 + 44,
        "rows every 0.005 s over 0.22 s"
    );

    // SIGKILL: nothing is written at the signal; the newest checkpoint is resumed, and the
    // rows written after it are dropped and written again.
    let killed = dir.path().join("killed");
    let status = start_and_signal(&scenario, &killed, "KILL");
    assert!(!status.success(), "SIGKILL: {status}");
    assert!(
        !killed.join("state.json").exists(),
        "a killed run cannot have written its final state"
    );
    let at_kill = std::fs::read_to_string(killed.join("stats.csv")).unwrap();
    let rows_at_kill = at_kill.lines().count() - 1;
    assert!(
        (1..44).contains(&rows_at_kill),
        "killed after {rows_at_kill} rows"
    );
    assert!(at_kill.ends_with('\n'), "rows are flushed whole");
    run_to_end(&scenario, &killed, &["--resume"]);
    assert_same_outputs(&straight, &killed, "SIGKILL");

    // SIGTERM (what a batch scheduler sends): the state is written at the next batch and the
    // run exits with the documented status 75.
    let stopped = dir.path().join("stopped");
    let status = start_and_signal(&scenario, &stopped, "TERM");
    assert_eq!(status.code(), Some(75), "SIGTERM: {status}");
    let state = kiln::run::read_state_file(&stopped.join("state.json"), None).unwrap();
    assert!(!state.complete && state.state.step > 0);
    run_to_end(&scenario, &stopped, &["--resume"]);
    assert_same_outputs(&straight, &stopped, "SIGTERM");
}

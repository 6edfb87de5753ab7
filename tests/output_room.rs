//! Output folders that cannot hold a run's files. Paths too long for the file system are
//! refused by `kiln check` and `kiln run` before anything is written. A disk that fills at
//! the end of a run (a real `kiln run` child writing into a small tmpfs,
//! mounted in a user and mount namespace of its own with `unshare -rm`): the final state is
//! written whole, no end-of-run file appears (the set is written all or none), no staging file
//! is left, the message names the file that failed, and a resume with room writes the same
//! files as the run that never failed. (A file-size limit cannot stand in for the full disk:
//! lavapipe's device memory lives in memfds that the limit would cut.)

use std::path::Path;
use std::process::Command;

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

/// A heated two-species drum of 3 000 steps: its end writes a dozen files, small CSVs among
/// plots of ~100 kB each, so that a disk with room for the CSVs but for no plot would keep
/// some files and lose the rest if they were written one by one.
const DRUM: &str = r#"
name = "full"
[[material]]
name = "bead"
young = 1.0e7
poisson = 0.3
density = 1000.0
friction = 0.35
damping = 5.0e-5
conductivity = 1.0
heat_capacity = 800.0
[[species]]
name = "a"
material = "bead"
radius = 0.001
[[species]]
name = "b"
material = "bead"
radius = 0.001
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 30.0
[fill]
level = 0.5
arrangement = "left_right"
[heat]
wall_temperature = 400.0
initial_temperature = 300.0
[time]
dt = 1.0e-5
settle = 0.0
duration = 0.03
stats_interval = 0.001
"#;

/// Files every run writes while it runs, not at its end.
const RUNNING_FILES: [&str; 5] = [
    "state.json",
    "stats.csv",
    "wall_time.csv",
    "checkpoint.json",
    ".kiln.lock",
];

fn kiln(args: &[&std::ffi::OsStr]) -> (Option<i32>, String) {
    let out = Command::new(KILN).args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `kiln run SCENARIO --quiet --output <tmpfs of kib KiB>/run`, then copies the folder
/// to `copy` (the tmpfs goes with the namespace); returns (exit code, stderr, the tmpfs
/// folder's name in messages).
fn run_on_small_disk(scenario: &Path, kib: u64, copy: &Path) -> (Option<i32>, String, String) {
    let disk = copy.with_extension("disk");
    std::fs::create_dir_all(&disk).unwrap();
    let script = r#"mount -t tmpfs -o size="$1"k tmpfs "$2" || exit 90
"$3" run "$4" --quiet --output "$2/run"; code=$?
cp -r "$2/run" "$5" || exit 91
exit $code"#;
    let out = Command::new("unshare")
        .args(["-rm", "sh", "-c", script, "sh"])
        .arg(kib.to_string())
        .args([
            disk.as_os_str(),
            KILN.as_ref(),
            scenario.as_os_str(),
            copy.as_os_str(),
        ])
        .output()
        .expect("unshare (util-linux) runs the child in a namespace with its own small disk");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !matches!(out.status.code(), Some(90 | 91)),
        "no small disk: this test needs unprivileged user namespaces (unshare -rm) to mount a tmpfs\n{err}"
    );
    (
        out.status.code(),
        err,
        disk.join("run").display().to_string(),
    )
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn size(path: &Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

#[test]
fn a_disk_full_at_the_end_leaves_the_state_and_no_half_set_of_end_of_run_files() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("full.toml");
    std::fs::write(&scenario, DRUM).unwrap();
    let run = |out: &Path, extra: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "run".as_ref(),
            scenario.as_os_str(),
            "--quiet".as_ref(),
            "--output".as_ref(),
            out.as_os_str(),
        ];
        args.extend(extra.iter().map(std::ffi::OsStr::new));
        kiln(&args)
    };

    let straight = dir.path().join("straight");
    let (code, err) = run(&straight, &[]);
    assert_eq!(code, Some(0), "{err}");
    let end_files: Vec<String> = names(&straight)
        .into_iter()
        .filter(|n| !RUNNING_FILES.contains(&n.as_str()))
        .collect();
    assert!(
        end_files.len() >= 10 && end_files.contains(&"summary.json".to_string()),
        "the drum writes CSVs, plots and summary.json at its end: {end_files:?}"
    );
    // A disk (tmpfs counts whole pages) with room for the files written while running and for
    // every small end-of-run file, but for no plot: the test is void (and says so) if the
    // drum's files stop being so sized.
    let kib = |names: &mut dyn Iterator<Item = &str>| -> u64 {
        names
            .map(|n| size(&straight.join(n)).div_ceil(4096) * 4)
            .sum()
    };
    let small: Vec<&str> = end_files
        .iter()
        .map(|n| n.as_str())
        .filter(|n| !n.ends_with(".png"))
        .collect();
    let room = kib(&mut RUNNING_FILES.iter().copied()) + kib(&mut small.iter().copied()) + 8;
    let smallest_plot = end_files
        .iter()
        .filter(|n| n.ends_with(".png"))
        .map(|n| size(&straight.join(n)))
        .min()
        .unwrap();
    let spare = 1024 * (kib(&mut small.iter().copied()) + 8);
    assert!(
        spare < smallest_plot,
        "the small files and the margin ({spare} B) must not hold a plot ({smallest_plot} B)"
    );

    let full = dir.path().join("full");
    let (code, err, disk) = run_on_small_disk(&scenario, room, &full);
    assert_eq!(
        code,
        Some(1),
        "a failed end-of-run write fails the run:\n{err}"
    );
    assert!(
        err.contains("No space left on device")
            && err.contains("no end-of-run file was written")
            && err.contains("--resume")
            && !err.contains("panicked"),
        "the message names the failed write and the way on:\n{err}"
    );
    let failed = end_files
        .iter()
        .find(|n| err.contains(&format!("error: {disk}/{n}: ")));
    assert!(
        failed.is_some(),
        "the message names the end-of-run file that failed:\n{err}"
    );
    let left = names(&full);
    for n in &end_files {
        assert!(
            !left.contains(n),
            "{n} written beside a failed set: {left:?}"
        );
    }
    assert!(
        left.iter().all(|n| RUNNING_FILES.contains(&n.as_str())),
        "nothing but the run's own files is left (no staging folder or temporary file): {left:?}"
    );
    assert_eq!(
        std::fs::read_to_string(full.join("stats.csv")).unwrap(),
        std::fs::read_to_string(straight.join("stats.csv")).unwrap()
    );
    assert!(size(&full.join("state.json")) > 0);

    // With room again, the resume of the finished run writes the whole set: every file there,
    // the CSVs byte for byte as the straight run wrote them.
    let (code, err) = run(&full, &["--resume"]);
    assert_eq!(code, Some(0), "{err}");
    let left = names(&full);
    for n in &end_files {
        assert!(left.contains(n), "{n} missing after the resume: {left:?}");
        if n.ends_with(".csv") {
            assert_eq!(
                std::fs::read(full.join(n)).unwrap(),
                std::fs::read(straight.join(n)).unwrap(),
                "{n} differs from the straight run's"
            );
        }
    }
}

#[test]
fn an_output_folder_too_deep_for_the_files_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("full.toml");
    std::fs::write(&scenario, DRUM).unwrap();
    // A name over NAME_MAX (255 bytes), and a path over PATH_MAX (4096) of short parts.
    let long_name = dir.path().join("n".repeat(256));
    let deep = (0..20).fold(dir.path().to_owned(), |p, _| p.join("d".repeat(250)));
    for (folder, expect) in [
        (&long_name, "a part of it is 256 bytes"),
        (&deep, "over the 4095 a path may have"),
    ] {
        let set = format!("output.folder=\"{}\"", folder.display());
        for command in ["check", "run"] {
            let (code, err) = kiln(&[
                command.as_ref(),
                scenario.as_os_str(),
                "--set".as_ref(),
                set.as_ref(),
            ]);
            assert_eq!(code, Some(1), "{command}: {err}");
            assert!(
                err.contains(expect) && err.contains("choose a shorter output folder"),
                "{command}: {err}"
            );
        }
        assert!(
            !folder.exists(),
            "nothing was created: {}",
            folder.display()
        );
    }
}

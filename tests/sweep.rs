//! `kiln sweep` as a user runs it: the variants of a small drum's [sweep] table run one after
//! another give the same statistics, bit for bit, as each variant run alone with `kiln run
//! --set`; `--split` writes self-contained scenario files and jobs whose runs `--collect`
//! gathers into the same table; bad sweeps are refused before anything runs.

use std::path::Path;
use std::process::Command;

const KILN: &str = env!("CARGO_BIN_EXE_kiln");

/// drum_small, shortened to a few hundred steps.
fn base() -> String {
    std::fs::read_to_string("scenarios/drum_small.toml")
        .unwrap()
        .replace("settle = 0.15", "settle = 0.01")
        .replace("revolutions = 0.25", "revolutions = 0.01")
        .replace("at = [0.15, 0.65]", "at = [0.01]")
        .replace("every = 0.05", "every = 0.01")
}

const SWEEP: &str =
    "\n[sweep.grid]\n\"container.rpm\" = [20, 40]\n\"material.bead.friction\" = [0.2, 0.5]\n";

fn kiln(args: &[&str], dir: &Path) -> String {
    let o = Command::new(KILN)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "kiln {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn a_swept_variant_equals_the_variant_run_alone_and_split_jobs_collect_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The fill reads nothing relative; run everything from the temporary folder.
    std::fs::write(d.join("swept.toml"), base() + SWEEP).unwrap();
    std::fs::write(d.join("alone.toml"), base()).unwrap();
    let out = kiln(&["sweep", "swept.toml", "--out", "here", "--quiet"], d);
    assert!(
        out.contains("4 variants in 1 GPU state(s) of 4 replica(s)"),
        "the variants share one state: {out}"
    );
    let csv = std::fs::read_to_string(d.join("here/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4, "{csv}");
    assert!(d.join("here/summary.png").exists(), "a two-key map");
    // One variant alone.
    let name = "drum_small_rpm=40_friction=0.5";
    kiln(
        &[
            "run",
            "alone.toml",
            "--quiet",
            "--output",
            "alone",
            "--set",
            "container.rpm=40",
            "--set",
            "material.bead.friction=0.5",
            "--set",
            &format!("name={name}"),
        ],
        d,
    );
    let stats = |p: &str| std::fs::read_to_string(d.join(p).join("stats.csv")).unwrap();
    assert_eq!(
        stats(&format!("here/{name}")),
        stats("alone"),
        "a replica's statistics are its run alone's, bit for bit"
    );
    let state = |p: &str| {
        let text = std::fs::read_to_string(d.join(p).join("state.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["state"].clone()
    };
    assert!(
        state(&format!("here/{name}")) == state("alone"),
        "a replica's final state is its run alone's"
    );
    // The same sweep as two jobs, run by GNU parallel (or a shell loop), then collected.
    kiln(&["sweep", "swept.toml", "--out", "jobs", "--split", "2"], d);
    let jobs = std::fs::read_to_string(d.join("jobs/jobs.txt")).unwrap();
    assert_eq!(jobs.lines().count(), 2);
    assert_eq!(
        std::fs::read_dir(d.join("jobs/variants")).unwrap().count(),
        4
    );
    assert!(std::fs::read_to_string(d.join("jobs/slurm.sh"))
        .unwrap()
        .contains("--array=1-2"));
    let parallel = Command::new("parallel")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        parallel || std::env::var_os("KILN_REQUIRE_PARALLEL").is_none(),
        "GNU parallel is required (KILN_REQUIRE_PARALLEL) but not installed"
    );
    if parallel {
        let o = Command::new("bash")
            .args(["-c", "parallel --will-cite -j 2 < jobs.txt"])
            .current_dir(d.join("jobs"))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "parallel: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    } else {
        for line in jobs.lines() {
            let ok = Command::new("bash")
                .args(["-c", line])
                .current_dir(d.join("jobs"))
                .output()
                .unwrap();
            assert!(
                ok.status.success(),
                "{line}: {}",
                String::from_utf8_lossy(&ok.stderr)
            );
        }
    }
    kiln(&["sweep", "--collect", "jobs"], d);
    for variant in std::fs::read_dir(d.join("here")).unwrap() {
        let v = variant.unwrap();
        if v.path().is_dir() {
            let n = v.file_name().into_string().unwrap();
            assert_eq!(
                stats(&format!("here/{n}")),
                stats(&format!("jobs/{n}")),
                "{n}"
            );
        }
    }
    // The tables agree but for the wall times.
    let strip = |t: String| -> Vec<String> {
        let head: Vec<String> = t
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let keep: Vec<usize> = (0..head.len())
            .filter(|&i| {
                !["wall_s", "run_wall_s", "particle_steps_per_s"].contains(&head[i].as_str())
            })
            .collect();
        t.lines()
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                keep.iter().map(|&i| f[i]).collect::<Vec<_>>().join(",")
            })
            .collect()
    };
    assert_eq!(
        strip(std::fs::read_to_string(d.join("here/summary.csv")).unwrap()),
        strip(std::fs::read_to_string(d.join("jobs/summary.csv")).unwrap())
    );
}

#[test]
fn a_stopped_sweep_goes_on_from_its_states_as_replicas_again() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("swept.toml"), base() + SWEEP).unwrap();
    let plan = kiln(&["sweep", "swept.toml", "--out", "straight", "--plan"], d);
    assert!(plan.contains("state 1: 4 replica(s) from step 0"), "{plan}");
    assert!(!d.join("straight").exists(), "--plan writes nothing");
    kiln(&["sweep", "swept.toml", "--out", "straight", "--quiet"], d);
    // Stopped mid-way (as a killed job leaves its checkpoints), then the same command again.
    kiln(
        &[
            "sweep",
            "swept.toml",
            "--out",
            "stopped",
            "--quiet",
            "--stop-at-step",
            "2000",
        ],
        d,
    );
    // --plan says so before anything runs, and writes nothing.
    let plan = kiln(&["sweep", "swept.toml", "--out", "stopped", "--plan"], d);
    assert!(
        plan.contains("state 1: 4 replica(s) from step 2000") && !plan.contains("state 2"),
        "{plan}"
    );
    let out = kiln(&["sweep", "swept.toml", "--out", "stopped", "--quiet"], d);
    assert!(
        out.contains("4 variants in 1 GPU state(s) of 4 replica(s)"),
        "the resumed variants share one state again: {out}"
    );
    // A finished sweep asked for more revolutions goes on from its final states.
    let short = base().replace("revolutions = 0.01", "revolutions = 0.005") + SWEEP;
    std::fs::write(d.join("short.toml"), short).unwrap();
    kiln(&["sweep", "short.toml", "--out", "extended", "--quiet"], d);
    let out = kiln(&["sweep", "swept.toml", "--out", "extended", "--quiet"], d);
    assert!(
        !out.contains("done earlier") && out.contains("4 variants in 2 GPU state(s)"),
        "the finished variants are extended, as replicas of the states that ended at one step: {out}"
    );
    let again = kiln(&["sweep", "swept.toml", "--out", "extended", "--quiet"], d);
    assert_eq!(again.matches("done earlier").count(), 4, "{again}");
    let stats = |p: &str| std::fs::read_to_string(d.join(p).join("stats.csv")).unwrap();
    for rpm in [20, 40] {
        for friction in [0.2, 0.5] {
            let v = format!("drum_small_rpm={rpm}_friction={friction}");
            assert_eq!(
                stats(&format!("straight/{v}")),
                stats(&format!("stopped/{v}")),
                "{v}: stopped and resumed as replicas, bit for bit"
            );
            // Bit for bit, with one row more: the short run's last step.
            let straight = stats(&format!("straight/{v}"));
            let extended = stats(&format!("extended/{v}"));
            let kept: Vec<&str> = extended
                .lines()
                .filter(|l| straight.lines().any(|s| s == *l))
                .collect();
            assert_eq!(kept, straight.lines().collect::<Vec<_>>(), "{v}: extended");
            assert_eq!(extended.lines().count(), kept.len() + 1, "{v}: {extended}");
        }
    }
}

#[test]
fn bad_sweeps_are_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let refused = |sweep: &str| {
        std::fs::write(d.join("s.toml"), base() + sweep).unwrap();
        let o = Command::new(KILN)
            .args(["sweep", "s.toml", "--out", "out"])
            .current_dir(d)
            .output()
            .unwrap();
        assert!(!o.status.success());
        assert!(!d.join("out").exists(), "nothing written for {sweep:?}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let e = refused("\n[sweep.grid]\n\"container.rpmm\" = [20, 40]\n");
    assert!(e.contains("rpmm") && e.contains("variant"), "{e}");
    let e = refused("\n[sweep.grid]\n\"fill.level\" = [0.4, 1.5]\n");
    assert!(
        e.contains("variant drum_small_level=1.5") && e.contains("fill.level"),
        "{e}"
    );
    let e = refused("\n[sweep.grid]\n\"container\" = [1, 2]\n");
    assert!(e.contains("variant"), "{e}");
    // kiln run points at kiln sweep.
    std::fs::write(d.join("s.toml"), base() + SWEEP).unwrap();
    let o = Command::new(KILN)
        .args(["run", "s.toml"])
        .current_dir(d)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("kiln sweep"));
}

//! Seeded fuzzing of what users hand kiln: every shipped scenario with one value replaced by a
//! hostile one (or a line dropped), packing CSVs with a damaged cell, and state files with a
//! damaged value. Nothing may panic or abort; every refusal names the key (scenarios), the row
//! (packings) or what is wrong (states). Fixed seeds: a failure reproduces.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

mod common;

/// A small deterministic generator (xorshift64*), so the cases are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Values that cannot be meant, in TOML spelling.
const HOSTILE: [&str; 16] = [
    "-1",
    "0",
    "-0.0",
    "1e300",
    "-1e300",
    "nan",
    "inf",
    "-inf",
    "1e-300",
    "9223372036854775807",
    "\"x\"",
    "true",
    "[]",
    "[1e300, 1e300]",
    "{}",
    "1e30",
];

fn scenarios() -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut dirs = vec![PathBuf::from("scenarios")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "toml") {
                let text = std::fs::read_to_string(&path).unwrap();
                out.push((path, text));
            }
        }
    }
    out.sort();
    out
}

/// `text` with the value of one `key = value` line replaced, or the line dropped.
fn mutate_scenario(text: &str, rng: &mut Rng) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let assignments: Vec<usize> = (0..lines.len())
        .filter(|&i| {
            let l = lines[i].trim_start();
            !l.starts_with('#') && !l.starts_with('[') && l.contains('=')
        })
        .collect();
    let k = *rng.pick(&assignments);
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    if rng.below(8) == 0 {
        out.remove(k);
    } else {
        let key = lines[k].split('=').next().unwrap().trim_end();
        out[k] = format!("{key} = {}", rng.pick(&HOSTILE));
    }
    out.join("\n") + "\n"
}

/// Runs `f`, turning a panic into a failure that names the case.
fn no_panic<T>(case: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(e) => {
            let why = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{case}: panicked: {why}")
        }
    }
}

#[test]
fn hostile_scenario_values_are_refused_naming_the_key_and_never_panic() {
    let mut rng = Rng(0x6b69_6c6e_2026);
    let files = scenarios();
    assert!(files.len() > 20, "found {} scenarios", files.len());
    let (mut refused, mut accepted) = (0, 0);
    for n in 0..400 {
        let (path, text) = &files[n % files.len()];
        let mutated = mutate_scenario(text, &mut rng);
        let case = format!("case {n} ({})", path.display());
        let result = no_panic(&case, || kiln::scene::parse_scene(&mutated, path));
        match result {
            Ok(scene) => {
                accepted += 1;
                // What loads must also be sized without a panic or an abort on memory.
                no_panic(&case, || {
                    let _ = kiln::gpu::memory::check_scene(&scene, None);
                });
            }
            Err(e) => {
                refused += 1;
                let msg = e.to_string();
                assert!(
                    msg.contains('`') || msg.contains("line") || msg.contains("[sweep]"),
                    "{case}: the refusal names no key or line: {msg}\n--- the scenario:\n{mutated}"
                );
            }
        }
    }
    eprintln!("scenarios: {refused} refused, {accepted} accepted");
    assert!(
        refused > 200 && accepted > 10,
        "refused {refused}, accepted {accepted}"
    );
}

#[test]
fn damaged_packing_rows_are_refused_naming_the_row() {
    let scene = common::scene(
        &common::TinyDrum::new("fuzzpack")
            .time(0.0, 0.01, 0.005)
            .text(),
    );
    let particles = kiln::setup::initial_particles(&scene).unwrap();
    let state = kiln::state::SimState {
        step: 0,
        particles,
        contacts: Vec::new(),
        plane_contacts: Vec::new(),
        grid: None,
    };
    let good = kiln::setup::packing::packing_csv(&scene, &state);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("packing.csv");
    let mut rng = Rng(0x7061_636b);
    let cells = [
        "-1", "1e300", "nan", "inf", "", "x", "1e-300", "-0", "999999", "0.0021",
    ];
    let rows: Vec<&str> = good.lines().collect();
    let mut refused = 0;
    for n in 0..200 {
        let mut lines: Vec<String> = rows.iter().map(|l| l.to_string()).collect();
        let r = 1 + rng.below(lines.len() - 1);
        let mut fields: Vec<String> = lines[r].split(',').map(str::to_owned).collect();
        let c = rng.below(fields.len());
        fields[c] = rng.pick(&cells).to_string();
        if rng.below(10) == 0 {
            fields.pop();
        }
        lines[r] = fields.join(",");
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        let case = format!("packing case {n} (row {}, column {c})", r + 1);
        let result = no_panic(&case, || kiln::setup::packing::read_packing(&scene, &path));
        if let Err(e) = result {
            refused += 1;
            let msg = e.to_string();
            assert!(
                msg.contains("row") || msg.contains("overlap") || msg.contains("column"),
                "{case}: the refusal names no row: {msg}"
            );
        }
    }
    eprintln!("packings: {refused} of 200 refused");
    assert!(
        refused > 100,
        "only {refused} of 200 damaged packings refused"
    );
}

#[test]
fn damaged_state_values_are_refused_or_read_and_never_panic() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::TinyDrum::new("fuzzstate")
        .time(0.0, 0.005, 0.005)
        .text();
    let mut scene = common::scene(&text);
    scene.output = dir.path().join("run");
    let ctx = common::gpu();
    kiln::run::run_scene(&ctx, &scene, &kiln::run::RunOptions::default()).unwrap();
    let good: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(scene.output.join("state.json")).unwrap())
            .unwrap();
    let mut rng = Rng(0x0073_7461_7465);
    let hostile: Vec<serde_json::Value> = [
        "-1",
        "0",
        "1e300",
        "-1e300",
        "1e-300",
        "null",
        "\"x\"",
        "true",
        "[]",
        "{}",
        "4294967296",
        "[1e300,1e300,1e300]",
    ]
    .iter()
    .map(|v| serde_json::from_str(v).unwrap())
    .collect();
    let path: &Path = &dir.path().join("damaged.json");
    let mut refused = 0;
    for n in 0..200 {
        let mut v = good.clone();
        v.as_object_mut().unwrap().remove("checksum");
        // Walk down to a random leaf of the state (as a JSON pointer) and replace it.
        let mut pointer = String::from("/state");
        let mut at = &v["state"];
        loop {
            match at {
                serde_json::Value::Object(m) if !m.is_empty() => {
                    let keys: Vec<&String> = m.keys().collect();
                    let k = *rng.pick(&keys);
                    pointer += &format!("/{k}");
                    at = &m[k];
                }
                serde_json::Value::Array(a) if !a.is_empty() => {
                    let i = rng.below(a.len());
                    pointer += &format!("/{i}");
                    at = &a[i];
                }
                _ => break,
            }
        }
        let trail = pointer.clone();
        *v.pointer_mut(&pointer).unwrap() = rng.pick(&hostile).clone();
        std::fs::write(path, serde_json::to_string(&v).unwrap()).unwrap();
        let case = format!("state case {n} ({trail})");
        let result = no_panic(&case, || kiln::run::read_state_file(path, Some(&scene)));
        if let Err(e) = result {
            refused += 1;
            let msg = e.to_string();
            assert!(
                msg.contains("cannot be used as a kiln state"),
                "{case}: {msg}"
            );
        }
    }
    eprintln!("states: {refused} of 200 refused");
    assert!(
        refused > 100,
        "only {refused} of 200 damaged states refused"
    );
}

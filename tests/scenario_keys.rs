//! The key reference (`kiln keys`, `docs/SCENARIO.md`) covers the scenario file: every key has
//! a description, the committed document is the one the types give, and every key of every
//! shipped scenario is in it (the reader of `src/scene/file.rs` missed nothing they use).

use std::collections::BTreeSet;
use std::path::Path;

use kiln::scene::keys;

#[test]
fn every_key_is_described() {
    let missing: Vec<String> = keys::keys()
        .unwrap()
        .into_iter()
        .filter(|k| k.doc.trim().is_empty())
        .map(|k| format!("{} {}", k.table, k.name))
        .collect();
    assert!(
        missing.is_empty(),
        "keys without a doc comment in src/scene/file.rs (meaning, unit, default, range): {missing:?}"
    );
}

#[test]
fn docs_scenario_md_is_what_kiln_keys_prints() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/SCENARIO.md");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == keys::markdown().unwrap(),
        "docs/SCENARIO.md is out of date: run `cargo run --release -- keys > docs/SCENARIO.md`"
    );
}

/// `[[output.image]]` → `output.image`, `[container] kind = "tumbler"` → `container`.
fn table_path(heading: &str) -> String {
    if heading == "top level" {
        return String::new();
    }
    heading
        .split(' ')
        .next()
        .unwrap()
        .trim_matches(|c| c == '[' || c == ']')
        .to_string()
}

fn scenario_keys(value: &toml::Value, path: &str, out: &mut BTreeSet<(String, String)>) {
    let Some(table) = value.as_table() else {
        return;
    };
    for (key, v) in table {
        let at = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        match v {
            toml::Value::Table(_) => scenario_keys(v, &at, out),
            toml::Value::Array(items)
                if items.iter().all(|i| i.is_table()) && !items.is_empty() =>
            {
                for item in items {
                    scenario_keys(item, &at, out);
                }
            }
            _ => {
                out.insert((path.to_string(), key.clone()));
            }
        }
    }
}

fn toml_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") {
            out.push(path);
        }
    }
}

#[test]
fn every_key_of_the_shipped_scenarios_is_in_the_reference() {
    let known: BTreeSet<(String, String)> = keys::keys()
        .unwrap()
        .into_iter()
        .map(|k| (table_path(&k.table), k.name))
        .collect();
    let mut files = Vec::new();
    toml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"),
        &mut files,
    );
    assert!(files.len() > 20, "scenarios found: {}", files.len());
    let mut used = BTreeSet::new();
    for file in &files {
        let mut doc: toml::Value = std::fs::read_to_string(file).unwrap().parse().unwrap();
        doc.as_table_mut().unwrap().remove("sweep");
        scenario_keys(&doc, "", &mut used);
    }
    let unknown: Vec<_> = used.difference(&known).collect();
    assert!(
        unknown.is_empty(),
        "keys the scenarios use and the reference lacks: {unknown:?}"
    );
    assert!(used.len() > 40, "the scenarios use {} keys", used.len());
}

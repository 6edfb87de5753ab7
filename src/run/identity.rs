//! A run's identity: the scenario a state file records (after every `--set`) against the one a
//! resume is asked to continue with. A resumed run may run longer and write other images,
//! frames or checkpoints; any other change would splice two different runs into one record,
//! so it is refused naming the keys.

use toml::Value;

/// Keys (and tables, with everything under them) a resumed run may change: how long it runs
/// and what it writes, never what it simulates or how it is measured.
pub const MAY_CHANGE_ON_RESUME: &[&str] = &[
    "time.duration",
    "time.revolutions",
    "output.folder",
    "output.image",
    "output.vtk",
    "output.checkpoint_every",
    "output.checkpoint_every_minutes",
    "output.checkpoint_folder",
    "output.state_format",
];

/// A key whose value differs between the recorded scenario and the current one.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// Dotted key, arrays of tables entered by name where their items have one (as `--set`).
    pub key: String,
    /// The recorded run's value (None: not given, the default).
    pub was: Option<String>,
    /// The value now asked for (None: not given, the default).
    pub now: Option<String>,
}

impl std::fmt::Display for Change {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let show = |v: &Option<String>| v.clone().unwrap_or_else(|| "(not set)".into());
        write!(
            f,
            "{} = {} in the run, {} now",
            self.key,
            show(&self.was),
            show(&self.now)
        )
    }
}

impl Change {
    /// The `--set` that brings the current scenario back to the recorded run's value (None
    /// where the run left the key unset: it has to be removed from the file or `--set`s).
    pub fn restoring_set(&self) -> Option<String> {
        self.was.as_ref().map(|v| format!("{}={v}", self.key))
    }
}

/// The keys in which scenario text `now` differs from `recorded`, leaving out
/// [`MAY_CHANGE_ON_RESUME`]. Comments, order and layout do not count; 5 and 5.0 are equal.
pub fn scenario_changes(recorded: &str, now: &str) -> Result<Vec<Change>, String> {
    let parse = |text: &str, which: &str| {
        text.parse::<toml::Table>()
            .map_err(|e| format!("the {which} scenario is not TOML: {e}"))
    };
    let (a, b) = (parse(recorded, "recorded")?, parse(now, "current")?);
    let mut changes = Vec::new();
    diff_tables("", &a, &b, &mut changes);
    changes.retain(|c| {
        !MAY_CHANGE_ON_RESUME
            .iter()
            .any(|k| c.key == *k || c.key.starts_with(&format!("{k}.")))
    });
    Ok(changes)
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_owned()
    } else {
        format!("{prefix}.{key}")
    }
}

fn diff_tables(prefix: &str, a: &toml::Table, b: &toml::Table, out: &mut Vec<Change>) {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
    keys.sort();
    keys.dedup();
    for key in keys {
        diff_values(&join(prefix, key), a.get(key), b.get(key), out);
    }
}

fn diff_values(key: &str, a: Option<&Value>, b: Option<&Value>, out: &mut Vec<Change>) {
    match (a, b) {
        // A table on one side only is compared key by key with an empty one, so that an
        // `[output]` added for checkpoints alone is no change.
        (Some(Value::Table(x)), Some(Value::Table(y))) => diff_tables(key, x, y, out),
        (Some(Value::Table(x)), None) => diff_tables(key, x, &toml::Table::new(), out),
        (None, Some(Value::Table(y))) => diff_tables(key, &toml::Table::new(), y, out),
        (Some(Value::Array(x)), Some(Value::Array(y)))
            if is_table_array(x) && is_table_array(y) =>
        {
            diff_arrays(key, x, y, out)
        }
        (Some(Value::Array(x)), None) if is_table_array(x) => diff_arrays(key, x, &[], out),
        (None, Some(Value::Array(y))) if is_table_array(y) => diff_arrays(key, &[], y, out),
        (Some(x), Some(y)) if same(x, y) => {}
        (None, None) => {}
        (a, b) => out.push(Change {
            key: key.to_owned(),
            was: a.map(Value::to_string),
            now: b.map(Value::to_string),
        }),
    }
}

fn is_table_array(items: &[Value]) -> bool {
    !items.is_empty() && items.iter().all(Value::is_table)
}

/// Arrays of tables: matched by `name` where every item has a distinct one, else by index.
fn diff_arrays(key: &str, a: &[Value], b: &[Value], out: &mut Vec<Change>) {
    let names = |items: &[Value]| -> Option<Vec<String>> {
        let names: Option<Vec<String>> = items
            .iter()
            .map(|v| v.get("name").and_then(Value::as_str).map(str::to_owned))
            .collect();
        names.filter(|n| {
            let mut sorted = n.clone();
            sorted.sort();
            sorted.dedup();
            sorted.len() == n.len()
        })
    };
    match (names(a), names(b)) {
        (Some(na), Some(nb)) => {
            let mut all: Vec<&String> = na.iter().chain(nb.iter()).collect();
            all.sort();
            all.dedup();
            for name in all {
                let pick = |names: &[String], items: &[Value]| {
                    names
                        .iter()
                        .position(|n| n == name)
                        .map(|i| items[i].clone())
                };
                diff_values(
                    &join(key, name),
                    pick(&na, a).as_ref(),
                    pick(&nb, b).as_ref(),
                    out,
                );
            }
        }
        _ => {
            for i in 0..a.len().max(b.len()) {
                diff_values(&join(key, &i.to_string()), a.get(i), b.get(i), out);
            }
        }
    }
}

/// Equal values, an integer equal to a float counting as equal (`rpm = 5` and `rpm = 5.0`).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Integer(x), Value::Float(y)) | (Value::Float(y), Value::Integer(x)) => {
            *x as f64 == *y
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q))
        }
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUN: &str = r#"
name = "drum"
[[material]]
name = "glass"
friction = 0.35
[[material]]
name = "steel"
friction = 0.2
[container]
rpm = 5
[time]
revolutions = 1.0
"#;

    #[test]
    fn layout_comments_and_number_spelling_are_not_changes() {
        let now = "# a comment\nname = \"drum\"\n[time]\nrevolutions = 1.0\n[container]\nrpm = 5.0\n\
                   [[material]]\nname = \"steel\"\nfriction = 0.2\n[[material]]\nname = \"glass\"\nfriction = 0.35\n";
        assert_eq!(scenario_changes(RUN, now).unwrap(), vec![]);
    }

    #[test]
    fn a_changed_value_is_named_by_its_set_key() {
        let now = RUN.replace("friction = 0.35", "friction = 0.5");
        let changes = scenario_changes(RUN, &now).unwrap();
        assert_eq!(changes.len(), 1);
        assert_eq!(changes[0].key, "material.glass.friction");
        assert_eq!(
            changes[0].restoring_set().as_deref(),
            Some("material.glass.friction=0.35")
        );
        let now = RUN.replace("rpm = 5", "rpm = 10");
        assert_eq!(scenario_changes(RUN, &now).unwrap()[0].key, "container.rpm");
    }

    #[test]
    fn added_and_removed_keys_are_changes() {
        let now = RUN.replace("[time]", "[heat]\ninitial_temperature = 300.0\n[time]");
        let changes = scenario_changes(RUN, &now).unwrap();
        assert_eq!(changes[0].key, "heat.initial_temperature");
        assert_eq!(changes[0].was, None);
        let now = RUN.replace("rpm = 5\n", "");
        let changes = scenario_changes(RUN, &now).unwrap();
        assert_eq!(changes[0].key, "container.rpm");
        assert_eq!(changes[0].now, None);
    }

    #[test]
    fn length_and_outputs_may_change() {
        let now = RUN.replace("revolutions = 1.0", "revolutions = 6.0")
            + "[output]\ncheckpoint_every = 0.5\n[[output.image]]\nname = \"x\"\n";
        assert_eq!(scenario_changes(RUN, &now).unwrap(), vec![]);
        // But not how mixing is measured.
        let now = RUN.to_owned() + "[output]\nmixing_cell_d = 3.0\n";
        assert_eq!(
            scenario_changes(RUN, &now).unwrap()[0].key,
            "output.mixing_cell_d"
        );
    }
}

//! Scene keys set from the command line (`--set species.aid.area_share=0.25`), so variants of a
//! scenario (an aid fraction, a surface energy, a rotation rate) need no copies of its file.
//!
//! A key is a dotted path through the scenario's tables. An array of tables (`[[species]]`,
//! `[[material]]`, `[[wall]]`) is entered by an element's `name` or by its index:
//! `material.host.surface_energy`, `species.1.radius`. The value is read as TOML
//! (`0.25`, `true`, `[0.3, 1.2]`, `"random"`); a bare word that is not TOML is a string.
//! The overridden scene is validated like any other: a key the scene does not know is refused
//! there, with the allowed keys.

use std::fmt;

/// One `KEY=VALUE` from the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The dotted path, split.
    pub path: Vec<String>,
    pub value: toml::Value,
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.path.join("."), self.value)
    }
}

impl Override {
    /// The `--set` value that gives this override, quoted for a POSIX shell.
    pub fn to_arg(&self) -> String {
        shell_quote(&format!("{}={}", self.path.join("."), self.value))
    }
}

/// `arg` as one word of a POSIX shell: as it is where that is safe, else in single quotes.
pub fn shell_quote(arg: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c);
    if !arg.is_empty() && arg.chars().all(plain) {
        arg.to_owned()
    } else {
        format!("'{}'", arg.replace('\'', "'\\''"))
    }
}

impl std::str::FromStr for Override {
    type Err = String;

    /// `KEY=VALUE`, e.g. `species.aid.area_share=0.25`.
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, value) = s.split_once('=').ok_or_else(|| {
            format!("`{s}`: expected KEY=VALUE, e.g. species.aid.area_share=0.25")
        })?;
        let path: Vec<String> = key.trim().split('.').map(|p| p.trim().to_owned()).collect();
        if path.iter().any(String::is_empty) {
            return Err(format!(
                "`{s}`: the key `{}` has an empty part; parts are separated by single dots",
                key.trim()
            ));
        }
        let value = value.trim();
        // A value alone is not a TOML document; read it as the right side of an assignment.
        let value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
            Ok(mut t) => t
                .remove("v")
                .unwrap_or(toml::Value::String(value.to_owned())),
            Err(_) => toml::Value::String(value.to_owned()),
        };
        Ok(Override { path, value })
    }
}

/// Sets every override in the scenario `text`; returns the TOML of the result, headed by a
/// comment naming the overrides (it is the scene's recorded source). Errors name the key and
/// what the scenario has at that point.
pub fn apply(text: &str, overrides: &[Override]) -> Result<String, String> {
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    for o in overrides {
        set(&mut doc, &o.path, o.value.clone()).map_err(|why| format!("--set {o}: {why}"))?;
    }
    let body = toml::to_string(&doc).map_err(|e| e.to_string())?;
    let list: Vec<String> = overrides.iter().map(|o| format!("#   {o}")).collect();
    Ok(format!(
        "# the scenario with keys set on the command line:\n{}\n{body}",
        list.join("\n")
    ))
}

/// The scenario `text` without the dotted `keys` (absent ones are no error), as TOML.
pub fn without(text: &str, keys: &[&str]) -> Result<String, String> {
    fn remove(table: &mut toml::Table, path: &[&str]) {
        match path {
            [] => {}
            [last] => {
                table.remove(*last);
            }
            [head, rest @ ..] => {
                if let Some(toml::Value::Table(inner)) = table.get_mut(*head) {
                    remove(inner, rest);
                }
            }
        }
    }
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    for key in keys {
        remove(&mut doc, &key.split('.').collect::<Vec<_>>());
    }
    toml::to_string(&doc).map_err(|e| e.to_string())
}

fn set(table: &mut toml::Table, path: &[String], value: toml::Value) -> Result<(), String> {
    let (head, rest) = path.split_first().ok_or("empty key")?;
    if rest.is_empty() {
        table.insert(head.clone(), value);
        return Ok(());
    }
    let entry = match table.get_mut(head) {
        Some(v) => v,
        None => {
            // A table the scenario leaves out (all defaults) may be created: `[output]`.
            table.insert(head.clone(), toml::Value::Table(toml::Table::new()));
            table.get_mut(head).ok_or("cannot create the table")?
        }
    };
    match entry {
        toml::Value::Table(t) => set(t, rest, value),
        toml::Value::Array(items) => {
            let (pick, rest) = rest.split_first().ok_or("empty key")?;
            let names: Vec<String> = items
                .iter()
                .filter_map(|v| v.get("name").and_then(|n| n.as_str()).map(str::to_owned))
                .collect();
            let index = match pick.parse::<usize>() {
                Ok(i) => i,
                Err(_) => names.iter().position(|n| n == pick).ok_or_else(|| {
                    format!(
                        "no [[{head}]] named \"{pick}\"; the scenario has: {}",
                        names.join(", ")
                    )
                })?,
            };
            let len = items.len();
            let item = items.get_mut(index).ok_or_else(|| {
                format!(
                    "[[{head}]] index {index}, the scenario has {len} (0 to {})",
                    len.max(1) - 1
                )
            })?;
            let toml::Value::Table(t) = item else {
                return Err(format!("{head}.{pick} is not a table"));
            };
            if rest.is_empty() {
                return Err(format!(
                    "name a key inside [[{head}]] \"{pick}\", e.g. {head}.{pick}.radius"
                ));
            }
            set(t, rest, value)
        }
        other => Err(format!(
            "`{head}` is a value ({}), not a table",
            other.type_str()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "name = \"x\"\n[[species]]\nname = \"host\"\nradius = 0.002\n\
        [[species]]\nname = \"aid\"\nradius = 0.001\n[container]\nkind = \"box\"\n";

    fn o(s: &str) -> Override {
        s.parse().unwrap()
    }

    #[test]
    fn sets_keys_by_name_and_index() {
        let text = apply(
            SCENE,
            &[
                o("species.aid.area_share=0.25"),
                o("species.0.radius = 3e-3"),
            ],
        )
        .unwrap();
        let t: toml::Table = toml::from_str(&text).unwrap();
        let species = t["species"].as_array().unwrap();
        assert_eq!(species[1]["area_share"].as_float(), Some(0.25));
        assert_eq!(species[0]["radius"].as_float(), Some(3e-3));
        assert!(text.starts_with("# the scenario with keys set"));
    }

    #[test]
    fn values_are_toml_or_strings() {
        assert_eq!(o("fill.placement=random").value.as_str(), Some("random"));
        assert_eq!(o("a=\"b c\"").value.as_str(), Some("b c"));
        assert_eq!(o("a=[1, 2]").value.as_array().map(Vec::len), Some(2));
        assert_eq!(o("a=true").value.as_bool(), Some(true));
        let t = apply(SCENE, &[o("output.vtk_every=3")]).unwrap();
        assert!(t.contains("vtk_every = 3"), "{t}");
    }

    #[test]
    fn refuses_what_it_cannot_place() {
        assert!("species.aid"
            .parse::<Override>()
            .unwrap_err()
            .contains("KEY=VALUE"));
        assert!("a..b=1"
            .parse::<Override>()
            .unwrap_err()
            .contains("empty part"));
        let e = apply(SCENE, &[o("species.grit.radius=1")]).unwrap_err();
        assert!(
            e.contains("no [[species]] named \"grit\"") && e.contains("host, aid"),
            "{e}"
        );
        let e = apply(SCENE, &[o("species.7.radius=1")]).unwrap_err();
        assert!(e.contains("index 7"), "{e}");
        let e = apply(SCENE, &[o("name.x=1")]).unwrap_err();
        assert!(e.contains("not a table"), "{e}");
        let e = apply(SCENE, &[o("species.aid=1")]).unwrap_err();
        assert!(e.contains("name a key"), "{e}");
    }
}

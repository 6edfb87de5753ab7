//! The reference of every scenario key, read from the scenario file's own types (`file.rs`:
//! their fields, types, `serde` defaults and doc comments, which give units, defaults and
//! ranges): what `kiln keys` prints and `docs/SCENARIO.md` keeps. The source is read as
//! rustfmt lays it out (a field a line, docs above it); a field the reader cannot place is an
//! error the tests catch, not a silent gap.

/// The scenario file's types, as compiled.
const SOURCE: &str = include_str!("file.rs");

/// One key of a scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    /// The table it belongs to, as written in TOML: "" (top level), `[time]`,
    /// `[[material]]`, `[container] kind = "tumbler"`, `[[output.image]]`.
    pub table: String,
    pub name: String,
    /// What TOML value it takes: number, integer, string, boolean, arrays of them.
    pub value: String,
    /// Must be given (not optional, no default).
    pub required: bool,
    /// Its doc comment: meaning, unit, default, range.
    pub doc: String,
}

/// A table of the file: its heading, its type's doc comment, its keys.
#[derive(Clone, Debug)]
pub struct Table {
    pub heading: String,
    pub doc: String,
    pub keys: Vec<Key>,
}

#[derive(Debug, Default)]
struct Field {
    name: String,
    ty: String,
    doc: String,
    serde_default: bool,
}

#[derive(Debug, Default)]
struct Item {
    name: String,
    doc: String,
    /// Struct fields.
    fields: Vec<Field>,
    /// Enum variants with named fields (name as written in TOML, doc, fields); the enum's
    /// `serde(tag)`, if any.
    variants: Vec<(String, String, Vec<Field>)>,
    tag: Option<String>,
}

/// The structs and enums of the source, in order.
fn items(source: &str) -> Result<Vec<Item>, String> {
    let mut items: Vec<Item> = Vec::new();
    let mut doc: Vec<String> = Vec::new();
    let mut serde_default = false;
    let mut tag: Option<String> = None;
    let mut current: Option<Item> = None;
    let mut variant: Option<(String, String, Vec<Field>)> = None;
    let take_doc = |doc: &mut Vec<String>| {
        let text = doc.join(" ");
        doc.clear();
        text
    };
    for (k, line) in source.lines().enumerate() {
        let at = || format!("src/scene/file.rs:{}: cannot read \"{line}\"", k + 1);
        let trimmed = line.trim();
        if let Some(d) = trimmed.strip_prefix("///") {
            doc.push(d.trim().to_string());
            continue;
        }
        if trimmed.starts_with("#[serde(") {
            serde_default |= trimmed.contains("default");
            if let Some(rest) = trimmed.split("tag = \"").nth(1) {
                tag = rest.split('"').next().map(str::to_string);
            }
            continue;
        }
        if trimmed.is_empty()
            || trimmed.starts_with("//")
            || trimmed.starts_with("#[")
            || trimmed.starts_with("use ")
        {
            continue;
        }
        if let Some(rest) = line
            .strip_prefix("pub struct ")
            .or_else(|| line.strip_prefix("pub enum "))
        {
            let name = rest.trim_end_matches('{').trim().to_string();
            current = Some(Item {
                name,
                doc: take_doc(&mut doc),
                tag: tag.take(),
                ..Item::default()
            });
            serde_default = false;
            continue;
        }
        let Some(item) = current.as_mut() else {
            return Err(at());
        };
        if line == "}" {
            items.extend(current.take());
            continue;
        }
        let depth = line.len() - line.trim_start().len();
        if depth == 4 && trimmed.ends_with('{') {
            let name = snake_case(trimmed.trim_end_matches('{').trim());
            variant = Some((name, take_doc(&mut doc), Vec::new()));
            continue;
        }
        if depth == 4 && trimmed == "}," {
            item.variants.extend(variant.take());
            continue;
        }
        if depth == 4 && trimmed.ends_with("),") {
            // A tuple variant (an untagged value such as DtFile): not a table.
            doc.clear();
            continue;
        }
        let field = trimmed.strip_prefix("pub ").unwrap_or(trimmed);
        let Some((name, ty)) = field.split_once(": ") else {
            return Err(at());
        };
        let field = Field {
            name: name.to_string(),
            ty: ty.trim_end_matches(',').to_string(),
            doc: take_doc(&mut doc),
            serde_default,
        };
        serde_default = false;
        match variant.as_mut() {
            Some(v) if depth == 8 => v.2.push(field),
            None if depth == 4 => item.fields.push(field),
            _ => return Err(at()),
        }
    }
    Ok(items)
}

/// `Tumbler` → `tumbler`, `BottomTop` → `bottom_top` (serde's `rename_all = "snake_case"`).
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (k, c) in name.chars().enumerate() {
        if c.is_uppercase() && k > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// The type inside `Option<…>`, and whether it was optional.
fn unwrap_option(ty: &str) -> (&str, bool) {
    match ty.strip_prefix("Option<").and_then(|t| t.strip_suffix('>')) {
        Some(inner) => (inner, true),
        None => (ty, false),
    }
}

/// The TOML value a Rust field type takes.
fn toml_value(ty: &str) -> Result<String, String> {
    if let Some(inner) = ty.strip_prefix("Vec<").and_then(|t| t.strip_suffix('>')) {
        return Ok(format!("array of {}s", toml_value(inner)?));
    }
    if let Some(inner) = ty.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
        let (of, n) = inner.split_once("; ").ok_or_else(|| ty.to_string())?;
        return Ok(format!("array of {n} {}s", toml_value(of)?));
    }
    Ok(match ty {
        "f64" => "number".into(),
        "u32" | "u64" | "usize" => "integer".into(),
        "String" => "string".into(),
        "bool" => "boolean".into(),
        "DtFile" => "number or \"auto\"".into(),
        other => return Err(format!("no TOML value for the type {other}")),
    })
}

/// Every table of a scenario file with its keys, in the file's order, from the top level.
pub fn tables() -> Result<Vec<Table>, String> {
    let items = items(SOURCE)?;
    let top = items
        .iter()
        .find(|i| i.name == "SceneFile")
        .ok_or("no SceneFile in src/scene/file.rs")?;
    let mut tables = Vec::new();
    walk(
        &items,
        &top.doc,
        &top.fields,
        top,
        "top level",
        "",
        &mut tables,
    )?;
    Ok(tables)
}

/// One table: `fields` under `heading` (its keys at `path`), then the tables nested in it;
/// `item` is the type it was read from (a tagged enum's kinds become tables of their own).
fn walk(
    items: &[Item],
    doc: &str,
    fields: &[Field],
    item: &Item,
    heading: &str,
    path: &str,
    tables: &mut Vec<Table>,
) -> Result<(), String> {
    let mut table = Table {
        heading: heading.to_string(),
        doc: doc.to_string(),
        keys: Vec::new(),
    };
    if let Some(tag) = &item.tag {
        let kinds: Vec<String> = item
            .variants
            .iter()
            .map(|(v, _, _)| format!("\"{v}\""))
            .collect();
        table.keys.push(Key {
            table: heading.to_string(),
            name: tag.clone(),
            value: "string".into(),
            required: true,
            doc: format!("One of {}; each kind's keys follow.", kinds.join(", ")),
        });
    }
    // Tables nested here: (its type, its doc, its heading, its path).
    let mut nested: Vec<(&Item, &str, String, String)> = Vec::new();
    for f in fields {
        let (ty, optional) = unwrap_option(&f.ty);
        let (inner, array) = match ty.strip_prefix("Vec<").and_then(|t| t.strip_suffix('>')) {
            Some(inner) => (inner, true),
            None => (ty, false),
        };
        let at = if path.is_empty() {
            f.name.clone()
        } else {
            format!("{path}.{}", f.name)
        };
        // A struct or a tagged enum is a table; an untagged value type (DtFile) is a value.
        let table_type = items
            .iter()
            .find(|i| i.name == inner && (!i.fields.is_empty() || i.tag.is_some()));
        if let Some(child) = table_type {
            let heading = if array {
                format!("[[{at}]]")
            } else {
                format!("[{at}]")
            };
            let doc = if f.doc.is_empty() { &child.doc } else { &f.doc };
            nested.push((child, doc, heading, at));
            continue;
        }
        table.keys.push(Key {
            table: heading.to_string(),
            name: f.name.clone(),
            value: toml_value(ty).map_err(|e| format!("{}.{}: {e}", item.name, f.name))?,
            required: !optional && !f.serde_default,
            doc: f.doc.clone(),
        });
    }
    tables.push(table);
    if let Some(tag) = &item.tag {
        for (v, doc, fields) in &item.variants {
            let heading = format!("{heading} {tag} = \"{v}\"");
            let plain = Item::default();
            walk(items, doc, fields, &plain, &heading, path, tables)?;
        }
    }
    for (child, doc, heading, at) in nested {
        walk(items, doc, &child.fields, child, &heading, &at, tables)?;
    }
    Ok(())
}

/// Every key, each with its table.
pub fn keys() -> Result<Vec<Key>, String> {
    Ok(tables()?.into_iter().flat_map(|t| t.keys).collect())
}

/// The unit of the key at a `--set` path (`container.rpm` → "rpm",
/// `material.glass.surface_energy` → "J/m²"): the first bracketed word of its doc comment;
/// `None` for keys without one, or dimensionless ("-").
pub fn unit_of(path: &str) -> Option<String> {
    let parts: Vec<&str> = path.split('.').collect();
    let (first, name) = (parts.first()?, parts.last()?);
    let name = name.split('[').next()?;
    let key = keys().ok()?.into_iter().find(|k| {
        let table = k.table.trim_start_matches('[');
        k.name == name
            && (table.starts_with(&format!("{first}]")) || table.starts_with(&format!("{first}.")))
    })?;
    let start = key.doc.find('[')? + 1;
    let unit = &key.doc[start..start + key.doc[start..].find(']')?];
    (unit != "-" && !unit.contains(' ')).then(|| unit.to_string())
}

/// The reference as Markdown (`docs/SCENARIO.md`).
pub fn markdown() -> Result<String, String> {
    let mut out = String::from(
        "# Scenario keys\n\n\
         Every key a scenario file (TOML) takes, generated by `kiln keys` from the types that \
         read it (`src/scene/file.rs`); units are SI unless a key says otherwise (`_d`: \
         particle diameters of the largest species). Any key can also be set from the command \
         line, `--set table.key=value` (arrays of tables by name or index: \
         `--set material.glass.friction=0.3`, `--set output.image[0].every=0.1`). Unknown keys \
         are refused, named with their line.\n",
    );
    for t in tables()? {
        out.push_str(&format!("\n## {}\n\n", t.heading));
        if !t.doc.is_empty() {
            out.push_str(&format!("{}\n\n", t.doc));
        }
        if t.keys.is_empty() {
            continue;
        }
        out.push_str("| key | value | | meaning |\n|---|---|---|---|\n");
        for k in &t.keys {
            out.push_str(&format!(
                "| `{}` | {} | {} | {} |\n",
                k.name,
                k.value,
                if k.required { "required" } else { "optional" },
                k.doc.replace('|', "\\|")
            ));
        }
    }
    out.push_str(SWEEP);
    Ok(out)
}

/// `[sweep]`, read by `kiln sweep` and `kiln check` from a scenario file before the scene
/// (`src/sweep/`): its keys are `--set` paths, so they have no types of their own here.
const SWEEP: &str = "
## [sweep.grid], [[sweep.point]]

A sweep file is a scenario with a `[sweep]` table (`kiln sweep`, `kiln check` checks every \
variant). Its keys are the `--set` paths of the keys above, quoted: `[sweep.grid]` runs every \
combination of its lists (`\"container.rpm\" = [5, 10, 20]`, or a range \
`{ from = 0.0, to = 0.2, count = 3 }`, `log = true` for a geometric one); each \
`[[sweep.point]]` is one variant (`\"container.rpm\" = 5`, `\"fill.level\" = 0.25`).
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_source_reads_whole_and_the_tables_nest() {
        let tables = tables().unwrap();
        let headings: Vec<&str> = tables.iter().map(|t| t.heading.as_str()).collect();
        for h in [
            "top level",
            "[[material]]",
            "[[species]]",
            "[species.janus]",
            "[species.janus.face_a]",
            "[container] kind = \"tumbler\"",
            "[container] kind = \"hopper\"",
            "[time]",
            "[heat.companion]",
            "[[output.image]]",
            "[[wall]]",
        ] {
            assert!(headings.contains(&h), "{h} missing from {headings:?}");
        }
        let keys = keys().unwrap();
        let young = keys.iter().find(|k| k.name == "young").unwrap();
        assert_eq!(young.table, "[[material]]");
        assert!(young.required && young.value == "number" && young.doc.contains("[Pa]"));
        let dt = keys.iter().find(|k| k.name == "dt").unwrap();
        assert_eq!(dt.value, "number or \"auto\"");
        assert!(
            !keys
                .iter()
                .find(|k| k.name == "description")
                .unwrap()
                .required
        );
        assert_eq!(unit_of("container.rpm").as_deref(), Some("rpm"));
        assert_eq!(
            unit_of("material.glass.surface_energy").as_deref(),
            Some("J/m²")
        );
        assert_eq!(unit_of("time.stats_interval").as_deref(), Some("s"));
        assert_eq!(unit_of("material.glass.poisson"), None);
        assert_eq!(unit_of("fill.level"), None);
    }
}

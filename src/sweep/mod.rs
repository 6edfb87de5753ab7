//! `[sweep]`: a grid (or a list of points) of variants of one scenario, each a set of keys
//! (`--set` paths, `crate::scene::overrides`) with values, every variant validated before
//! anything runs. The variants run one after another on this machine (`kiln sweep`), or are
//! written as self-contained scenario files with a job list for a cluster scheduler
//! (`--split K`); `--collect` gathers their `summary.json` into one table and chart.
//!
//! ```toml
//! [sweep.grid]                              # every combination
//! "container.rpm" = [5, 10, 20]
//! "material.bead.surface_energy" = { from = 0.0, to = 0.2, count = 3 }
//!
//! [[sweep.point]]                           # or listed points
//! "container.rpm" = 5
//! "fill.level" = 0.25
//! ```

pub mod collect;

use std::path::{Path, PathBuf};

use crate::scene::overrides::{self, Override};
use crate::scene::{Scene, SceneError};

/// One variant: its folder name and the keys it sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub name: String,
    pub overrides: Vec<Override>,
}

/// A scenario's sweep: the scenario without its `[sweep]` table, and the variants.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    pub path: PathBuf,
    /// The scenario text with `[sweep]` removed (TOML).
    pub base: String,
    /// The swept keys, in the order the file gives them.
    pub keys: Vec<String>,
    pub variants: Vec<Variant>,
}

/// Why a sweep was refused.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{path}: {message}")]
    Plan { path: PathBuf, message: String },
    #[error("variant {variant}: {source}")]
    Variant {
        variant: String,
        #[source]
        source: SceneError,
    },
}

/// Most variants one sweep may hold (a typo in a range should not write a million folders).
pub const MAX_VARIANTS: usize = 10_000;

impl SweepPlan {
    /// Reads a scenario with a `[sweep]` table and lists its variants.
    pub fn load(path: &Path) -> Result<SweepPlan, SweepError> {
        let bad = |message: String| SweepError::Plan {
            path: path.to_owned(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let mut doc: toml::Table = toml::from_str(&text).map_err(|e| bad(e.to_string()))?;
        let Some(sweep) = doc.remove("sweep") else {
            return Err(bad(
                "no [sweep] table: add [sweep.grid] or [[sweep.point]] with the keys to vary"
                    .into(),
            ));
        };
        let toml::Value::Table(mut sweep) = sweep else {
            return Err(bad("`sweep` must be a table".into()));
        };
        let scene_name = doc
            .get("name")
            .and_then(|n| n.as_str())
            .unwrap_or("sweep")
            .to_owned();
        let grid = sweep.remove("grid");
        let points = sweep.remove("point");
        if let Some(k) = sweep.keys().next() {
            return Err(bad(format!(
                "sweep.{k}: unknown key; expected [sweep.grid] or [[sweep.point]]"
            )));
        }
        let (keys, combos) = match (grid, points) {
            (Some(toml::Value::Table(g)), None) => grid_combinations(&g).map_err(bad)?,
            (None, Some(toml::Value::Array(p))) => listed_points(&p).map_err(bad)?,
            (None, None) => return Err(bad("[sweep] lists no grid and no points".into())),
            (Some(_), Some(_)) => {
                return Err(bad("give [sweep.grid] or [[sweep.point]], not both".into()))
            }
            _ => {
                return Err(bad(
                    "sweep.grid must be a table of keys, sweep.point an array of tables".into(),
                ))
            }
        };
        if combos.len() > MAX_VARIANTS {
            return Err(bad(format!(
                "{} variants; at most {MAX_VARIANTS} in one sweep",
                combos.len()
            )));
        }
        let short = short_names(&keys);
        let variants = combos
            .into_iter()
            .map(|values| {
                let label: Vec<String> = short
                    .iter()
                    .zip(&values)
                    .map(|(k, v)| format!("{k}={}", value_label(v)))
                    .collect();
                Variant {
                    name: format!("{scene_name}_{}", label.join("_")),
                    overrides: keys
                        .iter()
                        .zip(values)
                        .map(|(k, value)| Override {
                            path: k.split('.').map(str::to_owned).collect(),
                            value,
                        })
                        .collect(),
                }
            })
            .collect();
        let base = toml::to_string(&doc).map_err(|e| bad(e.to_string()))?;
        Ok(SweepPlan {
            path: path.to_owned(),
            base,
            keys,
            variants,
        })
    }

    /// A variant's scenario text: the base with its keys set, named after it, writing to
    /// `output`.
    pub fn variant_text(&self, v: &Variant, output: &Path) -> Result<String, SweepError> {
        let mut all = v.overrides.clone();
        all.push(Override {
            path: vec!["name".into()],
            value: toml::Value::String(v.name.clone()),
        });
        all.push(Override {
            path: vec!["output".into(), "folder".into()],
            value: toml::Value::String(output.display().to_string()),
        });
        overrides::apply(&self.base, &all).map_err(|message| SweepError::Plan {
            path: self.path.clone(),
            message: format!("variant {}: {message}", v.name),
        })
    }

    /// Every variant validated as a scene (refused with the variant's name), writing to
    /// `root/<name>`.
    pub fn scenes(&self, root: &Path) -> Result<Vec<(Variant, Scene, String)>, SweepError> {
        self.variants
            .iter()
            .map(|v| {
                let text = self.variant_text(v, &root.join(&v.name))?;
                let scene = crate::scene::parse_scene(&text, &self.path).map_err(|source| {
                    SweepError::Variant {
                        variant: v.name.clone(),
                        source,
                    }
                })?;
                Ok((v.clone(), scene, text))
            })
            .collect()
    }
}

/// A value list: an array of scalars, or a range { from, to, count[, log] }.
fn values_of(key: &str, v: &toml::Value) -> Result<Vec<toml::Value>, String> {
    let scalar = |x: &toml::Value| {
        matches!(
            x,
            toml::Value::Integer(_)
                | toml::Value::Float(_)
                | toml::Value::Boolean(_)
                | toml::Value::String(_)
        )
    };
    match v {
        toml::Value::Array(items) if !items.is_empty() && items.iter().all(scalar) => {
            Ok(items.clone())
        }
        toml::Value::Table(t) => {
            let num = |k: &str| t.get(k).and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)));
            let (Some(from), Some(to), Some(count)) = (num("from"), num("to"), t.get("count").and_then(|c| c.as_integer())) else {
                return Err(format!("sweep key \"{key}\": a range needs from, to and count (and optionally log = true)"));
            };
            let log = t.get("log").and_then(|l| l.as_bool()).unwrap_or(false);
            if count < 2 || !(from.is_finite() && to.is_finite()) || (log && (from <= 0.0 || to <= 0.0)) {
                return Err(format!("sweep key \"{key}\": count >= 2 and finite ends (positive for log) are needed"));
            }
            Ok((0..count)
                .map(|k| {
                    let f = k as f64 / (count - 1) as f64;
                    toml::Value::Float(if log {
                        (from.ln() + f * (to.ln() - from.ln())).exp()
                    } else {
                        from + f * (to - from)
                    })
                })
                .collect())
        }
        _ => Err(format!(
            "sweep key \"{key}\": expected a non-empty list of scalar values or a range {{ from, to, count }}"
        )),
    }
}

/// Every combination of the grid's values, the first key varying slowest.
fn grid_combinations(grid: &toml::Table) -> Result<(Vec<String>, Vec<Vec<toml::Value>>), String> {
    if grid.is_empty() {
        return Err("[sweep.grid] lists no keys".into());
    }
    let mut keys = Vec::new();
    let mut combos: Vec<Vec<toml::Value>> = vec![Vec::new()];
    for (key, v) in grid {
        let values = values_of(key, v)?;
        keys.push(key.clone());
        combos = combos
            .into_iter()
            .flat_map(|c| {
                values.iter().map(move |x| {
                    let mut c = c.clone();
                    c.push(x.clone());
                    c
                })
            })
            .collect();
        if combos.len() > MAX_VARIANTS {
            return Err(format!("more than {MAX_VARIANTS} variants"));
        }
    }
    Ok((keys, combos))
}

/// Listed points: every point must set the same keys.
fn listed_points(points: &[toml::Value]) -> Result<(Vec<String>, Vec<Vec<toml::Value>>), String> {
    let tables: Vec<&toml::Table> = points
        .iter()
        .map(|p| {
            p.as_table()
                .ok_or("each [[sweep.point]] must be a table of keys")
        })
        .collect::<Result<_, _>>()?;
    let keys: Vec<String> = tables
        .first()
        .ok_or("no [[sweep.point]]")?
        .keys()
        .cloned()
        .collect();
    let mut combos = Vec::new();
    for (i, t) in tables.iter().enumerate() {
        let these: Vec<&String> = t.keys().collect();
        if these.len() != keys.len() || keys.iter().any(|k| !t.contains_key(k)) {
            return Err(format!(
                "sweep.point[{i}] sets {these:?}; every point must set the same keys as the first ({keys:?})"
            ));
        }
        let mut values = Vec::new();
        for k in &keys {
            let v = &t[k];
            if v.is_table() || v.is_array() {
                return Err(format!("sweep.point[{i}].\"{k}\": expected a scalar value"));
            }
            values.push(v.clone());
        }
        combos.push(values);
    }
    Ok((keys, combos))
}

/// Each key's shortest distinct dotted suffix: `rpm`, `bead.surface_energy`.
fn short_names(keys: &[String]) -> Vec<String> {
    keys.iter()
        .map(|k| {
            let parts: Vec<&str> = k.split('.').collect();
            (1..=parts.len())
                .map(|n| parts[parts.len() - n..].join("."))
                .find(|s| {
                    keys.iter()
                        .filter(|o| {
                            o.ends_with(s.as_str())
                                && (o.len() == s.len()
                                    || o.as_bytes()[o.len() - s.len() - 1] == b'.')
                        })
                        .count()
                        == 1
                })
                .unwrap_or_else(|| k.clone())
        })
        .collect()
}

/// A value as it appears in a folder name (no path separators or spaces).
fn value_label(v: &toml::Value) -> String {
    let s = match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => format!("{f}"),
        other => other.to_string(),
    };
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || ".-+".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(sweep: &str) -> Result<SweepPlan, SweepError> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, format!("name = \"d\"\n[fill]\nlevel = 0.4\n{sweep}")).unwrap();
        SweepPlan::load(&path)
    }

    #[test]
    fn a_grid_combines_every_value_and_names_its_variants() {
        let p = plan(
            "[sweep.grid]\n\"container.rpm\" = [5, 10]\n\"fill.level\" = { from = 0.25, to = 0.5, count = 3 }\n",
        )
        .unwrap();
        assert_eq!(p.keys, ["container.rpm", "fill.level"]);
        assert_eq!(p.variants.len(), 6);
        assert_eq!(p.variants[0].name, "d_rpm=5_level=0.25");
        assert_eq!(p.variants[5].name, "d_rpm=10_level=0.5");
        assert!(!p.base.contains("sweep"));
    }

    #[test]
    fn points_set_the_same_keys_and_names_stay_distinct() {
        let p = plan(
            "[[sweep.point]]\n\"material.a.surface_energy\" = 0.1\n\"material.b.surface_energy\" = 0.2\n\
             [[sweep.point]]\n\"material.a.surface_energy\" = 0.3\n\"material.b.surface_energy\" = 0.4\n",
        )
        .unwrap();
        assert_eq!(p.variants.len(), 2);
        assert_eq!(
            p.variants[1].name,
            "d_a.surface_energy=0.3_b.surface_energy=0.4"
        );
        let e = plan("[[sweep.point]]\n\"x.y\" = 1\n[[sweep.point]]\n\"x.z\" = 1\n").unwrap_err();
        assert!(e.to_string().contains("same keys"), "{e}");
    }

    #[test]
    fn bad_sweeps_are_refused() {
        for (sweep, why) in [
            ("", "no [sweep] table"),
            ("[sweep]\nfoo = 1\n", "unknown key"),
            ("[sweep.grid]\n\"container.rpm\" = []\n", "non-empty list"),
            ("[sweep.grid]\n\"container.rpm\" = [[1, 2]]\n", "scalar"),
            ("[sweep.grid]\n\"a\" = { from = 1.0, to = 2.0 }\n", "from, to and count"),
            ("[sweep.grid]\n\"a\" = { from = 0.0, to = 2.0, count = 3, log = true }\n", "positive for log"),
            ("[sweep.grid]\n\"a\" = { from = 0.0, to = 1.0, count = 200 }\n\"b\" = { from = 0.0, to = 1.0, count = 200 }\n", "variants"),
        ] {
            let e = plan(sweep).unwrap_err().to_string();
            assert!(e.contains(why), "{sweep:?}: {e}");
        }
    }
}

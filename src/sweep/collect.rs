//! Gathering a sweep: every variant's `summary.json` into `summary.csv` (the swept values, then
//! the observables), and a chart of one observable against the swept keys (`summary.png`: a
//! curve for one key, a coloured map for two). The index (`sweep.json`) makes a folder of runs
//! self-describing, so `kiln sweep --collect DIR` needs nothing else — the runs may have come
//! from a scheduler on other machines.

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};
use serde::{Deserialize, Serialize};

use super::SweepPlan;
use crate::render::colors::viridis;
use crate::render::text;

/// File name of a sweep folder's index.
pub const INDEX_FILE: &str = "sweep.json";

/// Observables tried, in this order, when none is asked for.
pub const DEFAULT_OBSERVABLES: [&str; 6] = [
    "asymptotic_is",
    "dynamic_angle_deg",
    "static_angle_deg",
    "h_t",
    "k_mix",
    "particle_steps_per_s",
];

/// What `sweep.json` holds: the scenario, the keys, and each variant's values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepIndex {
    pub scenario: PathBuf,
    pub keys: Vec<String>,
    pub variants: Vec<IndexedVariant>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IndexedVariant {
    pub name: String,
    pub values: Vec<serde_json::Value>,
}

impl SweepIndex {
    pub fn of(plan: &SweepPlan) -> SweepIndex {
        SweepIndex {
            scenario: plan.path.clone(),
            keys: plan.keys.clone(),
            variants: plan
                .variants
                .iter()
                .map(|v| IndexedVariant {
                    name: v.name.clone(),
                    values: v
                        .overrides
                        .iter()
                        .map(|o| serde_json::to_value(&o.value).unwrap_or(serde_json::Value::Null))
                        .collect(),
                })
                .collect(),
        }
    }

    pub fn write(&self, dir: &Path) -> std::io::Result<PathBuf> {
        let path = dir.join(INDEX_FILE);
        std::fs::write(&path, serde_json::to_string_pretty(self)? + "\n")?;
        Ok(path)
    }

    pub fn read(dir: &Path) -> Result<SweepIndex, String> {
        let path = dir.join(INDEX_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            format!(
                "{}: {e} (a sweep folder holds the sweep.json that kiln sweep writes)",
                path.display()
            )
        })?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// What `collect` found.
#[derive(Clone, Debug, PartialEq)]
pub struct Collected {
    pub csv: PathBuf,
    pub chart: Option<PathBuf>,
    pub observable: Option<String>,
    /// Variants with a summary.json, and those without (not run yet, or failed).
    pub done: usize,
    pub missing: Vec<String>,
}

/// Writes `summary.csv` (and `summary.png` where one or two keys were swept) in `dir`.
pub fn collect(dir: &Path, observable: Option<&str>) -> Result<Collected, String> {
    let index = SweepIndex::read(dir)?;
    let mut rows: Vec<(
        &IndexedVariant,
        Option<serde_json::Map<String, serde_json::Value>>,
    )> = Vec::new();
    for v in &index.variants {
        let path = dir.join(&v.name).join(crate::run::SUMMARY_FILE);
        let summary = std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|j| j.as_object().map(flat_columns));
        rows.push((v, summary));
    }
    let columns: Vec<String> = rows
        .iter()
        .find_map(|(_, s)| s.as_ref())
        .map(|s| s.keys().cloned().collect())
        .unwrap_or_default();
    let mut csv = String::from("variant,");
    csv.push_str(&index.keys.join(","));
    for c in &columns {
        csv.push(',');
        csv.push_str(c);
    }
    csv.push('\n');
    let cell = |v: &serde_json::Value| match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    let mut missing = Vec::new();
    for (v, s) in &rows {
        csv.push_str(&v.name);
        for x in &v.values {
            csv.push(',');
            csv.push_str(&cell(x));
        }
        match s {
            Some(s) => {
                for c in &columns {
                    csv.push(',');
                    csv.push_str(&s.get(c).map(cell).unwrap_or_default());
                }
            }
            None => missing.push(v.name.clone()),
        }
        csv.push('\n');
    }
    let csv_path = dir.join("summary.csv");
    std::fs::write(&csv_path, csv).map_err(|e| format!("{}: {e}", csv_path.display()))?;

    let value = |s: &Option<serde_json::Map<String, serde_json::Value>>, name: &str| {
        s.as_ref()
            .and_then(|s| s.get(name))
            .and_then(|v| v.as_f64())
    };
    let observable = match observable {
        Some(o) => Some(o.to_owned()),
        None => DEFAULT_OBSERVABLES
            .iter()
            .find(|o| rows.iter().any(|(_, s)| value(s, o).is_some()))
            .map(|o| (*o).to_owned()),
    };
    let mut chart = None;
    if let Some(obs) = &observable {
        let numeric = |x: &serde_json::Value| x.as_f64();
        let path = dir.join("summary.png");
        match index.keys.len() {
            1 => {
                let points: Vec<(f64, f64)> = rows
                    .iter()
                    .filter_map(|(v, s)| Some((numeric(&v.values[0])?, value(s, obs)?)))
                    .collect();
                if points.len() >= 2 {
                    crate::render::plot::line_plot(
                        &path,
                        &format!("sweep of {}", index.keys[0]),
                        &index.keys[0],
                        obs,
                        &[crate::render::plot::Series {
                            name: obs,
                            points: &points,
                            markers: true,
                        }],
                    )
                    .map_err(|e| e.to_string())?;
                    chart = Some(path);
                }
            }
            2 => {
                let predicted = |s: &Option<serde_json::Map<String, serde_json::Value>>| {
                    s.as_ref()
                        .and_then(|s| s.get("predicted_state"))
                        .and_then(|v| v.as_str())
                        .map(str::to_owned)
                };
                let cells: Vec<MapCell> = rows
                    .iter()
                    .map(|(v, s)| MapCell {
                        row: cell(&v.values[0]),
                        column: cell(&v.values[1]),
                        value: value(s, obs),
                        predicted: predicted(s),
                    })
                    .collect();
                map_png(&path, &index.keys, obs, &cells).map_err(|e| e.to_string())?;
                chart = Some(path);
            }
            _ => {}
        }
    }
    Ok(Collected {
        csv: csv_path,
        chart,
        observable,
        done: rows.len() - missing.len(),
        missing,
    })
}

/// One variant of a two-key map.
struct MapCell {
    row: String,
    column: String,
    value: Option<f64>,
    /// The asymptotic state `kiln bond` predicts for the variant ("mixed", "segregated").
    predicted: Option<String>,
}

/// Frame colours of the predicted regions: mixed, segregated.
const PREDICTED_MIXED: [u8; 3] = [40, 110, 220];
const PREDICTED_SEGREGATED: [u8; 3] = [230, 120, 20];

/// A two-key map: the first key's values up the side, the second's along the bottom, each
/// cell coloured by the observable (viridis over its range) and labelled with its value; where
/// the variants are adhesive binary mixtures, each cell framed by the region `kiln bond`
/// predicts for it (the simulated outcome drawn on the predicted phase diagram).
fn map_png(
    path: &Path,
    keys: &[String],
    observable: &str,
    cells: &[MapCell],
) -> Result<(), image::ImageError> {
    let mut rows: Vec<&str> = Vec::new();
    let mut cols: Vec<&str> = Vec::new();
    for MapCell {
        row: r, column: c, ..
    } in cells
    {
        if !rows.contains(&r.as_str()) {
            rows.push(r);
        }
        if !cols.contains(&c.as_str()) {
            cols.push(c);
        }
    }
    let (cw, ch, left, top) = (120u32, 60u32, 150u32, 40u32);
    let with_unit = |key: &str| match crate::scene::keys::unit_of(key) {
        Some(unit) => format!("{key} [{unit}]"),
        None => key.to_string(),
    };
    let footer = format!(
        "{} (up) x {} (across)",
        with_unit(&keys[0]),
        with_unit(&keys[1])
    );
    let title = format!("sweep: {observable}");
    let w = (left + cw * cols.len() as u32 + 20)
        .max(text::text_width(&footer, 1) + 16)
        .max(text::text_width(&title, 2) + 16)
        .max(text::text_width("predicted mixed (kiln bond)predicted segregated", 1) + 60);
    let h = top + ch * rows.len() as u32 + 70;
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let values: Vec<f64> = cells.iter().filter_map(|c| c.value).collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let framed = cells.iter().any(|c| c.predicted.is_some());
    for MapCell {
        row: r,
        column: c,
        value: v,
        predicted,
    } in cells
    {
        let i = rows.iter().position(|x| x == r).unwrap_or(0) as u32;
        let j = cols.iter().position(|x| x == c).unwrap_or(0) as u32;
        // The first key's first value at the bottom, as on the axes of a phase diagram.
        let (x, y) = (left + j * cw, top + (rows.len() as u32 - 1 - i) * ch);
        let colour = match v {
            Some(v) => viridis(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 }),
            None => [220, 220, 220],
        };
        let frame = match predicted.as_deref() {
            Some("mixed") => Some(PREDICTED_MIXED),
            Some(_) => Some(PREDICTED_SEGREGATED),
            None => None,
        };
        let inset = if let Some(f) = frame {
            text::fill(&mut img, x as i64, y as i64, cw - 2, ch - 2, f);
            6
        } else {
            0
        };
        text::fill(
            &mut img,
            (x + inset) as i64,
            (y + inset) as i64,
            cw - 2 - 2 * inset,
            ch - 2 - 2 * inset,
            colour,
        );
        if let Some(p) = predicted {
            let ink = if colour.iter().map(|&c| c as u32).sum::<u32>() > 380 {
                [0, 0, 0]
            } else {
                [255, 255, 255]
            };
            let mark = if p == "mixed" { "pred. M" } else { "pred. S" };
            text::draw_text(&mut img, (x + 12) as i64, (y + 10) as i64, 1, ink, mark);
        }
        let label = v.map_or("-".to_owned(), |v| format!("{v:.4}"));
        let ink = if colour.iter().map(|&c| c as u32).sum::<u32>() > 380 {
            [0, 0, 0]
        } else {
            [255, 255, 255]
        };
        text::draw_text(
            &mut img,
            x as i64 + 8,
            y as i64 + ch as i64 / 2 - 8,
            2,
            ink,
            &label,
        );
    }
    for (i, r) in rows.iter().enumerate() {
        let y = top + (rows.len() as u32 - 1 - i as u32) * ch + ch / 2 - 8;
        text::draw_text(&mut img, 8, y as i64, 2, [0, 0, 0], r);
    }
    for (j, c) in cols.iter().enumerate() {
        let x = left + j as u32 * cw + 8;
        text::draw_text(
            &mut img,
            x as i64,
            (top + ch * rows.len() as u32 + 6) as i64,
            2,
            [0, 0, 0],
            c,
        );
    }
    text::draw_text(&mut img, 8, (h - 28) as i64, 1, [0, 0, 0], &footer);
    if framed {
        // The legend of the frames: kiln bond's prediction (eqs. 3.2-3.3).
        let y = (h - 14) as i64;
        text::fill(&mut img, 8, y, 10, 10, PREDICTED_MIXED);
        text::draw_text(&mut img, 22, y, 1, [0, 0, 0], "predicted mixed (kiln bond)");
        let x = 22 + text::text_width("predicted mixed (kiln bond)", 1) as i64 + 14;
        text::fill(&mut img, x, y, 10, 10, PREDICTED_SEGREGATED);
        text::draw_text(&mut img, x + 14, y, 1, [0, 0, 0], "predicted segregated");
    }
    text::draw_text(&mut img, 8, 10, 2, [0, 0, 0], &title);
    img.save(path)
}

/// A summary's numbers as CSV columns: a nested block (the companion field's) as
/// `companion.<key>`, the units table left out (it is the same for every row).
fn flat_columns(
    summary: &serde_json::Map<String, serde_json::Value>,
) -> serde_json::Map<String, serde_json::Value> {
    let mut out = serde_json::Map::new();
    for (key, value) in summary {
        match value {
            _ if key == "units" => {}
            serde_json::Value::Object(inner) => {
                for (k, v) in inner {
                    out.insert(format!("{key}.{k}"), v.clone());
                }
            }
            v => {
                out.insert(key.clone(), v.clone());
            }
        }
    }
    out
}

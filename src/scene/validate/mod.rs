//! Validation of a scenario file into a [`Scene`]: units converted once, every range checked,
//! errors naming the file, the key and the allowed range. One file per part of the scene:
//! `materials.rs` (materials and species), `container.rs` (container and fill), `heat.rs`,
//! `images.rs` (image series), `time.rs` (the time step against its limits, the pair table).

mod container;
mod heat;
mod images;
mod materials;
mod output;
mod time;
mod walls;

use time::pair_table;

use std::path::{Path, PathBuf};

use glam::DVec3;

use super::file::SceneFile;
use super::overrides::Override;
use super::{Container, Heat, Material, Scene};

/// Why a scenario was refused.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scenario {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{path}: `{key}` = {value}: {reason}")]
    Invalid {
        path: PathBuf,
        key: String,
        value: String,
        reason: String,
    },
}

/// Reads and validates a scenario file.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_scene(&text, path)
}

/// Reads a scenario file, sets the keys given on the command line (`--set`), and validates
/// the result.
pub fn load_scene_with(path: &Path, overrides: &[Override]) -> Result<Scene, SceneError> {
    if overrides.is_empty() {
        return load_scene(path);
    }
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_owned(),
        source,
    })?;
    let text = super::overrides::apply(&text, overrides).map_err(|message| SceneError::Parse {
        path: path.to_owned(),
        message,
    })?;
    // Line numbers would point into the rewritten text, not the user's file: a file that
    // reads alone but not with the --sets is reported against the first --set that breaks it.
    match parse(&text, path, false) {
        Err(SceneError::Parse { .. }) => Err(blame_override(path, overrides)),
        other => other,
    }
}

/// The parse error of the first `--set` that turns the scenario at `path` unreadable, named
/// by that `--set` (the file alone is read first, so its own errors keep their lines).
fn blame_override(path: &Path, overrides: &[Override]) -> SceneError {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(source) => {
            return SceneError::Io {
                path: path.to_owned(),
                source,
            }
        }
    };
    if let Err(e) = parse(&text, path, true) {
        return e;
    }
    for k in 0..overrides.len() {
        let Ok(t) = super::overrides::apply(&text, &overrides[..=k]) else {
            continue;
        };
        if let Err(e) = toml::from_str::<SceneFile>(&t) {
            return SceneError::Parse {
                path: path.to_owned(),
                message: format!("--set {}: {}", overrides[k], e.message().trim()),
            };
        }
    }
    SceneError::Parse {
        path: path.to_owned(),
        message: "the --set arguments together make the scenario unreadable".into(),
    }
}

/// Parses and validates scenario text; `path` is used in messages and to resolve the output folder.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    parse(text, path, true)
}

fn parse(text: &str, path: &Path, locate_lines: bool) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| SceneError::Parse {
        path: path.to_owned(),
        message: if e.to_string().contains("unknown field `sweep`") {
            "this scenario has a [sweep] table: run its variants with `kiln sweep` (kiln run \
             takes a scenario without one)"
                .to_owned()
        } else {
            locate_lines
                .then(|| locate_unknown_key(text, &e.to_string()))
                .flatten()
                .unwrap_or_else(|| e.to_string())
        },
    })?;
    let mut scene = Checker {
        path,
        heated: None,
        diameter: 0.0,
    }
    .scene(file)?;
    scene.source = text.to_owned();
    Ok(scene)
}

/// An unknown key inside a tagged table (`[container]`) is reported by the TOML reader at the
/// table's header; this finds the key's own line, when exactly one line sets it.
fn locate_unknown_key(text: &str, message: &str) -> Option<String> {
    if message.contains("invalid type: ") {
        return locate_wrong_type(text, message);
    }
    let rest = message.split("unknown field `").nth(1)?;
    let key = &rest[..rest.find('`')?];
    let expected = rest.split_once(", expected ").map(|(_, e)| e.trim());
    let lines: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            l.trim_start()
                .strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
        .map(|(n, _)| n + 1)
        .collect();
    let [line] = lines[..] else { return None };
    Some(format!(
        "line {line}: unknown key `{key}`{}",
        expected
            .map(|e| format!("; expected {e}"))
            .unwrap_or_default()
    ))
}

/// A value of the wrong type inside a tagged table (`[container]`) is also reported at the
/// table's header, without its key: this finds the one line that assigns that value
/// (`rpm = "fast"` for `invalid type: string "fast", expected f64`) and names its key.
fn locate_wrong_type(text: &str, message: &str) -> Option<String> {
    let detail = message
        .lines()
        .rev()
        .find(|l| l.contains("invalid type: "))?
        .trim();
    let what = detail.split("invalid type: ").nth(1)?;
    let (found, expected) = what.split_once(", expected ")?;
    // The value as the file spells it: `string "fast"`, `floating point `5.5``, `integer `3``.
    let literal = if let Some(v) = found.strip_prefix("string ") {
        v.to_owned()
    } else {
        found.split('`').nth(1)?.to_owned()
    };
    let numeric = literal.parse::<f64>().ok();
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .filter_map(|(n, l)| {
            let l = l.split('#').next().unwrap_or("");
            let (key, value) = l.split_once('=')?;
            let value = value.trim();
            let same =
                value == literal || numeric.is_some_and(|x| value.parse::<f64>().ok() == Some(x));
            same.then(|| (n + 1, key.trim()))
        })
        .collect();
    let [(line, key)] = lines[..] else {
        return None;
    };
    Some(format!(
        "line {line}: `{key}` = {literal}: expected {}",
        expected.trim()
    ))
}

/// Gate speed of a hopper: its orifice opens within this many particle diameters per second.
const GATE_SPEED_D: f64 = 100.0;

/// The planar walls of a hopper (after the scene's own `[[wall]]`s): side walls at x = 0 and
/// x = width, the floor up to the orifice, the gate over the orifice (sliding out to +x from
/// `opens_at`), and a catch floor one height below that keeps what was discharged. The floor
/// and the gate span twice the periodic length (a rectangle must cover the period). Held at the
/// wall temperature in heated scenes that give one.
fn hopper_planes(container: &Container, d: f64, heat: Option<&Heat>) -> Vec<crate::scene::Plane> {
    let Container::Hopper {
        width,
        height,
        length,
        orifice,
        opens_at,
        wall_material,
    } = *container
    else {
        return Vec::new();
    };
    let temperature = heat.and_then(|h| h.wall_temperature);
    let wall = |name: &str, point: DVec3, normal: DVec3| crate::scene::Plane {
        name: name.to_owned(),
        point,
        normal,
        material: wall_material,
        rectangle: None,
        temperature,
        velocity: DVec3::ZERO,
        spin: None,
        moves: (0.0, f64::INFINITY),
    };
    let z = length / 2.0;
    let floor = width - orifice;
    let speed = GATE_SPEED_D * d;
    vec![
        wall("hopper left", DVec3::ZERO, DVec3::X),
        wall("hopper right", DVec3::new(width, 0.0, 0.0), -DVec3::X),
        crate::scene::Plane {
            rectangle: Some((DVec3::X, floor / 2.0, length)),
            ..wall("hopper floor", DVec3::new(floor / 2.0, 0.0, z), DVec3::Y)
        },
        crate::scene::Plane {
            rectangle: Some((DVec3::X, orifice / 2.0, length)),
            velocity: DVec3::new(speed, 0.0, 0.0),
            moves: (opens_at, opens_at + (orifice + d) / speed),
            ..wall(
                "hopper gate",
                DVec3::new(width - orifice / 2.0, 0.0, z),
                DVec3::Y,
            )
        },
        wall("catch floor", DVec3::new(0.0, -height, 0.0), DVec3::Y),
    ]
}

struct Checker<'a> {
    path: &'a Path,
    /// The scene's heat settings, once checked (image colourings depend on them).
    heated: Option<Heat>,
    /// Largest particle diameter [m], once known.
    diameter: f64,
}

impl Checker<'_> {
    fn bad(
        &self,
        key: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            path: self.path.to_owned(),
            key: key.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// Checks `lo < value < hi` (open bounds where `open`), naming the key on failure.
    fn range(
        &self,
        key: &str,
        value: f64,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<f64, SceneError> {
        if value.is_finite() && value > lo && value < hi {
            Ok(value)
        } else {
            Err(self.bad(key, number(value), format!("must be {what}")))
        }
    }

    fn material_index(
        &self,
        key: &str,
        name: &str,
        materials: &[Material],
    ) -> Result<usize, SceneError> {
        materials
            .iter()
            .position(|m| m.name == name)
            .ok_or_else(|| {
                let known: Vec<_> = materials.iter().map(|m| m.name.as_str()).collect();
                self.bad(
                    key,
                    format!("\"{name}\""),
                    format!("no such material; defined: {}", known.join(", ")),
                )
            })
    }

    fn scene(&mut self, f: SceneFile) -> Result<Scene, SceneError> {
        let materials = self.materials(&f)?;
        let mut species = self.species(&f, &materials)?;
        let total: f64 = species.iter().map(|s| s.share).sum();
        species.iter_mut().for_each(|s| s.share /= total);
        let d = 2.0 * species.iter().map(|s| s.radius).fold(0.0, f64::max);
        self.diameter = d;

        let container = self.container(&f.container, d, &materials)?;
        let fill = self.fill(&f.fill, &container, &species)?;
        let gravity = match f.gravity {
            Some(g) if g.iter().all(|c| c.is_finite()) => DVec3::from(g),
            Some(g) => {
                return Err(self.bad(
                    "gravity",
                    format!("{g:?}"),
                    "must be three finite numbers in m/s2",
                ))
            }
            None if matches!(container, Container::Collision { .. }) => DVec3::ZERO,
            None => DVec3::new(0.0, -9.81, 0.0),
        };
        let heat = match &f.heat {
            Some(h) => Some(self.heat(h, &materials, &species, &container)?),
            None => None,
        };
        self.heated = heat.clone();
        let default_wall = container.wall_material().unwrap_or(0);
        let mut planes = self.planes(
            &f.wall,
            &materials,
            default_wall,
            heat.is_some(),
            container.periodic_length().is_some(),
        )?;
        planes.extend(hopper_planes(&container, d, heat.as_ref()));
        let plane_materials: Vec<(usize, bool)> = planes
            .iter()
            .map(|p| (p.material, p.temperature.is_some()))
            .collect();
        let pairs = pair_table(&materials, &species, &container, heat.as_ref())
            .with_planes(&materials, &plane_materials);
        let time = self.time(&f, &pairs, &container, gravity)?;
        let end = time.total_steps as f64 * time.dt;
        if let Container::Hopper { opens_at, .. } = container {
            if opens_at >= end {
                return Err(self.bad(
                    "container.opens_at",
                    opens_at,
                    format!("the run ends at {end} s: the gate must open within it"),
                ));
            }
        }
        if let Some((k, p)) = planes
            .iter()
            .enumerate()
            .find(|(_, p)| p.moves() && p.moves.0 >= end)
        {
            return Err(self.bad(
                format!("wall[{k}].moves_from"),
                p.moves.0,
                format!("the run ends at {end} s: a wall must start moving within it"),
            ));
        }
        let output = match &f.output.folder {
            Some(folder) => PathBuf::from(folder),
            None => PathBuf::from("out").join(&f.name),
        };
        let images = f
            .output
            .image
            .iter()
            .enumerate()
            .map(|(k, im)| self.image_series(k, im, &time, &container))
            .collect::<Result<_, _>>()?;
        let vtk = self.vtk_series(&f.output, &time, &container)?;
        let checkpoints = self.checkpoints(&f.output, &time)?;
        let mixing_scale = self.mixing_scale(&f.output, d)?;
        Ok(Scene {
            name: f.name,
            materials,
            species,
            pairs,
            container,
            fill,
            gravity,
            heat,
            time,
            output,
            images,
            planes,
            vtk,
            checkpoints,
            mixing_scale,
            source: String::new(),
        })
    }
}

/// A number as a user would write it: 0.35, 4e9, 1e-30 (not 300 digits of 1e300).
fn number(value: f64) -> String {
    let a = value.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e6).contains(&a) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

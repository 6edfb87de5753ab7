//! Validation of a scenario file into a [`Scene`]: units converted once, every range checked,
//! errors naming the file, the key and the allowed range.

use std::path::{Path, PathBuf};

use glam::DVec3;

use super::file::{ContainerFile, DtFile, SceneFile};
use super::output::{ImageSeries, RenderOptions, MAX_IMAGE_SIDE};
use super::{Arrangement, Container, Fill, Heat, Material, Scene, Shape, Species, TimeControl};
use crate::laws::timestep::{neck_dt_limit, shortest_contact_time, thermal_dt_limit};
use crate::materials::{Conduction, PairTable};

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

/// Parses and validates scenario text; `path` is used in messages and to resolve the output folder.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let file: SceneFile = toml::from_str(text).map_err(|e| SceneError::Parse {
        path: path.to_owned(),
        message: e.to_string(),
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
            Err(self.bad(key, value, format!("must be {what}")))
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
        if f.material.is_empty() {
            return Err(self.bad("material", "[]", "at least one [[material]] is needed"));
        }
        let mut materials = Vec::new();
        for (i, m) in f.material.iter().enumerate() {
            let k = |field: &str| format!("material[{i}].{field}");
            materials.push(Material {
                name: m.name.clone(),
                young: self.range(
                    &k("young"),
                    m.young,
                    0.0,
                    f64::INFINITY,
                    "a positive modulus in Pa",
                )?,
                poisson: self.range(&k("poisson"), m.poisson, -1.0, 0.5, "in (-1, 0.5)")?,
                density: self.range(
                    &k("density"),
                    m.density,
                    0.0,
                    f64::INFINITY,
                    "a positive density in kg/m3",
                )?,
                friction: self.range(&k("friction"), m.friction, -1e-300, f64::INFINITY, ">= 0")?,
                yield_stress: match m.yield_stress {
                    Some(y) => Some(self.range(
                        &k("yield_stress"),
                        y,
                        0.0,
                        f64::INFINITY,
                        "a positive stress in Pa (omit it for an elastic material)",
                    )?),
                    None => None,
                },
                damping: match m.damping {
                    Some(c) => {
                        self.range(&k("damping"), c, -1e-300, f64::INFINITY, ">= 0 seconds")?
                    }
                    None => 0.0,
                },
                surface_energy: match m.surface_energy {
                    Some(g) => {
                        self.range(&k("surface_energy"), g, -1e-300, f64::INFINITY, ">= 0 J/m2")?
                    }
                    None => 0.0,
                },
                conductivity: match m.conductivity {
                    Some(c) => Some(self.range(
                        &k("conductivity"),
                        c,
                        0.0,
                        f64::INFINITY,
                        "a positive conductivity in W/(m K)",
                    )?),
                    None => None,
                },
                heat_capacity: match m.heat_capacity {
                    Some(c) => Some(self.range(
                        &k("heat_capacity"),
                        c,
                        0.0,
                        f64::INFINITY,
                        "a positive specific heat in J/(kg K)",
                    )?),
                    None => None,
                },
            });
        }
        if f.species.is_empty() {
            return Err(self.bad("species", "[]", "at least one [[species]] is needed"));
        }
        let mut species = Vec::new();
        for (i, s) in f.species.iter().enumerate() {
            let k = |field: &str| format!("species[{i}].{field}");
            species.push(Species {
                name: s.name.clone(),
                material: self.material_index(&k("material"), &s.material, &materials)?,
                radius: self.range(
                    &k("radius"),
                    s.radius,
                    0.0,
                    f64::INFINITY,
                    "a positive radius in m",
                )?,
                share: match s.share {
                    Some(v) => self.range(
                        &k("share"),
                        v,
                        0.0,
                        f64::INFINITY,
                        "a positive share of the bed volume",
                    )?,
                    None => 1.0,
                },
                initial_temperature: match (s.initial_temperature, &f.heat) {
                    (Some(t), Some(_)) => self.range(
                        &k("initial_temperature"),
                        t,
                        0.0,
                        f64::INFINITY,
                        "a positive absolute temperature in K",
                    )?,
                    (Some(t), None) => {
                        return Err(self.bad(
                            k("initial_temperature"),
                            t,
                            "only a scene with a [heat] table has temperatures",
                        ))
                    }
                    (None, Some(h)) => h.initial_temperature,
                    (None, None) => 0.0,
                },
            });
        }
        let total: f64 = species.iter().map(|s| s.share).sum();
        species.iter_mut().for_each(|s| s.share /= total);
        let d = 2.0 * species.iter().map(|s| s.radius).fold(0.0, f64::max);
        self.diameter = d;

        let container = self.container(&f.container, d, &materials)?;
        let fill = self.fill(&f.fill, &container)?;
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
        let pairs = pair_table(&materials, &species, &container, heat.as_ref());
        let time = self.time(&f, &pairs, &container, gravity)?;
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
            source: String::new(),
        })
    }

    fn heat(
        &self,
        h: &super::file::HeatFile,
        materials: &[Material],
        species: &[Species],
        container: &Container,
    ) -> Result<Heat, SceneError> {
        let initial_temperature = self.range(
            "heat.initial_temperature",
            h.initial_temperature,
            0.0,
            f64::INFINITY,
            "a positive absolute temperature in K",
        )?;
        let wall_temperature = match (h.wall_temperature, container) {
            (Some(t), Container::Collision { .. }) => {
                return Err(self.bad(
                    "heat.wall_temperature",
                    t,
                    "a collision rig has no walls to heat",
                ))
            }
            (Some(t), _) => Some(self.range(
                "heat.wall_temperature",
                t,
                0.0,
                f64::INFINITY,
                "a positive absolute temperature in K",
            )?),
            (None, _) => None,
        };
        let wall_conductance_ratio = self.range(
            "heat.wall_conductance_ratio",
            h.wall_conductance_ratio.unwrap_or(1.0),
            0.0,
            f64::INFINITY,
            "a positive ratio Hc_WP / Hc_PP",
        )?;
        // Every material in thermal contact needs both properties.
        let mut used: Vec<usize> = species.iter().map(|s| s.material).collect();
        if let (
            Container::Tumbler { wall_material, .. } | Container::Box { wall_material, .. },
            Some(_),
        ) = (container, wall_temperature)
        {
            used.push(*wall_material);
        }
        for &m in &used {
            let mat = &materials[m];
            for (field, value) in [
                ("conductivity", mat.conductivity),
                ("heat_capacity", mat.heat_capacity),
            ] {
                if value.is_none() {
                    return Err(self.bad(
                        format!("material[{m}].{field}"),
                        "(missing)",
                        format!(
                            "material \"{}\" is used in a heated scene and needs {field}",
                            mat.name
                        ),
                    ));
                }
            }
        }
        let profile_angles = h
            .profile_angles
            .clone()
            .unwrap_or_else(|| vec![30.0, 60.0, 90.0, 120.0, 150.0]);
        for &a in &profile_angles {
            self.range(
                "heat.profile_angles",
                a,
                0.0,
                180.0,
                "angles in (0, 180) degrees from the free surface into the bed",
            )?;
        }
        Ok(Heat {
            wall_temperature,
            wall_conductance_ratio,
            initial_temperature,
            profile_angles,
        })
    }

    fn image_series(
        &self,
        k: usize,
        im: &super::file::ImageFile,
        time: &TimeControl,
        container: &Container,
    ) -> Result<ImageSeries, SceneError> {
        let key = |field: &str| format!("output.image[{k}].{field}");
        let side = |field: &str, v: Option<u32>, default: u32| -> Result<u32, SceneError> {
            let v = v.unwrap_or(default);
            if (64..=MAX_IMAGE_SIDE).contains(&v) {
                Ok(v)
            } else {
                Err(self.bad(
                    key(field),
                    v,
                    format!("must be in 64..={MAX_IMAGE_SIDE} pixels"),
                ))
            }
        };
        let defaults = RenderOptions::default();
        let options = RenderOptions {
            width: side("width", im.width, defaults.width)?,
            height: side("height", im.height, defaults.height)?,
            coloring: match &im.color {
                Some(c) => c
                    .parse()
                    .map_err(|e: String| self.bad(key("color"), format!("\"{c}\""), e))?,
                None => defaults.coloring,
            },
            view: match &im.view {
                Some(v) => v
                    .parse()
                    .map_err(|e: String| self.bad(key("view"), format!("\"{v}\""), e))?,
                None => defaults.view,
            },
            show_walls: im.show_walls.unwrap_or(true),
            slice_thickness: match im.slice_d {
                Some(s) => Some(
                    self.range(
                        &key("slice_d"),
                        s,
                        0.0,
                        1e6,
                        "a positive thickness in particle diameters",
                    )? * self.diameter,
                ),
                None => None,
            },
            field_map: im.field_map.unwrap_or(false),
        };
        if options.field_map && options.view != super::output::View::Axial {
            return Err(self.bad(
                key("field_map"),
                "true",
                "field maps are cross-sections: use view = \"axial\"",
            ));
        }
        let dt = time.dt;
        let end = time.total_steps;
        let every_steps = |every: f64, what: &str| -> Result<Vec<u64>, SceneError> {
            let n = (every / dt).round() as u64;
            if !(every.is_finite() && n >= 1) {
                return Err(self.bad(
                    key(what),
                    every,
                    "must be a positive interval of at least one time step",
                ));
            }
            Ok((1..=end / n).map(|m| m * n).collect())
        };
        if options.coloring == super::output::Coloring::Temperature && self.heated.is_none() {
            return Err(self.bad(
                key("color"),
                "\"temperature\"",
                "the scene has no [heat] table, so no temperatures",
            ));
        }
        let steps = match (im.every, im.every_revolutions, &im.at) {
            (Some(e), None, None) => every_steps(e, "every")?,
            (None, Some(r), None) => match container {
                Container::Tumbler { omega, .. } if *omega > 0.0 => {
                    // Revolutions count from the end of settling.
                    let per = r * std::f64::consts::TAU / omega;
                    let n = (per / dt).round().max(1.0) as u64;
                    (1..)
                        .map(|m| time.settle_steps + m * n)
                        .take_while(|&s| s <= end)
                        .collect()
                }
                _ => {
                    return Err(self.bad(
                        key("every_revolutions"),
                        r,
                        "only a rotating tumbler counts revolutions; use `every` [s]",
                    ))
                }
            },
            (None, None, Some(at)) => {
                let mut steps = Vec::new();
                for &t in at {
                    let s = (t / dt).round();
                    if !(t.is_finite() && t >= 0.0) || s as u64 > end {
                        return Err(self.bad(
                            key("at"),
                            t,
                            format!(
                                "snapshot times must lie within the run, 0..={:.6} s",
                                end as f64 * dt
                            ),
                        ));
                    }
                    steps.push(s as u64);
                }
                steps.sort_unstable();
                steps.dedup();
                steps
            }
            _ => {
                return Err(self.bad(
                    key("every"),
                    "(schedule)",
                    "give exactly one of every [s], every_revolutions or at = [times in s]",
                ))
            }
        };
        Ok(ImageSeries {
            name: im.name.clone().unwrap_or_else(|| format!("image{k}")),
            steps,
            options,
        })
    }

    fn container(
        &self,
        c: &ContainerFile,
        d: f64,
        materials: &[Material],
    ) -> Result<Container, SceneError> {
        let wall = |key: &str, name: &Option<String>| match name {
            Some(n) => self.material_index(key, n, materials),
            None => Ok(0),
        };
        Ok(match c {
            ContainerFile::Tumbler {
                shape,
                diameter_d,
                aspect,
                length_d,
                rpm,
                wall_material,
            } => {
                let shape = match (shape.as_str(), aspect) {
                    ("circle", None) => Shape::Circle,
                    ("square", None) => Shape::Square,
                    ("ellipse", Some(a)) => Shape::Ellipse {
                        aspect: self.range(
                            "container.aspect",
                            *a,
                            0.0,
                            1.0 + 1e-12,
                            "in (0, 1]",
                        )?,
                    },
                    ("ellipse", None) => {
                        return Err(self.bad(
                            "container.aspect",
                            "(missing)",
                            "an ellipse needs aspect = minor/major axis ratio in (0, 1]",
                        ))
                    }
                    ("circle" | "square", Some(a)) => {
                        return Err(self.bad(
                            "container.aspect",
                            a,
                            "only an ellipse takes an aspect ratio",
                        ))
                    }
                    (other, _) => {
                        return Err(self.bad(
                            "container.shape",
                            format!("\"{other}\""),
                            "must be one of circle, square, ellipse",
                        ))
                    }
                };
                Container::Tumbler {
                    shape,
                    diameter: d * self.range(
                        "container.diameter_d",
                        *diameter_d,
                        4.0,
                        1e5,
                        "in particle diameters, > 4",
                    )?,
                    length: d * self.range(
                        "container.length_d",
                        *length_d,
                        2.999,
                        1e5,
                        "in particle diameters, >= 3 (the periodic axis needs 3 cells)",
                    )?,
                    omega: self.range("container.rpm", *rpm, -1e-300, 1e4, "in rpm, >= 0")?
                        * std::f64::consts::TAU
                        / 60.0,
                    wall_material: wall("container.wall_material", wall_material)?,
                }
            }
            ContainerFile::Box {
                width_d,
                height_d,
                length_d,
                wall_material,
            } => Container::Box {
                width: d * self.range(
                    "container.width_d",
                    *width_d,
                    1.0,
                    1e5,
                    "in particle diameters, > 1",
                )?,
                height: d * self.range(
                    "container.height_d",
                    *height_d,
                    1.0,
                    1e5,
                    "in particle diameters, > 1",
                )?,
                length: d * self.range(
                    "container.length_d",
                    *length_d,
                    2.999,
                    1e5,
                    "in particle diameters, >= 3",
                )?,
                wall_material: wall("container.wall_material", wall_material)?,
            },
            ContainerFile::Collision {
                speed,
                angle_deg,
                gap,
            } => Container::Collision {
                speed: self.range(
                    "container.speed",
                    *speed,
                    0.0,
                    1e4,
                    "a positive speed in m/s",
                )?,
                angle: self
                    .range(
                        "container.angle_deg",
                        angle_deg.unwrap_or(0.0),
                        -1e-9,
                        90.0,
                        "in [0, 90) degrees",
                    )?
                    .to_radians(),
                gap: self.range(
                    "container.gap",
                    gap.unwrap_or(0.01),
                    0.0,
                    10.0,
                    "in (0, 10) radii",
                )? * d
                    / 2.0,
            },
        })
    }

    fn fill(&self, f: &super::file::FillFile, container: &Container) -> Result<Fill, SceneError> {
        let needs_level = !matches!(container, Container::Collision { .. });
        let level = match (f.level, needs_level) {
            (Some(l), true) => self.range("fill.level", l, 0.0, 1.0, "in (0, 1)")?,
            (None, true) => {
                return Err(self.bad(
                    "fill.level",
                    "(missing)",
                    "a fill level in (0, 1) is needed for this container",
                ))
            }
            (_, false) => 0.0,
        };
        let arrangement = match f.arrangement.as_deref().unwrap_or("mixed") {
            "mixed" => Arrangement::Mixed,
            "left_right" => Arrangement::LeftRight,
            "core_periphery" => Arrangement::CorePeriphery,
            "bottom_top" => Arrangement::BottomTop,
            other => {
                return Err(self.bad(
                    "fill.arrangement",
                    format!("\"{other}\""),
                    "must be one of mixed, left_right, core_periphery, bottom_top",
                ))
            }
        };
        Ok(Fill {
            level,
            arrangement,
            packing: self.range(
                "fill.packing",
                f.packing.unwrap_or(0.6),
                0.0,
                0.74,
                "a solid fraction in (0, 0.74)",
            )?,
            jitter: self.range(
                "fill.jitter",
                f.jitter.unwrap_or(0.01),
                -1e-300,
                0.05,
                "in [0, 0.05) diameters (larger jitter makes initial overlaps)",
            )?,
            seed: f.seed.unwrap_or(1),
        })
    }

    fn time(
        &self,
        f: &SceneFile,
        pairs: &PairTable,
        container: &Container,
        g: DVec3,
    ) -> Result<TimeControl, SceneError> {
        let t = &f.time;
        // Characteristic impact speed: the rig's, or a fall across the container, or the wall's.
        let v = match *container {
            Container::Collision { speed, .. } => speed,
            Container::Tumbler {
                diameter, omega, ..
            } => (2.0 * g.length() * diameter)
                .sqrt()
                .max(omega * diameter / 2.0),
            Container::Box { height, .. } => (2.0 * g.length() * height).sqrt(),
        }
        .max(0.01);
        let contact_time = shortest_contact_time(pairs, v);
        let dt_limit = contact_time / 10.0;
        let thermal_dt_limit = self.heated.as_ref().map(|_| thermal_dt_limit(pairs, v));
        let neck_dt_limit = neck_dt_limit(pairs, v);
        let dt = match &t.dt {
            DtFile::Seconds(s) => self.range(
                "time.dt",
                *s,
                0.0,
                f64::INFINITY,
                "a positive time step in s, or \"auto\"",
            )?,
            DtFile::Keyword(k) if k == "auto" => {
                contact_time
                    * self.range(
                        "time.dt_fraction",
                        t.dt_fraction.unwrap_or(0.05),
                        0.0,
                        0.1 + 1e-12,
                        "in (0, 0.1] of the Hertz contact time",
                    )?
            }
            DtFile::Keyword(k) => {
                return Err(self.bad(
                    "time.dt",
                    format!("\"{k}\""),
                    "must be a time step in s or \"auto\"",
                ))
            }
        };
        let settle = self.range(
            "time.settle",
            t.settle.unwrap_or(0.0),
            -1e-300,
            f64::INFINITY,
            ">= 0 s",
        )?;
        let run = match (t.duration, t.revolutions, container) {
            (Some(d), None, _) => self.range("time.duration", d, 0.0, f64::INFINITY, "> 0 s")?,
            (None, Some(r), Container::Tumbler { omega, .. }) if *omega > 0.0 => {
                self.range("time.revolutions", r, 0.0, f64::INFINITY, "> 0")?
                    * std::f64::consts::TAU
                    / omega
            }
            (None, Some(r), _) => {
                return Err(self.bad(
                    "time.revolutions",
                    r,
                    "only a rotating tumbler counts revolutions; give time.duration",
                ))
            }
            (Some(_), Some(_), _) => {
                return Err(self.bad(
                    "time.duration",
                    "(with time.revolutions)",
                    "give one of duration or revolutions",
                ))
            }
            (None, None, _) => {
                return Err(self.bad(
                    "time.duration",
                    "(missing)",
                    "give time.duration [s] or time.revolutions",
                ))
            }
        };
        let stats = self.range(
            "time.stats_interval",
            t.stats_interval,
            0.0,
            f64::INFINITY,
            "> 0 s",
        )?;
        let steps = |s: f64| (s / dt).round() as u64;
        Ok(TimeControl {
            dt,
            dt_limit,
            thermal_dt_limit,
            neck_dt_limit,
            settle_steps: steps(settle),
            total_steps: steps(settle + run).max(1),
            stats_every: steps(stats).max(1),
        })
    }
}

/// The scene's pair table: its species against each other and against the container's wall
/// material, with the heat settings' wall rule.
fn pair_table(
    materials: &[Material],
    species: &[Species],
    container: &Container,
    heat: Option<&Heat>,
) -> PairTable {
    let wall = match container {
        Container::Tumbler { wall_material, .. } | Container::Box { wall_material, .. } => {
            Some(*wall_material)
        }
        Container::Collision { .. } => None,
    };
    let conduction = match heat {
        None => Conduction::None,
        Some(Heat {
            wall_temperature: None,
            ..
        }) => Conduction::InsulatedWalls,
        Some(h) => Conduction::Walls {
            ratio: h.wall_conductance_ratio,
        },
    };
    let bodies: Vec<(usize, f64)> = species.iter().map(|s| (s.material, s.radius)).collect();
    PairTable::new(materials, &bodies, wall, conduction)
}

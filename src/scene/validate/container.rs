//! `[container]` and `[fill]`.

use super::{Checker, SceneError};
use crate::scene::file::ContainerFile;
use crate::scene::{Arrangement, Container, Fill, Material, Shape};

impl Checker<'_> {
    pub(super) fn container(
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
                        "in particle diameters, in (4, 100000)",
                    )?,
                    length: d * self.range(
                        "container.length_d",
                        *length_d,
                        2.999,
                        1e5,
                        "in particle diameters, in [3, 100000) (the periodic axis needs 3 cells)",
                    )?,
                    omega: self.range(
                        "container.rpm",
                        *rpm,
                        -1e-300,
                        1e4,
                        "in rpm, in [0, 10000)",
                    )? * std::f64::consts::TAU
                        / 60.0,
                    wall_material: wall("container.wall_material", wall_material)?,
                }
            }
            ContainerFile::Hopper {
                width_d,
                height_d,
                length_d,
                orifice_d,
                opens_at,
                wall_material,
            } => {
                let diameters = |key: &str, v: f64, lo: f64| {
                    self.range(
                        key,
                        v,
                        lo,
                        1e5,
                        &format!("in particle diameters, in ({lo}, 100000)"),
                    )
                };
                let width = diameters("container.width_d", *width_d, 2.0)?;
                let orifice = diameters("container.orifice_d", *orifice_d, 1.0)?;
                if orifice >= width {
                    return Err(self.bad(
                        "container.orifice_d",
                        orifice_d,
                        format!(
                            "the orifice must be narrower than the hopper ({width_d} diameters)"
                        ),
                    ));
                }
                Container::Hopper {
                    width: d * width,
                    height: d * diameters("container.height_d", *height_d, 2.0)?,
                    length: d * self.range(
                        "container.length_d",
                        *length_d,
                        2.999,
                        1e5,
                        "in particle diameters, in [3, 100000) (the periodic axis needs 3 cells)",
                    )?,
                    orifice: d * orifice,
                    opens_at: self.range(
                        "container.opens_at",
                        *opens_at,
                        -1e-300,
                        1e9,
                        "a time >= 0 in s",
                    )?,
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
                    "in particle diameters, in (1, 100000)",
                )?,
                height: d * self.range(
                    "container.height_d",
                    *height_d,
                    1.0,
                    1e5,
                    "in particle diameters, in (1, 100000)",
                )?,
                length: d * self.range(
                    "container.length_d",
                    *length_d,
                    2.999,
                    1e5,
                    "in particle diameters, in [3, 100000)",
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

    pub(super) fn fill(
        &self,
        f: &crate::scene::file::FillFile,
        container: &Container,
        species: &[crate::scene::Species],
    ) -> Result<Fill, SceneError> {
        let mut types = Vec::new();
        for (k, name) in f.types.iter().flatten().enumerate() {
            let Some(s) = species.iter().position(|s| &s.name == name) else {
                let known: Vec<&str> = species.iter().map(|s| s.name.as_str()).collect();
                return Err(self.bad(
                    format!("fill.types[{k}]"),
                    format!("\"{name}\""),
                    format!("no such species; defined: {}", known.join(", ")),
                ));
            };
            types.push(s as u32);
        }
        let lammps = f.file.as_deref().is_some_and(|n| {
            let n = n.to_ascii_lowercase();
            n.ends_with(".data") || n.ends_with(".dump")
        });
        if f.types.is_some() && !lammps {
            return Err(self.bad(
                "fill.types",
                format!("{:?}", f.types.as_deref().unwrap_or_default()),
                "maps the atom types of a LAMMPS/LIGGGHTS fill.file (.data or .dump); there is none",
            ));
        }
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
            random: match f.placement.as_deref() {
                None | Some("lattice") => false,
                Some("random") if f.jitter.is_some() => {
                    return Err(self.bad(
                        "fill.jitter",
                        f.jitter.unwrap_or(0.0),
                        "jitter shakes lattice sites: leave it out with placement = \"random\"",
                    ))
                }
                Some("random") if !matches!(f.arrangement.as_deref(), None | Some("mixed")) => {
                    return Err(self.bad(
                        "fill.arrangement",
                        format!("\"{}\"", f.arrangement.as_deref().unwrap_or("")),
                        "random placement is a mixed start; segregated starts use placement = \"lattice\"",
                    ))
                }
                Some("random") => true,
                Some(other) => {
                    return Err(self.bad(
                        "fill.placement",
                        format!("\"{other}\""),
                        "must be \"lattice\" or \"random\"",
                    ))
                }
            },
            file: match &f.file {
                Some(name) => {
                    if f.arrangement.is_some() || f.jitter.is_some() || f.placement.is_some() {
                        return Err(self.bad(
                            "fill.file",
                            format!("\"{name}\""),
                            "a packing file places the particles itself: leave out fill.arrangement, fill.placement and fill.jitter",
                        ));
                    }
                    let path = self
                        .path
                        .parent()
                        .unwrap_or(std::path::Path::new(""))
                        .join(name);
                    if !path.is_file() {
                        return Err(self.bad(
                            "fill.file",
                            format!("\"{name}\""),
                            format!("no such file ({})", path.display()),
                        ));
                    }
                    Some(path)
                }
                None => None,
            },
            types,
        })
    }
}

//! `[[wall]]`: rigid planar walls.

use glam::DVec3;

use super::{Checker, SceneError};
use crate::scene::file::WallFile;
use crate::scene::{Material, Plane};

/// Largest number of planar walls (each costs every particle a history slot).
pub const MAX_PLANES: usize = 16;

impl Checker<'_> {
    pub(super) fn planes(
        &self,
        walls: &[WallFile],
        materials: &[Material],
        default_material: usize,
        heated: bool,
        periodic_z: bool,
    ) -> Result<Vec<Plane>, SceneError> {
        if walls.len() > MAX_PLANES {
            return Err(self.bad(
                "wall",
                format!("{} walls", walls.len()),
                format!("at most {MAX_PLANES} planar walls"),
            ));
        }
        walls
            .iter()
            .enumerate()
            .map(|(k, w)| {
                let plane = self.plane(k, w, materials, default_material, heated)?;
                // A wall across the periodic axis would meet its own images.
                let tilts = plane
                    .spin
                    .is_some_and(|(a, _, _)| a.x.abs() > 1e-9 || a.y.abs() > 1e-9);
                if periodic_z && (plane.normal.z.abs() > 1e-9 || plane.velocity.z != 0.0 || tilts)
                {
                    return Err(self.bad(
                        format!("wall[{k}].normal"),
                        format!("{:?}", w.normal),
                        "z is periodic in this container: a wall must stay parallel to z (normal and velocity with z = 0, spin about z)",
                    ));
                }
                Ok(plane)
            })
            .collect()
    }

    fn plane(
        &self,
        k: usize,
        w: &WallFile,
        materials: &[Material],
        default_material: usize,
        heated: bool,
    ) -> Result<Plane, SceneError> {
        let key = |field: &str| format!("wall[{k}].{field}");
        let vector = |field: &str, v: [f64; 3]| -> Result<DVec3, SceneError> {
            let d = DVec3::from(v);
            if d.is_finite() {
                Ok(d)
            } else {
                Err(self.bad(key(field), format!("{v:?}"), "must be three finite numbers"))
            }
        };
        let unit = |field: &str, v: [f64; 3]| -> Result<DVec3, SceneError> {
            let d = vector(field, v)?;
            d.try_normalize()
                .filter(|_| d.length() > 1e-12)
                .ok_or_else(|| {
                    self.bad(key(field), format!("{v:?}"), "must be a non-zero direction")
                })
        };
        let point = vector("point", w.point)?;
        let normal = unit("normal", w.normal)?;
        let material = match &w.material {
            Some(name) => self.material_index(&key("material"), name, materials)?,
            None => default_material,
        };
        let rectangle =
            match (w.size, w.axis) {
                (None, None) => None,
                (Some(size), Some(axis)) => {
                    let u = unit("axis", axis)?;
                    if u.dot(normal).abs() > 1e-6 {
                        return Err(self.bad(
                            key("axis"),
                            format!("{axis:?}"),
                            "must lie in the plane (perpendicular to the normal)",
                        ));
                    }
                    let side = |i: usize| {
                        self.range(&key("size"), size[i], 0.0, 1e6, "two positive lengths in m")
                    };
                    Some((
                        (u - normal * u.dot(normal)).normalize(),
                        side(0)? / 2.0,
                        side(1)? / 2.0,
                    ))
                }
                (Some(_), None) => {
                    return Err(self.bad(
                        key("axis"),
                        "(missing)",
                        "a rectangle (size) needs the in-plane direction of its first side",
                    ))
                }
                (None, Some(_)) => return Err(self.bad(
                    key("size"),
                    "(missing)",
                    "axis orients a rectangle: give its size too, or neither for an infinite plane",
                )),
            };
        let temperature = match (w.temperature, heated) {
            (Some(t), true) => {
                Some(self.range(&key("temperature"), t, 0.0, 1e5, "a temperature in K")?)
            }
            (Some(t), false) => {
                return Err(self.bad(key("temperature"), t, "the scene has no [heat] table"))
            }
            (None, _) => None,
        };
        if heated && temperature.is_some() && materials[material].conductivity.is_none() {
            return Err(self.bad(
                key("material"),
                format!("\"{}\"", materials[material].name),
                "a wall held at a temperature conducts: its material needs conductivity",
            ));
        }
        let velocity = match w.velocity {
            Some(v) => vector("velocity", v)?,
            None => DVec3::ZERO,
        };
        let spin = match (w.spin_axis, w.spin_rpm) {
            (None, None) if w.spin_centre.is_none() => None,
            (Some(axis), Some(rpm)) => {
                if w.velocity.is_some() {
                    return Err(self.bad(
                        key("spin_axis"),
                        format!("{axis:?}"),
                        "a wall either translates (velocity) or turns (spin_axis, spin_rpm), not both",
                    ));
                }
                let rate = self.range(&key("spin_rpm"), rpm, -1e4, 1e4, "a rate in rpm")?;
                let centre = match w.spin_centre {
                    Some(c) => vector("spin_centre", c)?,
                    None => point,
                };
                Some((
                    unit("spin_axis", axis)?,
                    centre,
                    rate * std::f64::consts::TAU / 60.0,
                ))
            }
            _ => {
                return Err(self.bad(
                    key("spin_axis"),
                    "(incomplete)",
                    "a turning wall needs spin_axis and spin_rpm (spin_centre defaults to point)",
                ))
            }
        };
        let from = w.moves_from.unwrap_or(0.0);
        let until = w.moves_until.unwrap_or(f64::INFINITY);
        if !(from.is_finite() && from >= 0.0) {
            return Err(self.bad(key("moves_from"), from, "must be a time >= 0 in s"));
        }
        if until.is_nan() || until <= from {
            return Err(self.bad(key("moves_until"), until, "must be after moves_from"));
        }
        Ok(Plane {
            name: w.name.clone().unwrap_or_else(|| format!("wall{k}")),
            point,
            normal,
            material,
            rectangle,
            temperature,
            velocity,
            spin,
            moves: (from, until),
        })
    }
}

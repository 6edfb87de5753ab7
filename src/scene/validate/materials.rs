//! `[[material]]` and `[[species]]` tables.

use super::{Checker, SceneError};
use crate::scene::file::SceneFile;
use crate::scene::{Material, Species};

impl Checker<'_> {
    /// Every material, each property in range.
    pub(super) fn materials(&self, f: &SceneFile) -> Result<Vec<Material>, SceneError> {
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
        Ok(materials)
    }

    /// Every species, with its material found by name; shares not yet normalised.
    pub(super) fn species(
        &self,
        f: &SceneFile,
        materials: &[Material],
    ) -> Result<Vec<Species>, SceneError> {
        if f.species.is_empty() {
            return Err(self.bad("species", "[]", "at least one [[species]] is needed"));
        }
        let mut species = Vec::new();
        for (i, s) in f.species.iter().enumerate() {
            let k = |field: &str| format!("species[{i}].{field}");
            species.push(Species {
                name: s.name.clone(),
                material: self.material_index(&k("material"), &s.material, materials)?,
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
        self.area_shares(f, &mut species)?;
        Ok(species)
    }

    /// Shares by cross-section area (`area_share`) turned into volume shares: a species'
    /// area goes as N r², its volume as N r³, so its volume share goes as area share × r.
    fn area_shares(&self, f: &SceneFile, species: &mut [Species]) -> Result<(), SceneError> {
        let given: Vec<(usize, f64)> = f
            .species
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.area_share.map(|a| (i, a)))
            .collect();
        if given.is_empty() {
            return Ok(());
        }
        if let Some(i) = f.species.iter().position(|s| s.share.is_some()) {
            return Err(self.bad(
                format!("species[{i}].share"),
                f.species[i].share.unwrap_or_default(),
                "shares are given by area (area_share) in this scene; give every species an \
                 area_share, or use share (by volume) throughout",
            ));
        }
        let mut total = 0.0;
        for &(i, a) in &given {
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(self.bad(
                    format!("species[{i}].area_share"),
                    a,
                    "a share of the particle area in [0, 1]",
                ));
            }
            total += a;
        }
        let missing = species.len() - given.len();
        let rest = 1.0 - total;
        let bad_sum = |why: &str| {
            self.bad(
                format!("species[{}].area_share", given[given.len() - 1].0),
                format!("{total} in all"),
                why.to_owned(),
            )
        };
        if rest < -1e-9 {
            return Err(bad_sum("the area shares add up to more than 1"));
        }
        if missing == 0 && rest.abs() > 1e-6 {
            return Err(bad_sum(
                "the area shares must add up to 1 (or leave a species without one to take the rest)",
            ));
        }
        let fallback = rest.max(0.0) / missing.max(1) as f64;
        for (i, s) in species.iter_mut().enumerate() {
            let area = f.species[i].area_share.unwrap_or(fallback);
            s.share = area * s.radius;
        }
        Ok(())
    }
}

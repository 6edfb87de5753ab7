//! `[[material]]` and `[[species]]` tables.

use super::{Checker, SceneError};
use crate::materials::{FaceSurface, JanusFaces};
use crate::scene::file::{FaceFile, JanusFile, SceneFile};
use crate::scene::{JanusSpecies, Material, Species};

/// Upper bounds of material properties: beyond each no real material goes (with the
/// dissertation's scaled-up adhesion included), and a value past it is a typo or a unit slip.
/// Density, conductivity and heat capacity have none: a bead a billion times too heavy (held
/// still) or too conductive is a test rig's honest trick.
/// Young's modulus: diamond is 1.2e12 Pa.
const MAX_YOUNG: f64 = 1e13;
/// Friction coefficients: measured pairs stay below about 1.5.
const MAX_FRICTION: f64 = 10.0;
/// Surface energy: metals about 1 J/m2; chapter 3's beads scaled to 4 mm use up to 1.5, and
/// 1e4 is a granular Bond number of about 1e7 for them.
const MAX_SURFACE_ENERGY: f64 = 1e4;
/// Contact damping time: contacts last micro- to milliseconds; a second damps nothing real.
const MAX_DAMPING: f64 = 1.0;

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
                    MAX_YOUNG * (1.0 + 1e-12),
                    "a positive modulus in Pa, at most 1e13 (diamond: 1.2e12)",
                )?,
                poisson: self.range(&k("poisson"), m.poisson, -1.0, 0.5, "in (-1, 0.5)")?,
                density: self.range(
                    &k("density"),
                    m.density,
                    0.0,
                    f64::INFINITY,
                    "a positive density in kg/m3",
                )?,
                friction: self.range(
                    &k("friction"),
                    m.friction,
                    -1e-300,
                    MAX_FRICTION * (1.0 + 1e-12),
                    ">= 0 and at most 10 (measured pairs stay below about 1.5)",
                )?,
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
                        self.range(
                            &k("damping"),
                            c,
                            -1e-300,
                            MAX_DAMPING * (1.0 + 1e-12),
                            ">= 0 and at most 1 s (a damping time; contacts last micro- to milliseconds)",
                        )?
                    }
                    None => 0.0,
                },
                surface_energy: match m.surface_energy {
                    Some(g) => {
                        self.range(
                            &k("surface_energy"),
                            g,
                            -1e-300,
                            MAX_SURFACE_ENERGY * (1.0 + 1e-12),
                            ">= 0 and at most 1e4 J/m2 (metals: about 1)",
                        )?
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
            let material = self.material_index(&k("material"), &s.material, materials)?;
            species.push(Species {
                name: s.name.clone(),
                material,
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
                        1e9,
                        "a positive share of the bed volume (shares are normalised: their ratios count), below 1e9",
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
                janus: match &s.janus {
                    Some(j) => Some(self.janus(&k("janus"), j, &materials[material])?),
                    None => None,
                },
            });
        }
        self.janus_scene(f, &species, materials)?;
        self.area_shares(f, &mut species)?;
        Ok(species)
    }

    /// `[species.janus]`: both faces with their surface energies, an optional face direction.
    fn janus(
        &self,
        key: &str,
        j: &JanusFile,
        material: &Material,
    ) -> Result<JanusSpecies, SceneError> {
        let face = |name: &str, f: &Option<FaceFile>| -> Result<FaceSurface, SceneError> {
            let k = format!("{key}.{name}");
            let Some(f) = f else {
                return Err(self.bad(
                    &k,
                    "missing",
                    format!("a Janus species needs both faces: add {name} = {{ surface_energy = ... }} (J/m2)"),
                ));
            };
            let Some(g) = f.surface_energy else {
                return Err(self.bad(
                    format!("{k}.surface_energy"),
                    "missing",
                    "each Janus face needs its surface energy in J/m2 (>= 0)",
                ));
            };
            Ok(FaceSurface {
                surface_energy: self.range(
                    &format!("{k}.surface_energy"),
                    g,
                    -1e-300,
                    MAX_SURFACE_ENERGY * (1.0 + 1e-12),
                    ">= 0 and at most 1e4 J/m2 (metals: about 1)",
                )?,
                friction: match f.friction {
                    Some(mu) => self.range(
                        &format!("{k}.friction"),
                        mu,
                        -1e-300,
                        MAX_FRICTION * (1.0 + 1e-12),
                        ">= 0 and at most 10 (measured pairs stay below about 1.5)",
                    )?,
                    None => material.friction,
                },
            })
        };
        let faces = JanusFaces {
            a: face("face_a", &j.face_a)?,
            b: face("face_b", &j.face_b)?,
        };
        let axis = match j.axis {
            None => None,
            Some(a) => {
                let v = glam::DVec3::from(a);
                if !(v.is_finite() && v.length() > 0.0) {
                    return Err(self.bad(
                        format!("{key}.axis"),
                        format!("{a:?}"),
                        "a non-zero direction [x, y, z] for face A (omit it for random orientations)",
                    ));
                }
                Some(v.normalize())
            }
        };
        Ok(JanusSpecies { faces, axis })
    }

    /// A scene with Janus species: its faces differ by adhesion, so something must adhere, and
    /// the shares given are fractions of the bed (the reference's Janus fractions), so they
    /// must add up to one.
    fn janus_scene(
        &self,
        f: &SceneFile,
        species: &[Species],
        materials: &[Material],
    ) -> Result<(), SceneError> {
        let Some(first) = species.iter().position(|s| s.janus.is_some()) else {
            return Ok(());
        };
        let adheres = species.iter().any(|s| match &s.janus {
            Some(j) => j.faces.a.surface_energy > 0.0 || j.faces.b.surface_energy > 0.0,
            None => materials[s.material].surface_energy > 0.0,
        });
        if !adheres {
            return Err(self.bad(
                format!("species[{first}].janus"),
                "no surface energy anywhere",
                "Janus faces act through adhesion, and nothing in this scene adheres: give the \
                 faces (or the other species' materials) a surface_energy > 0",
            ));
        }
        if f.species.iter().any(|s| s.share.is_some()) {
            if let Some(i) = f.species.iter().position(|s| s.share.is_none()) {
                return Err(self.bad(
                    format!("species[{i}].share"),
                    "missing",
                    "with a Janus species, give every species its share of the bed (they must add up to 1)",
                ));
            }
            let total: f64 = f.species.iter().filter_map(|s| s.share).sum();
            if (total - 1.0).abs() > 1e-6 {
                return Err(self.bad(
                    format!("species[{}].share", f.species.len() - 1),
                    format!("{total} in all"),
                    "with a Janus species the shares are fractions of the bed and must add up to 1",
                ));
            }
        }
        Ok(())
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

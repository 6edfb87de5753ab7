//! The pair table: one [`Pair`] per pair of faces, with the wall rules.
//!
//! A face is a surface a contact can touch. Every body type (species, then the wall) has one,
//! numbered as the body type itself; a Janus species has a second, its face B, numbered after
//! the last body type. A contact reads the pair of the two faces it touches, so plain scenes
//! index the table by body type exactly as before, and a Janus species' face A is its body
//! type's own entry.

use super::{sphere_mass, Material, Pair};

/// One hemisphere of a Janus particle: A around its body z axis, B opposite.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Face {
    #[default]
    A,
    B,
}

impl Face {
    /// The face whose hemisphere holds the direction `toward` (in the body's frame, through its
    /// axis: A when the direction leans towards the axis, the equator counted as A).
    pub fn toward(axis_dot_direction: f64) -> Face {
        if axis_dot_direction >= 0.0 {
            Face::A
        } else {
            Face::B
        }
    }
}

/// What a face of a Janus species has of its own: its surface energy and friction (the bulk —
/// moduli, density, heat — is the species' material).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceSurface {
    /// Surface energy Γ [J/m²].
    pub surface_energy: f64,
    /// Friction coefficient μ [-].
    pub friction: f64,
}

/// The two faces of a Janus species.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JanusFaces {
    pub a: FaceSurface,
    pub b: FaceSurface,
}

/// A kind of body that takes part in contacts: a species, or the wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyType {
    /// Index of its material.
    pub material: usize,
    /// Radius of its particles [m] (wall particles: the largest species' radius).
    pub radius: f64,
    /// Mass of one particle [kg]; infinite for the immovable wall.
    pub mass: f64,
    /// Heat capacity ρcV of one particle [J/K]; `None` without heat and for the wall (held at
    /// its temperature).
    pub heat_capacity: Option<f64>,
}

/// How a scene conducts heat, as far as the pair constants see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Conduction {
    /// No heat at all: every conductance is zero.
    None,
    /// Particles conduct; walls are insulated.
    InsulatedWalls,
    /// Particles conduct, and walls with Hc_WP = ratio · Hc_PP.
    Walls { ratio: f64 },
}

/// The pair constants of a scene: body types `0..n_species` are the species, the last one is
/// the wall (whose material stands in for the first species' where the scene has no walls);
/// faces `len()..n_faces()` are the Janus species' faces B.
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable {
    bodies: Vec<BodyType>,
    /// Per face: its body type and its surface (the body's material, with a Janus face's Γ and
    /// μ in place).
    faces: Vec<(usize, Material)>,
    /// Per body type: the index of its face B (Janus species).
    face_b: Vec<Option<usize>>,
    /// Whether the scene has wall particles (a collision rig has none).
    walls: bool,
    conduction: Conduction,
    /// `faces.len()²` pairs, row-major.
    pairs: Vec<Pair>,
    /// Planar walls: one pair per face and plane, face-major (the wall's row is unused).
    plane_pairs: Vec<Pair>,
    n_planes: usize,
    /// Species the scene has none of (a share of zero): their pairs set no limits.
    absent: Vec<bool>,
}

impl PairTable {
    /// The table of `species` (material index, radius, Janus faces) against each other and
    /// against the wall material `wall` (`None`: no walls in the scene).
    pub fn new(
        materials: &[Material],
        species: &[(usize, f64, Option<JanusFaces>)],
        wall: Option<usize>,
        conduction: Conduction,
    ) -> Self {
        let heated = conduction != Conduction::None;
        let mut bodies: Vec<BodyType> = species
            .iter()
            .map(|&(material, radius, _)| {
                let m = &materials[material];
                let mass = sphere_mass(m.density, radius);
                BodyType {
                    material,
                    radius,
                    mass,
                    // ρc in place of ρ: the sphere's heat capacity ρcV.
                    heat_capacity: heated
                        .then(|| sphere_mass(m.density * m.heat_capacity.unwrap_or(0.0), radius)),
                }
            })
            .collect();
        let largest = species.iter().map(|s| s.1).fold(0.0, f64::max);
        bodies.push(BodyType {
            material: wall.unwrap_or(species[0].0),
            radius: largest,
            mass: f64::INFINITY,
            heat_capacity: None,
        });
        let wall_index = bodies.len() - 1;
        let surface = |body: usize, face: Option<FaceSurface>| {
            let mut m = materials[bodies[body].material].clone();
            if let Some(f) = face {
                m.surface_energy = f.surface_energy;
                m.friction = f.friction;
            }
            (body, m)
        };
        let mut faces: Vec<(usize, Material)> = (0..bodies.len())
            .map(|b| surface(b, species.get(b).and_then(|s| s.2).map(|j| j.a)))
            .collect();
        let mut face_b = vec![None; bodies.len()];
        for (s, (_, _, janus)) in species.iter().enumerate() {
            if let Some(j) = janus {
                face_b[s] = Some(faces.len());
                faces.push(surface(s, Some(j.b)));
            }
        }
        let mut pairs = Vec::with_capacity(faces.len() * faces.len());
        for (a, ma) in &faces {
            for (b, mb) in &faces {
                let mut pair = Pair::between(ma, mb);
                let touches_wall = *a == wall_index || *b == wall_index;
                if touches_wall {
                    // Adhesion: a wall pair takes the wall material's Γ (the combining rule
                    // is for two particle surfaces).
                    pair.surface_energy = materials[bodies[wall_index].material].surface_energy;
                }
                pair.conductance = match conduction {
                    Conduction::None => 0.0,
                    _ if *a == wall_index && *b == wall_index => 0.0,
                    Conduction::InsulatedWalls if touches_wall => 0.0,
                    Conduction::Walls { ratio } if touches_wall => pair.conductance * ratio,
                    _ => pair.conductance,
                };
                pairs.push(pair);
            }
        }
        PairTable {
            bodies,
            faces,
            face_b,
            walls: wall.is_some(),
            conduction,
            pairs,
            plane_pairs: Vec::new(),
            n_planes: 0,
            absent: vec![false; wall_index],
        }
    }

    /// The table noting the species the scene has no particles of (`absent[s]`), whose
    /// contacts then set no time-step limits; their constants stay in the table.
    pub fn with_absent(mut self, absent: Vec<bool>) -> Self {
        debug_assert_eq!(absent.len(), self.wall());
        self.absent = absent;
        self
    }

    /// Whether the scene has particles of species `s` (the wall is always present).
    pub fn present(&self, s: usize) -> bool {
        !self.absent.get(s).copied().unwrap_or(false)
    }

    /// The table with the scene's planar walls, each given as (material, held at a
    /// temperature): a species against a plane pairs its material with the plane's under the
    /// wall rules — the plane material's Γ, and conduction only with a plane held at a
    /// temperature (scaled by Hc_WP/Hc_PP when the scene sets it).
    pub fn with_planes(mut self, materials: &[Material], planes: &[(usize, bool)]) -> Self {
        self.n_planes = planes.len();
        self.plane_pairs = self
            .faces
            .iter()
            .flat_map(|(_, surface)| planes.iter().map(move |&p| (surface, p)))
            .map(|(surface, (material, held))| {
                let wall = &materials[material];
                let mut pair = Pair::between(surface, wall);
                pair.surface_energy = wall.surface_energy;
                pair.conductance = match self.conduction {
                    Conduction::None => 0.0,
                    _ if !held => 0.0,
                    Conduction::InsulatedWalls => pair.conductance,
                    Conduction::Walls { ratio } => pair.conductance * ratio,
                };
                pair
            })
            .collect();
        self
    }

    /// Number of planar walls.
    pub fn n_planes(&self) -> usize {
        self.n_planes
    }

    /// The constants of face `f` (a species' own, or a Janus face B) against planar wall `k`.
    pub fn plane_pair(&self, f: usize, k: usize) -> &Pair {
        &self.plane_pairs[f * self.n_planes + k]
    }

    /// All face–plane pairs, face-major (`f * n_planes() + k`).
    pub fn plane_pairs(&self) -> &[Pair] {
        &self.plane_pairs
    }

    /// Every kind of contact the scene can make, as (pair, R*, m*): each species pair, each
    /// species with the wall particles (if any), each species with each plane (R* = R,
    /// m* = m: a plane is a sphere of infinite radius and mass).
    pub fn contact_kinds(&self) -> impl Iterator<Item = (&Pair, f64, f64)> + '_ {
        use super::{effective_mass, effective_radius};
        let particles = self.contact_pairs().flat_map(move |(a, b)| {
            let (ba, bb) = (self.body(a), self.body(b));
            let (r_star, m_star) = (
                effective_radius(ba.radius, bb.radius),
                effective_mass(ba.mass, bb.mass),
            );
            self.faces_of(a).flat_map(move |fa| {
                self.faces_of(b)
                    .map(move |fb| (self.face_pair(fa, fb), r_star, m_star))
            })
        });
        let planes = (0..self.wall())
            .filter(|&s| self.present(s))
            .flat_map(move |s| {
                let b = self.body(s);
                self.faces_of(s).flat_map(move |f| {
                    (0..self.n_planes).map(move |k| (self.plane_pair(f, k), b.radius, b.mass))
                })
            });
        particles.chain(planes)
    }

    /// Number of body types (species + 1).
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Never empty: there is at least one species and the wall.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The wall's body type index.
    pub fn wall(&self) -> usize {
        self.bodies.len() - 1
    }

    /// Whether the scene has wall particles.
    pub fn has_walls(&self) -> bool {
        self.walls
    }

    /// How the scene conducts heat.
    pub fn conduction(&self) -> Conduction {
        self.conduction
    }

    /// One body type.
    pub fn body(&self, b: usize) -> &BodyType {
        &self.bodies[b]
    }

    /// Every body type, the wall last.
    pub fn bodies(&self) -> &[BodyType] {
        &self.bodies
    }

    /// The constants of body types a and b (a Janus species by its face A).
    pub fn pair(&self, a: usize, b: usize) -> &Pair {
        self.face_pair(a, b)
    }

    /// The constants of faces a and b.
    pub fn face_pair(&self, a: usize, b: usize) -> &Pair {
        &self.pairs[a * self.faces.len() + b]
    }

    /// Number of faces: one per body type, and a face B per Janus species.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// The face of body type `b` on side `face` (the body type itself unless it is Janus).
    pub fn face(&self, b: usize, face: Face) -> usize {
        match (face, self.face_b[b]) {
            (Face::B, Some(f)) => f,
            _ => b,
        }
    }

    /// The faces of body type `b`: itself, and its face B if it is Janus.
    pub fn faces_of(&self, b: usize) -> impl Iterator<Item = usize> + Clone + '_ {
        std::iter::once(b).chain(self.face_b[b])
    }

    /// Whether body type `b` is a Janus species.
    pub fn is_janus(&self, b: usize) -> bool {
        self.face_b[b].is_some()
    }

    /// Whether the scene has a Janus species.
    pub fn has_janus(&self) -> bool {
        self.face_b.iter().any(Option::is_some)
    }

    /// The surface (material with the face's Γ and μ) of face `f`.
    pub fn face_surface(&self, f: usize) -> &Material {
        &self.faces[f].1
    }

    /// Per body type, the index of its face B, or 0 for a body with one face (face 0 is
    /// always a body type's own, never a face B): the GPU's `body_faces`.
    pub fn face_b_indices(&self) -> Vec<u32> {
        self.face_b.iter().map(|f| f.unwrap_or(0) as u32).collect()
    }

    /// All pairs, row-major (`a * n_faces() + b`).
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// The pairs that can touch in this scene, each once as (a, b) with a ≤ b: every pair of
    /// present species, and each with the wall if the scene has walls (never wall with wall).
    pub fn contact_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let wall = self.wall();
        (0..wall).filter(|&a| self.present(a)).flat_map(move |a| {
            (a..=wall)
                .filter(move |&b| (b < wall && self.present(b)) || (b == wall && self.walls))
                .map(move |b| (a, b))
        })
    }
}

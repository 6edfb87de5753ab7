//! The pair table: one [`Pair`] per pair of body types, with the wall rules.

use super::{sphere_mass, Material, Pair};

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
/// the wall (whose material stands in for the first species' where the scene has no walls).
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable {
    bodies: Vec<BodyType>,
    /// Whether the scene has wall particles (a collision rig has none).
    walls: bool,
    conduction: Conduction,
    /// `bodies.len()²` pairs, row-major.
    pairs: Vec<Pair>,
    /// Planar walls: one pair per species and plane, species-major.
    plane_pairs: Vec<Pair>,
    n_planes: usize,
    /// Species the scene has none of (a share of zero): their pairs set no limits.
    absent: Vec<bool>,
}

impl PairTable {
    /// The table of `species` (material index, radius) against each other and against the wall
    /// material `wall` (`None`: no walls in the scene).
    pub fn new(
        materials: &[Material],
        species: &[(usize, f64)],
        wall: Option<usize>,
        conduction: Conduction,
    ) -> Self {
        let heated = conduction != Conduction::None;
        let mut bodies: Vec<BodyType> = species
            .iter()
            .map(|&(material, radius)| {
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
        let n = bodies.len();
        let wall_index = n - 1;
        let mut pairs = Vec::with_capacity(n * n);
        for a in 0..n {
            for b in 0..n {
                let (ma, mb) = (
                    &materials[bodies[a].material],
                    &materials[bodies[b].material],
                );
                let mut pair = Pair::between(ma, mb);
                let touches_wall = a == wall_index || b == wall_index;
                if touches_wall {
                    // Adhesion: a wall pair takes the wall material's Γ (the combining rule
                    // is for two particle surfaces).
                    pair.surface_energy = materials[bodies[wall_index].material].surface_energy;
                }
                pair.conductance = match conduction {
                    Conduction::None => 0.0,
                    _ if a == wall_index && b == wall_index => 0.0,
                    Conduction::InsulatedWalls if touches_wall => 0.0,
                    Conduction::Walls { ratio } if touches_wall => pair.conductance * ratio,
                    _ => pair.conductance,
                };
                pairs.push(pair);
            }
        }
        PairTable {
            bodies,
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
        let species = self.wall();
        self.n_planes = planes.len();
        self.plane_pairs = (0..species)
            .flat_map(|s| planes.iter().map(move |&p| (s, p)))
            .map(|(s, (material, held))| {
                let wall = &materials[material];
                let mut pair = Pair::between(&materials[self.bodies[s].material], wall);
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

    /// The constants of species `s` against planar wall `k`.
    pub fn plane_pair(&self, s: usize, k: usize) -> &Pair {
        &self.plane_pairs[s * self.n_planes + k]
    }

    /// All species–plane pairs, species-major (`s * n_planes() + k`).
    pub fn plane_pairs(&self) -> &[Pair] {
        &self.plane_pairs
    }

    /// Every kind of contact the scene can make, as (pair, R*, m*): each species pair, each
    /// species with the wall particles (if any), each species with each plane (R* = R,
    /// m* = m: a plane is a sphere of infinite radius and mass).
    pub fn contact_kinds(&self) -> impl Iterator<Item = (&Pair, f64, f64)> + '_ {
        use super::{effective_mass, effective_radius};
        let particles = self.contact_pairs().map(move |(a, b)| {
            let (ba, bb) = (self.body(a), self.body(b));
            (
                self.pair(a, b),
                effective_radius(ba.radius, bb.radius),
                effective_mass(ba.mass, bb.mass),
            )
        });
        let planes = (0..self.wall())
            .filter(|&s| self.present(s))
            .flat_map(move |s| {
                (0..self.n_planes).map(move |k| {
                    let b = self.body(s);
                    (self.plane_pair(s, k), b.radius, b.mass)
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

    /// The constants of body types a and b.
    pub fn pair(&self, a: usize, b: usize) -> &Pair {
        &self.pairs[a * self.bodies.len() + b]
    }

    /// All pairs, row-major (`a * len() + b`).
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

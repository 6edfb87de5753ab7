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
        }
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

    /// The pairs that can touch in this scene, each once as (a, b) with a ≤ b: every species
    /// pair, and each species with the wall if the scene has walls (never wall with wall).
    pub fn contact_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let wall = self.wall();
        (0..wall).flat_map(move |a| {
            (a..=wall)
                .filter(move |&b| b < wall || self.walls)
                .map(move |b| (a, b))
        })
    }
}

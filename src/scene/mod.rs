//! Scene: the validated, SI-unit description of a run, built from a scenario file.
//!
//! Data flows one way: TOML ([`file::SceneFile`]) → [`Scene`] (this module) → the fill
//! (`crate::setup`) → a simulation.

pub mod file;
pub mod keys;
pub mod output;
pub mod overrides;
mod validate;

use std::path::PathBuf;

use glam::DVec3;

pub use crate::materials::Material;
pub use overrides::Override;
pub use validate::{load_scene, load_scene_with, parse_scene, SceneError};

/// One particle species.
#[derive(Clone, Debug, PartialEq)]
pub struct Species {
    pub name: String,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// Radius [m].
    pub radius: f64,
    /// Share of the bed by volume, normalised to sum to 1.
    pub share: f64,
    /// Initial temperature [K] (heated scenes).
    pub initial_temperature: f64,
    /// Two faces (Janus particles); `None` for a plain species.
    pub janus: Option<JanusSpecies>,
}

/// A Janus species' faces and its particles' initial orientation.
#[derive(Clone, Debug, PartialEq)]
pub struct JanusSpecies {
    pub faces: crate::materials::JanusFaces,
    /// World direction of every particle's face A at the start (unit); `None` = random.
    pub axis: Option<glam::DVec3>,
}

/// Heat conduction settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Heat {
    /// Wall temperature T_W [K]; `None` = insulated walls (no wall conduction).
    pub wall_temperature: Option<f64>,
    /// Hc_WP / Hc_PP.
    pub wall_conductance_ratio: f64,
    /// Initial bed temperature T_0 [K].
    pub initial_temperature: f64,
    /// Angles of the radial temperature profiles to the free surface [degrees], in (0, 180).
    pub profile_angles: Vec<f64>,
    /// A second temperature field through the same motion; `None` keeps one field.
    pub companion: Option<HeatCompanion>,
}

/// A second temperature field of a heated scene: every conductivity (particles and walls)
/// times `conductivity_factor`, advanced on the same contacts as the scene's own field. Heat
/// does not act on the motion, so the field is the one a run with the scaled conductivities
/// would give (a bed of another material with the same mechanics), for the cost of a heat
/// pass instead of a run (eq. 2.33: Hc is linear in k).
#[derive(Clone, Debug, PartialEq)]
pub struct HeatCompanion {
    /// Its name in outputs (`heating_<label>.csv`, `summary.json`).
    pub label: String,
    pub conductivity_factor: f64,
}

/// Cross-section of a tumbler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    Circle,
    Square,
    /// Ellipse with minor/major axis ratio B̄ (the vertical axis is the minor one at rest).
    Ellipse {
        aspect: f64,
    },
}

impl Shape {
    /// Area of the cross-section whose widest extent (diameter, side or major axis) is
    /// `diameter` [m²].
    pub fn area(self, diameter: f64) -> f64 {
        match self {
            Shape::Circle => std::f64::consts::PI * diameter * diameter / 4.0,
            Shape::Square => diameter * diameter,
            Shape::Ellipse { aspect } => std::f64::consts::PI * aspect * diameter * diameter / 4.0,
        }
    }
}

/// The container and its motion.
#[derive(Clone, Debug, PartialEq)]
pub enum Container {
    Tumbler {
        shape: Shape,
        /// Inner diameter (circle), side (square) or major axis (ellipse) [m].
        diameter: f64,
        /// Periodic axial length [m].
        length: f64,
        /// Angular velocity [rad/s], positive = clockwise seen from +z.
        omega: f64,
        /// Index of the wall particles' material.
        wall_material: usize,
    },
    Box {
        width: f64,
        height: f64,
        length: f64,
        wall_material: usize,
    },
    /// A hopper of planar walls (`Scene::planes` holds them): x in [0, width], floor at y = 0,
    /// the orifice x in [width − orifice, width], periodic z.
    Hopper {
        width: f64,
        height: f64,
        length: f64,
        orifice: f64,
        /// When its gate starts to slide open [s].
        opens_at: f64,
        wall_material: usize,
    },
    Collision {
        /// Relative impact speed [m/s].
        speed: f64,
        /// Impact angle from the line of centres [rad].
        angle: f64,
        /// Initial surface gap [m].
        gap: f64,
    },
}

/// A rigid planar wall (section 5's hopper walls and gates; flat walls of the impact rigs):
/// contacts with it follow the sphere–sphere laws with R* = R, m* = m and the pair constants
/// of the particle's material against the wall's. It may move during `moves` = (from, until)
/// [s]: translate at `velocity`, or turn about an axis through a centre (`spin`).
#[derive(Clone, Debug, PartialEq)]
pub struct Plane {
    pub name: String,
    /// A point of the plane at time 0 [m].
    pub point: DVec3,
    /// Unit normal towards the particles' side at time 0.
    pub normal: DVec3,
    pub material: usize,
    /// A rectangle: unit in-plane axis u (at time 0) and half sides (along u, along
    /// normal × u) [m].
    pub rectangle: Option<(DVec3, f64, f64)>,
    /// Heated scenes: held at this temperature [K]; `None` insulated.
    pub temperature: Option<f64>,
    /// Constant translation velocity [m/s] while moving.
    pub velocity: DVec3,
    /// A turn while moving: unit axis, a centre on it [m], angular velocity [rad/s]
    /// (right-handed about the axis).
    pub spin: Option<(DVec3, DVec3, f64)>,
    pub moves: (f64, f64),
}

/// Where a planar wall is at some time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanePose {
    pub point: DVec3,
    pub normal: DVec3,
    pub rectangle: Option<(DVec3, f64, f64)>,
}

impl Plane {
    /// Time moved by `t` [s].
    fn moving_time(&self, t: f64) -> f64 {
        let (from, until) = self.moves;
        t.clamp(from, until) - from
    }

    /// Its pose at time `t`: translated by v·τ, or turned by ω·τ about its axis (Rodrigues),
    /// τ the time it has moved.
    pub fn pose(&self, t: f64) -> PlanePose {
        let tau = self.moving_time(t);
        match self.spin {
            Some((axis, centre, omega)) => {
                let q = glam::DQuat::from_axis_angle(axis, omega * tau);
                PlanePose {
                    point: centre + q * (self.point - centre),
                    normal: q * self.normal,
                    rectangle: self.rectangle.map(|(u, a, b)| (q * u, a, b)),
                }
            }
            None => PlanePose {
                point: self.point + self.velocity * tau,
                normal: self.normal,
                rectangle: self.rectangle,
            },
        }
    }

    /// The velocity of the wall's surface at `x` at time `t` [m/s] (zero outside the motion
    /// window).
    pub fn surface_velocity(&self, t: f64, x: DVec3) -> DVec3 {
        let (from, until) = self.moves;
        if !(t > from && t <= until) {
            return DVec3::ZERO;
        }
        match self.spin {
            Some((axis, centre, omega)) => (axis * omega).cross(x - centre),
            None => self.velocity,
        }
    }

    /// Whether it ever moves.
    pub fn moves(&self) -> bool {
        self.velocity != DVec3::ZERO || self.spin.is_some_and(|s| s.2 != 0.0)
    }
}

impl Container {
    /// Whether `p` (container frame) lies inside the cross-section with `margin` to spare.
    pub fn contains(&self, p: glam::DVec3, margin: f64) -> bool {
        match *self {
            Container::Tumbler {
                shape, diameter, ..
            } => {
                let h = diameter / 2.0 - margin;
                match shape {
                    Shape::Circle => p.x * p.x + p.y * p.y <= h * h,
                    Shape::Square => p.x.abs() <= h && p.y.abs() <= h,
                    Shape::Ellipse { aspect } => {
                        let b = aspect * diameter / 2.0 - margin;
                        (p.x / h).powi(2) + (p.y / b).powi(2) <= 1.0
                    }
                }
            }
            Container::Box { width, height, .. } => {
                p.x.abs() <= width / 2.0 - margin && p.y >= margin && p.y <= height - margin
            }
            Container::Hopper { width, height, .. } => {
                p.x >= margin && p.x <= width - margin && p.y >= margin && p.y <= height - margin
            }
            Container::Collision { .. } => true,
        }
    }

    /// Length of the periodic z axis [m]; `None` where z is not periodic.
    pub fn periodic_length(&self) -> Option<f64> {
        match *self {
            Container::Tumbler { length, .. }
            | Container::Box { length, .. }
            | Container::Hopper { length, .. } => Some(length),
            Container::Collision { .. } => None,
        }
    }

    /// The wall material of a container with walls.
    pub fn wall_material(&self) -> Option<usize> {
        match *self {
            Container::Tumbler { wall_material, .. }
            | Container::Box { wall_material, .. }
            | Container::Hopper { wall_material, .. } => Some(wall_material),
            Container::Collision { .. } => None,
        }
    }
}

/// How species are placed in the initial bed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrangement {
    Mixed,
    LeftRight,
    CorePeriphery,
    BottomTop,
}

/// Initial fill.
#[derive(Clone, Debug, PartialEq)]
pub struct Fill {
    /// Fraction of the container volume occupied by the bed.
    pub level: f64,
    pub arrangement: Arrangement,
    /// Solid fraction used to count particles.
    pub packing: f64,
    /// Lattice jitter as a fraction of the largest diameter.
    pub jitter: f64,
    pub seed: u64,
    /// Sites on a jittered lattice, or at random (random sequential addition) over the whole
    /// container, to be poured and settled.
    pub random: bool,
    /// A packing file (CSV, kiln state, VTK) that gives the free particles instead of the
    /// lattice; resolved against the scenario file's folder.
    pub file: Option<std::path::PathBuf>,
    /// A LAMMPS file's atom types: type k + 1 is species `types[k]`; empty = the k-th species.
    pub types: Vec<u32>,
}

/// Time control of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeControl {
    /// Time step [s].
    pub dt: f64,
    /// The stability limit that `dt` was checked against [s] (Hertz contact time / 10).
    pub dt_limit: f64,
    /// Heated scenes: the largest step meeting eq. 2.35's criterion, dt·ΣHc/C ≤ 0.2, for a
    /// particle with 12 contacts as deep as a Hertz impact at the scene's characteristic
    /// speed [s].
    pub thermal_dt_limit: Option<f64>,
    /// Adhesive scenes: the largest step that crosses the JKR neck, from touch to break
    /// (|δ_f| = 3 (πΓ/4E*)^{2/3} R*^{1/3}), in at least `NECK_STEPS` steps at the scene's
    /// characteristic speed [s].
    pub neck_dt_limit: Option<f64>,
    /// Steps with the container at rest.
    pub settle_steps: u64,
    /// Total steps (settling included).
    pub total_steps: u64,
    /// Steps between statistics rows.
    pub stats_every: u64,
}

/// A validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub name: String,
    pub materials: Vec<Material>,
    pub species: Vec<Species>,
    /// The pair constants of the species and the wall, with every mixing and wall rule.
    pub pairs: crate::materials::PairTable,
    pub container: Container,
    pub fill: Fill,
    pub gravity: DVec3,
    /// Heat conduction; `None` runs no heat pass and keeps no temperatures.
    pub heat: Option<Heat>,
    pub time: TimeControl,
    /// Output folder.
    pub output: PathBuf,
    /// Image series written during a run.
    pub images: Vec<output::ImageSeries>,
    /// Rigid planar walls.
    pub planes: Vec<Plane>,
    /// VTK series written during the run.
    pub vtk: Vec<output::VtkSeries>,
    /// When and where checkpoints are written.
    pub checkpoints: output::Checkpoints,
    /// The mixing measures' scale of scrutiny (tumblers with two plain species).
    pub mixing_scale: output::SampleScale,
    /// The scenario text this scene was built from (state files carry it, so that a state can
    /// be rendered or inspected without the original file).
    pub source: String,
}

impl Scene {
    /// Whether the run must advance particle orientations: a Janus species (its contacts read
    /// which face touches) or an image that shows faces. Plain spheres' contact laws do not
    /// depend on orientation, so other scenes skip the quaternion update (the CPU reference
    /// always advances it).
    pub fn tracks_orientation(&self) -> bool {
        self.pairs.has_janus()
            || self
                .images
                .iter()
                .any(|im| im.options.coloring == output::Coloring::Orientation)
    }

    /// The heated scene's companion temperature field, if it has one.
    pub fn companion(&self) -> Option<&HeatCompanion> {
        self.heat.as_ref().and_then(|h| h.companion.as_ref())
    }

    /// Radius of the largest species [m].
    pub fn max_radius(&self) -> f64 {
        self.species.iter().map(|s| s.radius).fold(0.0, f64::max)
    }

    /// Angular velocity of the container at time `t` [rad/s] (zero while settling).
    pub fn container_omega(&self, step: u64) -> f64 {
        match self.container {
            Container::Tumbler { omega, .. } if step >= self.time.settle_steps => omega,
            _ => 0.0,
        }
    }

    /// Rotation angle of the container after `step` steps [rad] (clockwise positive).
    pub fn container_angle(&self, step: u64) -> f64 {
        match self.container {
            Container::Tumbler { omega, .. } => {
                omega * step.saturating_sub(self.time.settle_steps) as f64 * self.time.dt
            }
            _ => 0.0,
        }
    }
}

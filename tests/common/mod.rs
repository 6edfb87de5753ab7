//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod quartz;

use std::path::Path;

use kiln::gpu::GpuContext;
use kiln::scene::{parse_scene, Scene};
use kiln::setup::initial_particles;
use kiln::state::SimState;

/// A GPU device; tests that need one fail (not skip) without it, so CI cannot pass silently.
pub fn gpu() -> GpuContext {
    GpuContext::new()
        .unwrap_or_else(|e| panic!("GPU tests need an adapter (CI installs lavapipe): {e}"))
}

pub fn scene(text: &str) -> Scene {
    parse_scene(text, Path::new("<test>")).unwrap_or_else(|e| panic!("test scene refused: {e}"))
}

pub fn initial_state(scene: &Scene) -> SimState {
    SimState {
        step: 0,
        particles: initial_particles(scene).expect("fill"),
        contacts: Vec::new(),
        plane_contacts: Vec::new(),
        grid: None,
    }
}

/// The soft bead material of the small test drums (E = 10 MPa keeps dt = 1e-5 s stable); tests
/// append their own extra keys (yield stress, conductivity) right after it.
pub const SOFT_BEAD: &str = "[[material]]\nname = \"bead\"\nyoung = 1.0e7\npoisson = 0.3\ndensity = 1000.0\nfriction = 0.35\ndamping = 5.0e-5\n";

/// The tests' small drum: a periodic tumbler 10 d across and 3 d long of 1 mm beads of
/// [`SOFT_BEAD`], half-turning at 30 rpm, dt = 1e-5 s. Each test sets what it exercises:
///
/// ```ignore
/// let scene = TinyDrum::new("slots").material("yield_stress = 1.0e6").rpm(60.0).scene();
/// ```
#[derive(Clone, Debug)]
pub struct TinyDrum {
    name: String,
    material: String,
    friction: f64,
    species: Vec<String>,
    shape: String,
    rpm: f64,
    level: f64,
    left_right: bool,
    heat: Option<(f64, f64)>,
    time: (f64, f64, f64),
    extra: String,
}

impl TinyDrum {
    pub fn new(name: &str) -> Self {
        TinyDrum {
            name: name.into(),
            material: String::new(),
            friction: 0.35,
            species: vec!["bead".into()],
            shape: "circle".into(),
            rpm: 30.0,
            level: 0.4,
            left_right: false,
            heat: None,
            time: (0.01, 0.02, 0.005),
            extra: String::new(),
        }
    }

    /// Keys added to the bead material (yield stress, conductivity, surface energy).
    pub fn material(mut self, lines: &str) -> Self {
        self.material = format!("{}{lines}\n", self.material);
        self
    }

    pub fn friction(mut self, friction: f64) -> Self {
        self.friction = friction;
        self
    }

    /// Species of the bead material (default one, "bead"), filled in equal shares.
    pub fn species(mut self, names: &[&str]) -> Self {
        self.species = names.iter().map(|n| n.to_string()).collect();
        self
    }

    pub fn shape(mut self, shape: &str) -> Self {
        self.shape = shape.into();
        self
    }

    pub fn rpm(mut self, rpm: f64) -> Self {
        self.rpm = rpm;
        self
    }

    pub fn level(mut self, level: f64) -> Self {
        self.level = level;
        self
    }

    /// The species side by side (`arrangement = "left_right"`).
    pub fn left_right(mut self) -> Self {
        self.left_right = true;
        self
    }

    /// Heat conduction: walls at `wall` K, the bed at `initial` K (the material needs
    /// conductivity and heat capacity).
    pub fn heated(mut self, wall: f64, initial: f64) -> Self {
        self.heat = Some((wall, initial));
        self
    }

    /// Settling, then the run after it, and the statistics interval [s].
    pub fn time(mut self, settle: f64, duration: f64, stats_interval: f64) -> Self {
        self.time = (settle, duration, stats_interval);
        self
    }

    /// TOML appended at the end (output tables).
    pub fn extra(mut self, toml: &str) -> Self {
        self.extra = format!("{}{toml}\n", self.extra);
        self
    }

    pub fn text(&self) -> String {
        let bead = SOFT_BEAD.replace("friction = 0.35", &format!("friction = {}", self.friction));
        let species: String = self
            .species
            .iter()
            .map(|n| format!("[[species]]\nname = \"{n}\"\nmaterial = \"bead\"\nradius = 0.001\n"))
            .collect();
        let arrangement = if self.left_right {
            "arrangement = \"left_right\"\n"
        } else {
            ""
        };
        let heat = self.heat.map_or(String::new(), |(wall, initial)| {
            format!("[heat]\nwall_temperature = {wall:?}\ninitial_temperature = {initial:?}\n")
        });
        let (settle, duration, stats) = self.time;
        format!(
            "name = \"{}\"\n{bead}{}{species}[container]\nkind = \"tumbler\"\nshape = \"{}\"\n\
             diameter_d = 10\nlength_d = 3\nrpm = {:?}\n[fill]\nlevel = {:?}\n{arrangement}{heat}\
             [time]\ndt = 1.0e-5\nsettle = {settle:?}\nduration = {duration:?}\n\
             stats_interval = {stats:?}\n{}",
            self.name, self.material, self.shape, self.rpm, self.level, self.extra
        )
    }

    pub fn scene(&self) -> Scene {
        scene(&self.text())
    }
}

/// Two 100 µm quartz-like spheres of the reference's collision tests (section 2.1.1.3).
pub fn collision_text(
    speed: f64,
    angle_deg: f64,
    yield_stress: Option<f64>,
    friction: f64,
    dt: &str,
) -> String {
    let yield_line = yield_stress
        .map(|y| format!("yield_stress = {y:e}"))
        .unwrap_or_default();
    format!(
        r#"
name = "collision"
[[material]]
name = "quartz"
young = 7.0e10
poisson = 0.3
density = 2650.0
friction = {friction}
{yield_line}
[[species]]
name = "p"
material = "quartz"
radius = 1.0e-4
[container]
kind = "collision"
speed = {speed}
angle_deg = {angle_deg}
gap = 0.0002
[time]
dt = {dt}
duration = 2.0e-6
stats_interval = 1.0e-7
"#
    )
}

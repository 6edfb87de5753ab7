//! The scenario file as written by users (TOML, serde). Every table refuses unknown keys.
//! Validation into SI-unit [`super::Scene`] happens in `validate.rs`.

use serde::{Deserialize, Serialize};

/// Top level of a scenario file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// The scene's name: in messages, image titles and the default output folder `out/<name>`.
    pub name: String,
    /// Free text about the scene (shown by nothing; for its readers).
    #[serde(default)]
    pub description: String,
    pub material: Vec<MaterialFile>,
    pub species: Vec<SpeciesFile>,
    pub container: ContainerFile,
    #[serde(default)]
    pub fill: FillFile,
    pub time: TimeFile,
    #[serde(default)]
    pub output: OutputFile,
    /// Heat conduction (Thermal Particle Dynamics, section 2.1.2); absent = no heat.
    pub heat: Option<HeatFile>,
    /// Gravity vector [m/s²]; default (0, −9.81, 0), none for a collision rig.
    pub gravity: Option<[f64; 3]>,
    /// Rigid planar walls (analytic planes or rectangles), in metres.
    #[serde(default)]
    pub wall: Vec<WallFile>,
}

/// A rigid planar wall: an infinite plane, or a rectangle of it; optionally held at a
/// temperature, optionally translating at a constant velocity over a time window (a gate).
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WallFile {
    /// Name in messages; default "wall<k>".
    pub name: Option<String>,
    /// A point of the plane [m] (a rectangle's centre).
    pub point: [f64; 3],
    /// Normal pointing to the side the particles are on (normalised on load).
    pub normal: [f64; 3],
    /// Material; default the container's wall material, else the first material.
    pub material: Option<String>,
    /// A rectangle's side lengths [m] along `axis` and along normal × axis; absent = infinite.
    pub size: Option<[f64; 2]>,
    /// In-plane direction of `size[0]` (needed with `size`).
    pub axis: Option<[f64; 3]>,
    /// Heated scenes: the wall's temperature [K]; absent = insulated.
    pub temperature: Option<f64>,
    /// Translation velocity [m/s] while moving.
    pub velocity: Option<[f64; 3]>,
    /// Or a turn while moving: the axis (non-zero),
    pub spin_axis: Option<[f64; 3]>,
    /// a point on it [m] (default `point`),
    pub spin_centre: Option<[f64; 3]>,
    /// and the rate [rpm], right-handed about the axis.
    pub spin_rpm: Option<f64>,
    /// Simulated time the motion starts [s], ≥ 0 and within the run; default 0.
    pub moves_from: Option<f64>,
    /// Simulated time the motion ends [s], after `moves_from`; default the end of the run.
    pub moves_until: Option<f64>,
}

/// A material of particles or walls; one or more, each with its own name.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// The name species, walls and containers give (`material = "glass"`).
    pub name: String,
    /// Young's modulus E [Pa], in (0, 1e13].
    pub young: f64,
    /// Poisson ratio ν [-], in (−1, 0.5).
    pub poisson: f64,
    /// Density ρ [kg/m³], > 0.
    pub density: f64,
    /// Friction coefficient μ [-], in [0, 10].
    pub friction: f64,
    /// Yield stress (limiting contact pressure) σ_y [Pa], > 0; absent = elastic.
    pub yield_stress: Option<f64>,
    /// Contact damping constant c_0 of eq. 2.32 [s], in [0, 1]; default 0.
    pub damping: Option<f64>,
    /// Surface energy Γ [J/m²] (dry adhesion, JKR), in [0, 1e4]; default 0.
    pub surface_energy: Option<f64>,
    /// Thermal conductivity of the solid k_s [W/(m K)], > 0 (needed in heated scenes).
    pub conductivity: Option<f64>,
    /// Specific heat capacity c [J/(kg K)], > 0 (needed in heated scenes).
    pub heat_capacity: Option<f64>,
}

/// A kind of particle (a material and a radius); one or more. Pairs of species meet with the
/// pair's combined properties (`src/materials/`).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesFile {
    /// The species' name in outputs and `--set species.<name>.…`.
    pub name: String,
    /// The `[[material]]` it is made of, by name.
    pub material: String,
    /// Particle radius [m], > 0.
    pub radius: f64,
    /// Share of the bed by volume, in (0, 1e9) (normalised over species: ratios count, and
    /// `kiln check` prints what they come to); default equal shares. With a Janus species,
    /// every species gives one and they add up to 1.
    pub share: Option<f64>,
    /// Share of the particles' cross-section area, in [0, 1] (the reference's "occupied area"
    /// of an aid, ch. 5); instead of `share`. Species without one share the rest equally.
    pub area_share: Option<f64>,
    /// Initial temperature of this species [K], > 0 (heated scenes); default
    /// `heat.initial_temperature`.
    pub initial_temperature: Option<f64>,
    /// Two faces (Janus particles, ch. 4), split by the plane normal to the body z axis.
    pub janus: Option<JanusFile>,
}

/// `[species.janus]`: the faces of a Janus species and the initial orientation of its
/// particles.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JanusFile {
    /// The hemisphere around the body z axis.
    pub face_a: Option<FaceFile>,
    /// The other hemisphere.
    pub face_b: Option<FaceFile>,
    /// World direction of every particle's face A at the start; default random orientations
    /// (seeded by `fill.seed`).
    pub axis: Option<[f64; 3]>,
}

/// What one face of a Janus species has of its own.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FaceFile {
    /// Surface energy Γ [J/m²], in [0, 1e4] (required).
    pub surface_energy: Option<f64>,
    /// Friction coefficient μ; default the species' material's.
    pub friction: Option<f64>,
}

/// What holds the particles, chosen by `kind`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ContainerFile {
    /// A drum rotating about z, periodic along z.
    Tumbler {
        /// "circle", "square" or "ellipse".
        shape: String,
        /// Inner diameter (circle), side (square) or major axis (ellipse), in particle diameters
        /// of the largest species, in (4, 1e5).
        diameter_d: f64,
        /// Minor/major axis ratio of an ellipse, B̄ [-], in (0, 1] (ellipses only, required).
        aspect: Option<f64>,
        /// Axial (periodic) length in particle diameters, in [3, 1e5).
        length_d: f64,
        /// Rotation rate [rpm], clockwise seen from +z, in [0, 1e4).
        rpm: f64,
        /// Material of the wall particles; default the first material.
        wall_material: Option<String>,
    },
    /// An open-topped box (floor and two side walls), periodic along z.
    Box {
        /// Inner width (x) in particle diameters, in (1, 1e5).
        width_d: f64,
        /// Wall height (y) in particle diameters, in (1, 1e5).
        height_d: f64,
        /// Axial (periodic) length in particle diameters, in [3, 1e5).
        length_d: f64,
        /// Material of the wall particles; default the first material.
        wall_material: Option<String>,
    },
    /// A flat-bottomed hopper of planar walls (Fig. 32): x from 0 to the width, the floor at
    /// y = 0 with an orifice at the right end closed by a gate that slides open, and a catch
    /// floor one height below; periodic along z.
    Hopper {
        /// Inner width (x) in particle diameters, in (1, 1e5).
        width_d: f64,
        /// Wall height (y) above the floor in particle diameters, in (1, 1e5).
        height_d: f64,
        /// Axial (periodic) length in particle diameters, in [3, 1e5).
        length_d: f64,
        /// Orifice width at the right end, in particle diameters: narrower than the hopper.
        orifice_d: f64,
        /// When the gate starts to slide open [s], ≥ 0 and within the run.
        opens_at: f64,
        /// Material of the walls; default the first material.
        wall_material: Option<String>,
    },
    /// Two particles colliding in free space.
    Collision {
        /// Relative impact speed [m/s], in (0, 1e4). With `fill.file` the particles move as the file says,
        /// and `speed` is only the characteristic speed of the time-step checks.
        speed: f64,
        /// Angle between the relative velocity and the line of centres [degrees], in [0, 90);
        /// default 0 (head-on).
        angle_deg: Option<f64>,
        /// Initial surface gap, as a fraction of the smaller radius, in (0, 10); default 0.01.
        gap: Option<f64>,
    },
}

/// How the container is filled at the start: a lattice or random placement of the species,
/// or the particles of a file.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FillFile {
    /// Fraction of the container volume the bed occupies, f [-], in (0, 1) (needed for
    /// containers other than the collision rig, unless `file` is given).
    pub level: Option<f64>,
    /// How the species start: "mixed" (default), "left_right", "core_periphery" or
    /// "bottom_top".
    pub arrangement: Option<String>,
    /// Solid fraction assumed for the bed when counting particles, in (0, 0.74); default 0.6.
    pub packing: Option<f64>,
    /// Lattice jitter as a fraction of the largest diameter; default 0.01.
    pub jitter: Option<f64>,
    /// Seed of the fill's random numbers; default 1.
    pub seed: Option<u64>,
    /// "lattice" (default) or "random": particles placed at random over the whole container,
    /// without overlaps, to be poured and settled (the reference's "randomly placed").
    pub placement: Option<String>,
    /// Free particles from a file instead of the lattice, relative to the scenario file: .csv,
    /// .json or .msgpack (a kiln state), .vtp, or LAMMPS/LIGGGHTS files (.data: a data file of
    /// atom style granular or sphere; .dump: a custom dump with id, type, x, y, z and radius or
    /// diameter, its last snapshot).
    pub file: Option<String>,
    /// LAMMPS/LIGGGHTS files: the species of atom type 1, 2, … by name; default type k is the
    /// k-th species.
    pub types: Option<Vec<String>>,
}

/// The time step and the run's length: settling with the container at rest, then `duration`
/// or `revolutions`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TimeFile {
    /// Time step [s], > 0 and under the stability limit `kiln check` prints, or "auto".
    pub dt: DtFile,
    /// Fraction of the Hertz contact time used by dt = "auto", in (0, 0.1]; default 0.05.
    pub dt_fraction: Option<f64>,
    /// Settling time with the container at rest [s], ≥ 0; default 0.
    pub settle: Option<f64>,
    /// Simulated time after settling [s], > 0 (give this or `revolutions`).
    pub duration: Option<f64>,
    /// Drum revolutions after settling, > 0 (rotating tumblers only).
    pub revolutions: Option<f64>,
    /// Statistics interval [s], > 0: a row of `stats.csv` each.
    pub stats_interval: f64,
}

/// Heat conduction between touching particles and from heated walls (Thermal Particle
/// Dynamics, section 2.1.2); absent = no heat.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HeatFile {
    /// Initial temperature of the bed T_0 [K], > 0.
    pub initial_temperature: f64,
    /// Temperature of the container wall T_W [K], > 0; absent = insulated walls.
    pub wall_temperature: Option<f64>,
    /// Wall–particle over particle–particle conductance, Hc_WP / Hc_PP, > 0; default 1.
    pub wall_conductance_ratio: Option<f64>,
    /// Angles of the radial temperature profiles to the free surface [degrees], each in
    /// (0, 180); default 30, 60, 90, 120, 150.
    pub profile_angles: Option<Vec<f64>>,
    /// A second temperature field carried through the same motion (`[heat.companion]`).
    pub companion: Option<CompanionFile>,
}

/// `[heat.companion]`: a temperature field whose conductivities are all `conductivity_factor`
/// times the scene's, advanced beside the scene's own field on the same contacts.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CompanionFile {
    /// What the field stands for, in output names (`heating_<label>.csv`): letters, digits,
    /// `-` and `_`.
    pub label: String,
    /// Every conductivity (particles and walls) times this factor, > 0.
    pub conductivity_factor: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub enum DtFile {
    Seconds(f64),
    Keyword(String),
}

/// Where the run writes and what besides its statistics and states: images, VTK, checkpoints.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Output folder; default `out/<name>`.
    pub folder: Option<String>,
    /// Image series written during the run.
    #[serde(default)]
    pub image: Vec<ImageFile>,
    /// VTK (ParaView) series written during the run.
    #[serde(default)]
    pub vtk: Vec<VtkFile>,
    /// Checkpoint interval in simulated seconds, at least one time step.
    pub checkpoint_every: Option<f64>,
    /// Checkpoint interval in wall-clock minutes, > 0; default 10 when neither is given.
    pub checkpoint_every_minutes: Option<f64>,
    /// Where checkpoints go; default the output folder.
    pub checkpoint_folder: Option<String>,
    /// State files as "json", "msgpack" or "auto" (default: MessagePack from 100 000
    /// particles).
    pub state_format: Option<String>,
    /// Mixing measures' scale of scrutiny: sampling cell edge in diameters of the largest
    /// species; default 4.
    pub mixing_cell_d: Option<f64>,
    /// Least particles of the pair in a sampled cell, ≥ 2; default 5.
    pub mixing_min_particles: Option<usize>,
}

/// One VTK series: give `every` [s], `every_revolutions`, or `at` [s].
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VtkFile {
    /// File name stem (`<name>_<step>.vtp`, `<name>.pvd`): 1 to 200 of letters, digits, `_`
    /// and `-`; default "particles".
    pub name: Option<String>,
    /// A frame every this many simulated seconds, at least one time step.
    pub every: Option<f64>,
    /// A frame every this many revolutions, > 0 (rotating tumblers).
    pub every_revolutions: Option<f64>,
    /// Frames at these simulated times [s], within the run.
    pub at: Option<Vec<f64>>,
    /// Also write the open contacts (overlap, forces, heat flow) as line sets; default false.
    pub contacts: Option<bool>,
    /// The particles' files as "vtp" (PolyData, default) or "vtu" (an unstructured grid of
    /// vertex cells with the same arrays, which meshio reads); walls, planes and contacts stay
    /// `.vtp`.
    pub format: Option<String>,
}

/// One image series: give `every` [s], `every_revolutions`, or `at` [s].
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ImageFile {
    /// File name stem (`<name>_<step>.png`): 1 to 200 of letters, digits, `_` and `-`;
    /// default "image<k>".
    pub name: Option<String>,
    /// An image every this many simulated seconds, at least one time step (at most 100 000
    /// images a series).
    pub every: Option<f64>,
    /// An image every this many revolutions, > 0 (rotating tumblers).
    pub every_revolutions: Option<f64>,
    /// Images at these simulated times [s], within the run.
    pub at: Option<Vec<f64>>,
    /// Colouring: "species" (default), "speed", "orientation" (Janus faces) or "temperature"
    /// (heated scenes).
    pub color: Option<String>,
    /// "axial" (default: along the drum's axis) or "oblique".
    pub view: Option<String>,
    /// Image width in pixels, 64 to 8192; default 1280.
    pub width: Option<u32>,
    /// Image height in pixels, 64 to 8192; default 960.
    pub height: Option<u32>,
    /// Draw the wall particles; default true.
    pub show_walls: Option<bool>,
    /// Slice thickness around the axial middle, in particle diameters, > 0.
    pub slice_d: Option<f64>,
    /// Depth-averaged field map instead of spheres.
    pub field_map: Option<bool>,
    /// bed (default: the frame's own range) | walls (T0 to TW, dimensionless).
    pub temperature_scale: Option<String>,
    /// With the walls' scale: the scaled temperature at the top of the colour bar, in (0, 1].
    pub scaled_top: Option<f64>,
}

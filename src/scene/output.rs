//! What a run writes besides statistics: images (their options and schedule), VTK series and
//! checkpoints.

/// What the colour of a particle shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coloring {
    /// Categorical colour per species.
    Species,
    /// Speed |v| through viridis, 0 to the largest speed in the frame.
    Speed,
    /// Two faces per particle, split by the plane normal to its body z axis (Janus particles).
    Orientation,
    /// Temperature through viridis over the bed's range in the frame, in kelvin.
    Temperature,
}

impl std::str::FromStr for Coloring {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "species" => Ok(Coloring::Species),
            "speed" => Ok(Coloring::Speed),
            "orientation" => Ok(Coloring::Orientation),
            "temperature" => Ok(Coloring::Temperature),
            other => Err(format!(
                "unknown colouring \"{other}\"; known: species, speed, orientation, temperature"
            )),
        }
    }
}

/// The temperatures the colour bar spans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TemperatureScale {
    /// The bed's coldest to hottest particle in the frame [K].
    Bed,
    /// The initial bed temperature to the wall temperature, labelled (T − T0)/(TW − T0) from 0
    /// to 1, so that frames of a run, and runs of one study, compare.
    Walls,
}

impl std::str::FromStr for TemperatureScale {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "bed" => Ok(TemperatureScale::Bed),
            "walls" => Ok(TemperatureScale::Walls),
            other => Err(format!(
                "unknown temperature scale \"{other}\"; known: bed (its own range), walls (T0 to TW)"
            )),
        }
    }
}

/// Where the camera looks from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Along the container axis (−z), the reference's cross-section view.
    Axial,
    /// From above and to the side, 30° about y then 25° about x.
    Oblique,
}

impl std::str::FromStr for View {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "axial" => Ok(View::Axial),
            "oblique" => Ok(View::Oblique),
            other => Err(format!("unknown view \"{other}\"; known: axial, oblique")),
        }
    }
}

/// Largest image side kiln renders [px] (larger requests are refused at load).
pub const MAX_IMAGE_SIDE: u32 = 8192;

/// How to draw one image.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Image size [px], each side in 64..=MAX_IMAGE_SIDE.
    pub width: u32,
    pub height: u32,
    pub coloring: Coloring,
    pub view: View,
    /// Draw the wall particles (grey).
    pub show_walls: bool,
    /// Keep only particles whose centres lie within this slab thickness around the middle of
    /// the axial extent [m] (quasi-2D views); `None` keeps all.
    pub slice_thickness: Option<f64>,
    /// Draw the colouring's quantity averaged over the depth, binned in particle-sized cells,
    /// instead of spheres (axial view only). Species maps show the fraction of the first species.
    pub field_map: bool,
    /// The temperature colouring's range.
    pub temperature_scale: TemperatureScale,
    /// With the walls' scale: the (T − T0)/(TW − T0) at the top of the colour bar, in (0, 1]
    /// (1: the wall temperature; lower to see the pattern of a bed that has barely warmed).
    pub scaled_top: f64,
}

/// Why a top of the walls' scale is refused, if it is: outside (0, 1], or set (not 1) on
/// another scale. The scene's image series and `kiln render`/`kiln poincare` share it.
pub fn scaled_top_refusal(top: f64, scale: TemperatureScale) -> Option<&'static str> {
    if !(top > 0.0 && top <= 1.0) {
        Some("expected a scaled temperature (T - T0)/(TW - T0) in (0, 1] (1: the wall temperature)")
    } else if top != 1.0 && scale != TemperatureScale::Walls {
        Some(
            "the top is a point of the walls' scale: use it (temperature_scale = \"walls\", \
             --temperature-scale walls)",
        )
    } else {
        None
    }
}

impl Default for RenderOptions {
    /// 1280 × 960 (4:3 fits a drum cross-section and its legend), species, axial, walls shown.
    fn default() -> Self {
        RenderOptions {
            width: 1280,
            height: 960,
            coloring: Coloring::Species,
            view: View::Axial,
            show_walls: true,
            slice_thickness: None,
            field_map: false,
            temperature_scale: TemperatureScale::Bed,
            scaled_top: 1.0,
        }
    }
}

/// A series of snapshots written by `kiln run`: `<name>_<step>.png` at the given steps.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageSeries {
    /// File name stem.
    pub name: String,
    /// Steps at which to render (sorted, within the run).
    pub steps: Vec<u64>,
    pub options: RenderOptions,
}

/// A VTK series written by `kiln run`: `<name>_<step>.vtp` at the given steps, indexed by
/// `<name>.pvd`.
#[derive(Clone, Debug, PartialEq)]
pub struct VtkSeries {
    pub name: String,
    /// Steps at which to write (sorted, within the run).
    pub steps: Vec<u64>,
    /// Also write the contacts as line sets, `<name>_contacts_<step>.vtp`.
    pub contacts: bool,
    /// The particles' file extension: "vtp" (PolyData) or "vtu" (an unstructured grid of
    /// vertices, for readers without PolyData such as meshio).
    pub extension: &'static str,
}

/// Checkpoint interval when the scene sets none [wall-clock minutes].
pub const DEFAULT_CHECKPOINT_MINUTES: f64 = 10.0;

/// When and where a run writes its checkpoint (`checkpoint.json`): after every `every_steps`
/// steps and/or every `wall_seconds` of wall-clock time, whichever comes first.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoints {
    pub every_steps: Option<u64>,
    pub wall_seconds: Option<f64>,
    /// `None`: the output folder (wherever `--output` puts it).
    pub folder: Option<std::path::PathBuf>,
    /// How state files (checkpoints and the final state) are written.
    pub format: StateFormat,
}

/// `[output] state_format`: JSON (`state.json`, readable anywhere, ~840 bytes a particle) or
/// MessagePack (`state.msgpack`, the same keys, ~590 bytes a particle and 40 % less time to
/// write and read at 10⁶ particles; floats exact either way); `auto` picks MessagePack from
/// [`MSGPACK_FROM_PARTICLES`] particles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StateFormat {
    #[default]
    Auto,
    Json,
    MessagePack,
}

/// Particles from which `state_format = "auto"` writes MessagePack.
pub const MSGPACK_FROM_PARTICLES: usize = 100_000;

impl StateFormat {
    /// Whether a state of `particles` particles is written as MessagePack.
    pub fn msgpack_for(self, particles: usize) -> bool {
        match self {
            StateFormat::Auto => particles >= MSGPACK_FROM_PARTICLES,
            StateFormat::Json => false,
            StateFormat::MessagePack => true,
        }
    }
}

/// `[output] mixing_cell_d`, `mixing_min_particles`: the mixing measures' scale of scrutiny
/// (used by `analysis::mixing`).
/// The scale of scrutiny: the sampling cells and which of them count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleScale {
    /// Edge of the square sampling cells over the x–y cross-section [m] (all depths together).
    pub cell: f64,
    /// Cells holding fewer of the pair's particles are not sampled (a concentration of one or
    /// two particles is noise, not mixing).
    pub min_particles: usize,
}

/// Default scale of scrutiny: cells of 4 largest-particle diameters.
pub const CELL_DIAMETERS: f64 = 4.0;
/// Default least particles per sampled cell.
pub const MIN_PER_CELL: usize = 5;

impl SampleScale {
    /// Cells of `diameters` particle diameters `d`.
    pub fn of_diameters(diameters: f64, d: f64, min_particles: usize) -> Self {
        SampleScale {
            cell: diameters * d,
            min_particles,
        }
    }
}

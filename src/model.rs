//! Run constants derived once from a scene and its particles, shared by the CPU reference and
//! the GPU: the pair table, masses, the periodic axis, the neighbour grid.

use glam::DVec3;

use crate::materials::{sphere_moment_of_inertia, Pair, PairTable};
use crate::scene::{Container, Scene};
use crate::state::Particles;

/// Neighbour-list skin as a fraction of the largest diameter (LIGGGHTS/LAMMPS drums use d/4).
pub const SKIN_FRACTION: f64 = 0.25;

pub use crate::state::Grid;

/// Derived constants of a run.
#[derive(Clone, Debug)]
pub struct Model {
    /// The scene's pair constants (species, then the wall).
    pub pairs: PairTable,
    /// Period of z [m] when the container is periodic along its axis.
    pub period_z: Option<f64>,
    /// Verlet skin [m].
    pub skin: f64,
    /// Smallest particle radius [m].
    pub min_radius: f64,
    pub grid: Grid,
    /// Per particle: inverse mass [1/kg] and inverse moment of inertia [1/(kg m²)]; zero for walls.
    pub inverse: Vec<(f64, f64)>,
    /// Per particle: 1 / (ρ c V) [K/J]; zero for walls (held at their temperature) and
    /// without heat.
    pub inverse_heat_capacity: Vec<f64>,
    /// The scene's planar walls.
    pub planes: Vec<crate::scene::Plane>,
}

impl Model {
    /// The constants of a run continuing from `state`: its grid if it carries one (a resumed
    /// run), else a grid for its particles.
    pub fn for_state(scene: &Scene, state: &crate::state::SimState) -> Self {
        let mut model = Model::new(scene, &state.particles);
        if let Some(grid) = &state.grid {
            model.period_z = model
                .period_z
                .map(|_| grid.dims[2] as f64 * grid.cell_size.z);
            model.grid = grid.clone();
        }
        model
    }

    pub fn new(scene: &Scene, particles: &Particles) -> Self {
        let pairs = scene.pairs.clone();
        // Per particle from its body type, not from the particle's stored radius (a state file
        // stores the GPU's f32 radius), so a resumed run gets bit-identical masses.
        let free_body =
            |i: usize| (i < particles.n_free).then(|| pairs.body(particles.body[i] as usize));
        let inverse_heat_capacity = (0..particles.len())
            .map(|i| {
                free_body(i)
                    .and_then(|b| b.heat_capacity)
                    .map_or(0.0, |c| 1.0 / c)
            })
            .collect();
        let inverse = (0..particles.len())
            .map(|i| {
                free_body(i).map_or((0.0, 0.0), |b| {
                    (
                        1.0 / b.mass,
                        1.0 / sphere_moment_of_inertia(b.mass, b.radius),
                    )
                })
            })
            .collect();
        let r_max = scene.max_radius();
        let r_min = scene
            .species
            .iter()
            .map(|s| s.radius)
            .fold(f64::INFINITY, f64::min);
        let skin = SKIN_FRACTION * 2.0 * r_max;
        let reach = 2.0 * r_max + skin;
        let period_z = scene.container.periodic_length();
        let grid = grid_for(scene, particles, reach, period_z);
        // The period is a whole number of cells of f32 size (within 6e-8 of the container's
        // length): the GPU wraps cell indices, the CPU reference wraps by this period.
        let period_z = period_z.map(|_| grid.dims[2] as f64 * grid.cell_size.z);
        Model {
            pairs,
            period_z,
            skin,
            min_radius: r_min,
            grid,
            inverse,
            inverse_heat_capacity,
            planes: scene.planes.clone(),
        }
    }

    /// Number of body types (species + 1, the wall).
    pub fn n_body_types(&self) -> usize {
        self.pairs.len()
    }

    /// Pair constants of two body types.
    pub fn pair(&self, a: u32, b: u32) -> &Pair {
        self.pairs.pair(a as usize, b as usize)
    }
}

/// Pairs allocated per free particle before a rebuild has counted them. Each pair is stored
/// once, by its lower id: a dense bed lists about 10 neighbours within 1.25 d (the initial
/// lattice 12), walls included, so about 5 pairs per particle; a bed that lists more grows the
/// pair buffers at that rebuild (to [`PAIR_GROWTH`] times what it needs).
pub const PAIRS_PER_PARTICLE: f64 = 6.0;
/// Head room of the pair buffers when a rebuild grows them.
pub const PAIR_GROWTH: f64 = 1.25;

/// Pairs to allocate for `n_free` free particles and `contacts` open contacts to upload.
pub fn initial_pair_capacity(n_free: u64, contacts: u64) -> u64 {
    ((PAIRS_PER_PARTICLE * n_free as f64).ceil() as u64).max(contacts) + 1
}

fn grid_for(scene: &Scene, particles: &Particles, reach: f64, period_z: Option<f64>) -> Grid {
    // Bounds of the initial particles (walls included) with two reaches of margin, which
    // covers a rotating container (its walls sweep a circle no wider than its bounding square).
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in &particles.position {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if let Container::Tumbler { diameter, .. } = scene.container {
        let h = diameter / 2.0 + 2.0 * scene.max_radius();
        lo = lo.min(DVec3::new(-h, -h, lo.z));
        hi = hi.max(DVec3::new(h, h, hi.z));
    }
    if let Container::Hopper { width, height, .. } = scene.container {
        // From the catch floor to the top: where discharged grains go.
        lo = lo.min(DVec3::new(0.0, -height, lo.z));
        hi = hi.max(DVec3::new(width, height, hi.z));
    }
    lo -= DVec3::splat(2.0 * reach);
    hi += DVec3::splat(2.0 * reach);
    let count = |extent: f64| ((extent / reach).floor() as u32).max(1);
    let mut dims = [count(hi.x - lo.x), count(hi.y - lo.y), count(hi.z - lo.z)];
    let mut cell_size = DVec3::new(
        (hi.x - lo.x) / dims[0] as f64,
        (hi.y - lo.y) / dims[1] as f64,
        (hi.z - lo.z) / dims[2] as f64,
    );
    if let Some(period) = period_z {
        // Cells tile the period; with fewer than 3 of them the neighbour scan visits only the
        // distinct ones (see neighbors.wgsl).
        dims[2] = ((period / reach).floor() as u32).max(1);
        cell_size.z = period / dims[2] as f64;
        lo.z = 0.0;
    }
    // The GPU keeps positions as a cell and an offset within it (common.wgsl): origin and cell
    // size are f32 values, so that the host's f64 position origin + cell·size + offset is exact
    // and a state survives download and upload unchanged.
    let f32_exact = |v: DVec3| v.as_vec3().as_dvec3();
    Grid {
        origin: f32_exact(lo),
        cell_size: f32_exact(cell_size),
        dims,
    }
}

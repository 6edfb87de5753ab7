// Shared structs of every kiln pass. Mirrored by `src/gpu/params.rs` and
// `src/laws/pair.rs`; `tests/shader_layout.rs` checks sizes and offsets against naga.

// Run-constant parameters of the step (uniform).
struct StepParams {
    gravity: vec3<f32>,        // [m/s^2]
    dt: f32,                   // time step [s]
    grid_origin: vec3<f32>,    // lower corner of the cell grid [m]
    n_cells: u32,
    cell_size: vec3<f32>,      // cell edges [m] (each >= largest contact range + skin)
    period_z: f32,             // period of z when periodic_z == 1 [m]
    grid_dims: vec3<u32>,      // cells along x, y, z
    periodic_z: u32,
    n_free: u32,               // integrated particles: 0..n_free
    n_total: u32,              // free + wall particles
    n_faces: u32,              // species + 1 (the wall) + one face B per Janus species
    skin: f32,                 // neighbour-list skin [m]
    n_replicas: u32,           // independent scenes stepped together (a sweep); 1 for a run
    replica_cells: u32,        // grid cells along x per replica (replica r's start at r times this)
    companion_factor: f32,     // the companion temperature field's factor on every conductivity
}

// Per-step values (uniform, one 256-byte entry per step of a batch, dynamic offset).
struct StepClock {
    wall_clock: u32,           // this step's first entry of `wall_clock` (one per replica)
    plane_time: f32,           // simulated time at the start of this step (planar walls) [s]
    statistics: u32,           // 1 on a batch's last step, whose totals reduce.wgsl reads
}

// The particles of one replica: its free particles and its wall particles, each a contiguous
// range of ids. A run is one replica; a sweep steps several scenes in one state, replica r's
// cells r * replica_cells cells along x from the grid origin, so no two replicas touch.
struct Replica {
    free_start: u32,
    free_count: u32,
    wall_start: u32,
    wall_count: u32,
}

// The position voxels by which replica `r` is displaced from the grid origin (exact: whole cells).
fn replica_shift(r: u32) -> vec3<i32> {
    return vec3<i32>(i32(r * params.replica_cells) * POSITION_SUBCELLS, 0, 0);
}

// A planar wall (see laws/plane.rs): its point at time 0 as a position voxel and offset, its
// motion, and its extent.
struct Plane {
    voxel: vec4<i32>,          // xyz: the point's position voxel
    offset: vec4<f32>,         // xyz: the point's offset in it [m]; w: temperature [K] (< 0: none)
    normal: vec4<f32>,         // xyz: unit normal towards the particles; w: half side along axis (< 0: infinite)
    axis: vec4<f32>,           // xyz: in-plane unit axis of a rectangle; w: half side along normal x axis [m]
    velocity: vec4<f32>,       // xyz: translation velocity while moving [m/s]; w: moves_from [s]
    motion: vec4<f32>,         // x: moves_until [s]
    spin: vec4<f32>,           // xyz: unit axis of a turning wall; w: angular velocity [rad/s] (0: none)
    lever: vec4<f32>,          // xyz: the point at time 0 less the turn's centre [m]
}

// Constants of a contact between two body types (species or wall).
struct PairParams {
    e_star: f32,               // E*, eq. 2.5 [Pa]
    g_star: f32,               // G* [Pa]
    mu: f32,                   // friction coefficient
    yield_pressure: f32,       // p_y [Pa], read when plastic == 1
    plastic: u32,
    damping: f32,              // c0 E*/(1-nu^2), eq. 2.32 [Pa s]
    conductance: f32,          // Hc / a = 2 k_s (eq. 2.33), wall ratio folded in [W/(m K)]
    surface_energy: f32,       // Gamma [J/m^2]; 0 = no adhesion
}

// Reduced statistics of one batch (see reduce.wgsl).
struct Reduced {
    kinetic_translational: f32, // [J], free particles, half-step velocities
    kinetic_rotational: f32,    // [J]
    mass: f32,                  // [kg]
    com_x: f32,                 // mass-weighted sums of x and y [kg m]
    com_y: f32,
    max_overlap: f32,           // [m]
    max_displacement: f32,      // since the last neighbour-list build, all particles [m]
    max_speed: f32,             // all particles [m/s]
    contacts: u32,              // contacts with positive overlap
    non_finite: u32,            // particles with a non-finite position or velocity
    first_non_finite: u32,      // smallest such particle id (0xffffffff when none)
    temperature_sum: f32,       // sum of free particles' temperatures [K]
    heat_content: f32,          // sum of C_i T_i over free particles [J]
    max_thermal_ratio: f32,     // max over particles of dt * sum(Hc) / C_i (eq. 2.35)
    companion_temperature_sum: f32, // the companion field's sum over free particles [K]
}

// A pair's partner word: the partner's id, and in the top bit whether the pair's contact was
// open after the last step (its history and effect entries not zero), so that contact_forces
// skips the many listed pairs that are apart without loading their history. The bit changes
// only when a contact forms or ends; a rebuild carries it with the history. Mirrored by
// `PAIR_OPEN` in src/gpu/state.rs, emitted into the prelude.

fn partner_id(word: u32) -> u32 {
    return word & ~PAIR_OPEN;
}

// Whether no component is infinite or NaN (exponent bits not all set).
fn is_finite_vec(v: vec3<f32>) -> bool {
    let bits = bitcast<vec3<u32>>(v) & vec3<u32>(0x7f800000u);
    return all(bits != vec3<u32>(0x7f800000u));
}

// Minimum image of a separation vector along the periodic axis.
fn minimum_image(d: vec3<f32>) -> vec3<f32> {
    var r = d;
    if (params.periodic_z == 1u) {
        r.z = r.z - params.period_z * round(r.z / params.period_z);
    }
    return r;
}

// Positions are a voxel and an offset within it: x = grid_origin + voxel * voxel_size() +
// offset, offset in [0, voxel_size()), the voxels POSITION_SUBCELLS to a grid cell's edge. A
// step adds v dt to the offset, so it is resolved to the f32 spacing of the voxel (a 256th of
// the cell), not of the absolute coordinate; a carry moves whole voxels (exact: Sterbenz).
// Along a periodic axis the voxel index wraps and the period is grid_dims.z * cell_size.z.
// POSITION_SUBCELLS and POSITION_SUBCELL_BITS come from the prelude (src/gpu/state.rs).

// Voxel edges [m] (a power-of-two fraction of the cell size: exact).
fn voxel_size() -> vec3<f32> {
    return params.cell_size / f32(POSITION_SUBCELLS);
}

// The texel of particle i in the position mirrors (src/gpu/mirrors.rs): `pos_mirror` holds
// `pos[i]` and `pos_cell_mirror` `pos_cell[i]`, read by the binning, the neighbour visits and
// contact_forces, written by integrate.
fn mirror_texel(i: u32) -> vec2<i32> {
    return vec2<i32>(i32(i & (MIRROR_WIDTH - 1u)), i32(i >> MIRROR_SHIFT));
}

// Voxels along the periodic axis.
fn periodic_voxels() -> i32 {
    return i32(params.grid_dims.z) * POSITION_SUBCELLS;
}

// The separation x_j - x_i, minimum image along the periodic axis, accurate to the f32 spacing
// of the separation itself.
fn separation(ci: vec3<i32>, oi: vec3<f32>, cj: vec3<i32>, oj: vec3<f32>) -> vec3<f32> {
    return minimum_image(vec3<f32>(voxel_difference(ci, cj)) * voxel_size() + (oj - oi));
}

// The voxel index difference cj - ci, wrapped to the nearest image along the periodic axis:
// dc - n round(dc / n) for voxels wrapped into [0, n) (|dc| < n; a half period, a tie, stays),
// in integers. (A float-to-integer conversion saturates, and LLVM scalarises it on x86 without
// AVX-512: eight conversions and NaN tests per vector, 5 % of contact_forces on lavapipe.)
fn voxel_difference(ci: vec3<i32>, cj: vec3<i32>) -> vec3<i32> {
    var dc = cj - ci;
    if (params.periodic_z == 1u) {
        let n = periodic_voxels();
        dc.z = dc.z - select(0, n, 2 * dc.z > n) + select(0, n, 2 * dc.z < -n);
    }
    return dc;
}

struct PairSeparation {
    d: vec3<f32>,     // x_j - x_i, minimum image [m]
    overlap: f32,     // r_i + r_j - |d| [m]
}

// A pair's separation and overlap. The overlap is formed as (R² − |d|²)/(R + |d|), R = r_i + r_j,
// with |d|² split into the voxel part v²·Σdc² (an exact integer times a constant) and the
// offset part, so that it does not inherit the f32 spacing of |d| ≈ R (1.5e-11 m for 100 µm
// spheres, 1/190 of a JKR neck): its rounding stays constant while neither particle changes
// voxel, and the step-to-step change of the overlap is resolved to the offsets' spacing.
fn pair_separation(ci: vec3<i32>, oi: vec3<f32>, ri: f32, cj: vec3<i32>, oj: vec3<f32>, rj: f32) -> PairSeparation {
    let dc = voxel_difference(ci, cj);
    let v = voxel_size();
    let h = vec3<f32>(dc) * v;
    let l = oj - oi;
    let d = h + l;
    let radius_sum = ri + rj;
    if (params.periodic_z == 1u && abs(d.z) > 0.5 * params.period_z) {
        // A period of fewer than three cells: take the nearest image in f32.
        let m = minimum_image(d);
        return PairSeparation(m, radius_sum - length(m));
    }
    let voxel_part = dot(vec3<f32>(dc * dc), v * v); // dc² exact while |dc| < 4096
    let q = (radius_sum * radius_sum - voxel_part) - dot(2.0 * h + l, l);
    return PairSeparation(d, q / (radius_sum + length(d)));
}

// The absolute position (statistics only: it has the absolute coordinate's spacing).
fn absolute_position(c: vec3<i32>, o: vec3<f32>) -> vec3<f32> {
    return params.grid_origin + relative_position(c, o);
}

// The position relative to the grid origin (the skin check: the coordinate's spacing).
fn relative_position(c: vec3<i32>, o: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(c) * voxel_size() + o;
}

struct PositionParts {
    voxel: vec3<i32>,
    offset: vec3<f32>,
}

// A voxel and an offset within [-1, 2) voxels of it, as the voxel holding the point and an
// offset in [0, voxel_size()): the one form the host's split of the composed position gives
// back (state files), so a state read back and uploaded again is the same bits. The quotient's
// rounding can leave an offset a hair below 0 or at a voxel's edge; a point that rounds onto
// the edge moves onto it (by under one f32 spacing of the voxel size).
fn canonical_position(voxel: vec3<i32>, offset: vec3<f32>) -> PositionParts {
    let v = voxel_size();
    let below = offset < vec3<f32>(0.0);
    var c = select(voxel, voxel - vec3<i32>(1), below);
    var o = select(offset, offset + v, below);
    let beyond = o >= v;
    c = select(c, c + vec3<i32>(1), beyond);
    o = select(o, o - v, beyond);
    return PositionParts(c, o);
}

// Splits a position given relative to the grid origin into its voxel and the offset in it.
fn split_position(relative: vec3<f32>) -> PositionParts {
    let c = floor(relative / voxel_size());
    return canonical_position(vec3<i32>(c), relative - c * voxel_size());
}

// An integral f32 of magnitude below 2^22 as an i32, exactly: adding 1.5 * 2^23 puts the
// integer in the low mantissa bits. (`vec3<i32>(x)` saturates and is scalarised on x86, see
// `voxel_difference`.) A step's whole voxels are far below the bound.
fn small_integral_to_i32(x: vec3<f32>) -> vec3<i32> {
    return bitcast<vec3<i32>>(x + vec3<f32>(12582912.0)) - vec3<i32>(0x4B400000);
}

// Adds a displacement to a position: into the offset, then whole voxels carried into the
// index (the subtraction of one voxel is exact), wrapped along the periodic axis.
fn displace(voxel: vec3<i32>, offset: vec3<f32>, step: vec3<f32>) -> PositionParts {
    let o = offset + step;
    let k = floor(o / voxel_size());
    let parts = canonical_position(voxel + small_integral_to_i32(k), o - k * voxel_size());
    var c = parts.voxel;
    if (params.periodic_z == 1u) {
        // The voxel was in [0, n) and a step moves far less than a period: one add or subtract
        // wraps it (an integer modulo is eight divisions per vector; and a branch around a
        // fallback would not help: gallivm runs a block whose lanes are all off, masked).
        let n = periodic_voxels();
        c.z = c.z + select(0, n, c.z < 0) - select(0, n, c.z >= n);
    }
    return PositionParts(c, parts.offset);
}

fn pair_index(a: u32, b: u32) -> u32 {
    return a * params.n_faces + b;
}

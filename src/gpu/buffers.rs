//! The GPU buffers of a simulation: one storage buffer per field (structure of arrays), named
//! by [`Buffer`], each with a [`Role`]. The kernels bind them by these names (`kernels.rs`
//! generates the WGSL declarations from the same enum); their contents are uploaded by
//! `upload.rs` and read back by `readback.rs`.

use std::ops::Index;

/// What a buffer holds, for the reader and for what survives a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Fixed for the run: parameters, body types, pair constants, wall shape.
    Constant,
    /// The simulation's state: particles, neighbour lists and the contacts' histories. A state
    /// file is read from these.
    State,
    /// Rewritten within a step or a rebuild before anything reads it (the pairs' effects, cell
    /// sort, new lists, reduction partials).
    Scratch,
    /// Read back by the host: reduced statistics, guard flags, the contact duration histogram.
    Diagnostic,
}

macro_rules! buffers {
    ($($variant:ident $name:literal $role:ident $ty:literal: $doc:literal,)*) => {
        /// Every buffer of a simulation.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Buffer {
            $(#[doc = $doc] $variant,)*
        }

        impl Buffer {
            /// All buffers, in declaration order.
            pub const ALL: &'static [Buffer] = &[$(Buffer::$variant,)*];

            /// The WGSL variable name (also the wgpu label).
            pub fn name(self) -> &'static str {
                match self { $(Buffer::$variant => $name,)* }
            }

            /// What the buffer holds.
            pub fn role(self) -> Role {
                match self { $(Buffer::$variant => Role::$role,)* }
            }

            /// The WGSL type of its declaration.
            pub fn wgsl_type(self) -> &'static str {
                match self { $(Buffer::$variant => $ty,)* }
            }
        }
    };
}

buffers! {
    Params "params" Constant "StepParams": "Run constants of the step (`StepParams`).",
    Body "body" Constant "array<u32>": "Body type per particle: species, or the wall.",
    Pairs "pairs" Constant "array<PairParams>": "Pair constants, faces × faces (a face per body type, then the Janus faces B).",
    BodyFaces "body_faces" Constant "array<u32>": "Per body type: the index of its face B (Janus species), else 0.",
    Planes "planes" Constant "array<Plane>": "Planar walls (scenes with planes; else one dummy).",
    PlanePairs "plane_pairs" Constant "array<PairParams>": "Face × planar wall pair constants.",
    WallRef "wall_ref" Constant "array<vec4<f32>>": "Wall particles at container angle 0 (xyz), their replica (w).",
    Replicas "replicas" Constant "array<Replica>": "Per replica: its ranges of free and wall particles (one for a run).",
    WallClock "wall_clock" Constant "array<vec4<f32>>": "Per step of a batch, per replica: its container's cos, sin (of the angle after the step) and angular velocity; written before each batch.",
    Pos "pos" State "array<vec4<f32>>": "Offset xyz within the position cell [m], radius [m].",
    PosCell "pos_cell" State "array<vec4<i32>>": "Position cell xyz (see `separation` in common.wgsl).",
    Vel "vel" State "array<vec4<f32>>": "Velocity xyz [m/s] (half step), 1/m [1/kg].",
    Omega "omega" State "array<vec4<f32>>": "Spin xyz [rad/s] (half step), 1/I [1/(kg m²)].",
    Quat "quat" State "array<vec4<f32>>": "Orientation quaternion (x, y, z, w).",
    Temp "temp" State "array<vec4<f32>>": "Temperature as a large and a small part [K], 1/C [K/J].",
    TempCompanion "temp_companion" State "array<vec2<f32>>": "The companion field's temperature as a large and a small part [K] (scenes with `[heat.companion]`; else one dummy).",
    PosBuild "pos_build" State "array<vec4<f32>>": "Position relative to the grid origin at the last list build [m] (the skin check only: f32 spacing of the coordinate).",
    PairStart "pair_start" State "array<u32>": "Per free particle i, its first owned pair (pairs with higher ids, walls included); entry n_free ends the last.",
    PairPartner "pair_partner" State "array<u32>": "Per pair, the partner (the higher id), sorted within each owner.",
    RefStart "ref_start" State "array<u32>": "Per free particle j, its first entry in `ref_pair`; entry n_free ends the last.",
    RefPair "ref_pair" State "array<u32>": "The pairs that list j as partner, by owner id (the lower ids j gathers from).",
    HistA "hist_a" State "array<vec4<f32>>": "Packed history `a` per pair (laws/history.rs).",
    HistB "hist_b" State "array<vec4<u32>>": "Packed history `b` per pair.",
    HistC "hist_c" State "array<vec2<f32>>": "Packed history `c` per pair (adhesive scenes; else one dummy).",
    PlaneHistA "plane_hist_a" State "array<vec4<f32>>": "Packed history `a` per planar wall and free particle.",
    PlaneHistB "plane_hist_b" State "array<vec4<u32>>": "Packed history `b` per planar wall and free particle.",
    PlaneHistC "plane_hist_c" State "array<vec2<f32>>": "Packed history `c` per planar wall and free particle (adhesive).",
    PairForce "pair_force" Scratch "array<vec4<f32>>": "Per pair: the contact's force on the owner (the partner takes its opposite), overlap. During a rebuild: the old histories' `a`, on their way to the new pairs.",
    PairTorque "pair_torque" Scratch "array<vec4<f32>>": "Per pair: the contact's torque on the partner. During a rebuild: the old histories' `b` (its bits).",
    PairHeat "pair_heat" Scratch "array<vec2<f32>>": "Per pair: heat flow into the owner Q [W] (the partner takes −Q), conductance Hc [W/K] (heated scenes). During a rebuild: the old histories' `c` (adhesive scenes).",
    PairHeatCompanion "pair_heat_companion" Scratch "array<f32>": "Per pair: the companion field's heat flow into the owner [W] (scenes with `[heat.companion]`).",
    OwnEffect "own_effect" Scratch "array<vec4<f32>>": "Per free particle, the sum over its owned pairs: force + deepest overlap, torque + contacts, heat (Q, Hc, -, the companion's Q); after `integrate`, the step's totals for the statistics in the w's of [0] and [1] (deepest overlap, open contacts) and [2].z (thermal ratio).",
    PlaneEffect "plane_effect" Scratch "array<vec4<f32>>": "Per free particle, the planar walls' sum: force + deepest overlap, torque + contacts, heat (Q, Hc, the companion's Q).",
    PairCount "pair_count" Scratch "array<u32>": "Owned pairs per free particle, counted by a rebuild.",
    RefCount "ref_count" Scratch "array<u32>": "Lower free neighbours per free particle, counted by a rebuild.",
    PairStartNew "pair_start_new" Scratch "array<u32>": "`pair_start` being built.",
    PairPartnerNew "pair_partner_new" Scratch "array<u32>": "`pair_partner` being built.",
    CellCount "cell_count" Scratch "array<atomic<u32>>": "Particles per cell.",
    CellStart "cell_start" Scratch "array<u32>": "Prefix sum of the cell counts.",
    CellOf "cell_of" Scratch "array<u32>": "Cell of each particle.",
    CellRank "cell_rank" Scratch "array<u32>": "Rank of each particle within its cell.",
    CellSorted "cell_sorted" Scratch "array<u32>": "Particle ids sorted by cell.",
    Partials "partials" Scratch "array<Reduced>": "Per replica, the partial reductions of its runs of `REDUCE_CHUNK` particles.",
    Reduced "reduced" Diagnostic "array<Reduced>": "The batch's reduced statistics, per replica.",
    Flags "flags" Diagnostic "array<atomic<u32>>": "Guards: [1] first non-finite contact; [2] pairs and [3] partner listings counted by the last rebuild.",
    ContactTimes "contact_times" Diagnostic "array<atomic<u32>>": "Wall-contact durations, power-of-two bins, per replica.",
}

/// Bins of the wall-contact duration histogram: bin b counts contacts of 2^b to 2^(b+1) − 1 steps.
pub const CONTACT_TIME_BINS: usize = 32;

/// The buffers of one simulation, indexed by [`Buffer`].
pub struct GpuBuffers {
    buffers: Vec<wgpu::Buffer>,
}

impl GpuBuffers {
    /// Creates every buffer from its initial contents (`contents(b)`; contents shorter than
    /// 16 bytes, empty ones included, are padded with zeros to 16, so every binding is valid
    /// and every buffer holds at least 16 bytes).
    pub fn new(device: &wgpu::Device, mut contents: impl FnMut(Buffer) -> Vec<u8>) -> Self {
        use wgpu::util::DeviceExt;
        let usage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::UNIFORM
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST;
        let buffers = Buffer::ALL
            .iter()
            .map(|&b| {
                let bytes = contents(b);
                let mut bytes = bytes;
                if bytes.len() < 16 {
                    bytes.resize(16, 0);
                }
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(b.name()),
                    contents: &bytes,
                    usage,
                })
            })
            .collect();
        GpuBuffers { buffers }
    }
}

impl Index<Buffer> for GpuBuffers {
    type Output = wgpu::Buffer;
    fn index(&self, b: Buffer) -> &wgpu::Buffer {
        &self.buffers[b as usize]
    }
}

/// Longest batch: steps recorded into one submission and read back once (the wall-clock
/// buffer holds one entry a step of a batch).
pub const MAX_BATCH: u64 = 256;

/// The top bit of a pair's partner word (`pair_partner`): the pair's contact was open after the
/// last step (mirror of `PAIR_OPEN` in common.wgsl). The partner's id is the word without it.
pub const PAIR_OPEN: u32 = 1 << 31;

/// The partner's id in a partner word.
pub fn partner_id(word: u32) -> u32 {
    word & !PAIR_OPEN
}

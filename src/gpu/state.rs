//! The GPU state of a simulation: its buffers and sizes, uploaded from a host [`SimState`] and
//! downloaded back into one. Contact histories go through `laws::history`'s packing.

use glam::{DQuat, DVec3, IVec3, IVec4, Vec2, Vec4};

use super::buffers::MAX_BATCH;
pub use super::buffers::{partner_id, PAIR_OPEN};
use super::buffers::{Buffer, GpuBuffers, CONTACT_TIME_BINS};
use super::context::{GpuContext, GpuError};
pub use super::frame::{PositionFrame, POSITION_SUBCELLS};
use super::mirrors::ParticleMirrors;
use super::params::{
    storage_bytes, uniform_bytes, PairParams, Plane as GpuPlane, Reduced, StepParams,
};
use super::readback::read_buffer;
use super::replicas::ReplicaLayout;
use crate::laws::history::{
    history_age, history_is_open, pack_history, unpack_history, PackedHistory,
};
use crate::model::Model;
use crate::state::{PairHistory, Particles, SimState};

/// Packed histories as their three GPU buffers hold them (`laws::history`'s layout); `c` is a
/// placeholder in scenes without adhesion.
pub struct PairHistories {
    pub a: Vec<Vec4>,
    pub b: Vec<[u32; 4]>,
    pub c: Vec<Vec2>,
}

impl PairHistories {
    fn zeros(n: usize, adhesive: bool) -> Self {
        PairHistories {
            a: vec![Vec4::ZERO; n],
            b: vec![[0; 4]; n],
            c: vec![Vec2::ZERO; if adhesive { n } else { 0 }],
        }
    }

    fn set(&mut self, k: usize, p: &PackedHistory) {
        self.a[k] = Vec4::from_array(p.a);
        self.b[k] = p.b;
        if let Some(c) = self.c.get_mut(k) {
            *c = Vec2::from_array(p.c);
        }
    }

    /// The packed history at `k` (its `c` zero where there is none).
    pub fn get(&self, k: usize) -> PackedHistory {
        PackedHistory {
            a: self.a.get(k).copied().unwrap_or(Vec4::ZERO).to_array(),
            b: self.b.get(k).copied().unwrap_or([0; 4]),
            c: self.c.get(k).copied().unwrap_or(Vec2::ZERO).to_array(),
        }
    }
}

/// A simulation's buffers and the sizes the kernels were built for.
pub struct GpuState {
    pub buffers: GpuBuffers,
    pub n_free: u32,
    pub n_total: u32,
    /// Entries of the per-pair buffers.
    pub pair_capacity: u32,
    pub n_cells: u32,
    /// Whether temperatures are kept (heated scenes).
    pub heated: bool,
    /// Whether a companion temperature field is kept (`[heat.companion]`).
    pub companion: bool,
    /// Planar walls.
    pub n_planes: u32,
    /// How positions are split into cells and offsets.
    pub frame: PositionFrame,
    /// The scenes it holds (one for a run).
    pub replicas: ReplicaLayout,
    /// Texture copies of `pos` and `pos_cell` for the partners' reads (`mirrors.rs`).
    pub mirrors: ParticleMirrors,
}

fn bytes<T: bytemuck::Pod>(items: &[T]) -> Vec<u8> {
    bytemuck::cast_slice(items).to_vec()
}

impl GpuState {
    /// Uploads a state, with room for `pair_capacity` pairs (at least its open contacts). The
    /// contacts' histories are laid out as "old" pairs holding only the open contacts, so that
    /// the first neighbour build carries them by pair. `adhesive`: the kernels adhere
    /// (`KernelConstants::adhesion`), so the third history buffer gets an entry per pair (one
    /// dummy element otherwise).
    pub fn new(
        device: &wgpu::Device,
        params: &StepParams,
        model: &Model,
        state: &SimState,
        replicas: &ReplicaLayout,
        adhesive: bool,
        pair_capacity: u64,
    ) -> Self {
        let p: &Particles = &state.particles;
        // Ids fit below the PAIR_OPEN bit: 2^31 particles would need a 32 GiB position
        // buffer, beyond any adapter's binding.
        debug_assert!((p.len() as u64) < PAIR_OPEN as u64);
        // (Contacts out of range are refused with a reason by the state file's checks.)
        let mut open: Vec<&PairHistory> = state
            .contacts
            .iter()
            .filter(|c| (c.i as usize) < p.n_free && c.j > c.i && (c.j as usize) < p.len())
            .collect();
        open.sort_by_key(|c| (c.i, c.j));
        let pairs = (pair_capacity.max(open.len() as u64 + 1)) as usize;
        let heated = !p.temperature.is_empty();
        let companion = heated && !p.companion_temperature.is_empty();
        let f = |x: f64| x as f32;
        // A temperature as the GPU holds it, (large part, small part): the split it held when
        // the state was written, if known (T − pending rounds back to exactly its f32 base).
        let split_temperature = |t: f64, pending: Option<f64>| {
            let hi = (t - pending.unwrap_or(0.0)) as f32;
            [hi, pending.map_or((t - hi as f64) as f32, f)]
        };
        let inverse = |i: usize| (f(model.inverse[i].0), f(model.inverse[i].1));

        // Open contacts as the old pairs (owner-major, sorted by partner).
        let mut pair_start = vec![0u32; p.n_free + 1];
        let mut partner = vec![0u32; pairs];
        let mut hist = PairHistories::zeros(pairs, adhesive);
        for (k, c) in open.iter().enumerate() {
            pair_start[c.i as usize + 1] += 1;
            partner[k] = c.j | PAIR_OPEN; // open: the first build carries the bit
            hist.set(k, &pack_history(&c.history(), c.age));
        }
        for i in 0..p.n_free {
            pair_start[i + 1] += pair_start[i];
        }
        let frame = PositionFrame::of_grid(&model.grid);
        // Each position in its replica's own frame, then displaced by whole cells.
        let replica_of = replicas.replica_per_particle(p.len());
        let split: Vec<(IVec3, DVec3)> = p
            .position
            .iter()
            .zip(&replica_of)
            .map(|(&x, &r)| {
                let (voxel, offset) = frame.split(x);
                (voxel + replicas.replica_shift(r as usize), offset)
            })
            .collect();
        let offsets: Vec<Vec4> = (0..p.len())
            .map(|i| split[i].1.as_vec3().extend(f(p.radius[i])))
            .collect();
        let cells: Vec<IVec4> = split.iter().map(|(c, _)| c.extend(0)).collect();
        // Planar walls: their points split like positions (voxel + offset), so that a sphere's
        // distance from a plane is as precise as a pair's separation; histories per (wall,
        // particle), wall-major.
        let n_planes = model.planes.len();
        let planes: Vec<GpuPlane> = model
            .planes
            .iter()
            .map(|pl| {
                let (voxel, offset) = frame.split(pl.point);
                let (axis, half_u, half_v) = pl.rectangle.unwrap_or((DVec3::X, -1.0, -1.0));
                GpuPlane {
                    voxel: voxel.extend(0),
                    offset: offset.as_vec3().extend(f(pl.temperature.unwrap_or(-1.0))),
                    normal: pl.normal.as_vec3().extend(f(half_u)),
                    axis: axis.as_vec3().extend(f(half_v)),
                    velocity: pl.velocity.as_vec3().extend(f(pl.moves.0)),
                    motion: Vec4::new(f(pl.moves.1.min(f32::MAX as f64)), 0.0, 0.0, 0.0),
                    spin: pl.spin.map_or(Vec4::ZERO, |(axis, _, omega)| {
                        axis.as_vec3().extend(f(omega))
                    }),
                    lever: pl.spin.map_or(Vec4::ZERO, |(_, centre, _)| {
                        (pl.point - centre).as_vec3().extend(0.0)
                    }),
                }
            })
            .collect();
        let plane_slots = n_planes * p.n_free;
        let mut plane_hist = PairHistories::zeros(plane_slots, adhesive);
        for c in &state.plane_contacts {
            if c.j as usize >= n_planes || c.i as usize >= p.n_free {
                continue; // refused with a reason by the state file's checks
            }
            let slot = c.j as usize * p.n_free + c.i as usize;
            plane_hist.set(slot, &pack_history(&c.history(), c.age));
        }
        let zeros4 = vec![Vec4::ZERO; pairs];
        let per_free = vec![0u32; p.n_free.max(1)];
        let starts = vec![0u32; p.n_free + 1];
        let per_particle = vec![0u32; p.len().max(1)];
        let n_cells = params.n_cells as usize;
        let n_replicas = replicas.len();
        let n_partials = n_replicas * replicas.partials_per_replica();
        let contents = |b: Buffer| -> Vec<u8> {
            match b {
                Buffer::Params => uniform_bytes(params),
                Buffer::Body => bytes(&p.body),
                Buffer::Pairs => storage_bytes(&replicas.pairs),
                Buffer::BodyFaces => bytes(&replicas.body_faces),
                Buffer::Replicas => storage_bytes(&replicas.ranges),
                Buffer::WallClock => bytes(&vec![Vec4::ZERO; MAX_BATCH as usize * n_replicas]),
                Buffer::Planes if n_planes > 0 => storage_bytes(&planes),
                Buffer::PlanePairs if n_planes > 0 => storage_bytes(
                    &model
                        .pairs
                        .plane_pairs()
                        .iter()
                        .map(PairParams::from)
                        .collect::<Vec<_>>(),
                ),
                Buffer::PlaneHistA => bytes(&plane_hist.a),
                Buffer::PlaneHistB => bytes(&plane_hist.b),
                Buffer::PlaneHistC => bytes(&plane_hist.c),
                Buffer::PlaneEffect if n_planes > 0 => bytes(&vec![Vec4::ZERO; 3 * p.n_free]),
                Buffer::PlaneEffect => Vec::new(),
                Buffer::Planes | Buffer::PlanePairs => Vec::new(),
                Buffer::WallRef => bytes(
                    &p.wall_reference
                        .iter()
                        .zip(&replica_of[p.n_free..])
                        .map(|(r, &k)| r.as_vec3().extend(k as f32))
                        .collect::<Vec<_>>(),
                ),
                Buffer::Pos => bytes(&offsets),
                Buffer::PosBuild => bytes(
                    &p.position
                        .iter()
                        .map(|&x| (x - model.grid.origin).as_vec3().extend(0.0))
                        .collect::<Vec<_>>(),
                ),
                Buffer::PosCell => bytes(&cells),
                Buffer::Vel => bytes(
                    &(0..p.len())
                        .map(|i| p.velocity[i].as_vec3().extend(inverse(i).0))
                        .collect::<Vec<_>>(),
                ),
                Buffer::Omega => bytes(
                    &(0..p.len())
                        .map(|i| p.omega[i].as_vec3().extend(inverse(i).1))
                        .collect::<Vec<_>>(),
                ),
                Buffer::Quat => bytes(
                    &p.orientation
                        .iter()
                        .map(|q| Vec4::new(f(q.x), f(q.y), f(q.z), f(q.w)))
                        .collect::<Vec<_>>(),
                ),
                // (T = x + y with y small, 1/C, 0), see integrate.wgsl; heated scenes only.
                Buffer::Temp if heated => bytes(
                    &(0..p.len())
                        .map(|i| {
                            let pending = p.temperature_pending.get(i).copied();
                            let [hi, lo] = split_temperature(p.temperature[i], pending);
                            [hi, lo, f(model.inverse_heat_capacity[i]), 0.0]
                        })
                        .collect::<Vec<_>>(),
                ),
                Buffer::TempCompanion if companion => bytes(
                    &(0..p.len())
                        .map(|i| {
                            let pending = p.companion_temperature_pending.get(i).copied();
                            split_temperature(p.companion_temperature[i], pending)
                        })
                        .collect::<Vec<_>>(),
                ),
                Buffer::PairHeat if heated || adhesive => bytes(&vec![[0.0f32; 2]; pairs]),
                Buffer::PairHeatCompanion if companion => bytes(&vec![0.0f32; pairs]),
                Buffer::Temp
                | Buffer::PairHeat
                | Buffer::TempCompanion
                | Buffer::PairHeatCompanion => Vec::new(),
                Buffer::PairStart => bytes(&pair_start),
                Buffer::PairStartNew | Buffer::RefStart => bytes(&starts),
                Buffer::PairPartner => bytes(&partner),
                Buffer::PairPartnerNew | Buffer::RefPair => bytes(&vec![0u32; pairs]),
                Buffer::PairCount | Buffer::RefCount => bytes(&per_free),
                Buffer::HistA => bytes(&hist.a),
                Buffer::HistB => bytes(&hist.b),
                Buffer::HistC => bytes(&hist.c),
                Buffer::PairForce | Buffer::PairTorque => bytes(&zeros4),
                Buffer::OwnEffect => bytes(&vec![Vec4::ZERO; 3 * p.n_free.max(1)]),
                Buffer::CellCount => bytes(&vec![0u32; n_cells]),
                Buffer::CellStart => bytes(&vec![0u32; n_cells + 1]),
                Buffer::CellOf | Buffer::CellRank | Buffer::CellSorted => bytes(&per_particle),
                Buffer::Partials => storage_bytes(&vec![Reduced::default(); n_partials]),
                Buffer::Reduced => storage_bytes(&vec![Reduced::default(); n_replicas]),
                Buffer::Flags => bytes(&[0u32; 4]),
                Buffer::ContactTimes => bytes(&vec![0u32; CONTACT_TIME_BINS * n_replicas]),
            }
        };
        GpuState {
            buffers: GpuBuffers::new(device, contents),
            mirrors: ParticleMirrors::new(device, p.len() as u32, replicas.pairs.len() as u32),
            n_free: p.n_free as u32,
            n_total: p.len() as u32,
            pair_capacity: pairs as u32,
            n_planes: model.planes.len() as u32,
            n_cells: params.n_cells,
            heated,
            companion,
            frame,
            replicas: replicas.clone(),
        }
    }

    /// One buffer.
    pub fn buffer(&self, b: Buffer) -> &wgpu::Buffer {
        &self.buffers[b]
    }

    /// Downloads a whole buffer as raw bytes.
    pub fn download(&self, ctx: &GpuContext, b: Buffer) -> Result<Vec<u8>, GpuError> {
        let buffer = self.buffer(b);
        read_buffer(ctx, buffer, 0, buffer.size())
    }

    /// Downloads a whole buffer as elements of `T`.
    pub fn download_as<T: bytemuck::Pod>(
        &self,
        ctx: &GpuContext,
        b: Buffer,
    ) -> Result<Vec<T>, GpuError> {
        Ok(bytemuck::cast_slice(&self.download(ctx, b)?).to_vec())
    }

    /// Downloads the three parts of a set of histories (pairs' or planar walls').
    pub fn read_histories(
        &self,
        ctx: &GpuContext,
        parts: [Buffer; 3],
    ) -> Result<PairHistories, GpuError> {
        Ok(PairHistories {
            a: self.download_as(ctx, parts[0])?,
            b: self.download_as(ctx, parts[1])?,
            c: self.download_as(ctx, parts[2])?,
        })
    }

    /// Downloads the full state (particles and open contacts) at step `step`.
    pub fn read_state(&self, ctx: &GpuContext, step: u64) -> Result<SimState, GpuError> {
        let read4 = |b: Buffer| self.download_as::<Vec4>(ctx, b);
        let read_u32 = |b: Buffer| self.download_as::<u32>(ctx, b);
        let n = self.n_total as usize;
        let n_free = self.n_free as usize;
        let (pos, vel, omega, quat) = (
            read4(Buffer::Pos)?,
            read4(Buffer::Vel)?,
            read4(Buffer::Omega)?,
            read4(Buffer::Quat)?,
        );
        let v3 = |v: Vec4| v.truncate().as_dvec3();
        let cells = self.download_as::<IVec4>(ctx, Buffer::PosCell)?;
        // Each replica's positions in its own frame.
        let replica_of = self.replicas.replica_per_particle(n);
        let mut particles = Particles {
            n_free,
            position: (0..n)
                .map(|i| {
                    let shift = self.replicas.replica_shift(replica_of[i] as usize);
                    self.frame
                        .compose(cells[i].truncate() - shift, pos[i].truncate())
                })
                .collect(),
            velocity: vel[..n].iter().map(|&v| v3(v)).collect(),
            omega: omega[..n].iter().map(|&v| v3(v)).collect(),
            orientation: quat[..n]
                .iter()
                .map(|q| DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64))
                .collect(),
            radius: pos[..n].iter().map(|v| v.w as f64).collect(),
            body: read_u32(Buffer::Body)?[..n].to_vec(),
            wall_reference: read4(Buffer::WallRef)?[..n - n_free]
                .iter()
                .map(|&v| v3(v))
                .collect(),
            ..Particles::default()
        };
        // A temperature field held as (large part, small part, ...): T and the pending part.
        let joined = |parts: Vec<&[f32]>| -> (Vec<f64>, Vec<f64>) {
            let whole = parts.iter().map(|t| t[0] as f64 + t[1] as f64).collect();
            (whole, parts.iter().map(|t| t[1] as f64).collect())
        };
        if self.heated {
            let temp = self.download_as::<[f32; 4]>(ctx, Buffer::Temp)?;
            (particles.temperature, particles.temperature_pending) =
                joined(temp[..n].iter().map(|t| &t[..]).collect());
        }
        if self.companion {
            let temp = self.download_as::<[f32; 2]>(ctx, Buffer::TempCompanion)?;
            (
                particles.companion_temperature,
                particles.companion_temperature_pending,
            ) = joined(temp[..n].iter().map(|t| &t[..]).collect());
        }
        let (start, partner) = (read_u32(Buffer::PairStart)?, read_u32(Buffer::PairPartner)?);
        let hist = self.read_histories(ctx, [Buffer::HistA, Buffer::HistB, Buffer::HistC])?;
        let mut contacts = Vec::new();
        for i in 0..n_free {
            let (first, end) = (start[i] as usize, start[i + 1] as usize);
            for (k, &word) in partner.iter().enumerate().take(end).skip(first) {
                let j = partner_id(word);
                let packed = hist.get(k);
                if history_is_open(packed.b) {
                    contacts.push(PairHistory::new(
                        i as u32,
                        j,
                        &unpack_history(&packed),
                        history_age(packed.b),
                    ));
                }
            }
        }
        let mut plane_contacts = Vec::new();
        let n_planes = self.n_planes as usize;
        if n_planes > 0 {
            let plane_hist = self.read_histories(
                ctx,
                [Buffer::PlaneHistA, Buffer::PlaneHistB, Buffer::PlaneHistC],
            )?;
            for i in 0..n_free {
                for k in 0..n_planes {
                    let slot = k * n_free + i;
                    let packed = plane_hist.get(slot);
                    if history_is_open(packed.b) {
                        plane_contacts.push(PairHistory::new(
                            i as u32,
                            k as u32,
                            &unpack_history(&packed),
                            history_age(packed.b),
                        ));
                    }
                }
            }
        }
        Ok(SimState {
            step,
            particles,
            contacts,
            plane_contacts,
            grid: None,
        })
    }
}

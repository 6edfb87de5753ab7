//! The GPU simulation: records batches of steps into one submission (`batch.rs`), rebuilds
//! neighbour lists only when particles may have crossed half the skin, reads back reduced
//! statistics, and stops a run whose integration failed (`guards.rs`).
//!
//! One step is two passes, `contact_forces` then `integrate`. Forces do not depend on when
//! lists were rebuilt (pairs out of contact contribute exact zeros), so a run's results are the
//! same however its batches fall.

mod batch;
mod guards;
mod profile;

use glam::Vec4;

pub use guards::{StepError, OVERLAP_RUNAWAY_FRACTION};

use super::buffers::{Buffer, CONTACT_TIME_BINS};
use super::context::GpuContext;
use super::kernels::{GpuKernels, KernelBindGroups, KernelConstants};
use super::params::{Reduced, StepClock, StepParams};
use super::readback::read_buffer;
use super::replicas::ReplicaLayout;
use super::state::GpuState;
use crate::model::Model;
use crate::scene::Scene;
use crate::state::SimState;
use crate::stats::Stats;
use encase::ShaderType;

/// Positions [m], radii [m] and velocities [m/s] of the first particles of a simulation, and
/// what the first pair of particle 0 holds (`pair_force[0]`): the force of its first listed
/// contact as the last step evaluated it [N] and the overlap it was evaluated at [m] (zeros when that
/// contact is not open).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LeadingParticles {
    pub position: Vec<glam::DVec3>,
    pub radius: Vec<f64>,
    pub velocity: Vec<glam::DVec3>,
    pub first_contact_force: glam::DVec3,
    pub first_contact_overlap: f64,
}

/// The largest speed and displacement since the last list build of any particle of any
/// replica (what sizes the next batch).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Motion {
    max_speed: f32,
    max_displacement: f32,
}

pub use super::buffers::MAX_BATCH;
/// Shortest batch worth running on old lists; below it the lists are rebuilt first.
const MIN_BATCH: u64 = 8;
/// Bytes of the reduced statistics in their buffer.
fn reduced_bytes() -> u64 {
    Reduced::min_size().get()
}

/// Counters of the neighbour-list machinery.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ListCounters {
    /// Batches run so far (each ends with a reduction and a read-back).
    pub batches: u64,
    /// Neighbour-list rebuilds so far.
    pub rebuilds: u64,
    /// Batch ends at which some particle had moved more than half the skin since the last
    /// rebuild, so a contact could have been missed (should stay 0).
    pub skin_violations: u64,
    /// Pairs listed by the last rebuild.
    pub pairs: u64,
    /// Rebuilds that found more pairs than the pair buffers held, and grew them.
    pub pair_growths: u64,
}

/// A scene running on the GPU.
pub struct GpuSimulation<'a> {
    ctx: &'a GpuContext,
    kernels: GpuKernels,
    state: GpuState,
    params: StepParams,
    /// The kernels adhere (`KernelConstants::adhesion`): the third history buffer is per pair.
    adhesive: bool,
    /// Every replica's scene (one for a run); they share the first's time step, gravity and
    /// sub-models (`gpu::replicas::replica_key`).
    scenes: Vec<Scene>,
    model: Model,
    bind_groups: KernelBindGroups,
    clock: wgpu::Buffer,
    clock_group: wgpu::BindGroup,
    clock_stride: u64,
    readback: wgpu::Buffer,
    step: u64,
    rebuild_due: bool,
    /// What the list policy reads of the last batch, over all replicas.
    motion: Motion,
    /// The batch's statistics per replica.
    per_replica: Vec<Reduced>,
    counters: ListCounters,
    /// The sub-models its kernels were compiled with.
    constants: KernelConstants,
}

impl<'a> GpuSimulation<'a> {
    /// Uploads `state` and compiles the kernels for `scene`. Refuses a scene whose buffers or
    /// dispatches exceed the adapter's limits.
    pub fn new(ctx: &'a GpuContext, scene: &Scene, state: &SimState) -> Result<Self, StepError> {
        let pair_capacity = crate::model::initial_pair_capacity(
            state.particles.n_free as u64,
            state.contacts.len() as u64,
        );
        Self::with_pair_capacity(ctx, scene, state, pair_capacity)
    }

    /// [`Self::new`] with room for `pair_capacity` pairs at the start (the buffers grow at the
    /// first rebuild that lists more; a bed's results do not depend on it).
    pub fn with_pair_capacity(
        ctx: &'a GpuContext,
        scene: &Scene,
        state: &SimState,
        pair_capacity: u64,
    ) -> Result<Self, StepError> {
        // One scene is one replica.
        let model = Model::for_state(scene, state);
        let (model, layout) = super::replicas::joint_model(&[model], std::slice::from_ref(state));
        Self::build(
            ctx,
            vec![scene.clone()],
            model,
            layout,
            state,
            pair_capacity,
        )
    }

    /// Several scenes stepped together as replicas of one state (`gpu::replicas`), each from
    /// its state; all must have equal [`crate::gpu::replicas::replica_key`]s (checked by the
    /// caller) and be at the same step.
    pub fn with_replicas(
        ctx: &'a GpuContext,
        scenes: &[Scene],
        states: &[SimState],
    ) -> Result<Self, StepError> {
        Self::with_replicas_pair_capacity(ctx, scenes, states, None)
    }

    /// [`Self::with_replicas`] with room for `pair_capacity` pairs at the start (default: as
    /// [`Self::new`] sizes them for the joint state).
    pub fn with_replicas_pair_capacity(
        ctx: &'a GpuContext,
        scenes: &[Scene],
        states: &[SimState],
        pair_capacity: Option<u64>,
    ) -> Result<Self, StepError> {
        let models: Vec<Model> = scenes
            .iter()
            .zip(states)
            .map(|(scene, state)| Model::for_state(scene, state))
            .collect();
        let (model, layout) = super::replicas::joint_model(&models, states);
        let joint = layout.join(states);
        let pair_capacity = pair_capacity.unwrap_or_else(|| {
            crate::model::initial_pair_capacity(
                joint.particles.n_free as u64,
                joint.contacts.len() as u64,
            )
        });
        Self::build(ctx, scenes.to_vec(), model, layout, &joint, pair_capacity)
    }

    fn build(
        ctx: &'a GpuContext,
        scenes: Vec<Scene>,
        model: Model,
        layout: ReplicaLayout,
        state: &SimState,
        pair_capacity: u64,
    ) -> Result<Self, StepError> {
        let scene = &scenes[0];
        guards::check_limits(ctx, pair_capacity, state)?;
        let g = &model.grid;
        let params = StepParams {
            gravity: scene.gravity.as_vec3(),
            dt: scene.time.dt as f32,
            grid_origin: g.origin.as_vec3(),
            n_cells: g.dims.iter().product(),
            cell_size: g.cell_size.as_vec3(),
            period_z: model.period_z.unwrap_or(0.0) as f32,
            grid_dims: glam::UVec3::from_array(g.dims),
            periodic_z: model.period_z.is_some() as u32,
            n_free: state.particles.n_free as u32,
            n_total: state.particles.len() as u32,
            n_faces: layout.n_faces(),
            skin: model.skin as f32,
            n_replicas: layout.len() as u32,
            replica_cells: layout.cells_x,
            companion_factor: scene
                .companion()
                .map_or(0.0, |c| c.conductivity_factor as f32),
        };
        let device = &ctx.device;
        // Replicas may differ in sub-models a pair chooses inside the law (`replica_key`): the
        // kernels have what any of them needs.
        let constants = scenes
            .iter()
            .map(|s| KernelConstants::for_pairs(&s.pairs, s.heat.as_ref(), s.tracks_orientation()))
            .reduce(KernelConstants::union)
            .expect("a simulation has a scene");
        let gpu_state = GpuState::new(
            device,
            &params,
            &model,
            state,
            &layout,
            constants.adhesion,
            pair_capacity,
        );
        let kernels = GpuKernels::new(device, constants, ctx.shader_checks);
        let bind_groups = kernels.bind(device, &gpu_state.buffers, &gpu_state.mirrors);
        let clock_stride = StepClock::min_size()
            .get()
            .next_multiple_of(ctx.limits.min_uniform_buffer_offset_alignment as u64);
        let clock = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("clock"),
            size: clock_stride * MAX_BATCH,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let clock_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("clock"),
            layout: &kernels.clock_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &clock,
                    offset: 0,
                    size: Some(StepClock::min_size()),
                }),
            }],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: layout.len() as u64 * reduced_bytes() + 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let n_replicas = layout.len();
        Ok(GpuSimulation {
            constants,
            ctx,
            kernels,
            state: gpu_state,
            params,
            adhesive: constants.adhesion,
            scenes,
            model,
            bind_groups,
            clock,
            clock_group,
            clock_stride,
            readback,
            step: state.step,
            rebuild_due: true,
            // The first batch is sized from the uploaded speeds (a resumed bed is moving).
            motion: Motion {
                max_speed: state
                    .particles
                    .velocity
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f64::max) as f32,
                max_displacement: 0.0,
            },
            per_replica: vec![Reduced::default(); n_replicas],
            counters: ListCounters::default(),
        })
    }

    /// Steps taken since the start of the run.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// Statistics reduced at the end of the last batch.
    pub fn reduced(&self) -> &Reduced {
        &self.per_replica[0]
    }

    /// The first replica's scene: the time step, gravity and sub-models all replicas share.
    fn scene(&self) -> &Scene {
        &self.scenes[0]
    }

    /// The statistics row of the current step (reduced at the end of the last batch); of
    /// the first replica when there are several.
    pub fn stats(&self) -> Stats {
        self.replica_stats(0)
    }

    /// Number of replicas (scenes stepped together; one for a run).
    pub fn replicas(&self) -> usize {
        self.scenes.len()
    }

    /// The statistics row of replica `r` at the current step.
    pub fn replica_stats(&self, r: usize) -> Stats {
        let reduced = &self.per_replica[r];
        let range = &self.state.replicas.ranges[r];
        Self::stats_row(&self.scenes[r], self.step, range.free_count, reduced)
    }

    fn stats_row(scene: &Scene, step: u64, n_free: u32, r: &Reduced) -> Stats {
        let mass = (r.mass as f64).max(f64::MIN_POSITIVE);
        let heated = scene.heat.is_some();
        let n_free = n_free.max(1) as f64;
        Stats {
            step,
            time: step as f64 * scene.time.dt,
            kinetic_translational: r.kinetic_translational as f64,
            kinetic_rotational: r.kinetic_rotational as f64,
            contacts: r.contacts as u64,
            max_overlap: r.max_overlap as f64,
            com_x: r.com_x as f64 / mass,
            com_y: r.com_y as f64 / mass,
            max_speed: r.max_speed as f64,
            mean_temperature: heated.then(|| r.temperature_sum as f64 / n_free),
            heat_content: heated.then_some(r.heat_content as f64),
            max_thermal_ratio: heated.then_some(r.max_thermal_ratio as f64),
            companion_mean_temperature: scene
                .companion()
                .map(|_| r.companion_temperature_sum as f64 / n_free),
        }
    }

    /// The allocated size of every buffer [bytes].
    pub fn buffer_bytes(&self) -> Vec<(Buffer, u64)> {
        Buffer::ALL
            .iter()
            .map(|&b| (b, self.state.buffers[b].size()))
            .collect()
    }

    /// Bytes of the position mirrors' textures (`gpu::mirrors`).
    pub fn mirror_bytes(&self) -> u64 {
        self.state.mirrors.bytes()
    }

    /// Device memory allocated: every buffer and the mirrors [bytes].
    pub fn device_bytes(&self) -> u64 {
        self.buffer_bytes().iter().map(|(_, b)| b).sum::<u64>() + self.mirror_bytes()
    }

    /// The layout the buffers were sized for (see [`crate::gpu::memory::Layout`]).
    pub fn layout(&self) -> crate::gpu::memory::Layout {
        let s = &self.state;
        crate::gpu::memory::Layout {
            n_free: s.n_free as u64,
            n_total: s.n_total as u64,
            pair_capacity: s.pair_capacity as u64,
            n_cells: s.n_cells as u64,
            n_body_types: self.model.n_body_types() as u64,
            n_faces: s.replicas.n_faces() as u64,
            n_planes: self.model.pairs.n_planes() as u64,
            adhesive: self
                .model
                .pairs
                .pairs()
                .iter()
                .any(|p| p.surface_energy > 0.0),
            heated: s.heated,
            companion: s.companion,
            n_replicas: s.replicas.len() as u64,
        }
    }

    /// Neighbour-list counters.
    pub fn counters(&self) -> ListCounters {
        self.counters
    }

    /// The sub-models its kernels were compiled with.
    pub fn kernel_constants(&self) -> &KernelConstants {
        &self.constants
    }

    /// The derived run constants.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Advances until `target` steps have been taken (statistics are those at `target`).
    pub fn advance_to(&mut self, target: u64) -> Result<(), StepError> {
        while self.step < target {
            let count = self.safe_batch().min(target - self.step);
            self.run_batch(count)?;
        }
        Ok(())
    }

    /// Heated scenes: how many wall–particle contacts ended after 2^b to 2^(b+1) − 1 steps, per
    /// b (of the first replica when there are several).
    pub fn wall_contact_durations(&self) -> Result<Vec<u32>, StepError> {
        Ok(self.replica_wall_contact_durations()?.swap_remove(0))
    }

    /// [`Self::wall_contact_durations`] of every replica.
    pub fn replica_wall_contact_durations(&self) -> Result<Vec<Vec<u32>>, StepError> {
        let bins = self
            .state
            .download_as::<u32>(self.ctx, Buffer::ContactTimes)?;
        debug_assert_eq!(bins.len(), CONTACT_TIME_BINS * self.replicas());
        Ok(bins
            .chunks(CONTACT_TIME_BINS)
            .map(<[u32]>::to_vec)
            .collect())
    }

    /// Positions, radii and velocities of the first `n` particles, in one download (what a
    /// collision rig records every step).
    pub fn read_leading_particles(&self, n: usize) -> Result<LeadingParticles, StepError> {
        let n = n.min(self.state.n_total as usize);
        let bytes = (n * 16) as u64;
        let staging = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("leading particles"),
            size: 3 * bytes + 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("leading particles"),
            });
        for (k, b) in [Buffer::Pos, Buffer::PosCell, Buffer::Vel]
            .into_iter()
            .enumerate()
        {
            let at = k as u64 * bytes;
            encoder.copy_buffer_to_buffer(self.state.buffer(b), 0, &staging, at, bytes);
        }
        // Pair 0 is particle 0's first owned pair (its lowest-id partner).
        let first_pair = self.state.buffer(Buffer::PairForce);
        encoder.copy_buffer_to_buffer(first_pair, 0, &staging, 3 * bytes, 16);
        self.ctx.queue.submit([encoder.finish()]);
        let raw = read_buffer(self.ctx, &staging, 0, 3 * bytes + 16)?;
        let pos: &[Vec4] = bytemuck::cast_slice(&raw[..n * 16]);
        let cell: &[glam::IVec4] = bytemuck::cast_slice(&raw[n * 16..2 * n * 16]);
        let vel: &[Vec4] = bytemuck::cast_slice(&raw[2 * n * 16..3 * n * 16]);
        let first: Vec4 = *bytemuck::from_bytes(&raw[3 * n * 16..]);
        let frame = &self.state.frame;
        Ok(LeadingParticles {
            position: (0..n)
                .map(|i| frame.compose(cell[i].truncate(), pos[i].truncate()))
                .collect(),
            radius: pos.iter().map(|p| p.w as f64).collect(),
            velocity: vel.iter().map(|v| v.truncate().as_dvec3()).collect(),
            first_contact_force: first.truncate().as_dvec3(),
            first_contact_overlap: first.w as f64,
        })
    }

    /// Re-uploads the state with room for `capacity` pairs, keeping the wall-contact
    /// histogram. Called between a rebuild's halves, while the old pairs and their histories
    /// are intact: the state goes through the host as a resumed run's does, bit for bit.
    fn grow_pairs(&mut self, capacity: u64) -> Result<(), StepError> {
        let state = self.state.read_state(self.ctx, self.step)?;
        guards::check_limits(self.ctx, capacity, &state)?;
        let durations = self.state.download(self.ctx, Buffer::ContactTimes)?;
        let grown = GpuState::new(
            &self.ctx.device,
            &self.params,
            &self.model,
            &state,
            &self.state.replicas,
            self.adhesive,
            capacity,
        );
        self.ctx
            .queue
            .write_buffer(grown.buffer(Buffer::ContactTimes), 0, &durations);
        self.bind_groups = self
            .kernels
            .bind(&self.ctx.device, &grown.buffers, &grown.mirrors);
        self.state = grown;
        self.counters.pair_growths += 1;
        Ok(())
    }

    /// Downloads one GPU buffer as raw bytes (diagnostics and tests).
    pub fn download(&self, b: Buffer) -> Result<Vec<u8>, StepError> {
        Ok(self.state.download(self.ctx, b)?)
    }

    /// Downloads the full state (particles and open contacts); with several replicas, their
    /// joint state, each in its own frame (see [`Self::read_replica_states`]).
    pub fn read_state(&self) -> Result<SimState, StepError> {
        let mut state = self.state.read_state(self.ctx, self.step)?;
        state.grid = Some(self.replica_grid());
        Ok(state)
    }

    /// Every replica's state, as the scene run alone would hold it, in one download (a run's
    /// one state as it is).
    pub fn read_replica_states(&self) -> Result<Vec<SimState>, StepError> {
        if self.replicas() == 1 {
            return Ok(vec![self.read_state()?]);
        }
        let joint = self.state.read_state(self.ctx, self.step)?;
        Ok(self
            .state
            .replicas
            .split(&joint, Some(&self.replica_grid())))
    }

    /// The grid of one replica (the scene's own).
    fn replica_grid(&self) -> crate::model::Grid {
        let mut grid = self.model.grid.clone();
        grid.dims[0] = self.state.replicas.cells_x;
        grid
    }
}

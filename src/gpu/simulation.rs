//! The GPU simulation: records batches of steps into one submission, rebuilds neighbour lists
//! only when particles may have crossed half the skin, and reads back reduced statistics.
//!
//! One step is two passes, `contact_forces` then `integrate`. A rebuild is `bin_count`,
//! `bin_scan`, `bin_scatter`, `build_neighbors`, `carry_history` and four buffer copies.
//! Forces do not depend on when lists were rebuilt (pairs out of contact contribute exact
//! zeros), so a run's results are the same however its batches fall.

use std::collections::HashMap;

use glam::{DQuat, DVec3, Vec4};

use super::context::{GpuContext, GpuError};
use super::kernels::{GpuKernels, KernelConstants, REDUCE_THREADS, WORKGROUP_SIZE};
use super::params::{Reduced, StepClock, StepParams};
use super::state::GpuState;
use crate::laws::history::{history_is_open, unpack_history, PackedHistory};
use crate::laws::timestep::THERMAL_RATIO_LIMIT;
use crate::model::Model;
use crate::scene::Scene;
use crate::state::{PairHistory, SimState};
use crate::stats::Stats;

/// Longest batch of steps recorded into one submission.
pub const MAX_BATCH: u64 = 256;
/// Shortest batch worth running on old lists; below it the lists are rebuilt first.
const MIN_BATCH: u64 = 8;
const REDUCED_BYTES: u64 = std::mem::size_of::<Reduced>() as u64;

/// Largest overlap, as a fraction of the smallest particle radius, before a run is stopped as
/// unstable. Contact laws of spheres lose meaning long before (Hertz assumes η ≪ R; soft beads
/// at 1 m/s reach ~0.05 R); an unstable integration passes it within a few steps of blowing up.
pub const OVERLAP_RUNAWAY_FRACTION: f64 = 0.25;

/// Why a GPU run stopped.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("a particle has {found} neighbours within the skin but lists hold {capacity}; the packing is denser than kiln sizes lists for (overlaps far too large?)")]
    NeighborOverflow { found: u32, capacity: u32 },
    #[error("at step {step} a particle exchanges heat too fast for the time step: dt·ΣHc/C = {ratio:.3} > {limit} (eq. 2.35); the largest safe time step is {safe_dt:.3e} s")]
    ThermalStep {
        step: u64,
        ratio: f64,
        limit: f64,
        safe_dt: f64,
    },
    #[error("{what} needs {needed} but this adapter allows {limit}; run a smaller scene or use a GPU with larger limits")]
    TooLarge {
        what: String,
        needed: u64,
        limit: u64,
    },
    #[error("the contact between particles {i} and {j} went non-finite by step {step} ({state}); the time step is probably too coarse for this contact law")]
    NonFiniteContact {
        i: u32,
        j: u32,
        step: u64,
        state: String,
    },
    #[error("particle {particle} has a non-finite position or velocity at step {step} ({count} particles affected); the time step is probably too large for the contact stiffness")]
    NonFinite {
        particle: u32,
        count: u32,
        step: u64,
    },
    #[error("the integration went unstable by step {step}: an overlap of {overlap:.3e} m is {fraction:.2} of the smallest radius (the run stops above {limit}); dt = {dt:.3e} s against the scene's stability limit {dt_limit:.3e} s (a tenth of the shortest Hertz contact time): lower time.dt")]
    OverlapRunaway {
        step: u64,
        overlap: f64,
        fraction: f64,
        limit: f64,
        dt: f64,
        dt_limit: f64,
    },
}

/// Counters of the neighbour-list machinery.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ListCounters {
    /// Neighbour-list rebuilds so far.
    pub rebuilds: u64,
    /// Batch ends at which some particle had moved more than half the skin since the last
    /// rebuild, so a contact could have been missed (should stay 0).
    pub skin_violations: u64,
}

/// A scene running on the GPU.
pub struct GpuSimulation<'a> {
    ctx: &'a GpuContext,
    kernels: GpuKernels,
    state: GpuState,
    scene: Scene,
    model: Model,
    bind_groups: HashMap<&'static str, wgpu::BindGroup>,
    clock: wgpu::Buffer,
    clock_group: wgpu::BindGroup,
    clock_stride: u64,
    readback: wgpu::Buffer,
    step: u64,
    rebuild_due: bool,
    last: Reduced,
    counters: ListCounters,
}

impl<'a> GpuSimulation<'a> {
    /// Uploads `state` and compiles the kernels for `scene`. Refuses a scene whose buffers or
    /// dispatches exceed the adapter's limits.
    pub fn new(ctx: &'a GpuContext, scene: &Scene, state: &SimState) -> Result<Self, StepError> {
        let model = Model::new(scene, &state.particles);
        check_limits(ctx, &model, state)?;
        let g = &model.grid;
        let params = StepParams {
            gravity: scene.gravity.as_vec3().to_array(),
            dt: scene.time.dt as f32,
            grid_origin: g.origin.as_vec3().to_array(),
            n_cells: g.dims.iter().product(),
            cell_size: g.cell_size.as_vec3().to_array(),
            period_z: model.period_z.unwrap_or(0.0) as f32,
            grid_dims: g.dims,
            periodic_z: model.period_z.is_some() as u32,
            n_free: state.particles.n_free as u32,
            n_total: state.particles.len() as u32,
            n_body_types: model.n_body_types() as u32,
            skin: model.skin as f32,
        };
        let device = &ctx.device;
        let constants = KernelConstants::for_pairs(
            model.max_neighbors,
            &model.pairs,
            scene.heat.is_some(),
            scene.tracks_orientation(),
        );
        let gpu_state = GpuState::new(device, &params, &model, state, constants.adhesion);
        let kernels = GpuKernels::new(device, constants);
        let bind_groups = super::kernels::KERNELS
            .iter()
            .map(|spec| {
                let entries: Vec<_> = super::kernels::file_bindings(spec)
                    .into_iter()
                    .enumerate()
                    .filter(|(_, (name, _))| spec.bindings.iter().any(|(n, _)| n == name))
                    .map(|(b, (name, _))| wgpu::BindGroupEntry {
                        binding: b as u32,
                        resource: gpu_state.buffer(name).as_entire_binding(),
                    })
                    .collect();
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(spec.entry),
                    layout: &kernels.get(spec.entry).layout,
                    entries: &entries,
                });
                (spec.entry, group)
            })
            .collect();
        let clock_stride = (std::mem::size_of::<StepClock>() as u64)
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
                    size: wgpu::BufferSize::new(std::mem::size_of::<StepClock>() as u64),
                }),
            }],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: REDUCED_BYTES + 16,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(GpuSimulation {
            ctx,
            kernels,
            state: gpu_state,
            scene: scene.clone(),
            model,
            bind_groups,
            clock,
            clock_group,
            clock_stride,
            readback,
            step: state.step,
            rebuild_due: true,
            // The first batch is sized from the uploaded speeds (a resumed bed is moving).
            last: Reduced {
                max_speed: state
                    .particles
                    .velocity
                    .iter()
                    .map(|v| v.length())
                    .fold(0.0, f64::max) as f32,
                ..Default::default()
            },
            counters: ListCounters::default(),
        })
    }

    /// Steps taken since the start of the run.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// Statistics reduced at the end of the last batch.
    pub fn reduced(&self) -> &Reduced {
        &self.last
    }

    /// The statistics row of the current step (reduced at the end of the last batch).
    pub fn stats(&self) -> Stats {
        let r = &self.last;
        let mass = (r.mass as f64).max(f64::MIN_POSITIVE);
        let heated = self.scene.heat.is_some();
        let n_free = self.state.n_free.max(1) as f64;
        Stats {
            step: self.step,
            time: self.step as f64 * self.scene.time.dt,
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
        }
    }

    /// Neighbour-list counters.
    pub fn counters(&self) -> ListCounters {
        self.counters
    }

    /// The derived run constants.
    pub fn model(&self) -> &Model {
        &self.model
    }

    fn dispatch(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        entry: &'static str,
        threads: u32,
        per_group: u32,
    ) {
        pass.set_pipeline(&self.kernels.get(entry).pipeline);
        pass.set_bind_group(0, &self.bind_groups[entry], &[]);
        pass.dispatch_workgroups(threads.div_ceil(per_group).max(1), 1, 1);
    }

    fn queue_rebuild(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.clear_buffer(self.state.buffer("cell_count"), 0, None);
        // New lists give slots new pairs: start them all from zero (contact_forces writes only
        // the slots of open contacts, and zeros once when a contact ends).
        for name in ["slot_force", "slot_torque", "slot_heat"] {
            encoder.clear_buffer(self.state.buffer(name), 0, None);
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("rebuild"),
                timestamp_writes: None,
            });
            let (n_free, n_total) = (self.state.n_free, self.state.n_total);
            self.dispatch(&mut pass, "bin_count", n_total, WORKGROUP_SIZE);
            self.dispatch(&mut pass, "bin_scan", 1, 1);
            self.dispatch(&mut pass, "bin_scatter", n_total, WORKGROUP_SIZE);
            self.dispatch(&mut pass, "build_neighbors", n_free, WORKGROUP_SIZE);
            self.dispatch(&mut pass, "carry_history", n_free, WORKGROUP_SIZE);
        }
        for (from, to) in [
            ("nbr_new", "nbr"),
            ("nbr_count_new", "nbr_count"),
            ("hist_a_new", "hist_a"),
            ("hist_b_new", "hist_b"),
            ("hist_c_new", "hist_c"),
            ("pos", "pos_build"),
        ] {
            let (a, b) = (self.state.buffer(from), self.state.buffer(to));
            encoder.copy_buffer_to_buffer(a, 0, b, 0, a.size().min(b.size()));
        }
    }

    /// Clock entries for steps `self.step+1 ..= self.step+count`.
    fn write_clock(&self, count: u64) {
        let stride = self.clock_stride as usize;
        let mut bytes = vec![0u8; stride * count as usize];
        for k in 0..count {
            let after = self.step + k + 1;
            let angle = self.scene.container_angle(after);
            let c = StepClock {
                wall_cos: angle.cos() as f32,
                wall_sin: angle.sin() as f32,
                wall_omega: self.scene.container_omega(after) as f32,
                _pad: 0.0,
            };
            let at = k as usize * stride;
            bytes[at..at + std::mem::size_of::<StepClock>()]
                .copy_from_slice(bytemuck::bytes_of(&c));
        }
        self.ctx.queue.write_buffer(&self.clock, 0, &bytes);
    }

    /// Runs one batch of `count` steps, then reduces and reads back the statistics.
    fn run_batch(&mut self, count: u64) -> Result<(), StepError> {
        debug_assert!(count >= 1 && count <= MAX_BATCH);
        self.write_clock(count);
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("batch"),
        });
        let rebuilt = self.rebuild_due;
        if rebuilt {
            encoder.clear_buffer(self.state.buffer("flags"), 0, None);
            self.queue_rebuild(&mut encoder);
            self.counters.rebuilds += 1;
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("steps"),
                timestamp_writes: None,
            });
            let (n_free, n_total) = (self.state.n_free, self.state.n_total);
            let contact = &self.kernels.get("contact_forces").pipeline;
            let integrate = &self.kernels.get("integrate").pipeline;
            let groups_free = n_free.div_ceil(WORKGROUP_SIZE).max(1);
            let groups_total = n_total.div_ceil(WORKGROUP_SIZE).max(1);
            for k in 0..count {
                pass.set_pipeline(contact);
                pass.set_bind_group(0, &self.bind_groups["contact_forces"], &[]);
                pass.dispatch_workgroups(groups_free, 1, 1);
                pass.set_pipeline(integrate);
                pass.set_bind_group(0, &self.bind_groups["integrate"], &[]);
                pass.set_bind_group(1, &self.clock_group, &[(k * self.clock_stride) as u32]);
                pass.dispatch_workgroups(groups_total, 1, 1);
            }
            self.dispatch(&mut pass, "reduce_partial", n_total, REDUCE_THREADS);
            self.dispatch(&mut pass, "reduce_final", 1, 1);
        }
        encoder.copy_buffer_to_buffer(
            self.state.buffer("reduced"),
            0,
            &self.readback,
            0,
            REDUCED_BYTES,
        );
        encoder.copy_buffer_to_buffer(
            self.state.buffer("flags"),
            0,
            &self.readback,
            REDUCED_BYTES,
            16,
        );
        self.ctx.queue.submit([encoder.finish()]);
        let bytes = read_buffer(self.ctx, &self.readback, 0, REDUCED_BYTES + 16)?;
        let r = REDUCED_BYTES as usize;
        self.last = *bytemuck::from_bytes::<Reduced>(&bytes[..r]);
        let overflow: u32 = *bytemuck::from_bytes(&bytes[r..r + 4]);
        let bad_contact: u32 = *bytemuck::from_bytes(&bytes[r + 4..r + 8]);
        self.step += count;
        if rebuilt && overflow > 0 {
            return Err(StepError::NeighborOverflow {
                found: overflow,
                capacity: self.state.max_neighbors,
            });
        }
        if bad_contact != 0 {
            return Err(self.non_finite_contact(u32::MAX - bad_contact));
        }
        if self.last.max_thermal_ratio as f64 > THERMAL_RATIO_LIMIT {
            let dt = self.scene.time.dt;
            return Err(StepError::ThermalStep {
                step: self.step,
                ratio: self.last.max_thermal_ratio as f64,
                limit: THERMAL_RATIO_LIMIT,
                safe_dt: dt * THERMAL_RATIO_LIMIT / self.last.max_thermal_ratio as f64,
            });
        }
        if self.last.non_finite > 0 {
            return Err(StepError::NonFinite {
                particle: self.last.first_non_finite,
                count: self.last.non_finite,
                step: self.step,
            });
        }
        let fraction = self.last.max_overlap as f64 / self.model.min_radius;
        if fraction > OVERLAP_RUNAWAY_FRACTION {
            let t = &self.scene.time;
            return Err(StepError::OverlapRunaway {
                step: self.step,
                overlap: self.last.max_overlap as f64,
                fraction,
                limit: OVERLAP_RUNAWAY_FRACTION,
                dt: t.dt,
                dt_limit: t.dt_limit,
            });
        }
        let half_skin = 0.5 * self.model.skin;
        let moved = self.last.max_displacement as f64;
        if moved > half_skin {
            self.counters.skin_violations += 1;
        }
        // Keep the lists while a worthwhile batch still fits within half the skin.
        self.rebuild_due = self.safe_steps(moved) < MIN_BATCH;
        Ok(())
    }

    /// The error naming a contact whose force or history went non-finite, with its state.
    fn non_finite_contact(&self, slot: u32) -> StepError {
        let read = |name: &str| self.download(name).unwrap_or_default();
        let n_free = self.state.n_free.max(1);
        let (i, j) = (
            slot % n_free,
            bytemuck::cast_slice::<u8, u32>(&read("nbr"))
                .get(slot as usize)
                .copied()
                .unwrap_or(u32::MAX),
        );
        let vec4_at = |name: &str| {
            bytemuck::cast_slice::<u8, [f32; 4]>(&read(name))
                .get(slot as usize)
                .copied()
                .unwrap_or([0.0; 4])
        };
        let packed = PackedHistory {
            a: vec4_at("hist_a"),
            b: vec4_at("hist_b"),
            c: vec4_at("hist_c"),
        };
        StepError::NonFiniteContact {
            i,
            j,
            step: self.step,
            state: format!("{:?}", unpack_history(&packed)),
        }
    }

    /// Largest distance a particle can plausibly move in `steps` steps from now [m].
    fn predicted_span(&self, steps: u64) -> f64 {
        let t = steps as f64 * self.scene.time.dt;
        (2.0 * self.last.max_speed as f64 + self.scene.gravity.length() * t) * t
    }

    /// Longest batch (≤ MAX_BATCH) after which no particle has plausibly moved more than half the
    /// skin since the lists were built, given `moved` so far: speeds may double within a batch,
    /// and gravity adds its share.
    fn safe_steps(&self, moved: f64) -> u64 {
        let half_skin = 0.5 * self.model.skin;
        let mut steps = MAX_BATCH;
        while steps > 1 && moved + self.predicted_span(steps) > half_skin {
            steps = steps * 3 / 4;
        }
        steps
    }

    /// Length of the next batch.
    fn safe_batch(&self) -> u64 {
        let moved = if self.rebuild_due {
            0.0
        } else {
            self.last.max_displacement as f64
        };
        self.safe_steps(moved)
    }

    /// Advances until `target` steps have been taken (statistics are those at `target`).
    pub fn advance_to(&mut self, target: u64) -> Result<(), StepError> {
        while self.step < target {
            let count = self.safe_batch().min(target - self.step);
            self.run_batch(count)?;
        }
        Ok(())
    }

    /// Heated scenes: how many wall–particle contacts ended after 2^b to 2^(b+1) − 1 steps, per b.
    pub fn wall_contact_durations(&self) -> Result<Vec<u32>, StepError> {
        Ok(bytemuck::cast_slice(&self.download("contact_times")?).to_vec())
    }

    /// Positions (xyz, radius) and velocities (xyz, 1/m) of the first `n` particles, in one
    /// download (what a collision rig records every step).
    pub fn read_leading_particles(&self, n: usize) -> Result<(Vec<Vec4>, Vec<Vec4>), StepError> {
        let bytes = (n.min(self.state.n_total as usize) * 16) as u64;
        let staging = self.ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("leading particles"),
            size: 2 * bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("leading particles"),
            });
        encoder.copy_buffer_to_buffer(self.state.buffer("pos"), 0, &staging, 0, bytes);
        encoder.copy_buffer_to_buffer(self.state.buffer("vel"), 0, &staging, bytes, bytes);
        self.ctx.queue.submit([encoder.finish()]);
        let raw = read_buffer(self.ctx, &staging, 0, 2 * bytes)?;
        let all: &[Vec4] = bytemuck::cast_slice(&raw);
        let half = all.len() / 2;
        Ok((all[..half].to_vec(), all[half..].to_vec()))
    }

    /// Downloads one named GPU buffer as raw bytes (diagnostics and tests).
    pub fn download(&self, name: &str) -> Result<Vec<u8>, StepError> {
        let b = self.state.buffer(name);
        Ok(read_buffer(self.ctx, b, 0, b.size())?)
    }

    /// Downloads the full state (particles and open contacts).
    pub fn read_state(&self) -> Result<SimState, StepError> {
        let read4 = |name: &str| -> Result<Vec<Vec4>, StepError> {
            let b = self.state.buffer(name);
            Ok(bytemuck::cast_slice(&read_buffer(self.ctx, b, 0, b.size())?).to_vec())
        };
        let read_u32 = |name: &str| -> Result<Vec<u32>, StepError> {
            let b = self.state.buffer(name);
            Ok(bytemuck::cast_slice(&read_buffer(self.ctx, b, 0, b.size())?).to_vec())
        };
        let n = self.state.n_total as usize;
        let (pos, vel, omega, quat) = (
            read4("pos")?,
            read4("vel")?,
            read4("omega")?,
            read4("quat")?,
        );
        let (nbr, count) = (read_u32("nbr")?, read_u32("nbr_count")?);
        let (hist_a, hist_b, hist_c) = (read4("hist_a")?, read4("hist_b")?, read4("hist_c")?);
        let radius_of = |i: usize| pos[i].w as f64;
        let v3 = |v: Vec4| DVec3::new(v.x as f64, v.y as f64, v.z as f64);
        let mut particles = crate::state::Particles {
            n_free: self.state.n_free as usize,
            position: (0..n).map(|i| v3(pos[i])).collect(),
            velocity: (0..n).map(|i| v3(vel[i])).collect(),
            omega: (0..n).map(|i| v3(omega[i])).collect(),
            orientation: (0..n)
                .map(|i| {
                    DQuat::from_xyzw(
                        quat[i].x as f64,
                        quat[i].y as f64,
                        quat[i].z as f64,
                        quat[i].w as f64,
                    )
                })
                .collect(),
            radius: (0..n).map(radius_of).collect(),
            body: read_u32("body")?[..n].to_vec(),
            wall_reference: Vec::new(),
            temperature: Vec::new(),
        };
        particles.wall_reference = read4("wall_ref")?[..n - particles.n_free]
            .iter()
            .map(|v| v3(*v))
            .collect();
        if self.scene.heat.is_some() {
            let temp: Vec<[f32; 4]> = bytemuck::cast_slice(&self.download("temp")?).to_vec();
            particles.temperature = temp[..n]
                .iter()
                .map(|t| t[0] as f64 + t[1] as f64)
                .collect();
        }
        let mut contacts = Vec::new();
        for i in 0..particles.n_free {
            for s in 0..count[i] as usize {
                let slot = s * particles.n_free + i; // slot-major, as slot_index() in common.wgsl
                let j = nbr[slot];
                let b = hist_b[slot].to_array();
                if j as usize > i && history_is_open(b) {
                    let c = hist_c.get(slot).copied().unwrap_or(Vec4::ZERO).to_array();
                    let packed = PackedHistory {
                        a: hist_a[slot].to_array(),
                        b,
                        c,
                    };
                    contacts.push(PairHistory::new(i as u32, j, &unpack_history(&packed)));
                }
            }
        }
        Ok(SimState {
            step: self.step,
            particles,
            contacts,
        })
    }
}

/// Refuses scenes whose largest buffer or dispatch exceeds what the adapter allows.
fn check_limits(ctx: &GpuContext, model: &Model, state: &SimState) -> Result<(), StepError> {
    let l = &ctx.limits;
    let n = state.particles.len() as u64;
    let slots = state.particles.n_free as u64 * model.max_neighbors as u64 + 1;
    let largest = (slots * 16).max(n * 16);
    if largest > l.max_storage_buffer_binding_size as u64 {
        return Err(StepError::TooLarge {
            what: format!("the contact slot buffer ({slots} slots of 16 bytes)"),
            needed: largest,
            limit: l.max_storage_buffer_binding_size as u64,
        });
    }
    let groups = n.div_ceil(WORKGROUP_SIZE as u64);
    if groups > l.max_compute_workgroups_per_dimension as u64 {
        return Err(StepError::TooLarge {
            what: format!("a dispatch over {n} particles"),
            needed: groups,
            limit: l.max_compute_workgroups_per_dimension as u64,
        });
    }
    Ok(())
}

/// Copies `size` bytes of `buffer` from `offset` to the host (the buffer must be COPY_SRC, or
/// MAP_READ itself).
pub fn read_buffer(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging;
    let target = if buffer.usage().contains(wgpu::BufferUsages::MAP_READ) {
        buffer
    } else {
        staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("download"),
            });
        encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size);
        ctx.queue.submit([encoder.finish()]);
        &staging
    };
    let range = if std::ptr::eq(target, buffer) {
        offset..offset + size
    } else {
        0..size
    };
    let (tx, rx) = std::sync::mpsc::channel();
    target.map_async(wgpu::MapMode::Read, range.clone(), move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let bytes = target
        .get_mapped_range(range)
        .map_err(|e| GpuError::Readback(format!("{e:?}")))?
        .to_vec();
    target.unmap();
    Ok(bytes)
}

impl GpuSimulation<'_> {
    /// Times each pass on its own (`calls` dispatches per submission, waited for), after a
    /// rebuild. For profiling only: it advances the state without the step's pairing of passes.
    pub fn profile_passes(&mut self, calls: u32) -> Result<Vec<(&'static str, f64)>, StepError> {
        let mut out = Vec::new();
        let time = |sim: &Self,
                    label: &'static str,
                    record: &dyn Fn(&Self, &mut wgpu::CommandEncoder)|
         -> Result<(&'static str, f64), StepError> {
            let mut encoder = sim
                .ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
            record(sim, &mut encoder);
            let start = std::time::Instant::now();
            sim.ctx.queue.submit([encoder.finish()]);
            sim.ctx
                .device
                .poll(wgpu::PollType::Wait {
                    submission_index: None,
                    timeout: None,
                })
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            Ok((label, start.elapsed().as_secs_f64()))
        };
        let (label, secs) = time(self, "rebuild", &|sim, enc| sim.queue_rebuild(enc))?;
        out.push((label, secs));
        self.write_clock(1);
        for (entry, threads) in [
            ("contact_forces", self.state.n_free),
            ("integrate", self.state.n_total),
            ("reduce_partial", self.state.n_total),
        ] {
            let (label, secs) = time(self, entry, &|sim, enc| {
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(entry),
                    timestamp_writes: None,
                });
                for _ in 0..calls {
                    pass.set_pipeline(&sim.kernels.get(entry).pipeline);
                    pass.set_bind_group(0, &sim.bind_groups[entry], &[]);
                    if entry == "integrate" {
                        pass.set_bind_group(1, &sim.clock_group, &[0]);
                    }
                    let per = if entry == "reduce_partial" {
                        REDUCE_THREADS
                    } else {
                        WORKGROUP_SIZE
                    };
                    pass.dispatch_workgroups(threads.div_ceil(per).max(1), 1, 1);
                }
            })?;
            out.push((label, secs / calls as f64));
        }
        Ok(out)
    }
}

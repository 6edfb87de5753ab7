//! One batch: up to `MAX_BATCH` steps recorded into one submission, read back once.
//!
//! The stages, in recording order (each a debug group on the encoder):
//! 1. `rebuild` (when due), in two halves: first bin the particles into cells (`bin_count`,
//!    `bin_scan`, `bin_scatter`) and count each one's pairs (`count_neighbors`,
//!    `scan_neighbors`), submitted on their own so that the host reads the total and grows the
//!    pair buffers if they are too small; then, in the batch, list the pairs
//!    (`fill_neighbors`), point each partner at them (`link_partners`), carry each contact's
//!    history to its new pair (`carry_history`), and make the new pairs current;
//! 2. `steps`: per step `contact_forces`, `plane_contacts` (scenes with planar walls), then
//!    `integrate`;
//! 3. `reduce`: `reduce_partial` and `reduce_final` into 64 bytes of statistics;
//! 4. `readback`: the statistics and the guard flags to the host.
//!
//! Then the guards (`guards.rs`) and the list policy: the next batch is as long as keeps every
//! particle within half the skin of where it was at the last build.

use super::guards::{BatchFlags, StepError};
use super::{reduced_bytes, GpuSimulation, Motion, MAX_BATCH, MIN_BATCH};
use crate::gpu::buffers::Buffer;
use crate::gpu::context::GpuError;
use crate::gpu::kernels::{Kernel, WORKGROUP_SIZE};
use crate::gpu::params::{from_storage_bytes, uniform_bytes, StepClock};
use crate::gpu::readback::read_buffer;
use crate::model::PAIR_GROWTH;

impl GpuSimulation<'_> {
    pub(super) fn dispatch(&self, pass: &mut wgpu::ComputePass<'_>, k: Kernel, threads: u32) {
        let per_group = match k {
            Kernel::BinScan => 1,
            _ => WORKGROUP_SIZE,
        };
        pass.set_pipeline(&self.kernels.get(k).pipeline);
        pass.set_bind_group(0, &self.bind_groups[k], &[]);
        pass.dispatch_workgroups(threads.div_ceil(per_group).max(1), 1, 1);
    }

    /// Dispatches a reduction kernel: one row of workgroups per replica (`reduce.wgsl`), of an
    /// invocation per partial (`reduce_partial`) or one workgroup (`reduce_final`).
    pub(super) fn dispatch_reduction(&self, pass: &mut wgpu::ComputePass<'_>, k: Kernel) {
        let replicas = &self.state.replicas;
        let groups = match k {
            Kernel::ReducePartial => {
                (replicas.partials_per_replica() as u32).div_ceil(WORKGROUP_SIZE)
            }
            _ => 1,
        };
        pass.set_pipeline(&self.kernels.get(k).pipeline);
        pass.set_bind_group(0, &self.bind_groups[k], &[]);
        pass.dispatch_workgroups(groups, replicas.len() as u32, 1);
    }

    /// Stage `rebuild`, first half: the particles binned and their pairs counted; returns the
    /// pairs and the partner listings the new lists need.
    pub(super) fn count_pairs(&self) -> Result<(u64, u64), GpuError> {
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("count pairs"),
        });
        encoder.push_debug_group("rebuild: count");
        // The binning and the visits read positions from the mirrors.
        self.state
            .mirrors
            .refresh(&mut encoder, &self.state.buffers);
        encoder.clear_buffer(self.state.buffer(Buffer::CellCount), 0, None);
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("count pairs"),
                timestamp_writes: None,
            });
            let (n_free, n_total) = (self.state.n_free, self.state.n_total);
            self.dispatch(&mut pass, Kernel::BinCount, n_total);
            self.dispatch(&mut pass, Kernel::BinScan, 1);
            self.dispatch(&mut pass, Kernel::BinScatter, n_total);
            self.dispatch(&mut pass, Kernel::CountNeighbors, n_free);
            self.dispatch(&mut pass, Kernel::ScanNeighbors, 1);
        }
        // flags[2] and flags[3]: the totals.
        let flags = self.state.buffer(Buffer::Flags);
        encoder.copy_buffer_to_buffer(flags, 8, &self.readback, 0, 8);
        encoder.pop_debug_group();
        self.ctx.queue.submit([encoder.finish()]);
        let bytes = read_buffer(self.ctx, &self.readback, 0, 8)?;
        let totals: [u32; 2] = *bytemuck::from_bytes(&bytes);
        Ok((totals[0] as u64, totals[1] as u64))
    }

    /// Counts the new pairs and grows the pair buffers if they cannot hold them (to
    /// [`PAIR_GROWTH`] times what they need); returns the count.
    pub(super) fn make_room(&mut self) -> Result<u64, StepError> {
        let (pairs, listings) = self.count_pairs()?;
        let needed = pairs.max(listings);
        if needed <= self.state.pair_capacity as u64 {
            return Ok(pairs);
        }
        let capacity = ((needed as f64 * PAIR_GROWTH).ceil() as u64).max(needed + 1);
        self.grow_pairs(capacity)?;
        Ok(self.count_pairs()?.0)
    }

    /// Stage `rebuild`, second half (after [`Self::count_pairs`] made room): the new pairs
    /// listed and linked, histories carried by pair, the pairs' effects zeroed, and the new
    /// pairs made current. `pairs`: how many the count found. `fill_neighbors` reads the
    /// mirrors the count refreshed (of the state as it is, grown or not: `make_room` counts
    /// again after a growth).
    pub(super) fn queue_rebuild(&self, encoder: &mut wgpu::CommandEncoder, pairs: u64) {
        encoder.push_debug_group("rebuild");
        // The old histories wait in the effect buffers while the new pairs are listed (see
        // `carry_history`).
        for (from, to) in [
            (Buffer::HistA, Buffer::PairForce),
            (Buffer::HistB, Buffer::PairTorque),
            (Buffer::HistC, Buffer::PairHeat),
        ] {
            let (a, b) = (self.state.buffer(from), self.state.buffer(to));
            encoder.copy_buffer_to_buffer(a, 0, b, 0, a.size().min(b.size()));
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("rebuild"),
                timestamp_writes: None,
            });
            let n_free = self.state.n_free;
            self.dispatch(&mut pass, Kernel::FillNeighbors, n_free);
            self.dispatch(&mut pass, Kernel::LinkPartners, n_free);
            self.dispatch(&mut pass, Kernel::CarryHistory, n_free);
        }
        // New pairs: start their effects from zero (contact_forces writes only the entries of
        // open contacts, and zeros once when a contact ends).
        for b in [
            Buffer::PairForce,
            Buffer::PairTorque,
            Buffer::PairHeat,
            Buffer::PairHeatCompanion,
        ] {
            encoder.clear_buffer(self.state.buffer(b), 0, None);
        }
        // The new pairs made current (only their listed part).
        for (from, to, size) in [
            (Buffer::PairStartNew, Buffer::PairStart, None),
            (Buffer::PairPartnerNew, Buffer::PairPartner, Some(4 * pairs)),
        ] {
            let (a, b) = (self.state.buffer(from), self.state.buffer(to));
            let whole = a.size().min(b.size());
            let size = size.map_or(whole, |s: u64| s.min(whole));
            if size > 0 {
                encoder.copy_buffer_to_buffer(a, 0, b, 0, size);
            }
        }
        encoder.pop_debug_group();
    }

    /// Stage `steps`: `count` steps of `contact_forces` then `integrate`, the latter reading
    /// its step's clock entry (and keeping the mirrors as the buffers are).
    fn queue_steps(&self, encoder: &mut wgpu::CommandEncoder, count: u64) {
        encoder.push_debug_group("steps");
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("steps"),
            timestamp_writes: None,
        });
        let (n_free, n_total) = (self.state.n_free, self.state.n_total);
        let contact = &self.kernels.get(Kernel::ContactForces).pipeline;
        let planes = &self.kernels.get(Kernel::PlaneContacts).pipeline;
        let integrate = &self.kernels.get(Kernel::Integrate).pipeline;
        let has_planes = self.state.n_planes > 0;
        let groups_free = n_free.div_ceil(WORKGROUP_SIZE).max(1);
        let groups_total = n_total.div_ceil(WORKGROUP_SIZE).max(1);
        for k in 0..count {
            pass.set_pipeline(contact);
            pass.set_bind_group(0, &self.bind_groups[Kernel::ContactForces], &[]);
            pass.dispatch_workgroups(groups_free, 1, 1);
            let clock = [(k * self.clock_stride) as u32];
            if has_planes {
                pass.set_pipeline(planes);
                pass.set_bind_group(0, &self.bind_groups[Kernel::PlaneContacts], &[]);
                pass.set_bind_group(1, &self.clock_group, &clock);
                pass.dispatch_workgroups(groups_free, 1, 1);
            }
            pass.set_pipeline(integrate);
            pass.set_bind_group(0, &self.bind_groups[Kernel::Integrate], &[]);
            pass.set_bind_group(1, &self.clock_group, &clock);
            pass.dispatch_workgroups(groups_total, 1, 1);
        }
        drop(pass);
        encoder.pop_debug_group();
    }

    /// Stages `reduce` and `readback`: the batch's statistics per replica and the guard
    /// flags, copied into the mappable readback buffer.
    fn queue_reduction(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.push_debug_group("reduce");
        let n_replicas = self.state.replicas.len() as u32;
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("reduce"),
                timestamp_writes: None,
            });
            self.dispatch_reduction(&mut pass, Kernel::ReducePartial);
            self.dispatch_reduction(&mut pass, Kernel::ReduceFinal);
        }
        encoder.pop_debug_group();
        encoder.push_debug_group("readback");
        let bytes = n_replicas as u64 * reduced_bytes();
        let reduced = self.state.buffer(Buffer::Reduced);
        encoder.copy_buffer_to_buffer(reduced, 0, &self.readback, 0, bytes);
        let flags = self.state.buffer(Buffer::Flags);
        encoder.copy_buffer_to_buffer(flags, 0, &self.readback, bytes, 16);
        encoder.pop_debug_group();
    }

    /// Clock entries for steps `self.step+1 ..= self.step+count`: each step's time, and each
    /// replica's container pose after it (`wall_clock`, step-major).
    pub(super) fn write_clock(&self, count: u64) {
        let stride = self.clock_stride as usize;
        let n_replicas = self.scenes.len();
        let mut bytes = vec![0u8; stride * count as usize];
        let mut poses = Vec::with_capacity(count as usize * n_replicas);
        for k in 0..count {
            let after = self.step + k + 1;
            let c = StepClock {
                wall_clock: (k as usize * n_replicas) as u32,
                plane_time: ((after - 1) as f64 * self.scene().time.dt) as f32,
                statistics: u32::from(k + 1 == count),
            };
            let entry = uniform_bytes(&c);
            let at = k as usize * stride;
            bytes[at..at + entry.len()].copy_from_slice(&entry);
            for scene in &self.scenes {
                let angle = scene.container_angle(after);
                poses.push([
                    angle.cos() as f32,
                    angle.sin() as f32,
                    scene.container_omega(after) as f32,
                    0.0,
                ]);
            }
        }
        self.ctx.queue.write_buffer(&self.clock, 0, &bytes);
        let wall_clock = self.state.buffer(Buffer::WallClock);
        self.ctx
            .queue
            .write_buffer(wall_clock, 0, bytemuck::cast_slice(&poses));
    }

    /// Runs one batch of `count` steps, reads back its statistics and applies the guards.
    pub(super) fn run_batch(&mut self, count: u64) -> Result<(), StepError> {
        debug_assert!((1..=MAX_BATCH).contains(&count));
        let rebuild = if self.rebuild_due {
            Some(self.make_room()?)
        } else {
            None
        };
        // (After a growth, which replaces the buffers the clock is written to.)
        self.write_clock(count);
        let device = &self.ctx.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("batch"),
        });
        if let Some(pairs) = rebuild {
            encoder.clear_buffer(self.state.buffer(Buffer::Flags), 0, Some(8));
            self.queue_rebuild(&mut encoder, pairs);
            self.counters.rebuilds += 1;
            self.counters.pairs = pairs;
        } else {
            // The mirrors as the buffers are now, whatever wrote them since the last batch
            // (an upload, a new state); a rebuild's count has just done so.
            self.state
                .mirrors
                .refresh(&mut encoder, &self.state.buffers);
        }
        self.queue_steps(&mut encoder, count);
        self.queue_reduction(&mut encoder);
        self.ctx.queue.submit([encoder.finish()]);
        let n_replicas = self.scenes.len();
        let r = reduced_bytes() as usize;
        let bytes = read_buffer(self.ctx, &self.readback, 0, (n_replicas * r) as u64 + 16)?;
        self.per_replica = (0..n_replicas)
            .map(|k| from_storage_bytes(&bytes[k * r..(k + 1) * r]))
            .collect::<Result<_, _>>()
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        // The list policy reads the largest speed and displacement of any replica.
        self.motion = self
            .per_replica
            .iter()
            .fold(Motion::default(), |m, b| Motion {
                max_speed: m.max_speed.max(b.max_speed),
                max_displacement: m.max_displacement.max(b.max_displacement),
            });
        let flags_at = n_replicas * r;
        let flags = BatchFlags {
            bad_contact: *bytemuck::from_bytes(&bytes[flags_at + 4..flags_at + 8]),
        };
        self.step += count;
        self.counters.batches += 1;
        self.check_batch(flags)?;
        let half_skin = 0.5 * self.model.skin;
        let moved = self.motion.max_displacement as f64;
        if moved > half_skin {
            self.counters.skin_violations += 1;
        }
        // Keep the lists while a worthwhile batch still fits within half the skin.
        self.rebuild_due = self.safe_steps(moved) < MIN_BATCH;
        Ok(())
    }

    /// Largest distance a particle can plausibly move in `steps` steps from now [m].
    fn predicted_span(&self, steps: u64) -> f64 {
        let t = steps as f64 * self.scene().time.dt;
        (2.0 * self.motion.max_speed as f64 + self.scene().gravity.length() * t) * t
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
    pub(super) fn safe_batch(&self) -> u64 {
        let moved = if self.rebuild_due {
            0.0
        } else {
            self.motion.max_displacement as f64
        };
        self.safe_steps(moved)
    }
}

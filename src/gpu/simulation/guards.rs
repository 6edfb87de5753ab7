//! The guards of a run: adapter limits before anything is allocated, and after each batch the
//! checks that stop a run whose integration failed (a non-finite contact or
//! particle, an overlap runaway, a heat step too coarse), naming what failed.

use super::GpuSimulation;
use crate::gpu::buffers::Buffer;
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::kernels::WORKGROUP_SIZE;
use crate::laws::history::unpack_history;
use crate::laws::timestep::THERMAL_RATIO_LIMIT;
use crate::state::SimState;

/// Largest overlap, as a fraction of the smallest particle radius, before a run is stopped as
/// unstable. Contact laws of spheres lose meaning long before (Hertz assumes η ≪ R; soft beads
/// at 1 m/s reach ~0.05 R); an unstable integration passes it within a few steps of blowing up.
pub const OVERLAP_RUNAWAY_FRACTION: f64 = 0.25;

/// Why a GPU run stopped.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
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
    #[error("replica {replica} (of a sweep's state): {source}")]
    Replica {
        replica: usize,
        source: Box<StepError>,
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

/// What the guards read back after a batch besides the reduced statistics.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct BatchFlags {
    /// `u32::MAX − pair` of the smallest pair whose contact went non-finite (0 = none).
    pub bad_contact: u32,
}

impl GpuSimulation<'_> {
    /// Stops the run if the batch just taken failed one of the guards; with several
    /// replicas, the error names the replica that failed and its particles by their ids in
    /// its own scene.
    pub(super) fn check_batch(&self, flags: BatchFlags) -> Result<(), StepError> {
        let replicas = &self.state.replicas;
        let in_replica = |r: usize, e: StepError| {
            if replicas.len() == 1 {
                e
            } else {
                StepError::Replica {
                    replica: r,
                    source: Box::new(e),
                }
            }
        };
        if flags.bad_contact != 0 {
            let (r, e) = self.non_finite_contact(u32::MAX - flags.bad_contact);
            return Err(in_replica(r, e));
        }
        for (r, last) in self.per_replica.iter().enumerate() {
            self.check_replica(last).map_err(|e| in_replica(r, e))?;
        }
        Ok(())
    }

    /// The guards on one replica's statistics.
    fn check_replica(&self, last: &crate::gpu::params::Reduced) -> Result<(), StepError> {
        let ratio = last.max_thermal_ratio as f64;
        if ratio > THERMAL_RATIO_LIMIT {
            let dt = self.scene().time.dt;
            return Err(StepError::ThermalStep {
                step: self.step,
                ratio,
                limit: THERMAL_RATIO_LIMIT,
                safe_dt: dt * THERMAL_RATIO_LIMIT / ratio,
            });
        }
        if last.non_finite > 0 {
            return Err(StepError::NonFinite {
                particle: self.state.replicas.local_id(last.first_non_finite).1,
                count: last.non_finite,
                step: self.step,
            });
        }
        let fraction = last.max_overlap as f64 / self.model.min_radius;
        if fraction > OVERLAP_RUNAWAY_FRACTION {
            let t = &self.scene().time;
            return Err(StepError::OverlapRunaway {
                step: self.step,
                overlap: last.max_overlap as f64,
                fraction,
                limit: OVERLAP_RUNAWAY_FRACTION,
                dt: t.dt,
                dt_limit: t.dt_limit,
            });
        }
        Ok(())
    }

    /// The error naming a contact whose force or history went non-finite, with its history,
    /// and the replica it is in.
    fn non_finite_contact(&self, pair: u32) -> (usize, StepError) {
        let (ctx, state) = (self.ctx, &self.state);
        let u32s = |b: Buffer| state.download_as::<u32>(ctx, b).unwrap_or_default();
        let (start, partner) = (u32s(Buffer::PairStart), u32s(Buffer::PairPartner));
        // The owner: the last particle whose first pair is at or before `pair`.
        let i = start.partition_point(|&s| s <= pair).saturating_sub(1);
        let j = partner
            .get(pair as usize)
            .map_or(u32::MAX, |&w| crate::gpu::buffers::partner_id(w));
        let packed = state
            .read_histories(ctx, [Buffer::HistA, Buffer::HistB, Buffer::HistC])
            .map(|h| h.get(pair as usize))
            .unwrap_or_default();
        let replicas = &self.state.replicas;
        let (r, i) = replicas.local_id(i as u32);
        let j = if j == u32::MAX {
            j
        } else {
            replicas.local_id(j).1
        };
        let error = StepError::NonFiniteContact {
            i,
            j,
            step: self.step,
            state: format!("{:?}", unpack_history(&packed)),
        };
        (r, error)
    }
}

/// Refuses scenes whose largest buffer or dispatch exceeds what the adapter allows.
pub(super) fn check_limits(
    ctx: &GpuContext,
    pair_capacity: u64,
    state: &SimState,
) -> Result<(), StepError> {
    let l = &ctx.limits;
    let n = state.particles.len() as u64;
    let pairs = pair_capacity;
    let largest = (pairs * 16).max(n * 16);
    if largest > l.max_storage_buffer_binding_size {
        return Err(StepError::TooLarge {
            what: format!("the pair buffers ({pairs} pairs of 16 bytes)"),
            needed: largest,
            limit: l.max_storage_buffer_binding_size,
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

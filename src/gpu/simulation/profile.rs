//! `kiln bench --profile`: each pass timed on its own, on the host's clock and, where the
//! adapter writes timestamps, on the device's.

use super::guards::StepError;
use super::GpuSimulation;
use crate::gpu::context::GpuError;
use crate::gpu::kernels::Kernel;
use crate::gpu::readback::read_buffer;

/// One pass's time per call [s]: from submission to completion on the host, and between the
/// pass's timestamps on the device (None where the adapter has no timestamp queries, or for
/// the rebuild, which is several passes and copies).
#[derive(Clone, Debug)]
pub struct PassTime {
    pub pass: &'static str,
    pub host_s: f64,
    pub device_s: Option<f64>,
}

/// The query set of a pass's two timestamps and the buffer they resolve to.
struct Timestamps {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
}

impl Timestamps {
    fn new(device: &wgpu::Device) -> Self {
        Timestamps {
            queries: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("profile timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("profile timestamps"),
                size: 16,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
        }
    }
}

impl GpuSimulation<'_> {
    /// Times each pass on its own (`calls` dispatches in one pass per submission, waited for),
    /// after a rebuild. For profiling only: it advances the state without the step's pairing of
    /// passes.
    pub fn profile_passes(&mut self, calls: u32) -> Result<Vec<PassTime>, StepError> {
        let device = &self.ctx.device;
        let stamps = self.ctx.timestamps.then(|| Timestamps::new(device));
        let submit_and_wait = |encoder: wgpu::CommandEncoder| -> Result<f64, StepError> {
            let start = std::time::Instant::now();
            self.ctx.queue.submit([encoder.finish()]);
            device
                .poll(wgpu::PollType::Wait {
                    submission_index: None,
                    timeout: None,
                })
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            Ok(start.elapsed().as_secs_f64())
        };
        let start = std::time::Instant::now();
        let pairs = self.make_room()?;
        let mut out = vec![PassTime {
            pass: "rebuild: count",
            host_s: start.elapsed().as_secs_f64(),
            device_s: None,
        }];
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("rebuild: list"),
        });
        self.queue_rebuild(&mut encoder, pairs);
        out.push(PassTime {
            pass: "rebuild: list",
            host_s: submit_and_wait(encoder)?,
            device_s: None,
        });
        // (The count refreshed the mirrors the kernels below read.)
        self.write_clock(1);
        // Threads of a step's kernels; the reduction's workgroups are per replica.
        for (kernel, threads) in [
            (Kernel::ContactForces, Some(self.state.n_free)),
            (Kernel::Integrate, Some(self.state.n_total)),
            (Kernel::ReducePartial, None),
            (Kernel::ReduceFinal, None),
        ] {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some(kernel.entry()),
            });
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(kernel.entry()),
                    timestamp_writes: stamps.as_ref().map(|t| wgpu::ComputePassTimestampWrites {
                        query_set: &t.queries,
                        beginning_of_pass_write_index: Some(0),
                        end_of_pass_write_index: Some(1),
                    }),
                });
                if kernel == Kernel::Integrate {
                    pass.set_bind_group(1, &self.clock_group, &[0]);
                }
                for _ in 0..calls {
                    match threads {
                        Some(threads) => self.dispatch(&mut pass, kernel, threads),
                        None => self.dispatch_reduction(&mut pass, kernel),
                    }
                }
            }
            if let Some(t) = &stamps {
                encoder.resolve_query_set(&t.queries, 0..2, &t.resolve, 0);
            }
            let host_s = submit_and_wait(encoder)? / calls as f64;
            let device_s = match &stamps {
                Some(t) => {
                    let bytes = read_buffer(self.ctx, &t.resolve, 0, 16)?;
                    let ticks: [u64; 2] = *bytemuck::from_bytes(&bytes);
                    let period_ns = self.ctx.queue.get_timestamp_period() as f64;
                    Some(ticks[1].saturating_sub(ticks[0]) as f64 * period_ns * 1e-9 / calls as f64)
                }
                None => None,
            };
            out.push(PassTime {
                pass: kernel.entry(),
                host_s,
                device_s,
            });
        }
        Ok(out)
    }
}

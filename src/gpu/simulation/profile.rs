//! `kiln bench --profile`: each pass timed on its own.

use super::guards::StepError;
use super::GpuSimulation;
use crate::gpu::context::GpuError;
use crate::gpu::kernels::Kernel;

impl GpuSimulation<'_> {
    /// Times each pass on its own (`calls` dispatches per submission, waited for), after a
    /// rebuild. For profiling only: it advances the state without the step's pairing of passes.
    pub fn profile_passes(&mut self, calls: u32) -> Result<Vec<(&'static str, f64)>, StepError> {
        let time = |sim: &Self,
                    label: &'static str,
                    record: &dyn Fn(&Self, &mut wgpu::CommandEncoder)|
         -> Result<(&'static str, f64), StepError> {
            let device = &sim.ctx.device;
            let mut encoder = device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
            record(sim, &mut encoder);
            let start = std::time::Instant::now();
            sim.ctx.queue.submit([encoder.finish()]);
            device
                .poll(wgpu::PollType::Wait {
                    submission_index: None,
                    timeout: None,
                })
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            Ok((label, start.elapsed().as_secs_f64()))
        };
        let start = std::time::Instant::now();
        let pairs = self.make_room()?;
        let mut out = vec![("rebuild: count", start.elapsed().as_secs_f64())];
        out.push(time(self, "rebuild: list", &|sim, enc| {
            sim.queue_rebuild(enc, pairs)
        })?);
        self.write_clock(1);
        for (kernel, threads) in [
            (Kernel::ContactForces, self.state.n_free),
            (Kernel::Integrate, self.state.n_total),
            (Kernel::ReducePartial, self.state.n_total),
        ] {
            let (label, secs) = time(self, kernel.entry(), &|sim, enc| {
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(kernel.entry()),
                    timestamp_writes: None,
                });
                if kernel == Kernel::Integrate {
                    pass.set_bind_group(1, &sim.clock_group, &[0]);
                }
                for _ in 0..calls {
                    sim.dispatch(&mut pass, kernel, threads);
                }
            })?;
            out.push((label, secs / calls as f64));
        }
        Ok(out)
    }
}

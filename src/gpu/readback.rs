//! Copies from GPU buffers to the host.

use super::context::{GpuContext, GpuError};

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

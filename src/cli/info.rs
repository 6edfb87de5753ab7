//! `kiln info`: the GPU adapters found, the one kiln opens, and the limits that bound a scene's
//! size.

use kiln::gpu::context::{list_adapters, ADAPTER_VARIABLE};
use kiln::gpu::GpuContext;

pub fn info() -> Result<(), Box<dyn std::error::Error>> {
    let all = list_adapters();
    println!("adapters found ({ADAPTER_VARIABLE}=NAME picks one by part of its name):");
    for a in &all {
        println!(
            "  {} ({:?}, {:?}, driver {} {})",
            a.name, a.backend, a.device_type, a.driver, a.driver_info
        );
    }
    let ctx = GpuContext::new()?;
    println!("adapter: {}", ctx.describe());
    ctx.print_notes();
    let l = &ctx.limits;
    println!(
        "max storage buffers per stage: {}",
        l.max_storage_buffers_per_shader_stage
    );
    println!(
        "max storage binding size: {} MiB",
        l.max_storage_buffer_binding_size / (1 << 20)
    );
    println!("max buffer size: {} MiB", l.max_buffer_size / (1 << 20));
    println!(
        "max workgroups per dimension: {}",
        l.max_compute_workgroups_per_dimension
    );
    println!(
        "max invocations per workgroup: {}",
        l.max_compute_invocations_per_workgroup
    );
    println!(
        "min uniform offset alignment: {}",
        l.min_uniform_buffer_offset_alignment
    );
    Ok(())
}

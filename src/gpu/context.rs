//! The wgpu device: one adapter, its own limits requested, reused for every run.

/// Why no GPU device could be opened.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error("no usable GPU adapter: {0}.\n  kiln needs a Vulkan, Metal or DX12 device. On a machine without a GPU install Mesa's\n  CPU driver (lavapipe): `bash scripts/install-lavapipe.sh` (Debian/Ubuntu; Mesa >= 24 where it can be had).\n  To pick one adapter of several, set {ADAPTER_VARIABLE} to part of its name (`kiln info` lists them).")]
    NoAdapter(String),
    #[error("the GPU adapter refused a device: {0}")]
    Device(String),
    #[error("GPU readback failed: {0}")]
    Readback(String),
}

/// A device and queue with the adapter's description.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    /// Compile kernels with naga's runtime checks (bounds checks, loop bounds); off only for
    /// `kiln bench --shader-checks` to measure what they cost.
    pub shader_checks: bool,
    /// The device writes timestamps at the start and end of compute passes (`kiln bench
    /// --profile` times passes on the device where it can).
    pub timestamps: bool,
    /// What a user should know about the adapter before a long run (an old lavapipe, a GPU
    /// without a Vulkan driver, a GPU that refused a device): printed once by the commands that
    /// run simulations.
    pub notes: Vec<String>,
}

/// The environment variable that picks an adapter by (part of) its name, case-insensitive.
pub const ADAPTER_VARIABLE: &str = "KILN_ADAPTER";

/// The first Mesa release whose lavapipe kiln is tuned for; older ones run it
/// [`OLD_LAVAPIPE_SLOWDOWN`] times slower (docs/ARCHITECTURE.md, "Measured speed").
pub const CURRENT_MESA_MAJOR: u32 = 24;
/// How much slower Mesa 22.3's lavapipe ran the D40 drum than Mesa 25's on the same machine.
pub const OLD_LAVAPIPE_SLOWDOWN: f64 = 2.4;

/// The Mesa version in a lavapipe adapter's driver line ("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"
/// gives (25, 0)), or None for another driver.
pub fn mesa_version(info: &wgpu::AdapterInfo) -> Option<(u32, u32)> {
    let text = format!("{} {}", info.driver, info.driver_info);
    let at = text.find("Mesa ")? + "Mesa ".len();
    let mut parts = text[at..]
        .split(|c: char| !c.is_ascii_digit())
        .map(|p| p.parse::<u32>());
    match (parts.next(), parts.next()) {
        (Some(Ok(major)), Some(Ok(minor))) => Some((major, minor)),
        _ => None,
    }
}

/// Whether an adapter runs on the CPU (lavapipe, WARP, SwiftShader).
pub fn is_cpu_adapter(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

/// The adapters to try, in order: the one `wanted` names (a case-insensitive part of its
/// name) alone, else every adapter, real GPUs first (discrete, integrated, virtual), a CPU
/// driver last.
fn candidates(
    mut adapters: Vec<wgpu::Adapter>,
    wanted: Option<&str>,
) -> Result<Vec<wgpu::Adapter>, GpuError> {
    if adapters.is_empty() {
        return Err(GpuError::NoAdapter(
            "the Vulkan loader found no driver (no Vulkan, Metal or DX12 adapter)".into(),
        ));
    }
    if let Some(wanted) = wanted {
        let needle = wanted.to_lowercase();
        let names = adapters
            .iter()
            .map(|a| {
                let i = a.get_info();
                format!("\"{}\" ({:?}, {:?})", i.name, i.backend, i.device_type)
            })
            .collect::<Vec<_>>()
            .join(", ");
        adapters.retain(|a| a.get_info().name.to_lowercase().contains(&needle));
        if adapters.is_empty() {
            return Err(GpuError::NoAdapter(format!(
                "{ADAPTER_VARIABLE}={wanted} names none of the adapters found: {names}"
            )));
        }
        adapters.truncate(1);
        return Ok(adapters);
    }
    adapters.sort_by_key(|a| match a.get_info().device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    });
    Ok(adapters)
}

/// GPU device files of this machine that no adapter stands for (a GPU whose Vulkan driver is
/// missing): NVIDIA's and AMD's compute nodes. (DRM render nodes are left out: virtual
/// machines have them for display-only devices.)
fn unused_gpu_devices() -> Vec<String> {
    let Ok(entries) = std::fs::read_dir("/dev") else {
        return Vec::new();
    };
    let mut found: Vec<String> = entries
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|name| {
            let nvidia = name
                .strip_prefix("nvidia")
                .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
            nvidia || name == "kfd"
        })
        .map(|name| format!("/dev/{name}"))
        .collect();
    found.sort();
    found
}

/// Every adapter the Vulkan, Metal or DX12 loaders offer (`WGPU_BACKEND` narrows them).
fn enumerate_adapters() -> Vec<wgpu::Adapter> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle().with_env());
    pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
}

impl GpuContext {
    /// Opens the adapter [`ADAPTER_VARIABLE`] names, else the fastest kind there is (a discrete
    /// GPU, then an integrated one, then a CPU driver), with its full limits.
    pub fn new() -> Result<Self, GpuError> {
        let adapters = enumerate_adapters();
        let wanted = std::env::var(ADAPTER_VARIABLE)
            .ok()
            .filter(|w| !w.trim().is_empty());
        let all: Vec<wgpu::AdapterInfo> = adapters.iter().map(|a| a.get_info()).collect();
        let mut refused = Vec::new();
        let mut opened = None;
        for adapter in candidates(adapters, wanted.as_deref())? {
            let limits = adapter.limits();
            let features = adapter.features() & wgpu::Features::TIMESTAMP_QUERY;
            match pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("kiln"),
                required_features: features,
                required_limits: limits.clone(),
                experimental_features: Default::default(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })) {
                Ok((device, queue)) => {
                    opened = Some((adapter, device, queue, limits, features));
                    break;
                }
                Err(e) => refused.push((adapter.get_info(), e.to_string())),
            }
        }
        let Some((adapter, device, queue, limits, features)) = opened else {
            let (info, why) = refused.pop().expect("a candidate was tried");
            return Err(GpuError::Device(format!("{}: {why}", info.name)));
        };
        let info = adapter.get_info();
        let mut notes = adapter_notes(&info, &all, wanted.is_some());
        for (gpu, why) in &refused {
            notes.push(format!(
                "\"{}\" ({:?}) refused a device ({why}); running on \"{}\" instead",
                gpu.name, gpu.device_type, info.name
            ));
        }
        Ok(GpuContext {
            device,
            queue,
            info,
            limits,
            shader_checks: true,
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
            notes,
        })
    }

    /// Prints [`Self::notes`] to stderr, each once, as `kiln: note: ...`.
    pub fn print_notes(&self) {
        for n in &self.notes {
            eprintln!("kiln: note: {n}");
        }
    }

    /// One line naming the adapter and backend.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            self.info.name,
            self.info.backend,
            self.info.device_type,
            self.info.driver,
            self.info.driver_info
        )
    }
}

/// The notes [`GpuContext::notes`] holds for adapter `info`, picked from `all`.
pub fn adapter_notes(
    info: &wgpu::AdapterInfo,
    all: &[wgpu::AdapterInfo],
    chosen: bool,
) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some((major, minor)) = mesa_version(info).filter(|_| is_cpu_adapter(info)) {
        if major < CURRENT_MESA_MAJOR {
            notes.push(format!(
                "lavapipe from Mesa {major}.{minor} runs kiln about {OLD_LAVAPIPE_SLOWDOWN}x slower than Mesa >= {CURRENT_MESA_MAJOR} on the same CPU; `bash scripts/install-lavapipe.sh` installs a current one (Debian 12: from bookworm-backports)"
            ));
        }
    }
    if is_cpu_adapter(info) && !chosen && all.iter().all(is_cpu_adapter) {
        let devices = unused_gpu_devices();
        if !devices.is_empty() {
            notes.push(format!(
                "running on the CPU driver \"{}\" although this machine has a GPU ({}) that no Vulkan driver offers: install its Vulkan driver (NVIDIA: the driver's Vulkan ICD, e.g. Debian's nvidia-vulkan-icd; AMD: mesa-vulkan-drivers), then `kiln info` lists it",
                info.name,
                devices.join(", ")
            ));
        }
    }
    notes
}

/// Every adapter the instance finds (`kiln info`), as their descriptions.
pub fn list_adapters() -> Vec<wgpu::AdapterInfo> {
    enumerate_adapters().iter().map(|a| a.get_info()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn adapter(name: &str, kind: wgpu::DeviceType, driver_info: &str) -> wgpu::AdapterInfo {
        wgpu::AdapterInfo {
            name: name.into(),
            driver: "llvmpipe".into(),
            driver_info: driver_info.into(),
            ..wgpu::AdapterInfo::new(kind, wgpu::Backend::Vulkan)
        }
    }

    #[test]
    fn mesa_versions_are_read_from_the_driver_line() {
        let cpu = wgpu::DeviceType::Cpu;
        let new = adapter("llvmpipe", cpu, "Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)");
        assert_eq!(mesa_version(&new), Some((25, 0)));
        let old = adapter("llvmpipe", cpu, "Mesa 22.3.6 (LLVM 15.0.6)");
        assert_eq!(mesa_version(&old), Some((22, 3)));
        let nvidia = wgpu::AdapterInfo {
            driver: "NVIDIA".into(),
            ..adapter("NVIDIA H100", wgpu::DeviceType::DiscreteGpu, "580.95")
        };
        assert_eq!(mesa_version(&nvidia), None);
    }

    #[test]
    fn an_old_lavapipe_gets_one_note_and_a_current_one_none() {
        let cpu = wgpu::DeviceType::Cpu;
        let old = adapter("llvmpipe", cpu, "Mesa 22.3.6 (LLVM 15.0.6)");
        let notes = adapter_notes(&old, std::slice::from_ref(&old), false);
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(notes[0].contains("22.3") && notes[0].contains("install-lavapipe.sh"));
        let new = adapter("llvmpipe", cpu, "Mesa 25.0.7 (LLVM 15.0.6)");
        assert!(adapter_notes(&new, &[], true).is_empty());
    }
}

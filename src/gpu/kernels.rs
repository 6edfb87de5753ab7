//! The compute kernels: WGSL sources composed with a generated prelude (constants and binding
//! declarations), compiled once into pipelines. Binding numbers exist only here, generated from
//! each kernel's list of buffer names, so the WGSL and the Rust cannot disagree on them.

use std::collections::HashMap;

/// Threads per workgroup of the per-particle passes (`WORKGROUP_SIZE` in WGSL).
pub const WORKGROUP_SIZE: u32 = 64;
/// Threads of the reduction and scan passes (fixed at 256 in their WGSL).
pub const REDUCE_THREADS: u32 = 256;

/// How a pass uses a buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Uniform,
    Read,
    ReadWrite,
}

/// A kernel: its WGSL entry point (also its label and the name of its file's pass), the files
/// it needs, and the buffers it binds, in binding order.
pub struct KernelSpec {
    pub entry: &'static str,
    pub source: &'static str,
    pub uses_grid: bool,
    pub uses_laws: bool,
    pub uses_clock: bool,
    pub bindings: &'static [(&'static str, Access)],
}

const COMMON: &str = include_str!("../../shaders/common.wgsl");
const GRID: &str = include_str!("../../shaders/grid.wgsl");
const LAWS: [&str; 6] = [
    include_str!("../../shaders/laws/normal.wgsl"),
    include_str!("../../shaders/laws/adhesion.wgsl"),
    include_str!("../../shaders/laws/tangential.wgsl"),
    include_str!("../../shaders/laws/tangential_adhesion.wgsl"),
    include_str!("../../shaders/laws/history.wgsl"),
    include_str!("../../shaders/laws/contact.wgsl"),
];
const CONTACT_FORCES: &str = include_str!("../../shaders/contact_forces.wgsl");
const INTEGRATE: &str = include_str!("../../shaders/integrate.wgsl");
const BIN: &str = include_str!("../../shaders/bin.wgsl");
const NEIGHBORS: &str = include_str!("../../shaders/neighbors.wgsl");
const REDUCE: &str = include_str!("../../shaders/reduce.wgsl");

use Access::{Read, ReadWrite, Uniform};

/// Every kernel of the step, in the order a step and a rebuild run them.
pub static KERNELS: &[KernelSpec] = &[
    KernelSpec {
        entry: "contact_forces",
        source: CONTACT_FORCES,
        uses_grid: false,
        uses_laws: true,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("pos", Read),
            ("vel", Read),
            ("omega", Read),
            ("body", Read),
            ("pairs", Read),
            ("nbr", Read),
            ("nbr_count", Read),
            ("nbr_first_owned", Read),
            ("partner", Read),
            ("hist_a", ReadWrite),
            ("hist_b", ReadWrite),
            ("hist_c", ReadWrite),
            ("slot_force", ReadWrite),
            ("slot_torque", ReadWrite),
            ("temp", Read),
            ("slot_heat", ReadWrite),
            ("contact_times", ReadWrite),
            ("flags", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "integrate",
        source: INTEGRATE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: true,
        bindings: &[
            ("params", Uniform),
            ("pos", ReadWrite),
            ("vel", ReadWrite),
            ("omega", ReadWrite),
            ("quat", ReadWrite),
            ("wall_ref", Read),
            ("nbr_count", Read),
            ("slot_force", Read),
            ("slot_torque", Read),
            ("contact_stats", ReadWrite),
            ("temp", ReadWrite),
            ("slot_heat", Read),
        ],
    },
    KernelSpec {
        entry: "bin_count",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("pos", Read),
            ("cell_of", ReadWrite),
            ("cell_rank", ReadWrite),
            ("cell_count", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "bin_scan",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("cell_count", ReadWrite),
            ("cell_start", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "bin_scatter",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("cell_of", Read),
            ("cell_rank", Read),
            ("cell_start", Read),
            ("cell_sorted", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "build_neighbors",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("pos", Read),
            ("cell_start", Read),
            ("cell_sorted", Read),
            ("nbr_new", ReadWrite),
            ("nbr_count_new", ReadWrite),
            ("nbr_first_owned", ReadWrite),
            ("flags", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "carry_history",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("nbr", Read),
            ("nbr_count", Read),
            ("nbr_new", Read),
            ("nbr_count_new", Read),
            ("hist_a", Read),
            ("hist_b", Read),
            ("hist_c", Read),
            ("hist_a_new", ReadWrite),
            ("hist_b_new", ReadWrite),
            ("hist_c_new", ReadWrite),
            ("partner", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "reduce_partial",
        source: REDUCE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("pos", Read),
            ("vel", Read),
            ("omega", Read),
            ("pos_build", Read),
            ("contact_stats", Read),
            ("temp", Read),
            ("partials", ReadWrite),
        ],
    },
    KernelSpec {
        entry: "reduce_final",
        source: REDUCE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: false,
        bindings: &[
            ("params", Uniform),
            ("partials", Read),
            ("reduced", ReadWrite),
        ],
    },
];

/// The WGSL type of a named buffer (one place for all kernels).
pub fn wgsl_type(name: &str) -> &'static str {
    match name {
        "params" => "StepParams",
        "pairs" => "array<PairParams>",
        "pos" | "vel" | "omega" | "quat" | "wall_ref" | "pos_build" | "hist_a" | "hist_b"
        | "hist_c" | "hist_a_new" | "hist_b_new" | "hist_c_new" | "slot_force" | "slot_torque" => {
            "array<vec4<f32>>"
        }
        "contact_stats" => "array<vec4<f32>>",
        "temp" => "array<vec4<f32>>",
        "slot_heat" => "array<vec2<f32>>",
        "cell_count" | "flags" | "contact_times" => "array<atomic<u32>>",
        "partials" => "array<Reduced>",
        "reduced" => "Reduced",
        _ => "array<u32>",
    }
}

/// Compile-time constants of a simulation's kernels: the list capacity, and which optional
/// sub-models any pair of the scene uses. A scene that does not use a sub-model gets kernels
/// without it (the shader compiler removes the code behind a false constant), not a runtime
/// branch per contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KernelConstants {
    /// Neighbour-list capacity per particle.
    pub max_neighbors: u32,
    /// Some pair yields (elastic–plastic normal law, eqs. 2.7–2.9).
    pub plastic: bool,
    /// Some pair has contact damping (eq. 2.32).
    pub damping: bool,
    /// The scene conducts heat (eqs. 2.33–2.34).
    pub heat: bool,
    /// Some pair adheres (Thornton–Ning normal, Thornton–Yin tangential, eqs. 2.14–2.31).
    pub adhesion: bool,
    /// The scene reads particle orientations (an orientation image): quaternions are advanced.
    pub orientation: bool,
}

impl KernelConstants {
    /// The constants a pair table needs.
    pub fn for_pairs(
        max_neighbors: u32,
        pairs: &crate::materials::PairTable,
        heat: bool,
        orientation: bool,
    ) -> Self {
        KernelConstants {
            max_neighbors,
            plastic: pairs.pairs().iter().any(|p| p.yield_pressure.is_some()),
            damping: pairs.pairs().iter().any(|p| p.damping > 0.0),
            heat,
            adhesion: pairs.pairs().iter().any(|p| p.surface_energy > 0.0),
            orientation,
        }
    }
}

/// The bindings of a kernel's source file: every buffer any kernel of that file names, in first
/// use order, with the strongest access any of them needs. A module declares them all (its
/// other entry points refer to them); each kernel's layout holds the ones it names.
pub fn file_bindings(spec: &KernelSpec) -> Vec<(&'static str, Access)> {
    let mut out: Vec<(&'static str, Access)> = Vec::new();
    for k in KERNELS.iter().filter(|k| k.source == spec.source) {
        for &(name, access) in k.bindings {
            match out.iter_mut().find(|(n, _)| *n == name) {
                Some(entry) if access == ReadWrite => entry.1 = ReadWrite,
                Some(_) => {}
                None => out.push((name, access)),
            }
        }
    }
    out
}

/// The generated prelude: workgroup size, list capacity and the `MODEL_*` switches.
fn prelude(entry: &str, c: KernelConstants) -> String {
    format!(
        "// Generated prelude for `{entry}`.\n\
         const WORKGROUP_SIZE: u32 = {WORKGROUP_SIZE}u;\n\
         const MAX_NEIGHBORS: u32 = {}u;\n\
         const MODEL_PLASTIC: bool = {};\n\
         const MODEL_DAMPING: bool = {};\n\
         const MODEL_HEAT: bool = {};\n\
         const MODEL_ADHESION: bool = {};\n\
         const MODEL_ORIENTATION: bool = {};\n",
        c.max_neighbors, c.plastic, c.damping, c.heat, c.adhesion, c.orientation
    )
}

/// A kernel outside the step that evaluates the contact laws (the tests' law probe): the
/// prelude, the shared structs and every law file, then `source` with its own bindings.
pub fn compose_with_laws(entry: &str, constants: KernelConstants, source: &str) -> String {
    let mut s = prelude(entry, constants);
    s.push_str(COMMON);
    LAWS.iter().for_each(|l| s.push_str(l));
    s.push_str(source);
    s
}

/// The full WGSL source of one kernel: prelude, shared files, bindings, pass.
pub fn compose(spec: &KernelSpec, constants: KernelConstants) -> String {
    let mut s = prelude(spec.entry, constants);
    s.push_str(COMMON);
    if spec.uses_grid {
        s.push_str(GRID);
    }
    if spec.uses_laws {
        LAWS.iter().for_each(|l| s.push_str(l));
    }
    for (b, (name, access)) in file_bindings(spec).iter().enumerate() {
        let space = match access {
            Uniform => "uniform",
            Read => "storage, read",
            ReadWrite => "storage, read_write",
        };
        s.push_str(&format!(
            "@group(0) @binding({b}) var<{space}> {name}: {};\n",
            wgsl_type(name)
        ));
    }
    if spec.uses_clock {
        s.push_str("@group(1) @binding(0) var<uniform> clock: StepClock;\n");
    }
    s.push_str(spec.source);
    s
}

/// A compiled kernel and its bind-group layout.
pub struct Kernel {
    pub pipeline: wgpu::ComputePipeline,
    pub layout: wgpu::BindGroupLayout,
}

/// All compiled kernels of a simulation, by entry name.
pub struct GpuKernels {
    pub kernels: HashMap<&'static str, Kernel>,
    pub clock_layout: wgpu::BindGroupLayout,
}

impl GpuKernels {
    pub fn new(device: &wgpu::Device, constants: KernelConstants) -> Self {
        let clock_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("clock"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<
                        super::params::StepClock,
                    >() as u64),
                },
                count: None,
            }],
        });
        let kernels = KERNELS
            .iter()
            .map(|spec| {
                let source = compose(spec, constants);
                let desc = wgpu::ShaderModuleDescriptor {
                    label: Some(spec.entry),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                };
                let module = device.create_shader_module(desc);
                let entries: Vec<_> = file_bindings(spec)
                    .into_iter()
                    .enumerate()
                    .filter(|(_, (name, _))| spec.bindings.iter().any(|(n, _)| n == name))
                    .map(|(b, (_, access))| wgpu::BindGroupLayoutEntry {
                        binding: b as u32,
                        visibility: wgpu::ShaderStages::COMPUTE,
                        ty: wgpu::BindingType::Buffer {
                            ty: match access {
                                Uniform => wgpu::BufferBindingType::Uniform,
                                Read => wgpu::BufferBindingType::Storage { read_only: true },
                                ReadWrite => wgpu::BufferBindingType::Storage { read_only: false },
                            },
                            has_dynamic_offset: false,
                            min_binding_size: None,
                        },
                        count: None,
                    })
                    .collect();
                let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some(spec.entry),
                    entries: &entries,
                });
                let groups: Vec<Option<&wgpu::BindGroupLayout>> = if spec.uses_clock {
                    vec![Some(&layout), Some(&clock_layout)]
                } else {
                    vec![Some(&layout)]
                };
                let pipeline_layout =
                    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some(spec.entry),
                        bind_group_layouts: &groups,
                        immediate_size: 0,
                    });
                let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(spec.entry),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some(spec.entry),
                    compilation_options: Default::default(),
                    cache: None,
                });
                (spec.entry, Kernel { pipeline, layout })
            })
            .collect();
        GpuKernels {
            kernels,
            clock_layout,
        }
    }

    /// The kernel with this entry name.
    pub fn get(&self, entry: &str) -> &Kernel {
        &self.kernels[entry]
    }
}

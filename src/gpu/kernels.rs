//! The compute kernels: WGSL sources composed with a generated prelude (constants and binding
//! declarations), compiled once into pipelines. Binding numbers exist only here, generated from
//! each kernel's list of buffer names, so the WGSL and the Rust cannot disagree on them.

use std::ops::Index;

use super::buffers::{Buffer, GpuBuffers};
use super::mirrors::{self, Mirror, MirrorAccess, ParticleMirrors, MIRROR_SHIFT, MIRROR_WIDTH};

/// Threads per workgroup of the per-particle passes (`WORKGROUP_SIZE` in WGSL).
pub const WORKGROUP_SIZE: u32 = 64;
/// Particles each `reduce_partial` invocation combines in order into one partial
/// (`REDUCE_CHUNK` in WGSL).
pub const REDUCE_CHUNK: u32 = 16;

/// How a pass uses a buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Uniform,
    Read,
    ReadWrite,
}

/// Every kernel of the step and the rebuild, in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    ContactForces,
    PlaneContacts,
    Integrate,
    BinCount,
    BinScan,
    BinScatter,
    CountNeighbors,
    ScanNeighbors,
    FillNeighbors,
    LinkPartners,
    CarryHistory,
    ReducePartial,
    ReduceFinal,
}

impl Kernel {
    /// All kernels, in [`KERNELS`] order.
    pub const ALL: [Kernel; 13] = [
        Kernel::ContactForces,
        Kernel::PlaneContacts,
        Kernel::Integrate,
        Kernel::BinCount,
        Kernel::BinScan,
        Kernel::BinScatter,
        Kernel::CountNeighbors,
        Kernel::ScanNeighbors,
        Kernel::FillNeighbors,
        Kernel::LinkPartners,
        Kernel::CarryHistory,
        Kernel::ReducePartial,
        Kernel::ReduceFinal,
    ];

    /// Its specification.
    pub fn spec(self) -> &'static KernelSpec {
        &KERNELS[self as usize]
    }

    /// Its WGSL entry point (also its wgpu label).
    pub fn entry(self) -> &'static str {
        self.spec().entry
    }
}

/// A kernel: its WGSL entry point (also its label and the name of its file's pass), the files
/// it needs, and the buffers it binds, in binding order.
pub struct KernelSpec {
    pub kernel: Kernel,
    pub entry: &'static str,
    pub source: &'static str,
    pub uses_grid: bool,
    pub uses_laws: bool,
    pub uses_clock: bool,
    /// The mirror textures it binds (`mirrors.rs`), after the buffers.
    pub mirrors: &'static [(Mirror, MirrorAccess)],
    pub bindings: &'static [(Buffer, Access)],
}

const COMMON: &str = include_str!("../../shaders/common.wgsl");
const GRID: &str = include_str!("../../shaders/grid.wgsl");
const LAWS: [&str; 7] = [
    include_str!("../../shaders/laws/normal.wgsl"),
    include_str!("../../shaders/laws/adhesion.wgsl"),
    include_str!("../../shaders/laws/tangential.wgsl"),
    include_str!("../../shaders/laws/tangential_adhesion.wgsl"),
    include_str!("../../shaders/laws/history.wgsl"),
    include_str!("../../shaders/laws/janus.wgsl"),
    include_str!("../../shaders/laws/contact.wgsl"),
];
const CONTACT_FORCES: &str = include_str!("../../shaders/contact_forces.wgsl");
const INTEGRATE: &str = include_str!("../../shaders/integrate.wgsl");
const PLANE_CONTACTS: &str = include_str!("../../shaders/plane_contacts.wgsl");
const BIN: &str = include_str!("../../shaders/bin.wgsl");
const NEIGHBORS: &str = include_str!("../../shaders/neighbors.wgsl");
const REDUCE: &str = include_str!("../../shaders/reduce.wgsl");

use Access::{Read, ReadWrite, Uniform};
use Buffer as B;

/// The position mirrors, read.
const POSITION_MIRRORS: &[(Mirror, MirrorAccess)] = &[
    (Mirror::Pos, MirrorAccess::Read),
    (Mirror::PosCell, MirrorAccess::Read),
];

/// `contact_forces`' mirrors: the positions and the pair table, read.
const CONTACT_MIRRORS: &[(Mirror, MirrorAccess)] = &[
    (Mirror::Pos, MirrorAccess::Read),
    (Mirror::PosCell, MirrorAccess::Read),
    (Mirror::PairTable, MirrorAccess::Read),
];

/// The buffers of the two passes that visit each particle's neighbours (`visit_neighbors`
/// counts, then fills).
const NEIGHBOR_VISIT: &[(Buffer, Access)] = &[
    (B::Params, Uniform),
    (B::CellStart, Read),
    (B::CellSorted, Read),
    (B::PairCount, ReadWrite),
    (B::RefCount, ReadWrite),
    (B::PairStartNew, ReadWrite),
    (B::RefStart, ReadWrite),
    (B::PairPartnerNew, ReadWrite),
    (B::RefPair, ReadWrite),
];

/// Every kernel of the step, indexed by [`Kernel`].
pub static KERNELS: [KernelSpec; 13] = [
    KernelSpec {
        kernel: Kernel::ContactForces,
        entry: "contact_forces",
        source: CONTACT_FORCES,
        uses_grid: false,
        uses_laws: true,
        uses_clock: false,
        mirrors: CONTACT_MIRRORS,
        bindings: &[
            (B::Params, Uniform),
            (B::Vel, Read),
            (B::Omega, Read),
            (B::Body, Read),
            (B::BodyFaces, Read),
            (B::Quat, Read),
            (B::PairStart, Read),
            (B::PairPartner, ReadWrite),
            (B::HistA, ReadWrite),
            (B::HistB, ReadWrite),
            (B::HistC, ReadWrite),
            (B::PairForce, ReadWrite),
            (B::PairTorque, ReadWrite),
            (B::Temp, Read),
            (B::PairHeat, ReadWrite),
            (B::TempCompanion, Read),
            (B::PairHeatCompanion, ReadWrite),
            (B::OwnEffect, ReadWrite),
            (B::WallRef, Read),
            (B::ContactTimes, ReadWrite),
            (B::Flags, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::PlaneContacts,
        entry: "plane_contacts",
        source: PLANE_CONTACTS,
        uses_grid: false,
        uses_laws: true,
        uses_clock: true,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::Pos, Read),
            (B::PosCell, Read),
            (B::Vel, Read),
            (B::Omega, Read),
            (B::Body, Read),
            (B::Temp, Read),
            (B::TempCompanion, Read),
            (B::BodyFaces, Read),
            (B::Quat, Read),
            (B::Planes, Read),
            (B::PlanePairs, Read),
            (B::PlaneHistA, ReadWrite),
            (B::PlaneHistB, ReadWrite),
            (B::PlaneHistC, ReadWrite),
            (B::PlaneEffect, ReadWrite),
            (B::ContactTimes, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::Integrate,
        entry: "integrate",
        source: INTEGRATE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: true,
        mirrors: &[
            (Mirror::Pos, MirrorAccess::Write),
            (Mirror::PosCell, MirrorAccess::Write),
        ],
        bindings: &[
            (B::Params, Uniform),
            (B::Pos, ReadWrite),
            (B::PosCell, ReadWrite),
            (B::Vel, ReadWrite),
            (B::Omega, ReadWrite),
            (B::Quat, ReadWrite),
            (B::WallRef, Read),
            (B::WallClock, Read),
            (B::OwnEffect, ReadWrite),
            (B::RefStart, Read),
            (B::RefPair, Read),
            (B::PairPartner, Read),
            (B::PairForce, Read),
            (B::PairTorque, Read),
            (B::Temp, ReadWrite),
            (B::PairHeat, Read),
            (B::TempCompanion, ReadWrite),
            (B::PairHeatCompanion, Read),
            (B::PlaneEffect, Read),
        ],
    },
    KernelSpec {
        kernel: Kernel::BinCount,
        entry: "bin_count",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: POSITION_MIRRORS,
        bindings: &[
            (B::Params, Uniform),
            (B::PosBuild, ReadWrite),
            (B::CellOf, ReadWrite),
            (B::CellRank, ReadWrite),
            (B::CellCount, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::BinScan,
        entry: "bin_scan",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::CellCount, ReadWrite),
            (B::CellStart, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::BinScatter,
        entry: "bin_scatter",
        source: BIN,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::CellOf, Read),
            (B::CellRank, Read),
            (B::CellStart, Read),
            (B::CellSorted, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::CountNeighbors,
        entry: "count_neighbors",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: POSITION_MIRRORS,
        bindings: NEIGHBOR_VISIT,
    },
    KernelSpec {
        kernel: Kernel::ScanNeighbors,
        entry: "scan_neighbors",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::PairCount, Read),
            (B::RefCount, Read),
            (B::PairStartNew, ReadWrite),
            (B::RefStart, ReadWrite),
            (B::Flags, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::FillNeighbors,
        entry: "fill_neighbors",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: POSITION_MIRRORS,
        bindings: NEIGHBOR_VISIT,
    },
    KernelSpec {
        kernel: Kernel::LinkPartners,
        entry: "link_partners",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::PairStartNew, Read),
            (B::PairPartnerNew, Read),
            (B::RefStart, Read),
            (B::RefPair, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::CarryHistory,
        entry: "carry_history",
        source: NEIGHBORS,
        uses_grid: true,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::PairStart, Read),
            (B::PairPartner, Read),
            (B::PairStartNew, Read),
            (B::PairPartnerNew, ReadWrite),
            (B::PairForce, Read),
            (B::PairTorque, Read),
            (B::PairHeat, Read),
            (B::HistA, ReadWrite),
            (B::HistB, ReadWrite),
            (B::HistC, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::ReducePartial,
        entry: "reduce_partial",
        source: REDUCE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::Pos, Read),
            (B::PosCell, Read),
            (B::Vel, Read),
            (B::Omega, Read),
            (B::PosBuild, Read),
            (B::OwnEffect, Read),
            (B::Temp, Read),
            (B::TempCompanion, Read),
            (B::Replicas, Read),
            (B::Partials, ReadWrite),
        ],
    },
    KernelSpec {
        kernel: Kernel::ReduceFinal,
        entry: "reduce_final",
        source: REDUCE,
        uses_grid: false,
        uses_laws: false,
        uses_clock: false,
        mirrors: &[],
        bindings: &[
            (B::Params, Uniform),
            (B::Partials, Read),
            (B::Reduced, ReadWrite),
        ],
    },
];

/// Compile-time constants of a simulation's kernels: which optional
/// sub-models any pair of the scene uses. A scene that does not use a sub-model gets kernels
/// without it (the shader compiler removes the code behind a false constant), not a runtime
/// branch per contact. The default has every optional sub-model off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct KernelConstants {
    /// Some pair yields (elastic–plastic normal law, eqs. 2.7–2.9).
    pub plastic: bool,
    /// Some pair has contact damping (eq. 2.32).
    pub damping: bool,
    /// The scene conducts heat (eqs. 2.33–2.34).
    pub heat: bool,
    /// A companion temperature field rides along (`[heat.companion]`).
    pub companion: bool,
    /// Some pair adheres (Thornton–Ning normal, Thornton–Yin tangential, eqs. 2.14–2.31).
    pub adhesion: bool,
    /// The scene reads particle orientations (a Janus species or an orientation image):
    /// quaternions are advanced.
    pub orientation: bool,
    /// A Janus species: contacts read the face each particle touches (`laws/janus.wgsl`).
    pub janus: bool,
    /// Planar walls (`N_PLANES`; 0 compiles the plane pass and its sums out).
    pub planes: u32,
}

impl KernelConstants {
    /// Kernels with every sub-model either has (for replicas sharing a state).
    pub fn union(self, other: Self) -> Self {
        KernelConstants {
            plastic: self.plastic || other.plastic,
            damping: self.damping || other.damping,
            heat: self.heat || other.heat,
            companion: self.companion || other.companion,
            adhesion: self.adhesion || other.adhesion,
            orientation: self.orientation || other.orientation,
            janus: self.janus || other.janus,
            planes: self.planes.max(other.planes),
        }
    }

    /// The constants a pair table needs.
    pub fn for_pairs(
        pairs: &crate::materials::PairTable,
        heat: Option<&crate::scene::Heat>,
        orientation: bool,
    ) -> Self {
        KernelConstants {
            plastic: pairs
                .pairs()
                .iter()
                .chain(pairs.plane_pairs())
                .any(|p| p.yield_pressure.is_some()),
            damping: pairs
                .pairs()
                .iter()
                .chain(pairs.plane_pairs())
                .any(|p| p.damping > 0.0),
            heat: heat.is_some(),
            companion: heat.is_some_and(|h| h.companion.is_some()),
            adhesion: pairs
                .pairs()
                .iter()
                .chain(pairs.plane_pairs())
                .any(|p| p.surface_energy > 0.0),
            orientation: orientation || pairs.has_janus(),
            janus: pairs.has_janus(),
            planes: pairs.n_planes() as u32,
        }
    }
}

/// The bindings of a kernel's source file: every buffer any kernel of that file names, in first
/// use order, with the strongest access any of them needs. A module declares them all (its
/// other entry points refer to them); each kernel's layout holds the ones it names.
pub fn file_bindings(spec: &KernelSpec) -> Vec<(Buffer, Access)> {
    let mut out: Vec<(Buffer, Access)> = Vec::new();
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

/// The mirrors of `spec`'s file, in binding order (after its buffers): declared in every kernel
/// of a file if one uses them (its shared functions may), as [`file_bindings`] does for
/// buffers; bound only where the kernel names them. One file uses a mirror one way.
pub fn file_mirrors(spec: &KernelSpec) -> Vec<(Mirror, MirrorAccess)> {
    let mut out: Vec<(Mirror, MirrorAccess)> = Vec::new();
    for k in KERNELS.iter().filter(|k| k.source == spec.source) {
        for &(mirror, access) in k.mirrors {
            match out.iter().find(|(m, _)| *m == mirror) {
                Some(&(_, a)) => assert_eq!(a, access, "{mirror:?} used two ways in one file"),
                None => out.push((mirror, access)),
            }
        }
    }
    out
}

/// The binding of each mirror `spec` names: after the file's buffers, in the file's order.
fn mirror_bindings(spec: &KernelSpec) -> Vec<(Mirror, MirrorAccess, u32)> {
    let first = file_bindings(spec).len() as u32;
    file_mirrors(spec)
        .into_iter()
        .enumerate()
        .filter(|(_, (m, _))| spec.mirrors.iter().any(|(n, _)| n == m))
        .map(|(k, (m, a))| (m, a, first + k as u32))
        .collect()
}

/// The generated prelude: workgroup size and the `MODEL_*` switches.
/// The constants Rust and WGSL share, written once here (from their Rust homes) and emitted
/// into every kernel's prelude: (name, WGSL type, value). No shader defines or spells them
/// (`shared_constants_are_spelled_only_in_rust`).
pub fn shared_constants() -> Vec<(&'static str, &'static str, String)> {
    use crate::laws::adhesion::{JKR_ITERATIONS, JKR_TOLERANCE, YIELD_ITERATIONS};
    use crate::laws::history::{
        AGE_LIMIT, AGE_SHIFT, FLAG_INCREASING, FLAG_OWNER_FACE_B, FLAG_PARTNER_FACE_B, FLAG_PEELED,
    };
    let subcells = super::frame::POSITION_SUBCELLS as u32;
    let u = |v: u32| format!("{v}u");
    vec![
        ("PAIR_OPEN", "u32", u(super::buffers::PAIR_OPEN)),
        ("POSITION_SUBCELLS", "i32", subcells.to_string()),
        ("POSITION_SUBCELL_BITS", "u32", u(subcells.trailing_zeros())),
        ("AGE_SHIFT", "u32", u(AGE_SHIFT)),
        ("AGE_LIMIT", "u32", u(AGE_LIMIT)),
        ("FLAG_INCREASING", "u32", u(FLAG_INCREASING)),
        ("FLAG_PEELED", "u32", u(FLAG_PEELED)),
        ("FLAG_OWNER_FACE_B", "u32", u(FLAG_OWNER_FACE_B)),
        ("FLAG_PARTNER_FACE_B", "u32", u(FLAG_PARTNER_FACE_B)),
        ("JKR_ITERATIONS", "u32", u(JKR_ITERATIONS)),
        ("JKR_TOLERANCE", "f32", format!("{JKR_TOLERANCE:e}")),
        ("YIELD_ITERATIONS", "u32", u(YIELD_ITERATIONS)),
        (
            "CONTACT_TIME_BINS",
            "u32",
            u(super::buffers::CONTACT_TIME_BINS as u32),
        ),
        ("SCAN_THREADS", "u32", u(SCAN_THREADS)),
    ]
}

/// Threads of the one workgroup that runs a rebuild's scans (bin_scan, scan_neighbors).
pub const SCAN_THREADS: u32 = 256;

fn prelude(entry: &str, c: KernelConstants) -> String {
    let shared: String = shared_constants()
        .iter()
        .map(|(name, ty, value)| format!("const {name}: {ty} = {value};\n"))
        .collect();
    shared_prelude(entry, c) + &shared
}

fn shared_prelude(entry: &str, c: KernelConstants) -> String {
    format!(
        "// Generated prelude for `{entry}`.\n\
         const WORKGROUP_SIZE: u32 = {WORKGROUP_SIZE}u;\n\
         const MODEL_PLASTIC: bool = {};\n\
         const MODEL_DAMPING: bool = {};\n\
         const MODEL_HEAT: bool = {};\n\
         const MODEL_COMPANION: bool = {};\n\
         const MODEL_ADHESION: bool = {};\n\
         const MODEL_ORIENTATION: bool = {};\n\
         const MODEL_JANUS: bool = {};\n\
         const N_PLANES: u32 = {}u;\n\
         const MODEL_PLANES: bool = {};\n\
         const MIRROR_WIDTH: u32 = {MIRROR_WIDTH}u;\n\
         const MIRROR_SHIFT: u32 = {MIRROR_SHIFT}u;\n\
         const REDUCE_CHUNK: u32 = {REDUCE_CHUNK}u;\n",
        c.plastic,
        c.damping,
        c.heat,
        c.companion,
        c.adhesion,
        c.orientation,
        c.janus,
        c.planes,
        c.planes > 0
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
    let bindings = file_bindings(spec);
    for (b, (name, access)) in bindings.iter().enumerate() {
        let space = match access {
            Uniform => "uniform",
            Read => "storage, read",
            ReadWrite => "storage, read_write",
        };
        s.push_str(&format!(
            "@group(0) @binding({b}) var<{space}> {}: {};\n",
            name.name(),
            name.wgsl_type()
        ));
    }
    for (k, (mirror, access)) in file_mirrors(spec).into_iter().enumerate() {
        s.push_str(&mirrors::declaration(mirror, access, bindings.len() + k));
    }
    if spec.uses_clock {
        s.push_str("@group(1) @binding(0) var<uniform> clock: StepClock;\n");
    }
    s.push_str(spec.source);
    s
}

/// A compiled kernel and its bind-group layout.
pub struct CompiledKernel {
    pub pipeline: wgpu::ComputePipeline,
    pub layout: wgpu::BindGroupLayout,
}

/// All compiled kernels of a simulation (code only: the buffers are `GpuState`'s), indexed by
/// [`Kernel`].
pub struct GpuKernels {
    kernels: Vec<CompiledKernel>,
    pub clock_layout: wgpu::BindGroupLayout,
}

/// The bind group of each kernel over one simulation's buffers, indexed by [`Kernel`].
pub struct KernelBindGroups(Vec<wgpu::BindGroup>);

impl Index<Kernel> for KernelBindGroups {
    type Output = wgpu::BindGroup;
    fn index(&self, k: Kernel) -> &wgpu::BindGroup {
        &self.0[k as usize]
    }
}

impl GpuKernels {
    /// The kernels of `constants`, with naga's runtime checks unless `checks` is false.
    pub fn new(device: &wgpu::Device, constants: KernelConstants, checks: bool) -> Self {
        let clock_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("clock"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: Some(
                        <super::params::StepClock as encase::ShaderType>::min_size(),
                    ),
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
                let module = if checks {
                    device.create_shader_module(desc)
                } else {
                    // SAFETY: the kernels' indices are bounded by construction (pair and cell
                    // indices from the counts they were built with) and the tests run with the
                    // checks on, where an out-of-range access is clamped; only `kiln bench
                    // --shader-checks off|both` compiles them without, to measure the checks.
                    unsafe {
                        device.create_shader_module_trusted(
                            desc,
                            wgpu::ShaderRuntimeChecks::unchecked(),
                        )
                    }
                };
                let bindings = file_bindings(spec);
                let mut entries: Vec<_> = bindings
                    .iter()
                    .enumerate()
                    .filter(|(_, (name, _))| spec.bindings.iter().any(|(n, _)| n == name))
                    .map(|(b, &(_, access))| wgpu::BindGroupLayoutEntry {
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
                entries.extend(
                    mirror_bindings(spec)
                        .into_iter()
                        .map(|(mirror, access, b)| mirror.layout_entry(access, b)),
                );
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
                CompiledKernel { pipeline, layout }
            })
            .collect();
        GpuKernels {
            kernels,
            clock_layout,
        }
    }

    /// A compiled kernel.
    pub fn get(&self, k: Kernel) -> &CompiledKernel {
        &self.kernels[k as usize]
    }

    /// Binds every kernel to the buffers it names and, where it uses them, the mirrors.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        buffers: &GpuBuffers,
        mirrors: &ParticleMirrors,
    ) -> KernelBindGroups {
        let groups = KERNELS
            .iter()
            .map(|spec| {
                let bindings = file_bindings(spec);
                let mut entries: Vec<_> = bindings
                    .iter()
                    .enumerate()
                    .filter(|(_, (b, _))| spec.bindings.iter().any(|(n, _)| n == b))
                    .map(|(binding, &(b, _))| wgpu::BindGroupEntry {
                        binding: binding as u32,
                        resource: buffers[b].as_entire_binding(),
                    })
                    .collect();
                entries.extend(
                    mirror_bindings(spec)
                        .into_iter()
                        .map(|(mirror, _, b)| mirrors.entry(mirror, b)),
                );
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(spec.entry),
                    layout: &self.get(spec.kernel).layout,
                    entries: &entries,
                })
            })
            .collect();
        KernelBindGroups(groups)
    }
}

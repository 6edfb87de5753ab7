//! Every composed kernel parses and validates with naga (no adapter needed) for every
//! combination of the optional models, and so does the render shader; the host mirrors of the
//! WGSL structs (encase `ShaderType`s) lay out every field at the WGSL's offset.

use encase::ShaderType;
use glam::{IVec4, Mat4, UVec3, Vec2, Vec3, Vec4};
use kiln::gpu::kernels::{compose, Kernel, KernelConstants, KERNELS};
use kiln::gpu::params::{
    storage_bytes, uniform_bytes, PairParams, Plane, Reduced, Replica, StepClock, StepParams,
};

/// All combinations of the `MODEL_*` switches (planar walls: none or two), the companion
/// field only with heat: 2^7 + 2^6.
fn every_model() -> impl Iterator<Item = KernelConstants> {
    (0..256u32)
        .filter(|bits| bits & 128 == 0 || bits & 4 != 0)
        .map(|bits| KernelConstants {
            plastic: bits & 1 != 0,
            damping: bits & 2 != 0,
            heat: bits & 4 != 0,
            companion: bits & 128 != 0,
            adhesion: bits & 8 != 0,
            orientation: bits & 16 != 0,
            planes: if bits & 32 != 0 { 2 } else { 0 },
            janus: bits & 64 != 0,
        })
}

fn parse(label: &str, source: &str) -> naga::Module {
    naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(source)))
}

fn validate(label: &str, m: &naga::Module) {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(m)
    .unwrap_or_else(|e| panic!("{label}: {e:?}"));
}

#[test]
fn every_kernel_validates_with_every_model() {
    for constants in every_model() {
        for spec in &KERNELS {
            let label = format!("{} with {constants:?}", spec.entry);
            let m = parse(&label, &compose(spec, constants));
            validate(&label, &m);
            assert!(
                m.entry_points.iter().any(|e| e.name == spec.entry),
                "{label} has no entry point of its name"
            );
        }
    }
    // The table is indexed by the enum.
    for k in Kernel::ALL {
        assert_eq!(k.spec().kernel, k);
    }
}

/// (size, [(field, offset)]) of a named struct in a module.
fn layout(m: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let (_, ty) = m
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name}"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => (
            *span,
            members
                .iter()
                .map(|mm| (mm.name.clone().unwrap_or_default(), mm.offset))
                .collect(),
        ),
        _ => panic!("{name} is not a struct"),
    }
}

/// Builds the struct with a distinct value in every field, lays it out with encase, and checks
/// that the WGSL declares the same fields in the same order, each at the offset where encase
/// wrote its value, and the same size.
macro_rules! check_struct {
    ($m:expr, $bytes:ident, $ty:ident { $($field:ident: $value:expr),* $(,)? }) => {{
        let value = $ty { $($field: $value),* };
        let bytes = $bytes(&value);
        let (size, members) = layout(&$m, stringify!($ty));
        assert_eq!(size as u64, <$ty as ShaderType>::min_size().get(), "size of {}", stringify!($ty));
        let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, vec![$(stringify!($field)),*], "fields of {}", stringify!($ty));
        $(
            let offset = members.iter().find(|(n, _)| n == stringify!($field)).unwrap().1 as usize;
            let want = bytemuck::bytes_of(&value.$field);
            assert_eq!(
                &bytes[offset..offset + want.len()],
                want,
                "{}.{} at offset {offset}",
                stringify!($ty),
                stringify!($field)
            );
        )*
    }};
}

#[test]
fn rust_structs_mirror_wgsl_layouts() {
    let all = every_model().last().unwrap();
    let m = parse(
        "contact_forces",
        &compose(Kernel::ContactForces.spec(), all),
    );
    check_struct!(
        m,
        uniform_bytes,
        StepParams {
            gravity: Vec3::new(1.0, 2.0, 3.0),
            dt: 4.0,
            grid_origin: Vec3::new(5.0, 6.0, 7.0),
            n_cells: 8,
            cell_size: Vec3::new(9.0, 10.0, 11.0),
            period_z: 12.0,
            grid_dims: UVec3::new(13, 14, 15),
            periodic_z: 16,
            n_free: 17,
            n_total: 18,
            n_faces: 19,
            skin: 20.0,
            n_replicas: 21,
            replica_cells: 22,
            companion_factor: 23.0,
        }
    );
    check_struct!(
        m,
        uniform_bytes,
        StepClock {
            wall_clock: 1,
            plane_time: 2.0,
            statistics: 3
        }
    );
    check_struct!(
        m,
        storage_bytes,
        Replica {
            free_start: 1,
            free_count: 2,
            wall_start: 3,
            wall_count: 4
        }
    );
    check_struct!(
        m,
        storage_bytes,
        Plane {
            voxel: IVec4::new(1, 2, 3, 4),
            offset: Vec4::new(5.0, 6.0, 7.0, 8.0),
            normal: Vec4::new(9.0, 10.0, 11.0, 12.0),
            axis: Vec4::new(13.0, 14.0, 15.0, 16.0),
            velocity: Vec4::new(17.0, 18.0, 19.0, 20.0),
            motion: Vec4::new(21.0, 22.0, 23.0, 24.0),
            spin: Vec4::new(25.0, 26.0, 27.0, 28.0),
            lever: Vec4::new(29.0, 30.0, 31.0, 32.0)
        }
    );
    check_struct!(
        m,
        storage_bytes,
        PairParams {
            e_star: 1.0,
            g_star: 2.0,
            mu: 3.0,
            yield_pressure: 4.0,
            plastic: 5,
            damping: 6.0,
            conductance: 7.0,
            surface_energy: 8.0,
        }
    );
    check_struct!(
        m,
        storage_bytes,
        Reduced {
            kinetic_translational: 1.0,
            kinetic_rotational: 2.0,
            mass: 3.0,
            com_x: 4.0,
            com_y: 5.0,
            max_overlap: 6.0,
            max_displacement: 7.0,
            max_speed: 8.0,
            contacts: 9,
            non_finite: 10,
            first_non_finite: 11,
            temperature_sum: 12.0,
            heat_content: 13.0,
            max_thermal_ratio: 14.0,
            companion_temperature_sum: 15.0,
        }
    );
}

#[test]
fn render_shader_validates_and_mirrors() {
    use kiln::render::{CameraUniform, Sphere};
    let source = include_str!("../shaders/render.wgsl");
    let m = parse("render.wgsl", source);
    validate("render.wgsl", &m);
    let cols = |k: f32| Mat4::from_cols_array(&std::array::from_fn(|i| k + i as f32));
    check_struct!(
        m,
        uniform_bytes,
        CameraUniform {
            view: cols(1.0),
            view_inverse: cols(20.0),
            half_extent: Vec2::new(40.0, 41.0),
            near: 42.0,
            far: 43.0,
            light: Vec4::new(44.0, 45.0, 46.0, 47.0),
        }
    );
    check_struct!(
        m,
        storage_bytes,
        Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 4.0,
            axis: Vec4::new(5.0, 6.0, 7.0, 8.0),
            colour_a: Vec4::new(9.0, 10.0, 11.0, 12.0),
            colour_b: Vec4::new(13.0, 14.0, 15.0, 16.0),
        }
    );
}

/// The constants Rust and WGSL share are written once, in Rust, and emitted into the prelude:
/// no shader defines one again or spells its value as a literal.
#[test]
fn shared_constants_are_spelled_only_in_rust() {
    let mut files = Vec::new();
    for dir in ["shaders", "shaders/laws", "tests/shaders"] {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "wgsl") {
                files.push((path.clone(), std::fs::read_to_string(&path).unwrap()));
            }
        }
    }
    assert!(files.len() >= 15, "found {} shaders", files.len());
    let shared = kiln::gpu::kernels::shared_constants();
    for (path, text) in &files {
        for (name, _, value) in &shared {
            assert!(
                !text.contains(&format!("const {name}")),
                "{} defines {name}, which the prelude emits from Rust",
                path.display()
            );
            // Values distinctive enough to search for (small integers are everywhere).
            let distinctive = value.len() > 4 && !value.starts_with("0.");
            assert!(
                !distinctive || !text.contains(value.as_str()),
                "{} spells {name}'s value {value} as a literal",
                path.display()
            );
        }
        for literal in [
            "0x80000000u",
            "0x0fffffffu",
            "@workgroup_size(256)",
            ", 31u)",
            "32u * replica",
        ] {
            assert!(
                !text.contains(literal),
                "{} spells {literal}",
                path.display()
            );
        }
    }
}

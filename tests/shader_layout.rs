//! Every composed kernel parses and validates with naga (no adapter needed), and the Rust
//! mirrors of the WGSL structs have the WGSL's sizes and field offsets.

use kiln::gpu::kernels::{compose, KernelConstants, KERNELS};
use kiln::gpu::params::{PairParams, Reduced, StepClock, StepParams};

fn module(entry: &str) -> naga::Module {
    let spec = KERNELS.iter().find(|k| k.entry == entry).expect("kernel");
    let source = compose(
        spec,
        KernelConstants {
            max_neighbors: 24,
            plastic: true,
            damping: true,
            heat: true,
            adhesion: true,
            orientation: true,
        },
    );
    naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{entry}: {}", e.emit_to_string(&source)))
}

#[test]
fn every_kernel_validates() {
    for spec in &KERNELS {
        let m = module(spec.entry);
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&m)
        .unwrap_or_else(|e| panic!("{}: {e:?}", spec.entry));
        assert!(
            m.entry_points.iter().any(|e| e.name == spec.entry),
            "{} has no entry point of its name",
            spec.entry
        );
    }
}

/// (size, [(field, offset)]) of a named struct in a module.
fn layout(m: &naga::Module, name: &str) -> (u32, Vec<(String, u32)>) {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(m.to_ctx()).unwrap();
    let (handle, ty) = m
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name}"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => {
            let _ = layouter[handle];
            (
                *span,
                members
                    .iter()
                    .map(|mm| (mm.name.clone().unwrap_or_default(), mm.offset))
                    .collect(),
            )
        }
        _ => panic!("{name} is not a struct"),
    }
}

macro_rules! check_struct {
    ($m:expr, $ty:ty, [$($field:ident),* $(,)?]) => {{
        let (size, fields) = layout(&$m, stringify!($ty));
        assert_eq!(size as usize, std::mem::size_of::<$ty>(), "size of {}", stringify!($ty));
        let rust: Vec<(String, u32)> = vec![$((stringify!($field).to_string(), std::mem::offset_of!($ty, $field) as u32)),*];
        assert_eq!(fields, rust, "fields and offsets of {}", stringify!($ty));
    }};
}

#[test]
fn rust_structs_mirror_wgsl_layouts() {
    let m = module("contact_forces");
    check_struct!(
        m,
        StepParams,
        [
            gravity,
            dt,
            grid_origin,
            n_cells,
            cell_size,
            period_z,
            grid_dims,
            periodic_z,
            n_free,
            n_total,
            n_body_types,
            skin
        ]
    );
    check_struct!(m, StepClock, [wall_cos, wall_sin, wall_omega, _pad]);
    check_struct!(
        m,
        PairParams,
        [
            e_star,
            g_star,
            mu,
            yield_pressure,
            plastic,
            damping,
            conductance,
            surface_energy
        ]
    );
    check_struct!(
        m,
        Reduced,
        [
            kinetic_translational,
            kinetic_rotational,
            mass,
            com_x,
            com_y,
            max_overlap,
            max_displacement,
            max_speed,
            contacts,
            non_finite,
            first_non_finite,
            temperature_sum,
            heat_content,
            max_thermal_ratio,
            _pad,
        ]
    );
}

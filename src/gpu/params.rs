//! Host mirrors of the structs in `shaders/common.wgsl` (same names, same field order), laid
//! out by encase's `ShaderType` (WGSL's alignment and padding rules, no hand padding).
//! `tests/shader_layout.rs` checks each against naga's reflection of the WGSL.

use encase::internal::{CreateFrom, WriteInto};
use encase::{ShaderType, StorageBuffer, UniformBuffer};
use glam::{UVec3, Vec3};

use crate::materials::Pair;

/// Run-constant parameters of the step. Units in the WGSL comments.
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct StepParams {
    pub gravity: Vec3,
    pub dt: f32,
    pub grid_origin: Vec3,
    pub n_cells: u32,
    pub cell_size: Vec3,
    pub period_z: f32,
    pub grid_dims: UVec3,
    pub periodic_z: u32,
    pub n_free: u32,
    pub n_total: u32,
    pub n_faces: u32,
    pub skin: f32,
    pub n_replicas: u32,
    pub replica_cells: u32,
    /// The companion temperature field's factor on every conductivity (0 without one).
    pub companion_factor: f32,
}

/// Per-step values: where the step's container poses start in the wall clock, the time, and
/// whether the step's totals are reduced.
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct StepClock {
    pub wall_clock: u32,
    pub plane_time: f32,
    /// 1 on a batch's last step: `integrate` leaves the step's totals for the reduction.
    pub statistics: u32,
}

/// The particle ranges of one replica (`Replica` in common.wgsl).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ShaderType)]
pub struct Replica {
    pub free_start: u32,
    pub free_count: u32,
    pub wall_start: u32,
    pub wall_count: u32,
}

/// A planar wall as the kernels read it (`Plane` in common.wgsl).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct Plane {
    pub voxel: glam::IVec4,
    pub offset: glam::Vec4,
    pub normal: glam::Vec4,
    pub axis: glam::Vec4,
    pub velocity: glam::Vec4,
    pub motion: glam::Vec4,
    pub spin: glam::Vec4,
    pub lever: glam::Vec4,
}

/// Reduced statistics read back after each batch.
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct Reduced {
    pub kinetic_translational: f32,
    pub kinetic_rotational: f32,
    pub mass: f32,
    pub com_x: f32,
    pub com_y: f32,
    pub max_overlap: f32,
    pub max_displacement: f32,
    pub max_speed: f32,
    pub contacts: u32,
    pub non_finite: u32,
    pub first_non_finite: u32,
    pub temperature_sum: f32,
    pub heat_content: f32,
    pub max_thermal_ratio: f32,
    pub companion_temperature_sum: f32,
}

/// A pair's constants as the kernels read them (f32), converted once from the f64
/// [`Pair`] of the pair table.
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct PairParams {
    /// E* [Pa].
    pub e_star: f32,
    /// G* [Pa].
    pub g_star: f32,
    /// μ [-].
    pub mu: f32,
    /// p_y [Pa]; read only when `plastic == 1`.
    pub yield_pressure: f32,
    /// 1 when the pair yields, 0 when it stays elastic (WGSL has no `Option`).
    pub plastic: u32,
    /// c_0 E*/(1-ν²) of eq. 2.32 [Pa s].
    pub damping: f32,
    /// Hc / a = 2 k_s of eq. 2.33, the wall rule applied [W/(m K)].
    pub conductance: f32,
    /// Γ [J/m²]; 0 = no adhesion.
    pub surface_energy: f32,
}

impl From<&Pair> for PairParams {
    fn from(p: &Pair) -> Self {
        PairParams {
            e_star: p.e_star as f32,
            g_star: p.g_star as f32,
            mu: p.mu as f32,
            yield_pressure: p.yield_pressure.unwrap_or(0.0) as f32,
            plastic: u32::from(p.yield_pressure.is_some()),
            damping: p.damping as f32,
            conductance: p.conductance as f32,
            surface_energy: p.surface_energy as f32,
        }
    }
}

/// The bytes of a value as a uniform buffer holds it.
pub fn uniform_bytes<T: ShaderType + WriteInto>(value: &T) -> Vec<u8> {
    let mut buffer = UniformBuffer::new(Vec::new());
    // Writing into a Vec grows it; encase fails only on a fixed buffer that is too small.
    buffer
        .write(value)
        .expect("encase writes into a growing Vec");
    buffer.into_inner()
}

/// The bytes of a value (a struct, or a `Vec` of structs as a runtime-sized array) as a
/// storage buffer holds it.
pub fn storage_bytes<T: ShaderType + WriteInto + ?Sized>(value: &T) -> Vec<u8> {
    let mut buffer = StorageBuffer::new(Vec::new());
    buffer
        .write(value)
        .expect("encase writes into a growing Vec");
    buffer.into_inner()
}

/// A value read from the bytes of a storage buffer (at least `T::min_size()` of them).
pub fn from_storage_bytes<T: ShaderType + CreateFrom>(
    bytes: &[u8],
) -> Result<T, encase::internal::Error> {
    StorageBuffer::new(bytes).create()
}

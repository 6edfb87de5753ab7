//! The frame of the GPU's positions: each a voxel of a grid cell and an f32 offset within it
//! (`common.wgsl`), composed exactly in f64 on the host.

use glam::{DVec3, IVec3};

/// Position voxels per grid cell edge (`POSITION_SUBCELLS` in `common.wgsl`).
pub const POSITION_SUBCELLS: f64 = 256.0;

/// The frame of the GPU's positions: x = origin + voxel ⊙ voxel_size + offset (`common.wgsl`),
/// origin and voxel size f32 values, so that composing a position in f64 is exact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionFrame {
    pub origin: DVec3,
    pub voxel_size: DVec3,
}

impl PositionFrame {
    /// The frame of a grid: its origin, and voxels of a 256th of its cells.
    pub fn of_grid(grid: &crate::state::Grid) -> Self {
        PositionFrame {
            origin: grid.origin,
            voxel_size: grid.cell_size / POSITION_SUBCELLS,
        }
    }

    /// The voxel of x and its offset within it (in [0, voxel size), f64 to round once).
    pub fn split(&self, x: DVec3) -> (IVec3, DVec3) {
        let relative = x - self.origin;
        let voxel = (relative / self.voxel_size).floor();
        (voxel.as_ivec3(), relative - voxel * self.voxel_size)
    }

    /// The position of a voxel and an offset.
    pub fn compose(&self, voxel: IVec3, offset: glam::Vec3) -> DVec3 {
        self.origin + voxel.as_dvec3() * self.voxel_size + offset.as_dvec3()
    }
}

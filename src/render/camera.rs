//! Orthographic cameras framing a set of spheres.

use encase::ShaderType;
use glam::{DMat3, DVec3, Mat4, Vec2, Vec4};

use super::{Sphere, View};

/// The `CameraUniform` of `shaders/render.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, ShaderType)]
pub struct CameraUniform {
    pub view: Mat4,
    pub view_inverse: Mat4,
    pub half_extent: Vec2,
    pub near: f32,
    pub far: f32,
    pub light: Vec4,
}

/// An orthographic camera: a rotation, the framed centre and extents in view space.
pub struct Camera {
    rotation: DMat3,
    center: DVec3,
    half_extent: (f64, f64),
    near: f64,
    far: f64,
}

impl Camera {
    /// Frames every sphere with a 4 % margin at the viewport's aspect ratio (width / height).
    pub fn fit(view: View, spheres: &[Sphere], aspect: f64) -> Camera {
        let rotation = match view {
            View::Axial => DMat3::IDENTITY,
            View::Oblique => {
                DMat3::from_rotation_x(25f64.to_radians())
                    * DMat3::from_rotation_y(-30f64.to_radians())
            }
        };
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for s in spheres {
            let c = rotation * s.center.as_dvec3();
            let r = DVec3::splat(s.radius as f64);
            lo = lo.min(c - r);
            hi = hi.max(c + r);
        }
        if spheres.is_empty() {
            lo = DVec3::splat(-1.0);
            hi = DVec3::splat(1.0);
        }
        let center = 0.5 * (lo + hi);
        let mut hx = 0.5 * (hi.x - lo.x) * 1.04;
        let mut hy = 0.5 * (hi.y - lo.y) * 1.04;
        if hx / hy > aspect {
            hy = hx / aspect;
        } else {
            hx = hy * aspect;
        }
        // The camera sits in front of the nearest sphere, looking along −z (view space).
        let depth = (hi.z - lo.z).max(1e-9);
        Camera {
            rotation,
            center: DVec3::new(center.x, center.y, hi.z + 0.01 * depth),
            half_extent: (hx.max(1e-12), hy.max(1e-12)),
            near: 0.0,
            far: 1.02 * depth,
        }
    }

    /// Where world point `p` lands in the viewport (x, y, w, h) [px, y down].
    pub fn project(&self, p: DVec3, viewport: (u32, u32, u32, u32)) -> (f64, f64) {
        let v = self.rotation * p - self.center;
        let (x, y, w, h) = viewport;
        (
            x as f64 + 0.5 * (1.0 + v.x / self.half_extent.0) * w as f64,
            y as f64 + 0.5 * (1.0 - v.y / self.half_extent.1) * h as f64,
        )
    }

    pub fn uniform(&self) -> CameraUniform {
        let r = self.rotation.as_mat3();
        let t = -(self.rotation.transpose() * self.center); // camera position in world
        let view = Mat4::from_mat3(r) * Mat4::from_translation(t.as_vec3());
        let view_inverse = Mat4::from_mat3(r.transpose());
        CameraUniform {
            view,
            view_inverse,
            half_extent: Vec2::new(self.half_extent.0 as f32, self.half_extent.1 as f32),
            near: self.near as f32,
            far: self.far as f32,
            light: Vec4::new(-0.35, 0.55, 0.75, 0.0),
        }
    }
}

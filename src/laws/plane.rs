//! Sphere–plane contact geometry (the twin of `plane_contact` in `shaders/plane_contacts.wgsl`).
//! A planar wall is a sphere of infinite radius and mass: the contact laws apply unchanged with
//! R* = R and m* = m, the overlap δ = R − (x − p)·n, the normal from the particle into the wall
//! −n, and the contact point at R − δ from the centre (the wall does not deform).

use glam::DVec3;

/// Where a sphere meets a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneGeometry {
    /// R − (x − p)·n [m]: positive when overlapping.
    pub overlap: f64,
    /// Unit normal from the particle into the wall (−n).
    pub normal: DVec3,
}

/// The geometry of a sphere of `radius` whose centre is `rel` = x − p from the plane's point,
/// against the plane of unit `normal` (or its rectangle (u, half side along u, half side along
/// n × u) centred on p). `None` when the centre is behind the plane (a wall is one-sided) or
/// its projection falls outside the rectangle.
pub fn plane_contact(
    rel: DVec3,
    normal: DVec3,
    rectangle: Option<(DVec3, f64, f64)>,
    radius: f64,
) -> Option<PlaneGeometry> {
    let distance = rel.dot(normal);
    if distance <= 0.0 {
        return None;
    }
    if let Some((u, half_u, half_v)) = rectangle {
        let v = normal.cross(u);
        if rel.dot(u).abs() > half_u || rel.dot(v).abs() > half_v {
            return None;
        }
    }
    Some(PlaneGeometry {
        overlap: radius - distance,
        normal: -normal,
    })
}

//! Sphere–plane contact geometry (the twin of `plane_contact` in `shaders/plane_contacts.wgsl`).
//! A planar wall is a sphere of infinite radius and mass: the contact laws apply unchanged with
//! R* = R and m* = m, the overlap δ = R − |x − w| to the wall's nearest point w (on the face,
//! δ = R − (x − p)·n), the normal from the particle towards w, and the contact point at R − δ
//! from the centre (the wall does not deform).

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
/// n × u) centred on p). `None` when the centre is behind the plane (a wall is one-sided).
///
/// A rectangle is met at its nearest point: on the face when the centre projects inside it,
/// else on its rim, with the normal from that point to the centre — so a grain rounding the
/// edge of an orifice is pushed off the edge, not struck by the whole face when it comes back
/// over it below the surface.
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
    // From the nearest point of the wall to the centre.
    let mut offset = distance * normal;
    if let Some((u, half_u, half_v)) = rectangle {
        let v = normal.cross(u);
        let (su, sv) = (rel.dot(u), rel.dot(v));
        if su.abs() > half_u || sv.abs() > half_v {
            offset = rel - su.clamp(-half_u, half_u) * u - sv.clamp(-half_v, half_v) * v;
        }
    }
    let gap = offset.length();
    Some(PlaneGeometry {
        overlap: radius - gap,
        normal: -offset / gap,
    })
}

//! Temperature profiles along radial planes of a tumbler at chosen angles to the bed's free
//! surface (the reference's Fig. 45), from one state.

use glam::DVec2;

use crate::state::Particles;

/// One profile: the angle from the free surface [degrees] and (distance from the drum axis
/// [m], mean temperature [K], particles) per bin.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub angle_deg: f64,
    pub points: Vec<(f64, f64, usize)>,
}

/// Profiles along lines from the axis (origin of x–y) at `angles_deg` from the free surface
/// (`super::repose::dynamic_angle` of a drum `diameter` across), turning into the bed;
/// particles within `half_width` of a line, binned by distance `cell`.
pub fn radial_profiles(
    p: &Particles,
    diameter: f64,
    angles_deg: &[f64],
    cell: f64,
    half_width: f64,
) -> Option<Vec<Profile>> {
    if p.temperature.len() < p.n_free {
        return None;
    }
    let surface = super::repose::dynamic_angle(p, diameter, cell)?
        .angle_deg
        .to_radians();
    let tangent = DVec2::new(surface.cos(), surface.sin());
    // Into the bed: the normal pointing down (away from the empty upper part).
    let normal = DVec2::new(tangent.y, -tangent.x);
    Some(
        angles_deg
            .iter()
            .map(|&deg| {
                let th = deg.to_radians();
                let dir = tangent * th.cos() + normal * th.sin();
                let mut bins: Vec<(f64, usize)> = Vec::new();
                for i in 0..p.n_free {
                    let q = DVec2::new(p.position[i].x, p.position[i].y);
                    let s = q.dot(dir);
                    if s <= 0.0 || (q - dir * s).length() > half_width {
                        continue;
                    }
                    let k = (s / cell) as usize;
                    if bins.len() <= k {
                        bins.resize(k + 1, (0.0, 0));
                    }
                    bins[k].0 += p.temperature[i];
                    bins[k].1 += 1;
                }
                let points = bins
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| b.1 > 0)
                    .map(|(k, b)| ((k as f64 + 0.5) * cell, b.0 / b.1 as f64, b.1))
                    .collect();
                Profile {
                    angle_deg: deg,
                    points,
                }
            })
            .collect(),
    )
}

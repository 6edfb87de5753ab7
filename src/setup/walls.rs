//! Wall particles: one layer of kinematic particles of the wall material along the container
//! outline (the reference's convention), their inner surfaces on the outline.

use glam::DVec3;

use crate::scene::{Container, Scene, Shape};

/// Points along a closed outline at arc-length spacing close to `spacing`, with outward unit
/// normals. `outline(t)` for t in [0, 1) traces the curve.
fn sample_outline(outline: impl Fn(f64) -> DVec3, spacing: f64) -> Vec<(DVec3, DVec3)> {
    const FINE: usize = 4096;
    let pts: Vec<DVec3> = (0..=FINE)
        .map(|k| outline(k as f64 / FINE as f64))
        .collect();
    let mut arc = vec![0.0];
    for k in 0..FINE {
        arc.push(arc[k] + (pts[k + 1] - pts[k]).length());
    }
    let perimeter = arc[FINE];
    let count = (perimeter / spacing).floor().max(3.0) as usize;
    let mut out = Vec::with_capacity(count);
    let mut k = 0;
    for m in 0..count {
        let s = perimeter * m as f64 / count as f64;
        while arc[k + 1] < s {
            k += 1;
        }
        let w = (s - arc[k]) / (arc[k + 1] - arc[k]);
        let p = pts[k].lerp(pts[k + 1], w);
        let tangent = (pts[k + 1] - pts[k]).normalize();
        let normal = DVec3::new(tangent.y, -tangent.x, 0.0); // outward for a counter-clockwise curve
        out.push((p, normal));
    }
    out
}

/// Rows of wall particles along a tumbler's periodic axis (alternate rows are shifted by half a
/// spacing, so only an even count repeats when tumblers are laid end to end).
pub fn tumbler_wall_rows(length: f64, wall_radius: f64) -> usize {
    (length / (2.0 * wall_radius)).round().max(1.0) as usize
}

/// Wall particle centres for a tumbler of the given cross-section, `n_rows` rows along z over
/// `length`, alternate rows shifted by half a spacing.
pub fn tumbler_wall(shape: Shape, diameter: f64, length: f64, wall_radius: f64) -> Vec<DVec3> {
    let half = diameter / 2.0;
    let outline = move |t: f64| -> DVec3 {
        let phi = std::f64::consts::TAU * t;
        match shape {
            Shape::Circle => DVec3::new(half * phi.cos(), half * phi.sin(), 0.0),
            Shape::Ellipse { aspect } => {
                DVec3::new(half * phi.cos(), aspect * half * phi.sin(), 0.0)
            }
            Shape::Square => {
                // Perimeter of the square walked at constant speed, counter-clockwise from (h, -h).
                let u = 4.0 * t.fract(); // t = 1 closes the loop at t = 0
                let (side, f) = (u.floor() as i32, u.fract() * 2.0 - 1.0);
                match side {
                    0 => DVec3::new(half, f * half, 0.0),
                    1 => DVec3::new(-f * half, half, 0.0),
                    2 => DVec3::new(-half, -f * half, 0.0),
                    _ => DVec3::new(f * half, -half, 0.0),
                }
            }
        }
    };
    let d = 2.0 * wall_radius;
    let ring = sample_outline(outline, d);
    let n_rows = tumbler_wall_rows(length, wall_radius);
    let mut out = Vec::with_capacity(ring.len() * n_rows);
    for row in 0..n_rows {
        let z = (row as f64 + 0.5) * length / n_rows as f64;
        for (m, &(p, n)) in ring.iter().enumerate() {
            // Alternate rows sit between the particles of the previous row (closer packing).
            let shift = if row % 2 == 1 { 0.5 } else { 0.0 };
            let (q, nq) = if shift > 0.0 {
                let (p2, n2) = ring[(m + 1) % ring.len()];
                (p.lerp(p2, 0.5), (n + n2).try_normalize().unwrap_or(n))
            } else {
                (p, n)
            };
            out.push(q + nq * wall_radius + DVec3::new(0.0, 0.0, z));
        }
    }
    out
}

/// Floor (y = 0) and side walls (x = ±width/2) of an open box, periodic along z.
pub fn box_wall(width: f64, height: f64, length: f64, wall_radius: f64) -> Vec<DVec3> {
    let d = 2.0 * wall_radius;
    let nz = (length / d).round().max(1.0) as usize;
    let nx = (width / d).round().max(1.0) as usize;
    let ny = (height / d).round().max(1.0) as usize;
    let mut out = Vec::new();
    for k in 0..nz {
        let z = (k as f64 + 0.5) * length / nz as f64;
        for i in 0..nx {
            let x = -width / 2.0 + (i as f64 + 0.5) * width / nx as f64;
            out.push(DVec3::new(x, -wall_radius, z));
        }
        for j in 0..ny {
            let y = (j as f64 + 0.5) * height / ny as f64;
            out.push(DVec3::new(-width / 2.0 - wall_radius, y, z));
            out.push(DVec3::new(width / 2.0 + wall_radius, y, z));
        }
    }
    out
}

/// The centres of a container's wall particles (radius: the largest species'), container frame:
/// tumblers and boxes are walled by particles, hoppers and rigs by planes.
pub(super) fn wall_centres(scene: &Scene) -> Vec<DVec3> {
    let r_max = scene.max_radius();
    match scene.container {
        Container::Tumbler {
            shape,
            diameter,
            length,
            ..
        } => tumbler_wall(shape, diameter, length, r_max),
        Container::Box {
            width,
            height,
            length,
            ..
        } => box_wall(width, height, length, r_max),
        Container::Hopper { .. } | Container::Collision { .. } => Vec::new(),
    }
}

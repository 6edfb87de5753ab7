//! Field maps: a quantity averaged over the depth (or a slice) of a quasi-2D bed, binned on a
//! grid of particle-sized cells in the cross-section and drawn as filled cells (the
//! reference's contour plots, Fig. 44). Drawn on the host; no GPU needed.

use image::RgbaImage;

use super::colors::{viridis, WALL_COLOUR};
use super::text::fill;
use crate::state::Particles;

/// The binned field: the view bounds, cell counts and per-cell means (`None` where empty).
pub struct FieldMap {
    pub lo: (f64, f64),
    pub hi: (f64, f64),
    pub cells: (usize, usize),
    /// Cell edge [m].
    pub cell: f64,
    pub mean: Vec<Option<f64>>,
    pub wall: Vec<bool>,
}

/// Bins `value(i)` of the free particles selected by `keep(i)` into cells of edge `cell` over
/// the bounds of all particles (the view keeps the aspect `aspect` = width / height).
pub fn bin_field(
    p: &Particles,
    cell: f64,
    aspect: f64,
    keep: impl Fn(usize) -> bool,
    value: impl Fn(usize) -> f64,
) -> FieldMap {
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for (i, x) in p.position.iter().enumerate() {
        lo = (lo.0.min(x.x - p.radius[i]), lo.1.min(x.y - p.radius[i]));
        hi = (hi.0.max(x.x + p.radius[i]), hi.1.max(x.y + p.radius[i]));
    }
    // Same framing as the sphere view: 4 % margin, the viewport's aspect.
    let c = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
    let (mut hx, mut hy) = (0.52 * (hi.0 - lo.0), 0.52 * (hi.1 - lo.1));
    if hx / hy > aspect {
        hy = hx / aspect
    } else {
        hx = hy * aspect
    }
    let (lo, hi) = ((c.0 - hx, c.1 - hy), (c.0 + hx, c.1 + hy));
    let cells = (
        ((hi.0 - lo.0) / cell).ceil().max(1.0) as usize,
        ((hi.1 - lo.1) / cell).ceil().max(1.0) as usize,
    );
    let index = |x: f64, y: f64| -> Option<usize> {
        let (i, j) = (((x - lo.0) / cell).floor(), ((y - lo.1) / cell).floor());
        (i >= 0.0 && j >= 0.0 && (i as usize) < cells.0 && (j as usize) < cells.1)
            .then(|| j as usize * cells.0 + i as usize)
    };
    let mut sum = vec![0.0; cells.0 * cells.1];
    let mut count = vec![0u32; cells.0 * cells.1];
    let mut wall = vec![false; cells.0 * cells.1];
    for (i, x) in p.position.iter().enumerate() {
        let Some(k) = index(x.x, x.y) else { continue };
        if i >= p.n_free {
            wall[k] = true;
        } else if keep(i) {
            sum[k] += value(i);
            count[k] += 1;
        }
    }
    let mean = sum
        .iter()
        .zip(&count)
        .map(|(&s, &n)| (n > 0).then(|| s / n as f64))
        .collect();
    FieldMap {
        lo,
        hi,
        cells,
        cell,
        mean,
        wall,
    }
}

/// Draws a field map into the viewport (x, y, w, h) of `img`, values mapped from `range`
/// through viridis; cells holding wall particles grey when `show_walls`.
pub fn draw_field(
    img: &mut RgbaImage,
    map: &FieldMap,
    viewport: (u32, u32, u32, u32),
    range: (f64, f64),
    show_walls: bool,
) {
    let (x0, y0, w, h) = viewport;
    let (nx, ny) = map.cells;
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let colour = match map.mean[k] {
                Some(v) => viridis((v - range.0) / (range.1 - range.0).max(1e-300)),
                None if show_walls && map.wall[k] => WALL_COLOUR,
                None => continue,
            };
            // Cells keep their true size: the binned extent may pass the view's far edges.
            let (sx, sy) = (
                w as f64 * map.cell / (map.hi.0 - map.lo.0),
                h as f64 * map.cell / (map.hi.1 - map.lo.1),
            );
            let px0 = x0 as i64 + (i as f64 * sx).floor() as i64;
            let px1 = x0 as i64 + ((i + 1) as f64 * sx).floor() as i64;
            let py1 = y0 as i64 + h as i64 - (j as f64 * sy).floor() as i64;
            let py0 = y0 as i64 + h as i64 - ((j + 1) as f64 * sy).floor() as i64;
            let (px1, py0) = (px1.min(x0 as i64 + w as i64), py0.max(y0 as i64));
            if px1 > px0 && py1 > py0 {
                fill(
                    img,
                    px0,
                    py0,
                    (px1 - px0) as u32,
                    (py1 - py0) as u32,
                    colour,
                );
            }
        }
    }
}

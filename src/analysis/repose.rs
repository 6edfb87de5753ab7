//! The free surface of a bed and its angle of repose (chapter 5): static for a heap left in a
//! hopper, dynamic for the rolling bed of a tumbler. One measure serves both, and the radial
//! temperature profiles of chapter 6 read their surface from it too.
//!
//! The surface: the bed is cut into vertical columns `column` wide over the fit range; in each,
//! the surface height is the top (y + r) of the stack of particles joined from the bottom up —
//! the first gap of more than [`DETACHED_GAP`] diameters ends the bed, so saltating grains in
//! flight and grains stuck to a drum's wall above the bed are passed over. A least-squares line through the column
//! heights gives the slope; the angle is its inclination from the horizontal (x), positive
//! when the surface rises towards +x.

use crate::analysis::heating::{fit_line, LineFit};
use crate::state::Particles;

/// A grain whose centre lies more than this many diameters above the one below it in its
/// column is not part of the bed (in flight, or stuck to a wall above it). A dense bed's
/// column one diameter wide can miss a grain of a layer: gaps of up to two diameters are bed.
pub const DETACHED_GAP: f64 = 2.5;

/// Columns needed for a fit.
pub const MIN_COLUMNS: usize = 4;

/// A fitted free surface.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceFit {
    /// Inclination from the horizontal [degrees], positive rising towards +x.
    pub angle_deg: f64,
    /// The line y = slope x + intercept through the column heights [m].
    pub line: LineFit,
    /// The x range fitted [m].
    pub range: (f64, f64),
    /// (column centre x, surface height y) [m] of the columns fitted.
    pub points: Vec<(f64, f64)>,
}

impl std::fmt::Display for SurfaceFit {
    /// "38.2 deg (fitted over x = 0.0200 to 0.0920 m, 18 columns, R2 = 0.406)": the angle's
    /// magnitude and what it was fitted to.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.1} deg (fitted over x = {:.4} to {:.4} m, {} columns, R2 = {:.3})",
            self.angle_deg.abs(),
            self.range.0,
            self.range.1,
            self.points.len(),
            self.line.r_squared
        )
    }
}

/// The free surface of the free particles over `range` in x, in columns `column` wide.
pub fn free_surface(p: &Particles, column: f64, range: (f64, f64)) -> Option<SurfaceFit> {
    fit_surface(surface_heights(p, column, range, None)?, range)
}

/// Share of a heap's height (from its lowest column to its highest) trimmed off the bottom
/// and the top before its slope is fitted: the toe and the rim of a plateau curve away.
pub const HEAP_BAND: f64 = 0.1;

/// The slope of a heap over `range`: the columns whose heights lie within the middle 80 % of
/// the heap's height (the [`HEAP_BAND`] trimmed at either end), so a heap left with a flat top
/// — a cohesive bed that stopped flowing before its slope reached the far wall — gives the
/// angle of its slope, not of a line through plateau and slope together. The fitted `range`
/// is that of the columns kept. Bare columns count at the `floor`'s height.
pub fn heap_slope(p: &Particles, column: f64, range: (f64, f64), floor: f64) -> Option<SurfaceFit> {
    let points = surface_heights(p, column, range, Some(floor))?;
    let low = points.iter().map(|q| q.1).fold(f64::INFINITY, f64::min);
    let high = points.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max);
    let band = (
        low + HEAP_BAND * (high - low),
        high - HEAP_BAND * (high - low),
    );
    let slope: Vec<(f64, f64)> = points
        .into_iter()
        .filter(|q| q.1 >= band.0 && q.1 <= band.1)
        .collect();
    let kept = (
        slope.first()?.0 - 0.5 * column,
        slope.last()?.0 + 0.5 * column,
    );
    fit_surface(slope, kept)
}

/// When a heap has no slope to fit (its face falls within fewer than [`MIN_COLUMNS`] columns):
/// the steepest drop between neighbouring columns as an angle [degrees], a lower bound on the
/// face's inclination (bare columns at the `floor`'s height); `None` without two columns.
pub fn steepest_face(p: &Particles, column: f64, range: (f64, f64), floor: f64) -> Option<f64> {
    let points = surface_heights(p, column, range, Some(floor))?;
    points
        .windows(2)
        .map(|w| {
            ((w[0].1 - w[1].1).abs() / (w[1].0 - w[0].0))
                .atan()
                .to_degrees()
        })
        .reduce(f64::max)
}

fn fit_surface(points: Vec<(f64, f64)>, range: (f64, f64)) -> Option<SurfaceFit> {
    if points.len() < MIN_COLUMNS {
        return None;
    }
    let line = fit_line(&points)?;
    Some(SurfaceFit {
        angle_deg: line.slope.atan().to_degrees(),
        line,
        range,
        points,
    })
}

/// (column centre x, surface height) of every column over `range` that holds grains.
///
/// With a `floor`, only grains above it count, and a column without any is a bare stretch of
/// floor at that height; without one, an empty column is left out (outside the bed).
fn surface_heights(
    p: &Particles,
    column: f64,
    range: (f64, f64),
    floor: Option<f64>,
) -> Option<Vec<(f64, f64)>> {
    let (lo, hi) = range;
    if !(column > 0.0 && hi > lo) {
        return None;
    }
    let n_cols = ((hi - lo) / column).floor() as usize;
    let mut columns: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n_cols];
    for i in 0..p.n_free {
        let x = p.position[i];
        // A heap is what stands on its floor (a hopper's discharged grains lie below it).
        if floor.is_some_and(|f| x.y < f) {
            continue;
        }
        let k = ((x.x - lo) / column).floor();
        if k >= 0.0 && (k as usize) < n_cols {
            columns[k as usize].push((x.y, p.radius[i]));
        }
    }
    let points: Vec<(f64, f64)> = columns
        .iter_mut()
        .enumerate()
        .filter_map(|(k, col)| {
            col.sort_by(|a, b| a.0.total_cmp(&b.0));
            // Walk up from the lowest grain while each next one is joined to the stack below
            // it: the bed's top. Grains in flight, and grains stuck to a drum's wall above
            // the bed, lie beyond a gap.
            let top = col
                .windows(2)
                .position(|w| w[1].0 - w[0].0 > DETACHED_GAP * 2.0 * w[1].1)
                .map_or(col.last(), |k| col.get(k))
                .map(|g| g.0 + g.1)
                .or(floor)?;
            Some((lo + (k as f64 + 0.5) * column, top))
        })
        .collect();
    Some(points)
}

/// The fit range of a rolling bed in a drum of `diameter` centred on the axis: the middle
/// half of the chord the surface cuts, i.e. x within ±`diameter`/4 of the axis, where the
/// surface is straight (the reference's "auxiliary lines" of Figs. 35–37).
pub fn tumbler_range(diameter: f64) -> (f64, f64) {
    (-diameter / 4.0, diameter / 4.0)
}

/// The free surface of a rolling bed: fitted over [`tumbler_range`] in columns `column` wide.
/// Its magnitude is the dynamic angle of repose (the bed of a drum turning clockwise rises to
/// the left, so its `angle_deg` is negative).
pub fn dynamic_angle(p: &Particles, diameter: f64, column: f64) -> Option<SurfaceFit> {
    free_surface(p, column, tumbler_range(diameter))
}

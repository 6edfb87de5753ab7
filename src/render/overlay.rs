//! Lines drawn over a rendered image in world coordinates: a fitted free surface on its
//! snapshot (the reference's "auxiliary lines" of Figs. 33–37), with a label.

use glam::DVec3;
use image::RgbaImage;

use super::camera::Camera;
use super::text;

/// Colour of overlay lines and their labels.
const OVERLAY_COLOUR: [u8; 3] = [215, 25, 28];
/// Half the line width [px].
const HALF_WIDTH: u32 = 2;

/// A straight line from `from` to `to` [m], labelled in the view's lower left corner.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlay {
    pub from: DVec3,
    pub to: DVec3,
    pub label: String,
}

/// Draws `overlays` into the viewport (x, y, w, h) [px] that `camera` framed.
pub(super) fn draw(
    img: &mut RgbaImage,
    camera: &Camera,
    viewport: (u32, u32, u32, u32),
    overlays: &[Overlay],
) {
    for (k, o) in overlays.iter().enumerate() {
        let (x0, y0) = camera.project(o.from, viewport);
        let (x1, y1) = camera.project(o.to, viewport);
        text::line(img, (x0, y0), (x1, y1), HALF_WIDTH, OVERLAY_COLOUR);
        let (vx, vy, _, vh) = viewport;
        let y = (vy + vh) as i64 - 26 * (overlays.len() - k) as i64;
        let width = text::text_width(&o.label, 2);
        text::fill(img, vx as i64 + 6, y - 3, width + 8, 22, [255, 255, 255]);
        text::draw_text(img, vx as i64 + 10, y, 2, OVERLAY_COLOUR, &o.label);
    }
}

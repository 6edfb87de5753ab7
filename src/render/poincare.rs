//! Poincaré sections as PNG: every tracer's stroboscopic positions as dots in its own colour,
//! over the tumbler's outline and free surface at the sampling phase, in the frame of kiln's
//! axial images (x right, y up; the surface tilted by the dynamic angle when one is given).

use std::path::Path;

use glam::DVec2;
use image::{Rgba, RgbaImage};

use super::colors::SPECIES_PALETTE;
use super::text;
use crate::analysis::khakhar::PoincareSection;

/// Pixels of the title band.
const TITLE_BAND: u32 = 28;
/// Pixels left of the plot (the y ticks and label) and below it (the x ticks and label), and
/// right of it.
const LEFT: u32 = 96;
const BOTTOM: u32 = 76;
const RIGHT: u32 = 16;

/// Writes `section` as a `size` × `size` plot with axes (plus the title band and margins), the
/// model frame turned by `tilt` [rad] clockwise (kiln's rolling beds fall to the right: pass
/// the dynamic angle).
pub fn poincare_png(
    path: &Path,
    section: &PoincareSection,
    tilt: f64,
    size: u32,
    title: &str,
) -> Result<(), image::ImageError> {
    poincare_image(section, tilt, size, title).save(path)
}

/// The height of a section's image whose plot is `size` pixels square.
pub fn image_height(size: u32) -> u32 {
    TITLE_BAND + size + BOTTOM
}

/// The image of [`poincare_png`]: lengths in the drum's largest half-width a (the model's
/// unit), x right and y up in the image's frame.
pub fn poincare_image(section: &PoincareSection, tilt: f64, size: u32, title: &str) -> RgbaImage {
    let (w, h) = (LEFT + size + RIGHT, TITLE_BAND + size + BOTTOM);
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    let (c, s) = (tilt.cos(), tilt.sin());
    // Model frame → pixels: turned clockwise by the tilt, the turned outline's widest extent
    // 5 % inside the square's half side.
    let turn = |p: DVec2| DVec2::new(c * p.x + s * p.y, -s * p.x + c * p.y);
    let outline = section.model.outline(0.0, 720);
    let reach = outline
        .iter()
        .map(|&p| turn(p).abs().max_element())
        .fold(0.0, f64::max);
    let scale = 0.5 * size as f64 / (1.05 * reach);
    let centre = (
        LEFT as f64 + 0.5 * size as f64,
        TITLE_BAND as f64 + 0.5 * size as f64,
    );
    let px = |p: DVec2| {
        let q = turn(p);
        (centre.0 + scale * q.x, centre.1 - scale * q.y)
    };
    for k in 0..outline.len() {
        let (a, b) = (outline[k], outline[(k + 1) % outline.len()]);
        text::line(&mut img, px(a), px(b), 1, [60, 60, 60]);
    }
    let l = section.model.layer_length(0.0);
    text::line(
        &mut img,
        px(DVec2::new(-l, 0.0)),
        px(DVec2::new(l, 0.0)),
        0,
        [150, 150, 150],
    );
    for (i, orbit) in section.orbits.iter().enumerate() {
        let colour = SPECIES_PALETTE[i % SPECIES_PALETTE.len()];
        for &p in orbit {
            let (x, y) = px(p);
            text::fill(&mut img, x.round() as i64, y.round() as i64, 2, 2, colour);
        }
    }
    axes(&mut img, size, centre, scale, 1.05 * reach);
    text::draw_text(&mut img, 8, 6, 2, [0, 0, 0], title);
    img
}

/// The plot's frame with ticks every half unit, their values, and the axes' names.
fn axes(img: &mut RgbaImage, size: u32, centre: (f64, f64), scale: f64, half_span: f64) {
    let black = [0, 0, 0];
    let (x0, y0) = (LEFT as i64, TITLE_BAND as i64);
    let side = size as i64;
    text::fill(img, x0, y0, size, 1, black);
    text::fill(img, x0, y0 + side, size + 1, 1, black);
    text::fill(img, x0, y0, 1, size, black);
    text::fill(img, x0 + side, y0, 1, size, black);
    let last = (half_span / 0.5).floor() as i64;
    for k in -last..=last {
        let v = 0.5 * k as f64;
        let label = format!("{v:.1}");
        let x = (centre.0 + scale * v).round() as i64;
        text::fill(img, x, y0 + side - 6, 1, 6, black);
        let width = text::text_width(&label, 2) as i64;
        text::draw_text(img, x - width / 2, y0 + side + 6, 2, black, &label);
        let y = (centre.1 - scale * v).round() as i64;
        text::fill(img, x0, y, 6, 1, black);
        text::draw_text(img, x0 - 8 - width, y - 11, 2, black, &label);
    }
    let name = "x / a (a: the drum's largest half-width)";
    let width = text::text_width(name, 2) as i64;
    text::draw_text(
        img,
        x0 + side / 2 - width / 2,
        y0 + side + 38,
        2,
        black,
        name,
    );
    text::draw_text(img, 6, y0 + side / 2 - 40, 2, black, "y / a");
}

/// Fig. 44's panel set: the Poincaré image beside the temperature snapshot and the
/// depth-averaged temperature map, on one canvas, each panel `height` pixels tall.
pub fn panel_set(panels: &[RgbaImage]) -> RgbaImage {
    let width = panels.iter().map(RgbaImage::width).sum();
    let height = panels.iter().map(RgbaImage::height).max().unwrap_or(1);
    let mut out = RgbaImage::from_pixel(width, height, Rgba([255, 255, 255, 255]));
    let mut x = 0i64;
    for p in panels {
        image::imageops::overlay(&mut out, p, x, 0);
        x += i64::from(p.width());
    }
    out
}

/// Writes the section as CSV: tracer, period, x, y (model frame, lengths in the largest
/// half-width).
pub fn poincare_csv(path: &Path, section: &PoincareSection) -> std::io::Result<()> {
    let mut out = String::from("tracer,period,x,y\n");
    for (i, orbit) in section.orbits.iter().enumerate() {
        for (k, p) in orbit.iter().enumerate() {
            out.push_str(&format!("{i},{k},{:?},{:?}\n", p.x, p.y));
        }
    }
    std::fs::write(path, out)
}

//! Text, lines and colour bars drawn into the image on the host. Text is DejaVu Sans, the
//! font compiled in for the plots ([`super::plot`]), so that snapshots, rasters and charts
//! share one typography and no system font is needed on a headless machine.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::{Rgba, RgbaImage};

/// The compiled-in font (parsing it reads only its table directory: cheap per call).
fn font() -> FontRef<'static> {
    FontRef::try_from_slice(super::plot::FONT).expect("the compiled-in DejaVu Sans parses")
}

/// The pixel height of text at `scale` (1: small print, 2: labels and titles): the line
/// heights of the 8 px bitmap font it replaced, ascent to descent.
fn px(scale: u32) -> PxScale {
    PxScale::from(10.0 * scale as f32 + 1.0)
}

/// Draws `text` with its top-left corner at (x, y), blended by coverage onto the image.
pub fn draw_text(img: &mut RgbaImage, x: i64, y: i64, scale: u32, colour: [u8; 3], text: &str) {
    let font = font();
    let scaled = font.as_scaled(px(scale));
    let baseline = y as f32 + scaled.ascent();
    let mut pen = x as f32;
    let mut last = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(prev) = last {
            pen += scaled.kern(prev, id);
        }
        let glyph = id.with_scale_and_position(px(scale), ab_glyph::point(pen, baseline));
        pen += scaled.h_advance(id);
        last = Some(id);
        let Some(outline) = font.outline_glyph(glyph) else {
            continue;
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let (px, py) = (
                bounds.min.x as i64 + gx as i64,
                bounds.min.y as i64 + gy as i64,
            );
            if px < 0 || py < 0 || px >= img.width() as i64 || py >= img.height() as i64 {
                return;
            }
            let pixel = img.get_pixel_mut(px as u32, py as u32);
            let a = coverage.clamp(0.0, 1.0);
            for c in 0..3 {
                pixel[c] = (pixel[c] as f32 * (1.0 - a) + colour[c] as f32 * a).round() as u8;
            }
        });
    }
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    let font = font();
    let scaled = font.as_scaled(px(scale));
    let mut width = 0.0;
    let mut last = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(prev) = last {
            width += scaled.kern(prev, id);
        }
        width += scaled.h_advance(id);
        last = Some(id);
    }
    width.ceil() as u32
}

/// Fills a rectangle, clipped to the image.
pub fn fill(img: &mut RgbaImage, x: i64, y: i64, w: u32, h: u32, colour: [u8; 3]) {
    for py in y.max(0)..(y + h as i64).min(img.height() as i64) {
        for px in x.max(0)..(x + w as i64).min(img.width() as i64) {
            img.put_pixel(
                px as u32,
                py as u32,
                Rgba([colour[0], colour[1], colour[2], 255]),
            );
        }
    }
}

/// A straight line from `a` to `b` [px], `2 half_width + 1` pixels wide, clipped to the image.
pub fn line(img: &mut RgbaImage, a: (f64, f64), b: (f64, f64), half_width: u32, colour: [u8; 3]) {
    let steps = ((b.0 - a.0).hypot(b.1 - a.1) * 2.0).ceil().max(1.0) as usize;
    let w = 2 * half_width + 1;
    for s in 0..=steps {
        let f = s as f64 / steps as f64;
        let (x, y) = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
        fill(
            img,
            x.round() as i64 - half_width as i64,
            y.round() as i64 - half_width as i64,
            w,
            w,
            colour,
        );
    }
}

/// A vertical colour bar at (x, y) of size w × h, `map(t)` from t = 0 (bottom) to 1 (top),
/// labelled with `labels` (bottom, middle, top) to its right.
pub fn colour_bar(
    img: &mut RgbaImage,
    (x, y, w, h): (i64, i64, u32, u32),
    map: impl Fn(f64) -> [u8; 3],
    labels: [&str; 3],
    scale: u32,
) {
    for k in 0..h {
        let t = 1.0 - k as f64 / (h - 1).max(1) as f64;
        fill(img, x, y + k as i64, w, 1, map(t));
    }
    let black = [0, 0, 0];
    // Frame.
    fill(img, x - 1, y - 1, w + 2, 1, black);
    fill(img, x - 1, y + h as i64, w + 2, 1, black);
    fill(img, x - 1, y - 1, 1, h + 2, black);
    fill(img, x + w as i64, y - 1, 1, h + 2, black);
    let glyph = 8 * scale as i64;
    let lx = x + w as i64 + 6;
    for (k, label) in labels.iter().enumerate() {
        let ty = match k {
            0 => y + h as i64 - glyph,
            1 => y + h as i64 / 2 - glyph / 2,
            _ => y,
        };
        fill(img, x + w as i64, ty + glyph / 2, 4, 1, black);
        draw_text(img, lx, ty, scale, black, label);
    }
}

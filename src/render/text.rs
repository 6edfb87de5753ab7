//! Text, lines and colour bars drawn into the image on the host, with the public-domain 8×8
//! bitmap font of the `font8x8` crate (no system fonts needed on a headless machine).

use font8x8::UnicodeFonts;
use image::{Rgba, RgbaImage};

/// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide.
pub fn draw_text(img: &mut RgbaImage, x: i64, y: i64, scale: u32, colour: [u8; 3], text: &str) {
    let mut cx = x;
    for ch in text.chars() {
        let glyph = glyph(ch);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    fill(
                        img,
                        cx + (col * scale) as i64,
                        y + (row as u32 * scale) as i64,
                        scale,
                        scale,
                        colour,
                    );
                }
            }
        }
        cx += 8 * scale as i64;
    }
}

/// A lower-case l whose foot turns right: the font's own differs from its "1" only in the
/// base serif, so "wall" read as "wa11". Rows top to bottom, bit 0 the leftmost column.
const LOWER_L: [u8; 8] = [0x0E, 0x0C, 0x0C, 0x0C, 0x0C, 0x0C, 0x38, 0x00];

/// The 8×8 glyph of a character (blank when the font has none).
fn glyph(ch: char) -> [u8; 8] {
    if ch == 'l' {
        return LOWER_L;
    }
    font8x8::BASIC_FONTS
        .get(ch)
        .or_else(|| font8x8::LATIN_FONTS.get(ch))
        .unwrap_or([0; 8])
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * 8 * scale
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

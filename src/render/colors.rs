//! Colour maps: a categorical palette for species whose entries also differ in lightness (they
//! stay apart in greyscale print), and viridis for scalar fields.

/// sRGB palette for species 0, 1, 2, ...: dark blue, orange, light green, dark red, sky blue,
/// yellow, purple, grey-brown. Consecutive entries differ strongly in lightness.
pub const SPECIES_PALETTE: [[u8; 3]; 8] = [
    [31, 58, 147],
    [242, 142, 43],
    [140, 214, 120],
    [140, 20, 30],
    [120, 190, 235],
    [245, 225, 80],
    [95, 45, 140],
    [150, 130, 110],
];

/// Wall particles: a neutral grey, lighter than any species but the yellow one.
pub const WALL_COLOUR: [u8; 3] = [185, 185, 185];

/// Janus faces: dark blue and light yellow.
pub const JANUS_COLOURS: [[u8; 3]; 2] = [[31, 58, 147], [245, 225, 80]];

/// Viridis at 9 equally spaced points (matplotlib's, sRGB).
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Viridis at `t` in [0, 1] (clamped), sRGB.
pub fn viridis(t: f64) -> [u8; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    [0, 1, 2].map(|c| (a[c] as f64 + f * (b[c] as f64 - a[c] as f64)).round() as u8)
}

/// sRGB byte to linear intensity (the render target is sRGB, so shading happens in linear).
pub fn to_linear(c: [u8; 3]) -> [f32; 4] {
    let f = |v: u8| {
        let s = v as f32 / 255.0;
        if s <= 0.04045 {
            s / 12.92
        } else {
            ((s + 0.055) / 1.055).powf(2.4)
        }
    };
    [f(c[0]), f(c[1]), f(c[2]), 1.0]
}

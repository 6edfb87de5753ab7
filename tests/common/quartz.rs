//! The two 100 µm quartz-like spheres of the reference's collision tests (section 2.1.1.3) and
//! the JKR curves of Johnson, Kendall & Roberts (1971) in closed form, parametrised by the
//! contact radius on a curvature radius r: written here from the literature, not from kiln.

use std::f64::consts::PI;

pub const R: f64 = 1.0e-4;
pub const RHO: f64 = 2650.0;
pub const E: f64 = 7.0e10;
pub const NU: f64 = 0.3;
pub const GAMMA: f64 = 0.2;
pub const MU: f64 = 0.35;

pub fn e_star() -> f64 {
    E / (2.0 * (1.0 - NU * NU))
}
/// Mindlin's 1/G* = 2(2 − ν)/G for two equal spheres.
pub fn g_star() -> f64 {
    E / (2.0 * (1.0 + NU)) / (2.0 * (2.0 - NU))
}
pub fn r_star() -> f64 {
    R / 2.0
}
pub fn m_star() -> f64 {
    RHO * 4.0 / 3.0 * PI * R.powi(3) / 2.0
}
/// F_c = 3πΓR on curvature radius r.
pub fn pull_off(r: f64) -> f64 {
    3.0 * PI * GAMMA * r
}
/// JKR force at contact radius a.
pub fn jkr_force(a: f64, r: f64) -> f64 {
    4.0 * e_star() * a.powi(3) / (3.0 * r) - 4.0 * (PI * GAMMA * e_star() * a.powi(3)).sqrt()
}
/// JKR overlap at contact radius a.
pub fn jkr_overlap(a: f64, r: f64) -> f64 {
    a * a / r - 2.0 * (PI * GAMMA * a / e_star()).sqrt()
}
/// dδ/da.
pub fn jkr_overlap_slope(a: f64, r: f64) -> f64 {
    2.0 * a / r - (PI * GAMMA / (e_star() * a)).sqrt()
}
/// Contact radius at which the neck breaks (dδ/da = 0) and at first touch (δ = 0).
pub fn jkr_break_radius(r: f64) -> f64 {
    (PI * GAMMA * r * r / (4.0 * e_star())).cbrt()
}
pub fn jkr_touch_radius(r: f64) -> f64 {
    (4.0 * PI * GAMMA * r * r / e_star()).cbrt()
}

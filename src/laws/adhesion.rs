//! Adhesive elastic normal contact: JKR as used by Thornton & Ning (1998), eqs. 2.14–2.17 with
//! F_t = 0: F(a) = 4E*a³/(3R*) − 4√(πΓE*a³), δ(a) = a²/R* − 2√(πΓa/E*), pull-off
//! F_c = 3πΓR* (eq. 2.14). Surfaces snap together at δ = 0 (F = −8/9 F_c), the neck stretches
//! to negative overlap and breaks where dδ/da = 0 (F = −5/9 F_c, point f of Fig. 3).
//!
//! Mirrored by `shaders/laws/adhesion.wgsl`: same names, same order.

use super::normal::NormalContact;

/// Newton iterations solving δ(a) = δ for the contact radius (quadratic convergence; the
/// previous step's radius is within a few per cent).
pub const JKR_ITERATIONS: u32 = 12;

/// Pull-off force F_c = 3πΓR* (eq. 2.14) [N].
pub fn pull_off_force(surface_energy: f64, r_star: f64) -> f64 {
    3.0 * std::f64::consts::PI * surface_energy * r_star
}

/// JKR force at contact radius `a` [N].
pub fn jkr_force(a: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    4.0 * e_star * a * a * a / (3.0 * r_star) - 4.0 * (std::f64::consts::PI * surface_energy * e_star * a * a * a).sqrt()
}

/// JKR overlap at contact radius `a` [m].
pub fn jkr_overlap(a: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    a * a / r_star - 2.0 * (std::f64::consts::PI * surface_energy * a / e_star).sqrt()
}

/// Contact radius where the neck breaks, dδ/da = 0: a³ = πΓR*²/(4E*) [m].
pub fn jkr_break_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (std::f64::consts::PI * surface_energy * r_star * r_star / (4.0 * e_star)).cbrt()
}

/// Contact radius at first touch, δ = 0: a³ = 4πΓR*²/E* [m].
pub fn jkr_touch_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (4.0 * std::f64::consts::PI * surface_energy * r_star * r_star / e_star).cbrt()
}

/// The JKR contact at overlap `eta`, given the radius the contact had last step (`0` when the
/// surfaces have not touched yet). `None` when there is no contact: not yet touching, or the
/// neck has broken (the caller drops the history; a contact that re-forms starts fresh).
pub fn jkr_normal(eta: f64, previous_radius: f64, e_star: f64, r_star: f64, surface_energy: f64) -> Option<NormalContact> {
    let a_break = jkr_break_radius(e_star, r_star, surface_energy);
    let established = previous_radius > 0.0;
    if (!established && eta < 0.0) || (established && eta < jkr_overlap(a_break, e_star, r_star, surface_energy)) {
        return None;
    }
    // δ(a) is convex and increasing for a > a_break, so Newton converges from either side;
    // start at a lower bound of the root near it: a ≥ √(R*η) (δ ≤ a²/R*), a ≥ a_touch when
    // η ≥ 0, a ≥ a_break always, or last step's radius.
    let floor = if eta >= 0.0 { jkr_touch_radius(e_star, r_star, surface_energy).max((r_star * eta).sqrt()) } else { a_break };
    let mut a = previous_radius.max(floor);
    for _ in 0..JKR_ITERATIONS {
        let g = jkr_overlap(a, e_star, r_star, surface_energy) - eta;
        let slope = 2.0 * a / r_star - (std::f64::consts::PI * surface_energy / (e_star * a)).sqrt();
        a = (a - g / slope.max(1e-30)).max(a_break);
    }
    Some(NormalContact { force: jkr_force(a, e_star, r_star, surface_energy), contact_radius: a })
}

//! Tangential contact of adhesive spheres: Savkoor & Briggs (1977) peeling with the smooth
//! peeling-to-sliding transition of Thornton & Yin (1991), eqs. 2.25–2.31.
//!
//! Before peeling completes the contact does not slip: the tangential force grows on the
//! Mindlin stiffness k_t = 8G*a (eq. 2.27 with θ = 1) while it shrinks the contact spot through
//! the effective Hertz force of eq. 2.17, F_1 = F_n + 2F_c + √(4F_nF_c + 4F_c² − F_t²E*/(4G*)).
//! Peeling completes when that root vanishes, F_t = 4√((F_nF_c + F_c²)G*/E*) (eq. 2.25).
//! From then on the contact behaves as a non-adhesive one on the peeled radius of eq. 2.26
//! (F_1 = F_n + 2F_c): Walton–Braun micro-slip (`walton_braun_tangential`, which is eqs.
//! 2.27–2.28 with μF replaced by the sliding limit) up to the sliding limit of eq. 2.31. If the
//! force at peeling already exceeds that limit (F_n < F*, eq. 2.30) it drops to it.
//!
//! Eq. 2.28 is garbled in the reference text; its original (Thornton & Yin 1991, after Thornton
//! 1991) is the Walton–Braun form θ = (1 − (F_t − F_t*)/(μF − F_t*))^{1/3} and its unloading and
//! reloading counterparts, which `walton_braun_tangential` implements. The ±μ(1−θ)ΔF_n/Δδ term
//! of eq. 2.27 and the shift of the reversal points with ΔF_n are left out (the normal force of
//! a collision changes slowly against the tangential one near the reversal points).
//!
//! Contact radii are scaled from the normal law's radius by the ratio of cube roots of the
//! effective Hertz forces (eq. 2.16): for an elastic JKR contact this is eqs. 2.16–2.17 and 2.26
//! exactly, after yield it keeps the plastic contact spot, and as Γ → 0 every ratio is 1 and the
//! law is `walton_braun_tangential` with the Coulomb limit μF_n.
//!
//! Mirrored by `shaders/laws/tangential_adhesion.wgsl`: same names, same order.

use glam::DVec3;

use super::normal::NormalContact;
use super::tangential::{walton_braun_tangential, TangentialState};
use crate::materials::Pair;

/// Tangential force at which peeling completes, eq. 2.25 [N].
pub fn peeling_force(normal_force: f64, pull_off: f64, e_star: f64, g_star: f64) -> f64 {
    4.0 * ((normal_force * pull_off + pull_off * pull_off).max(0.0) * g_star / e_star).sqrt()
}

/// Effective Hertz force of eq. 2.17 with a tangential force `f_t` [N].
pub fn effective_hertz_force_with_tangential(
    normal_force: f64,
    pull_off: f64,
    f_t: f64,
    e_star: f64,
    g_star: f64,
) -> f64 {
    let root = 4.0 * normal_force * pull_off + 4.0 * pull_off * pull_off
        - f_t * f_t * e_star / (4.0 * g_star);
    normal_force + 2.0 * pull_off + root.max(0.0).sqrt()
}

/// The contact radius `a` of the normal law, whose effective Hertz force is `f_1_normal`
/// (eq. 2.17 with F_t = 0), rescaled to the effective Hertz force `f_1` (eq. 2.16:
/// a ∝ F_1^{1/3}) [m].
pub fn scaled_radius(a: f64, f_1: f64, f_1_normal: f64) -> f64 {
    if f_1_normal <= 0.0 {
        return 0.0;
    }
    a * (f_1.max(0.0) / f_1_normal).cbrt()
}

/// Sliding limit of an adhesive contact, eq. 2.31, with `f_1` the effective Hertz force of
/// eq. 2.17 at F_t = 0 [N].
pub fn adhesive_sliding_limit(mu: f64, normal_force: f64, pull_off: f64, f_1: f64) -> f64 {
    if normal_force >= -0.3 * pull_off {
        return (mu * (normal_force + 2.0 * pull_off)).max(0.0); // eq. 2.29
    }
    let s = (1.0 - (f_1 - normal_force) / (3.0 * f_1)).max(0.0);
    mu * f_1 * s * s.sqrt()
}

/// Tangential state of an adhesive contact after one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhesiveTangential {
    pub state: TangentialState,
    /// Peeling has completed (stays so for the rest of the contact).
    pub peeled: bool,
    /// Contact radius with the tangential force's effect [m].
    pub contact_radius: f64,
}

/// Advances the tangential force of an adhesive contact by the tangential displacement `slip`
/// of this step. `normal` (force and contact radius) comes from the normal law, `pull_off` is
/// its F_c (F_cU after yield); `state.force` must lie in the tangent plane.
pub fn thornton_yin_tangential(
    state: TangentialState,
    peeled: bool,
    slip: DVec3,
    normal: &NormalContact,
    pull_off: f64,
    pair: &Pair,
) -> AdhesiveTangential {
    let (a, normal_force) = (normal.contact_radius, normal.force);
    let (mu, e_star, g_star) = (pair.mu, pair.e_star, pair.g_star);
    let f_t = state.force.length();
    let peel = peeling_force(normal_force, pull_off, e_star, g_star);
    let f_1_normal =
        effective_hertz_force_with_tangential(normal_force, pull_off, 0.0, e_star, g_star);
    let limit = adhesive_sliding_limit(mu, normal_force, pull_off, f_1_normal);
    if peeled || f_t >= peel {
        // Peeled: micro-slip and sliding on the radius of eq. 2.26.
        let f_1 = normal_force + 2.0 * pull_off;
        let a_peeled = scaled_radius(a, f_1, f_1_normal);
        let next = walton_braun_tangential(state, slip, limit, 8.0 * g_star * a_peeled);
        return AdhesiveTangential {
            state: next,
            peeled: true,
            contact_radius: a_peeled,
        };
    }
    // Peeling: no slip, the spot shrinks with F_t (eqs. 2.16–2.17, 2.27 with θ = 1).
    let f_1 = effective_hertz_force_with_tangential(normal_force, pull_off, f_t, e_star, g_star);
    let a_t = scaled_radius(a, f_1, f_1_normal);
    let mut force = state.force - slip * (8.0 * g_star * a_t);
    let now_peeled = force.length() >= peel;
    if now_peeled && force.length() > limit {
        force *= limit / force.length(); // F_n < F*: the force drops to the sliding limit
    }
    AdhesiveTangential {
        state: TangentialState {
            force,
            reversal: 0.0,
            increasing: true,
        },
        peeled: now_peeled,
        contact_radius: a_t,
    }
}

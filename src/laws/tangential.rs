//! Tangential contact: Walton & Braun (1986) hysteretic friction, eqs. 2.10–2.13.
//!
//! Mirrored by `shaders/laws/tangential.wgsl`: same names, same order.
//!
//! The reference gives the law in one dimension. kiln applies it to the magnitude of the
//! tangential force vector: the force "increases" when the increment −k_t Δδ points along the
//! current force. The load-reversal value T* is kept in the frame of the current force; when an
//! unloading force passes through zero the frame flips and T* changes sign, which reproduces
//! the one-dimensional law exactly for planar loading (the collision tests).
//! The initial stiffness is Mindlin's k_t0 = 8 G* a, which for equal materials equals
//! eq. 2.13's k_n (1−ν)/(1−ν/2) with the Hertz tangent stiffness k_n = 2 E* a.

use glam::DVec3;

/// Mindlin's exponent γ of eqs. 2.11–2.12.
pub const WALTON_BRAUN_EXPONENT: f64 = 1.0 / 3.0;

/// History of the tangential spring of one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialState {
    /// Tangential force on the owner particle, in the world frame [N].
    pub force: DVec3,
    /// Signed force at the last load reversal, T* of eqs. 2.11–2.12 [N].
    pub reversal: f64,
    /// Whether the last increment increased the force (eq. 2.11) or decreased it (eq. 2.12).
    pub increasing: bool,
}

/// Rotates a stored tangential force onto the current tangent plane (normal `n`), keeping its
/// magnitude, so that a contact that rolls around its partner carries its spring along.
pub fn project_tangential(force: DVec3, n: DVec3) -> DVec3 {
    let magnitude = force.length();
    let in_plane = force - n * n.dot(force);
    let len = in_plane.length();
    if len > 0.0 {
        in_plane * (magnitude / len)
    } else {
        DVec3::ZERO
    }
}

/// Advances the tangential force by the tangential displacement `slip` = v_t Δt of this step,
/// given the Coulomb limit μF_n and the initial stiffness k_t0 (eqs. 2.10–2.12).
/// `state.force` must already lie in the tangent plane (see [`project_tangential`]).
pub fn walton_braun_tangential(
    state: TangentialState,
    slip: DVec3,
    limit: f64,
    k_t0: f64,
) -> TangentialState {
    if limit <= 0.0 {
        return TangentialState {
            force: DVec3::ZERO,
            reversal: 0.0,
            increasing: true,
        };
    }
    let t = state.force.length();
    let increasing = t == 0.0 || state.force.dot(slip) <= 0.0;
    let mut reversal = if increasing != state.increasing {
        t
    } else {
        state.reversal
    };
    let ratio = if increasing {
        (t - reversal) / (limit - reversal) // eq. 2.11
    } else {
        (reversal - t) / (limit + reversal) // eq. 2.12
    };
    let k_t = k_t0 * (1.0 - ratio).clamp(0.0, 1.0).powf(WALTON_BRAUN_EXPONENT);
    let mut force = state.force - slip * k_t; // eq. 2.10
    let mut now_increasing = increasing;
    if !increasing && force.dot(state.force) < 0.0 {
        // Unloaded through zero: in the flipped frame the force grows again from −T*.
        reversal = -reversal;
        now_increasing = true;
    }
    let magnitude = force.length();
    if magnitude > limit {
        force *= limit / magnitude; // Amontons–Coulomb sliding, |F_t| ≤ μF_n
    }
    TangentialState {
        force,
        reversal,
        increasing: now_increasing,
    }
}

//! A contact's history: the one definition of what a contact carries from step to step, and of
//! its packing into the three `vec4<f32>` slots the GPU keeps per listed pair.
//!
//! Mirrored by `shaders/laws/history.wgsl`: same names, same order. Everything that stores a
//! history goes through these functions: the GPU upload and download (`gpu::state`), the state
//! file's records (`state::PairHistory`) and the CPU reference's map hold [`ContactHistory`].
//!
//! Packed layout (`tests/history_packing.rs` checks the WGSL against this one):
//!
//! | slot | x | y | z | w |
//! |---|---|---|---|---|
//! | `a` | tangential force x | y | z | reversal T* |
//! | `b` | η_max | flags (1 increasing, 2 peeled, 4 owner on face B, 8 partner on face B) | age [steps] | contact radius |
//! | `c` | plastic force | plastic radius | yield radius | 0 |
//!
//! `c` exists only in adhesive scenes. An all-zero slot is an empty history (no contact): a
//! contact that is open has a positive η_max (it touched) or a positive adhesive contact
//! radius (a neck held at negative overlap), see [`history_is_open`].

use glam::DVec3;

use super::normal::NormalHistory;
use super::tangential::TangentialState;
use crate::materials::Face;

/// Flag bit of `b.y`: the tangential force was last increasing.
pub const FLAG_INCREASING: u32 = 1;
/// Flag bit of `b.y`: peeling has completed (eq. 2.25).
pub const FLAG_PEELED: u32 = 2;
/// Flag bit of `b.y`: the owner touches with its face B (Janus particles).
pub const FLAG_OWNER_FACE_B: u32 = 4;
/// Flag bit of `b.y`: the partner touches with its face B.
pub const FLAG_PARTNER_FACE_B: u32 = 8;

/// Per-contact history carried from step to step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactHistory {
    /// The normal law's history (largest overlap; adhesive radii and plastic state).
    pub normal: NormalHistory,
    /// Adhesive contacts: peeling has completed (eq. 2.25).
    pub peeled: bool,
    /// Tangential spring state.
    pub tangential: TangentialState,
    /// The faces the contact formed with, owner's then partner's (`laws::janus`); A for
    /// particles with one face.
    pub faces: [Face; 2],
}

/// A history in its GPU slots (see the table above).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PackedHistory {
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub c: [f32; 4],
}

/// Packs a history with the contact's age in steps (statistics only: the wall-contact
/// duration histogram; exact in f32 up to 2^24 steps).
pub fn pack_history(h: &ContactHistory, age: f32) -> PackedHistory {
    let t = &h.tangential;
    let n = &h.normal;
    let flags = u32::from(t.increasing) * FLAG_INCREASING
        + u32::from(h.peeled) * FLAG_PEELED
        + u32::from(h.faces[0] == Face::B) * FLAG_OWNER_FACE_B
        + u32::from(h.faces[1] == Face::B) * FLAG_PARTNER_FACE_B;
    let f = |x: f64| x as f32;
    PackedHistory {
        a: [f(t.force.x), f(t.force.y), f(t.force.z), f(t.reversal)],
        b: [f(n.eta_max), flags as f32, age, f(n.contact_radius)],
        c: [
            f(n.plastic_force),
            f(n.plastic_radius),
            f(n.yield_radius),
            0.0,
        ],
    }
}

/// The inverse of [`pack_history`] (the age is not part of the history).
pub fn unpack_history(p: &PackedHistory) -> ContactHistory {
    let flags = p.b[1] as u32;
    let f = |x: f32| x as f64;
    ContactHistory {
        normal: NormalHistory {
            eta_max: f(p.b[0]),
            contact_radius: f(p.b[3]),
            plastic_force: f(p.c[0]),
            plastic_radius: f(p.c[1]),
            yield_radius: f(p.c[2]),
        },
        peeled: flags & FLAG_PEELED != 0,
        tangential: TangentialState {
            force: DVec3::new(f(p.a[0]), f(p.a[1]), f(p.a[2])),
            reversal: f(p.a[3]),
            increasing: flags & FLAG_INCREASING != 0,
        },
        faces: [FLAG_OWNER_FACE_B, FLAG_PARTNER_FACE_B].map(|bit| {
            if flags & bit != 0 {
                Face::B
            } else {
                Face::A
            }
        }),
    }
}

/// Whether a packed history belongs to an open contact: it touched (η_max > 0) or holds an
/// adhesive neck (contact radius > 0). Slots of pairs that are not open hold zeros in every
/// field, and so do their force, torque and heat slots (the invariant `contact_forces`
/// relies on to skip them).
pub fn history_is_open(b: [f32; 4]) -> bool {
    b[0] != 0.0 || b[3] != 0.0
}

/// Whether a packed history holds an adhesive neck that may carry force at negative overlap.
pub fn history_holds_neck(b: [f32; 4]) -> bool {
    b[3] > 0.0
}

/// The contact's age in steps.
pub fn history_age(b: [f32; 4]) -> f32 {
    b[2]
}

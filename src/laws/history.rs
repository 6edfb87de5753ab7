//! A contact's history: the one definition of what a contact carries from step to step, and of
//! its packing into the 40 bytes the GPU keeps per listed pair.
//!
//! Mirrored by `shaders/laws/history.wgsl`: same names, same order. Everything that stores a
//! history goes through these functions: the GPU upload and download (`gpu::state`), the state
//! file's records (`state::PairHistory`) and the CPU reference's map hold [`ContactHistory`].
//!
//! Packed layout (`tests/history_packing.rs` checks the WGSL against this one):
//!
//! | part | x | y | z | w |
//! |---|---|---|---|---|
//! | `a`: `vec4<f32>` | tangential force x | y | z | reversal T* |
//! | `b`: `vec4<u32>` | bits of η_max | flags (1 increasing, 2 peeled, 4 owner on face B, 8 partner on face B) + age [steps] · 16 | bits of the contact radius | bits of the plastic force |
//! | `c`: `vec2<f32>` | plastic radius | yield radius | | |
//!
//! `c` exists only in adhesive scenes. `b` holds its floats as their bits, so that the flags and
//! the age share a word exactly (an age counted in f32 beside them would stop at 2^24 steps and
//! cost a fifth word). An all-zero history is an empty one (no contact): a contact that is open
//! has a positive η_max (it touched) or a positive adhesive contact radius (a neck held at
//! negative overlap), see [`history_is_open`].

use glam::DVec3;

use super::normal::NormalHistory;
use super::tangential::TangentialState;
use crate::materials::Face;

/// The age's place in `b.y`, above the four flag bits.
pub const AGE_SHIFT: u32 = 4;
/// Largest age `b.y` holds [steps] (2.7e8; older contacts stay at it).
pub const AGE_LIMIT: u32 = u32::MAX >> AGE_SHIFT;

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

/// A history as the GPU stores it (see the table above).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PackedHistory {
    pub a: [f32; 4],
    pub b: [u32; 4],
    pub c: [f32; 2],
}

/// Packs a history with the contact's age in steps (statistics only: the wall-contact
/// duration histogram; held up to [`AGE_LIMIT`]).
pub fn pack_history(h: &ContactHistory, age: u32) -> PackedHistory {
    let t = &h.tangential;
    let n = &h.normal;
    let flags = u32::from(t.increasing) * FLAG_INCREASING
        + u32::from(h.peeled) * FLAG_PEELED
        + u32::from(h.faces[0] == Face::B) * FLAG_OWNER_FACE_B
        + u32::from(h.faces[1] == Face::B) * FLAG_PARTNER_FACE_B;
    let f = |x: f64| x as f32;
    PackedHistory {
        a: [f(t.force.x), f(t.force.y), f(t.force.z), f(t.reversal)],
        b: [
            f(n.eta_max).to_bits(),
            flags | (age.min(AGE_LIMIT) << AGE_SHIFT),
            f(n.contact_radius).to_bits(),
            f(n.plastic_force).to_bits(),
        ],
        c: [f(n.plastic_radius), f(n.yield_radius)],
    }
}

/// The inverse of [`pack_history`] (the age is not part of the history).
pub fn unpack_history(p: &PackedHistory) -> ContactHistory {
    let flags = p.b[1];
    let f = |x: f32| x as f64;
    let bits = |x: u32| f32::from_bits(x) as f64;
    ContactHistory {
        normal: NormalHistory {
            eta_max: bits(p.b[0]),
            contact_radius: bits(p.b[2]),
            plastic_force: bits(p.b[3]),
            plastic_radius: f(p.c[0]),
            yield_radius: f(p.c[1]),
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
/// adhesive neck (contact radius > 0). Pairs that are not open hold zeros in every field, and
/// so do their force, torque and heat entries (the invariant `contact_forces` relies on to skip
/// them).
pub fn history_is_open(b: [u32; 4]) -> bool {
    f32::from_bits(b[0]) != 0.0 || f32::from_bits(b[2]) != 0.0
}

/// Whether a packed history holds an adhesive neck that may carry force at negative overlap.
pub fn history_holds_neck(b: [u32; 4]) -> bool {
    f32::from_bits(b[2]) > 0.0
}

/// The contact's age in steps.
pub fn history_age(b: [u32; 4]) -> u32 {
    b[1] >> AGE_SHIFT
}

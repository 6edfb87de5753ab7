//! Which faces a contact touches (Janus particles, chapter 4 and section 2.1.3).
//!
//! A Janus particle's face A is the hemisphere around its body z axis (the axis turned into
//! the world by its orientation quaternion), face B the other; a contact touches the face whose
//! hemisphere holds the contact point, i.e. the direction of the contact normal from the
//! particle's centre.
//!
//! The rule for an open contact: it keeps the faces it formed with until it breaks. The
//! Thornton–Ning normal law carries the contact's state from step to step — its contact radius,
//! the plastic force and radius at the largest overlap, whether peeling has ended — and every
//! part of it was reached with the surface energy of the faces that touched. Switching Γ while
//! the neck holds would move the JKR equilibrium in one step by 3/2 π R* ΔΓ (eq. 2.16's pull-
//! off), work that no part of the law pays for, and would leave a plastic history built under
//! another Γ. Physically the adhered patch (radius a, a few tenths of R at most) is the area
//! that formed on one face; the neck carries it until it breaks, and a particle rolling through
//! its equator while bonded moves the patch by its rolling distance, not to the other face at
//! once. So a face changes when a contact breaks and re-forms, as it does in the reference's
//! collisions (Fig. 8).

use glam::{DQuat, DVec3};

use crate::materials::Face;

/// The world direction of a particle's face axis: its body z axis turned by its orientation.
pub fn face_axis(q: DQuat) -> DVec3 {
    q * DVec3::Z
}

/// The face a particle touches a contact with: A when its face axis leans towards the contact
/// point (`toward`, a unit direction from its centre), B otherwise; A for a particle with one
/// face.
pub fn touching_face(janus: bool, axis: DVec3, toward: DVec3) -> Face {
    if janus {
        Face::toward(axis.dot(toward))
    } else {
        Face::A
    }
}

/// The faces (owner's, partner's) a contact touches this step: those it formed with while it
/// is open, else those it meets now (each from [`touching_face`] along the contact normal:
/// the owner's towards the partner, the partner's towards the owner).
pub fn contact_faces(open: bool, formed: [Face; 2], owner: Face, partner: Face) -> [Face; 2] {
    if open {
        formed
    } else {
        [owner, partner]
    }
}

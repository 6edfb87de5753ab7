//! One contact evaluated in the fixed sub-model order: geometry → normal → damping →
//! tangential → torque. Mirrored by `contact_force` in `shaders/laws/contact.wgsl`.

use glam::DVec3;

use super::adhesion::thornton_ning_normal;
use super::history::ContactHistory;
use super::normal::thornton_normal;
use super::tangential::{project_tangential, walton_braun_tangential, TangentialState};
use super::tangential_adhesion::thornton_yin_tangential;
use crate::materials::Pair;

/// Geometry and kinematics of a contact seen from its owner particle i.
#[derive(Clone, Copy, Debug)]
pub struct ContactGeometry {
    /// Unit normal from i to j.
    pub normal: DVec3,
    /// Overlap η = r_i + r_j − |x_j − x_i| [m].
    pub overlap: f64,
    /// Effective radius R*, eq. 2.6 [m].
    pub r_star: f64,
    /// Velocity of i's surface relative to j's at the contact point [m/s].
    pub relative_velocity: DVec3,
}

/// What a contact does to its owner particle i in one step (j receives the opposite force).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOutput {
    /// Total force on i [N].
    pub force: DVec3,
    /// n × F_t: the torque on either particle is its lever arm times this [N].
    pub torque_per_lever: DVec3,
    /// Contact radius a [m].
    pub contact_radius: f64,
    /// Whether the contact exists after this step (false: not touching, or the neck broke).
    pub open: bool,
}

/// Contact conductance Hc = 2 k_s a (eq. 2.33); `pair.conductance` holds 2 k_s [W/K].
pub fn contact_conductance(pair: &Pair, contact_radius: f64) -> f64 {
    pair.conductance * contact_radius
}

/// Whether a pair at this overlap is in contact and must keep (or start) a history.
pub fn in_contact(overlap: f64) -> bool {
    overlap > 0.0
}

/// Evaluates one contact over a step of length `dt`, returning its effect and new history.
pub fn contact_force(
    geo: &ContactGeometry,
    pair: &Pair,
    history: &ContactHistory,
    dt: f64,
) -> (ContactOutput, ContactHistory) {
    let n = geo.normal;
    let e_star = pair.e_star;
    let gamma = pair.surface_energy;
    let adhesive = gamma > 0.0;
    let yield_pressure = pair.yield_pressure;
    // Normal: Thornton–Ning (eqs. 2.14–2.24) for adhesive pairs, else Thornton (eqs. 2.3–2.9).
    let mut next = *history;
    let mut pull_off = 0.0;
    let normal = if adhesive {
        let Some(adhesive_normal) = thornton_ning_normal(
            geo.overlap,
            &history.normal,
            e_star,
            geo.r_star,
            gamma,
            yield_pressure,
        ) else {
            return (ContactOutput::default(), ContactHistory::default());
        };
        next.normal = adhesive_normal.history;
        pull_off = adhesive_normal.pull_off;
        if adhesive_normal.normal.contact_radius <= 0.0 {
            // Flattened surfaces apart: no force, the tangential spring is released.
            next.tangential = TangentialState::default();
            next.peeled = false;
            return (
                ContactOutput {
                    open: true,
                    ..ContactOutput::default()
                },
                next,
            );
        }
        adhesive_normal.normal
    } else {
        if !in_contact(geo.overlap) {
            return (ContactOutput::default(), ContactHistory::default());
        }
        next.normal.eta_max = history.normal.eta_max.max(geo.overlap);
        thornton_normal(
            geo.overlap,
            next.normal.eta_max,
            e_star,
            geo.r_star,
            yield_pressure,
        )
    };
    // Damping (eq. 2.32); only an adhesive contact may pull.
    let approach_speed = geo.relative_velocity.dot(n);
    let damping = pair.damping * 2.0 * normal.contact_radius * approach_speed;
    let normal_force = if adhesive {
        normal.force + damping
    } else {
        (normal.force + damping).max(0.0)
    };
    // Tangential: Thornton–Yin peeling and sliding (eqs. 2.25–2.31) for adhesive pairs, else
    // Walton–Braun (eqs. 2.10–2.13) with the Coulomb limit of the contact law's force.
    let slip = (geo.relative_velocity - n * approach_speed) * dt;
    let (mu, g_star) = (pair.mu, pair.g_star);
    let carried = TangentialState {
        force: project_tangential(history.tangential.force, n),
        ..history.tangential
    };
    let mut contact_radius = normal.contact_radius;
    if adhesive {
        let t = thornton_yin_tangential(carried, history.peeled, slip, &normal, pull_off, pair);
        (next.tangential, next.peeled, contact_radius) = (t.state, t.peeled, t.contact_radius);
    } else {
        let limit = (mu * normal.force).max(0.0);
        next.tangential =
            walton_braun_tangential(carried, slip, limit, 8.0 * g_star * normal.contact_radius);
    }
    let force = -n * normal_force + next.tangential.force;
    let out = ContactOutput {
        force,
        torque_per_lever: n.cross(next.tangential.force),
        contact_radius,
        open: true,
    };
    (out, next)
}

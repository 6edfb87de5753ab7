//! One contact evaluated in the fixed sub-model order: geometry → normal → damping →
//! tangential → torque. Mirrored by `contact_force` in `shaders/laws/contact.wgsl`.

use glam::DVec3;

use super::adhesion::{jkr_normal, pull_off_force};
use super::normal::thornton_normal;
use super::pair::PairParams;
use super::tangential::{project_tangential, walton_braun_tangential, TangentialState};

/// Per-contact history carried from step to step (the GPU keeps the same fields in
/// `ContactHistory` slots keyed by the particle pair).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactHistory {
    /// Largest overlap reached by the contact [m] (drives the plastic branch).
    pub eta_max: f64,
    /// Adhesive contacts: the JKR contact radius of the last step [m]; 0 before first touch.
    pub contact_radius: f64,
    /// Tangential spring state.
    pub tangential: TangentialState,
}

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
pub fn contact_conductance(pair: &PairParams, contact_radius: f64) -> f64 {
    pair.conductance as f64 * contact_radius
}

/// Whether a pair at this overlap is in contact and must keep (or start) a history.
pub fn in_contact(overlap: f64) -> bool {
    overlap > 0.0
}

/// Evaluates one contact over a step of length `dt`, returning its effect and new history.
pub fn contact_force(geo: &ContactGeometry, pair: &PairParams, history: &ContactHistory, dt: f64) -> (ContactOutput, ContactHistory) {
    let n = geo.normal;
    let e_star = pair.e_star as f64;
    let gamma = pair.surface_energy as f64;
    let adhesive = gamma > 0.0;
    // Normal: JKR (eqs. 2.14–2.17) for adhesive pairs, else Hertz / Thornton (eqs. 2.3–2.9).
    let eta_max = history.eta_max.max(geo.overlap);
    let normal = if adhesive {
        match jkr_normal(geo.overlap, history.contact_radius, e_star, geo.r_star, gamma) {
            Some(normal) => normal,
            None => return (ContactOutput::default(), ContactHistory::default()),
        }
    } else {
        if !in_contact(geo.overlap) {
            return (ContactOutput::default(), ContactHistory::default());
        }
        let yield_pressure = (pair.plastic == 1).then_some(pair.yield_pressure as f64);
        thornton_normal(geo.overlap, eta_max, e_star, geo.r_star, yield_pressure)
    };
    // Damping (eq. 2.32); only an adhesive contact may pull.
    let approach_speed = geo.relative_velocity.dot(n);
    let damping = pair.damping as f64 * 2.0 * normal.contact_radius * approach_speed;
    let normal_force = if adhesive { normal.force + damping } else { (normal.force + damping).max(0.0) };
    // Tangential (eqs. 2.10–2.13): the Coulomb limit from the contact law's force, raised by
    // adhesion to μ(F_n + 2F_c) (the sliding criterion of eq. 2.29).
    let slip = (geo.relative_velocity - n * approach_speed) * dt;
    let k_t0 = 8.0 * pair.g_star as f64 * normal.contact_radius;
    let adhesion_load = if adhesive { 2.0 * pull_off_force(gamma, geo.r_star) } else { 0.0 };
    let limit = (pair.mu as f64 * (normal.force + adhesion_load)).max(0.0);
    let carried = TangentialState { force: project_tangential(history.tangential.force, n), ..history.tangential };
    let tangential = walton_braun_tangential(carried, slip, limit, k_t0);
    let force = -n * normal_force + tangential.force;
    let out = ContactOutput { force, torque_per_lever: n.cross(tangential.force), contact_radius: normal.contact_radius, open: true };
    let contact_radius = if adhesive { normal.contact_radius } else { 0.0 };
    (out, ContactHistory { eta_max, contact_radius, tangential })
}

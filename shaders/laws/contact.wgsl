// One contact in the fixed sub-model order: geometry -> normal -> damping -> tangential -> torque.
// Mirror of src/laws/contact.rs.

struct ContactGeometry {
    normal: vec3<f32>,            // unit normal from i to j
    overlap: f32,                 // [m]
    r_star: f32,                  // eq. 2.6 [m]
    relative_velocity: vec3<f32>, // of i's surface relative to j's at the contact [m/s]
}

struct ContactOutput {
    force: vec3<f32>,             // total force on i [N]
    torque_per_lever: vec3<f32>,  // n x F_t [N]
    contact_radius: f32,          // [m]
    open: bool,                   // the contact exists after this step
}

struct ContactResult {
    out: ContactOutput,
    history: ContactHistory,
}

fn no_contact() -> ContactResult {
    return ContactResult(ContactOutput(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, false), empty_history());
}

// Contact conductance Hc = 2 k_s a (eq. 2.33); `pair.conductance` holds 2 k_s.
fn contact_conductance(pair: PairParams, contact_radius: f32) -> f32 {
    return pair.conductance * contact_radius;
}

fn in_contact(overlap: f32) -> bool {
    return overlap > 0.0;
}

fn contact_force(geo: ContactGeometry, pair: PairParams, history: ContactHistory, dt: f32) -> ContactResult {
    let n = geo.normal;
    let gamma = pair.surface_energy;
    let adhesive = MODEL_ADHESION && gamma > 0.0;
    let plastic = MODEL_PLASTIC && pair.plastic == 1u;
    // Normal: Thornton-Ning (eqs. 2.14-2.24) for adhesive pairs, else Thornton (eqs. 2.3-2.9).
    var next = history;
    var pull_off = 0.0;
    var normal: NormalContact;
    if (adhesive) {
        let adhesive_normal = thornton_ning_normal(geo.overlap, history.normal, pair.e_star, geo.r_star, gamma, plastic, pair.yield_pressure);
        if (!adhesive_normal.open) {
            return no_contact();
        }
        next.normal = adhesive_normal.history;
        pull_off = adhesive_normal.pull_off;
        if (adhesive_normal.normal.contact_radius <= 0.0) {
            // Flattened surfaces apart: no force, the tangential spring is released.
            next.tangential = TangentialState(vec3<f32>(0.0), 0.0, false);
            next.peeled = false;
            return ContactResult(ContactOutput(vec3<f32>(0.0), vec3<f32>(0.0), 0.0, true), next);
        }
        normal = adhesive_normal.normal;
    } else {
        if (!in_contact(geo.overlap)) {
            return no_contact();
        }
        next.normal.eta_max = max(history.normal.eta_max, geo.overlap);
        normal = thornton_normal(geo.overlap, next.normal.eta_max, pair.e_star, geo.r_star, plastic, pair.yield_pressure);
    }
    // Damping (eq. 2.32); only an adhesive contact may pull.
    let approach_speed = dot(geo.relative_velocity, n);
    var normal_force = normal.force;
    if (MODEL_DAMPING) {
        let damping = pair.damping * 2.0 * normal.contact_radius * approach_speed;
        normal_force = select(max(normal.force + damping, 0.0), normal.force + damping, adhesive);
    }
    // Tangential: Thornton-Yin peeling and sliding (eqs. 2.25-2.31) for adhesive pairs, else
    // Walton-Braun (eqs. 2.10-2.13) with the Coulomb limit of the contact law's force.
    let slip = (geo.relative_velocity - n * approach_speed) * dt;
    var carried = history.tangential;
    carried.force = project_tangential(history.tangential.force, n);
    var contact_radius = normal.contact_radius;
    if (adhesive) {
        let t = thornton_yin_tangential(carried, history.peeled, slip, normal, pull_off, pair);
        next.tangential = t.state;
        next.peeled = t.peeled;
        contact_radius = t.contact_radius;
    } else {
        let limit = max(pair.mu * normal.force, 0.0);
        next.tangential = walton_braun_tangential(carried, slip, limit, 8.0 * pair.g_star * normal.contact_radius);
    }
    let force = -n * normal_force + next.tangential.force;
    let out = ContactOutput(force, cross(n, next.tangential.force), contact_radius, true);
    return ContactResult(out, next);
}

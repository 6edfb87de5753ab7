// One contact in the fixed sub-model order: geometry -> normal -> damping -> tangential -> torque.
// Mirror of src/laws/contact.rs.

struct ContactHistory {
    eta_max: f32,                 // largest overlap so far [m]
    contact_radius: f32,          // adhesive contacts: JKR radius of the last step [m]; 0 before touch
    tangential: TangentialState,
}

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

fn empty_history() -> ContactHistory {
    return ContactHistory(0.0, 0.0, TangentialState(vec3<f32>(0.0), 0.0, true));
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
    // Normal: JKR (eqs. 2.14-2.17) for adhesive pairs, else Hertz / Thornton (eqs. 2.3-2.9).
    let eta_max = max(history.eta_max, geo.overlap);
    var normal: NormalContact;
    if (adhesive) {
        let jkr = jkr_normal(geo.overlap, history.contact_radius, pair.e_star, geo.r_star, gamma);
        if (!jkr.open) {
            return no_contact();
        }
        normal = jkr.normal;
    } else {
        if (!in_contact(geo.overlap)) {
            return no_contact();
        }
        normal = thornton_normal(geo.overlap, eta_max, pair.e_star, geo.r_star, pair.plastic == 1u, pair.yield_pressure);
    }
    // Damping (eq. 2.32); only an adhesive contact may pull.
    let approach_speed = dot(geo.relative_velocity, n);
    var normal_force = normal.force;
    if (MODEL_DAMPING) {
        let damping = pair.damping * 2.0 * normal.contact_radius * approach_speed;
        normal_force = select(max(normal.force + damping, 0.0), normal.force + damping, adhesive);
    }
    // Tangential (eqs. 2.10-2.13): the Coulomb limit from the contact law's force, raised by
    // adhesion to mu (F_n + 2 F_c) (the sliding criterion of eq. 2.29).
    let slip = (geo.relative_velocity - n * approach_speed) * dt;
    let k_t0 = 8.0 * pair.g_star * normal.contact_radius;
    var adhesion_load = 0.0;
    if (adhesive) {
        adhesion_load = 2.0 * pull_off_force(gamma, geo.r_star);
    }
    let limit = max(pair.mu * (normal.force + adhesion_load), 0.0);
    var carried = history.tangential;
    carried.force = project_tangential(history.tangential.force, n);
    let tangential = walton_braun_tangential(carried, slip, limit, k_t0);
    let force = -n * normal_force + tangential.force;
    let out = ContactOutput(force, cross(n, tangential.force), normal.contact_radius, true);
    return ContactResult(out, ContactHistory(eta_max, select(0.0, normal.contact_radius, adhesive), tangential));
}

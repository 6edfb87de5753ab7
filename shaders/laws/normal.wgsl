// Normal contact: Hertz elastic (eqs. 2.3-2.6), then elastic-perfectly-plastic loading and
// Hertzian unloading on the flattened radius (eqs. 2.7-2.9), after Thornton (1997).
// Mirror of src/laws/normal.rs: same names, same order. See its header for the two
// corrections to the reference text (plastic stiffness, unloading curve).

const PI: f32 = 3.14159265358979;

struct NormalContact {
    force: f32,            // repulsive normal force (>= 0) [N]
    contact_radius: f32,   // a [m]
}

// History of a contact's normal law; the non-adhesive law reads only eta_max.
struct NormalHistory {
    eta_max: f32,          // largest overlap [m]
    contact_radius: f32,   // adhesive: last step's [m]; 0 before touch or while apart
    plastic_force: f32,    // adhesive, once yielded: force at the largest overlap [N]
    plastic_radius: f32,   // adhesive, once yielded: contact radius there [m]
    yield_radius: f32,     // adhesive, once yielded: a_y of eq. 2.18 [m]; 0 while elastic
}

fn yield_overlap(e_star: f32, r_star: f32, yield_pressure: f32) -> f32 {
    let a_y = PI * yield_pressure * r_star / (2.0 * e_star);
    return a_y * a_y / r_star;
}

fn hertz_stiffness(e_star: f32, r_star: f32) -> f32 {
    return 4.0 / 3.0 * e_star * sqrt(r_star);
}

fn thornton_normal(eta: f32, eta_max: f32, e_star: f32, r_star: f32, plastic: bool, yield_pressure: f32) -> NormalContact {
    if (eta <= 0.0) {
        return NormalContact(0.0, 0.0);
    }
    let k_e = hertz_stiffness(e_star, r_star);
    let elastic = NormalContact(k_e * eta * sqrt(eta), sqrt(r_star * eta)); // eq. 2.3
    if (!(MODEL_PLASTIC && plastic)) {
        return elastic;
    }
    let eta_y = yield_overlap(e_star, r_star, yield_pressure);
    if (eta_max <= eta_y) {
        return elastic;
    }
    let f_y = k_e * eta_y * sqrt(eta_y);
    let k_p = PI * yield_pressure * r_star; // Thornton (1997), see the header
    if (eta >= eta_max) {
        // Plastic loading, eq. 2.7.
        return NormalContact(f_y + k_p * (eta - eta_y), sqrt(r_star * eta));
    }
    // Unloading / reloading below eta_max on the flattened radius, eqs. 2.8-2.9.
    let f_max = f_y + k_p * (eta_max - eta_y);
    let ratio = (2.0 * f_max + f_y) / (3.0 * f_y);
    let r_p = r_star * (f_y / f_max) * ratio * sqrt(ratio);
    let k_u = 4.0 / 3.0 * e_star * sqrt(r_p);
    let eta_p = eta_max - pow(f_max / k_u, 2.0 / 3.0);
    let s = eta - eta_p;
    if (s <= 0.0) {
        return NormalContact(0.0, 0.0);
    }
    return NormalContact(k_u * s * sqrt(s), sqrt(r_p * s));
}

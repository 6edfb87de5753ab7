// Adhesive elastic-plastic normal contact after Thornton & Ning (1998), eqs. 2.14-2.24.
// Mirror of src/laws/adhesion.rs: same names, same order. See its header for the two readings
// of the reference text (JKR's central pressure in eq. 2.18, F_1 in eq. 2.19).

// JKR_ITERATIONS, JKR_TOLERANCE and YIELD_ITERATIONS come from the prelude (src/laws/adhesion.rs).

fn pull_off_force(surface_energy: f32, r_star: f32) -> f32 {
    return 3.0 * PI * surface_energy * r_star;
}

fn jkr_force(a: f32, e_star: f32, r_star: f32, surface_energy: f32) -> f32 {
    return 4.0 * e_star * a * a * a / (3.0 * r_star) - 4.0 * sqrt(PI * surface_energy * e_star * a * a * a);
}

fn jkr_overlap(a: f32, e_star: f32, r_star: f32, surface_energy: f32) -> f32 {
    return a * a / r_star - 2.0 * sqrt(PI * surface_energy * a / e_star);
}

fn jkr_break_radius(e_star: f32, r_star: f32, surface_energy: f32) -> f32 {
    return pow(PI * surface_energy * r_star * r_star / (4.0 * e_star), 1.0 / 3.0);
}

fn jkr_touch_radius(e_star: f32, r_star: f32, surface_energy: f32) -> f32 {
    return pow(4.0 * PI * surface_energy * r_star * r_star / e_star, 1.0 / 3.0);
}

struct MaybeNormal {
    open: bool,
    normal: NormalContact,
}

fn jkr_normal(eta: f32, previous_radius: f32, e_star: f32, r_star: f32, surface_energy: f32) -> MaybeNormal {
    let a_break = jkr_break_radius(e_star, r_star, surface_energy);
    let established = previous_radius > 0.0;
    if ((!established && eta < 0.0) || (established && eta < jkr_overlap(a_break, e_star, r_star, surface_energy))) {
        return MaybeNormal(false, NormalContact(0.0, 0.0));
    }
    var floor_radius = a_break;
    if (eta >= 0.0) {
        floor_radius = max(jkr_touch_radius(e_star, r_star, surface_energy), sqrt(r_star * eta));
    }
    var a = max(previous_radius, floor_radius);
    for (var k = 0u; k < JKR_ITERATIONS; k = k + 1u) {
        let g = jkr_overlap(a, e_star, r_star, surface_energy) - eta;
        let slope = 2.0 * a / r_star - sqrt(PI * surface_energy / (e_star * a));
        let next = max(a - g / max(slope, 1e-30), a_break);
        let done = abs(next - a) <= JKR_TOLERANCE * a;
        a = next;
        if (done) {
            break;
        }
    }
    return MaybeNormal(true, NormalContact(jkr_force(a, e_star, r_star, surface_energy), a));
}

fn jkr_central_pressure(a: f32, e_star: f32, r_star: f32, surface_energy: f32) -> f32 {
    return 2.0 * e_star * a / (PI * r_star) - sqrt(4.0 * surface_energy * e_star / (PI * a));
}

fn yield_radius(e_star: f32, r_star: f32, surface_energy: f32, yield_pressure: f32) -> f32 {
    var a = PI * yield_pressure * r_star / (2.0 * e_star);
    for (var k = 0u; k < YIELD_ITERATIONS; k = k + 1u) {
        let g = jkr_central_pressure(a, e_star, r_star, surface_energy) - yield_pressure;
        let slope = 2.0 * e_star / (PI * r_star) + 0.5 * sqrt(4.0 * surface_energy * e_star / (PI * a)) / a;
        a = a - g / slope;
    }
    return a;
}

fn effective_hertz_force(a: f32, e_star: f32, r_star: f32) -> f32 {
    return 4.0 * e_star * a * a * a / (3.0 * r_star);
}

fn plastic_stiffness(a: f32, a_y: f32, e_star: f32, r_star: f32, surface_energy: f32, yield_pressure: f32) -> f32 {
    let root_f1 = sqrt(effective_hertz_force(a, e_star, r_star));
    let root_fc = sqrt(pull_off_force(surface_energy, r_star));
    return (3.0 * PI * r_star * yield_pressure * root_f1 - 2.0 * e_star * a_y * root_fc) / (3.0 * root_f1 - root_fc);
}

fn unloading_radius(r_star: f32, max_force: f32, max_radius: f32, e_star: f32, surface_energy: f32) -> f32 {
    let f1_max = effective_hertz_force(max_radius, e_star, r_star);
    return r_star * f1_max / (max_force + sqrt(4.0 * pull_off_force(surface_energy, r_star) * f1_max));
}

struct AdhesiveNormal {
    open: bool,
    normal: NormalContact,
    pull_off: f32,         // F_c, or F_cU after yield [N]
    history: NormalHistory,
}

fn thornton_ning_normal(eta: f32, history: NormalHistory, e_star: f32, r_star: f32, surface_energy: f32, plastic: bool, yield_pressure: f32) -> AdhesiveNormal {
    let yielded = history.yield_radius > 0.0;
    if (yielded && eta < history.eta_max) {
        // Unloading / reloading on the flattened radius, eqs. 2.21-2.24, through (eta_max, F_max).
        let r_p = unloading_radius(r_star, history.plastic_force, history.plastic_radius, e_star, surface_energy);
        let shift = history.eta_max - jkr_overlap(history.plastic_radius, e_star, r_p, surface_energy);
        let pull_off = pull_off_force(surface_energy, r_p);
        let unloading = jkr_normal(eta - shift, history.contact_radius, e_star, r_p, surface_energy);
        var next = history;
        next.contact_radius = unloading.normal.contact_radius;
        if (!unloading.open) {
            // The flattened surfaces are apart while the spheres overlap: keep the history.
            next.contact_radius = 0.0;
            return AdhesiveNormal(eta > 0.0, NormalContact(0.0, 0.0), pull_off, next);
        }
        return AdhesiveNormal(true, unloading.normal, pull_off, next);
    }
    // Elastic JKR (eqs. 2.15-2.17), or plastic loading at the elastic contact radius.
    let elastic = jkr_normal(eta, history.contact_radius, e_star, r_star, surface_energy);
    let a = elastic.normal.contact_radius;
    let pull_off = pull_off_force(surface_energy, r_star);
    var next = history;
    next.eta_max = max(history.eta_max, eta);
    next.contact_radius = a;
    if (!MODEL_PLASTIC || !plastic || !elastic.open) {
        return AdhesiveNormal(elastic.open, elastic.normal, pull_off, next);
    }
    if (!yielded && jkr_central_pressure(a, e_star, r_star, surface_energy) < yield_pressure) {
        return AdhesiveNormal(true, elastic.normal, pull_off, next);
    }
    // Eq. 2.20 with k_n^p of eq. 2.19, from the last largest load, or from the yield point b
    // (whose radius is solved once and kept).
    var a_y = history.yield_radius;
    if (!yielded) {
        a_y = yield_radius(e_star, r_star, surface_energy, yield_pressure);
    }
    let k_p = plastic_stiffness(a, a_y, e_star, r_star, surface_energy, yield_pressure);
    var force: f32;
    if (yielded) {
        force = history.plastic_force + k_p * (eta - history.eta_max);
    } else {
        force = jkr_force(a_y, e_star, r_star, surface_energy) + k_p * (eta - jkr_overlap(a_y, e_star, r_star, surface_energy));
    }
    next.plastic_force = force;
    next.plastic_radius = a;
    next.yield_radius = a_y;
    return AdhesiveNormal(true, NormalContact(force, a), pull_off, next);
}

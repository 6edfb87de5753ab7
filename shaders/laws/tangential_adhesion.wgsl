// Tangential contact of adhesive spheres: Savkoor-Briggs peeling with the smooth
// peeling-to-sliding transition of Thornton & Yin (1991), eqs. 2.25-2.31.
// Mirror of src/laws/tangential_adhesion.rs: same names, same order.

fn peeling_force(normal_force: f32, pull_off: f32, e_star: f32, g_star: f32) -> f32 {
    return 4.0 * sqrt(max(normal_force * pull_off + pull_off * pull_off, 0.0) * g_star / e_star);
}

fn effective_hertz_force_with_tangential(normal_force: f32, pull_off: f32, f_t: f32, e_star: f32, g_star: f32) -> f32 {
    let root = 4.0 * normal_force * pull_off + 4.0 * pull_off * pull_off - f_t * f_t * e_star / (4.0 * g_star);
    return normal_force + 2.0 * pull_off + sqrt(max(root, 0.0));
}

fn scaled_radius(a: f32, f_1: f32, f_1_normal: f32) -> f32 {
    if (f_1_normal <= 0.0) {
        return 0.0;
    }
    return a * pow(max(f_1, 0.0) / f_1_normal, 1.0 / 3.0);
}

fn adhesive_sliding_limit(mu: f32, normal_force: f32, pull_off: f32, f_1: f32) -> f32 {
    if (normal_force >= -0.3 * pull_off) {
        return max(mu * (normal_force + 2.0 * pull_off), 0.0); // eq. 2.29
    }
    let s = max(1.0 - (f_1 - normal_force) / (3.0 * f_1), 0.0);
    return mu * f_1 * s * sqrt(s);
}

struct AdhesiveTangential {
    state: TangentialState,
    peeled: bool,          // peeling has completed (stays so for the rest of the contact)
    contact_radius: f32,   // with the tangential force's effect [m]
}

fn thornton_yin_tangential(state: TangentialState, peeled: bool, slip: vec3<f32>, normal: NormalContact, pull_off: f32, pair: PairParams) -> AdhesiveTangential {
    let a = normal.contact_radius;
    let normal_force = normal.force;
    let mu = pair.mu;
    let e_star = pair.e_star;
    let g_star = pair.g_star;
    let f_t = length(state.force);
    let peel = peeling_force(normal_force, pull_off, e_star, g_star);
    let f_1_normal = effective_hertz_force_with_tangential(normal_force, pull_off, 0.0, e_star, g_star);
    let limit = adhesive_sliding_limit(mu, normal_force, pull_off, f_1_normal);
    if (peeled || f_t >= peel) {
        // Peeled: micro-slip and sliding on the radius of eq. 2.26.
        let f_1 = normal_force + 2.0 * pull_off;
        let a_peeled = scaled_radius(a, f_1, f_1_normal);
        let next = walton_braun_tangential(state, slip, limit, 8.0 * g_star * a_peeled);
        return AdhesiveTangential(next, true, a_peeled);
    }
    // Peeling: no slip, the spot shrinks with F_t (eqs. 2.16-2.17, 2.27 with theta = 1).
    let f_1 = effective_hertz_force_with_tangential(normal_force, pull_off, f_t, e_star, g_star);
    let a_t = scaled_radius(a, f_1, f_1_normal);
    var force = state.force - slip * (8.0 * g_star * a_t);
    let now_peeled = length(force) >= peel;
    if (now_peeled && length(force) > limit) {
        force = force * (limit / length(force)); // F_n < F*: the force drops to the sliding limit
    }
    return AdhesiveTangential(TangentialState(force, 0.0, true), now_peeled, a_t);
}

// Adhesive elastic normal contact: JKR as used by Thornton & Ning (1998), eqs. 2.14-2.17 with
// F_t = 0. Mirror of src/laws/adhesion.rs: same names, same order.

const JKR_ITERATIONS: u32 = 12u;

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

struct AdhesiveNormal {
    open: bool,
    normal: NormalContact,
}

fn jkr_normal(eta: f32, previous_radius: f32, e_star: f32, r_star: f32, surface_energy: f32) -> AdhesiveNormal {
    let a_break = jkr_break_radius(e_star, r_star, surface_energy);
    let established = previous_radius > 0.0;
    if ((!established && eta < 0.0) || (established && eta < jkr_overlap(a_break, e_star, r_star, surface_energy))) {
        return AdhesiveNormal(false, NormalContact(0.0, 0.0));
    }
    var floor_radius = a_break;
    if (eta >= 0.0) {
        floor_radius = max(jkr_touch_radius(e_star, r_star, surface_energy), sqrt(r_star * eta));
    }
    var a = max(previous_radius, floor_radius);
    for (var k = 0u; k < JKR_ITERATIONS; k = k + 1u) {
        let g = jkr_overlap(a, e_star, r_star, surface_energy) - eta;
        let slope = 2.0 * a / r_star - sqrt(PI * surface_energy / (e_star * a));
        a = max(a - g / max(slope, 1e-30), a_break);
    }
    return AdhesiveNormal(true, NormalContact(jkr_force(a, e_star, r_star, surface_energy), a));
}

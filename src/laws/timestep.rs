//! Time-step estimates from the contact laws, and the limits a scene's time step is checked
//! against (over its pair table).

use crate::materials::{effective_mass, effective_radius, PairTable};

/// Duration of an elastic Hertz impact of two spheres at relative speed `speed`:
/// t_c = 2.868 (m*² / (R* E*² v))^{1/5} (Johnson, Contact Mechanics, §11.4) [s].
pub fn hertz_contact_time(m_star: f64, r_star: f64, e_star: f64, speed: f64) -> f64 {
    2.868 * (m_star * m_star / (r_star * e_star * e_star * speed)).powf(0.2)
}

/// Maximum overlap of the same impact: η_max = (15 m* v² / (16 E* √R*))^{2/5} [m].
pub fn hertz_max_overlap(m_star: f64, r_star: f64, e_star: f64, speed: f64) -> f64 {
    (15.0 * m_star * speed * speed / (16.0 * e_star * r_star.sqrt())).powf(0.4)
}

/// Largest dt·ΣHc/C of any particle before a heated run is stopped (eq. 2.35 asks for ≪ 1;
/// explicit conduction turns unstable at 1, and errs by about the ratio itself).
pub const THERMAL_RATIO_LIMIT: f64 = 0.2;

/// Steps that must resolve the adhesive neck, from touch to break, at the characteristic speed.
pub const NECK_STEPS: f64 = 5.0;

/// Contacts assumed around one particle for the thermal time-step estimate (dense packing).
pub const THERMAL_COORDINATION: f64 = 12.0;

/// Shortest Hertz contact time over every pair of body types that can touch, at speed `v` [s].
pub fn shortest_contact_time(table: &PairTable, v: f64) -> f64 {
    table
        .contact_kinds()
        .map(|(pair, r_star, m_star)| hertz_contact_time(m_star, r_star, pair.e_star, v))
        .fold(f64::INFINITY, f64::min)
}

/// The largest step resolving every adhesive pair's neck, from touch to break
/// (|δ_f| = 3 (πΓ/4E*)^{2/3} R*^{1/3}), in `NECK_STEPS` steps [s]; `None` without adhesion.
///
/// The neck is crossed at the speed `v`, or, when slower, at [`neck_speed`]: a pair separating
/// faster carries more energy than the neck's whole work, so a coarsely stepped neck moves its
/// outcome by less than that work's share of the energy. (At `v` alone, a weakly adhesive
/// pair hit hard — aids of Γ ≈ 5 mJ/m² falling a few centimetres — would ask for 10⁻⁸ s.)
pub fn neck_dt_limit(table: &PairTable, v: f64) -> Option<f64> {
    table
        .contact_kinds()
        .filter(|(pair, _, _)| pair.surface_energy > 0.0)
        .map(|(pair, r_star, m_star)| {
            let neck = break_overlap_depth(pair.surface_energy, pair.e_star, r_star);
            let speed = v.min(neck_speed(pair.surface_energy, pair.e_star, r_star, m_star));
            neck / (NECK_STEPS * speed)
        })
        .reduce(f64::min)
}

/// |δ_f| = 3 (πΓ/4E*)^{2/3} R*^{1/3}: the depth of the JKR neck from touch to break [m].
pub fn break_overlap_depth(surface_energy: f64, e_star: f64, r_star: f64) -> f64 {
    3.0 * (std::f64::consts::PI * surface_energy / (4.0 * e_star)).powf(2.0 / 3.0) * r_star.cbrt()
}

/// The separation speed whose kinetic energy equals the neck's work, ½ m* v² = F_c |δ_f|
/// (F_c the JKR pull-off force; the work is of that order) [m/s].
pub fn neck_speed(surface_energy: f64, e_star: f64, r_star: f64, m_star: f64) -> f64 {
    let work = super::adhesion::pull_off_force(surface_energy, r_star)
        * break_overlap_depth(surface_energy, e_star, r_star);
    (2.0 * work / m_star).sqrt()
}

/// Largest dt with dt·ΣHc/C ≤ `THERMAL_RATIO_LIMIT` (the run-time guard's ratio, eq. 2.35) when
/// a particle has `THERMAL_COORDINATION` contacts as deep as a Hertz impact at speed `v` with
/// its stiffest, best-conducting partner (walls by Hc_WP/Hc_PP) [s]; infinite when nothing
/// conducts.
pub fn thermal_dt_limit(table: &PairTable, v: f64) -> f64 {
    let mut limit = f64::INFINITY;
    for s in (0..table.wall()).filter(|&s| table.present(s)) {
        let body = table.body(s);
        let capacity = body.heat_capacity.unwrap_or(f64::INFINITY);
        for o in (0..table.len()).filter(|&o| {
            if o < table.wall() {
                table.present(o)
            } else {
                table.has_walls()
            }
        }) {
            let pair = table.pair(s, o);
            let other = table.body(o);
            let r_star = effective_radius(body.radius, other.radius);
            let m_star = effective_mass(body.mass, other.mass);
            let a = (r_star * hertz_max_overlap(m_star, r_star, pair.e_star, v)).sqrt();
            let hc = super::contact::contact_conductance(pair, a);
            if hc > 0.0 {
                limit = limit.min(THERMAL_RATIO_LIMIT * capacity / (THERMAL_COORDINATION * hc));
            }
        }
        for k in 0..table.n_planes() {
            let pair = table.plane_pair(s, k);
            let a =
                (body.radius * hertz_max_overlap(body.mass, body.radius, pair.e_star, v)).sqrt();
            let hc = super::contact::contact_conductance(pair, a);
            if hc > 0.0 {
                limit = limit.min(THERMAL_RATIO_LIMIT * capacity / (THERMAL_COORDINATION * hc));
            }
        }
    }
    limit
}

/// The smallest overlap a scene must resolve [m]: over every pair of body types that can
/// touch, the Hertz overlap of an impact at speed `v`. (An adhesive neck's depth is not
/// counted: a vanishing surface energy has a vanishing neck that no force depends on.)
pub fn smallest_overlap_scale(table: &PairTable, v: f64) -> f64 {
    table
        .contact_kinds()
        .map(|(pair, r_star, m_star)| hertz_max_overlap(m_star, r_star, pair.e_star, v))
        .fold(f64::INFINITY, f64::min)
}

/// The spacing of f32 numbers near the largest contact distance 2 r_max [m]: the GPU's overlaps
/// carry a constant bias of this order (the f32 radii and (r_i + r_j)²), while their change from
/// step to step is resolved far finer (`pair_separation` in `common.wgsl`).
pub fn overlap_resolution(largest_radius: f64) -> f64 {
    2.0 * largest_radius * f64::from(f32::EPSILON)
}

/// The finest overlap scale a scene may have: it must span at least this many of the f32
/// spacings of the overlap.
pub const OVERLAP_SCALE_RESOLUTION: f64 = 100.0;

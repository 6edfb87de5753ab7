//! Adhesive elastic–plastic normal contact after Thornton & Ning (1998), eqs. 2.14–2.24.
//!
//! Elastic loading follows JKR: F(a) = 4E*a³/(3R) − 4√(πΓE*a³), δ(a) = a²/R − 2√(πΓa/E*),
//! pull-off F_c = 3πΓR (the force and overlap eliminate F_1 of eqs. 2.15–2.17 with F_t = 0).
//! Surfaces snap together at δ = 0 (F = −8/9 F_c), the neck stretches to negative overlap and
//! breaks where dδ/da = 0 (F = −5/9 F_c, point f of Fig. 3).
//!
//! Past the yield radius a_y (eq. 2.18) the force grows incrementally with the plastic stiffness
//! of eq. 2.19 (eq. 2.20) while the contact radius stays the elastic one at the same overlap
//! (point c of Fig. 3). Unloading and reloading below the largest overlap are elastic JKR on the
//! flattened radius R*p of eq. 2.21, with pull-off F_cU = 3πΓR*p, shifted in overlap so that
//! the curve passes through the largest load (eqs. 2.22–2.24 in closed form). The neck then
//! breaks at −5/9 F_cU.
//!
//! Two readings of the reference text, both checked by tests:
//! * eq. 2.18 prints the adhesive term as √(2ΓE*/(πa)); with F_c = 3πΓR (Γ the surface energy
//!   of one surface, work of adhesion 2Γ) JKR's central pressure is 2E*a/(πR) − √(4ΓE*/(πa))
//!   (Johnson, Contact Mechanics §5.5). Only this form makes the plastic stiffness of eq. 2.19
//!   equal the elastic stiffness of eq. 2.15 at yield (point b of Fig. 3 has no kink).
//! * F_1 in eq. 2.19 is the effective Hertz force of the current contact radius, eq. 2.16.
//!
//! As Γ → 0 the law becomes `thornton_normal` exactly: k_p → πR*p_y, and eq. 2.21 becomes
//! R*p = R* F_e/F_max with F_e the Hertz force at η_max, which is eq. 2.9.
//! The normal force–overlap relation is that of F_t = 0; the tangential force shrinks the
//! contact spot through eq. 2.17 (see `tangential_adhesion`).
//!
//! Mirrored by `shaders/laws/adhesion.wgsl`: same names, same order.

use super::normal::{NormalContact, NormalHistory};

/// Newton iterations solving δ(a) = δ for the contact radius at most (quadratic convergence;
/// the previous step's radius is within a few per cent).
pub const JKR_ITERATIONS: u32 = 12;
/// The relative step below which the contact radius's Newton iteration stops: quadratic
/// convergence leaves an error of order its square, 1e-12 (below f32's spacing, and the f64
/// reference's to ~1e-12). Most steps stop after one or two iterations from last step's radius
/// (the GPU's d40adhesion drum 10 % faster than with all twelve).
pub const JKR_TOLERANCE: f64 = 1e-6;

/// Newton iterations for the yield radius of eq. 2.18 (from a lower bound, monotone).
pub const YIELD_ITERATIONS: u32 = 24;

/// Pull-off force F_c = 3πΓR (eq. 2.14's context; F_cU with R = R*p) [N].
pub fn pull_off_force(surface_energy: f64, r_star: f64) -> f64 {
    3.0 * std::f64::consts::PI * surface_energy * r_star
}

/// JKR force at contact radius `a` on curvature radius `r_star` [N].
pub fn jkr_force(a: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    4.0 * e_star * a * a * a / (3.0 * r_star)
        - 4.0 * (std::f64::consts::PI * surface_energy * e_star * a * a * a).sqrt()
}

/// JKR overlap at contact radius `a` [m].
pub fn jkr_overlap(a: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    a * a / r_star - 2.0 * (std::f64::consts::PI * surface_energy * a / e_star).sqrt()
}

/// Contact radius where the neck breaks, dδ/da = 0: a³ = πΓR²/(4E*) [m].
pub fn jkr_break_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (std::f64::consts::PI * surface_energy * r_star * r_star / (4.0 * e_star)).cbrt()
}

/// Contact radius at first touch, δ = 0: a³ = 4πΓR²/E* [m].
pub fn jkr_touch_radius(e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    (4.0 * std::f64::consts::PI * surface_energy * r_star * r_star / e_star).cbrt()
}

/// The elastic JKR contact at overlap `eta` on curvature `r_star`, given the radius the contact
/// had last step (`0` when the surfaces have not touched yet). `None` when there is no contact:
/// not yet touching, or the neck has broken (the caller drops the history; a contact that
/// re-forms starts fresh).
pub fn jkr_normal(
    eta: f64,
    previous_radius: f64,
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
) -> Option<NormalContact> {
    let a_break = jkr_break_radius(e_star, r_star, surface_energy);
    let established = previous_radius > 0.0;
    if (!established && eta < 0.0)
        || (established && eta < jkr_overlap(a_break, e_star, r_star, surface_energy))
    {
        return None;
    }
    // δ(a) is convex and increasing for a > a_break, so Newton converges from either side;
    // start at a lower bound of the root near it: a ≥ √(Rη) (δ ≤ a²/R), a ≥ a_touch when
    // η ≥ 0, a ≥ a_break always, or last step's radius.
    let floor = if eta >= 0.0 {
        jkr_touch_radius(e_star, r_star, surface_energy).max((r_star * eta).sqrt())
    } else {
        a_break
    };
    let mut a = previous_radius.max(floor);
    for _ in 0..JKR_ITERATIONS {
        let g = jkr_overlap(a, e_star, r_star, surface_energy) - eta;
        let slope =
            2.0 * a / r_star - (std::f64::consts::PI * surface_energy / (e_star * a)).sqrt();
        let next = (a - g / slope.max(1e-30)).max(a_break);
        let done = (next - a).abs() <= JKR_TOLERANCE * a;
        a = next;
        if done {
            break;
        }
    }
    Some(NormalContact {
        force: jkr_force(a, e_star, r_star, surface_energy),
        contact_radius: a,
    })
}

/// JKR's central contact pressure at contact radius `a`, 2E*a/(πR*) − √(4ΓE*/(πa)): the left
/// side of eq. 2.18, read as explained in the module header [Pa]. Increasing in a.
pub fn jkr_central_pressure(a: f64, e_star: f64, r_star: f64, surface_energy: f64) -> f64 {
    let pi = std::f64::consts::PI;
    2.0 * e_star * a / (pi * r_star) - (4.0 * surface_energy * e_star / (pi * a)).sqrt()
}

/// Contact radius at first yield, eq. 2.18: `jkr_central_pressure(a_y) = σ_y`. The pressure is
/// increasing and concave in a, so Newton from the Hertz root (a lower bound) converges
/// monotonically [m]. Solved once per contact, when it first yields.
pub fn yield_radius(e_star: f64, r_star: f64, surface_energy: f64, yield_pressure: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut a = pi * yield_pressure * r_star / (2.0 * e_star);
    for _ in 0..YIELD_ITERATIONS {
        let g = jkr_central_pressure(a, e_star, r_star, surface_energy) - yield_pressure;
        let slope = 2.0 * e_star / (pi * r_star)
            + 0.5 * (4.0 * surface_energy * e_star / (pi * a)).sqrt() / a;
        a -= g / slope;
    }
    a
}

/// Effective Hertz force F_1 of a contact radius, eq. 2.16 inverted: 4E*a³/(3R) [N].
pub fn effective_hertz_force(a: f64, e_star: f64, r_star: f64) -> f64 {
    4.0 * e_star * a * a * a / (3.0 * r_star)
}

/// Plastic stiffness k_n^p of eq. 2.19 at contact radius `a` past the yield radius `a_y` [N/m].
pub fn plastic_stiffness(
    a: f64,
    a_y: f64,
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
    yield_pressure: f64,
) -> f64 {
    let root_f1 = effective_hertz_force(a, e_star, r_star).sqrt();
    let root_fc = pull_off_force(surface_energy, r_star).sqrt();
    (3.0 * std::f64::consts::PI * r_star * yield_pressure * root_f1 - 2.0 * e_star * a_y * root_fc)
        / (3.0 * root_f1 - root_fc)
}

/// Flattened curvature radius R*p of eq. 2.21 (F_t = 0), from the largest (plastic) force and
/// the contact radius it was reached with [m].
pub fn unloading_radius(
    r_star: f64,
    max_force: f64,
    max_radius: f64,
    e_star: f64,
    surface_energy: f64,
) -> f64 {
    let f1_max = effective_hertz_force(max_radius, e_star, r_star);
    r_star * f1_max / (max_force + (4.0 * pull_off_force(surface_energy, r_star) * f1_max).sqrt())
}

/// The adhesive normal law at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhesiveNormal {
    pub normal: NormalContact,
    /// Pull-off force of the curve in use: F_c, or F_cU after yield [N].
    pub pull_off: f64,
    pub history: NormalHistory,
}

/// Thornton & Ning (1998): the adhesive normal contact at overlap `eta`. `yield_pressure` is
/// `None` for an elastic pair. `None` when there is no contact (not touching, or broken); a
/// zero contact radius when the flattened surfaces of a yielded contact are apart while the
/// spheres still overlap.
pub fn thornton_ning_normal(
    eta: f64,
    history: &NormalHistory,
    e_star: f64,
    r_star: f64,
    surface_energy: f64,
    yield_pressure: Option<f64>,
) -> Option<AdhesiveNormal> {
    let yielded = history.yield_radius > 0.0;
    if yielded && eta < history.eta_max {
        // Unloading / reloading on the flattened radius, eqs. 2.21–2.24, through (η_max, F_max).
        let r_p = unloading_radius(
            r_star,
            history.plastic_force,
            history.plastic_radius,
            e_star,
            surface_energy,
        );
        let shift =
            history.eta_max - jkr_overlap(history.plastic_radius, e_star, r_p, surface_energy);
        let pull_off = pull_off_force(surface_energy, r_p);
        let Some(normal) = jkr_normal(
            eta - shift,
            history.contact_radius,
            e_star,
            r_p,
            surface_energy,
        ) else {
            // The neck broke (or has not re-formed) on the flattened surfaces: they are apart
            // although the undeformed spheres would overlap. The plastic history is kept while
            // they overlap, so that a return touches the flattened surface, not the sphere.
            if eta <= 0.0 {
                return None;
            }
            let apart = NormalContact {
                force: 0.0,
                contact_radius: 0.0,
            };
            return Some(AdhesiveNormal {
                normal: apart,
                pull_off,
                history: NormalHistory {
                    contact_radius: 0.0,
                    ..*history
                },
            });
        };
        let next = NormalHistory {
            contact_radius: normal.contact_radius,
            ..*history
        };
        return Some(AdhesiveNormal {
            normal,
            pull_off,
            history: next,
        });
    }
    // Elastic JKR (eqs. 2.15–2.17), or plastic loading at the elastic contact radius.
    let elastic = jkr_normal(eta, history.contact_radius, e_star, r_star, surface_energy)?;
    let a = elastic.contact_radius;
    let pull_off = pull_off_force(surface_energy, r_star);
    let mut next = NormalHistory {
        eta_max: history.eta_max.max(eta),
        contact_radius: a,
        ..*history
    };
    let Some(p_y) = yield_pressure else {
        return Some(AdhesiveNormal {
            normal: elastic,
            pull_off,
            history: next,
        });
    };
    if !yielded && jkr_central_pressure(a, e_star, r_star, surface_energy) < p_y {
        return Some(AdhesiveNormal {
            normal: elastic,
            pull_off,
            history: next,
        });
    }
    // Eq. 2.20 with k_n^p of eq. 2.19, from the last largest load, or from the yield point b
    // (whose radius is solved once and kept).
    let a_y = if yielded {
        history.yield_radius
    } else {
        yield_radius(e_star, r_star, surface_energy, p_y)
    };
    let k_p = plastic_stiffness(a, a_y, e_star, r_star, surface_energy, p_y);
    let force = if yielded {
        history.plastic_force + k_p * (eta - history.eta_max)
    } else {
        jkr_force(a_y, e_star, r_star, surface_energy)
            + k_p * (eta - jkr_overlap(a_y, e_star, r_star, surface_energy))
    };
    (next.plastic_force, next.plastic_radius, next.yield_radius) = (force, a, a_y);
    Some(AdhesiveNormal {
        normal: NormalContact {
            force,
            contact_radius: a,
        },
        pull_off,
        history: next,
    })
}

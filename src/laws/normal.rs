//! Normal contact: Hertz elastic (eqs. 2.3–2.6), then elastic–perfectly-plastic loading and
//! Hertzian unloading on the flattened radius (eqs. 2.7–2.9), after Thornton (1997).
//!
//! Mirrored by `shaders/laws/normal.wgsl`: same names, same order.
//!
//! Two corrections to the reference text, both from Thornton, J. Appl. Mech. 64 (1997) 383:
//! * eq. 2.7's plastic stiffness is printed as (2/3) F_y/η_y; Thornton continues past yield with
//!   the Hertz tangent at yield, k_p = π p_y R* = (3/2) F_y/η_y, so the force–overlap curve has
//!   no kink at yield;
//! * eq. 2.8 writes unloading as F_max − k √R̄ (η_max − η)^{3/2}; Thornton's unloading is Hertzian
//!   on the flattened radius about the residual overlap, F = (4/3) E* √R*p (η − η_p)^{3/2}, which
//!   is continuous with F_max at η_max. R*p is eq. 2.9.
//!
//! The law is a pure function of the overlap η and the largest overlap η_max reached by the
//! contact so far (its only history).

/// Normal force and contact radius of a contact at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalContact {
    /// Repulsive normal force (≥ 0) [N].
    pub force: f64,
    /// Contact radius a [m].
    pub contact_radius: f64,
}

/// History of a contact's normal law. The non-adhesive law reads only `eta_max`; the adhesive
/// law (`adhesion.rs`) all of it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalHistory {
    /// Largest overlap reached [m].
    pub eta_max: f64,
    /// Adhesive: the contact radius of the last step [m]; 0 before first touch (or while the
    /// flattened surfaces of a yielded contact are apart).
    pub contact_radius: f64,
    /// Adhesive, once yielded: the force at the largest overlap [N].
    pub plastic_force: f64,
    /// Adhesive, once yielded: the contact radius at the largest overlap [m].
    pub plastic_radius: f64,
    /// Adhesive, once yielded: the yield radius a_y of eq. 2.18 [m]; 0 while elastic.
    pub yield_radius: f64,
}

/// Overlap at first yield: the Hertz peak pressure 2E*a/(πR*) reaches p_y (eq. 2.18, Γ = 0).
pub fn yield_overlap(e_star: f64, r_star: f64, yield_pressure: f64) -> f64 {
    let a_y = std::f64::consts::PI * yield_pressure * r_star / (2.0 * e_star);
    a_y * a_y / r_star
}

/// Hertz stiffness k_n^e = (4/3) E* √R* (eq. 2.4) [N/m^1.5].
pub fn hertz_stiffness(e_star: f64, r_star: f64) -> f64 {
    4.0 / 3.0 * e_star * r_star.sqrt()
}

/// Evaluates the normal law at overlap `eta` given the contact's largest overlap `eta_max`
/// (already updated to include `eta`). `yield_pressure` is `None` for an elastic pair.
pub fn thornton_normal(
    eta: f64,
    eta_max: f64,
    e_star: f64,
    r_star: f64,
    yield_pressure: Option<f64>,
) -> NormalContact {
    let zero = NormalContact {
        force: 0.0,
        contact_radius: 0.0,
    };
    if eta <= 0.0 {
        return zero;
    }
    let k_e = hertz_stiffness(e_star, r_star);
    let elastic = NormalContact {
        force: k_e * eta * eta.sqrt(),
        contact_radius: (r_star * eta).sqrt(),
    }; // eq. 2.3
    let Some(p_y) = yield_pressure else {
        return elastic;
    };
    let eta_y = yield_overlap(e_star, r_star, p_y);
    if eta_max <= eta_y {
        return elastic;
    }
    let f_y = k_e * eta_y * eta_y.sqrt();
    let k_p = std::f64::consts::PI * p_y * r_star; // Thornton (1997); see the module header.
    if eta >= eta_max {
        // Plastic loading, eq. 2.7.
        return NormalContact {
            force: f_y + k_p * (eta - eta_y),
            contact_radius: (r_star * eta).sqrt(),
        };
    }
    // Unloading / reloading below η_max on the flattened radius, eqs. 2.8–2.9.
    let f_max = f_y + k_p * (eta_max - eta_y);
    let ratio = (2.0 * f_max + f_y) / (3.0 * f_y);
    let r_p = r_star * (f_y / f_max) * ratio * ratio.sqrt();
    let k_u = 4.0 / 3.0 * e_star * r_p.sqrt();
    let eta_p = eta_max - (f_max / k_u).powf(2.0 / 3.0);
    let s = eta - eta_p;
    if s <= 0.0 {
        return zero;
    }
    NormalContact {
        force: k_u * s * s.sqrt(),
        contact_radius: (r_p * s).sqrt(),
    }
}

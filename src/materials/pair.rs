//! The constants of a contact between two materials, and the mixing rules that give them.

use super::Material;

/// Run-constant parameters of a contact between two body types, in f64 (the CPU reference
/// reads them as they are; the GPU rounds them once into `PairParams`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pair {
    /// Effective Young's modulus E*, eq. 2.5 [Pa].
    pub e_star: f64,
    /// Effective shear modulus G* (Mindlin) [Pa].
    pub g_star: f64,
    /// Coulomb friction coefficient μ (the smaller of the two materials') [-].
    pub mu: f64,
    /// Limiting contact pressure p_y (the softer material's σ_y) [Pa]; `None` when either
    /// material is elastic.
    pub yield_pressure: Option<f64>,
    /// Normal damping coefficient c_0 E*/(1-ν²) of eq. 2.32 [Pa s]; the damping force is this
    /// times 2a (a = contact radius) times the normal approach speed.
    pub damping: f64,
    /// Contact conductance per unit contact radius, Hc / a = 2 k_s (eq. 2.33) [W/(m K)], with
    /// the wall rule of the table applied; 0 without heat or for insulated walls.
    pub conductance: f64,
    /// Surface energy Γ of the pair [J/m²] (see [`combined_surface_energy`] and the wall rule
    /// of the table); 0 = no adhesion.
    pub surface_energy: f64,
}

/// E* of eq. 2.5: 1/E* = (1−ν1²)/E1 + (1−ν2²)/E2 [Pa].
pub fn effective_modulus(a: &Material, b: &Material) -> f64 {
    1.0 / ((1.0 - a.poisson * a.poisson) / a.young + (1.0 - b.poisson * b.poisson) / b.young)
}

/// G* of Mindlin's tangential stiffness: 1/G* = (2−ν1)/G1 + (2−ν2)/G2, G = E/(2(1+ν)) [Pa].
pub fn effective_shear_modulus(a: &Material, b: &Material) -> f64 {
    let shear = |m: &Material| m.young / (2.0 * (1.0 + m.poisson));
    1.0 / ((2.0 - a.poisson) / shear(a) + (2.0 - b.poisson) / shear(b))
}

/// R* of eq. 2.6: R1 R2 / (R1 + R2) [m].
pub fn effective_radius(r1: f64, r2: f64) -> f64 {
    r1 * r2 / (r1 + r2)
}

/// m* = m1 m2 / (m1 + m2) [kg]; an immovable body (infinite mass) leaves the other's mass.
pub fn effective_mass(m1: f64, m2: f64) -> f64 {
    match (m1.is_finite(), m2.is_finite()) {
        (true, true) => m1 * m2 / (m1 + m2),
        (true, false) => m1,
        (false, _) => m2,
    }
}

/// Γ_12 = √(Γ_1 Γ_2), the combining rule of the reference for two particle surfaces [J/m²].
pub fn combined_surface_energy(a: f64, b: f64) -> f64 {
    (a * b).sqrt()
}

/// Hc / a = 2 k_s of eq. 2.33 with k_s the series (harmonic) mean 2 k1 k2 / (k1 + k2)
/// [W/(m K)]; 0 when either material does not conduct.
pub fn series_conductance(a: &Material, b: &Material) -> f64 {
    match (a.conductivity, b.conductivity) {
        (Some(ka), Some(kb)) => 2.0 * 2.0 * ka * kb / (ka + kb),
        _ => 0.0,
    }
}

impl Pair {
    /// The constants of two particle materials in contact (the wall rules are the table's).
    pub fn between(a: &Material, b: &Material) -> Self {
        let e_star = effective_modulus(a, b);
        let nu = 0.5 * (a.poisson + b.poisson);
        let c0 = 0.5 * (a.damping + b.damping);
        Pair {
            e_star,
            g_star: effective_shear_modulus(a, b),
            mu: a.friction.min(b.friction),
            yield_pressure: match (a.yield_stress, b.yield_stress) {
                (Some(ya), Some(yb)) => Some(ya.min(yb)),
                _ => None,
            },
            damping: c0 * e_star / (1.0 - nu * nu),
            conductance: series_conductance(a, b),
            surface_energy: combined_surface_energy(a.surface_energy, b.surface_energy),
        }
    }
}

//! Pair constants of a contact, built once per species pair from the two materials.
//!
//! Mirrored in `shaders/common.wgsl` as `PairParams` (same field names, same order);
//! `tests/shader_layout.rs` checks the layout against naga's reflection.

use bytemuck::{Pod, Zeroable};

use crate::scene::Material;

/// Run-constant parameters of a contact between two species (or a species and the wall).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct PairParams {
    /// Effective Young's modulus E*, eq. 2.5 [Pa].
    pub e_star: f32,
    /// Effective shear modulus G*, 1/G* = (2-ν1)/G1 + (2-ν2)/G2 (Mindlin) [Pa].
    pub g_star: f32,
    /// Coulomb friction coefficient μ (the smaller of the two materials') [-].
    pub mu: f32,
    /// Limiting contact pressure p_y, eqs. 2.18 with Γ = 0 (the softer material's σ_y) [Pa].
    /// Only read when `plastic == 1`.
    pub yield_pressure: f32,
    /// 1 when the pair yields (both materials give σ_y), 0 when it stays elastic.
    pub plastic: u32,
    /// Normal damping coefficient c_0 E*/(1-ν²) of eq. 2.32 [Pa s]; the damping force is
    /// this times 2a (a = contact radius) times the normal approach speed.
    pub damping: f32,
    /// Contact conductance per unit contact radius, Hc / a = 2 k_s (eq. 2.33) [W/(m K)], with
    /// k_s the series (harmonic) mean of the two conductivities, times Hc_WP/Hc_PP for a wall
    /// pair; 0 without heat or for insulated walls.
    pub conductance: f32,
    /// Surface energy Γ of the pair [J/m²], Γ_12 = √(Γ_1 Γ_2) (a wall pair takes the wall's);
    /// 0 = no adhesion.
    pub surface_energy: f32,
}

impl PairParams {
    /// Combines two materials into the constants of their contact.
    pub fn from_materials(a: &Material, b: &Material) -> Self {
        let e_star = 1.0
            / ((1.0 - a.poisson * a.poisson) / a.young + (1.0 - b.poisson * b.poisson) / b.young);
        let shear = |m: &Material| m.young / (2.0 * (1.0 + m.poisson));
        let g_star = 1.0 / ((2.0 - a.poisson) / shear(a) + (2.0 - b.poisson) / shear(b));
        let (plastic, yield_pressure) = match (a.yield_stress, b.yield_stress) {
            (Some(ya), Some(yb)) => (1, ya.min(yb)),
            _ => (0, 0.0),
        };
        let nu = 0.5 * (a.poisson + b.poisson);
        let c0 = 0.5 * (a.damping + b.damping);
        PairParams {
            e_star: e_star as f32,
            g_star: g_star as f32,
            mu: a.friction.min(b.friction) as f32,
            yield_pressure: yield_pressure as f32,
            plastic,
            damping: (c0 * e_star / (1.0 - nu * nu)) as f32,
            conductance: match (a.conductivity, b.conductivity) {
                (Some(ka), Some(kb)) => (2.0 * 2.0 * ka * kb / (ka + kb)) as f32,
                _ => 0.0,
            },
            surface_energy: (a.surface_energy * b.surface_energy).sqrt() as f32,
        }
    }
}

//! Materials and the constants of their contacts: the one home of the pair algebra.
//!
//! A [`Material`] holds what a scenario file gives; [`Pair`] holds the f64 constants a contact
//! law reads (E*, G*, μ, p_y, damping, conductance, Γ), each from its mixing rule in
//! [`pair`]; a [`PairTable`] holds one [`Pair`] per pair of faces (a face per body type —
//! species, and the wall last — and a second for each Janus species), with the wall rules
//! applied. The CPU reference reads the table as it is; the GPU's
//! `PairParams` converts from it. This module imports nothing else of kiln.

mod pair;
mod table;

pub use pair::{
    combined_surface_energy, effective_mass, effective_modulus, effective_radius,
    effective_shear_modulus, series_conductance, Pair,
};
pub use table::{BodyType, Conduction, Face, FaceSurface, JanusFaces, PairTable};

/// Mechanical and thermal properties of one material, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Young's modulus E [Pa].
    pub young: f64,
    /// Poisson ratio ν [-].
    pub poisson: f64,
    /// Density ρ [kg/m³].
    pub density: f64,
    /// Friction coefficient μ [-].
    pub friction: f64,
    /// Limiting contact pressure σ_y [Pa]; `None` = elastic.
    pub yield_stress: Option<f64>,
    /// Contact damping constant c_0 of eq. 2.32 [s].
    pub damping: f64,
    /// Surface energy Γ [J/m²]; 0 = no adhesion.
    pub surface_energy: f64,
    /// Thermal conductivity k_s [W/(m K)] and specific heat c [J/(kg K)]; both given, and
    /// positive, for every material of a heated scene.
    pub conductivity: Option<f64>,
    pub heat_capacity: Option<f64>,
}

/// Mass of a sphere, ρ (4/3) π r³ [kg].
pub fn sphere_mass(density: f64, radius: f64) -> f64 {
    density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// Moment of inertia of a solid sphere about a diameter, (2/5) m r² [kg m²].
pub fn sphere_moment_of_inertia(mass: f64, radius: f64) -> f64 {
    0.4 * mass * radius * radius
}

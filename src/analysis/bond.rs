//! Van der Waals granular Bond numbers (eq. 3.1) and the mixing/segregation prediction they
//! give for a binary system (eqs. 3.2–3.5): the asymptotic state is mixed when the unlike pair
//! binds strongest (both ratios below one), segregated otherwise.

use crate::materials::{effective_radius, PairTable};
use crate::scene::Scene;

/// Bo_vdw,ij = 2πΓ_ij R* / ((4/3)π g (R³ρ)_min), eq. 3.1: the adhesive force over the weight of
/// the lighter particle (an immovable wall counts as infinitely heavy).
pub fn bond_number(
    surface_energy: f64,
    r_i: f64,
    rho_i: f64,
    r_j: f64,
    rho_j: f64,
    gravity: f64,
) -> f64 {
    let r_star = effective_radius(r_i, r_j);
    let lighter = (r_i.powi(3) * rho_i).min(r_j.powi(3) * rho_j);
    2.0 * std::f64::consts::PI * surface_energy * r_star
        / (4.0 / 3.0 * std::f64::consts::PI * gravity * lighter)
}

/// The Bond numbers of a binary system and what they predict (eqs. 3.2–3.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BinaryBond {
    pub bo_11: f64,
    pub bo_22: f64,
    pub bo_12: f64,
    /// ℜ1 = Bo11/Bo12, eq. 3.2.
    pub ratio_1: f64,
    /// ℜ2 = Bo22/Bo12, eq. 3.3.
    pub ratio_2: f64,
}

impl BinaryBond {
    /// Predicted asymptotic state: mixed when both ratios are below one.
    pub fn predicts_mixing(&self) -> bool {
        self.ratio_1 < 1.0 && self.ratio_2 < 1.0
    }
}

/// Eqs. 3.4–3.5: the ratios from the density ratio α = ρ1/ρ2, size ratio β = R1/R2 and surface
/// energy ratio φ = √(Γ11/Γ22), with the combining rule Γ12² = Γ11Γ22.
pub fn binary_ratios(alpha: f64, beta: f64, phi: f64) -> (f64, f64) {
    let mass_ratio = alpha * beta.powi(3); // (R1³ρ1)/(R2³ρ2)
    let lighter = mass_ratio.min(1.0);
    (
        phi * (beta + 1.0) / 2.0 * lighter / mass_ratio,
        (beta + 1.0) / (2.0 * beta) * lighter / phi,
    )
}

/// Eq. 3.1 over a pair of body types of the table: Γ of the pair (its mixing or wall rule),
/// R* of the two radii, and the lighter particle's mass (the wall is immovable).
pub fn table_bond_number(table: &PairTable, a: usize, b: usize, gravity: f64) -> f64 {
    face_bond_number(table, (a, a), (b, b), gravity)
}

/// [`table_bond_number`] between face `fa` of body type `a` and face `fb` of `b`, given as
/// (body type, face): a Janus species' face B has its own Γ.
pub fn face_bond_number(
    table: &PairTable,
    (a, fa): (usize, usize),
    (b, fb): (usize, usize),
    gravity: f64,
) -> f64 {
    let (ba, bb) = (table.body(a), table.body(b));
    let r_star = effective_radius(ba.radius, bb.radius);
    2.0 * std::f64::consts::PI * table.face_pair(fa, fb).surface_energy * r_star
        / (gravity * ba.mass.min(bb.mass))
}

/// Bond numbers of every species pair of an adhesive scene, and of each species with the
/// wall (wall particles of the largest species' size): `(label, Bo)`, a Janus species once
/// per face (`janus.A`). Empty when nothing adheres.
pub fn scene_bond_numbers(scene: &Scene) -> Vec<(String, f64)> {
    let g = scene.gravity.length();
    let table = &scene.pairs;
    let name = |b: usize| scene.species.get(b).map_or("wall", |s| s.name.as_str());
    let face_name = |b: usize, f: usize| {
        if !table.is_janus(b) {
            name(b).to_owned()
        } else if f == b {
            format!("{}.A", name(b))
        } else {
            format!("{}.B", name(b))
        }
    };
    let mut out = Vec::new();
    for (a, b) in table.contact_pairs() {
        for fa in table.faces_of(a) {
            for fb in table.faces_of(b) {
                if a == b && fb < fa {
                    continue; // A-B and B-A of one species are the same pair
                }
                let bo = face_bond_number(table, (a, fa), (b, fb), g);
                if bo > 0.0 {
                    out.push((format!("{}-{}", face_name(a, fa), face_name(b, fb)), bo));
                }
            }
        }
    }
    out
}

/// The binary prediction of a scene with exactly two species, species 0 as "1".
pub fn scene_binary_bond(scene: &Scene) -> Option<BinaryBond> {
    if scene.species.len() != 2 {
        return None;
    }
    let g = scene.gravity.length();
    let bo = |a, b| table_bond_number(&scene.pairs, a, b, g);
    let (bo_11, bo_22, bo_12) = (bo(0, 0), bo(1, 1), bo(0, 1));
    (bo_12 > 0.0).then(|| BinaryBond {
        bo_11,
        bo_22,
        bo_12,
        ratio_1: bo_11 / bo_12,
        ratio_2: bo_22 / bo_12,
    })
}

/// Chapter 3's tumbler cases (Tables 1–2) as (label, α, β, φ): the points of Fig. 13 the text
/// names (β and α from the text, φ from the printed ℜ1; `tests/janus_bond.rs` checks them
/// against the printed numbers).
pub const MIXING_CASES: [(&str, f64, f64, f64); 9] = [
    ("a", 1.00, 0.5, 1.0),
    ("b", 1.00, 0.75, 0.85),
    ("c", 1.00, 0.5, 2.0),
    ("d", 1.92, 0.5, 1.0),
    ("e", 1.92, 0.75, 2.0),
    ("f", 1.92, 0.75, 0.5),
    ("g", 0.52, 0.5, 1.0),
    ("h", 0.52, 0.85, 2.0),
    ("i", 0.52, 0.85, 0.75),
];

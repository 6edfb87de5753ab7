//! Flow aids (chapter 5): the granular Bond numbers of a host powder (1) conditioned by aid
//! particles (a) (Table 6), and the design ratios ℜ1, ℜ2 (eq. 5.3: the aids mix with the host)
//! and ℜ3 (eqs. 5.1–5.2: a bridge through an aid is weaker than the host's own bond).
//!
//! In the ratios α = ρa/ρ1, β = Ra/R1, φ = √(Γaa/Γ11) (the reference's definitions in 5.1.2),
//! with Γ1a = √(Γ11 Γaa) and F_vdw ∝ Γ R* (eq. 3.1). Relative to Bo11:
//! * Bo_aa/Bo11 = φ² / (α β²)  (force φ² β, weight α β³);
//! * Bo_1a/Bo11 = φ · 2β/(1+β) / min(1, α β³)  (Table 6 divides by min(W1, W1), a misprint
//!   for min(W1, Wa): the lighter particle, as in eq. 3.1);
//! * Bo_1a1/Bo11 = φ · 2β/(1+β)  (the 1a force over the host's weight: a host particle hanging
//!   from an aid).
//!
//! Table 7 prints φ = 0.01 for aid B, but its Bo_aa = 0.09, Bo_1a = 2.49, Bo_1a1 = 0.31 and
//! ℜ3 = 0.03 all follow from φ = 0.05 (φ = 0.01 would give Bo_aa = 0.0037 and ℜ3 = 0.0067).

/// A host–aid system in the reference's dimensionless terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowAidSystem {
    /// Host Bond number Bo11 (eq. 3.1).
    pub bo_11: f64,
    /// ρa/ρ1.
    pub alpha: f64,
    /// Ra/R1.
    pub beta: f64,
    /// √(Γaa/Γ11).
    pub phi: f64,
}

/// The Bond numbers of Table 6 and the ratios of eqs. 5.1–5.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowAidBond {
    pub bo_11: f64,
    pub bo_aa: f64,
    pub bo_1a: f64,
    pub bo_1a1: f64,
    /// ℜ1 = Bo11/Bo1a (eq. 5.3).
    pub r1: f64,
    /// ℜ2 = Bo_aa/Bo1a (eq. 5.3).
    pub r2: f64,
    /// ℜ3 = Bo1a1/Bo11 = 2φβ/(1+β) (eqs. 5.1–5.2).
    pub r3: f64,
}

impl FlowAidBond {
    /// Eq. 5.1: the aid weakens the bonds it bridges.
    pub fn aids_flow(&self) -> bool {
        self.r3 < 1.0
    }

    /// Eq. 5.3 at mixing quality `k1`: both ratios below it (the aids mix with the host at
    /// the asymptotic state; 1 is the bare criterion, 0.5 and 0.25 stricter).
    pub fn mixes(&self, k1: f64) -> bool {
        self.r1 < k1 && self.r2 < k1
    }
}

impl FlowAidSystem {
    pub fn bond(&self) -> FlowAidBond {
        let FlowAidSystem {
            bo_11,
            alpha,
            beta,
            phi,
        } = *self;
        let bridge = phi * 2.0 * beta / (1.0 + beta);
        let lighter = (alpha * beta.powi(3)).min(1.0);
        let bo_aa = bo_11 * phi * phi / (alpha * beta * beta);
        let bo_1a = bo_11 * bridge / lighter;
        let bo_1a1 = bo_11 * bridge;
        FlowAidBond {
            bo_11,
            bo_aa,
            bo_1a,
            bo_1a1,
            r1: bo_11 / bo_1a,
            r2: bo_aa / bo_1a,
            r3: bo_1a1 / bo_11,
        }
    }
}

/// ℜ3 of eq. 5.2 from β and φ alone.
pub fn r3(beta: f64, phi: f64) -> f64 {
    2.0 * phi * beta / (1.0 + beta)
}

/// ℜ1 and ℜ2 of eq. 5.3 from α, β, φ alone (Bo11 cancels).
pub fn mixing_ratios(alpha: f64, beta: f64, phi: f64) -> (f64, f64) {
    let b = FlowAidSystem {
        bo_11: 1.0,
        alpha,
        beta,
        phi,
    }
    .bond();
    (b.r1, b.r2)
}

/// The host–aid system of a scene: species 0 the host, species 1 the aid (the smaller: a
/// binary mixture listed small first, as chapter 3's, is no host and aid), Bo11 from the pair
/// table (eq. 3.1 over the host pair). `None` without two such species or host adhesion.
pub fn scene_flow_aid(scene: &crate::scene::Scene) -> Option<FlowAidSystem> {
    if scene.species.len() != 2 {
        return None;
    }
    let (host, aid) = (scene.pairs.body(0), scene.pairs.body(1));
    if aid.radius >= host.radius {
        return None;
    }
    let (g11, gaa) = (
        scene.pairs.pair(0, 0).surface_energy,
        scene.pairs.pair(1, 1).surface_energy,
    );
    if g11 <= 0.0 {
        return None;
    }
    let bo_11 = super::bond::table_bond_number(&scene.pairs, 0, 0, scene.gravity.length());
    let density = |s: usize| scene.materials[scene.species[s].material].density;
    Some(FlowAidSystem {
        bo_11,
        alpha: density(1) / density(0),
        beta: aid.radius / host.radius,
        phi: (gaa / g11).sqrt(),
    })
}

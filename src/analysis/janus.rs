//! Granular Bond numbers of binary systems with Janus particles (chapter 4): the bridged
//! interactions of Table 3 (eq. 4.1: a bridge i–J–j is as strong as its weakest link), the
//! surfactant/extractant classification (eq. 4.2), the feasible Janus properties (eq. 4.3)
//! and the mixing/segregation ratio ℜ_J (eq. 4.4).
//!
//! Dimensionless as the reference has it: particle 2 is the larger one, α = ρ1/ρ2, β = R1/R2,
//! φ = √(Γ11/Γ22); a Janus particle has α_J = ρJ/ρ2, β_J = RJ/R2 and faces with
//! φ_A = √(Γ_AA/Γ22), φ_B = √(Γ_BB/Γ22). Every surface pair combines as Γ_xy = √(Γ_xx Γ_yy)
//! (so Γ_1A/Γ22 = φ φ_A), every force is eq. 3.1's 2πΓR*, every weight (4/3)π g R³ρ, and the
//! numbers are scaled so that Bo22 is the system's own.
//!
//! Table 3 reads `Bo_2J1 = min{F_1B/min(W2, W1 + WJ), F_1A/min(W1, W2 + WJ)}`; with particle 2
//! on face A and 1 on face B, its mirror of Bo_1J2 is `min{F_2A/min(W2, W1 + WJ),
//! F_1B/min(W1, W2 + WJ)}`, which is what Table 5's surfactants d–f print (d: Bo_2J1 = 0.62 =
//! Bo_1J1, the weak 1–B link).

/// A binary system (particles 1 and 2) with Janus particles J.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JanusSystem {
    /// ρ1/ρ2.
    pub alpha: f64,
    /// R1/R2.
    pub beta: f64,
    /// √(Γ11/Γ22).
    pub phi: f64,
    /// ρJ/ρ2.
    pub alpha_j: f64,
    /// RJ/R2.
    pub beta_j: f64,
    /// √(Γ_AA/Γ22) of face A.
    pub phi_a: f64,
    /// √(Γ_BB/Γ22) of face B.
    pub phi_b: f64,
    /// The system's Bo22 (eq. 3.1): the scale of every other number.
    pub bo_22: f64,
}

/// The Bond numbers of Table 3 (and Table 5's Janus–Janus rows), with ℜ_J.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JanusBond {
    pub bo_11: f64,
    pub bo_22: f64,
    pub bo_12: f64,
    pub bo_1j1: f64,
    pub bo_2j2: f64,
    pub bo_1j2: f64,
    pub bo_2j1: f64,
    pub bo_jaja: f64,
    pub bo_jajb: f64,
    pub bo_jbjb: f64,
}

/// What the Janus particles do to the binary system (eq. 4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JanusRole {
    /// The binary system segregates (a like pair binds strongest) and a bridge 1–J–2 or 2–J–1
    /// becomes the strongest interaction: the Janus particles mix it.
    Surfactant,
    /// The binary system mixes (the unlike pair binds strongest) and a bridge 1–J–1 or 2–J–2
    /// becomes the strongest: the Janus particles segregate it.
    Extractant,
    /// Neither: the strongest interaction keeps the binary system's prediction.
    Neither,
}

impl JanusRole {
    pub fn name(self) -> &'static str {
        match self {
            JanusRole::Surfactant => "surfactant",
            JanusRole::Extractant => "extractant",
            JanusRole::Neither => "neither",
        }
    }
}

/// R* in units of R2 (eq. 2.6).
fn r_star(a: f64, b: f64) -> f64 {
    a * b / (a + b)
}

impl JanusSystem {
    /// Eq. 4.1 and Table 3 over the system's forces and weights.
    pub fn bond(&self) -> JanusBond {
        let JanusSystem {
            alpha,
            beta,
            phi,
            alpha_j,
            beta_j,
            phi_a,
            phi_b,
            bo_22,
        } = *self;
        // Weights in units of ρ2 R2³ (the common (4/3)π g cancels), forces in units of Γ22 R2
        // (the common 2π cancels); Bo22 = (1/2)/1 sets the scale.
        let (w1, w2, wj) = (alpha * beta.powi(3), 1.0, alpha_j * beta_j.powi(3));
        let scale = bo_22 / 0.5;
        let f11 = phi * phi * r_star(beta, beta);
        let f12 = phi * r_star(beta, 1.0);
        let f1a = phi * phi_a * r_star(beta, beta_j);
        let f1b = phi * phi_b * r_star(beta, beta_j);
        let f2a = phi_a * r_star(1.0, beta_j);
        let f2b = phi_b * r_star(1.0, beta_j);
        // i on face A, j on face B (eq. 4.1): the i–A link holds i against j and the Janus
        // together (whichever side is lighter), the j–B link j against i and the Janus.
        let bridge = |f_ia: f64, w_i: f64, f_jb: f64, w_j: f64| {
            (f_ia / w_i.min(w_j + wj)).min(f_jb / w_j.min(w_i + wj))
        };
        JanusBond {
            bo_11: scale * f11 / w1,
            bo_22,
            bo_12: scale * f12 / w1.min(w2),
            bo_1j1: scale * f1a.min(f1b) / w1,
            bo_2j2: scale * f2a.min(f2b) / w2,
            bo_1j2: scale * bridge(f1a, w1, f2b, w2),
            bo_2j1: scale * bridge(f2a, w2, f1b, w1),
            bo_jaja: scale * phi_a * phi_a * r_star(beta_j, beta_j) / wj,
            bo_jajb: scale * phi_a * phi_b * r_star(beta_j, beta_j) / wj,
            bo_jbjb: scale * phi_b * phi_b * r_star(beta_j, beta_j) / wj,
        }
    }

    /// Whether the Janus particle lies in the domain of eq. 4.3 (0.2 < α_J, β_J < 4,
    /// 0 < φ_A, φ_B < 10).
    pub fn feasible(&self) -> bool {
        let inside = |v: f64, lo: f64, hi: f64| v > lo && v < hi;
        inside(self.alpha_j, 0.2, 4.0)
            && inside(self.beta_j, 0.2, 4.0)
            && inside(self.phi_a, 0.0, 10.0)
            && inside(self.phi_b, 0.0, 10.0)
    }
}

impl JanusBond {
    /// ℜ_J of eq. 4.4: the strongest mixing interaction over the strongest segregating one.
    pub fn ratio(&self) -> f64 {
        self.bo_12.max(self.bo_1j2).max(self.bo_2j1)
            / self.bo_11.max(self.bo_22).max(self.bo_1j1).max(self.bo_2j2)
    }

    /// Eq. 4.2.
    pub fn role(&self) -> JanusRole {
        let all = self
            .bo_11
            .max(self.bo_22)
            .max(self.bo_12)
            .max(self.bo_1j1)
            .max(self.bo_2j2)
            .max(self.bo_1j2)
            .max(self.bo_2j1);
        // Strictly strongest: a tie leaves the prediction undecided, as at ℜ = 1 (eq. 3.4).
        // Bridges often tie exactly with a pair (the same link limits both), so values within
        // rounding of each other count as equal.
        let stronger = |a: f64, b: f64| a > b * (1.0 + 1e-9);
        let binary_mixes = stronger(self.bo_12, self.bo_11.max(self.bo_22));
        let segregating = self.bo_11.max(self.bo_22).max(self.bo_1j1).max(self.bo_2j2);
        let mixing = self.bo_12.max(self.bo_1j2).max(self.bo_2j1);
        let bridge_mixes = self.bo_1j2.max(self.bo_2j1);
        let bridge_segregates = self.bo_1j1.max(self.bo_2j2);
        if !binary_mixes && bridge_mixes >= all && stronger(bridge_mixes, segregating) {
            JanusRole::Surfactant
        } else if binary_mixes && bridge_segregates >= all && stronger(bridge_segregates, mixing) {
            JanusRole::Extractant
        } else {
            JanusRole::Neither
        }
    }

    /// The predicted asymptotic state: mixed when the strongest interaction (Janus bridges
    /// included) joins unlike particles, i.e. ℜ_J > 1.
    pub fn predicts_mixing(&self) -> bool {
        self.ratio() > 1.0
    }
}

/// Table 5's systems as printed: (label, α, β, φ, α_J, β_J, φ_A, φ_B, Bo22). System f's φ_B
/// is printed ".1", read as 1.1 (its Bo rows need it).
pub const TABLE_5: [(&str, [f64; 8]); 6] = [
    ("a", [0.52, 0.85, 0.75, 0.6, 0.75, 4.0, 4.0, 2.48]),
    ("b", [1.00, 0.75, 0.85, 3.80, 0.75, 2.5, 2.5, 1.24]),
    ("c", [1.92, 0.50, 1.00, 3.80, 1.00, 3.5, 3.5, 0.75]),
    ("d", [0.52, 0.92, 0.1, 0.38, 1.0, 4.9, 0.8, 3.29]),
    ("e", [1.92, 0.92, 2.0, 0.6, 0.9, 2.0, 4.6, 0.66]),
    ("f", [1.92, 0.75, 0.75, 0.2, 0.75, 1.5, 1.1, 2.48]),
];

/// Table 5's Janus–Janus rows as printed: (label, [Bo_JAJA, Bo_JAJB, Bo_JBJB]). They keep the
/// faces' ratios φ_A² : φ_A φ_B : φ_B² (to 2 %), but their scale is no weight of the table's
/// own α_J, β_J: eq. 3.1 (F_AA / W_J, as every other row of the table) gives system a 117.6
/// where 11.7 is printed, and the ratio of printed to derived runs from 0.03 (f) to 1.3 (c).
/// For the three systems with β_J = 0.75 (a, b, f) the printed Bo_JAJA is Bo_22 φ_A² / (6 β_J²)
/// to 0.2 %, whatever their α_J (0.6, 3.8, 0.2): the Janus bead's density left out. kiln
/// keeps eq. 3.1's values and prints these beside them.
pub const TABLE_5_JANUS_JANUS: [(&str, [f64; 3]); 6] = [
    ("a", [11.7, 11.7, 11.7]),
    ("b", [2.29, 2.29, 2.29]),
    ("c", [3.07, 3.07, 3.07]),
    ("d", [10.5, 1.6, 0.27]),
    ("e", [0.29, 0.67, 1.55]),
    ("f", [1.65, 1.21, 0.89]),
];

impl JanusSystem {
    /// A row of [`TABLE_5`].
    pub fn from_row(v: [f64; 8]) -> Self {
        JanusSystem {
            alpha: v[0],
            beta: v[1],
            phi: v[2],
            alpha_j: v[3],
            beta_j: v[4],
            phi_a: v[5],
            phi_b: v[6],
            bo_22: v[7],
        }
    }
}

/// Whether some Janus particle of the domain of eq. 4.3 gives the binary system (α, β, φ)
/// the `role`: a search over a grid of α_J, β_J (log-spaced) and φ_A, φ_B. Returns the
/// feasible Janus properties with the largest ℜ_J (surfactants) or 1/ℜ_J (extractants),
/// the reference's first selection criterion.
pub fn best_janus(
    alpha: f64,
    beta: f64,
    phi: f64,
    role: JanusRole,
    steps: usize,
) -> Option<JanusSystem> {
    let log_grid = |lo: f64, hi: f64| {
        (0..steps).map(move |k| lo * (hi / lo).powf((k as f64 + 0.5) / steps as f64))
    };
    let lin_grid = |hi: f64| (0..steps).map(move |k| hi * (k as f64 + 0.5) / steps as f64);
    let mut best: Option<(f64, JanusSystem)> = None;
    for alpha_j in log_grid(0.2, 4.0) {
        for beta_j in log_grid(0.2, 4.0) {
            for phi_a in lin_grid(10.0) {
                for phi_b in lin_grid(10.0) {
                    let s = JanusSystem {
                        alpha,
                        beta,
                        phi,
                        alpha_j,
                        beta_j,
                        phi_a,
                        phi_b,
                        bo_22: 1.0,
                    };
                    let b = s.bond();
                    if b.role() != role {
                        continue;
                    }
                    let merit = match role {
                        JanusRole::Extractant => 1.0 / b.ratio(),
                        _ => b.ratio(),
                    };
                    if best.as_ref().is_none_or(|(m, _)| merit > *m) {
                        best = Some((merit, s));
                    }
                }
            }
        }
    }
    best.map(|(_, s)| s)
}

/// The binary + Janus system of a scene with two plain species and one Janus species: "2" is
/// the larger plain species, the faces' φ are against its Γ, and Bo22 is eq. 3.1 over its
/// pair. `None` for any other scene, or when species 2 does not adhere.
pub fn scene_janus_system(scene: &crate::scene::Scene) -> Option<JanusSystem> {
    if scene.species.len() != 3 {
        return None;
    }
    let janus = scene.species.iter().position(|s| s.janus.is_some())?;
    let mut plain: Vec<usize> = (0..3).filter(|&s| s != janus).collect();
    if scene.species[plain[1]].janus.is_some() {
        return None;
    }
    plain.sort_by(|&a, &b| scene.species[a].radius.total_cmp(&scene.species[b].radius));
    let (one, two) = (plain[0], plain[1]);
    let table = &scene.pairs;
    let gamma = |s: usize| table.pair(s, s).surface_energy;
    let g22 = gamma(two);
    if g22 <= 0.0 {
        return None;
    }
    let density = |s: usize| scene.materials[scene.species[s].material].density;
    let radius = |s: usize| scene.species[s].radius;
    let faces = scene.species[janus].janus.as_ref()?.faces;
    Some(JanusSystem {
        alpha: density(one) / density(two),
        beta: radius(one) / radius(two),
        phi: (gamma(one) / g22).sqrt(),
        alpha_j: density(janus) / density(two),
        beta_j: radius(janus) / radius(two),
        phi_a: (faces.a.surface_energy / g22).sqrt(),
        phi_b: (faces.b.surface_energy / g22).sqrt(),
        bo_22: super::bond::table_bond_number(table, two, two, scene.gravity.length()),
    })
}

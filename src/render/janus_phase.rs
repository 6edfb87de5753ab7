//! The phase diagrams of chapters 3 and 4 as PNG: Fig. 13 (the binary prediction in the β–φ
//! plane at α = 0.52, 1.00, 1.92: M where adhesion mitigates segregation, ℜ1, ℜ2 < 1), Fig. 22
//! (the same with the Janus surfactant and extractant regions), Fig. 23 (for Table 5's
//! systems, the Janus densities and sizes that can serve) and Fig. 24 (the face energies that
//! serve at the chosen density and size).

use std::path::Path;

use super::phase::{phase_diagram, Axes, Panel};
use super::plot::PlotError;
use crate::analysis::bond::{binary_ratios, MIXING_CASES};
use crate::analysis::janus::{best_janus, JanusRole, JanusSystem, TABLE_5};

/// The density ratios of Figs. 13 and 22.
pub const PANEL_ALPHAS: [f64; 3] = [0.52, 1.00, 1.92];

const BETA_RANGE: (f64, f64) = (0.0, 1.0);
const PHI_RANGE: (f64, f64) = (0.0, 2.5);

fn mitigated(alpha: f64) -> impl Fn(f64, f64) -> usize {
    move |beta: f64, phi: f64| {
        let (r1, r2) = binary_ratios(alpha, beta, phi);
        usize::from(r1 < 1.0 && r2 < 1.0)
    }
}

fn binary_axes() -> Axes<'static> {
    Axes {
        x_label: "beta = R_1 / R_2",
        y_label: "phi = sqrt(G_11 / G_22)",
        x_range: BETA_RANGE,
        y_range: PHI_RANGE,
        shades: &["M: mixed (R1, R2 < 1)"],
    }
}

/// Fig. 13, with chapter 3's cases and any `marked` (label, α, β, φ) in the panel of their α.
pub fn mixing_diagram(path: &Path, marked: &[(String, f64, f64, f64)]) -> Result<(), PlotError> {
    let shades: Vec<_> = PANEL_ALPHAS.iter().map(|&a| mitigated(a)).collect();
    let mut all: Vec<(String, f64, f64, f64)> = MIXING_CASES
        .iter()
        .map(|&(l, a, b, p)| (l.to_owned(), a, b, p))
        .collect();
    all.extend(marked.iter().cloned());
    let panels: Vec<Panel<'_>> = PANEL_ALPHAS
        .iter()
        .zip(&shades)
        .map(|(&alpha, shade)| Panel {
            title: format!("alpha = rho_1/rho_2 = {alpha:.2}"),
            shade,
            contours: Vec::new(),
            points: all
                .iter()
                .filter(|m| (m.1 - alpha).abs() < 0.01)
                .map(|(l, _, b, p)| (l.clone(), *b, *p))
                .collect(),
            symbols: Vec::new(),
        })
        .collect();
    phase_diagram(
        path,
        "Adhesive binary mixtures (Fig. 13): mixed where the unlike pair binds strongest (eqs. 3.4-3.5)",
        &binary_axes(),
        &panels,
    )
}

/// Janus search resolution per property (α_J, β_J, φ_A, φ_B) for the region symbols.
const SEARCH_STEPS: usize = 9;

/// Fig. 22: Fig. 13's panels with a symbol on a grid of systems wherever a Janus particle of
/// the domain of eq. 4.3 can act: filled in M (an extractant exists), open in E (a surfactant
/// exists); Table 5's systems labelled.
pub fn janus_regions_diagram(path: &Path) -> Result<(), PlotError> {
    let shades: Vec<_> = PANEL_ALPHAS.iter().map(|&a| mitigated(a)).collect();
    let grid: Vec<(f64, f64)> = (1..=9)
        .flat_map(|i| (1..=12).map(move |j| (0.1 * i as f64, 0.2 * j as f64)))
        .collect();
    let panels: Vec<Panel<'_>> = PANEL_ALPHAS
        .iter()
        .zip(&shades)
        .map(|(&alpha, shade)| {
            let symbols = grid
                .iter()
                .filter_map(|&(beta, phi)| {
                    let (r1, r2) = binary_ratios(alpha, beta, phi);
                    let mixes = r1 < 1.0 && r2 < 1.0;
                    let role = if mixes {
                        JanusRole::Extractant
                    } else {
                        JanusRole::Surfactant
                    };
                    best_janus(alpha, beta, phi, role, SEARCH_STEPS).map(|_| (beta, phi, mixes))
                })
                .collect();
            Panel {
                title: format!("alpha = {alpha:.2}: filled extractant, open surfactant"),
                shade,
                contours: Vec::new(),
                points: TABLE_5
                    .iter()
                    .filter(|(_, v)| (v[0] - alpha).abs() < 0.01)
                    .map(|(l, v)| (l.to_string(), v[1], v[2]))
                    .collect(),
                symbols,
            }
        })
        .collect();
    phase_diagram(
        path,
        "Janus particles (Fig. 22): where some Janus particle of eq. 4.3 turns the prediction (eq. 4.2)",
        &binary_axes(),
        &panels,
    )
}

/// Face-energy grid per face for Fig. 23 (coarser grids leave stripes where the functional
/// window of φ is narrow).
const FACE_STEPS: usize = 40;

/// Whether some face energies (φ_A, φ_B on a grid over (0, 10)) give the system the role.
fn serves(mut s: JanusSystem, role: JanusRole, steps: usize) -> bool {
    (0..steps).any(|i| {
        (0..steps).any(|j| {
            s.phi_a = 10.0 * (i as f64 + 0.5) / steps as f64;
            s.phi_b = 10.0 * (j as f64 + 0.5) / steps as f64;
            s.bond().role() == role
        })
    })
}

fn table_5_systems() -> Vec<(String, JanusSystem)> {
    TABLE_5
        .iter()
        .map(|(l, v)| (l.to_string(), JanusSystem::from_row(*v)))
        .collect()
}

fn table_5_role(label: &str) -> JanusRole {
    if "abc".contains(label) {
        JanusRole::Extractant
    } else {
        JanusRole::Surfactant
    }
}

/// Fig. 23: per Table 5 system, the Janus density and size ratios (α_J, β_J) for which some
/// face energies make it act (shaded), with the chosen particle marked.
pub fn janus_density_size_diagram(path: &Path) -> Result<(), PlotError> {
    let systems = table_5_systems();
    let shades: Vec<_> = systems
        .iter()
        .map(|(l, s)| {
            let (s, role) = (*s, table_5_role(l));
            move |alpha_j: f64, beta_j: f64| {
                usize::from(serves(
                    JanusSystem {
                        alpha_j,
                        beta_j,
                        ..s
                    },
                    role,
                    FACE_STEPS,
                ))
            }
        })
        .collect();
    let panels: Vec<Panel<'_>> = systems
        .iter()
        .zip(&shades)
        .map(|((l, s), shade)| Panel {
            title: format!("{l}: {}", table_5_role(l).name()),
            shade,
            contours: Vec::new(),
            points: vec![(l.clone(), s.alpha_j, s.beta_j)],
            symbols: Vec::new(),
        })
        .collect();
    phase_diagram(
        path,
        "Janus density and size (Fig. 23): shaded where face energies exist that make it act",
        &Axes {
            x_label: "alpha_J = rho_J / rho_2",
            y_label: "beta_J = R_J / R_2",
            x_range: (0.2, 4.0),
            y_range: (0.2, 4.0),
            shades: &["functional"],
        },
        &panels,
    )
}

/// Fig. 24: per Table 5 system at its chosen α_J, β_J, the face energies (φ_A, φ_B) that make
/// it act (shaded), with the chosen faces marked.
pub fn janus_face_energy_diagram(path: &Path) -> Result<(), PlotError> {
    let systems = table_5_systems();
    let shades: Vec<_> = systems
        .iter()
        .map(|(l, s)| {
            let (s, role) = (*s, table_5_role(l));
            move |phi_a: f64, phi_b: f64| {
                usize::from(JanusSystem { phi_a, phi_b, ..s }.bond().role() == role)
            }
        })
        .collect();
    let panels: Vec<Panel<'_>> = systems
        .iter()
        .zip(&shades)
        .map(|((l, s), shade)| Panel {
            title: format!(
                "{l}: {} (alpha_J {}, beta_J {})",
                table_5_role(l).name(),
                s.alpha_j,
                s.beta_j
            ),
            shade,
            contours: vec![(
                "phi_A = phi_B".into(),
                (0..=200)
                    .map(|k| (k as f64 / 20.0, k as f64 / 20.0))
                    .collect(),
            )],
            points: vec![(l.clone(), s.phi_a, s.phi_b)],
            symbols: Vec::new(),
        })
        .collect();
    phase_diagram(
        path,
        "Janus face energies (Fig. 24): shaded where the faces make the particle act (eq. 4.2)",
        &Axes {
            x_label: "phi_A = sqrt(G_AA / G_22)",
            y_label: "phi_B = sqrt(G_BB / G_22)",
            x_range: (0.0, 10.0),
            y_range: (0.0, 10.0),
            shades: &["functional"],
        },
        &panels,
    )
}

//! `kiln bond`: granular Bond numbers and what they predict, for a scene or for the
//! dimensionless ratios alone: binary mixtures (ch. 3), with Janus particles (ch. 4, Table 3),
//! flow aids (ch. 5, Table 6), and the phase diagrams (Figs. 13, 22, 23, 24, 31).

use std::path::PathBuf;

use kiln::analysis::flow_aid::{FlowAidBond, FlowAidSystem};
use kiln::analysis::janus::{JanusSystem, TABLE_5};

/// The options of `kiln bond`.
#[derive(clap::Args)]
pub struct BondArgs {
    /// A scenario: its Bond numbers (eq. 3.1) and, with two species, host (species 0) and
    /// aid (species 1) numbers of Table 6.
    pub scenario: Option<PathBuf>,
    /// Set a key of the scenario (as `kiln run --set`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<kiln::scene::Override>,
    /// Density ratio α = ρa/ρ1 (without a scenario).
    #[arg(long)]
    pub alpha: Option<f64>,
    /// Size ratio β = Ra/R1.
    #[arg(long)]
    pub beta: Option<f64>,
    /// Surface energy ratio φ = √(Γaa/Γ11).
    #[arg(long)]
    pub phi: Option<f64>,
    /// The host's Bond number Bo11 (default 1: the numbers are then relative to it).
    #[arg(long)]
    pub bo11: Option<f64>,
    /// Janus density ratio α_J = ρJ/ρ2; with it --alpha, --beta, --phi are the binary
    /// system's (α = ρ1/ρ2, β = R1/R2, φ = √(Γ11/Γ22), particle 2 the larger).
    #[arg(long = "alpha-j")]
    pub alpha_j: Option<f64>,
    /// Janus size ratio β_J = RJ/R2.
    #[arg(long = "beta-j")]
    pub beta_j: Option<f64>,
    /// Janus face A: φ_A = √(Γ_AA/Γ22).
    #[arg(long = "phi-a")]
    pub phi_a: Option<f64>,
    /// Janus face B: φ_B = √(Γ_BB/Γ22).
    #[arg(long = "phi-b")]
    pub phi_b: Option<f64>,
    /// The system's Bo22 for Janus numbers (default 1).
    #[arg(long)]
    pub bo22: Option<f64>,
    /// A system of the reference's Table 5 (a-f), as printed.
    #[arg(long = "table-5", value_name = "SYSTEM")]
    pub table_5: Option<String>,
    /// Write a phase diagram (the one --figure names) with this system marked.
    #[arg(long)]
    pub diagram: Option<PathBuf>,
    /// Which diagram: 13 (binary), 22 (Janus regions), 23 (Janus density-size), 24 (Janus
    /// face energies), 31 (flow aids). Default 22 for a Janus system, else 31.
    #[arg(long, value_parser = ["13", "22", "23", "24", "31"])]
    pub figure: Option<String>,
}

fn positive(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("--{name} {v}: expected a positive number"))
    }
}

/// What the arguments describe.
enum System {
    FlowAid(FlowAidSystem),
    Janus(JanusSystem),
    None,
}

fn janus_args(args: &BondArgs) -> Result<Option<JanusSystem>, String> {
    if let Some(label) = &args.table_5 {
        return TABLE_5
            .iter()
            .find(|(l, _)| l == label)
            .map(|(_, v)| Some(JanusSystem::from_row(*v)))
            .ok_or_else(|| format!("--table-5 {label}: Table 5 has systems a, b, c, d, e, f"));
    }
    match (args.alpha_j, args.beta_j, args.phi_a, args.phi_b) {
        (None, None, None, None) => Ok(None),
        (Some(alpha_j), Some(beta_j), Some(phi_a), Some(phi_b)) => {
            let (Some(alpha), Some(beta), Some(phi)) = (args.alpha, args.beta, args.phi) else {
                return Err(
                    "a Janus system needs the binary system's --alpha, --beta and --phi".into(),
                );
            };
            Ok(Some(JanusSystem {
                alpha: positive("alpha", alpha)?,
                beta: positive("beta", beta)?,
                phi: positive("phi", phi)?,
                alpha_j: positive("alpha-j", alpha_j)?,
                beta_j: positive("beta-j", beta_j)?,
                phi_a: positive("phi-a", phi_a)?,
                phi_b: positive("phi-b", phi_b)?,
                bo_22: positive("bo22", args.bo22.unwrap_or(1.0))?,
            }))
        }
        _ => Err("a Janus system needs all of --alpha-j, --beta-j, --phi-a and --phi-b".into()),
    }
}

pub fn bond(args: BondArgs) -> Result<(), Box<dyn std::error::Error>> {
    let janus = janus_args(&args)?;
    let system = match (&args.scenario, args.alpha, args.beta, args.phi, janus) {
        (None, _, _, _, Some(j)) => System::Janus(j),
        (Some(path), None, None, None, None) => {
            let scene = kiln::scene::load_scene_with(path, &args.set)?;
            for (pair, bo) in kiln::analysis::bond::scene_bond_numbers(&scene) {
                println!("Bo_vdw {pair}: {bo:.3} (eq. 3.1)");
            }
            if let Some(b) = kiln::analysis::bond::scene_binary_bond(&scene) {
                println!(
                    "binary (eqs. 3.2-3.3): R1 = {:.3}, R2 = {:.3}: {}",
                    b.ratio_1,
                    b.ratio_2,
                    if b.predicts_mixing() {
                        "mixed"
                    } else {
                        "segregated"
                    }
                );
            }
            match (
                kiln::analysis::janus::scene_janus_system(&scene),
                kiln::analysis::flow_aid::scene_flow_aid(&scene),
            ) {
                (Some(j), _) => System::Janus(j),
                (None, Some(f)) => System::FlowAid(f),
                (None, None) => System::None,
            }
        }
        (None, Some(alpha), Some(beta), Some(phi), None) => System::FlowAid(FlowAidSystem {
            bo_11: positive("bo11", args.bo11.unwrap_or(1.0))?,
            alpha: positive("alpha", alpha)?,
            beta: positive("beta", beta)?,
            phi: positive("phi", phi)?,
        }),
        (None, None, None, None, None) if args.diagram.is_some() => System::None,
        _ => {
            return Err(
                "give a scenario; or --alpha, --beta, --phi (a flow aid), with --alpha-j, --beta-j, --phi-a, --phi-b (a Janus system); or --table-5 SYSTEM; or only --diagram FILE"
                    .into(),
            )
        }
    };
    match &system {
        System::FlowAid(s) => print_flow_aid(s, &s.bond()),
        System::Janus(j) => print_janus(j, args.table_5.as_deref()),
        System::None => {}
    }
    if let Some(path) = &args.diagram {
        let figure = args.figure.as_deref().unwrap_or(match system {
            System::Janus(_) => "22",
            _ => "31",
        });
        use kiln::render::janus_phase as jp;
        match figure {
            "13" => {
                let marked = match &system {
                    System::Janus(j) => vec![("this".to_owned(), j.alpha, j.beta, j.phi)],
                    _ => Vec::new(),
                };
                jp::mixing_diagram(path, &marked)?
            }
            "22" => jp::janus_regions_diagram(path)?,
            "23" => jp::janus_density_size_diagram(path)?,
            "24" => jp::janus_face_energy_diagram(path)?,
            _ => flow_aid_figure(
                path,
                match &system {
                    System::FlowAid(s) => Some(s),
                    _ => None,
                },
            )?,
        }
        println!("wrote {} (Fig. {figure})", path.display());
    }
    Ok(())
}

fn flow_aid_figure(
    path: &std::path::Path,
    system: Option<&FlowAidSystem>,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut marked: Vec<(String, f64, f64, f64)> = kiln::render::phase::TABLE_7_AIDS
        .iter()
        .map(|&(l, a, b, p)| (l.to_owned(), a, b, p))
        .collect();
    if let Some(s) = system {
        let listed = marked.iter().any(|m| {
            (m.1 - s.alpha).abs() < 1e-9
                && (m.2 - s.beta).abs() < 1e-9
                && (m.3 - s.phi).abs() < 1e-9
        });
        if listed {
            // Already drawn as its Table 7 label.
        } else if [0.5, 1.0, 2.0].iter().any(|a| (a - s.alpha).abs() < 1e-9) {
            marked.push(("this".into(), s.alpha, s.beta, s.phi));
        } else {
            eprintln!(
                "note: Fig. 31 has panels at alpha = 0.5, 1, 2; this system (alpha = {}) is not drawn",
                s.alpha
            );
        }
    }
    kiln::render::phase::flow_aid_diagram(path, &marked)?;
    Ok(())
}

/// A Janus system's Bond numbers; `table_5` names the Table 5 row it came from, whose printed
/// Janus–Janus numbers are shown beside eq. 3.1's.
fn print_janus(j: &JanusSystem, table_5: Option<&str>) {
    let b = j.bond();
    let table_row = table_5.and_then(|label| {
        kiln::analysis::janus::TABLE_5_JANUS_JANUS
            .iter()
            .find(|(l, _)| *l == label)
    });
    let (r1, r2) = kiln::analysis::bond::binary_ratios(j.alpha, j.beta, j.phi);
    println!(
        "binary system alpha = {}, beta = {}, phi = {}: Bo_11 = {:.3}, Bo_22 = {:.3}, Bo_12 = {:.3}; R1 = {r1:.3}, R2 = {r2:.3} (eqs. 3.4-3.5): {}",
        j.alpha,
        j.beta,
        j.phi,
        b.bo_11,
        b.bo_22,
        b.bo_12,
        if r1 < 1.0 && r2 < 1.0 { "mixed" } else { "segregated" }
    );
    println!(
        "Janus alpha_J = {}, beta_J = {}, phi_A = {}, phi_B = {}{}:",
        j.alpha_j,
        j.beta_j,
        j.phi_a,
        j.phi_b,
        if j.feasible() {
            ""
        } else {
            " (outside eq. 4.3's domain)"
        }
    );
    println!(
        "  Bo_1J1 = {:.3}, Bo_2J2 = {:.3}, Bo_1J2 = {:.3}, Bo_2J1 = {:.3} (Table 3, eq. 4.1)",
        b.bo_1j1, b.bo_2j2, b.bo_1j2, b.bo_2j1
    );
    println!(
        "  Bo_JAJA = {:.3}, Bo_JAJB = {:.3}, Bo_JBJB = {:.3} (Janus micelles, eq. 3.1: F_AA/W_J)",
        b.bo_jaja, b.bo_jajb, b.bo_jbjb
    );
    if let Some((label, [aa, ab, bb])) = table_row {
        println!(
            "  Table 5 prints {aa}, {ab}, {bb} for system {label} ({:.3} of eq. 3.1's): its \
             Janus-Janus rows keep the faces' ratios but no weight of its own alpha_J, beta_J \
             gives their scale (kiln::analysis::janus::TABLE_5_JANUS_JANUS)",
            aa / b.bo_jaja
        );
    }
    println!(
        "  R_J = {:.3} (eq. 4.4): {} (eq. 4.2); predicted: {}",
        b.ratio(),
        b.role().name(),
        if b.predicts_mixing() {
            "mixed"
        } else {
            "segregated"
        }
    );
}

fn print_flow_aid(s: &FlowAidSystem, b: &FlowAidBond) {
    println!(
        "flow aid (Table 6), alpha = {}, beta = {}, phi = {}: Bo_11 = {:.3}, Bo_aa = {:.3}, Bo_1a = {:.3}, Bo_1a1 = {:.3}",
        s.alpha, s.beta, s.phi, b.bo_11, b.bo_aa, b.bo_1a, b.bo_1a1
    );
    println!(
        "R1 = Bo_11/Bo_1a = {:.3}, R2 = Bo_aa/Bo_1a = {:.3} (eq. 5.3: {}), R3 = Bo_1a1/Bo_11 = {:.3} (eqs. 5.1-5.2: {})",
        b.r1,
        b.r2,
        if b.mixes(1.0) {
            "the aids mix with the host"
        } else {
            "the aids do not mix with the host at the asymptotic state"
        },
        b.r3,
        if b.aids_flow() {
            "the aids improve flow"
        } else {
            "the aids bind harder than the host: no flow aid"
        }
    );
}

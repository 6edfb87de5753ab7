//! `kiln bond`: granular Bond numbers and what they predict, for a scene or for the
//! dimensionless ratios alone, with the flow-aid design numbers of chapter 5 and Fig. 31.

use std::path::PathBuf;

use kiln::analysis::flow_aid::{FlowAidBond, FlowAidSystem};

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
    /// Write the flow-aid phase diagram (Fig. 31) with Table 7's aids and this system marked.
    #[arg(long)]
    pub diagram: Option<PathBuf>,
}

fn positive(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("--{name} {v}: expected a positive number"))
    }
}

pub fn bond(args: BondArgs) -> Result<(), Box<dyn std::error::Error>> {
    let system = match (&args.scenario, args.alpha, args.beta, args.phi) {
        (Some(path), None, None, None) => {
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
            kiln::analysis::flow_aid::scene_flow_aid(&scene)
        }
        (None, Some(alpha), Some(beta), Some(phi)) => Some(FlowAidSystem {
            bo_11: positive("bo11", args.bo11.unwrap_or(1.0))?,
            alpha: positive("alpha", alpha)?,
            beta: positive("beta", beta)?,
            phi: positive("phi", phi)?,
        }),
        (None, None, None, None) if args.diagram.is_some() => None,
        _ => {
            return Err(
                "give a scenario, or all of --alpha, --beta and --phi (or only --diagram FILE)"
                    .into(),
            )
        }
    };
    if let Some(s) = &system {
        print_flow_aid(s, &s.bond());
    }
    if let Some(path) = &args.diagram {
        let mut marked: Vec<(String, f64, f64, f64)> = kiln::render::phase::TABLE_7_AIDS
            .iter()
            .map(|&(l, a, b, p)| (l.to_owned(), a, b, p))
            .collect();
        if let Some(s) = &system {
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
        println!("wrote {}", path.display());
    }
    Ok(())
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

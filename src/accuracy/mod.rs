//! `kiln accuracy`: studies that trade cost for error, each point with its cost measured in the
//! same run, written as CSV and as PNG charts (error against the knob, error against cost).
//!
//! * `timestep` — contact time step as a fraction of the Hertz contact time: peak overlap,
//!   contact time and restitution of impacts against closed forms, energy drift of an undamped
//!   elastic bed; cost of a drum at that step.
//! * `thermal` — heat time step as eq. 2.35's ratio dt·ΣHc/C: relaxation of two spheres.
//! * `stability` — both time steps raised until the integration fails, against kiln's guards.
//! * `precision` — f32 GPU against f64 CPU, growing with the number of steps; and on an impact
//!   against its distance from the origin (0 to 1 m) and against dt.
//! * `stiffness` — Young's modulus lowered: speed against the change in angle of repose, IS
//!   curve and heating curve of a heated drum.

pub mod precision;
pub mod rigs;
pub mod stability;
pub mod stiffness;
pub mod timestep;

use std::path::{Path, PathBuf};

use crate::gpu::GpuContext;
use crate::render::plot::{scaled_plot, Scale, Series};
use rigs::Cost;

/// One setting of a study's knob.
#[derive(Clone, Debug)]
pub struct Point {
    pub knob: f64,
    pub cost: Cost,
    pub errors: Vec<(&'static str, f64)>,
}

impl Point {
    pub fn error(&self, name: &str) -> Option<f64> {
        self.errors.iter().find(|(n, _)| *n == name).map(|e| e.1)
    }
}

/// A swept knob with its points, and where kiln's guard and the experimental failure sit.
#[derive(Clone, Debug)]
pub struct Study {
    pub name: &'static str,
    pub title: &'static str,
    pub knob: &'static str,
    pub error_meaning: &'static str,
    pub points: Vec<Point>,
    /// kiln's limit on the knob, if it has one.
    pub guard: Option<f64>,
    /// The smallest knob value at which the integration failed, if any did.
    pub failure: Option<f64>,
}

/// Command-line options of `kiln accuracy`.
#[derive(Clone, Debug, clap::Args)]
pub struct AccuracyArgs {
    /// Studies to run: timestep, thermal, stability, precision, stiffness.
    #[arg(long, value_delimiter = ',', default_values_t = STUDIES.map(String::from).to_vec())]
    pub studies: Vec<String>,
    /// Output folder for the CSV files and charts.
    #[arg(long, default_value = "out/accuracy")]
    pub output: PathBuf,
    /// Fewer points and shorter runs (about a minute on lavapipe; what the tests run).
    #[arg(long)]
    pub quick: bool,
}

/// The studies `kiln accuracy` knows, in the order it runs them by default.
pub const STUDIES: [&str; 5] = ["timestep", "thermal", "stability", "precision", "stiffness"];

/// Runs one named study.
pub fn run_study(
    ctx: &GpuContext,
    name: &str,
    quick: bool,
) -> Result<Vec<Study>, Box<dyn std::error::Error>> {
    Ok(match name {
        "timestep" => {
            let fractions: &[f64] = if quick {
                &[0.01, 0.03, 0.1]
            } else {
                &[0.002, 0.005, 0.01, 0.02, 0.05, 0.1]
            };
            vec![timestep::contact_study(
                ctx,
                fractions,
                if quick { 0.02 } else { 0.1 },
                if quick { 100 } else { 500 },
            )?]
        }
        "thermal" => {
            let ratios: &[f64] = if quick {
                &[0.02, 0.05, 0.2]
            } else {
                &[0.005, 0.01, 0.02, 0.05, 0.1, 0.2]
            };
            for (label, k, c) in [
                ("glass-like, k = 1", 1.0, 840.0),
                ("aluminium-like, k = 1000", 1000.0, 385.0),
            ] {
                println!(
                    "heated drum ({label}) at the default contact step: dt·ΣHc/C = {:.2e}",
                    timestep::contact_bound_ratio(k, c)
                );
            }
            vec![timestep::thermal_study(ratios)]
        }
        "stability" => {
            let fractions: &[f64] = if quick {
                &[0.05, 0.1, 0.3, 1.0, 2.0]
            } else {
                &[0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0]
            };
            let ratios: &[f64] = if quick {
                &[0.1, 0.2, 0.4, 0.6, 1.2]
            } else {
                &[0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0]
            };
            vec![
                stability::contact_stability(fractions, if quick { 0.02 } else { 0.1 }),
                stability::thermal_stability(ratios),
            ]
        }
        "precision" => {
            let checkpoints: &[u64] = if quick {
                &[10, 100, 1000]
            } else {
                &[10, 30, 100, 300, 1000, 3000, 10000]
            };
            let (centres, fractions): (&[f64], &[f64]) = if quick {
                (&[0.001, 0.5, 1.0], &[0.1, 0.01])
            } else {
                (
                    &[0.001, 0.01, 0.1, 0.3, 0.5, 1.0],
                    &[0.1, 0.03, 0.01, 0.003, 0.001],
                )
            };
            vec![
                precision::precision_study(ctx, checkpoints)?,
                precision::impact_position_study(ctx, centres)?,
                precision::impact_timestep_study(ctx, fractions)?,
            ]
        }
        "stiffness" => {
            if quick {
                vec![stiffness::stiffness_study(ctx, &[1.0e7, 1.0e6], 0.15, 0.2)?]
            } else {
                vec![stiffness::stiffness_study(
                    ctx,
                    &[3.0e8, 1.0e8, 3.0e7, 1.0e7, 3.0e6],
                    0.3,
                    1.0,
                )?]
            }
        }
        other => {
            return Err(format!(
            "unknown study \"{other}\"; known: timestep, thermal, stability, precision, stiffness"
        )
            .into())
        }
    })
}

/// `<name>.csv`: the knob, the cost, then one column per error.
pub fn write_csv(study: &Study, folder: &Path) -> std::io::Result<PathBuf> {
    let path = folder.join(format!("{}.csv", study.name));
    let mut out = String::from("knob,particle_steps_per_s,wall_s_per_simulated_s");
    if let Some(p) = study.points.first() {
        for (name, _) in &p.errors {
            out.push(',');
            out.push_str(name);
        }
    }
    out.push('\n');
    for p in &study.points {
        out.push_str(&format!(
            "{:?},{:?},{:?}",
            p.knob, p.cost.particle_steps_per_second, p.cost.wall_per_simulated
        ));
        for (_, e) in &p.errors {
            out.push_str(&format!(",{e:?}"));
        }
        out.push('\n');
    }
    std::fs::write(&path, out)?;
    Ok(path)
}

/// The error curves of a study (the "failed" flag and absolute readings left out).
fn error_series(study: &Study, x: impl Fn(&Point) -> f64) -> Vec<(&'static str, Vec<(f64, f64)>)> {
    let Some(first) = study.points.first() else {
        return Vec::new();
    };
    first
        .errors
        .iter()
        .map(|(name, _)| *name)
        .filter(|n| *n != "failed" && *n != "angle_deg")
        .map(|name| {
            (
                name,
                study
                    .points
                    .iter()
                    .filter_map(|p| p.error(name).map(|e| (x(p), e)))
                    .filter(|&(x, e)| x.is_finite() && e.is_finite() && e > 0.0)
                    .collect(),
            )
        })
        .collect()
}

/// `<name>_error.png` (error against the knob, guard and failure marked) and, where cost was
/// measured, `<name>_cost.png` (error against wall seconds per simulated second).
pub fn write_charts(
    study: &Study,
    folder: &Path,
) -> Result<Vec<PathBuf>, crate::render::plot::PlotError> {
    let mut written = Vec::new();
    let curves = error_series(study, |p| p.knob);
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.1.iter().map(|p| p.1))
        .fold((f64::INFINITY, 0.0f64), |(a, b), e| (a.min(e), b.max(e)));
    let mut markers: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    if lo.is_finite() && hi > 0.0 {
        if let Some(g) = study.guard {
            markers.push((format!("kiln's guard ({g})"), vec![(g, lo), (g, hi)]));
        }
        if let Some(f) = study.failure {
            markers.push((format!("fails ({f})"), vec![(f, lo), (f, hi)]));
        }
    }
    let mut series: Vec<Series<'_>> = curves
        .iter()
        .map(|(n, pts)| Series {
            name: n,
            points: pts,
            markers: false,
        })
        .collect();
    series.extend(markers.iter().map(|(n, pts)| Series {
        name: n,
        points: pts,
        markers: false,
    }));
    if !curves.iter().all(|c| c.1.is_empty()) {
        let path = folder.join(format!("{}_error.png", study.name));
        scaled_plot(
            &path,
            &format!("{}: error against {}", study.title, study.knob),
            study.knob,
            "error",
            (Scale::Log, Scale::Log),
            &series,
        )?;
        written.push(path);
    }
    if study.points.iter().any(|p| p.cost.wall_per_simulated > 0.0) {
        let cost_curves = error_series(study, |p| p.cost.wall_per_simulated);
        let series: Vec<Series<'_>> = cost_curves
            .iter()
            .map(|(n, pts)| Series {
                name: n,
                points: pts,
                markers: false,
            })
            .collect();
        let path = folder.join(format!("{}_cost.png", study.name));
        scaled_plot(
            &path,
            &format!("{}: error against cost", study.title),
            "wall seconds per simulated second (GPU)",
            "error",
            (Scale::Log, Scale::Log),
            &series,
        )?;
        written.push(path);
    }
    Ok(written)
}

/// Prints a study as a table.
pub fn print_study(study: &Study) {
    println!(
        "\n{} ({}; {})",
        study.title, study.knob, study.error_meaning
    );
    let names: Vec<&str> = study
        .points
        .first()
        .map(|p| p.errors.iter().map(|e| e.0).collect())
        .unwrap_or_default();
    print!("{:>12} {:>12} {:>12}", "knob", "p-steps/s", "wall/sim s");
    for n in &names {
        print!(" {:>20}", n);
    }
    println!();
    for p in &study.points {
        print!(
            "{:>12.4e} {:>12.3e} {:>12.3e}",
            p.knob, p.cost.particle_steps_per_second, p.cost.wall_per_simulated
        );
        for (_, e) in &p.errors {
            print!(" {:>20.3e}", e);
        }
        println!();
    }
    match (study.guard, study.failure) {
        (Some(g), Some(f)) => println!(
            "guard {g}, integration fails from {f}: margin x{:.1}",
            f / g
        ),
        (Some(g), None) if study.name.starts_with("stability") => {
            println!("guard {g}; no failure within the sweep")
        }
        _ => {}
    }
}

/// `kiln accuracy`.
pub fn run_accuracy(args: &AccuracyArgs) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(bad) = args.studies.iter().find(|s| !STUDIES.contains(&s.as_str())) {
        return Err(format!("unknown study \"{bad}\"; known: {}", STUDIES.join(", ")).into());
    }
    let ctx = GpuContext::new()?;
    println!(
        "kiln accuracy on {}{}",
        ctx.describe(),
        if args.quick { " (quick)" } else { "" }
    );
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    for name in &args.studies {
        let start = std::time::Instant::now();
        for study in run_study(&ctx, name, args.quick)? {
            print_study(&study);
            let csv = write_csv(&study, &args.output)
                .map_err(|e| format!("{}: {e}", args.output.display()))?;
            let charts = write_charts(&study, &args.output)?;
            println!(
                "wrote {}{}",
                csv.display(),
                charts
                    .iter()
                    .map(|c| format!(", {}", c.display()))
                    .collect::<String>()
            );
        }
        println!("({name}: {:.0} s)", start.elapsed().as_secs_f64());
    }
    Ok(())
}

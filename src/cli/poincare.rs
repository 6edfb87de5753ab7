//! `kiln poincare`: the Poincaré section of Khakhar's continuum flow in a half-filled tumbler
//! (eqs. 2.46–2.51) as PNG and CSV — of a shape given on the command line or of a tumbler
//! scenario's cross-section.

use std::path::PathBuf;

use kiln::analysis::khakhar::{
    poincare_section, FlowModel, Shape, REFERENCE_KAPPA, STEPS_PER_PERIOD,
};

/// The options of `kiln poincare`.
#[derive(clap::Args)]
pub struct PoincareArgs {
    /// A tumbler scenario: its cross-section (shape and aspect ratio).
    #[arg(long, conflicts_with_all = ["shape", "aspect"])]
    pub scenario: Option<PathBuf>,
    /// circle | ellipse | square | rectangle
    #[arg(long)]
    pub shape: Option<String>,
    /// Minor/major axis ratio B̄ of an ellipse or rectangle.
    #[arg(long)]
    pub aspect: Option<f64>,
    /// The flowing layer's thickness ratio κ = ζ0/L.
    #[arg(long, default_value_t = REFERENCE_KAPPA)]
    pub kappa: f64,
    /// Tracers, seeded on a regular grid over the bed.
    #[arg(long, default_value_t = 120)]
    pub tracers: usize,
    /// Periods of the flow (half revolutions) each tracer is followed.
    #[arg(long, default_value_t = 200)]
    pub periods: usize,
    /// Angle between the free surface and the major axis at t = 0 [degrees].
    #[arg(long, default_value_t = 0.0)]
    pub initial_angle: f64,
    /// Draw the section with the surface tilted by this angle, falling to the right, as kiln's
    /// axial images show a rolling bed (its dynamic angle of repose) [degrees].
    #[arg(long, default_value_t = 0.0)]
    pub tilt: f64,
    /// Output PNG (the CSV is written beside it).
    #[arg(long, default_value = "poincare.png")]
    pub out: PathBuf,
}

fn shape_of(args: &PoincareArgs) -> Result<Shape, String> {
    if let Some(path) = &args.scenario {
        let scene = kiln::scene::load_scene(path).map_err(|e| e.to_string())?;
        return match scene.container {
            kiln::scene::Container::Tumbler { shape, .. } => Ok(match shape {
                kiln::scene::Shape::Circle => Shape::Circle,
                kiln::scene::Shape::Square => Shape::Rectangle { aspect: 1.0 },
                kiln::scene::Shape::Ellipse { aspect } => Shape::Ellipse { aspect },
            }),
            _ => Err(format!("{}: not a tumbler", path.display())),
        };
    }
    let aspect = |default: Option<f64>| match args.aspect.or(default) {
        Some(a) if a.is_finite() && a > 0.0 && a <= 1.0 => Ok(a),
        Some(a) => Err(format!(
            "--aspect {a}: expected a minor/major ratio in (0, 1]"
        )),
        None => Err("--aspect B is needed for an ellipse or rectangle".to_owned()),
    };
    match args.shape.as_deref().unwrap_or("circle") {
        "circle" => Ok(Shape::Circle),
        "square" => Ok(Shape::Rectangle { aspect: 1.0 }),
        "ellipse" => Ok(Shape::Ellipse {
            aspect: aspect(None)?,
        }),
        "rectangle" => Ok(Shape::Rectangle {
            aspect: aspect(None)?,
        }),
        other => Err(format!(
            "--shape {other}: expected circle, ellipse, square or rectangle"
        )),
    }
}

pub fn poincare(args: PoincareArgs) -> Result<(), Box<dyn std::error::Error>> {
    let shape = shape_of(&args)?;
    if !(args.kappa.is_finite() && args.kappa > 0.0 && args.kappa < 1.0) {
        return Err(format!("--kappa {}: expected a ratio in (0, 1)", args.kappa).into());
    }
    if args.tracers == 0 || args.periods == 0 {
        return Err("--tracers and --periods must be at least 1".into());
    }
    let model = FlowModel {
        shape,
        kappa: args.kappa,
        initial_angle: args.initial_angle.to_radians(),
    };
    let seeds = model.seed_tracers(args.tracers);
    let start = std::time::Instant::now();
    let section = poincare_section(model, &seeds, args.periods, STEPS_PER_PERIOD);
    let name = match shape {
        Shape::Circle => "circle".to_owned(),
        Shape::Ellipse { aspect } => format!("ellipse B = {aspect}"),
        Shape::Rectangle { aspect: 1.0 } => "square".to_owned(),
        Shape::Rectangle { aspect } => format!("rectangle B = {aspect}"),
    };
    let title = format!(
        "Poincare: {name}, kappa {}, {} tracers x {} periods",
        args.kappa,
        seeds.len(),
        args.periods
    );
    kiln::render::poincare::poincare_png(&args.out, &section, args.tilt.to_radians(), 900, &title)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    let csv = args.out.with_extension("csv");
    kiln::render::poincare::poincare_csv(&csv, &section)
        .map_err(|e| format!("{}: {e}", csv.display()))?;
    println!(
        "{name}: {} tracers x {} periods ({} RK4 steps each, {:.1} s) -> {}, {}",
        seeds.len(),
        args.periods,
        STEPS_PER_PERIOD,
        start.elapsed().as_secs_f64(),
        args.out.display(),
        csv.display()
    );
    Ok(())
}

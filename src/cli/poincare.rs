//! `kiln poincare`: the Poincaré section of Khakhar's continuum flow in a half-filled tumbler
//! (eqs. 2.46–2.51) as PNG and CSV — of a shape given on the command line or of a tumbler
//! scenario's cross-section. The model holds for half-filled convex tumblers symmetric under a
//! half turn (circle, ellipse, rectangle); other fills are refused.

use std::path::PathBuf;

use kiln::analysis::khakhar::{
    poincare_section, FlowModel, Shape, REFERENCE_KAPPA, STEPS_PER_PERIOD,
};

/// The options of `kiln poincare`.
#[derive(clap::Args)]
pub struct PoincareArgs {
    /// A tumbler scenario: its cross-section (shape and aspect ratio).
    #[arg(long, conflicts_with_all = ["shape", "aspect", "state"])]
    pub scenario: Option<PathBuf>,
    /// A heated tumbler's state file: Fig. 44's panel set — the section of its cross-section at
    /// its phase, tilted to its fitted free surface | its temperature snapshot | its
    /// depth-averaged temperature map, both from T0 to TW.
    #[arg(long, conflicts_with_all = ["shape", "aspect", "tilt", "initial_angle"])]
    pub state: Option<PathBuf>,
    /// circle | ellipse | square | rectangle
    #[arg(long)]
    pub shape: Option<String>,
    /// Minor/major axis ratio B̄ of an ellipse or rectangle.
    #[arg(long)]
    pub aspect: Option<f64>,
    /// The flowing layer's thickness ratio κ = ζ0/L, in (0, 0.5].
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
    /// With --state: the (T − T0)/(TW − T0) at the top of both thermal panels' colour bar, in
    /// (0, 1]; below 1 a bed that has barely warmed shows its pattern.
    #[arg(long, default_value_t = 1.0, requires = "state")]
    pub scaled_top: f64,
    /// With --state: the thermal panels show the companion temperature field
    /// ([heat.companion]) instead of the scene's own.
    #[arg(long, requires = "state")]
    pub companion: bool,
    /// Output PNG (the CSV is written beside it).
    #[arg(long, default_value = "poincare.png")]
    pub out: PathBuf,
}

/// The model's cross-section of a tumbler scene, refused outside the model's assumptions.
fn scene_shape(scene: &kiln::scene::Scene, path: &std::path::Path) -> Result<Shape, String> {
    if (scene.fill.level - 0.5).abs() > 1e-9 {
        return Err(format!(
            "{}: fill.level = {}: Khakhar's model is of a half-filled tumbler (its free surface through the centroid); set fill.level = 0.5",
            path.display(),
            scene.fill.level
        ));
    }
    match scene.container {
        kiln::scene::Container::Tumbler { shape, .. } => Ok(match shape {
            kiln::scene::Shape::Circle => Shape::Circle,
            kiln::scene::Shape::Square => Shape::Rectangle { aspect: 1.0 },
            kiln::scene::Shape::Ellipse { aspect } => Shape::Ellipse { aspect },
        }),
        _ => Err(format!("{}: not a tumbler", path.display())),
    }
}

fn shape_of(args: &PoincareArgs) -> Result<Shape, String> {
    if let Some(path) = &args.scenario {
        let scene = kiln::scene::load_scene(path).map_err(|e| e.to_string())?;
        return scene_shape(&scene, path);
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
    if let Some(why) = kiln::scene::output::scaled_top_refusal(
        args.scaled_top,
        kiln::scene::output::TemperatureScale::Walls,
    ) {
        return Err(format!("--scaled-top {}: {why}", args.scaled_top).into());
    }
    if let Some(state) = &args.state {
        return panels(&args, state);
    }
    let shape = shape_of(&args)?;
    if !(args.kappa.is_finite() && args.kappa > 0.0 && args.kappa <= 0.5) {
        return Err(format!(
            "--kappa {}: expected a layer thickness ratio in (0, 0.5] (the reference: 0.15)",
            args.kappa
        )
        .into());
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

/// Fig. 44's panel set for a heated tumbler's state.
fn panels(args: &PoincareArgs, path: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    use kiln::render::{Coloring, RenderOptions, TemperatureScale};
    let mut file = kiln::run::read_state_file(path, None)?;
    let mut scene = kiln::scene::parse_scene(&file.scenario, path)?;
    kiln::run::check_belongs(path, &file, &scene)?;
    let shape = scene_shape(&scene, path)?;
    if args.companion {
        super::show_companion(path, &mut scene, &mut file.state.particles)?;
    }
    if scene
        .heat
        .as_ref()
        .is_none_or(|h| h.wall_temperature.is_none())
    {
        return Err(format!(
            "{}: the panels show temperatures from T0 to TW; this run held no wall at a temperature",
            path.display()
        )
        .into());
    }
    let fit = kiln::run::fitted_surface(&scene, &file.state)
        .ok_or_else(|| format!("{}: no free surface to fit in this state", path.display()))?;
    // The surface falls to the right by χ; the drum has turned θ clockwise from rest, so its
    // major axis lies ϑ = θ − χ clockwise from the surface: the section is sampled at that phase.
    let chi = -fit.angle_deg.to_radians();
    let theta = scene.container_angle(file.state.step);
    let model = FlowModel {
        shape,
        kappa: args.kappa,
        initial_angle: (theta - chi).rem_euclid(std::f64::consts::PI),
    };
    let seeds = model.seed_tracers(args.tracers);
    let section = poincare_section(model, &seeds, args.periods, STEPS_PER_PERIOD);
    let height = 600;
    let title = format!(
        "Poincare, kappa {}, {} x {}",
        args.kappa,
        seeds.len(),
        args.periods
    );
    let poincare = kiln::render::poincare::poincare_image(
        &section,
        chi,
        height - kiln::render::poincare::image_height(0),
        &title,
    );
    let opts = RenderOptions {
        width: 800,
        height,
        coloring: Coloring::Temperature,
        temperature_scale: TemperatureScale::Walls,
        scaled_top: args.scaled_top,
        ..RenderOptions::default()
    };
    let ctx = kiln::gpu::GpuContext::new()?;
    let renderer = kiln::render::Renderer::new(&ctx);
    let snapshot = renderer.render(&ctx, &scene, &file.state, &opts)?;
    let map = renderer.render(
        &ctx,
        &scene,
        &file.state,
        &RenderOptions {
            field_map: true,
            ..opts
        },
    )?;
    let out = kiln::render::poincare::panel_set(&[poincare, snapshot, map]);
    out.save(&args.out)
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    println!(
        "{}: surface at {:.1} deg, drum turned {:.2} rev; {} tracers x {} periods -> {}",
        scene.name,
        chi.to_degrees(),
        theta / std::f64::consts::TAU,
        seeds.len(),
        args.periods,
        args.out.display()
    );
    Ok(())
}

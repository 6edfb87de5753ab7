//! `kiln render`: a state file to a PNG image, offscreen.

use std::path::PathBuf;

use kiln::gpu::GpuContext;

/// The options of `kiln render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// State file (state.json).
    pub state: PathBuf,
    /// Output PNG; default beside the state file, named after the colouring.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// species | speed | orientation | temperature (heated runs)
    #[arg(long, default_value = "species")]
    pub color: String,
    /// axial | oblique
    #[arg(long, default_value = "axial")]
    pub view: String,
    /// Image size WIDTHxHEIGHT in pixels.
    #[arg(long, default_value = "1280x960")]
    pub size: String,
    /// Leave the wall particles out.
    #[arg(long)]
    pub hide_walls: bool,
    /// Keep only a slab this many particle diameters thick around the axial middle.
    #[arg(long)]
    pub slice: Option<f64>,
    /// Draw the colouring's quantity averaged over depth in particle-sized cells.
    #[arg(long)]
    pub field_map: bool,
    /// Temperature colour bar: bed (its own range) | walls (T0 to TW, dimensionless).
    #[arg(long, default_value = "bed")]
    pub temperature_scale: String,
    /// With the walls' scale: the (T − T0)/(TW − T0) at the top of the colour bar, in (0, 1].
    #[arg(long, default_value_t = 1.0)]
    pub scaled_top: f64,
    /// Colour by the companion temperature field ([heat.companion]) instead of the scene's own.
    #[arg(long)]
    pub companion: bool,
}

pub fn render(args: RenderArgs) -> Result<(), Box<dyn std::error::Error>> {
    let RenderArgs {
        state,
        out,
        color,
        view,
        size,
        hide_walls,
        slice,
        field_map,
        temperature_scale,
        scaled_top,
        companion,
    } = args;
    let mut file = kiln::run::read_state_file(&state, None)?;
    if file.scenario.is_empty() {
        return Err(format!(
            "{}: the state file carries no scenario text (written by an older kiln)",
            state.display()
        )
        .into());
    }
    let mut scene = kiln::scene::parse_scene(&file.scenario, &state)?;
    kiln::run::check_belongs(&state, &file, &scene)?;
    if companion {
        super::show_companion(&state, &mut scene, &mut file.state.particles)?;
    }
    let (width, height) = parse_size(&size)?;
    if let Some(s) = slice {
        if !(s.is_finite() && s > 0.0) {
            return Err(format!(
                "--slice {s}: expected a positive thickness in particle diameters"
            )
            .into());
        }
    }
    let opts = kiln::render::RenderOptions {
        width,
        height,
        coloring: color.parse()?,
        view: view.parse()?,
        show_walls: !hide_walls,
        slice_thickness: slice.map(|s| s * 2.0 * scene.max_radius()),
        field_map,
        temperature_scale: temperature_scale.parse()?,
        scaled_top,
    };
    if opts.temperature_scale == kiln::render::TemperatureScale::Walls
        && scene
            .heat
            .as_ref()
            .is_none_or(|h| h.wall_temperature.is_none())
    {
        return Err("--temperature-scale walls: this run held no wall at a temperature (heat.wall_temperature); use bed".into());
    }
    if let Some(why) =
        kiln::scene::output::scaled_top_refusal(opts.scaled_top, opts.temperature_scale)
    {
        return Err(format!("--scaled-top {scaled_top}: {why}").into());
    }
    if opts.field_map && opts.view != kiln::render::View::Axial {
        return Err("--field-map draws a cross-section: use --view axial".into());
    }
    if opts.coloring == kiln::render::Coloring::Temperature
        && file.state.particles.temperature.is_empty()
    {
        return Err(format!(
            "--color temperature: {} holds no temperatures (its scene has no [heat] table); use species, speed or orientation",
            state.display()
        )
        .into());
    }
    if opts.coloring == kiln::render::Coloring::Orientation && !scene.tracks_orientation() {
        eprintln!("note: this run did not advance orientations (its scene has no orientation image), so faces show the initial orientation; add an [[output.image]] with color = \"orientation\" to track them");
    }
    let ctx = GpuContext::new()?;
    let img = kiln::render::Renderer::new(&ctx).render(&ctx, &scene, &file.state, &opts)?;
    let out = out.unwrap_or_else(|| state.with_file_name(format!("{}_{color}.png", scene.name)));
    img.save(&out)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    println!(
        "wrote {} ({width}x{height}, {color}, {view}, step {})",
        out.display(),
        file.state.step
    );
    Ok(())
}

/// Parses "WIDTHxHEIGHT" with each side in 64..=MAX_IMAGE_SIDE.
fn parse_size(size: &str) -> Result<(u32, u32), String> {
    let max = kiln::render::MAX_IMAGE_SIDE;
    let bad = || format!("--size {size}: expected WIDTHxHEIGHT, each side 64..={max} pixels");
    let (w, h) = size.split_once('x').ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(64..=max).contains(&w) || !(64..=max).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

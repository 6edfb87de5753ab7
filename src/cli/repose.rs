//! `kiln repose`: the angle of repose of a state file — a hopper's heap slope or a tumbler's
//! free surface, fitted as at the end of a run — printed and drawn on the state.

use std::path::PathBuf;

/// The options of `kiln repose`.
#[derive(clap::Args)]
pub struct ReposeArgs {
    /// State file (state.json or checkpoint.json) of a hopper or tumbler run.
    pub state: PathBuf,
    /// Output PNG; default `surface.png` beside the state file.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn repose(args: ReposeArgs) -> Result<(), Box<dyn std::error::Error>> {
    let file = kiln::run::read_state_file(&args.state, None)?;
    let scene = kiln::scene::parse_scene(&file.scenario, &args.state)?;
    kiln::run::check_belongs(&args.state, &file, &scene)?;
    let Some(fit) = kiln::run::fitted_surface(&scene, &file.state) else {
        if let Some(face) = kiln::run::heap_range(&scene).and_then(|range| {
            kiln::analysis::repose::steepest_face(
                &file.state.particles,
                2.0 * scene.max_radius(),
                range,
                0.0,
            )
        }) {
            return Err(format!(
                "{}: no slope to fit: the heap stands with a face of at least {face:.0} deg (it falls within fewer than {} columns)",
                args.state.display(),
                kiln::analysis::repose::MIN_COLUMNS
            )
            .into());
        }
        return Err(format!(
            "{}: no surface to fit (a hopper or tumbler state with grains in at least {} columns is needed)",
            args.state.display(),
            kiln::analysis::repose::MIN_COLUMNS
        )
        .into());
    };
    let what = match scene.container {
        kiln::scene::Container::Hopper { .. } => "static angle of repose",
        _ => "free-surface angle",
    };
    println!("{what} {fit}");
    let out = args
        .out
        .unwrap_or_else(|| args.state.with_file_name("surface.png"));
    if out.extension().and_then(|e| e.to_str()) != Some("png") {
        return Err(format!(
            "--out {}: expected a file name ending in .png",
            out.display()
        )
        .into());
    }
    let ctx = kiln::gpu::GpuContext::new()?;
    let renderer = kiln::render::Renderer::new(&ctx);
    let label = format!("{what} {:.1} deg", fit.angle_deg.abs());
    let img = kiln::run::surface_image(&ctx, &renderer, &scene, &file.state, &fit, label)?;
    img.save(&out)
        .map_err(|e| format!("{}: {e}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(())
}

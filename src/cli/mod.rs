//! The commands of the `kiln` binary, one file each; each parses nothing itself (clap does, in
//! `main.rs`) and calls the library's stages. `bench` and `accuracy` are library modules
//! (`kiln::bench`, `kiln::accuracy`) called directly.

pub mod bond;
pub mod check;
pub mod export;
pub mod info;
pub mod poincare;
pub mod render;
pub mod repose;
pub mod run;
pub mod study;
pub mod sweep;

/// A command's folder: `out` if given, else `out/<the scenario's name>_<suffix>`.
pub fn default_folder(
    text: &str,
    suffix: &str,
    out: Option<&std::path::Path>,
) -> std::path::PathBuf {
    out.map(std::path::Path::to_owned).unwrap_or_else(|| {
        let name = text
            .parse::<toml::Table>()
            .ok()
            .and_then(|t| t.get("name").and_then(|n| n.as_str()).map(str::to_owned))
            .unwrap_or_else(|| suffix.into());
        std::path::PathBuf::from("out").join(format!("{name}_{suffix}"))
    })
}

/// A flag that Ctrl-C, SIGTERM or SIGHUP sets: runs stop at their next batch, writing state.
pub fn interrupt_flag() -> Result<std::sync::Arc<std::sync::atomic::AtomicBool>, ctrlc::Error> {
    let interrupt = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = interrupt.clone();
    ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::Relaxed))?;
    Ok(interrupt)
}

/// Options of one of several runs of a command: resumed from its folder's newest state if it
/// has one, stopped by `interrupt`.
pub fn continuing(
    scene: &kiln::scene::Scene,
    interrupt: &std::sync::Arc<std::sync::atomic::AtomicBool>,
    quiet: bool,
) -> kiln::run::RunOptions {
    kiln::run::RunOptions {
        resume: kiln::run::has_state(scene).then_some(kiln::run::Resume::Latest),
        interrupt: Some(interrupt.clone()),
        progress: !quiet,
        ..Default::default()
    }
}

/// Whether a scene's folder holds the summary of a run that finished it: complete, and as long
/// as the scene now asks (a study or sweep run again with more revolutions goes on from its
/// states), or ended early because a hopper's flow stopped.
pub fn finished(scene: &kiln::scene::Scene) -> bool {
    kiln::run::Observables::read(&scene.output).is_some_and(|o| {
        o.complete && (o.steps >= scene.time.total_steps || o.flow_stopped_s.is_some())
    })
}

/// `--companion`: the state's companion temperature field shown in place of the scene's own,
/// and the scene named after it, so images say which field they show.
pub fn show_companion(
    path: &std::path::Path,
    scene: &mut kiln::scene::Scene,
    particles: &mut kiln::state::Particles,
) -> Result<(), String> {
    let label = scene.companion().map(|c| c.label.clone());
    let refused = |why: &str| format!("{}: --companion: {why}", path.display());
    let label = label.ok_or_else(|| refused("the scene has no [heat.companion]"))?;
    particles.show_companion().map_err(refused)?;
    scene.name = format!("{} ({label} field)", scene.name);
    Ok(())
}

//! `kiln check`: what a scenario describes and the limits its time step meets, without running.

use std::path::Path;

use kiln::scene::load_scene_with;

pub fn check(
    scenario: &Path,
    set: &[kiln::scene::Override],
) -> Result<(), Box<dyn std::error::Error>> {
    if has_sweep(scenario) {
        return check_sweep(scenario, set);
    }
    let scene = load_scene_with(scenario, set)?;
    kiln::run::check_path_lengths(&scene)?;
    // Memory first: a scene too large for this machine is refused before anything is built.
    let ctx = kiln::gpu::GpuContext::new().ok();
    let estimate = kiln::gpu::memory::check_scene(&scene, ctx.as_ref().map(|c| &c.limits))?;
    let particles = kiln::setup::initial_particles(&scene)?;
    let estimate = estimate.unwrap_or_else(|| {
        kiln::gpu::memory::MemoryEstimate::new(kiln::gpu::memory::Layout::of_scene(
            &scene,
            particles.n_free as u64,
            (particles.len() - particles.n_free) as u64,
        ))
    });
    let t = &scene.time;
    println!(
        "{}: {} free particles, {} wall particles",
        scene.name,
        particles.n_free,
        particles.len() - particles.n_free
    );
    // Shares are ratios: say what they come to, and what the fill made of them.
    let total: f64 = scene.species.iter().map(|s| s.share).sum();
    if scene.species.len() > 1 && total > 0.0 {
        let parts: Vec<String> = scene
            .species
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let count = particles.body[..particles.n_free]
                    .iter()
                    .filter(|&&b| b as usize == k)
                    .count();
                format!(
                    "{} {:.1} % of the bed volume ({count} particles)",
                    s.name,
                    100.0 * s.share / total
                )
            })
            .collect();
        println!("species (shares normalised): {}", parts.join(", "));
    }
    if !scene.planes.is_empty() {
        let names: Vec<String> = scene
            .planes
            .iter()
            .map(|p| {
                let shape = if p.rectangle.is_some() {
                    "rectangle"
                } else {
                    "plane"
                };
                let moving = if p.moves() { ", moving" } else { "" };
                format!("{} ({shape}{moving})", p.name)
            })
            .collect();
        println!("planar walls: {}", names.join(", "));
    }
    println!(
        "dt = {:.3e} s (limit {:.3e} s), {} steps ({} settling), statistics every {} steps",
        t.dt, t.dt_limit, t.total_steps, t.settle_steps, t.stats_every
    );
    if let Some(limit) = t.thermal_dt_limit {
        println!("heat: thermal time-step limit (eq. 2.35) {limit:.3e} s");
    }
    if let Some(limit) = t.neck_dt_limit {
        println!(
            "adhesion: time-step limit resolving the JKR neck in {} steps {limit:.3e} s",
            kiln::laws::timestep::NECK_STEPS
        );
    }
    print_memory(&estimate, ctx.as_ref());
    let bonds = kiln::analysis::bond::scene_bond_numbers(&scene);
    if !bonds.is_empty() {
        let list: Vec<String> = bonds
            .iter()
            .map(|(pair, bo)| format!("{pair} {bo:.3}"))
            .collect();
        println!(
            "granular Bond numbers Bo_vdw (eq. 3.1): {}",
            list.join(", ")
        );
    }
    if let Some(b) = kiln::analysis::bond::scene_binary_bond(&scene) {
        let state = if b.predicts_mixing() {
            "mixed (the unlike pair binds strongest)"
        } else {
            "segregated"
        };
        println!("binary prediction (eqs. 3.2-3.3): R1 = Bo11/Bo12 = {:.3}, R2 = Bo22/Bo12 = {:.3}: {state}", b.ratio_1, b.ratio_2);
    }
    kiln::run::check_time_step(&scene, false)?;
    Ok(())
}

fn print_memory(e: &kiln::gpu::memory::MemoryEstimate, ctx: Option<&kiln::gpu::GpuContext>) {
    use kiln::gpu::memory::{available_host_memory, human_bytes};
    println!(
        "memory: device {} ({:.0} bytes per free particle, with room for {:.1} pairs each; a denser bed grows them), largest buffer {} {}; host peak about {}{}",
        human_bytes(e.device),
        e.device_per_particle(),
        e.layout.pair_capacity as f64 / e.layout.n_free.max(1) as f64,
        e.largest.0.name(),
        human_bytes(e.largest.1),
        human_bytes(e.host),
        available_host_memory()
            .map(|a| format!(" of {} available", human_bytes(a)))
            .unwrap_or_default()
    );
    match ctx {
        Some(ctx) => println!(
            "adapter {}: one binding holds {}, so about {} free particles of this scene fit",
            ctx.describe(),
            human_bytes(
                ctx.limits
                    .max_storage_buffer_binding_size
                    .min(ctx.limits.max_buffer_size)
            ),
            e.largest_fitting(&ctx.limits)
        ),
        None => println!("no GPU adapter found: the adapter's limits were not checked"),
    }
}

/// Whether the scenario file has a `[sweep]` table (an unreadable file is left to the loader).
fn has_sweep(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .is_some_and(|t| t.contains_key("sweep"))
}

/// `kiln check` of a sweep: every variant validated and sized (what `kiln sweep` would run),
/// one line each.
fn check_sweep(
    path: &Path,
    set: &[kiln::scene::Override],
) -> Result<(), Box<dyn std::error::Error>> {
    if !set.is_empty() {
        return Err("--set with a [sweep] scenario: put the key in the sweep's table (or [sweep] base keys) instead".into());
    }
    let plan = kiln::sweep::SweepPlan::load(path)?;
    let scenes = plan.scenes(Path::new("out"))?;
    println!("{}: a sweep of {} variants", path.display(), scenes.len());
    for (variant, scene, _) in &scenes {
        kiln::gpu::memory::check_scene(scene, None)?;
        let (free, walls) = kiln::setup::planned_counts(scene);
        let t = &scene.time;
        println!(
            "  {}: {} free particles, {walls} wall particles, dt = {:.3e} s, {} steps",
            variant.name,
            free.map_or("?".to_owned(), |n| n.to_string()),
            t.dt,
            t.total_steps
        );
    }
    println!("run them with: kiln sweep {}", path.display());
    Ok(())
}

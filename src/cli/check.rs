//! `kiln check`: what a scenario describes and the limits its time step meets, without running.

use std::path::Path;

use kiln::scene::load_scene;

pub fn check(scenario: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let scene = load_scene(scenario)?;
    let particles = kiln::setup::initial_particles(&scene)?;
    let t = &scene.time;
    println!(
        "{}: {} free particles, {} wall particles",
        scene.name,
        particles.n_free,
        particles.len() - particles.n_free
    );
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

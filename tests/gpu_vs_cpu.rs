//! The GPU (f32, lavapipe on CI) against the f64 CPU reference running the same contact laws.

mod common;

use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;

/// Steps both simulations one step at a time and compares the two particles every step.
fn compare_collision(speed: f64, angle: f64, yield_stress: Option<f64>) {
    let text = common::collision_text(
        speed,
        angle,
        yield_stress,
        0.35,
        "\"auto\"\ndt_fraction = 0.01",
    );
    let scene = common::scene(&text);
    let state = common::initial_state(&scene);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    let mut cpu = CpuSimulation::new(&scene, &state);
    let dt = scene.time.dt;
    let mass = 2650.0 * 4.0 / 3.0 * std::f64::consts::PI * 1.0e-12;
    let (mut peak_overlap, mut peak_force, mut steps_in_contact) = (0.0f64, 0.0f64, 0);
    let mut worst = [0.0f64; 3];
    let mut v_prev = (state.particles.velocity[0], state.particles.velocity[0]);
    for step in 1..=400u64 {
        cpu.step();
        gpu.advance_to(step).unwrap();
        let g = gpu.read_state().unwrap().particles;
        let c = &cpu.state().particles;
        let overlap = |p: &kiln::state::Particles| {
            p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).length()
        };
        let (og, oc) = (overlap(&g), overlap(c));
        // Contact force on particle 0 from its velocity change (same definition for both).
        let (fg, fc) = (
            (g.velocity[0] - v_prev.0) * mass / dt,
            (c.velocity[0] - v_prev.1) * mass / dt,
        );
        v_prev = (g.velocity[0], c.velocity[0]);
        peak_overlap = peak_overlap.max(oc);
        peak_force = peak_force.max(fc.length());
        if oc > 0.0 || og > 0.0 {
            // After separation the gap grows by the (tiny) speed difference times the time
            // since; only the contact is compared.
            steps_in_contact += 1;
            worst[0] = worst[0].max((og - oc).abs());
        }
        worst[1] = worst[1].max((g.velocity[0] - c.velocity[0]).length());
        worst[2] = worst[2].max((fg - fc).length());
    }
    eprintln!(
        "collision v={speed} angle={angle}: max |Δoverlap| = {:.2e} of peak, |Δv| = {:.2e} of v, |ΔF| = {:.2e} of peak",
        worst[0] / peak_overlap, worst[1] / speed, worst[2] / peak_force
    );
    assert!(
        steps_in_contact > 50,
        "the particles should collide ({steps_in_contact} steps in contact)"
    );
    // f32 positions of 1e-4 m carry 6e-12 m of rounding, 5e-5 of the 1e-7 m peak overlap; a
    // hundred contact steps accumulate ~1e-3 of it. Velocities and forces inherit the same.
    assert!(
        worst[0] < 2e-3 * peak_overlap,
        "overlap differs by {:e} m (peak {peak_overlap:e} m)",
        worst[0]
    );
    assert!(
        worst[1] < 2e-3 * speed,
        "velocity differs by {:e} m/s",
        worst[1]
    );
    assert!(
        worst[2] < 5e-3 * peak_force,
        "force differs by {:e} N (peak {peak_force:e} N)",
        worst[2]
    );
}

#[test]
fn head_on_elastic_collision_matches_cpu_reference() {
    compare_collision(0.5, 0.0, None);
}

#[test]
fn oblique_plastic_collision_matches_cpu_reference() {
    compare_collision(0.5, 45.0, Some(0.4e9));
}

fn small_drum_text() -> String {
    format!(
        r#"
name = "drum_tiny"
{bead}yield_stress = 1.0e6
[[species]]
name = "small"
material = "bead"
radius = 0.001
share = 0.5
[[species]]
name = "large"
material = "bead"
radius = 0.00115
share = 0.5
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 12
length_d = 3
rpm = 30
[fill]
level = 0.4
arrangement = "left_right"
[time]
dt = 1.0e-5
settle = 0.03
duration = 0.03
stats_interval = 0.005
"#,
        bead = common::SOFT_BEAD
    )
}

#[test]
fn small_drum_settling_and_tumbling_matches_cpu_reference() {
    let scene = common::scene(&small_drum_text());
    let state = common::initial_state(&scene);
    assert!(
        state.particles.n_free > 100,
        "{} particles",
        state.particles.n_free
    );
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    let mut cpu = CpuSimulation::new(&scene, &state);
    // Trajectories over a short window: free fall from the lattice, then the first impacts.
    // Contacts amplify f32 rounding exponentially, so the window stops before it matters.
    let window = 600;
    cpu.advance_to(window);
    gpu.advance_to(window).unwrap();
    let (g, c) = (
        gpu.read_state().unwrap().particles,
        cpu.state().particles.clone(),
    );
    let worst = (0..c.n_free)
        .map(|i| (g.position[i] - c.position[i]).length())
        .fold(0.0, f64::max);
    eprintln!(
        "drum: {} particles, worst position difference after {window} steps {worst:.2e} m",
        c.n_free
    );
    // 1e-7 m is 5e-5 d: far below any contact overlap yet far above f32 rounding (1e-10 m here).
    assert!(
        worst < 1.0e-7,
        "positions differ by up to {worst:e} m after {window} steps"
    );

    // Statistics after settling and tumbling: kinetic energy (averaged over the second half of
    // the tumbling, every 100 steps) and bed height.
    let end = scene.time.total_steps;
    let from = end - (end - scene.time.settle_steps) / 2;
    let (mut ke_gpu, mut ke_cpu, mut samples) = (0.0, 0.0, 0.0);
    let (mut contacts_gpu, mut contacts_cpu) = (0.0, 0.0);
    let mut at = window;
    while at < end {
        at = (at + 100).min(end);
        cpu.advance_to(at);
        gpu.advance_to(at).unwrap();
        if at > from {
            let (g, c) = (gpu.stats(), cpu.stats());
            ke_gpu += g.kinetic_translational;
            ke_cpu += c.kinetic_translational;
            contacts_gpu += g.contacts as f64;
            contacts_cpu += c.contacts as f64;
            samples += 1.0;
        }
    }
    let (ke_gpu, ke_cpu) = (ke_gpu / samples, ke_cpu / samples);
    let gs = gpu.stats();
    let cs = cpu.stats();
    assert_eq!(gs.step, cs.step);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-30);
    // The bed is a near-rigid body in the rotating drum: its height is set by the fill, not by
    // chaotic detail; 2 % of the drum radius is 0.24 d.
    let radius = 0.5 * 12.0 * 0.0023;
    assert!(
        (gs.com_y - cs.com_y).abs() < 0.02 * radius,
        "bed height {} vs {}",
        gs.com_y,
        cs.com_y
    );
    assert!(
        (gs.com_x - cs.com_x).abs() < 0.05 * radius,
        "bed x {} vs {}",
        gs.com_x,
        cs.com_x
    );
    // Kinetic energy of the bed: by now the two runs have diverged chaotically (f32 against f64
    // rounding, amplified in every avalanche), so it is compared as a bed statistic — its mean
    // over the second half of the tumbling — within 10 % (a single instant of a bed of ~150
    // moving particles fluctuates by 10-25 % between the two).
    eprintln!("mean KE over {samples} samples: GPU {ke_gpu:.4e}, CPU {ke_cpu:.4e} J");
    assert!(rel(ke_gpu, ke_cpu) < 0.1, "mean KE {ke_gpu} vs {ke_cpu}");
    // Open contacts, likewise their mean (an instant differs by up to 12 %).
    let contacts = (contacts_gpu / samples, contacts_cpu / samples);
    eprintln!("drum at step {end}: GPU com ({:.5}, {:.5}) KE {:.3e} contacts {}; CPU com ({:.5}, {:.5}) KE {:.3e} contacts {}", gs.com_x, gs.com_y, gs.kinetic_translational, gs.contacts, cs.com_x, cs.com_y, cs.kinetic_translational, cs.contacts);
    assert!(rel(contacts.0, contacts.1) < 0.1, "contacts {contacts:?}");
}

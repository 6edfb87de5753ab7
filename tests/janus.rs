//! Janus contacts (chapter 4): each face pair pulls off at the JKR force of its own surface
//! energy (F_c = 3πΓR*, Γ of a face pair by the combining rule √(Γ_A Γ_B)); turning a particle
//! over switches the pair a new contact forms with, while an open contact keeps the faces it
//! formed with (`laws::janus`); the GPU follows the CPU reference step by step.

mod common;

use std::f64::consts::PI;

use glam::{DQuat, DVec3};
use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;
use kiln::materials::Face;
use kiln::state::SimState;

use common::quartz::r_star;

const GAMMA_A: f64 = 0.2;
const GAMMA_B: f64 = 0.05;

/// Two 100 µm Janus quartz spheres meeting head-on along x at 0.05 m/s (above the sticking
/// velocity of every face pair, so each contact loads, unloads through −F_c and breaks).
fn scene(dt: &str) -> kiln::scene::Scene {
    let text = common::collision_text(0.05, 0.0, None, 0.35, dt)
        .replace(
            "[container]",
            &format!(
                "[species.janus]\nface_a = {{ surface_energy = {GAMMA_A} }}\nface_b = {{ surface_energy = {GAMMA_B} }}\n[container]"
            ),
        )
        .replace("gap = 0.0002", "gap = 1.0e-8")
        .replace("duration = 2.0e-6", "duration = 4.0e-5");
    common::scene(&text)
}

/// Orientation whose face axis points along `axis`.
fn facing(axis: DVec3) -> DQuat {
    DQuat::from_rotation_arc(DVec3::Z, axis)
}

/// The start with particle 0 (at −x, moving +x) showing `left` and particle 1 `right` to the
/// other.
fn start(scene: &kiln::scene::Scene, left: Face, right: Face) -> SimState {
    let mut state = common::initial_state(scene);
    let toward = |face: Face, dir: DVec3| if face == Face::A { dir } else { -dir };
    state.particles.orientation[0] = facing(toward(left, DVec3::X));
    state.particles.orientation[1] = facing(toward(right, -DVec3::X));
    state
}

/// The most tensile normal force of the contact (the pull-off force, as a positive number),
/// and the faces its history recorded.
fn pull_off(sim: &mut CpuSimulation, steps: u64) -> (f64, Option<[Face; 2]>) {
    let (mut tensile, mut faces) = (0.0f64, None);
    for _ in 0..steps {
        let rec = sim.step();
        // Force on particle 0 along +x: tension pulls it towards 1.
        tensile = tensile.max(rec.force.x);
        if let Some(h) = sim.pair_history(0, 1) {
            faces = Some(h.faces);
        }
    }
    (tensile, faces)
}

fn jkr_pull_off(gamma: f64) -> f64 {
    3.0 * PI * gamma * r_star()
}

const STEPS: u64 = 40_000;

#[test]
fn each_face_pair_pulls_off_at_its_own_jkr_force() {
    let scene = scene("2.0e-10");
    let cases = [
        (Face::A, Face::A, GAMMA_A),
        (Face::A, Face::B, (GAMMA_A * GAMMA_B).sqrt()),
        (Face::B, Face::B, GAMMA_B),
    ];
    for (left, right, gamma) in cases {
        let mut sim = CpuSimulation::new(&scene, &start(&scene, left, right));
        let (f, faces) = pull_off(&mut sim, STEPS);
        let fc = jkr_pull_off(gamma);
        eprintln!("faces {left:?}-{right:?}: pull-off {f:.5e} N, JKR 3 pi Gamma R* = {fc:.5e} N");
        assert_eq!(faces, Some([left, right]), "the history records the faces");
        // As tests/adhesion.rs: the minimum of the unloading curve is −F_c to 1e-3.
        assert!(
            (f / fc - 1.0).abs() < 1e-3,
            "{left:?}-{right:?}: {f:e} vs {fc:e}"
        );
    }
}

#[test]
fn turning_a_particle_over_switches_the_pair_a_new_contact_forms_with() {
    let scene = scene("2.0e-10");
    // A–A, then particle 1 turned by 180° about z (normal to the contact normal x): A–B.
    let mut state = start(&scene, Face::A, Face::A);
    state.particles.orientation[1] = DQuat::from_rotation_z(PI) * state.particles.orientation[1];
    let mut sim = CpuSimulation::new(&scene, &state);
    let (f, faces) = pull_off(&mut sim, STEPS);
    assert_eq!(faces, Some([Face::A, Face::B]));
    let fc = jkr_pull_off((GAMMA_A * GAMMA_B).sqrt());
    assert!((f / fc - 1.0).abs() < 1e-3, "{f:e} vs {fc:e}");
    // Turned about the contact normal itself, nothing changes.
    let mut state = start(&scene, Face::A, Face::A);
    state.particles.orientation[1] = DQuat::from_rotation_x(PI) * state.particles.orientation[1];
    let mut sim = CpuSimulation::new(&scene, &state);
    assert_eq!(pull_off(&mut sim, STEPS).1, Some([Face::A, Face::A]));
}

#[test]
fn an_open_contact_keeps_the_faces_it_formed_with() {
    let scene = scene("2.0e-10");
    let mut sim = CpuSimulation::new(&scene, &start(&scene, Face::A, Face::A));
    // Into the contact (touching, still loading), then turn particle 1 over in place.
    let mut steps = 0;
    while sim.pair_history(0, 1).is_none() {
        sim.step();
        steps += 1;
        assert!(steps < STEPS, "the pair never touched");
    }
    sim.advance_to(sim.state().step + 200);
    let mut state = sim.snapshot();
    state.particles.orientation[1] = DQuat::from_rotation_z(PI) * state.particles.orientation[1];
    let mut turned = CpuSimulation::new(&scene, &state);
    let (f, faces) = pull_off(&mut turned, STEPS);
    assert_eq!(faces, Some([Face::A, Face::A]), "kept until it breaks");
    let fc = jkr_pull_off(GAMMA_A);
    assert!((f / fc - 1.0).abs() < 1e-3, "{f:e} vs {fc:e}");
}

#[test]
fn janus_contacts_on_the_gpu_follow_the_cpu_step_by_step() {
    // A coarser step (still resolving the neck) keeps the per-step readback short.
    let scene = scene("1.0e-9");
    let ctx = common::gpu();
    for (left, right, gamma) in [
        (Face::A, Face::B, (GAMMA_A * GAMMA_B).sqrt()),
        (Face::B, Face::B, GAMMA_B),
    ] {
        let state = start(&scene, left, right);
        let mut cpu = CpuSimulation::new(&scene, &state);
        let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
        let fc = jkr_pull_off(gamma);
        let (mut worst, mut touched, mut tensile_gpu) = (0.0f64, 0, 0.0f64);
        // Steps where both are in contact (snap-on and the break fall on the same steps).
        let mut worst_inside = 0.0f64;
        let mut peak = 0.0f64;
        for step in 1..=8_000u64 {
            let c = cpu.step();
            gpu.advance_to(step).unwrap();
            let g = gpu.read_leading_particles(2).unwrap();
            if c.force != DVec3::ZERO || g.first_contact_force != DVec3::ZERO {
                touched += 1;
                let d = (g.first_contact_force - c.force).length() / fc;
                peak = peak.max(c.force.length() / fc);
                worst = worst.max(d);
                if c.force != DVec3::ZERO && g.first_contact_force != DVec3::ZERO {
                    worst_inside = worst_inside.max(d);
                }
                tensile_gpu = tensile_gpu.max(g.first_contact_force.x);
            }
        }
        eprintln!(
            "{left:?}-{right:?}: {touched} contact steps, GPU pull-off {tensile_gpu:.4e} N (JKR {fc:.4e}), worst |F_gpu - F_cpu| = {worst:.2e} F_c, {worst_inside:.2e} F_c with both in contact; peak force {peak:.1} F_c"
        );
        assert!(touched > 200, "{touched} steps in contact");
        // f32 velocities and constants: measured 7e-4 and 4e-4 of the contact's peak force (at
        // the peak, 20-40 F_c); a wrong face pair would be off by a third of F_c or more at
        // pull-off.
        assert!(
            worst < 1e-3 * peak,
            "GPU departs from the CPU by {worst:e} F_c (peak {peak} F_c)"
        );
        assert!(
            (tensile_gpu / fc - 1.0).abs() < 5e-3,
            "GPU pull-off {tensile_gpu:e} vs {fc:e}"
        );
    }
}

#[test]
fn a_faces_own_friction_sets_an_oblique_impacts_spin_on_the_gpu_as_on_the_cpu() {
    // Oblique impact at 45°: where the contact slides (Thornton–Yin, eqs. 2.29 and 2.31: μ(P + 2P_c) near compression) the
    // tangential force follows the friction of the faces that touched, and so does the spin
    // each particle takes away.
    let text = common::collision_text(0.05, 45.0, None, 0.35, "1.0e-9")
        .replace(
            "[container]",
            &format!(
                "[species.janus]\nface_a = {{ surface_energy = {GAMMA_A}, friction = 0.5 }}\nface_b = {{ surface_energy = {GAMMA_A}, friction = 0.05 }}\n[container]"
            ),
        )
        .replace("gap = 0.0002", "gap = 1.0e-8")
        .replace("duration = 2.0e-6", "duration = 4.0e-5");
    let scene = common::scene(&text);
    let ctx = common::gpu();
    let mut spins = Vec::new();
    for faces in [(Face::A, Face::A), (Face::B, Face::B)] {
        let state = start(&scene, faces.0, faces.1);
        let mut cpu = CpuSimulation::new(&scene, &state);
        let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
        let steps = 6_000;
        cpu.advance_to(steps);
        gpu.advance_to(steps).unwrap();
        let (c, g) = (
            cpu.state().particles.omega[0],
            gpu.read_state().unwrap().particles.omega[0],
        );
        eprintln!("faces {faces:?}: spin of particle 0 CPU {c:?}, GPU {g:?} rad/s");
        assert!(c.length() > 0.0, "an oblique impact spins the particles");
        // As the oblique collisions of tests/gpu_vs_cpu.rs: f32 to a part in a thousand.
        assert!((g - c).length() < 1e-3 * c.length(), "GPU {g} vs CPU {c}");
        spins.push(c.length());
    }
    // Slipping faces (μ = 0.05) take less spin than gripping ones (μ = 0.5): measured 34.5
    // against 46.9 rad/s (the contact slides only part of the time).
    assert!(spins[1] < 0.85 * spins[0], "{spins:?}");
}

#[test]
fn a_segregated_start_disperses_the_janus_helpers_through_both_halves() {
    // System b: small left, large right, Janus particles among both (a band of their own
    // starts as one bonded cluster that rides the surface).
    let scene =
        kiln::scene::load_scene(std::path::Path::new("scenarios/janus/system_b.toml")).unwrap();
    let p = kiln::setup::initial_particles(&scene).unwrap();
    let janus = scene
        .species
        .iter()
        .position(|s| s.janus.is_some())
        .unwrap() as u32;
    let side = |b: u32, left: bool| {
        (0..p.n_free)
            .filter(|&i| p.body[i] == b && (p.position[i].x < 0.0) == left)
            .count()
    };
    let (j_left, j_right) = (side(janus, true), side(janus, false));
    assert!(
        side(0, true) > 10 * side(0, false),
        "small particles start on the left"
    );
    assert!(
        side(1, false) > 10 * side(1, true),
        "large particles start on the right"
    );
    assert!(
        j_left > 0 && j_right > 0 && j_left.min(j_right) * 4 > j_left.max(j_right),
        "Janus {j_left} left, {j_right} right"
    );
}

#[test]
fn vtk_contacts_of_janus_particles_are_evaluated_by_the_faces_they_touch_with() {
    use kiln::laws::adhesion::thornton_ning_normal;
    let scene = scene("2.0e-10");
    let dir = tempfile::tempdir().unwrap();
    let mut forces = Vec::new();
    for face in [Face::A, Face::B] {
        // Into the contact and 300 steps on, still loading.
        let mut sim = CpuSimulation::new(&scene, &start(&scene, face, face));
        while sim.pair_history(0, 1).is_none() {
            sim.step();
        }
        sim.advance_to(sim.state().step + 300);
        let state = sim.snapshot();
        let path = dir.path().join(format!("contacts_{face:?}.vtp"));
        kiln::vtk::write_contacts(&path, &scene, &state).unwrap();
        let written = contact_normal_force(&path);
        // The law with the touching faces' pair constants.
        let c = &state.contacts[0];
        let p = &state.particles;
        let table = &scene.pairs;
        let pair = table.face_pair(
            table.face(p.body[0] as usize, face),
            table.face(p.body[1] as usize, face),
        );
        let eta = p.radius[0] + p.radius[1] - (p.position[1] - p.position[0]).length();
        let expected = thornton_ning_normal(
            eta,
            &c.history().normal,
            pair.e_star,
            r_star(),
            pair.surface_energy,
            pair.yield_pressure,
        )
        .unwrap()
        .normal
        .force;
        assert!(
            (written - expected).abs() <= 1e-9 * expected.abs(),
            "faces {face:?}: VTK normal_force {written:e} N, the {face:?}-{face:?} law {expected:e} N"
        );
        forces.push(written);
    }
    // The faces differ in surface energy, so the two written forces must too.
    assert!(
        (forces[0] - forces[1]).abs() > 1e-3 * forces[0].abs(),
        "A-A and B-B contacts written alike: {forces:?}"
    );
}

/// The `normal_force` cell array of a one-contact line set.
fn contact_normal_force(path: &std::path::Path) -> f64 {
    use vtkio::model::{Attribute, DataSet, IOBuffer};
    let vtk = vtkio::Vtk::import(path).unwrap();
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("not PolyData")
    };
    let piece = pieces[0]
        .load_piece_data(Some(path.parent().unwrap()))
        .unwrap();
    for a in &piece.data.cell {
        if let Attribute::DataArray(d) = a {
            if d.name == "normal_force" {
                if let IOBuffer::F64(v) = &d.data {
                    return v[0];
                }
            }
        }
    }
    panic!("no normal_force array")
}

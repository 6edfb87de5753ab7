//! Rigid planar walls: a sphere hitting a plane moves exactly as two spheres hitting each other
//! with the same R*, m* and E* (elastic, damped, Thornton plastic, JKR adhesive), on the CPU
//! to f64 rounding and on the GPU to f32 precision; a sphere resting on a plane settles at the
//! Hertz static overlap with R* = R; a heated plane warms a resting sphere alike on both.

mod common;

use glam::{DQuat, DVec3};
use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;
use kiln::scene::Scene;
use kiln::state::{Particles, SimState};

const R: f64 = 1.0e-4;
const SPEED: f64 = 0.5;
/// Initial surface gap [m]: a few hundred steps of approach, touching between two steps (an
/// exact touch at a step would leave the start of contact to rounding).
const GAP: f64 = 1.037e-7;
const DT: f64 = 1.0e-9;

/// The quartz-like material of the impact tests, with extra keys (yield, damping, Γ).
fn material(density: f64, extra: &str) -> String {
    format!(
        "[[material]]\nname = \"quartz\"\nyoung = 7.0e10\npoisson = 0.3\ndensity = {density:?}\nfriction = 0.3\n{extra}\n"
    )
}

/// A rig with gravity off: one species of `radius` and `density`, and optionally a plane at
/// x = 0 facing +x of the same material.
fn scene(radius: f64, density: f64, extra: &str, plane: bool) -> Scene {
    let wall = if plane {
        "[[wall]]\nname = \"plate\"\npoint = [0.0, 0.0, 0.0]\nnormal = [1.0, 0.0, 0.0]\nmaterial = \"quartz\"\n"
    } else {
        ""
    };
    common::scene(&format!(
        r#"
name = "plane_impact"
{material}
[[species]]
name = "p"
material = "quartz"
radius = {radius:?}
[container]
kind = "collision"
speed = {SPEED:?}
{wall}
[time]
dt = {DT:?}
duration = 3.0e-6
stats_interval = 1.0e-7
"#,
        material = material(density, extra)
    ))
}

fn particles(position: Vec<DVec3>, velocity: Vec<DVec3>, radius: f64) -> SimState {
    let n = position.len();
    SimState {
        particles: Particles {
            n_free: n,
            position,
            velocity,
            omega: vec![DVec3::ZERO; n],
            orientation: vec![DQuat::IDENTITY; n],
            radius: vec![radius; n],
            body: vec![0; n],
            ..Default::default()
        },
        ..Default::default()
    }
}

/// One sphere of radius R a gap away from the plane, approaching it head-on.
fn plane_start() -> SimState {
    particles(
        vec![DVec3::new(R + GAP, 0.0, 0.0)],
        vec![DVec3::new(-SPEED, 0.0, 0.0)],
        R,
    )
}

/// Two spheres of radius 2R and a quarter of the density (mass 2m each): R* = R, m* = m,
/// the same E*; closing at the same speed from the same gap.
fn pair_start() -> SimState {
    let x = 2.0 * R + GAP / 2.0;
    particles(
        vec![DVec3::new(-x, 0.0, 0.0), DVec3::new(x, 0.0, 0.0)],
        vec![
            DVec3::new(SPEED / 2.0, 0.0, 0.0),
            DVec3::new(-SPEED / 2.0, 0.0, 0.0),
        ],
        2.0 * R,
    )
}

/// (overlap [m], closing speed [m/s]) of a state of either rig.
fn relative(s: &SimState) -> (f64, f64) {
    let p = &s.particles;
    if p.n_free == 1 {
        (R - p.position[0].x, -p.velocity[0].x)
    } else {
        (
            4.0 * R - (p.position[1].x - p.position[0].x),
            p.velocity[0].x - p.velocity[1].x,
        )
    }
}

const STEPS: u64 = 1500;

fn cpu_history(scene: &Scene, start: &SimState) -> Vec<(f64, f64)> {
    let mut sim = CpuSimulation::new(scene, start);
    (0..STEPS)
        .map(|_| {
            sim.step();
            relative(sim.state())
        })
        .collect()
}

const CASES: [(&str, &str); 4] = [
    ("elastic", ""),
    ("damped", "damping = 2.0e-9"),
    ("plastic", "yield_stress = 4.0e8"),
    ("adhesive", "surface_energy = 0.2"),
];

#[test]
fn a_sphere_hitting_a_plane_moves_as_a_sphere_hitting_a_sphere_on_the_cpu() {
    for (name, extra) in CASES {
        let plane = cpu_history(&scene(R, 2650.0, extra, true), &plane_start());
        let pair = cpu_history(&scene(2.0 * R, 2650.0 / 4.0, extra, false), &pair_start());
        let peak = plane.iter().map(|h| h.0).fold(0.0, f64::max);
        assert!(peak > 0.0, "{name}: no contact");
        assert!(
            plane.last().unwrap().0 < 0.0,
            "{name}: still in contact at the end"
        );
        for (k, (a, b)) in plane.iter().zip(&pair).enumerate() {
            // f64 rounding of positions 2e-4 m from the origin: 1e-19 m per step.
            assert!(
                (a.0 - b.0).abs() < 1e-9 * peak && (a.1 - b.1).abs() < 1e-9 * SPEED,
                "{name}, step {k}: plane {a:?} against pair {b:?}"
            );
        }
        let rebound = plane.last().unwrap().1;
        eprintln!(
            "{name}: peak overlap {peak:.4e} m, rebound {:.4} of the impact speed",
            -rebound / SPEED
        );
    }
}

#[test]
fn a_sphere_hitting_a_plane_on_the_gpu_follows_the_cpu() {
    let ctx = common::gpu();
    for (name, extra) in CASES {
        let scene = scene(R, 2650.0, extra, true);
        let cpu = cpu_history(&scene, &plane_start());
        let peak = cpu.iter().map(|h| h.0).fold(0.0, f64::max);
        let mut gpu = GpuSimulation::new(&ctx, &scene, &plane_start()).unwrap();
        for step in (10..=STEPS).step_by(10) {
            gpu.advance_to(step).unwrap();
            let (overlap, speed) = relative(&gpu.read_state().unwrap());
            let (o, v) = cpu[step as usize - 1];
            // f32 forces and velocities: 1e-3 of the peak overlap and of the impact speed.
            assert!(
                (overlap - o).abs() < 1e-3 * peak && (speed - v).abs() < 1e-3 * SPEED,
                "{name}, step {step}: GPU ({overlap:e}, {speed:e}) against CPU ({o:e}, {v:e})"
            );
        }
    }
}

/// A 2 mm sphere resting on a floor plane under gravity, damped to rest.
fn resting_scene(heat: bool) -> Scene {
    let (heat_keys, heat_table, wall_temperature) = if heat {
        (
            "conductivity = 1.0\nheat_capacity = 400.0\n",
            "[heat]\ninitial_temperature = 300.0\n",
            "temperature = 400.0\n",
        )
    } else {
        ("", "", "")
    };
    common::scene(&format!(
        r#"
name = "rest_on_plane"
[[material]]
name = "m"
young = 1.0e7
poisson = 0.3
density = 1000.0
friction = 0.5
damping = 2.0e-4
{heat_keys}
[[species]]
name = "p"
material = "m"
radius = 0.001
[container]
kind = "collision"
speed = 0.1
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
{wall_temperature}
{heat_table}
[time]
dt = 2.0e-6
duration = 0.1
stats_interval = 0.01
"#
    ))
    .with_gravity()
}

trait WithGravity {
    fn with_gravity(self) -> Self;
}

impl WithGravity for Scene {
    fn with_gravity(mut self) -> Self {
        self.gravity = DVec3::new(0.0, -9.81, 0.0);
        self
    }
}

fn resting_start(heat: bool) -> SimState {
    let mut s = particles(vec![DVec3::new(0.0, 0.001, 0.0)], vec![DVec3::ZERO], 0.001);
    if heat {
        s.particles.temperature = vec![300.0];
    }
    s
}

#[test]
fn a_sphere_resting_on_a_plane_settles_at_the_hertz_static_overlap() {
    let scene = resting_scene(false);
    let r: f64 = 0.001;
    let m = 1000.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let e_star = 1.0e7 / (2.0 * (1.0 - 0.09));
    // Hertz with R* = R (the plane's radius is infinite): m g = 4/3 E* √R δ^1.5.
    let k = 4.0 / 3.0 * e_star * r.sqrt();
    let expected = (m * 9.81 / k).powf(2.0 / 3.0);
    let mut cpu = CpuSimulation::new(&scene, &resting_start(false));
    cpu.advance_to(50_000);
    let overlap = r - cpu.state().particles.position[0].y;
    assert!(
        (overlap / expected - 1.0).abs() < 1e-3,
        "CPU: static overlap {overlap:e} m vs Hertz {expected:e} m"
    );
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &resting_start(false)).unwrap();
    gpu.advance_to(50_000).unwrap();
    let state = gpu.read_state().unwrap();
    let overlap = r - state.particles.position[0].y;
    assert!(
        (overlap / expected - 1.0).abs() < 1e-3,
        "GPU: static overlap {overlap:e} m vs Hertz {expected:e} m"
    );
    assert_eq!(state.plane_contacts.len(), 1, "one open wall contact");
    assert_eq!(state.plane_contacts[0].j, 0);
}

#[test]
fn a_heated_plane_warms_a_resting_sphere_alike_on_gpu_and_cpu() {
    let scene = resting_scene(true);
    let mut cpu = CpuSimulation::new(&scene, &resting_start(true));
    cpu.advance_to(20_000);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &resting_start(true)).unwrap();
    gpu.advance_to(20_000).unwrap();
    let t_cpu = cpu.state().particles.temperature[0];
    let t_gpu = gpu.read_state().unwrap().particles.temperature[0];
    assert!(
        t_cpu > 300.0 + 1e-4,
        "the wall at 400 K should warm the sphere: {t_cpu} K"
    );
    // f32 conductances and contact radii: 1e-3 of the rise.
    assert!(
        (t_gpu - t_cpu).abs() < 1e-3 * (t_cpu - 300.0),
        "GPU {t_gpu} K against CPU {t_cpu} K"
    );
}

#[test]
fn a_turning_floor_lifts_a_resting_sphere_alike_on_gpu_and_cpu() {
    // The floor turns about z through the origin at 60 rpm from t = 0 and lifts a sphere
    // resting 5 mm from the axis; the sphere is thrown and rolls down the tilting floor.
    let text = r#"
name = "turning_floor"
[[material]]
name = "m"
young = 1.0e7
poisson = 0.3
density = 1000.0
friction = 0.5
damping = 2.0e-4
[[species]]
name = "p"
material = "m"
radius = 0.001
[container]
kind = "collision"
speed = 0.1
[[wall]]
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
spin_axis = [0.0, 0.0, 1.0]
spin_rpm = 60.0
[time]
dt = 2.0e-6
duration = 0.1
stats_interval = 0.01
"#;
    let scene = common::scene(text).with_gravity();
    let start = particles(
        vec![DVec3::new(0.005, 0.001 - 1.0e-7, 0.0)],
        vec![DVec3::ZERO],
        0.001,
    );
    let mut cpu = CpuSimulation::new(&scene, &start);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &start).unwrap();
    for step in [2_000u64, 5_000, 10_000] {
        cpu.advance_to(step);
        gpu.advance_to(step).unwrap();
        let (a, b) = (
            cpu.state().particles.position[0],
            gpu.read_state().unwrap().particles.position[0],
        );
        let moved = (a - start.particles.position[0]).length();
        assert!(
            (a - b).length() < 1e-3 * moved.max(1e-6),
            "step {step}: CPU {a:?} against GPU {b:?} (moved {moved:e} m)"
        );
        // The floor's surface under the sphere rises as it turns counter-clockwise.
        assert!(
            a.y > 0.001 - 1.0e-6,
            "step {step}: the sphere sank to {a:?}"
        );
    }
    let end = cpu.state().particles.position[0];
    assert!(
        end.y > 0.0012,
        "the turning floor should have lifted the sphere: {end:?}"
    );
}

#[test]
fn a_sphere_striking_a_rectangles_rim_is_pushed_off_the_edge_alike_on_gpu_and_cpu() {
    // A rectangle 4R × 4R at x = 0 facing +x; the sphere comes in head-on with its centre
    // R/2 beyond the rim (y = 2.5R): it meets the rim, not the face, where |x − rim| < R.
    let text = scene(R, 2650.0, "", true);
    let mut rim_scene = text.clone();
    rim_scene.planes[0].rectangle = Some((DVec3::Y, 2.0 * R, 2.0 * R));
    // A gap from the rim: its centre at √((R + gap)² − (R/2)²) in front of the plane.
    let start = |y: f64| {
        let x = ((R + GAP).powi(2) - (y - 2.0 * R).powi(2))
            .max(0.25 * R * R)
            .sqrt();
        particles(
            vec![DVec3::new(x, y, 0.0)],
            vec![DVec3::new(-SPEED, 0.0, 0.0)],
            R,
        )
    };
    let rim_start = start(2.5 * R);
    let mut cpu = CpuSimulation::new(&rim_scene, &rim_start);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &rim_scene, &rim_start).unwrap();
    let mut deepest = 0.0f64;
    for step in (10..=2 * STEPS).step_by(10) {
        cpu.advance_to(step);
        gpu.advance_to(step).unwrap();
        let (c, g) = (
            cpu.state().particles.clone(),
            gpu.read_state().unwrap().particles,
        );
        // The overlap with the rim (the line x = 0, y = 2R).
        let x = c.position[0];
        deepest = deepest.max(R - (x - DVec3::new(0.0, 2.0 * R, x.z)).length());
        assert!(
            (c.position[0] - g.position[0]).length() < 1e-3 * R
                && (c.velocity[0] - g.velocity[0]).length() < 2e-3 * SPEED,
            "step {step}: CPU {:?} {:?} against GPU {:?} {:?}",
            c.position[0],
            c.velocity[0],
            g.position[0],
            g.velocity[0]
        );
    }
    let end = cpu.state().particles.clone();
    // Pushed off along the rim's normal: away from the rectangle (+y) and back (+x), never as
    // deep as a head-on strike of the face (whose peak the elastic case reaches).
    let face_peak = cpu_history(&scene(R, 2650.0, "", true), &plane_start())
        .iter()
        .map(|h| h.0)
        .fold(0.0, f64::max);
    assert!(
        end.velocity[0].y > 0.1 * SPEED && end.velocity[0].x > 0.0,
        "{:?}",
        end.velocity[0]
    );
    assert!(
        deepest > 0.0 && deepest < face_peak,
        "rim overlap {deepest:e}, face {face_peak:e}"
    );
    // A sphere just clear of the rim (R/2 in front of the plane, 1.01R beyond the rim's line)
    // is not touched.
    let mut clear = CpuSimulation::new(&rim_scene, &start(3.01 * R));
    clear.advance_to(2 * STEPS);
    assert_eq!(
        clear.state().particles.velocity[0],
        DVec3::new(-SPEED, 0.0, 0.0)
    );
}

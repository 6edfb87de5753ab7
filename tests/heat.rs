//! Contact heat conduction (eqs. 2.33–2.35) against closed forms, on the CPU reference and on
//! the GPU.

mod common;

use glam::{DQuat, DVec3};
use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;
use kiln::state::{Particles, SimState};

const R: f64 = 0.001;
/// Particles so heavy that contact forces do not move them over a test (a ≈ 1e-10 m/s²), with
/// c scaled so that ρ c V stays an ordinary 0.01 J/K: fixed overlaps, live heat.
const RHO: f64 = 1.0e15;
const K: f64 = 100.0;

fn capacity() -> f64 {
    0.01
}

fn heavy_scene(container: &str, heat: &str) -> kiln::scene::Scene {
    let c = capacity() / (RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3));
    common::scene(&format!(
        r#"
name = "heat"
gravity = [0.0, 0.0, 0.0]
[[material]]
name = "m"
young = 3.0e7
poisson = 0.3
density = {RHO:e}
friction = 0.35
conductivity = {K}
heat_capacity = {c:e}
[[species]]
name = "s"
material = "m"
radius = {R}
{container}
[heat]
initial_temperature = 300.0
{heat}
[time]
dt = 1.0e-3
duration = 40.0
stats_interval = 1.0
"#
    ))
}

fn row_of_particles(n_free: usize, walls: usize, overlap: f64, temps: &[f64]) -> SimState {
    let n = n_free + walls;
    let step = 2.0 * R - overlap;
    // Walls at both ends of the row when there are two: wall, free..., wall.
    let order: Vec<usize> = if walls == 2 {
        std::iter::once(n_free)
            .chain(0..n_free)
            .chain(std::iter::once(n_free + 1))
            .collect()
    } else {
        (0..n).collect()
    };
    let mut position = vec![DVec3::ZERO; n];
    for (k, &i) in order.iter().enumerate() {
        position[i] = DVec3::new(k as f64 * step, 0.0, 0.0015);
    }
    SimState {
        step: 0,
        particles: Particles {
            n_free,
            wall_reference: position[n_free..].to_vec(),
            position,
            velocity: vec![DVec3::ZERO; n],
            omega: vec![DVec3::ZERO; n],
            orientation: vec![DQuat::IDENTITY; n],
            radius: vec![R; n],
            body: (0..n).map(|i| if i < n_free { 0 } else { 1 }).collect(),
            temperature: temps.to_vec(),
            ..Particles::default()
        },
        contacts: vec![],
        plane_contacts: Vec::new(),
        grid: None,
    }
}

fn contact_conductance(overlap: f64) -> f64 {
    2.0 * K * (R / 2.0 * overlap).sqrt() // Hc = 2 k_s a, a = √(R* η) (Hertz)
}

#[test]
fn two_touching_particles_relax_at_the_contact_rate() {
    let scene = heavy_scene("[container]\nkind = \"collision\"\nspeed = 0.01", "");
    let overlap = 1.0e-6;
    let state = row_of_particles(2, 0, overlap, &[400.0, 300.0]);
    let rate = contact_conductance(overlap) * 2.0 / capacity();
    let steps = (1.0 / rate / scene.time.dt).round() as u64; // one e-fold
    let expected = 100.0 * (-rate * steps as f64 * scene.time.dt).exp();
    let mut cpu = CpuSimulation::new(&scene, &state);
    cpu.advance_to(steps);
    let t = &cpu.state().particles.temperature;
    // Explicit Euler decays as (1 − rate dt)^n: relative error ≈ rate dt / 2 = 2e-4 here.
    assert!(
        ((t[0] - t[1]) / expected - 1.0).abs() < 1e-3,
        "CPU ΔT {} vs {expected}",
        t[0] - t[1]
    );
    assert!(
        (t[0] + t[1] - 700.0).abs() < 1e-9,
        "the mean must stay 350 K"
    );
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    gpu.advance_to(steps).unwrap();
    let g = gpu.read_state().unwrap().particles.temperature;
    // The GPU's overlap is 2R − |d| in f32, known to about ulp(2R) = 2.3e-10 m: 2.3e-4 of this
    // 1 µm overlap, half of that in a = √(R*η) and so in the rate. ΔT within 2 ulp(2R)/η of the
    // CPU's (measured 1.5e-4).
    let ulp = (((2.0 * R) as f32).next_up() - (2.0 * R) as f32) as f64;
    assert!(
        ((g[0] - g[1]) / (t[0] - t[1]) - 1.0).abs() < 2.0 * ulp / overlap,
        "GPU ΔT {} vs CPU {}",
        g[0] - g[1],
        t[0] - t[1]
    );
    assert!(
        (g[0] + g[1] - 700.0).abs() < 1e-3,
        "GPU mean {}",
        (g[0] + g[1]) / 2.0
    );
}

#[test]
fn static_column_between_hot_and_cold_walls_reaches_the_series_profile() {
    for ratio in [1.0, 4.0] {
        let scene = heavy_scene(
            "[container]\nkind = \"box\"\nwidth_d = 10\nheight_d = 3\nlength_d = 3\n[fill]\nlevel = 0.1",
            &format!("wall_temperature = 400.0\nwall_conductance_ratio = {ratio}"),
        );
        let state = row_of_particles(3, 2, 1.0e-6, &[300.0, 300.0, 300.0, 400.0, 300.0]);
        // Resistances in series: wall contacts 1/(ratio Hc), bed contacts 1/Hc.
        let (r_wall, r_bed) = (1.0 / ratio, 1.0);
        let total = 2.0 * r_wall + 2.0 * r_bed;
        let expected =
            [r_wall, r_wall + r_bed, r_wall + 2.0 * r_bed].map(|r| 400.0 - 100.0 * r / total);
        let mut cpu = CpuSimulation::new(&scene, &state);
        cpu.advance_to(1);
        // The wall's conductance counts the two wall contacts, each ratio Hc, and not the two
        // between free particles (the overlaps have not moved: exact to rounding).
        let wall = 2.0 * ratio * contact_conductance(1.0e-6);
        assert!(
            (cpu.wall_conductance() / wall - 1.0).abs() < 1e-9,
            "ratio {ratio}: wall conductance {} vs {wall}",
            cpu.wall_conductance()
        );
        cpu.advance_to(40_000);
        let t = cpu.state().particles.temperature.clone();
        for k in 0..3 {
            assert!(
                (t[k] - expected[k]).abs() < 0.01,
                "ratio {ratio}: CPU T[{k}] = {} vs {}",
                t[k],
                expected[k]
            );
        }
        assert_eq!(
            (t[3], t[4]),
            (400.0, 300.0),
            "walls hold their temperatures"
        );
        let ctx = common::gpu();
        let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
        gpu.advance_to(40_000).unwrap();
        let gs = gpu.read_state().unwrap().particles;
        let g = gs.temperature.clone();
        eprintln!(
            "ratio {ratio}: expected {expected:?}, CPU {:?}, GPU {:?}; GPU gaps {:?}",
            &t[..3],
            &g[..3],
            (0..4)
                .map(|k| gs.position[[3, 0, 1, 2, 4][k + 1]].x - gs.position[[3, 0, 1, 2, 4][k]].x)
                .collect::<Vec<_>>()
        );
        for k in 0..3 {
            assert!(
                (g[k] - expected[k]).abs() < 0.02,
                "ratio {ratio}: GPU T[{k}] = {} vs {}",
                g[k],
                expected[k]
            );
        }
    }
}

fn insulated_drum() -> kiln::scene::Scene {
    common::scene(&format!(
        r#"
name = "insulated"
{bead}conductivity = 1000.0
heat_capacity = 385.0
[[species]]
name = "cold"
material = "bead"
radius = 0.001
[[species]]
name = "hot"
material = "bead"
radius = 0.001
initial_temperature = 400.0
[container]
kind = "tumbler"
shape = "circle"
diameter_d = 10
length_d = 3
rpm = 30
[fill]
level = 0.4
arrangement = "left_right"
[heat]
initial_temperature = 300.0
[time]
dt = 1.0e-5
settle = 0.01
duration = 0.02
stats_interval = 0.005
"#,
        bead = common::SOFT_BEAD
    ))
}

fn heat_content(scene: &kiln::scene::Scene, p: &Particles) -> f64 {
    let model = kiln::model::Model::new(scene, p);
    (0..p.n_free)
        .map(|i| p.temperature[i] / model.inverse_heat_capacity[i])
        .sum()
}

#[test]
fn insulated_bed_conserves_heat_and_gpu_follows_cpu() {
    let scene = insulated_drum();
    let state = common::initial_state(&scene);
    let before = heat_content(&scene, &state.particles);
    let end = scene.time.total_steps;
    let mut cpu = CpuSimulation::new(&scene, &state);
    cpu.advance_to(end);
    let cpu_after = heat_content(&scene, &cpu.state().particles);
    assert!(
        ((cpu_after - before) / before).abs() < 1e-12,
        "CPU heat {before} -> {cpu_after}"
    );
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    gpu.advance_to(end).unwrap();
    let g = gpu.read_state().unwrap().particles;
    let gpu_after = heat_content(&scene, &g);
    // f32 round-off of each increment, compensated: 1e-6 of the heat content.
    assert!(
        ((gpu_after - before) / before).abs() < 1e-6,
        "GPU heat {before} -> {gpu_after}"
    );
    // Heat did flow from the hot half to the cold one, the same on both.
    let mean = |p: &Particles, s: u32| {
        let v: Vec<f64> = (0..p.n_free)
            .filter(|&i| p.body[i] == s)
            .map(|i| p.temperature[i])
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (cold_cpu, cold_gpu) = (mean(&cpu.state().particles, 0), mean(&g, 0));
    assert!(
        cold_cpu > 300.01,
        "the cold species warmed only to {cold_cpu}"
    );
    assert!(
        (cold_gpu - cold_cpu).abs() < 0.02 * (cold_cpu - 300.0),
        "cold species: GPU {cold_gpu} vs CPU {cold_cpu}"
    );
}

#[test]
fn heated_scene_inputs_are_checked() {
    let base = std::fs::read_to_string("scenarios/drum_heated.toml").unwrap();
    let refuse = |from: &str, to: &str| -> String {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "edit {from} did not apply");
        kiln::scene::parse_scene(&text, std::path::Path::new("drum_heated.toml"))
            .unwrap_err()
            .to_string()
    };
    let msg = refuse("conductivity = 1.0", "");
    assert!(
        msg.contains("material[0].conductivity") && msg.contains("heated"),
        "{msg}"
    );
    let msg = refuse("conductivity = 1.0", "conductivity = -1.0");
    assert!(
        msg.contains("material[0].conductivity") && msg.contains("positive"),
        "{msg}"
    );
    let msg = refuse(
        "wall_conductance_ratio = 1.0",
        "wall_conductance_ratio = 0.0",
    );
    assert!(msg.contains("heat.wall_conductance_ratio"), "{msg}");
    let rig = heavy_scene("[container]\nkind = \"collision\"\nspeed = 0.01", "")
        .source
        .replace(
            "initial_temperature = 300.0",
            "initial_temperature = 300.0\nwall_temperature = 400.0",
        );
    let msg = kiln::scene::parse_scene(&rig, std::path::Path::new("rig.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("heat.wall_temperature") && msg.contains("no walls"),
        "{msg}"
    );
}

#[test]
fn heating_analysis_recovers_a_known_exponential_and_the_wetted_area() {
    use kiln::analysis::heating::{fit_line, heating_curve, wetted_wall_area};
    // ⟨T⟩ = T_W − (T_W − T_0) e^{−k t} has the log heating curve k t exactly.
    let (t0, tw, k) = (300.0, 400.0, 0.37);
    let series: Vec<(f64, f64)> = (0..50)
        .map(|i| (i as f64 * 0.1, tw - (tw - t0) * (-k * i as f64 * 0.1).exp()))
        .collect();
    let fit = fit_line(&heating_curve(&series, t0, tw)).unwrap();
    assert!(
        (fit.slope - k).abs() < 1e-9 && fit.r_squared > 1.0 - 1e-12,
        "{fit:?}"
    );
    // A half-full circular drum wets half its circumference: π R L.
    let drum = kiln::scene::Container::Tumbler {
        shape: kiln::scene::Shape::Circle,
        diameter: 0.2,
        length: 0.016,
        omega: 1.0,
        wall_material: 0,
    };
    let area = wetted_wall_area(&drum, 0.5).unwrap();
    assert!(
        (area / (std::f64::consts::PI * 0.1 * 0.016) - 1.0).abs() < 1e-3,
        "{area}"
    );
    // A quarter-full square drum of side D wets the floor and D/4 up each side: 1.5 D L.
    let square = kiln::scene::Container::Tumbler {
        shape: kiln::scene::Shape::Square,
        diameter: 0.2,
        length: 0.016,
        omega: 1.0,
        wall_material: 0,
    };
    let area = wetted_wall_area(&square, 0.25).unwrap();
    assert!((area / (1.5 * 0.2 * 0.016) - 1.0).abs() < 1e-3, "{area}");
}

#[test]
fn mixing_measures_separate_segregated_from_mixed_beds() {
    use kiln::analysis::mixing::SampleScale;
    use kiln::analysis::mixing::{mixing, mixing_rate};
    let scale = SampleScale {
        cell: 4.0,
        min_particles: 5,
    };
    // 40 × 40 particles on a unit grid: species by half (segregated) or alternating (mixed).
    let grid = |species: &dyn Fn(usize, usize) -> u32| {
        let mut p = Particles {
            n_free: 1600,
            position: vec![],
            velocity: vec![],
            omega: vec![],
            orientation: vec![],
            radius: vec![],
            body: vec![],
            wall_reference: vec![],
            temperature: vec![],
            ..Particles::default()
        };
        for i in 0..40 {
            for j in 0..40 {
                p.position
                    .push(DVec3::new(i as f64 + 0.5, j as f64 + 0.5, 0.0));
                p.body.push(species(i, j));
                p.radius.push(0.5);
            }
        }
        p
    };
    let segregated = mixing(&grid(&|i, _| (i >= 20) as u32), (0, 1), &scale).unwrap();
    let mixed = mixing(&grid(&|i, j| ((i + j) % 2) as u32), (0, 1), &scale).unwrap();
    // A third species (Janus helpers) on every fourth site is not counted: the pair's
    // alternating rest is still a perfect mixture.
    let with_helpers = mixing(
        &grid(&|i, j| if i % 4 == 0 { 2 } else { ((i + j) % 2) as u32 }),
        (0, 1),
        &scale,
    )
    .unwrap();
    assert!(
        with_helpers.intensity_of_segregation < 1e-12,
        "{with_helpers:?}"
    );
    // Segregated halves: every cell is pure, σ = 0.5; alternating: every cell holds 8 of 16.
    assert!(
        (segregated.intensity_of_segregation - 0.5 * (100f64 / 99.0).sqrt()).abs() < 1e-12,
        "{segregated:?}"
    );
    assert!(segregated.lacey.abs() < 0.02, "{segregated:?}");
    assert!(
        mixed.intensity_of_segregation < 1e-12 && mixed.poole < 1e-9,
        "{mixed:?}"
    );
    // IS = 0.4 e^{-2π·0.05 t} gives k_mix = 0.05 back.
    let series: Vec<(f64, f64)> = (0..30)
        .map(|k| {
            (
                k as f64,
                0.4 * (-std::f64::consts::TAU * 0.05 * k as f64).exp(),
            )
        })
        .collect();
    let (k_mix, fit) = mixing_rate(&series).unwrap();
    assert!(
        (k_mix - 0.05).abs() < 1e-12 && fit.r_squared > 0.999_999,
        "{k_mix}"
    );
}

#[test]
fn time_step_past_the_thermal_criterion_is_refused_with_the_safe_step() {
    // Tiny, highly conducting particles: eq. 2.35 binds long before the Hertz limit.
    let text = std::fs::read_to_string("scenarios/drum_heated.toml")
        .unwrap()
        .replace("conductivity = 1.0 ", "conductivity = 1.0e6 ");
    let scene = kiln::scene::parse_scene(&text, std::path::Path::new("hot.toml")).unwrap();
    let limit = scene.time.thermal_dt_limit.unwrap();
    assert!(
        limit < scene.time.dt,
        "limit {limit:e} should bind below dt {:e}",
        scene.time.dt
    );
    let err = kiln::run::check_time_step(&scene, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("eq. 2.35") && err.contains(&format!("{limit:.3e}")),
        "{err}"
    );
    // The shipped scene is well inside the criterion.
    let shipped =
        kiln::scene::load_scene(std::path::Path::new("scenarios/drum_heated.toml")).unwrap();
    assert!(shipped.time.thermal_dt_limit.unwrap() > 10.0 * shipped.time.dt);
}

#[test]
fn wall_contact_histogram_and_radial_profiles_summarise_known_inputs() {
    use kiln::analysis::contacts::contact_times;
    use kiln::analysis::profiles::radial_profiles;
    use kiln::analysis::repose::dynamic_angle;
    // 10 contacts of 1 step, 10 of 8..15 steps: median in the first bin, mean between.
    let mut hist = vec![0u32; 32];
    hist[0] = 10;
    hist[3] = 10;
    let c = contact_times(&hist, 1e-3).unwrap();
    assert_eq!(c.count, 20);
    assert!(
        (c.median - 1e-3).abs() < 1e-12 && c.mean > 1e-3 && c.mean < 15e-3,
        "{c:?}"
    );
    // A bed filling y < 0 of a disc, tilted by 30°, hotter with distance from the axis.
    let tilt = 30f64.to_radians();
    let mut p = Particles {
        n_free: 0,
        position: vec![],
        velocity: vec![],
        omega: vec![],
        orientation: vec![],
        radius: vec![],
        body: vec![],
        wall_reference: vec![],
        temperature: vec![],
        ..Particles::default()
    };
    for i in -40..=40 {
        for j in -40..0 {
            let (x, y) = (i as f64 * 0.01, j as f64 * 0.01);
            if x * x + y * y < 0.16 {
                let (xr, yr) = (
                    x * tilt.cos() - y * tilt.sin(),
                    x * tilt.sin() + y * tilt.cos(),
                );
                p.position.push(DVec3::new(xr, yr, 0.0));
                p.temperature.push(300.0 + 100.0 * (x * x + y * y).sqrt());
                p.body.push(0);
                p.radius.push(0.005);
            }
        }
    }
    p.n_free = p.position.len();
    let angle = dynamic_angle(&p, 0.8, 0.02).unwrap().angle_deg;
    assert!((angle - 30.0).abs() < 3.0, "surface at {angle} deg");
    let profiles = radial_profiles(&p, 0.8, &[90.0], 0.02, 0.011).unwrap();
    // Perpendicular into the bed, T rises linearly with distance: 100 K per metre.
    for &(s, t, _) in &profiles[0].points {
        assert!((t - (300.0 + 100.0 * s)).abs() < 1.5, "T({s}) = {t}");
    }
    assert!(profiles[0].points.len() > 15);
}

#[test]
fn heated_drum_on_the_gpu_heats_like_the_cpu_reference() {
    let text = std::fs::read_to_string("scenarios/drum_heated.toml")
        .unwrap()
        .replace("diameter_d = 30", "diameter_d = 10")
        .replace("conductivity = 1.0 ", "conductivity = 1000.0 ")
        .replace("settle = 0.2", "settle = 0.01")
        .replace("revolutions = 0.25", "duration = 0.02");
    let scene = kiln::scene::parse_scene(&text, std::path::Path::new("small_heated.toml")).unwrap();
    let state = common::initial_state(&scene);
    let end = scene.time.total_steps;
    let mut cpu = CpuSimulation::new(&scene, &state);
    cpu.advance_to(end);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    gpu.advance_to(end).unwrap();
    let rise = |p: &Particles| {
        p.temperature[..p.n_free]
            .iter()
            .map(|t| t - 300.0)
            .sum::<f64>()
            / p.n_free as f64
    };
    let (c, g) = (
        rise(&cpu.state().particles),
        rise(&gpu.read_state().unwrap().particles),
    );
    eprintln!("mean temperature rise after {end} steps: CPU {c:.6} K, GPU {g:.6} K");
    assert!(c > 1e-3, "the bed should have warmed ({c} K)");
    // Same contacts from the same start; chaotic detail moves contact areas a little, so the
    // bed-average rise agrees to a few per cent rather than to round-off.
    assert!((g / c - 1.0).abs() < 0.05, "GPU rise {g} K vs CPU {c} K");
}

#[test]
fn peclet_numbers_reproduce_table_10_from_table_11() {
    use kiln::analysis::heating::{characteristic_length, peclet};
    use kiln::scene::{Container, Shape};
    // Table 11: each shape's size (4 mm beads) and k_mix at 5 and 18 rpm [1/s]; Table 10: Pe of
    // glass (α_T = 7.9e-7 m²/s) and aluminium (7.4e-5) at 5 and 18 rpm, as section 6.1.4
    // quotes the diffusivities. Other readings of eq. 6.2 miss every entry by far: λ the
    // diameter by 4×, 1/t_mix = 2π k_mix by 6.3×.
    let d = 0.004;
    let rows = [
        (
            Shape::Circle,
            50.0,
            [2.7e-4, 1.2e-3],
            [3.0, 16.0, 0.037, 0.17],
        ),
        (
            Shape::Square,
            50.0,
            [4.0e-4, 1.4e-3],
            [6.0, 23.0, 0.068, 0.24],
        ),
        (
            Shape::Ellipse { aspect: 0.5 },
            80.0,
            [6.0e-4, 1.2e-3],
            [10.0, 18.0, 0.103, 0.20],
        ),
        (
            Shape::Ellipse { aspect: 0.6 },
            72.0,
            [5.7e-4, 1.1e-3],
            [9.0, 17.0, 0.095, 0.18],
        ),
        (
            Shape::Ellipse { aspect: 0.7 },
            66.0,
            [4.1e-4, 1.7e-3],
            [6.0, 24.0, 0.068, 0.26],
        ),
    ];
    for (shape, size_d, k_mix, pe) in rows {
        let drum = Container::Tumbler {
            shape,
            diameter: size_d * d,
            length: 4.0 * d,
            omega: 1.0,
            wall_material: 0,
        };
        let lambda = characteristic_length(&drum).unwrap();
        for (i, alpha) in [7.9e-7, 7.4e-5].into_iter().enumerate() {
            for (j, k) in k_mix.into_iter().enumerate() {
                let (ours, table) = (peclet(k, alpha, lambda), pe[2 * i + j]);
                // Table 11 prints k_mix to two digits and lists one per shape and rate (each
                // material's run measured its own), Table 10 prints Pe to one to three: 15 %.
                assert!(
                    (ours / table - 1.0).abs() < 0.15,
                    "{shape:?} {size_d} d, alpha {alpha}, k_mix {k}: Pe {ours} against {table}"
                );
            }
        }
    }
}

/// The small heated drum of the GPU-vs-CPU test, with conductivity `k` and extra `[heat]` keys.
fn small_heated_drum(k: &str, companion: &str) -> kiln::scene::Scene {
    let text = std::fs::read_to_string("scenarios/drum_heated.toml")
        .unwrap()
        .replace("diameter_d = 30", "diameter_d = 10")
        .replace("conductivity = 1.0 ", &format!("conductivity = {k} "))
        .replace("settle = 0.2", "settle = 0.01")
        .replace("revolutions = 0.25", "duration = 0.02")
        .replace(
            "wall_conductance_ratio = 1.0",
            "wall_conductance_ratio = 1.3",
        )
        .replace("[time]", &format!("{companion}\n[time]"));
    kiln::scene::parse_scene(&text, std::path::Path::new("small_heated.toml")).unwrap()
}

fn largest_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn companion_field_is_the_run_with_scaled_conductivities() {
    // k = 1 carrying a companion at k x 700, against the run with k = 700 itself; the walls
    // conduct 1.3 times the pairs, so the two ways of forming a wall's Hc round apart.
    let factor = 700.0;
    let with = small_heated_drum(
        "1.0",
        &format!("[heat.companion]\nlabel = \"scaled\"\nconductivity_factor = {factor}"),
    );
    let scaled = small_heated_drum("700.0", "");
    let same = small_heated_drum(
        "1.0",
        "[heat.companion]\nlabel = \"same\"\nconductivity_factor = 1.0",
    );
    let end = with.time.total_steps;
    let ctx = common::gpu();
    let run = |scene: &kiln::scene::Scene| {
        let state = common::initial_state(scene);
        let mut gpu = GpuSimulation::new(&ctx, scene, &state).unwrap();
        gpu.advance_to(end).unwrap();
        (gpu.read_state().unwrap().particles, gpu.stats())
    };
    let (w, w_stats) = run(&with);
    let (s, _) = run(&scaled);
    let (one, _) = run(&same);
    // Heat does not move the grains: the same motion to the bit.
    assert_eq!(w.position, s.position);
    assert_eq!(w.velocity, s.velocity);
    // The companion at x 1 is the scene's own field, to the bit.
    assert_eq!(one.companion_temperature, one.temperature);
    assert_eq!(one.temperature, w.temperature);
    // At x 700 it is the k = 700 run's field to f32 rounding: a wall's Hc rounds apart
    // (700 (2.6 k a) against (2.6 700 k) a) by up to 1e-7 of itself each step, and the
    // differences wander through the bed; 3e-5 K was seen for a rise of 9.7 K. A bound of
    // 1e-3 K (1e-4 of the rise) passes rounding and fails any factor misapplied to a single
    // pass (one wrong contact kind shifts the mean by kelvins).
    let rise = s.temperature[..s.n_free]
        .iter()
        .map(|t| t - 300.0)
        .fold(0.0, f64::max);
    let gap = largest_difference(&w.companion_temperature, &s.temperature);
    eprintln!("companion x {factor} against k x {factor}: largest |dT| {gap:.3e} K of a rise up to {rise:.3} K");
    assert!(rise > 1.0, "the scaled bed should have warmed ({rise} K)");
    assert!(gap < 1e-3, "{gap} K");
    // The statistics column: the companion's mean, not the scene's.
    let mean = |t: &[f64]| t[..w.n_free].iter().sum::<f64>() / w.n_free as f64;
    let reported = w_stats.companion_mean_temperature.unwrap();
    assert!(
        (reported - mean(&w.companion_temperature)).abs() < 1e-3,
        "{reported}"
    );
    assert!(reported - w_stats.mean_temperature.unwrap() > 0.1);

    // The CPU reference carries it the same way: there, in f64, the two runs agree to
    // round-off, and the GPU's companion follows the CPU's as the scene's own field does
    // (a few per cent of the bed-average rise, see the test above).
    let state = common::initial_state(&with);
    let mut cpu = CpuSimulation::new(&with, &state);
    cpu.advance_to(end);
    let mut cpu_scaled = CpuSimulation::new(&scaled, &common::initial_state(&scaled));
    cpu_scaled.advance_to(end);
    let c = &cpu.state().particles;
    let cpu_gap = largest_difference(
        &c.companion_temperature,
        &cpu_scaled.state().particles.temperature,
    );
    assert!(
        cpu_gap < 1e-9,
        "CPU companion vs CPU k x {factor}: {cpu_gap} K"
    );
    let mean_rise = |t: &[f64]| mean(t) - 300.0;
    let (cr, gr) = (
        mean_rise(&c.companion_temperature),
        mean_rise(&w.companion_temperature),
    );
    assert!(
        (gr / cr - 1.0).abs() < 0.05,
        "GPU companion rise {gr} K vs CPU {cr} K"
    );
}

#[test]
fn companion_field_resumes_bit_for_bit() {
    let scene = small_heated_drum(
        "1.0",
        "[heat.companion]\nlabel = \"al\"\nconductivity_factor = 1000.0",
    );
    let end = scene.time.total_steps;
    let ctx = common::gpu();
    let state = common::initial_state(&scene);
    let mut straight = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    straight.advance_to(end).unwrap();
    let mut first = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    first.advance_to(end / 2 + 7).unwrap();
    let half = first.read_state().unwrap();
    assert!(!half.particles.companion_temperature_pending.is_empty());
    let mut second = GpuSimulation::new(&ctx, &scene, &half).unwrap();
    second.advance_to(end).unwrap();
    let (a, b) = (
        straight.read_state().unwrap().particles,
        second.read_state().unwrap().particles,
    );
    assert_eq!(a.companion_temperature, b.companion_temperature);
    assert_eq!(a.temperature, b.temperature);
}

/// Fig. 45's profiles: a heated drum writes θ = (T − T0)/(TW − T0) against r/R at the first
/// statistics row where the bed's ⟨θ⟩ reached 0.1, and a run stopped before that row or after
/// it and resumed writes the same file (the profiles travel in the state's record).
#[test]
fn profiles_at_a_tenth_of_the_heating_are_written_dimensionless_and_survive_a_resume() {
    use kiln::run::{run_scene, Resume, RunOptions};
    let ctx = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    // Conductive, light beads: ⟨θ⟩ passes 0.1 near t = 0.017 s of the 0.04 s run.
    let text = common::TinyDrum::new("theta")
        .material("conductivity = 40.0\nheat_capacity = 2.0")
        .heated(400.0, 300.0)
        .time(0.0, 0.04, 0.001)
        .text();
    let scene_at = |out: &str| {
        let mut s = common::scene(&text);
        s.output = dir.path().join(out);
        s
    };
    let straight = scene_at("straight");
    run_scene(&ctx, &straight, &RunOptions::default()).unwrap();
    let csv = std::fs::read_to_string(straight.output.join("profiles_theta.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 10, "{csv}");
    for r in &rows {
        assert!(r[1] > 0.0 && r[1] < 1.0, "r/R in (0, 1): {r:?}");
        assert!(r[2] >= 0.0 && r[2] <= 1.0, "θ in [0, 1]: {r:?}");
    }
    // Hotter towards the wall along the deepest plane, as heat enters there.
    let deep: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] == 90.0).collect();
    assert!(deep.last().unwrap()[2] > deep[0][2], "{deep:?}");
    let summary = kiln::run::read_state_file(&straight.output.join("state.json"), None).unwrap();
    let theta = summary.record.theta_profiles.unwrap();
    assert!(
        theta.mean_theta >= 0.1 && theta.mean_theta < 0.15,
        "{}",
        theta.mean_theta
    );

    for stop in [1000, 3000] {
        let split = scene_at(&format!("stopped_{stop}"));
        let opts = RunOptions {
            stop_at_step: Some(stop),
            ..Default::default()
        };
        run_scene(&ctx, &split, &opts).unwrap();
        let opts = RunOptions {
            resume: Some(Resume::Latest),
            ..Default::default()
        };
        run_scene(&ctx, &split, &opts).unwrap();
        assert_eq!(
            std::fs::read_to_string(split.output.join("profiles_theta.csv")).unwrap(),
            csv,
            "stopped at step {stop}"
        );
    }
}

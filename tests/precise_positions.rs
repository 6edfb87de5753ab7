//! Positions that keep slow motions (issue 11): impacts converge as dt shrinks, and the GPU
//! stays with the f64 CPU reference at every dt, wherever the spheres are.

mod common;

use glam::DVec3;
use kiln::cpu::CpuSimulation;
use kiln::gpu::{GpuContext, GpuSimulation};
use kiln::scene::Scene;
use kiln::state::SimState;

/// A head-on impact of the two 100 µm quartz spheres at 0.5 m/s, 10 nm apart, with dt the
/// given fraction of the Hertz contact time, run until 12 Hertz contact times after touch.
fn impact(yield_stress: Option<f64>, dt_fraction: f64) -> Scene {
    let text = |duration: f64| {
        common::collision_text(0.5, 0.0, yield_stress, 0.35, "\"auto\"")
            .replace("gap = 0.0002", "gap = 1.0e-8")
            .replace(
                "duration = 2.0e-6",
                &format!("duration = {duration:e}\ndt_fraction = {dt_fraction:e}"),
            )
    };
    let probe = common::scene(&text(1.0e-6));
    let contact_time = 10.0 * probe.time.dt_limit;
    // A nearly plastic contact lasts several Hertz times; the pair must have parted.
    common::scene(&text(1.0e-8 / 0.5 + 12.0 * contact_time))
}

fn shifted(scene: &Scene, by: DVec3) -> SimState {
    let mut state = common::initial_state(scene);
    state.particles.position.iter_mut().for_each(|x| *x += by);
    state
}

fn relative_velocity(state: &SimState) -> DVec3 {
    state.particles.velocity[0] - state.particles.velocity[1]
}

/// Restitution of the impact on the CPU and on the GPU, and the GPU's kinetic energy ratio.
fn restitution(ctx: &GpuContext, scene: &Scene, state: &SimState) -> (f64, f64, f64) {
    let v_in = relative_velocity(state);
    let mut cpu = CpuSimulation::new(scene, state);
    cpu.advance_to(scene.time.total_steps);
    let mut gpu = GpuSimulation::new(ctx, scene, state).expect("gpu");
    gpu.advance_to(scene.time.total_steps).expect("run");
    let g = gpu.read_state().expect("state");
    let e = |s: &SimState| -relative_velocity(s).x / v_in.x;
    let p = &g.particles;
    let ke = |v: &[DVec3]| v[0].length_squared() + v[1].length_squared();
    (
        e(cpu.state()),
        e(&g),
        ke(&p.velocity[..2]) / ke(&state.particles.velocity[..2]),
    )
}

#[test]
fn impacts_converge_as_dt_shrinks_and_the_gpu_keeps_to_the_cpu_anywhere() {
    let ctx = common::gpu();
    // Elastic; elastic–plastic (v/v_y ≈ 5, Thornton 1997); nearly fully plastic (v/v_y ≈ 500).
    let cases = [
        ("elastic", None),
        ("elastic-plastic", Some(4.7e8)),
        ("nearly plastic", Some(7.4e7)),
    ];
    let fractions = [0.1, 0.01, 0.001];
    for (name, yield_stress) in cases {
        let mut limit_cpu = Vec::new();
        for &fraction in &fractions {
            let scene = impact(yield_stress, fraction);
            for centre in [0.0, 0.5] {
                let state = shifted(&scene, DVec3::new(centre, 0.0, 0.0));
                let (e_cpu, e_gpu, _) = restitution(&ctx, &scene, &state);
                eprintln!("{name}: dt = t_c × {fraction}, centre {centre} m: e CPU {e_cpu:.6}, GPU {e_gpu:.6}");
                // Leapfrog at t_c/10 may gain a few 1e-4 of energy in an elastic impact.
                assert!(e_cpu > 0.0 && e_cpu < 1.01, "{name}: restitution {e_cpu}");
                assert!(
                    (e_gpu / e_cpu - 1.0).abs() < 1e-3,
                    "{name} at dt = t_c × {fraction}, centred {centre} m from the origin: GPU e = {e_gpu}, CPU e = {e_cpu}"
                );
                if centre == 0.0 {
                    limit_cpu.push(e_cpu);
                }
            }
        }
        // Convergence: the coarse step's error against the finest exceeds the middle one's.
        let finest = limit_cpu[2];
        assert!(
            (limit_cpu[1] - finest).abs() <= (limit_cpu[0] - finest).abs() + 1e-9,
            "{name}: restitution does not converge: {limit_cpu:?}"
        );
    }
}

#[test]
fn elastic_impact_a_metre_from_the_origin_conserves_energy() {
    let ctx = common::gpu();
    let scene = impact(None, 0.01);
    let state = shifted(&scene, DVec3::new(1.0, 0.0, 0.0));
    let (_, _, ratio) = restitution(&ctx, &scene, &state);
    assert!((ratio - 1.0).abs() < 1e-4, "kinetic energy ratio {ratio}");
}

#[test]
fn collision_rows_hold_the_jkr_force_at_their_own_overlap() {
    use common::quartz::{jkr_break_radius, jkr_force, jkr_overlap, pull_off, r_star, GAMMA};
    let dir = tempfile::tempdir().unwrap();
    let text = common::collision_text(0.5, 0.0, None, 0.35, "\"auto\"")
        .replace(
            "friction = 0.35",
            &format!("friction = 0.35\nsurface_energy = {GAMMA:e}"),
        )
        .replace("gap = 0.0002", "gap = 1.0e-8")
        .replace(
            "duration = 2.0e-6",
            "duration = 3.0e-6\ndt_fraction = 0.001",
        );
    let mut scene = common::scene(&text);
    scene.output = dir.path().to_owned();
    let ctx = common::gpu();
    kiln::run::run_scene(&ctx, &scene, &kiln::run::RunOptions::default()).expect("run");
    let csv = std::fs::read_to_string(dir.path().join("collision.csv")).unwrap();
    let r = r_star();
    let fc = pull_off(r);
    // The JKR force at an overlap, on the stable branch (a above the break radius), where δ(a)
    // increases: bisection.
    let jkr_at = |delta: f64| {
        let (mut lo, mut hi) = (jkr_break_radius(r), 1.0e-5);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if jkr_overlap(mid, r) < delta {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        jkr_force(0.5 * (lo + hi), r)
    };
    let rows: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[1], v[2])
        })
        .collect();
    assert!(rows.len() > 100, "{} rows", rows.len());
    assert!(
        rows[0].0 >= 0.0,
        "the first row is at first contact, not in free flight: {:?}",
        rows[0]
    );
    let mut worst = 0.0f64;
    for &(overlap, force) in rows.iter().filter(|r| r.1 != 0.0) {
        // collision.csv: repulsive positive.
        worst = worst.max((force - jkr_at(overlap)).abs() / fc);
    }
    eprintln!(
        "{} rows, worst departure from the JKR curve {worst:.2e} F_c",
        rows.len()
    );
    assert!(
        worst < 1e-4,
        "collision.csv departs from the JKR curve by {worst:e} F_c"
    );
}

/// The sticking velocity of the closed-form JKR curve: ½ m* V_s² = −∫ F dδ from touch to break
/// (as in tests/adhesion.rs).
fn closed_form_sticking_velocity() -> f64 {
    use common::quartz::*;
    let r = r_star();
    let (a_break, a_touch) = (jkr_break_radius(r), jkr_touch_radius(r));
    let n = 20000;
    let mut work = 0.0;
    for k in 0..n {
        let a0 = a_break + (a_touch - a_break) * k as f64 / n as f64;
        let a1 = a_break + (a_touch - a_break) * (k + 1) as f64 / n as f64;
        work -=
            0.5 * (jkr_force(a0, r) + jkr_force(a1, r)) * (jkr_overlap(a1, r) - jkr_overlap(a0, r));
    }
    (2.0 * work / m_star()).sqrt()
}

/// The JKR sticking velocity found by bisection: the largest impact speed at which the neck
/// holds (elastic, undamped: a stuck pair keeps its contact open). 12 halvings of [0.8, 1.2]
/// of the closed-form value resolve it to 1e-4.
fn sticking_velocity(ctx: &GpuContext, dt: f64, estimate: f64, on_gpu: bool, centre: f64) -> f64 {
    use common::quartz::GAMMA;
    let (mut lo, mut hi) = (0.8 * estimate, 1.2 * estimate);
    for _ in 0..12 {
        let v = 0.5 * (lo + hi);
        let text = common::collision_text(v, 0.0, None, 0.35, &format!("{dt:e}"))
            .replace(
                "friction = 0.35",
                &format!("friction = 0.35\nsurface_energy = {GAMMA:e}"),
            )
            .replace("gap = 0.0002", "gap = 1.0e-9")
            .replace("duration = 2.0e-6", "duration = 1.5e-5");
        let scene = common::scene(&text);
        let state = shifted(&scene, DVec3::new(centre, 0.0, 0.0));
        let stuck = if on_gpu {
            let mut gpu = GpuSimulation::new(ctx, &scene, &state).expect("gpu");
            gpu.advance_to(scene.time.total_steps).expect("run");
            !gpu.read_state().expect("state").contacts.is_empty()
        } else {
            let mut cpu = CpuSimulation::new(&scene, &state);
            cpu.advance_to(scene.time.total_steps);
            cpu.pair_history(0, 1).is_some()
        };
        if stuck {
            lo = v;
        } else {
            hi = v;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn sticking_velocity_converges_as_dt_shrinks_and_the_gpu_keeps_to_the_cpu() {
    let ctx = common::gpu();
    let estimate = closed_form_sticking_velocity();
    let dts = [2.0e-8, 5.0e-9, 1.0e-9];
    let mut cpu_values = Vec::new();
    for dt in dts {
        let cpu = sticking_velocity(&ctx, dt, estimate, false, 0.0);
        let gpu = sticking_velocity(&ctx, dt, estimate, true, 0.0);
        eprintln!("dt = {dt:e} s: sticking velocity CPU {cpu:.6e}, GPU {gpu:.6e} m/s (closed form {estimate:.6e})");
        assert!(
            cpu > 0.801 * estimate && cpu < 1.199 * estimate,
            "bisection left its bracket"
        );
        cpu_values.push((cpu, gpu));
    }
    // Measured: 7.7e-4, 7.8e-4, 4.9e-4. (With the overlap formed as r_i + r_j − |d| in f32, whose
    // spacing near 2R is 1/190 of the neck's depth, it was 2.6e-3 and 1.5e-3; see
    // `pair_separation` in common.wgsl.)
    for (&dt, &(cpu, gpu)) in dts.iter().zip(&cpu_values) {
        assert!(
            (gpu / cpu - 1.0).abs() < 1e-3,
            "at dt = {dt:e}: GPU {gpu}, CPU {cpu}"
        );
    }
    // The same 0.5 m from the origin, at the finest step.
    let (cpu, gpu) = cpu_values[2];
    let far = sticking_velocity(&ctx, dts[2], estimate, true, 0.5);
    assert!(
        (far / cpu - 1.0).abs() < 1e-3,
        "0.5 m out: GPU {far}, at the origin {gpu}, CPU {cpu}"
    );
    // Both converge on the closed-form value as dt shrinks.
    for pick in [|p: &(f64, f64)| p.0, |p: &(f64, f64)| p.1] {
        let errors: Vec<f64> = cpu_values
            .iter()
            .map(|p| (pick(p) / estimate - 1.0).abs())
            .collect();
        assert!(
            errors[2] < errors[0] && errors[2] < 3e-3,
            "the sticking velocity does not converge on the closed form: {cpu_values:?}"
        );
    }
}

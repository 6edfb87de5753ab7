//! Adhesive (JKR) contacts against the closed forms of Johnson, Kendall & Roberts (1971) as
//! used by Thornton & Ning (1998): snap-on at −8/9 F_c, the minimum −F_c, the break at
//! −5/9 F_c and its overlap, the sticking velocity, and the Γ → 0 limit.

mod common;

use kiln::cpu::CpuSimulation;
use kiln::gpu::GpuSimulation;
use std::f64::consts::PI;

use common::quartz::{
    e_star, jkr_break_radius, jkr_force, jkr_overlap, jkr_touch_radius, m_star, r_star, GAMMA,
};

fn pull_off() -> f64 {
    common::quartz::pull_off(r_star())
}

/// Break overlap of the JKR neck: dδ/da = 0 at a³ = πΓR*²/(4E*), where δ = −3a²/R*, i.e.
/// δ_f = −3 (πΓ/(4E*))^{2/3} R*^{1/3}.
fn break_overlap() -> f64 {
    -3.0 * (PI * GAMMA / (4.0 * e_star())).powf(2.0 / 3.0) * r_star().cbrt()
}

fn scene(speed: f64, gamma: f64, damping: f64) -> kiln::scene::Scene {
    let text = common::collision_text(speed, 0.0, None, 0.35, "2.0e-10")
        .replace(
            "friction = 0.35",
            &format!("friction = 0.35\nsurface_energy = {gamma:e}\ndamping = {damping:e}"),
        )
        .replace("duration = 2.0e-6", "duration = 4.0e-5");
    common::scene(&text)
}

/// Runs a head-on impact and returns every (overlap, normal force on 0 along +x) of the
/// contact, and whether the pair separated.
fn impact(speed: f64, gamma: f64, steps: u64) -> (Vec<(f64, f64)>, bool) {
    let scene = scene(speed, gamma, 0.0);
    let state = common::initial_state(&scene);
    let mut sim = CpuSimulation::new(&scene, &state);
    let mut curve = Vec::new();
    let mut separated = false;
    for _ in 0..steps {
        let rec = sim.step();
        if rec.force != glam::DVec3::ZERO {
            // Force on particle 0 (left); positive = repulsive.
            curve.push((rec.overlap, -rec.force.x));
        } else if !curve.is_empty() {
            separated = true;
            break;
        }
    }
    (curve, separated)
}

#[test]
fn jkr_contact_snaps_on_pulls_off_and_breaks_where_the_closed_forms_say() {
    let (curve, separated) = impact(0.05, GAMMA, 2_000_000);
    assert!(
        separated,
        "0.05 m/s is above the sticking velocity; the pair must separate"
    );
    let fc = pull_off();
    // Snap-on: the first contact step sits at δ ≈ 0, F = −8/9 F_c.
    let (d0, f0) = curve[0];
    assert!(
        d0 >= 0.0 && d0 < 1e-3 * (-break_overlap()) + 0.05 * 1e-9,
        "first overlap {d0:e}"
    );
    assert!(
        (f0 / (-8.0 / 9.0 * fc) - 1.0).abs() < 0.01,
        "snap-on force {f0:e} vs {:e}",
        -8.0 / 9.0 * fc
    );
    // Minimum −F_c on unloading.
    let f_min = curve.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    assert!(
        (f_min / -fc - 1.0).abs() < 1e-3,
        "minimum force {f_min:e} vs {:e}",
        -fc
    );
    // Break at δ_f, where the curve reaches −5/9 F_c: the last contact step lies within 1 % of
    // δ_f. Near δ_f the radius moves as √(δ − δ_f), so one step of 8e-12 m before the break
    // (0.5 % of δ_f) still sits ~7 % of a above the break radius: its force is checked to 10 %.
    let (d_last, f_last) = *curve.last().unwrap();
    assert!(
        d_last >= break_overlap() && (d_last / break_overlap() - 1.0).abs() < 0.01,
        "break overlap {d_last:e} vs {:e}",
        break_overlap()
    );
    assert!(
        (f_last / (-5.0 / 9.0 * fc) - 1.0).abs() < 0.1,
        "force before the break {f_last:e} vs {:e}",
        -5.0 / 9.0 * fc
    );
    // The law's own break point is exactly the closed form's.
    let a_b = kiln::laws::adhesion::jkr_break_radius(e_star(), r_star(), GAMMA);
    let f_b = kiln::laws::adhesion::jkr_force(a_b, e_star(), r_star(), GAMMA);
    assert!(
        (f_b / (-5.0 / 9.0 * fc) - 1.0).abs() < 1e-12,
        "F(a_break) = {f_b:e}"
    );
}

/// The sticking velocity: the kinetic energy the neck absorbs between touch (δ = 0) and break
/// (δ_f), W = −∫ F dδ along the JKR curve, gives ½ m* V_s² = W. Integrated here from the
/// closed-form curve parametrised by the contact radius.
fn sticking_velocity() -> f64 {
    let r = r_star();
    let (force, overlap) = (|a: f64| jkr_force(a, r), |a: f64| jkr_overlap(a, r));
    let (a_break, a_touch) = (jkr_break_radius(r), jkr_touch_radius(r));
    let n = 20000;
    let mut work = 0.0;
    for k in 0..n {
        let (a0, a1) = (
            a_break + (a_touch - a_break) * k as f64 / n as f64,
            a_break + (a_touch - a_break) * (k + 1) as f64 / n as f64,
        );
        work -= 0.5 * (force(a0) + force(a1)) * (overlap(a1) - overlap(a0));
    }
    (2.0 * work / m_star()).sqrt()
}

#[test]
fn impacts_below_the_sticking_velocity_stick_and_above_rebound() {
    let v_s = sticking_velocity();
    eprintln!("sticking velocity from the JKR curve: {v_s:.4e} m/s");
    let (_, stuck_separated) = impact(0.9 * v_s, GAMMA, 400_000);
    let (_, rebound_separated) = impact(1.1 * v_s, GAMMA, 400_000);
    assert!(!stuck_separated, "an impact at 0.9 V_s must stick");
    assert!(rebound_separated, "an impact at 1.1 V_s must rebound");
}

#[test]
fn vanishing_surface_energy_recovers_hertz() {
    use kiln::laws::adhesion::jkr_normal;
    use kiln::laws::normal::thornton_normal;
    for eta in [1e-9, 1e-8, 1e-7] {
        let hertz = thornton_normal(eta, eta, e_star(), r_star(), None).force;
        let jkr = jkr_normal(eta, 1e-9, e_star(), r_star(), 1e-12)
            .unwrap()
            .force;
        assert!(
            (jkr / hertz - 1.0).abs() < 1e-3,
            "eta {eta:e}: JKR {jkr:e} vs Hertz {hertz:e}"
        );
    }
}

#[test]
fn adhesive_collision_on_the_gpu_matches_the_cpu_reference() {
    let scene = scene(0.05, GAMMA, 0.0);
    let state = common::initial_state(&scene);
    let ctx = common::gpu();
    let mut gpu = GpuSimulation::new(&ctx, &scene, &state).unwrap();
    let mut cpu = CpuSimulation::new(&scene, &state);
    let steps = 60_000;
    cpu.advance_to(steps);
    gpu.advance_to(steps).unwrap();
    let (g, c) = (
        gpu.read_state().unwrap().particles,
        cpu.state().particles.clone(),
    );
    let (vg, vc) = (
        (g.velocity[0] - g.velocity[1]).x,
        (c.velocity[0] - c.velocity[1]).x,
    );
    eprintln!("after the adhesive impact: relative velocity GPU {vg:.5e}, CPU {vc:.5e} m/s");
    assert!(
        vc < 0.0 && vc > -0.05,
        "the pair rebounds slower than it came: {vc}"
    );
    // The outcome hinges on the neck's work; f32 rounding of 1e-8 m overlaps moves it ~1 %.
    assert!((vg / vc - 1.0).abs() < 0.03, "GPU {vg} vs CPU {vc}");
}

#[test]
fn time_step_too_coarse_for_the_neck_is_refused_with_the_bound() {
    let text = std::fs::read_to_string("scenarios/collision_adhesive.toml").unwrap();
    // The neck is resolved at the speed whose kinetic energy is its work (a few mm/s here),
    // so only a step near the stability limit is too coarse for it.
    let coarse = text.replacen("dt_fraction = 0.001", "dt_fraction = 0.09", 1);
    assert_ne!(coarse, text);
    let scene = kiln::scene::parse_scene(&coarse, std::path::Path::new("coarse.toml")).unwrap();
    let limit = scene.time.neck_dt_limit.unwrap();
    let err = kiln::run::check_time_step(&scene, false)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("adhesive neck") && err.contains(&format!("{limit:.3e}")),
        "{err}"
    );
    // The bound: the break overlap over five steps at the impact speed, or at the slower speed
    // whose kinetic energy ½ m* v² equals the neck's work F_c |δ_f|.
    let neck_speed = (2.0 * pull_off() * -break_overlap() / m_star()).sqrt();
    let expected = -break_overlap() / (5.0 * neck_speed.min(0.5));
    assert!(
        (limit / expected - 1.0).abs() < 1e-9,
        "{limit:e} vs {expected:e}"
    );
    kiln::run::check_time_step(
        &kiln::scene::parse_scene(&text, std::path::Path::new("ok.toml")).unwrap(),
        false,
    )
    .unwrap();
}

/// The relative speed after a head-on impact at `speed` stepped at `dt` (CPU reference).
fn rebound_speed(speed: f64, dt: f64) -> f64 {
    let mut scene = scene(speed, GAMMA, 0.0);
    scene.time.dt = dt;
    let state = common::initial_state(&scene);
    let mut sim = CpuSimulation::new(&scene, &state);
    let mut touched = false;
    for _ in 0..5_000_000u64 {
        let rec = sim.step();
        touched |= rec.force != glam::DVec3::ZERO;
        if touched && rec.force == glam::DVec3::ZERO {
            let p = &sim.state().particles;
            return (p.velocity[1] - p.velocity[0]).x;
        }
    }
    panic!("no separation at {speed} m/s");
}

#[test]
fn a_step_at_the_neck_limit_keeps_the_outcome_of_an_impact_near_sticking() {
    // The neck limit resolves the neck in five steps at the speed whose kinetic energy is the
    // neck's work: where the neck decides the outcome. Just above the sticking velocity the
    // rebound at that step agrees with one 20 times finer.
    let v_s = sticking_velocity();
    for speed in [1.5 * v_s, 3.0 * v_s] {
        let limit = scene(speed, GAMMA, 0.0).time.neck_dt_limit.unwrap();
        let (coarse, fine) = (
            rebound_speed(speed, limit),
            rebound_speed(speed, limit / 20.0),
        );
        eprintln!("{speed:.3e} m/s: rebound {coarse:.4e} at the neck limit {limit:.2e} s, {fine:.4e} at a 20th");
        assert!(
            fine > 0.0 && (coarse / fine - 1.0).abs() < 0.05,
            "{coarse} against {fine}"
        );
    }
}

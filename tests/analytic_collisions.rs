//! The CPU reference against closed-form contact mechanics nobody here wrote:
//! Hertz impact duration and peak overlap (Johnson, Contact Mechanics §11.4), energy
//! conservation of an elastic impact, restitution below 1 past yield (Thornton 1997), and
//! the Hertz static overlap of a particle resting on a wall particle.

mod common;

use glam::{DQuat, DVec3};
use kiln::cpu::CpuSimulation;
use kiln::laws::timestep::{hertz_contact_time, hertz_max_overlap};
use kiln::state::{Particles, SimState};

const R: f64 = 1.0e-4;
const RHO: f64 = 2650.0;
const E: f64 = 7.0e10;
const NU: f64 = 0.3;

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

fn e_star() -> f64 {
    E / (2.0 * (1.0 - NU * NU))
}

/// Runs a two-particle collision on the CPU until the particles separate; returns
/// (contact duration, peak overlap, incoming and outgoing relative velocity).
fn collide(text: &str) -> (f64, f64, DVec3, DVec3) {
    let scene = common::scene(text);
    let state = common::initial_state(&scene);
    let v_in = state.particles.velocity[0] - state.particles.velocity[1];
    let mut sim = CpuSimulation::new(&scene, &state);
    let dt = scene.time.dt;
    let (mut steps_in_contact, mut peak, mut touched) = (0u64, 0.0f64, false);
    for _ in 0..2_000_000 {
        let rec = sim.step();
        if rec.overlap > 0.0 {
            steps_in_contact += 1;
            peak = peak.max(rec.overlap);
            touched = true;
        } else if touched {
            break;
        }
    }
    let p = &sim.state().particles;
    (
        steps_in_contact as f64 * dt,
        peak,
        v_in,
        p.velocity[0] - p.velocity[1],
    )
}

#[test]
fn elastic_impact_matches_hertz_duration_and_peak_overlap() {
    let speed = 0.5;
    // dt = 2e-10 s resolves the ~0.9 µs contact with ~4500 steps: duration quantisation 0.02 %.
    let (duration, peak, _, _) =
        collide(&common::collision_text(speed, 0.0, None, 0.35, "2.0e-10"));
    let (m_star, r_star) = (mass() / 2.0, R / 2.0);
    let t_c = hertz_contact_time(m_star, r_star, e_star(), speed);
    let eta = hertz_max_overlap(m_star, r_star, e_star(), speed);
    // 2.868 in t_c is itself rounded to 4 digits (0.01 %); leapfrog error is O(dt²) ≈ 1e-7.
    assert!(
        (duration / t_c - 1.0).abs() < 2e-3,
        "duration {duration:e} s vs Hertz {t_c:e} s"
    );
    assert!(
        (peak / eta - 1.0).abs() < 1e-3,
        "peak overlap {peak:e} m vs Hertz {eta:e} m"
    );
}

#[test]
fn elastic_impact_conserves_energy() {
    let (_, _, v_in, v_out) = collide(&common::collision_text(0.5, 0.0, None, 0.35, "2.0e-10"));
    let ratio = v_out.length_squared() / v_in.length_squared();
    // Leapfrog is symplectic: the energy error after the impact is O((dt/t_c)²) ≈ 1e-7.
    assert!((ratio - 1.0).abs() < 1e-5, "kinetic energy ratio {ratio}");
    // Head-on and frictionless in effect: the relative velocity is reversed, not deflected
    // (the energy bound above fixes its magnitude).
    let reversal = (v_out + v_in).length() / v_in.length();
    assert!(reversal < 1e-5, "rebound {v_out:?} from {v_in:?}");
}

#[test]
fn restitution_falls_below_one_once_yield_is_passed() {
    // Yield velocity (Thornton 1997, eq. 19, there for a sphere on a wall: 1.56 (p_y^5/(E*^4 ρ))^½):
    // the Hertz work up to yield, (8/15) E* √R* η_y^{5/2} with η_y = (π p_y/(2E*))² R*, equals
    // ½ m* v_y². For two equal spheres (m* = m/2, R* = R/2) that is 0.78 (p_y^5/(E*^4 ρ))^½.
    let p_y: f64 = 0.4e9;
    let (m_star, r_star) = (mass() / 2.0, R / 2.0);
    let eta_y = (std::f64::consts::PI * p_y / (2.0 * e_star())).powi(2) * r_star;
    let work = 8.0 / 15.0 * e_star() * r_star.sqrt() * eta_y.powf(2.5);
    let v_y = (2.0 * work / m_star).sqrt();
    assert!((v_y / (0.78 * (p_y.powi(5) / (e_star().powi(4) * RHO)).sqrt()) - 1.0).abs() < 0.01);
    let restitution = |speed: f64| {
        let (_, _, v_in, v_out) = collide(&common::collision_text(
            speed,
            0.0,
            Some(p_y),
            0.35,
            "1.0e-10",
        ));
        -v_out.x / v_in.x
    };
    let below = restitution(0.2 * v_y);
    eprintln!("v_y = {v_y}");
    let above = restitution(10.0 * v_y);
    eprintln!("restitution below yield {below}, above {above}");
    assert!(
        (below - 1.0).abs() < 1e-4,
        "elastic impact restitution {below}"
    );
    assert!(above < 0.9, "plastic impact restitution {above}");
    // Thornton (1997) eq. 41: e = (6√3/5)^{1/2} [1 − (1/6)(v_y/v)²]^{1/2} [ (v_y/v) / ((v_y/v) + 2√(6/5 − (1/5)(v_y/v)²)) ]^{1/4}
    let r: f64 = 0.1;
    let thornton = (6.0 * 3f64.sqrt() / 5.0).sqrt()
        * (1.0 - r * r / 6.0).sqrt()
        * (r / (r + 2.0 * (1.2 - 0.2 * r * r).sqrt())).powf(0.25);
    // The closed form takes the contact radius during plastic loading as √(R*η) exactly as kiln
    // does; 3 % covers the approximations of its derivation.
    assert!(
        (above / thornton - 1.0).abs() < 0.03,
        "restitution {above} vs Thornton 1997 {thornton}"
    );
}

#[test]
fn resting_particle_settles_to_hertz_static_overlap() {
    // One particle on one wall particle of the same size, under gravity, damped to rest.
    let text = r#"
name = "rest"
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
kind = "box"
width_d = 3
height_d = 3
length_d = 3
[fill]
level = 0.1
[time]
dt = 2.0e-6
duration = 0.1
stats_interval = 0.01
"#;
    let scene = common::scene(text);
    let r: f64 = 0.001;
    let particles = Particles {
        n_free: 1,
        position: vec![
            DVec3::new(0.0, 2.0 * r, 0.0015),
            DVec3::new(0.0, 0.0, 0.0015),
        ],
        velocity: vec![DVec3::ZERO; 2],
        omega: vec![DVec3::ZERO; 2],
        orientation: vec![DQuat::IDENTITY; 2],
        radius: vec![r, r],
        body: vec![0, 1],
        wall_reference: vec![DVec3::new(0.0, 0.0, 0.0015)],
        temperature: vec![],
        ..Particles::default()
    };
    let mut sim = CpuSimulation::new(
        &scene,
        &SimState {
            step: 0,
            particles,
            contacts: vec![],
            plane_contacts: Vec::new(),
            grid: None,
        },
    );
    sim.advance_to(50_000);
    let gap = sim.state().particles.position[0].y - sim.state().particles.position[1].y;
    let overlap = 2.0 * r - gap;
    let m = 1000.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let e_star = 1.0e7 / (2.0 * (1.0 - 0.09));
    let k = 4.0 / 3.0 * e_star * (r / 2.0f64).sqrt();
    let expected = (m * 9.81 / k).powf(2.0 / 3.0);
    assert!(
        (overlap / expected - 1.0).abs() < 1e-3,
        "static overlap {overlap:e} m vs Hertz {expected:e} m"
    );
}

#[test]
fn plastic_restitution_follows_thornton_over_a_range_of_impact_speeds() {
    // Thornton (1997) eq. 41 (the Γ → 0 limit of Thornton & Ning 1998) for v_y/v from 1/2 to 1/50.
    let p_y: f64 = 0.4e9;
    let (m_star, r_star) = (mass() / 2.0, R / 2.0);
    let eta_y = (std::f64::consts::PI * p_y / (2.0 * e_star())).powi(2) * r_star;
    let v_y = (2.0 * 8.0 / 15.0 * e_star() * r_star.sqrt() * eta_y.powf(2.5) / m_star).sqrt();
    let thornton = |r: f64| {
        (6.0 * 3f64.sqrt() / 5.0).sqrt()
            * (1.0 - r * r / 6.0).sqrt()
            * (r / (r + 2.0 * (1.2 - 0.2 * r * r).sqrt())).powf(0.25)
    };
    for ratio in [2.0, 5.0, 20.0, 50.0] {
        let speed = ratio * v_y;
        let (_, _, v_in, v_out) = collide(&common::collision_text(
            speed,
            0.0,
            Some(p_y),
            0.35,
            "5.0e-11",
        ));
        let e = -v_out.x / v_in.x;
        let expected = thornton(1.0 / ratio);
        eprintln!("v/v_y = {ratio}: e = {e:.4}, Thornton (1997) {expected:.4}");
        // The closed form integrates the same force law; what remains is the time step (~1e-4).
        assert!(
            (e / expected - 1.0).abs() < 5e-3,
            "v/v_y = {ratio}: e = {e} vs {expected}"
        );
    }
}

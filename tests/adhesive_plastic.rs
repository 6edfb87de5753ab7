//! Adhesive elastic–plastic contacts (Thornton & Ning 1998) and adhesive tangential contacts
//! (Savkoor & Briggs 1977, Thornton & Yin 1991) against closed forms and a quasi-static energy
//! balance evaluated here, independently of kiln's time integration and contact history.

mod common;

use kiln::cpu::CpuSimulation;
use kiln::laws::adhesion::{plastic_stiffness, thornton_ning_normal, yield_radius};
use kiln::laws::normal::thornton_normal;
use kiln::laws::normal::NormalContact;
use kiln::laws::normal::NormalHistory;
use kiln::laws::tangential::TangentialState;
use kiln::laws::tangential_adhesion::thornton_yin_tangential;
use kiln::materials::Pair;
use std::f64::consts::PI;

use common::quartz::{e_star, g_star, jkr_break_radius, m_star, pull_off, r_star, GAMMA, MU, R};
use common::quartz::{jkr_force as jkr_f, jkr_overlap as jkr_d, jkr_overlap_slope as jkr_dd};

/// Limiting contact pressure of the reference's Fig. 5 (printed "0.3 MPa"; at 0.3 MPa every
/// contact would yield below the snap-on radius, so read as 0.3 GPa).
const SIGMA_Y: f64 = 3.0e8;

/// Contact radius on the stable JKR branch at overlap d, by bisection.
fn jkr_a(d: f64, r: f64) -> f64 {
    let (mut lo, mut hi) = (jkr_break_radius(r), 1e-3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if jkr_d(mid, r) < d {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// Contact radius where the JKR force is f (> 0), by bisection.
fn jkr_a_at_force(f: f64, r: f64) -> f64 {
    let (mut lo, mut hi) = ((PI * GAMMA * r * r / e_star()).cbrt(), 1e-3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if jkr_f(mid, r) < f {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

fn scene_text(
    speed: f64,
    angle: f64,
    gamma: f64,
    yield_stress: Option<f64>,
    duration: f64,
) -> String {
    common::collision_text(
        speed,
        angle,
        yield_stress,
        MU,
        "\"auto\"\ndt_fraction = 0.001",
    )
    .replace(
        "friction = 0.35",
        &format!("friction = 0.35\nsurface_energy = {gamma:e}"),
    )
    .replace("gap = 0.0002", "gap = 0.000002")
    .replace("duration = 2.0e-6", &format!("duration = {duration:e}"))
}

/// Runs a collision on the CPU reference to its end; returns (record per contact step with its
/// force as (−F_n, |F_t|, 0), the record index where peeling completed, final relative normal
/// velocity / impact speed).
fn collide(
    speed: f64,
    angle: f64,
    gamma: f64,
    yield_stress: Option<f64>,
) -> (Vec<kiln::cpu::PairRecord>, Option<usize>, f64) {
    let scene = common::scene(&scene_text(speed, angle, gamma, yield_stress, 2.0e-5));
    let state = common::initial_state(&scene);
    let mut sim = CpuSimulation::new(&scene, &state);
    let (mut records, mut peeled, mut ended) = (Vec::new(), None, 0);
    let steps = scene.time.total_steps;
    for _ in 0..steps {
        let rec = sim.step();
        match sim.pair_history(0, 1) {
            Some(h) => {
                if h.peeled && peeled.is_none() {
                    peeled = Some(records.len());
                }
                // Normal and tangential parts along the line of centres (the record holds the
                // force on particle 0 in the world frame).
                let p = &sim.state().particles;
                let n = (p.position[1] - p.position[0]).normalize();
                let f_n = -rec.force.dot(n);
                let f_t = (rec.force + n * f_n).length();
                records.push(kiln::cpu::PairRecord {
                    force: glam::DVec3::new(-f_n, f_t, 0.0),
                    ..rec
                });
            }
            None if !records.is_empty() => {
                ended += 1;
                if ended > 10 {
                    break;
                }
            }
            None => {}
        }
    }
    let p = &sim.state().particles;
    let n = (p.position[1] - p.position[0]).normalize();
    let separation_speed = (p.velocity[1] - p.velocity[0]).dot(n);
    (records, peeled, separation_speed / speed)
}

#[test]
fn plastic_stiffness_meets_the_elastic_stiffness_at_yield() {
    let (e, r) = (e_star(), r_star());
    let a_y = yield_radius(e, r, GAMMA, SIGMA_Y);
    // JKR's central pressure at a_y is the limiting pressure.
    let p0 = 2.0 * e * a_y / (PI * r) - (4.0 * GAMMA * e / (PI * a_y)).sqrt();
    assert!(
        (p0 / SIGMA_Y - 1.0).abs() < 1e-10,
        "central pressure {p0:e}"
    );
    // Eq. 2.15 at a_y: k = 2E*a (3√F1 − 3√Fc)/(3√F1 − √Fc), F1 = 4E*a³/(3R*).
    let (rf1, rfc) = (
        (4.0 * e * a_y.powi(3) / (3.0 * r)).sqrt(),
        pull_off(r).sqrt(),
    );
    let k_elastic = 2.0 * e * a_y * (3.0 * rf1 - 3.0 * rfc) / (3.0 * rf1 - rfc);
    let k_plastic = plastic_stiffness(a_y, a_y, e, r, GAMMA, SIGMA_Y);
    assert!(
        (k_plastic / k_elastic - 1.0).abs() < 1e-9,
        "k_p {k_plastic:e} vs k_e {k_elastic:e}"
    );
    // Far past yield adhesion fades and k_p tends to Thornton's π R* p_y.
    let k_far = plastic_stiffness(1e3 * a_y, a_y, e, r, GAMMA, SIGMA_Y);
    assert!((k_far / (PI * r * SIGMA_Y) - 1.0).abs() < 0.01, "{k_far:e}");
}

#[test]
fn vanishing_surface_energy_recovers_the_non_adhesive_plastic_law() {
    let (e, r, tiny) = (e_star(), r_star(), 1e-15);
    // Load past yield, unload, reload, load further.
    let eta_y = {
        let a = PI * SIGMA_Y * r / (2.0 * e);
        a * a / r
    };
    let path: Vec<f64> = (0..=400)
        .map(|k| {
            let s = k as f64 / 100.0;
            eta_y
                * match k {
                    0..=100 => 10.0 * s,
                    101..=200 => 10.0 - 8.0 * (s - 1.0),
                    201..=300 => 2.0 + 14.0 * (s - 2.0),
                    _ => 16.0 - 20.0 * (s - 3.0),
                }
        })
        .collect();
    let (mut h, mut eta_max, mut worst) = (NormalHistory::default(), 0.0f64, 0.0f64);
    for &eta in &path {
        eta_max = eta_max.max(eta);
        let plain = thornton_normal(eta, eta_max, e, r, Some(SIGMA_Y)).force;
        let Some(adhesive) = thornton_ning_normal(eta, &h, e, r, tiny, Some(SIGMA_Y)) else {
            assert!(
                plain == 0.0,
                "adhesive law out of contact at eta {eta:e} where Thornton gives {plain:e}"
            );
            h = NormalHistory {
                contact_radius: 0.0,
                ..h
            };
            continue;
        };
        h = adhesive.history;
        worst =
            worst.max((adhesive.normal.force - plain).abs() / (k_scale(e, r) * eta_y.powf(1.5)));
    }
    eprintln!("largest difference over the path: {worst:.2e} of the yield force");
    assert!(worst < 1e-6, "{worst:e}");
    // Whole collisions: an oblique plastic impact with Γ = 1e-15 rebounds as with Γ = 0.
    let (_, _, e_adhesive) = collide(0.5, 45.0, tiny, Some(SIGMA_Y));
    let (_, _, e_plain) = collide(0.5, 45.0, 0.0, Some(SIGMA_Y));
    assert!(
        (e_adhesive / e_plain - 1.0).abs() < 1e-5,
        "{e_adhesive} vs {e_plain}"
    );
}

fn k_scale(e: f64, r: f64) -> f64 {
    4.0 / 3.0 * e * r.sqrt()
}

/// The quasi-static prediction of Thornton & Ning's model for a head-on impact at `speed`:
/// load along JKR to the yield radius, then with dF/dη = k_p (eq. 2.19) until the work done
/// equals the impact energy; unload along JKR on R*p (eq. 2.21) to the break; e² is the work
/// returned over the impact energy (0 when the pair sticks).
struct EnergyBalance {
    restitution: f64,
    max_force: f64,
    flattened_radius: f64,
    /// Overlap of the undeformed spheres where the neck breaks [m].
    break_overlap: f64,
}

fn thornton_ning_restitution(speed: f64) -> EnergyBalance {
    let (e, r) = (e_star(), r_star());
    let energy = 0.5 * m_star() * speed * speed;
    let a_y = yield_radius(e, r, GAMMA, SIGMA_Y);
    let eta_y = jkr_d(a_y, r);
    // Elastic loading work from touch (δ = 0) to yield, along the curve in a.
    let a0 = (4.0 * PI * GAMMA * r * r / e).cbrt();
    let n = 20_000;
    let mut work = 0.0;
    for k in 0..n {
        let (a1, a2) = (
            a0 + (a_y - a0) * k as f64 / n as f64,
            a0 + (a_y - a0) * (k + 1) as f64 / n as f64,
        );
        let am = 0.5 * (a1 + a2);
        work += jkr_f(am, r) * jkr_dd(am, r) * (a2 - a1);
    }
    assert!(work < energy, "the impact must yield");
    // Plastic loading: RK4 in η on dF/dη = k_p(a(η)), a(η) the elastic JKR radius.
    let (mut eta, mut f) = (eta_y, jkr_f(a_y, r));
    let h = eta_y * 1e-3;
    let kp = |eta: f64| {
        let a = jkr_a(eta, r);
        let (rf1, rfc) = ((4.0 * e * a.powi(3) / (3.0 * r)).sqrt(), pull_off(r).sqrt());
        (3.0 * PI * r * SIGMA_Y * rf1 - 2.0 * e * a_y * rfc) / (3.0 * rf1 - rfc)
    };
    loop {
        let f_next = f + h / 6.0 * (kp(eta) + 4.0 * kp(eta + 0.5 * h) + kp(eta + h));
        let step_work = 0.5 * (f + f_next) * h;
        if work + step_work >= energy {
            let frac = (energy - work) / step_work;
            eta += frac * h;
            f += frac * (f_next - f);
            break;
        }
        work += step_work;
        eta += h;
        f = f_next;
    }
    // Unloading on R*p (eq. 2.21 with F_1max from the elastic contact radius at η_max).
    let a_max = jkr_a(eta, r);
    let f1_max = 4.0 * e * a_max.powi(3) / (3.0 * r);
    let r_p = r * f1_max / (f + (4.0 * pull_off(r) * f1_max).sqrt());
    let a_break = (PI * GAMMA * r_p * r_p / (4.0 * e)).cbrt();
    let mut returned = 0.0;
    for k in 0..n {
        let (a1, a2) = (
            a_break + (a_max - a_break) * k as f64 / n as f64,
            a_break + (a_max - a_break) * (k + 1) as f64 / n as f64,
        );
        let am = 0.5 * (a1 + a2);
        returned += jkr_f(am, r_p) * jkr_dd(am, r_p) * (a2 - a1);
    }
    let shift = eta - jkr_d(a_max, r_p);
    EnergyBalance {
        restitution: (returned.max(0.0) / energy).sqrt(),
        max_force: f,
        flattened_radius: r_p,
        break_overlap: shift + jkr_d(a_break, r_p),
    }
}

#[test]
fn adhesive_plastic_restitution_follows_the_thornton_ning_energy_balance() {
    // Tolerance 2e-3: the step (1e-3 of the Hertz time) resolves the loading curve to ~1e-4.
    for speed in [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0] {
        let predicted = thornton_ning_restitution(speed).restitution;
        let (records, _, measured) = collide(speed, 0.0, GAMMA, Some(SIGMA_Y));
        assert!(!records.is_empty());
        eprintln!(
            "v = {speed:4} m/s: e = {measured:.4}, Thornton-Ning energy balance {predicted:.4}"
        );
        assert!(
            (measured - predicted).abs() < 2e-3,
            "v = {speed}: e = {measured} vs {predicted}"
        );
    }
}

#[test]
fn yielded_contact_pulls_off_at_its_reduced_force_and_breaks_where_its_neck_ends() {
    let (records, _, e) = collide(0.5, 0.0, GAMMA, Some(SIGMA_Y));
    assert!(e > 0.0, "0.5 m/s rebounds");
    let balance = thornton_ning_restitution(0.5);
    let peak = records
        .iter()
        .map(|r| -r.force.x)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        (peak / balance.max_force - 1.0).abs() < 1e-3,
        "peak force {peak:e} vs the energy balance's {:e}",
        balance.max_force
    );
    let f_cu = pull_off(balance.flattened_radius);
    // Until the break (afterwards the flattened surfaces are apart: zero radius).
    let after_peak: Vec<_> = records
        .iter()
        .skip_while(|r| -r.force.x < peak)
        .take_while(|r| r.contact_radius > 0.0)
        .collect();
    let f_min = after_peak
        .iter()
        .map(|r| -r.force.x)
        .fold(f64::INFINITY, f64::min);
    let last = after_peak.last().unwrap();
    let step = (after_peak[after_peak.len() - 2].overlap - last.overlap).abs();
    eprintln!(
        "R*p/R* = {:.4}, F_cU = {f_cu:.4e} N, minimum {f_min:.4e} N; last contact step at {:.4e} m, break predicted at {:.4e} m (one step {step:.2e} m)",
        balance.flattened_radius / r_star(),
        last.overlap,
        balance.break_overlap
    );
    assert!(
        balance.flattened_radius > r_star(),
        "flattened radius exceeds R*"
    );
    assert!(
        (f_min / -f_cu - 1.0).abs() < 2e-3,
        "minimum {f_min:e} vs -F_cU {:e}",
        -f_cu
    );
    // The neck holds to the break point and no further: the last contact step lies within one
    // step above it, its force between −F_cU and the break force −5/9 F_cU.
    assert!(
        last.overlap >= balance.break_overlap
            && last.overlap - balance.break_overlap <= 1.01 * step,
        "{:e} vs {:e}",
        last.overlap,
        balance.break_overlap
    );
    assert!(
        -last.force.x <= -5.0 / 9.0 * f_cu && -last.force.x >= -f_cu,
        "{:e}",
        -last.force.x
    );
}

/// Without slip the tangential force of an oblique impact grows as Mindlin's
/// F_t ≈ 4(G*/E*) tan θ F_n (k_t = 8G*a against k_n = 2E*a, tangential displacement tan θ times
/// the normal one), while peeling needs F_t² = 16(F_nF_c + F_c²)G*/E* (eq. 2.25): the load
/// reaches it once F_n ≈ F_c E*/(G* tan² θ). Below the critical angle θ_c = atan √(F_c E*/(G*
/// F_max)) a contact peels only as its neck lets go (F_n → −F_c makes eq. 2.25's peeling force
/// vanish); well above it, while it carries load. Where it peels, F_t is eq. 2.25's force.
#[test]
fn oblique_impacts_peel_under_load_only_above_the_savkoor_briggs_critical_angle() {
    let (records, _, _) = collide(0.5, 0.0, GAMMA, None);
    let f_max = records.iter().map(|r| -r.force.x).fold(0.0, f64::max);
    let theta_c = (pull_off(r_star()) * e_star() / (g_star() * f_max))
        .sqrt()
        .atan()
        .to_degrees();
    eprintln!("elastic adhesive spheres at 0.5 m/s: peak force {f_max:.3e} N, critical angle {theta_c:.1} deg");
    // Eq. 2.30: below F* the force at peeling exceeds the sliding limit and drops to it.
    let fc = pull_off(r_star());
    let k = 4.0 * g_star() / (MU * MU * e_star());
    let f_star = 2.0 * fc * ((k - 1.0) + (k * (k - 1.0)).sqrt());
    // Whether peeling completes under load (while loading, or above 5 % of the peak force),
    // checking F_t there against eq. 2.25 (or the sliding limit of eq. 2.29 below F*).
    let peels_under_load = |angle: f64, yield_stress: Option<f64>| {
        let (records, peeled, _) = collide(0.5, angle, GAMMA, yield_stress);
        let k = peeled.expect("every contact peels by the time it ends");
        let peak = records
            .iter()
            .enumerate()
            .max_by(|a, b| (-a.1.force.x).total_cmp(&-b.1.force.x))
            .map(|(k, _)| k)
            .unwrap();
        let (f_n, f_t) = (-records[k].force.x, records[k].force.y);
        let expected = if f_n > f_star {
            4.0 * ((f_n * fc + fc * fc) * g_star() / e_star()).sqrt()
        } else {
            MU * (f_n + 2.0 * fc)
        };
        eprintln!("{angle:>5.1} deg (yield {yield_stress:?}): peeled at F_n = {f_n:.3e} N with F_t = {f_t:.3e} N (eq. 2.25/2.29: {expected:.3e}), step {k} of {}, peak at {peak}", records.len());
        if f_n > 0.05 * f_max {
            assert!(
                (f_t / expected - 1.0).abs() < 0.02,
                "{angle} deg: F_t {f_t:e} at peeling vs {expected:e}"
            );
        }
        k <= peak || f_n > 0.05 * f_max
    };
    for angle in [0.5 * theta_c, 0.7 * theta_c] {
        assert!(
            !peels_under_load(angle, None),
            "{angle} deg peels under load"
        );
    }
    for angle in [1.5 * theta_c, 30.0, 45.0, 60.0, 75.0] {
        assert!(
            peels_under_load(angle, None),
            "{angle} deg does not peel under load"
        );
    }
    // The reference's Fig. 6 cases (plastic, 0.5 m/s): 15 deg already peels under load here.
    for angle in [15.0, 30.0] {
        assert!(
            peels_under_load(angle, Some(SIGMA_Y)),
            "plastic {angle} deg"
        );
    }
}

#[test]
fn tangential_loading_peels_at_savkoor_briggs_and_slides_at_the_thornton_yin_limit() {
    let (e, g) = (e_star(), g_star());
    let fc = pull_off(r_star());
    // Eq. 2.30: where peeling and sliding coincide.
    let k = 4.0 * g / (MU * MU * e);
    let f_star = 2.0 * fc * ((k - 1.0) + (k * (k - 1.0)).sqrt());
    for (label, f_n) in [("F_n > F*", 2.0 * f_star), ("F_n < F*", 0.3 * f_star)] {
        let a = jkr_a_at_force(f_n, r_star());
        let peel = 4.0 * ((f_n * fc + fc * fc) * g / e).sqrt(); // eq. 2.25
        let slide = MU * (f_n + 2.0 * fc); // eq. 2.29
        let mut state = TangentialState::default();
        let mut peeled = false;
        let slip = glam::DVec3::new(peel / (8.0 * g * a) * 1e-3, 0.0, 0.0);
        let (mut force_at_peel, mut last) = (None, 0.0);
        for _ in 0..20_000 {
            let normal = NormalContact {
                force: f_n,
                contact_radius: a,
            };
            let pair = Pair {
                mu: MU,
                e_star: e,
                g_star: g,
                ..Pair::default()
            };
            let t = thornton_yin_tangential(state, peeled, slip, &normal, fc, &pair);
            if t.peeled && !peeled {
                force_at_peel = Some(t.state.force.length());
            }
            (state, peeled, last) = (t.state, t.peeled, t.state.force.length());
        }
        let at_peel = force_at_peel.expect("peeling completes");
        eprintln!("{label}: peeling force {peel:.4e}, sliding limit {slide:.4e}, at peeling {at_peel:.4e}, final {last:.4e} N");
        if f_n > f_star {
            assert!(peel < slide);
            assert!(
                (at_peel / peel - 1.0).abs() < 2e-3,
                "peels at {at_peel:e}, eq. 2.25 {peel:e}"
            );
        } else {
            assert!(peel > slide);
            assert!(
                (at_peel / slide - 1.0).abs() < 1e-9,
                "drops to the sliding limit: {at_peel:e} vs {slide:e}"
            );
        }
        assert!(
            (last / slide - 1.0).abs() < 1e-6,
            "slides at eq. 2.29: {last:e} vs {slide:e}"
        );
    }
}

/// The reference's Fig. 7: a 0.05 m/s impact of elastic adhesive spheres rebounds without
/// damping; with the shipped scenario's damping it sticks and comes to rest at the JKR
/// equilibrium, F = 0 at a³ = 9πΓR*²/E*, δ_eq = a²/R* − 2√(πΓa/E*).
#[test]
fn damping_lets_a_fast_adhesive_impact_stick_at_the_jkr_equilibrium() {
    let text = std::fs::read_to_string("scenarios/collision_adhesive_damped.toml").unwrap();
    let a = (9.0 * PI * GAMMA * r_star().powi(2) / e_star()).cbrt();
    let eta_eq = jkr_d(a, r_star());
    for (damping, sticks) in [("0.0", false), ("3.0e-7", true)] {
        let scene =
            common::scene(&text.replace("damping = 3.0e-7", &format!("damping = {damping}")));
        let mut sim = CpuSimulation::new(&scene, &common::initial_state(&scene));
        sim.advance_to(scene.time.total_steps);
        let p = &sim.state().particles;
        let overlap = 2.0 * R - (p.position[1] - p.position[0]).length();
        let stuck = sim.pair_history(0, 1).is_some();
        eprintln!("damping {damping}: in contact at the end {stuck}, overlap {overlap:.3e} m (JKR equilibrium {eta_eq:.3e} m)");
        assert_eq!(stuck, sticks, "damping {damping}");
        if sticks {
            assert!(
                (overlap / eta_eq - 1.0).abs() < 0.01,
                "rests at {overlap:e}, equilibrium {eta_eq:e}"
            );
        }
    }
}

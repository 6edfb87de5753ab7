//! The small systems the studies measure: a two-sphere impact, an undamped elastic bed, two
//! conducting spheres and a drum for cost, each with the observable it is judged by.

use std::path::Path;
use std::time::Instant;

use glam::DVec3;

use crate::cpu::CpuSimulation;
use crate::gpu::{GpuContext, GpuSimulation};
use crate::model::Model;
use crate::scene::{parse_scene, Scene};
use crate::setup::initial_particles;
use crate::state::SimState;

/// Cost of a setting, measured on the GPU.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cost {
    pub particle_steps_per_second: f64,
    /// Wall-clock seconds per simulated second.
    pub wall_per_simulated: f64,
}

pub fn scene(text: &str, what: &str) -> Scene {
    parse_scene(text, Path::new(what))
        .unwrap_or_else(|e| panic!("accuracy study scene {what}: {e}"))
}

/// The scene `text(dt)` gives, with dt = `dt_fraction` × its Hertz contact time (any fraction:
/// the studies go past the guard). The contact time comes from a first parse.
fn at_fraction(text: impl Fn(f64) -> String, dt_fraction: f64, what: &str) -> Scene {
    let probe = scene(&text(1e-9), what);
    scene(&text(dt_fraction * 10.0 * probe.time.dt_limit), what)
}

pub fn initial_state(scene: &Scene) -> SimState {
    SimState {
        step: 0,
        particles: initial_particles(scene).unwrap_or_else(|e| panic!("{}: {e}", scene.name)),
        contacts: Vec::new(),
        plane_contacts: Vec::new(),
        grid: None,
    }
}

/// Two 100 µm quartz spheres of the reference's collision tests, head-on at `speed`, with the
/// time step `dt_fraction` of the Hertz contact time (any fraction: the studies pass the guard).
pub fn impact_scene(speed: f64, yield_stress: Option<f64>, dt_fraction: f64) -> Scene {
    let yield_line = yield_stress
        .map(|y| format!("yield_stress = {y:e}"))
        .unwrap_or_default();
    let text = |dt: f64| {
        format!(
            "name = \"impact\"\n[[material]]\nname = \"quartz\"\nyoung = 7.0e10\npoisson = 0.3\ndensity = 2650.0\nfriction = 0.35\n{yield_line}\n\
             [[species]]\nname = \"p\"\nmaterial = \"quartz\"\nradius = 1.0e-4\n[container]\nkind = \"collision\"\nspeed = {speed}\nangle_deg = 0\ngap = 0.0001\n\
             [time]\ndt = {dt:e}\nduration = 3.0e-6\nstats_interval = 1.0e-6\n"
        )
    };
    at_fraction(text, dt_fraction, "impact")
}

/// What a head-on impact did.
#[derive(Clone, Copy, Debug, Default)]
pub struct Impact {
    pub restitution: f64,
    pub peak_overlap: f64,
    /// Steps in contact × dt [s].
    pub contact_time: f64,
    /// The run stayed finite.
    pub finite: bool,
}

/// Runs an impact on the f64 CPU reference (its discretisation error alone, no f32 rounding).
pub fn impact(scene: &Scene) -> Impact {
    let crate::scene::Container::Collision { speed, .. } = scene.container else {
        panic!("not a collision rig")
    };
    let mut sim = CpuSimulation::new(scene, &initial_state(scene));
    let (mut peak, mut touching_steps, mut started) = (0.0f64, 0u64, false);
    for _ in 0..scene.time.total_steps {
        let rec = sim.step();
        if rec.force != DVec3::ZERO {
            started = true;
            touching_steps += 1;
            peak = peak.max(rec.overlap);
        } else if started {
            break;
        }
    }
    let p = &sim.state().particles;
    let n = (p.position[1] - p.position[0]).normalize_or_zero();
    let separation = (p.velocity[1] - p.velocity[0]).dot(n);
    let finite = p.is_finite() && peak.is_finite();
    Impact {
        restitution: separation / speed,
        peak_overlap: peak,
        contact_time: touching_steps as f64 * scene.time.dt,
        finite,
    }
}

/// Restitution of Thornton's elastic–perfectly-plastic law (eqs. 2.3–2.9 as kiln reads them)
/// in closed form: loading work (2/5)k η_y^{5/2} + F_y(η−η_y) + ½k_p(η−η_y)² = ½m*v² gives
/// η_max; unloading is Hertzian on R*p and returns (2/5) F_max (η_max − η_p).
pub fn thornton_restitution(m_star: f64, r_star: f64, e_star: f64, p_y: f64, speed: f64) -> f64 {
    use crate::laws::normal::{hertz_stiffness, yield_overlap};
    let k = hertz_stiffness(e_star, r_star);
    let eta_y = yield_overlap(e_star, r_star, p_y);
    let f_y = k * eta_y.powf(1.5);
    let k_p = std::f64::consts::PI * p_y * r_star;
    let energy = 0.5 * m_star * speed * speed;
    let w_y = 0.4 * k * eta_y.powf(2.5);
    if energy <= w_y {
        return 1.0;
    }
    // ½k_p s² + F_y s − (energy − w_y) = 0 for s = η_max − η_y.
    let s = (-f_y + (f_y * f_y + 2.0 * k_p * (energy - w_y)).sqrt()) / k_p;
    let f_max = f_y + k_p * s;
    let ratio = (2.0 * f_max + f_y) / (3.0 * f_y);
    let r_p = r_star * (f_y / f_max) * ratio.powf(1.5);
    let s_unload = (f_max / hertz_stiffness(e_star, r_p)).powf(2.0 / 3.0);
    (0.4 * f_max * s_unload / energy).sqrt()
}

/// A box of frictionless, undamped elastic beads dropped under gravity: total energy
/// (kinetic + gravitational + elastic) is a constant of the exact motion.
pub fn bed_scene(dt_fraction: f64, duration: f64) -> Scene {
    let text = |dt: f64| {
        format!(
            "name = \"elastic_bed\"\n[[material]]\nname = \"bead\"\nyoung = 3.0e7\npoisson = 0.3\ndensity = 1000.0\nfriction = 0.0\n\
             [[species]]\nname = \"b\"\nmaterial = \"bead\"\nradius = 0.002\n[container]\nkind = \"box\"\nwidth_d = 5\nheight_d = 8\nlength_d = 3\n\
             [fill]\nlevel = 0.5\njitter = 0.02\n[time]\ndt = {dt:e}\nduration = {duration:e}\nstats_interval = {duration:e}\n"
        )
    };
    at_fraction(text, dt_fraction, "elastic_bed")
}

/// Kinetic + gravitational + Hertz elastic energy of a state [J] (positions at the step,
/// velocities at the half step: the leapfrog's own energy error is part of what is measured).
pub fn total_energy(scene: &Scene, model: &Model, state: &SimState) -> f64 {
    let p = &state.particles;
    let g = scene.gravity;
    let mut e = 0.0;
    for i in 0..p.n_free {
        let (inv_m, inv_i) = model.inverse[i];
        let m = 1.0 / inv_m;
        e += 0.5 * m * p.velocity[i].length_squared() + 0.5 * p.omega[i].length_squared() / inv_i
            - m * g.dot(p.position[i]);
    }
    for i in 0..p.n_free {
        for j in i + 1..p.len() {
            let mut d = p.position[j] - p.position[i];
            if let Some(period) = model.period_z {
                d.z -= period * (d.z / period).round();
            }
            let eta = p.radius[i] + p.radius[j] - d.length();
            if eta > 0.0 {
                let r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                let k = 4.0 / 3.0 * model.pair(p.body[i], p.body[j]).e_star * r_star.sqrt();
                e += 0.4 * k * eta.powf(2.5);
            }
        }
    }
    e
}

/// Largest |E(t) − E(0)| over the releasable potential energy, over a run of the elastic bed, sampled every
/// `sample` steps, on the CPU reference; infinite if the run went non-finite.
pub fn bed_energy_drift(scene: &Scene, sample: u64) -> f64 {
    let state = initial_state(scene);
    let model = Model::new(scene, &state.particles);
    let mut sim = CpuSimulation::new(scene, &state);
    let e0 = total_energy(scene, &model, &state);
    // Scale: the potential energy the bed can release, Σ m g (y − y_lowest).
    let p = &state.particles;
    let lowest = (0..p.n_free)
        .map(|i| p.position[i].y)
        .fold(f64::INFINITY, f64::min);
    let scale: f64 = (0..p.n_free)
        .map(|i| scene.gravity.length() * (p.position[i].y - lowest) / model.inverse[i].0)
        .sum();
    let mut worst = 0.0f64;
    let mut step = 0;
    while step < scene.time.total_steps {
        step = (step + sample).min(scene.time.total_steps);
        sim.advance_to(step);
        let s = sim.snapshot();
        if !s.particles.is_finite() {
            return f64::INFINITY;
        }
        worst = worst.max((total_energy(scene, &model, &s) - e0).abs() / scale);
    }
    worst
}

/// A drum of 4 mm beads (20 d across, 4 d long, half full, 10 rpm, E = 30 MPa, damped) at
/// `dt_fraction` of the Hertz contact time, with optional extra material lines.
pub fn drum_scene(
    dt_fraction: f64,
    young: f64,
    extra_material: &str,
    extra: &str,
    settle: f64,
    duration: f64,
) -> Scene {
    let text = |dt: f64| {
        format!(
            "name = \"cost_drum\"\n[[material]]\nname = \"bead\"\nyoung = {young:e}\npoisson = 0.3\ndensity = 1000.0\nfriction = 0.35\ndamping = 1.3e-5\n{extra_material}\n\
             [[species]]\nname = \"core\"\nmaterial = \"bead\"\nradius = 0.002\nshare = 0.3\n[[species]]\nname = \"rest\"\nmaterial = \"bead\"\nradius = 0.002\nshare = 0.7\n\
             [container]\nkind = \"tumbler\"\nshape = \"circle\"\ndiameter_d = 20\nlength_d = 4\nrpm = 10.0\n[fill]\nlevel = 0.5\narrangement = \"core_periphery\"\n{extra}\n\
             [time]\ndt = {dt:e}\nsettle = {settle:e}\nduration = {duration:e}\nstats_interval = {duration:e}\n"
        )
    };
    at_fraction(text, dt_fraction, "cost_drum")
}

/// Times `steps` GPU steps of `scene` after `warmup` untimed ones.
pub fn gpu_cost(
    ctx: &GpuContext,
    scene: &Scene,
    warmup: u64,
    steps: u64,
) -> Result<Cost, crate::gpu::StepError> {
    let state = initial_state(scene);
    let mut sim = GpuSimulation::new(ctx, scene, &state)?;
    sim.advance_to(warmup)?;
    let start = Instant::now();
    sim.advance_to(warmup + steps)?;
    let seconds = start.elapsed().as_secs_f64();
    let n = state.particles.n_free as f64;
    Ok(Cost {
        particle_steps_per_second: n * steps as f64 / seconds,
        wall_per_simulated: seconds / (steps as f64 * scene.time.dt),
    })
}

/// Two touching, immovable (very heavy) spheres at fixed overlap exchanging heat, with the time
/// step `ratio` × C/ΣHc (eq. 2.35's ratio dt·ΣHc/C). Returns (scene, state, decay rate 2Hc/C).
pub fn conduction_pair(ratio: f64, e_folds: f64) -> (Scene, SimState, f64) {
    const R: f64 = 0.001;
    const RHO: f64 = 1.0e15;
    const K: f64 = 100.0;
    const CAPACITY: f64 = 0.01;
    let overlap = 1.0e-6;
    let hc = 2.0 * K * (R / 2.0 * overlap).sqrt();
    let rate = 2.0 * hc / CAPACITY;
    let dt = ratio * CAPACITY / hc;
    let c = CAPACITY / (RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3));
    let duration = e_folds / rate;
    let text = format!(
        "name = \"conduction\"\ngravity = [0.0, 0.0, 0.0]\n[[material]]\nname = \"m\"\nyoung = 3.0e7\npoisson = 0.3\ndensity = {RHO:e}\nfriction = 0.35\nconductivity = {K}\nheat_capacity = {c:e}\n\
         [[species]]\nname = \"s\"\nmaterial = \"m\"\nradius = {R}\n[container]\nkind = \"collision\"\nspeed = 0.01\n[heat]\ninitial_temperature = 300.0\n\
         [time]\ndt = {dt:e}\nduration = {duration:e}\nstats_interval = {duration:e}\n"
    );
    let scene = scene(&text, "conduction");
    let mut state = initial_state(&scene);
    let p = &mut state.particles;
    p.position[0] = DVec3::ZERO;
    p.position[1] = DVec3::new(2.0 * R - overlap, 0.0, 0.0);
    p.velocity = vec![DVec3::ZERO; 2];
    p.temperature = vec![400.0, 300.0];
    (scene, state, rate)
}

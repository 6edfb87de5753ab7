//! `kiln bench`: throughput of the rotating drums the peer codes run (bench/peers):
//! 4 mm spheres, ρ = 1000 kg/m³, E = 30 MPa, ν = 0.3, μ = 0.35, half full, 5 rpm, periodic
//! along the axis, dt = 1e-5 s. Same protocol as the peers: settle with the drum at rest
//! (untimed), then rotate and time the production steps. Like the peers' Hertz–Mindlin with
//! e = 0.7, the contacts are elastic with damping: c0 = 1.3e-5 s gives e ≈ 0.7 at 0.1–0.5 m/s
//! (0.77 at 0.1 m/s, 0.71 at 0.5 m/s, measured with the CPU reference).

use std::path::Path;
use std::time::Instant;

use crate::gpu::{GpuContext, GpuSimulation};
use crate::scene::{parse_scene, Scene};
use crate::setup::initial_particles;
use crate::state::SimState;

/// Command-line options of `kiln bench`.
#[derive(Clone, Debug, clap::Args)]
pub struct BenchArgs {
    /// Cases to run: d40 (40 d across, 4 d long), d80 (80 d, 4 d), d80l16 (80 d, 16 d), and
    /// d40heat (d40 with conduction: k = 1 W/(m K), c = 840 J/(kg K), walls at 400 K, bed at
    /// 300 K, the peers' heated run), d40companion (d40heat carrying a companion temperature
    /// field at k x 1000), d40adhesion (d40 with Thornton-Ning adhesion at Bo_vdw = 15, eq. 3.1),
    /// d40orientation (d40 advancing orientations, as for Janus images), d40janus (d40adhesion's
    /// beads as Janus particles, face B a quarter of face A's Γ), d40full (adhesion and heat);
    /// large drums d240l40 (about 10⁶ free particles) and d520l80 (about 10⁷), each also with
    /// the suffix "full" (adhesion and heat). Each d40 variant's cost is
    /// printed against d40's (d40janus also against d40adhesion): what a scene pays for that
    /// optional model.
    #[arg(long, value_delimiter = ',', default_values_t = vec!["d40".to_string(), "d40heat".to_string(), "d40adhesion".to_string(), "d40orientation".to_string(), "d40janus".to_string(), "d80".to_string(), "d80l16".to_string()])]
    pub cases: Vec<String>,
    /// Settling steps before timing (drum at rest).
    #[arg(long, default_value_t = 20000)]
    pub settle: u64,
    /// Timed production steps (drum rotating).
    #[arg(long, default_value_t = 5000)]
    pub steps: u64,
    /// Also time each pass on its own after the production run.
    #[arg(long)]
    pub profile: bool,
    /// naga's runtime checks in the kernels: on (as every run), off, or both (each case run
    /// with and then without them, side by side: what the bounds checks cost).
    #[arg(long, default_value = "on", value_parser = ["on", "off", "both"])]
    pub shader_checks: String,
    /// Time rendering 100 000 particles at 1920×1080 instead of the drums.
    #[arg(long)]
    pub render: bool,
}

/// The scenario text of a bench drum.
pub fn drum_scene_text(
    diameter_d: u32,
    length_d: u32,
    physics: Physics,
    settle_steps: u64,
    steps: u64,
) -> String {
    let dt = 1.0e-5;
    let heat = matches!(physics, Physics::Heat | Physics::Companion | Physics::Full);
    // Granular Bond number Bo_vdw = 2πΓR*/(m g) = 15 (eq. 3.1, the reference's base case): with
    // R* = 1 mm and m g = 3.29e-4 N, Γ = 0.785 J/m².
    let adhesion = if matches!(physics, Physics::Adhesion | Physics::Janus | Physics::Full) {
        "surface_energy = 0.785"
    } else {
        ""
    };
    // Janus: the same adhesive beads, each face its own Γ (B a quarter of A), random
    // orientations: what reading the face of every contact costs over plain adhesion.
    let janus = if physics == Physics::Janus {
        "[species.janus]\nface_a = { surface_energy = 0.785 }\nface_b = { surface_energy = 0.196 }"
    } else {
        ""
    };
    // An orientation image makes the run advance quaternions (it is never rendered here).
    let orientation = if physics == Physics::Orientation {
        "[[output.image]]\nname = \"faces\"\ncolor = \"orientation\"\nat = [0.0]"
    } else {
        ""
    };
    let (heat_material, heat_table) = if heat {
        (
            "conductivity = 1.0\nheat_capacity = 840.0",
            if physics == Physics::Companion {
                "[heat]\ninitial_temperature = 300.0\nwall_temperature = 400.0\n\
                 [heat.companion]\nlabel = \"al\"\nconductivity_factor = 1000.0"
            } else {
                "[heat]\ninitial_temperature = 300.0\nwall_temperature = 400.0"
            },
        )
    } else {
        ("", "")
    };
    format!(
        r#"
name = "bench_d{diameter_d}_l{length_d}{suffix}"
[[material]]
name = "peer"
young = 3.0e7
poisson = 0.3
density = 1000.0
friction = 0.35
damping = 1.3e-5
{heat_material}
{adhesion}
[[species]]
name = "bead"
material = "peer"
radius = 0.002
{janus}
[container]
kind = "tumbler"
shape = "circle"
diameter_d = {diameter_d}
length_d = {length_d}
rpm = 5.0
[fill]
level = 0.5
{heat_table}
{orientation}
[time]
dt = {dt:e}
settle = {settle:e}
duration = {duration:e}
stats_interval = {duration:e}
"#,
        suffix = match physics {
            Physics::Plain => "",
            Physics::Heat => "_heat",
            Physics::Companion => "_companion",
            Physics::Adhesion => "_adhesion",
            Physics::Orientation => "_orientation",
            Physics::Janus => "_janus",
            Physics::Full => "_full",
        },
        settle = settle_steps as f64 * dt,
        duration = steps as f64 * dt,
    )
}

/// Optional physics of a bench drum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Physics {
    Plain,
    Heat,
    /// Heat with a companion temperature field (`[heat.companion]`, k x 1000).
    Companion,
    Adhesion,
    Orientation,
    Janus,
    /// Adhesion and heat: the full model.
    Full,
}

/// (diameter, length, physics) of a named case.
fn case_geometry(name: &str) -> Option<(u32, u32, Physics)> {
    match name {
        "d40" => Some((40, 4, Physics::Plain)),
        "d40heat" => Some((40, 4, Physics::Heat)),
        "d40companion" => Some((40, 4, Physics::Companion)),
        "d40adhesion" => Some((40, 4, Physics::Adhesion)),
        "d40orientation" => Some((40, 4, Physics::Orientation)),
        "d40janus" => Some((40, 4, Physics::Janus)),
        "d80" => Some((80, 4, Physics::Plain)),
        "d80l16" => Some((80, 16, Physics::Plain)),
        "d40full" => Some((40, 4, Physics::Full)),
        // About 10⁶ free particles (1 036 800), plain and full.
        "d240l40" => Some((240, 40, Physics::Plain)),
        "d240l40full" => Some((240, 40, Physics::Full)),
        // About 10⁷ (9 734 400): real GPUs.
        "d520l80" => Some((520, 80, Physics::Plain)),
        "d520l80full" => Some((520, 80, Physics::Full)),
        _ => None,
    }
}

/// One measured case.
#[derive(Clone, Debug)]
pub struct BenchResult {
    pub case: String,
    pub particles: usize,
    pub wall_particles: usize,
    pub steps: u64,
    pub dt: f64,
    pub seconds: f64,
    pub rebuilds: u64,
    /// Batches timed (each ends with a reduction and a read-back).
    pub batches: u64,
    pub contacts_per_particle: f64,
    /// Pairs listed per free particle at the last rebuild.
    pub pairs_per_particle: f64,
    /// Device memory of all buffers per free particle [bytes].
    pub bytes_per_particle: f64,
    /// The cost model's bytes and flops per particle-step for this bed (`gpu::cost`).
    pub model_cost: crate::gpu::cost::StepCost,
}

impl BenchResult {
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.seconds
    }
}

/// Settles and then times one drum.
pub fn bench_case(
    ctx: &GpuContext,
    scene: &Scene,
    profile: bool,
) -> Result<BenchResult, Box<dyn std::error::Error>> {
    let particles = initial_particles(scene)?;
    let state = SimState {
        step: 0,
        particles,
        contacts: Vec::new(),
        plane_contacts: Vec::new(),
        grid: None,
    };
    let mut sim = GpuSimulation::new(ctx, scene, &state)?;
    let settle = scene.time.settle_steps;
    sim.advance_to(settle)?;
    let before = sim.counters();
    let start = Instant::now();
    sim.advance_to(scene.time.total_steps)?;
    let seconds = start.elapsed().as_secs_f64();
    let n_free = state.particles.n_free;
    // Each touching pair is owned once and counted in the contacts of both its particles.
    let shape = crate::gpu::cost::BedShape {
        listed: sim.counters().pairs as f64 / n_free as f64,
        touching: sim.reduced().contacts as f64 / n_free as f64,
    };
    let result = BenchResult {
        case: scene.name.clone(),
        particles: n_free,
        wall_particles: state.particles.len() - n_free,
        steps: scene.time.total_steps - settle,
        dt: scene.time.dt,
        seconds,
        rebuilds: sim.counters().rebuilds - before.rebuilds,
        batches: sim.counters().batches - before.batches,
        contacts_per_particle: 2.0 * shape.touching,
        pairs_per_particle: shape.listed,
        bytes_per_particle: sim.device_bytes() as f64 / n_free as f64,
        model_cost: crate::gpu::cost::step_cost(sim.kernel_constants(), shape),
    };
    if profile {
        for t in sim.profile_passes(200)? {
            let device = t.device_s.map_or(String::new(), |d| {
                format!(
                    "   device {:>9.1} us/call  {:>6.3} us/particle",
                    d * 1e6,
                    d * 1e6 / n_free as f64
                )
            });
            println!(
                "    {:<16} {:>9.1} us/call  {:>6.3} us/particle{device}",
                t.pass,
                t.host_s * 1e6,
                t.host_s * 1e6 / n_free as f64
            );
        }
    }
    Ok(result)
}

/// Renders a 100 000-particle cube of spheres at 1920×1080, oblique, coloured by speed, and
/// prints the time of each of three renders (the first includes pipeline creation).
pub fn bench_render(ctx: &GpuContext) -> Result<(), Box<dyn std::error::Error>> {
    use glam::{DQuat, DVec3};
    let text = drum_scene_text(40, 4, Physics::Plain, 0, 100);
    let scene = parse_scene(&text, Path::new("<bench render>"))?;
    let side = 47usize; // 47³ = 103 823 spheres
    let d = 0.004;
    let mut position = Vec::new();
    for k in 0..side * side * side {
        let (x, y, z) = (k % side, (k / side) % side, k / (side * side));
        position.push(DVec3::new(x as f64, y as f64, z as f64) * d);
    }
    let n = position.len();
    let particles = crate::state::Particles {
        n_free: n,
        velocity: position
            .iter()
            .map(|p| DVec3::new(p.y, -p.x, 0.0))
            .collect(),
        position,
        omega: vec![DVec3::ZERO; n],
        orientation: vec![DQuat::IDENTITY; n],
        radius: vec![d / 2.0; n],
        body: vec![0; n],
        wall_reference: vec![],
        ..crate::state::Particles::default()
    };
    let state = SimState {
        step: 0,
        particles,
        contacts: vec![],
        plane_contacts: Vec::new(),
        grid: None,
    };
    let opts = crate::render::RenderOptions {
        width: 1920,
        height: 1080,
        coloring: crate::render::Coloring::Speed,
        view: crate::render::View::Oblique,
        show_walls: true,
        slice_thickness: None,
        field_map: false,
        temperature_scale: crate::render::TemperatureScale::Bed,
        scaled_top: 1.0,
    };
    let start = Instant::now();
    let renderer = crate::render::Renderer::new(ctx);
    println!(
        "render pipeline created in {:.3} s",
        start.elapsed().as_secs_f64()
    );
    for k in 0..3 {
        let t = Instant::now();
        let img = renderer.render(ctx, &scene, &state, &opts)?;
        println!(
            "render {k}: {n} particles at {}x{} in {:.3} s",
            img.width(),
            img.height(),
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Runs the requested cases and prints a table.
pub fn run_bench(args: &BenchArgs) -> Result<(), Box<dyn std::error::Error>> {
    let mut ctx = GpuContext::new()?;
    println!("kiln bench on {}", ctx.describe());
    ctx.print_notes();
    if args.render {
        return bench_render(&ctx);
    }
    println!(
        "protocol: {} settling steps (untimed), {} timed steps at 5 rpm, dt = 1e-5 s",
        args.settle, args.steps
    );
    println!(
        "{:<14} {:>7} {:>6} {:>7} {:>8} {:>9} {:>14} {:>9} {:>8} {:>10} {:>7} {:>7}",
        "case",
        "N",
        "walls",
        "steps",
        "dt [s]",
        "wall [s]",
        "p-steps/s",
        "rebuilds",
        "batches",
        "contacts/p",
        "pairs/p",
        "bytes/p"
    );
    // A real GPU's memory bandwidth, for the cost model's prediction (`gpu::cost`).
    let bandwidth = crate::gpu::cost::known_bandwidth(&ctx.info.name)
        .filter(|_| !crate::gpu::context::is_cpu_adapter(&ctx.info));
    let mut results: Vec<(&str, BenchResult)> = Vec::new();
    let checks: &[bool] = match args.shader_checks.as_str() {
        "off" => &[false],
        "both" => &[true, false],
        _ => &[true],
    };
    let runs = args
        .cases
        .iter()
        .flat_map(|case| checks.iter().map(move |&c| (case, c)));
    for (case, with_checks) in runs {
        let (d, l, physics) = case_geometry(case).ok_or_else(|| format!("unknown bench case \"{case}\"; known: d40, d40heat, d40companion, d40adhesion, d40orientation, d40janus, d40full, d80, d80l16, d240l40, d240l40full, d520l80, d520l80full"))?;
        let text = drum_scene_text(d, l, physics, args.settle, args.steps);
        let scene = parse_scene(&text, Path::new(&format!("<bench {case}>")))?;
        ctx.shader_checks = with_checks;
        let r = bench_case(&ctx, &scene, args.profile)?;
        if !with_checks {
            println!(
                "{:<14} {:>7} {:>6} {:>7} {:>8.0e} {:>9.2} {:>14.3e}   (without shader runtime checks)",
                case, r.particles, r.wall_particles, r.steps, r.dt, r.seconds, r.particle_steps_per_second()
            );
            continue;
        }
        println!(
            "{:<14} {:>7} {:>6} {:>7} {:>8.0e} {:>9.2} {:>14.3e} {:>9} {:>8} {:>10.2} {:>7.2} {:>7.0}",
            case,
            r.particles,
            r.wall_particles,
            r.steps,
            r.dt,
            r.seconds,
            r.particle_steps_per_second(),
            r.rebuilds,
            r.batches,
            r.contacts_per_particle,
            r.pairs_per_particle,
            r.bytes_per_particle
        );
        let c = &r.model_cost;
        let predicted = bandwidth.map_or(String::new(), |b| {
            format!(
                "; predicts {:.3e} p-steps/s at {:.0} GB/s",
                crate::gpu::cost::predicted_rate(c, r.particles as f64, b),
                b / 1e9
            )
        });
        println!(
            "{:<14} cost model: {:.0} B per particle-step (contact_forces {:.0}, integrate {:.0}), {:.0} flops{predicted}",
            "",
            c.bytes(),
            c.contact_forces_bytes,
            c.integrate_bytes,
            c.flops
        );
        results.push((case.as_str(), r));
    }
    let cost = |r: &BenchResult| r.seconds / (r.particles as f64 * r.steps as f64);
    // The cost of each optional model: the d40 variants against d40, measured in this run.
    if let Some((_, base)) = results.iter().find(|(c, _)| *c == "d40") {
        for (case, r) in results
            .iter()
            .filter(|(c, _)| c.starts_with("d40") && *c != "d40")
        {
            let model = &case[3..];
            println!(
                "cost of {model}: {:.3} us per particle-step against {:.3} us without, x{:.2}",
                cost(r) * 1e6,
                cost(base) * 1e6,
                cost(r) / cost(base)
            );
        }
        // Models that build on another: what they add over it.
        let find = |name: &str| results.iter().find(|(c, _)| *c == name).map(|(_, r)| r);
        for (what, over, variant, on) in [
            (
                "a companion temperature field",
                "heat",
                "d40companion",
                "d40heat",
            ),
            ("Janus faces", "plain adhesion", "d40janus", "d40adhesion"),
        ] {
            if let (Some(r), Some(b)) = (find(variant), find(on)) {
                println!(
                    "cost of {what} over {over}: {:.3} us per particle-step against {:.3} us, x{:.2}",
                    cost(r) * 1e6,
                    cost(b) * 1e6,
                    cost(r) / cost(b)
                );
            }
        }
    } else if let (Some((_, first)), Some((_, last))) = (results.first(), results.last()) {
        if results.len() > 1 {
            println!(
                "cost per particle-step: {:.3} us ({}) -> {:.3} us ({}), ratio {:.2}",
                cost(first) * 1e6,
                first.case,
                cost(last) * 1e6,
                last.case,
                cost(last) / cost(first)
            );
        }
    }
    println!("the peers' figures depend on the host (LIGGGHTS 3.8 on 2 MPI ranks of CI-class 2-core machines: 3.3e6-8.8e6 particle-steps/s on D40 and D80x16); compare runs of one host, one after the other");
    println!("to run a peer side by side: bash scripts/peer_bench.sh d40");
    Ok(())
}

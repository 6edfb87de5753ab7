//! The `kiln` command line.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use clap::{Parser, Subcommand};

use kiln::gpu::GpuContext;
use kiln::run::{run_scene, RunOptions};
use kiln::scene::load_scene;

#[derive(Parser)]
#[command(
    name = "kiln",
    version,
    about = "GPU particle dynamics for fine, adhesive, heated powders"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: statistics to <output>/stats.csv, the final state to <output>/state.json.
    Run {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Continue from a state file written by an earlier run of the same scenario.
        #[arg(long)]
        resume: Option<PathBuf>,
        /// Stop after this many steps in total (the state is written, and can be resumed).
        #[arg(long)]
        stop_at_step: Option<u64>,
        /// Override the output folder.
        #[arg(long)]
        output: Option<PathBuf>,
        /// Run even if the time step exceeds the stability limit (risks overlap runaway and NaN).
        #[arg(long)]
        unsafe_dt: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Render a state file written by `kiln run` to a PNG image.
    Render {
        /// State file (state.json).
        state: PathBuf,
        /// Output PNG; default beside the state file, named after the colouring.
        #[arg(long)]
        out: Option<PathBuf>,
        /// species | speed | orientation
        #[arg(long, default_value = "species")]
        color: String,
        /// axial | oblique
        #[arg(long, default_value = "axial")]
        view: String,
        /// Image size WIDTHxHEIGHT in pixels.
        #[arg(long, default_value = "1280x960")]
        size: String,
        /// Leave the wall particles out.
        #[arg(long)]
        hide_walls: bool,
        /// Keep only a slab this many particle diameters thick around the axial middle.
        #[arg(long)]
        slice: Option<f64>,
        /// Draw the colouring's quantity averaged over depth in particle-sized cells.
        #[arg(long)]
        field_map: bool,
    },
    /// Validate a scenario and print what it describes, without running it.
    Check { scenario: PathBuf },
    /// Print the GPU adapter, its backend and limits.
    Info,
    /// Throughput of the peers' rotating drums (particle-steps per second).
    Bench(kiln::bench::BenchArgs),
    /// Sweep the settings that trade cost for error (time steps, stiffness, precision) and
    /// find where the integration fails; CSV and PNG charts to --output.
    Accuracy(kiln::accuracy::AccuracyArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Parses "WIDTHxHEIGHT" with each side in 64..=MAX_IMAGE_SIDE.
fn parse_size(size: &str) -> Result<(u32, u32), String> {
    let max = kiln::render::MAX_IMAGE_SIDE;
    let bad = || format!("--size {size}: expected WIDTHxHEIGHT, each side 64..={max} pixels");
    let (w, h) = size.split_once('x').ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(64..=max).contains(&w) || !(64..=max).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

fn execute(command: Command) -> Result<(), Box<dyn std::error::Error>> {
    match command {
        Command::Run {
            scenario,
            resume,
            stop_at_step,
            output,
            unsafe_dt,
            quiet,
        } => {
            let mut scene = load_scene(&scenario)?;
            let output_overridden = output.is_some();
            if let Some(out) = output {
                scene.output = out;
            }
            kiln::run::check_time_step(&scene, unsafe_dt)?;
            let ctx = GpuContext::new()?;
            let interrupt = Arc::new(AtomicBool::new(false));
            let flag = interrupt.clone();
            ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed))?;
            eprintln!("kiln: {} on {}", scene.name, ctx.describe());
            let opts = RunOptions {
                resume,
                stop_at_step,
                interrupt: Some(interrupt),
                progress: !quiet,
                allow_unsafe_dt: unsafe_dt,
            };
            let s = run_scene(&ctx, &scene, &opts)?;
            let rate = s.particles as f64 * (s.steps as f64) / s.wall_seconds.max(1e-9);
            println!(
                "{}: {} steps ({} s simulated), {} particles, {:.1} s wall, {:.3e} particle-steps/s, {} list rebuilds{}",
                if s.complete { "done" } else { "stopped" },
                s.steps,
                s.steps as f64 * scene.time.dt,
                s.particles,
                s.wall_seconds,
                rate,
                s.rebuilds,
                if s.skin_violations > 0 { format!(", WARNING {} skin violations", s.skin_violations) } else { String::new() }
            );
            println!(
                "statistics: {}\nstate:      {}",
                s.stats_path.display(),
                s.state_path.display()
            );
            if let Some(last) = s.images.last() {
                println!(
                    "images:     {} written, last {}",
                    s.images.len(),
                    last.display()
                );
            }
            if let Some(h) = &s.heating {
                println!(
                    "heating:    <T> = {:.3} K at the end; h_T = {:.3} W/(m2 K) from the log heating curve (slope {:.4e} 1/s, R2 = {:.4}, {} points) -> {}",
                    h.final_mean_temperature, h.h_t, h.fit.slope, h.fit.r_squared, h.fit.points, h.path.display()
                );
            }
            if let Some(m) = &s.mixing {
                println!(
                    "mixing:     IS = {:.4} (Lacey {:.3}, Poole {:.2}) at the end; k_mix = {:.3e} 1/s (ln IS fit R2 = {:.3}, {} points){}{}{} -> {}",
                    m.last.intensity_of_segregation,
                    m.last.lacey,
                    m.last.poole,
                    m.k_mix,
                    m.fit.r_squared,
                    m.fit.points,
                    if m.k_mix <= 0.0 { "; IS did not decay over this run (too short to mix)" } else { "" },
                    m.peclet.map(|p| format!("; Pe = {p:.3}")).unwrap_or_default(),
                    m.nusselt.map(|n| format!(", Nu = {n:.3}")).unwrap_or_default(),
                    m.path.display()
                );
            }
            if let Some(c) = &s.wall_contacts {
                println!("wall contacts: {} ended, mean duration {:.3e} s, median {:.3e} s (wall_contacts.csv)", c.count, c.mean, c.median);
            }
            if !s.complete {
                let output = if output_overridden {
                    format!(" --output {}", scene.output.display())
                } else {
                    String::new()
                };
                println!(
                    "resume with: kiln run {} --resume {}{output}",
                    scenario.display(),
                    s.state_path.display()
                );
            }
        }
        Command::Render {
            state,
            out,
            color,
            view,
            size,
            hide_walls,
            slice,
            field_map,
        } => {
            let file = kiln::run::read_state_file(&state, None)?;
            if file.scenario.is_empty() {
                return Err(format!(
                    "{}: the state file carries no scenario text (written by an older kiln)",
                    state.display()
                )
                .into());
            }
            let scene = kiln::scene::parse_scene(&file.scenario, &state)?;
            let (width, height) = parse_size(&size)?;
            if let Some(s) = slice {
                if !(s.is_finite() && s > 0.0) {
                    return Err(format!(
                        "--slice {s}: expected a positive thickness in particle diameters"
                    )
                    .into());
                }
            }
            let opts = kiln::render::RenderOptions {
                width,
                height,
                coloring: color.parse()?,
                view: view.parse()?,
                show_walls: !hide_walls,
                slice_thickness: slice.map(|s| s * 2.0 * scene.max_radius()),
                field_map,
            };
            if opts.field_map && opts.view != kiln::render::View::Axial {
                return Err("--field-map draws a cross-section: use --view axial".into());
            }
            if opts.coloring == kiln::render::Coloring::Orientation && !scene.tracks_orientation() {
                eprintln!("note: this run did not advance orientations (its scene has no orientation image), so faces show the initial orientation; add an [[output.image]] with color = \"orientation\" to track them");
            }
            let ctx = GpuContext::new()?;
            let img = kiln::render::Renderer::new(&ctx).render(&ctx, &scene, &file.state, &opts)?;
            let out =
                out.unwrap_or_else(|| state.with_file_name(format!("{}_{color}.png", scene.name)));
            img.save(&out)
                .map_err(|e| format!("{}: {e}", out.display()))?;
            println!(
                "wrote {} ({width}x{height}, {color}, {view}, step {})",
                out.display(),
                file.state.step
            );
        }
        Command::Check { scenario } => {
            let scene = load_scene(&scenario)?;
            let particles = kiln::setup::initial_particles(&scene)?;
            let t = &scene.time;
            println!(
                "{}: {} free particles, {} wall particles",
                scene.name,
                particles.n_free,
                particles.len() - particles.n_free
            );
            println!(
                "dt = {:.3e} s (limit {:.3e} s), {} steps ({} settling), statistics every {} steps",
                t.dt, t.dt_limit, t.total_steps, t.settle_steps, t.stats_every
            );
            if let Some(limit) = t.thermal_dt_limit {
                println!("heat: thermal time-step limit (eq. 2.35) {limit:.3e} s");
            }
            if let Some(limit) = t.neck_dt_limit {
                println!(
                    "adhesion: time-step limit resolving the JKR neck in {} steps {limit:.3e} s",
                    kiln::laws::timestep::NECK_STEPS
                );
            }
            let bonds = kiln::analysis::bond::scene_bond_numbers(&scene);
            if !bonds.is_empty() {
                let list: Vec<String> = bonds
                    .iter()
                    .map(|(pair, bo)| format!("{pair} {bo:.3}"))
                    .collect();
                println!(
                    "granular Bond numbers Bo_vdw (eq. 3.1): {}",
                    list.join(", ")
                );
            }
            if let Some(b) = kiln::analysis::bond::scene_binary_bond(&scene) {
                let state = if b.predicts_mixing() {
                    "mixed (the unlike pair binds strongest)"
                } else {
                    "segregated"
                };
                println!("binary prediction (eqs. 3.2-3.3): R1 = Bo11/Bo12 = {:.3}, R2 = Bo22/Bo12 = {:.3}: {state}", b.ratio_1, b.ratio_2);
            }
            kiln::run::check_time_step(&scene, false)?;
        }
        Command::Info => {
            let ctx = GpuContext::new()?;
            println!("adapter: {}", ctx.describe());
            let l = &ctx.limits;
            println!(
                "max storage buffers per stage: {}",
                l.max_storage_buffers_per_shader_stage
            );
            println!(
                "max storage binding size: {} MiB",
                l.max_storage_buffer_binding_size / (1 << 20)
            );
            println!("max buffer size: {} MiB", l.max_buffer_size / (1 << 20));
            println!(
                "max workgroups per dimension: {}",
                l.max_compute_workgroups_per_dimension
            );
            println!(
                "max invocations per workgroup: {}",
                l.max_compute_invocations_per_workgroup
            );
            println!(
                "min uniform offset alignment: {}",
                l.min_uniform_buffer_offset_alignment
            );
        }
        Command::Bench(args) => kiln::bench::run_bench(&args)?,
        Command::Accuracy(args) => kiln::accuracy::run_accuracy(&args)?,
    }
    Ok(())
}

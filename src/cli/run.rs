//! `kiln run`: a scenario on the GPU, with progress, clean interruption and a summary.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use kiln::gpu::GpuContext;
use kiln::run::{run_scene, RunOptions};
use kiln::scene::load_scene;

/// The options of `kiln run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Continue from a state file written by an earlier run of the same scenario.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// Stop after this many steps in total (the state is written, and can be resumed).
    #[arg(long)]
    pub stop_at_step: Option<u64>,
    /// Override the output folder.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Run even if the time step exceeds the stability limit (risks overlap runaway and NaN).
    #[arg(long)]
    pub unsafe_dt: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: RunArgs) -> Result<(), Box<dyn std::error::Error>> {
    let RunArgs {
        scenario,
        resume,
        stop_at_step,
        output,
        unsafe_dt,
        quiet,
    } = args;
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
        println!(
            "wall contacts: {} ended, mean duration {:.3e} s, median {:.3e} s (wall_contacts.csv)",
            c.count, c.mean, c.median
        );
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
    Ok(())
}

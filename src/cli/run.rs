//! `kiln run`: a scenario on the GPU, with progress, clean interruption and a summary.
//!
//! Exit status: 0 when the run reached its end (or the step `--stop-at-step` asked for),
//! [`INTERRUPTED`] when a signal (Ctrl-C, SIGTERM, SIGHUP) stopped it (the state was written;
//! resume with `--resume`), 1 on an error.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use kiln::gpu::GpuContext;
use kiln::run::{clock, run_scene, seconds, Resume, RunOptions};

/// Exit status of a run stopped by a signal (EX_TEMPFAIL: "try again later").
pub const INTERRUPTED: u8 = 75;
use kiln::scene::load_scene_with;

/// The options of `kiln run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML).
    pub scenario: PathBuf,
    /// Continue an earlier run of the same scenario: from this state file, or without a value
    /// from the newest whole state.json or checkpoint.json of the run.
    #[arg(long, conflicts_with = "continue_run")]
    #[allow(clippy::option_option)]
    pub resume: Option<Option<PathBuf>>,
    /// Resume from the run's newest state if its folder holds one, else start (for job
    /// scripts that may be run again after a kill).
    #[arg(long = "continue")]
    pub continue_run: bool,
    /// Start a new run from this state file: its particles (and a turned circular drum's walls
    /// where they stood), statistics from step 0, the scenario and --sets as given now; the
    /// keys that differ from the state's run are listed. Give it its own --output.
    #[arg(long, value_name = "STATE", conflicts_with_all = ["resume", "continue_run"])]
    pub restart_from: Option<PathBuf>,
    /// Stop after this many steps in total (the state is written, and can be resumed).
    #[arg(long)]
    pub stop_at_step: Option<u64>,
    /// Override the output folder.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Set a key of the scenario, e.g. `--set species.aid.area_share=0.25` (repeatable; arrays
    /// of tables are entered by name or index). Give the variant its own `--output`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<kiln::scene::Override>,
    /// Run even if the time step exceeds the stability limit (risks overlap runaway and NaN).
    #[arg(long)]
    pub unsafe_dt: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: RunArgs) -> Result<ExitCode, Box<dyn std::error::Error>> {
    let RunArgs {
        scenario,
        resume,
        continue_run,
        restart_from,
        stop_at_step,
        output,
        set,
        unsafe_dt,
        quiet,
    } = args;
    let mut scene = match &restart_from {
        None => load_scene_with(&scenario, &set)?,
        Some(state) => restarted_scene(&scenario, &set, state, output.as_deref())?,
    };
    let output_overridden = output.is_some();
    if let Some(out) = output {
        scene.output = out;
    }
    kiln::run::check_time_step(&scene, unsafe_dt)?;
    let resume = if continue_run && kiln::run::has_state(&scene) {
        Some(None)
    } else {
        resume
    };
    let ctx = GpuContext::new()?;
    let interrupt = Arc::new(AtomicBool::new(false));
    let flag = interrupt.clone();
    // Ctrl-C, SIGTERM (what batch schedulers send) and SIGHUP (a dropped session): stop at
    // the next batch and write the state.
    ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed))?;
    eprintln!("kiln: {} on {}", scene.name, ctx.describe());
    ctx.print_notes();
    let opts = RunOptions {
        resume: resume.map(|p| p.map_or(Resume::Latest, Resume::File)),
        stop_at_step,
        interrupt: Some(interrupt),
        progress: !quiet,
        allow_unsafe_dt: unsafe_dt,
    };
    let s = run_scene(&ctx, &scene, &opts)?;
    if let Some(from) = &s.resumed_from {
        eprintln!("kiln: resumed from {}", from.display());
    }
    // Over the steps run now (the whole run's wall time follows on a resumed run).
    let rate = s.particles as f64 * (s.steps - s.first_step) as f64 / s.wall_seconds.max(1e-9);
    println!(
        "{}: {} steps ({} s simulated), {} particles, {:.1} s wall, {:.3e} particle-steps/s, {} list rebuilds{}",
        if s.complete { "done" } else if s.interrupted { "interrupted" } else { "stopped" },
        s.steps,
        seconds(s.steps as f64 * scene.time.dt),
        s.particles,
        s.wall_seconds,
        rate,
        s.rebuilds,
        if s.skin_violations > 0 { format!(", WARNING {} skin violations", s.skin_violations) } else { String::new() }
    );
    if let (Some(_), Some(total)) = (&s.resumed_from, s.run_wall_seconds) {
        println!(
            "            the whole run, over its sessions: {} wall (wall_time.csv)",
            clock(total)
        );
    }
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
        poor_fit("h_T", "log heating curve", &h.fit);
        println!(
            "            wall contacts' conductance at the end: {:.3} W/(m2 K) (sum of Hc over the wetted wall area; h_T near it: the wall limits the heating)",
            h.wall_conductance
        );
    }
    if let Some(c) = &s.companion {
        if let Some(h) = &c.heating {
            println!(
                "companion:  \"{}\" (every k x {}): <T> = {:.3} K at the end; h_T = {:.3} W/(m2 K) (R2 = {:.4}); wall contacts' conductance {:.3} W/(m2 K){}{} -> {}",
                c.label,
                c.conductivity_factor,
                h.final_mean_temperature,
                h.h_t,
                h.fit.r_squared,
                h.wall_conductance,
                c.peclet.map(|p| format!("; Pe = {p:.3}")).unwrap_or_default(),
                c.nusselt.map(|n| format!(", Nu = {n:.3}")).unwrap_or_default(),
                h.path.display()
            );
            poor_fit("the companion's h_T", "log heating curve", &h.fit);
        }
    }
    for pvd in &s.vtk {
        println!("vtk:        {} (open in ParaView)", pvd.display());
    }
    if let Some(m) = &s.mixing {
        println!(
            "mixing:     IS = {:.4} (Lacey {:.3}, Poole {:.2}) at the end; k_mix = {:.3e} 1/s (ln IS fit R2 = {:.3}, {} points){}{}{}{} -> {}",
            m.last.intensity_of_segregation,
            m.last.lacey,
            m.last.poole,
            m.k_mix,
            m.fit.r_squared,
            m.fit.points,
            if m.k_mix <= 0.0 { "; IS did not decay over this run (too short to mix)" } else { "" },
            m.asymptotic_is.map(|(is, n, from)| format!("; asymptotic IS {is:.4} (mean of {n} samples after t = {} s: the last half revolution, or the rotating part)", seconds(from))).unwrap_or_default(),
            m.peclet.map(|p| format!("; Pe = {p:.3}")).unwrap_or_default(),
            m.nusselt.map(|n| format!(", Nu = {n:.3}")).unwrap_or_default(),
            m.path.display()
        );
        poor_fit("k_mix", "ln IS", &m.fit);
    }
    if let Some(h) = &s.hopper {
        let stop = h.stopped_at.map_or_else(
            || "the run ended before the flow stopped".to_owned(),
            |t| format!("the flow stopped by t = {} s", seconds(t)),
        );
        println!(
            "hopper:     {:.1} % of the mass discharged, {stop} -> {}",
            100.0 * h.discharged,
            h.path.display()
        );
        match &h.surface {
            Some(f) => println!("            static angle of repose {f}: the heap's slope"),
            None => match h.steepest_face {
                Some(face) => println!(
                    "            no slope to fit: the heap stands with a face of at least {face:.0} deg"
                ),
                None => println!("            no heap to fit (too few columns of grains)"),
            },
        }
        if let Some(p) = &h.snapshot {
            println!(
                "            the heap and its fitted line -> {}",
                p.display()
            );
        }
    }
    if let Some(r) = &s.repose {
        println!(
            "repose:     dynamic angle {:.1} deg (sd {:.1} deg over {} samples, t = {:.3} to {:.3} s) -> {}",
            r.mean_deg,
            r.std_deg,
            r.samples,
            r.window.0,
            r.window.1,
            r.path.display()
        );
        if let Some(p) = &r.snapshot {
            println!(
                "            the final surface fitted, drawn -> {}",
                p.display()
            );
        }
    }
    if let Some(c) = &s.wall_contacts {
        println!(
            "wall contacts: {} ended, mean duration {:.3e} s, median {:.3e} s (wall_contacts.csv)",
            c.count, c.mean, c.median
        );
    }
    if !s.complete {
        // The line reproduces the run: its own --sets and folder, quoted for the shell.
        use kiln::scene::overrides::shell_quote;
        let mut line = format!(
            "kiln run {} --resume",
            shell_quote(&scenario.display().to_string())
        );
        if output_overridden {
            line += &format!(
                " --output {}",
                shell_quote(&scene.output.display().to_string())
            );
        }
        for o in &set {
            line += &format!(" --set {}", o.to_arg());
        }
        println!("resume with: {line}");
    }
    Ok(if s.interrupted {
        ExitCode::from(INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    })
}

/// Warns when a fitted rate rests on a line that does not fit its points.
fn poor_fit(what: &str, curve: &str, fit: &kiln::analysis::heating::LineFit) {
    use kiln::analysis::heating::POOR_FIT_R_SQUARED;
    if fit.r_squared < POOR_FIT_R_SQUARED {
        println!(
            "WARNING: {what} is not resolved: the {curve} fit has R2 = {:.2} < {POOR_FIT_R_SQUARED} over {} points (run longer, or sample more often)",
            fit.r_squared, fit.points
        );
    }
}

/// `--restart-from STATE`: the scenario with its fill taken from the state (the lattice keys
/// left out, the `--set`s applied), the keys in which it differs from the state's own run
/// printed, refused where it would write over the state's run.
fn restarted_scene(
    scenario: &std::path::Path,
    set: &[kiln::scene::Override],
    state: &std::path::Path,
    output: Option<&std::path::Path>,
) -> Result<kiln::scene::Scene, Box<dyn std::error::Error>> {
    use kiln::scene::overrides;
    let file = kiln::run::read_state_file(state, None)?;
    let at = state
        .canonicalize()
        .map_err(|e| format!("{}: {e}", state.display()))?;
    let text =
        std::fs::read_to_string(scenario).map_err(|e| format!("{}: {e}", scenario.display()))?;
    let text = overrides::without(
        &text,
        &["fill.arrangement", "fill.placement", "fill.jitter"],
    )
    .map_err(|e| format!("{}: {e}", scenario.display()))?;
    let mut sets = set.to_vec();
    sets.push(kiln::scene::Override {
        path: vec!["fill".into(), "file".into()],
        value: toml::Value::String(at.display().to_string()),
    });
    let text =
        overrides::apply(&text, &sets).map_err(|e| format!("{}: {e}", scenario.display()))?;
    let mut scene = kiln::scene::parse_scene(&text, scenario)?;
    if let Some(out) = output {
        scene.output = out.to_owned();
    }
    let same_folder = |a: &std::path::Path, b: &std::path::Path| {
        a.canonicalize()
            .ok()
            .is_some_and(|a| b.canonicalize().ok() == Some(a))
    };
    if at
        .parent()
        .is_some_and(|dir| same_folder(dir, &scene.output))
    {
        return Err(format!(
            "--restart-from {}: the new run would write over the run that state belongs to; give it its own --output",
            state.display()
        )
        .into());
    }
    let changes = kiln::run::scenario_changes(&file.scenario, &scene.source)?;
    let changes: Vec<String> = changes
        .iter()
        .filter(|c| !c.key.starts_with("fill."))
        .map(|c| c.to_string())
        .collect();
    eprintln!(
        "kiln: a new run from {} (step {}){}",
        state.display(),
        file.state.step,
        if changes.is_empty() {
            String::new()
        } else {
            format!(", changed: {}", changes.join("; "))
        }
    );
    Ok(scene)
}

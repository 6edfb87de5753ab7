//! `kiln run`: a scene on the GPU from its initial fill (or a state file) to the end, writing
//! statistics as CSV and the full state at the end or when interrupted.
//!
//! Outputs, in the scene's output folder:
//! * `stats.csv` — one row per statistics interval ([`crate::stats::CSV_HEADER`]), and
//!   `stats.png`, the kinetic energies of the rows this session wrote;
//! * `<series>_<step>.png` — image series of the scene's `[[output.image]]`;
//! * heated tumblers: `heating.csv` and `heating.png`, the log heating curve and its fit;
//! * `state.json` — the state file ([`StateFile`]), written atomically (temporary file, then
//!   rename) at the end of the run and when it is interrupted.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::gpu::{GpuContext, GpuSimulation, StepError};
use crate::scene::Scene;
use crate::setup::initial_particles;
use crate::state::SimState;
use crate::stats::{Stats, CSV_HEADER};

mod report;
pub use report::{HeatingSummary, MixingSummary, MIXING_CELL_DIAMETERS};

/// The state file format tag.
pub const STATE_FORMAT: &str = "kiln-state-1";

/// Contents of `state.json`: what was run and everything needed to continue it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StateFile {
    /// Always [`STATE_FORMAT`].
    pub format: String,
    /// The scene's name.
    pub scene: String,
    /// Time step [s] (a resumed run must use the same).
    pub dt: f64,
    /// Simulated time [s] = step × dt.
    pub time: f64,
    /// Whether the run reached its end (false: interrupted).
    pub complete: bool,
    /// The scenario text of the run.
    #[serde(default)]
    pub scenario: String,
    pub state: SimState,
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Step(#[from] StepError),
    #[error("cannot build the initial fill: {0}")]
    Fill(#[from] crate::setup::FillError),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a kiln state file ({reason})")]
    BadState { path: PathBuf, reason: String },
    #[error("time step {dt:.3e} s is too coarse for the adhesive neck: from touch to break (the JKR pull-off overlap) it must span at least {steps} steps at the scene's characteristic speed, which needs dt <= {limit:.3e} s; lower time.dt (or dt_fraction), or pass --unsafe-dt")]
    NeckTimeStep { dt: f64, limit: f64, steps: f64 },
    #[error("time step {dt:.3e} s is too coarse for the heat exchange (eq. 2.35: dt·ΣHc/(ρcV) must stay below 0.2 for a particle with 12 contacts); the largest safe time step is {limit:.3e} s; lower time.dt, or pass --unsafe-dt to run anyway (the run still stops if the ratio is exceeded)")]
    ThermalTimeStep { dt: f64, limit: f64 },
    #[error("the state went non-finite by step {step} although every batch passed its checks; state.json was not written")]
    NonFiniteState { step: u64 },
    #[error("time step {dt:.3e} s exceeds the stability limit {limit:.3e} s (a tenth of the shortest Hertz contact time of the scene's materials); lower time.dt, use dt = \"auto\", or pass --unsafe-dt to run anyway at the risk of overlap runaway and NaN")]
    UnstableTimeStep { dt: f64, limit: f64 },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.to_owned(),
        source,
    }
}

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Continue from this state file instead of the initial fill.
    pub resume: Option<PathBuf>,
    /// Stop (writing the state) once this many steps have been taken in total.
    pub stop_at_step: Option<u64>,
    /// Set by a Ctrl-C handler: stop at the next batch, writing the state.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Draw a progress bar on the terminal.
    pub progress: bool,
    /// Run even if the time step exceeds the stability limit.
    pub allow_unsafe_dt: bool,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    pub steps: u64,
    pub complete: bool,
    pub last: Stats,
    pub wall_seconds: f64,
    pub particles: usize,
    pub rebuilds: u64,
    pub skin_violations: u64,
    pub state_path: PathBuf,
    pub stats_path: PathBuf,
    /// Images written during the run.
    pub images: Vec<PathBuf>,
    /// Heated tumblers: the heating curve's fit after settling.
    pub heating: Option<HeatingSummary>,
    /// Tumblers with several species: the mixing of species 0.
    pub mixing: Option<MixingSummary>,
    /// Heated scenes: durations of the wall–particle contacts that ended during this session
    /// (written to wall_contacts.csv).
    pub wall_contacts: Option<crate::analysis::contacts::ContactTimes>,
}

/// Refuses a time step above the scene's stability limit unless overridden.
pub fn check_time_step(scene: &Scene, allow_unsafe: bool) -> Result<(), RunError> {
    if scene.time.dt > scene.time.dt_limit && !allow_unsafe {
        return Err(RunError::UnstableTimeStep {
            dt: scene.time.dt,
            limit: scene.time.dt_limit,
        });
    }
    if let Some(limit) = scene.time.neck_dt_limit {
        if scene.time.dt > limit && !allow_unsafe {
            return Err(RunError::NeckTimeStep {
                dt: scene.time.dt,
                limit,
                steps: crate::laws::timestep::NECK_STEPS,
            });
        }
    }
    match scene.time.thermal_dt_limit {
        Some(limit) if scene.time.dt > limit && !allow_unsafe => Err(RunError::ThermalTimeStep {
            dt: scene.time.dt,
            limit,
        }),
        _ => Ok(()),
    }
}

/// Reads a state file and checks it belongs to `scene`.
pub fn read_state_file(path: &Path, scene: Option<&Scene>) -> Result<StateFile, RunError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let file: StateFile = serde_json::from_str(&text).map_err(|e| RunError::BadState {
        path: path.to_owned(),
        reason: e.to_string(),
    })?;
    if file.format != STATE_FORMAT {
        return Err(RunError::BadState {
            path: path.to_owned(),
            reason: format!("format \"{}\", expected \"{STATE_FORMAT}\"", file.format),
        });
    }
    if let Some(scene) = scene {
        if file.scene != scene.name || file.dt != scene.time.dt {
            return Err(RunError::BadState {
                path: path.to_owned(),
                reason: format!(
                    "it was written by scene \"{}\" with dt = {:e} s, not \"{}\" with dt = {:e} s",
                    file.scene, file.dt, scene.name, scene.time.dt
                ),
            });
        }
    }
    Ok(file)
}

/// Writes a state file atomically: a temporary file beside it, flushed, then renamed.
pub fn write_state_file(path: &Path, file: &StateFile) -> Result<(), RunError> {
    let tmp = path.with_extension("json.tmp");
    {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io_err(&tmp))?);
        serde_json::to_writer(&mut out, file).map_err(|e| RunError::Io {
            path: tmp.clone(),
            source: e.into(),
        })?;
        let f = out.into_inner().map_err(|e| RunError::Io {
            path: tmp.clone(),
            source: e.into_error(),
        })?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// Keeps the rows of an existing statistics file up to `step` (for a resumed run).
fn truncate_stats(path: &Path, step: u64) -> Result<Vec<String>, RunError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(_) => return Ok(Vec::new()),
    };
    Ok(text
        .lines()
        .skip(1)
        .filter(|l| {
            l.split(',')
                .next()
                .and_then(|s| s.parse::<u64>().ok())
                .is_some_and(|s| s <= step)
        })
        .map(str::to_owned)
        .collect())
}

/// Runs a scene on the GPU.
pub fn run_scene(
    ctx: &GpuContext,
    scene: &Scene,
    opts: &RunOptions,
) -> Result<RunSummary, RunError> {
    check_time_step(scene, opts.allow_unsafe_dt)?;
    std::fs::create_dir_all(&scene.output).map_err(io_err(&scene.output))?;
    // Refuse an unwritable output folder now, not hours into the run.
    let probe = scene.output.join(".kiln-write-test");
    std::fs::write(&probe, b"").map_err(io_err(&probe))?;
    let _ = std::fs::remove_file(&probe);
    let stats_path = scene.output.join("stats.csv");
    let state_path = scene.output.join("state.json");
    let (initial, kept_rows) = match &opts.resume {
        Some(path) => {
            let file = read_state_file(path, Some(scene))?;
            let rows = truncate_stats(&stats_path, file.state.step)?;
            (file.state, rows)
        }
        None => (
            SimState {
                step: 0,
                particles: initial_particles(scene)?,
                contacts: Vec::new(),
            },
            Vec::new(),
        ),
    };
    let mut csv =
        std::io::BufWriter::new(std::fs::File::create(&stats_path).map_err(io_err(&stats_path))?);
    let heat_columns = if scene.heat.is_some() {
        crate::stats::CSV_HEAT_COLUMNS
    } else {
        ""
    };
    writeln!(csv, "{CSV_HEADER}{heat_columns}").map_err(io_err(&stats_path))?;
    for row in &kept_rows {
        writeln!(csv, "{row}").map_err(io_err(&stats_path))?;
    }
    let particles = initial.particles.n_free;
    let renderer = (!scene.images.is_empty()).then(|| crate::render::Renderer::new(ctx));
    let mut sim = GpuSimulation::new(ctx, scene, &initial)?;
    // Snapshot steps still ahead, across all series.
    let mut shots: Vec<(u64, usize)> = scene
        .images
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.steps.iter().map(move |&st| (st, k)))
        .filter(|&(st, _)| st > sim.step() || (st == 0 && sim.step() == 0))
        .collect();
    shots.sort_unstable();
    let mut images_written = Vec::new();
    take_snapshots(
        ctx,
        scene,
        renderer.as_ref(),
        &sim,
        &mut shots,
        &mut images_written,
    )?;
    let t = &scene.time;
    let end = opts
        .stop_at_step
        .unwrap_or(t.total_steps)
        .min(t.total_steps);
    let bar = progress_bar(opts.progress, t.total_steps, sim.step());
    let start = std::time::Instant::now();
    let first_step = sim.step();
    let mut last = Stats::default();
    // (time, ⟨T⟩) rows of this session, for the heating analysis.
    let mut temperatures: Vec<(f64, f64)> = Vec::new();
    let mut energies: Vec<(f64, f64, f64)> = Vec::new();
    // Mixing of species 0 in tumblers with several species, sampled at no more than about 200
    // statistics rows (each sample downloads the particles).
    let track_mixing = scene.species.len() >= 2
        && matches!(scene.container, crate::scene::Container::Tumbler { .. });
    let mixing_every = (t.total_steps / t.stats_every / 200).max(1);
    let mut mixing_rows: Vec<(f64, crate::analysis::mixing::Mixing)> = Vec::new();
    let mut collision = matches!(scene.container, crate::scene::Container::Collision { .. })
        .then(|| report::CollisionRecorder::new(&initial, scene.time.dt));
    let mut interrupted = false;
    let mut result: Result<(), RunError> = Ok(());
    while sim.step() < end {
        let next = ((sim.step() / t.stats_every) + 1) * t.stats_every;
        let next_shot = shots.first().map_or(u64::MAX, |&(st, _)| st);
        let target = next.min(end).min(next_shot);
        // Advance in slices so that an interrupt is noticed within a fraction of a second; a
        // collision rig goes step by step so that its contact force history is exact.
        let slice = if collision.is_some() {
            1
        } else {
            4 * crate::gpu::simulation::MAX_BATCH
        };
        let slice_end = (sim.step() + slice).min(target);
        if let Err(e) = sim.advance_to(slice_end) {
            result = Err(e.into());
            break;
        }
        if let Some(recorder) = collision.as_mut() {
            recorder.record(&sim.read_leading_particles(2)?);
        }
        if sim.step() % t.stats_every == 0 {
            last = sim.stats();
            last.write_csv_row(&mut csv).map_err(io_err(&stats_path))?;
            energies.push((
                last.time,
                last.kinetic_translational,
                last.kinetic_rotational,
            ));
            if track_mixing && (sim.step() / t.stats_every).is_multiple_of(mixing_every) {
                let state = sim.read_state()?;
                if let Some(m) = crate::analysis::mixing::mixing(
                    &state.particles,
                    0,
                    MIXING_CELL_DIAMETERS * 2.0 * scene.max_radius(),
                ) {
                    mixing_rows.push((last.time, m));
                }
            }
            if let Some(mean) = last.mean_temperature {
                temperatures.push((last.time, mean));
            }
        }
        if let Err(e) = take_snapshots(
            ctx,
            scene,
            renderer.as_ref(),
            &sim,
            &mut shots,
            &mut images_written,
        ) {
            result = Err(e);
            break;
        }
        if let Some(bar) = &bar {
            let done = sim.step();
            bar.set_position(done);
            let rate = (done - first_step) as f64 / start.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("t={:.4}s {:.0} steps/s", done as f64 * t.dt, rate));
        }
        if opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            interrupted = true;
            break;
        }
    }
    csv.flush().map_err(io_err(&stats_path))?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let wall_seconds = start.elapsed().as_secs_f64();
    // Keep the state even when the step failed (it shows where), unless it went non-finite:
    // no output holds NaN (statistics rows are written only after a batch passed its checks).
    let state = sim.read_state()?;
    let complete = state.step >= t.total_steps && !interrupted;
    if !state.particles.is_finite() {
        eprintln!("{}: not written, the state holds non-finite values; stats.csv ends at the last good batch", state_path.display());
        result?;
        return Err(RunError::NonFiniteState { step: state.step });
    }
    if scene.heat.is_some() && matches!(scene.container, crate::scene::Container::Tumbler { .. }) {
        report::write_profiles(scene, &state)?;
    }
    let file = StateFile {
        format: STATE_FORMAT.into(),
        scene: scene.name.clone(),
        dt: t.dt,
        time: state.step as f64 * t.dt,
        complete,
        scenario: scene.source.clone(),
        state,
    };
    write_state_file(&state_path, &file)?;
    result?;
    let counters = sim.counters();
    let heating = report::heating_summary(
        scene,
        &initial,
        &temperatures,
        &scene.output.join("heating.csv"),
    )?;
    let mixing = report::mixing_summary(
        scene,
        &mixing_rows,
        heating.as_ref(),
        &scene.output.join("mixing.csv"),
    )?;
    let wall_contacts = if scene.heat.is_some() {
        report::wall_contacts(scene, &sim.wall_contact_durations()?)?
    } else {
        None
    };
    report::energy_plot(scene, &energies)?;
    if let Some(recorder) = &collision {
        recorder.write(scene)?;
    }
    Ok(RunSummary {
        steps: sim.step(),
        complete,
        last,
        wall_seconds,
        particles,
        rebuilds: counters.rebuilds,
        skin_violations: counters.skin_violations,
        state_path,
        stats_path,
        images: images_written,
        heating,
        mixing,
        wall_contacts,
    })
}

/// Renders the snapshots due at the simulation's current step.
fn take_snapshots(
    ctx: &GpuContext,
    scene: &Scene,
    renderer: Option<&crate::render::Renderer>,
    sim: &GpuSimulation,
    shots: &mut Vec<(u64, usize)>,
    written: &mut Vec<PathBuf>,
) -> Result<(), RunError> {
    let Some(renderer) = renderer else {
        return Ok(());
    };
    while let Some(&(step, k)) = shots.first() {
        if step != sim.step() {
            break;
        }
        shots.remove(0);
        let series = &scene.images[k];
        let state = sim.read_state()?;
        let img = renderer
            .render(ctx, scene, &state, &series.options)
            .map_err(StepError::from)?;
        let path = scene
            .output
            .join(format!("{}_{:08}.png", series.name, step));
        img.save(&path).map_err(|e| RunError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        written.push(path);
    }
    Ok(())
}

fn progress_bar(enabled: bool, total: u64, at: u64) -> Option<indicatif::ProgressBar> {
    if !enabled {
        return None;
    }
    let bar = indicatif::ProgressBar::new(total);
    let style = indicatif::ProgressStyle::with_template("{bar:24} {percent:>3}% {msg} ETA {eta}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_position(at);
    Some(bar)
}

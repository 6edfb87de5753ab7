//! `kiln run`: a scene on the GPU from its initial fill (or a state file) to the end, writing
//! statistics as CSV, periodic checkpoints, and the full state at the end or when interrupted.
//!
//! Outputs, in the scene's output folder:
//! * `stats.csv` — one row per statistics interval ([`crate::stats::CSV_HEADER`]), flushed row
//!   by row, and `stats.png`, the kinetic energies of the whole run;
//! * `<series>_<step>.png` — image series of the scene's `[[output.image]]`;
//! * `<series>_<step>.vtp` and `<series>.pvd` — VTK series of `[[output.vtk]]` (ParaView);
//! * heated tumblers: `heating.csv` and `heating.png`, the log heating curve and its fit;
//! * `checkpoint.json` — the state every checkpoint interval (in the checkpoint folder);
//! * `state.json` — the state file ([`StateFile`]) at the end of the run and when it is
//!   interrupted. Both are written atomically and carry the [`RunRecord`], so the end-of-run
//!   analyses of a resumed run cover the whole run.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::gpu::{GpuContext, GpuSimulation, StepError};
use crate::scene::Scene;
use crate::setup::initial_particles;
use crate::state::SimState;
use crate::stats::{Stats, CSV_HEADER};

mod checkpoint;
mod observables;
mod progress;
mod record;
mod report;
mod state_file;
mod stats_log;
mod vtk_series;

pub use checkpoint::{checkpoint_path, has_state, latest_state, CHECKPOINT_FILE, STATE_FILE};
pub use observables::{Observables, SUMMARY_FILE};
pub use progress::{clock, seconds, PROGRESS_LINE_SECONDS};
pub use record::RunRecord;
pub use report::{
    fitted_surface, flow_stopped, heap_range, surface_snapshot, CollisionRecorder, HeatingSummary,
    HopperSummary, MixingSummary, ReposeSummary, FLOW_STOPPED, FLOW_WINDOW,
};
pub use state_file::{check_belongs, read_state_file, write_state_file, StateFile, STATE_FORMAT};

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
    #[error(transparent)]
    Memory(#[from] crate::gpu::memory::MemoryError),
    #[error("{path}: cannot be used as a kiln state ({reason})")]
    BadState { path: PathBuf, reason: String },
    #[error("nothing to resume in {folder}: no whole state.json or checkpoint.json{}", if refused.is_empty() { String::new() } else { format!(" ({refused})") })]
    NothingToResume { folder: PathBuf, refused: String },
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

/// Which state a resumed run continues from.
#[derive(Clone, Debug, PartialEq)]
pub enum Resume {
    /// The newest whole state of the scene's run ([`latest_state`]).
    Latest,
    /// This state file.
    File(PathBuf),
}

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Continue from a state file instead of the initial fill.
    pub resume: Option<Resume>,
    /// Stop (writing the state) once this many steps have been taken in total.
    pub stop_at_step: Option<u64>,
    /// Set by a signal handler (Ctrl-C, SIGTERM, SIGHUP): stop at the next batch, writing the
    /// state.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Report progress: a bar on a terminal, otherwise a line on stderr every few seconds.
    pub progress: bool,
    /// Run even if the time step exceeds the stability limit.
    pub allow_unsafe_dt: bool,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    pub steps: u64,
    pub complete: bool,
    /// Stopped by the interrupt flag (a signal) before the end.
    pub interrupted: bool,
    /// The state file the run continued from.
    pub resumed_from: Option<PathBuf>,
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
    /// Heated scenes: durations of the wall–particle contacts that ended during the run
    /// (written to wall_contacts.csv).
    pub wall_contacts: Option<crate::analysis::contacts::ContactTimes>,
    /// Rotating tumblers: the dynamic angle of repose (repose.csv, repose.png).
    pub repose: Option<ReposeSummary>,
    /// Hoppers: the discharge and the static angle of repose of the heap left.
    pub hopper: Option<HopperSummary>,
    /// VTK collections written.
    pub vtk: Vec<PathBuf>,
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

/// Runs a scene on the GPU.
pub fn run_scene(
    ctx: &GpuContext,
    scene: &Scene,
    opts: &RunOptions,
) -> Result<RunSummary, RunError> {
    check_time_step(scene, opts.allow_unsafe_dt)?;
    // Refuse unwritable folders now, not hours into the run.
    checkpoint::check_writable(&scene.output)?;
    checkpoint::check_writable(checkpoint::checkpoint_folder(scene))?;
    let stats_path = scene.output.join("stats.csv");
    let state_path = scene.output.join(STATE_FILE);
    crate::gpu::memory::check_scene(scene, Some(&ctx.limits))?;
    let (resumed_from, initial, mut record) = match &opts.resume {
        Some(resume) => {
            let (path, file) = match resume {
                Resume::Latest => latest_state(scene)?,
                Resume::File(path) => (path.clone(), read_state_file(path, Some(scene))?),
            };
            (Some(path), file.state, file.record)
        }
        None => (
            None,
            SimState {
                step: 0,
                particles: initial_particles(scene)?,
                contacts: Vec::new(),
                plane_contacts: Vec::new(),
                grid: None,
            },
            RunRecord::default(),
        ),
    };
    let header = format!(
        "{CSV_HEADER}{}",
        if scene.heat.is_some() {
            crate::stats::CSV_HEAT_COLUMNS
        } else {
            ""
        }
    );
    let mut stats_log = stats_log::StatsLog::create(
        &stats_path,
        &header,
        resumed_from.as_ref().map(|_| initial.step),
    )?;
    let particles = initial.particles.n_free;
    let renderer = (!scene.images.is_empty()).then(|| crate::render::Renderer::new(ctx));
    let mut sim = GpuSimulation::new(ctx, scene, &initial)?;
    let first_step = sim.step();
    // Snapshot steps still ahead (images and VTK frames), across all series.
    let due = |st: u64| st > first_step || (st == 0 && first_step == 0);
    let mut shots: Vec<(u64, usize)> = scene
        .images
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.steps.iter().map(move |&st| (st, k)))
        .filter(|&(st, _)| due(st))
        .collect();
    shots.sort_unstable();
    let mut frames: Vec<(u64, usize)> = scene
        .vtk
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.steps.iter().map(move |&st| (st, k)))
        .filter(|&(st, _)| due(st))
        .collect();
    frames.sort_unstable();
    // Frames listed in the record after the resumed step were written by the run that was
    // stopped; they are written again.
    record.vtk_frames.retain(|(_, step, _)| !due(*step));
    let mut images_written = Vec::new();
    take_snapshots(
        ctx,
        scene,
        renderer.as_ref(),
        &sim,
        &mut shots,
        &mut images_written,
    )?;
    vtk_series::write_due(scene, &sim, &mut frames, &mut record)?;
    let t = &scene.time;
    let end = opts
        .stop_at_step
        .unwrap_or(t.total_steps)
        .min(t.total_steps);
    let mut progress = progress::Progress::new(opts.progress, t.total_steps, sim.step());
    let mut checkpoints = checkpoint::CheckpointClock::new(scene, first_step);
    let start = std::time::Instant::now();
    // Wall contacts that ended before this session's GPU state was built.
    let mut last = Stats::default();
    // Mixing of the binary pair (the first two plain species, Janus particles aside) in
    // tumblers, sampled at no more than about 200 statistics rows (each sample downloads the
    // particles).
    let janus: Vec<bool> = scene.species.iter().map(|s| s.janus.is_some()).collect();
    let mixing_pair = crate::analysis::mixing::binary_pair(&janus)
        .filter(|_| matches!(scene.container, crate::scene::Container::Tumbler { .. }));
    let track_mixing = mixing_pair.is_some();
    let mixing_every = (t.total_steps / t.stats_every / 200).max(1);
    // Rotating tumblers: the dynamic angle of repose at the same samples.
    let drum = match scene.container {
        crate::scene::Container::Tumbler {
            diameter, omega, ..
        } if omega > 0.0 => Some(diameter),
        _ => None,
    };
    if matches!(scene.container, crate::scene::Container::Collision { .. })
        && initial.particles.n_free == 2
        && record.collision.is_none()
    {
        record.collision = Some(CollisionRecorder::new(&initial, scene.time.dt));
    }
    let opens_at = match scene.container {
        crate::scene::Container::Hopper { opens_at, .. } => Some(opens_at),
        _ => None,
    };
    let mut flow_stopped = false;
    let mut interrupted = false;
    let mut result: Result<(), RunError> = Ok(());
    while sim.step() < end {
        let next = ((sim.step() / t.stats_every) + 1) * t.stats_every;
        let next_shot = shots.first().map_or(u64::MAX, |&(st, _)| st);
        let next_frame = frames.first().map_or(u64::MAX, |&(st, _)| st);
        let target = next
            .min(end)
            .min(next_shot)
            .min(next_frame)
            .min(checkpoints.next_step(sim.step()));
        // Advance in slices so that an interrupt is noticed within a fraction of a second; a
        // collision rig goes step by step so that its contact force history is exact.
        let slice = if record.collision.is_some() {
            1
        } else {
            4 * crate::gpu::simulation::MAX_BATCH
        };
        let slice_end = (sim.step() + slice).min(target);
        if let Err(e) = sim.advance_to(slice_end) {
            result = Err(e.into());
            break;
        }
        if let Some(recorder) = record.collision.as_mut() {
            recorder.record(&sim.read_leading_particles(2)?);
        }
        if sim.step() % t.stats_every == 0 {
            last = sim.stats();
            stats_log.write(&last)?;
            record_row(&mut record, &last);
            if let Some(opens_at) = opens_at {
                let state = sim.read_state()?;
                record
                    .discharge
                    .push((last.time, report::discharged_fraction(scene, &state)));
                if report::flow_stopped(&record.discharge, opens_at) {
                    flow_stopped = true;
                    break;
                }
            }
            if (track_mixing || drum.is_some())
                && (sim.step() / t.stats_every).is_multiple_of(mixing_every)
            {
                let state = sim.read_state()?;
                let d = 2.0 * scene.max_radius();
                if let Some(m) = mixing_pair.and_then(|pair| {
                    crate::analysis::mixing::mixing(&state.particles, pair, &scene.mixing_scale)
                }) {
                    record.mixing.push((last.time, m));
                }
                if track_mixing && scene.species.len() >= 3 {
                    let is = species_pairs(scene.species.len())
                        .map(|pair| {
                            crate::analysis::mixing::mixing(
                                &state.particles,
                                pair,
                                &scene.mixing_scale,
                            )
                            .map_or(f64::NAN, |m| m.intensity_of_segregation)
                        })
                        .collect();
                    record.pair_mixing.push((last.time, is));
                }
                if let Some(fit) = drum.and_then(|diameter| {
                    crate::analysis::repose::dynamic_angle(&state.particles, diameter, d)
                }) {
                    record.surface_angles.push((last.time, fit.angle_deg.abs()));
                }
            }
        }
        if let Err(e) = take_snapshots(
            ctx,
            scene,
            renderer.as_ref(),
            &sim,
            &mut shots,
            &mut images_written,
        )
        .and_then(|()| vtk_series::write_due(scene, &sim, &mut frames, &mut record))
        {
            result = Err(e);
            break;
        }
        let session_steps = (sim.step() - first_step) as f64;
        let wall = start.elapsed().as_secs_f64().max(1e-9);
        progress.update(&progress::Position {
            step: sim.step(),
            total: t.total_steps,
            dt: t.dt,
            rate: particles as f64 * session_steps / wall,
            steps_per_second: session_steps / wall,
        });
        if opts
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            interrupted = true;
            break;
        }
        if sim.step() < end && checkpoints.due(sim.step()) {
            let file = state_file(
                scene,
                sim.read_state()?,
                false,
                session_record(&record, scene, &sim)?,
            );
            if file.state.particles.is_finite() {
                write_state_file(&checkpoint_path(scene), &file)?;
                checkpoints.written(sim.step());
            }
        }
    }
    progress.finish();
    let wall_seconds = start.elapsed().as_secs_f64();
    // The last, shorter statistics interval of a run whose length is not a multiple of it.
    if result.is_ok()
        && !interrupted
        && sim.step() == t.total_steps
        && stats_log.last_step.is_none_or(|s| s < sim.step())
    {
        last = sim.stats();
        stats_log.write(&last)?;
        record_row(&mut record, &last);
    }
    // Keep the state even when the step failed (it shows where), unless it went non-finite:
    // no output holds NaN (statistics rows are written only after a batch passed its checks).
    let state = sim.read_state()?;
    let complete = (state.step >= t.total_steps || flow_stopped) && !interrupted;
    if !state.particles.is_finite() {
        eprintln!("{}: not written, the state holds non-finite values; stats.csv ends at the last good batch", state_path.display());
        result?;
        return Err(RunError::NonFiniteState { step: state.step });
    }
    if scene.heat.is_some() && matches!(scene.container, crate::scene::Container::Tumbler { .. }) {
        report::write_profiles(scene, &state)?;
    }
    let record = session_record(&record, scene, &sim)?;
    let file = state_file(scene, state, complete, record);
    write_state_file(&state_path, &file)?;
    result?;
    let record = &file.record;
    let counters = sim.counters();
    let heating = report::heating_summary(
        scene,
        &initial,
        &record.temperatures,
        &scene.output.join("heating.csv"),
    )?;
    let mixing = report::mixing_summary(
        scene,
        &record.mixing,
        heating.as_ref(),
        &scene.output.join("mixing.csv"),
    )?;
    if !record.pair_mixing.is_empty() {
        report::pair_mixing_csv(
            scene,
            &record.pair_mixing,
            &scene.output.join("mixing_pairs.csv"),
        )?;
    }
    let wall_contacts = if scene.heat.is_some() {
        report::wall_contacts(scene, &record.wall_contact_durations)?
    } else {
        None
    };
    report::energy_plot(scene, &record.energies)?;
    let mut repose = report::repose_summary(scene, &record.surface_angles)?;
    let mut hopper = report::hopper_summary(scene, &record.discharge, &file.state, flow_stopped)?;
    // The fitted surfaces drawn on the final state (the reference's auxiliary lines).
    let heap_fit = hopper.as_ref().and_then(|h| h.surface.clone());
    let drum_fit = repose
        .as_ref()
        .and_then(|_| report::fitted_surface(scene, &file.state));
    if heap_fit.is_some() || drum_fit.is_some() {
        let renderer = renderer.unwrap_or_else(|| crate::render::Renderer::new(ctx));
        let draw = |fit, label, name| {
            report::surface_snapshot(ctx, &renderer, scene, &file.state, fit, label, name)
        };
        if let (Some(h), Some(fit)) = (hopper.as_mut(), &heap_fit) {
            let label = format!("static angle of repose {:.1} deg", fit.angle_deg.abs());
            h.snapshot = Some(draw(fit, label, "heap")?);
        }
        if let (Some(r), Some(fit)) = (repose.as_mut(), &drum_fit) {
            let label = format!(
                "surface {:.1} deg; mean {:.1} deg over t = {} to {} s",
                fit.angle_deg.abs(),
                r.mean_deg,
                seconds(r.window.0),
                seconds(r.window.1)
            );
            r.snapshot = Some(draw(fit, label, "surface")?);
        }
    }
    if let Some(recorder) = &record.collision {
        recorder.write(scene)?;
    }
    let summary = RunSummary {
        steps: sim.step(),
        complete,
        interrupted,
        resumed_from,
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
        repose,
        hopper,
        vtk: scene
            .vtk
            .iter()
            .map(|v| scene.output.join(format!("{}.pvd", v.name)))
            .collect(),
    };
    let path = scene.output.join(SUMMARY_FILE);
    let json = serde_json::to_string_pretty(&Observables::of(scene, &summary)).map_err(|e| {
        RunError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        }
    })?;
    std::fs::write(&path, json + "\n").map_err(io_err(&path))?;
    Ok(summary)
}

/// Adds a statistics row's energies and mean temperature to the record.
fn record_row(record: &mut RunRecord, row: &Stats) {
    record
        .energies
        .push((row.time, row.kinetic_translational, row.kinetic_rotational));
    if let Some(mean) = row.mean_temperature {
        record.temperatures.push((row.time, mean));
    }
}

/// The record of the whole run at the simulation's current step: `record` with the wall
/// contacts that ended on the GPU since it was built added.
fn session_record(
    record: &RunRecord,
    scene: &Scene,
    sim: &GpuSimulation,
) -> Result<RunRecord, RunError> {
    let mut r = record.clone();
    if scene.heat.is_some() {
        r.wall_contact_durations = record.wall_contacts_with(&sim.wall_contact_durations()?);
    }
    Ok(r)
}

fn state_file(scene: &Scene, state: SimState, complete: bool, record: RunRecord) -> StateFile {
    StateFile {
        format: STATE_FORMAT.into(),
        scene: scene.name.clone(),
        dt: scene.time.dt,
        time: state.step as f64 * scene.time.dt,
        complete,
        scenario: scene.source.clone(),
        state,
        record,
    }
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

/// Every species pair (i, j), i < j, in order: the columns of `mixing_pairs.csv`.
fn species_pairs(n: usize) -> impl Iterator<Item = (u32, u32)> {
    (0..n as u32).flat_map(move |i| (i + 1..n as u32).map(move |j| (i, j)))
}

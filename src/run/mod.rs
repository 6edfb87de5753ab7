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
//! * `wall_time.csv` — the run's wall time at each state written, across resumed sessions;
//! * `state.json` — the state file ([`StateFile`]) at the end of the run and when it is
//!   interrupted. Both are written atomically and carry the [`RunRecord`], so the end-of-run
//!   analyses of a resumed run cover the whole run.
//!
//! The end-of-run files (analyses, plots, `summary.json`) are written after the final state,
//! all or none ([`end_files`]).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::gpu::{GpuContext, GpuSimulation, StepError};
use crate::scene::Scene;
use crate::stats::{Stats, CSV_HEADER};

mod atomic_file;
mod checkpoint;
mod end_files;
mod folder_lock;
mod identity;
mod observables;
mod progress;
mod record;
mod replicas;
mod report;
mod run_time;
mod session;
mod state_file;
mod stats_log;
mod view;
mod vtk_series;

pub use atomic_file::CRASH_BEFORE_RENAME;
pub use checkpoint::{
    check_path_lengths, checkpoint_path, final_state_path, has_state, latest_state, state_path,
    CHECKPOINT_FILE, STATE_FILE,
};
pub use end_files::STAGING_FOLDER;
pub use folder_lock::{FolderLock, LOCK_FILE};
pub use identity::{scenario_changes, Change, MAY_CHANGE_ON_RESUME};
pub use observables::{Observables, SUMMARY_FILE};
pub use progress::{clock, seconds, PROGRESS_LINE_SECONDS};
pub use record::RunRecord;
pub use replicas::{plan_states, run_replicas, ReplicaRuns, StatePlan};
pub use report::{
    fitted_surface, flow_stopped, heap_range, surface_image, CollisionRecorder, HeatingSummary,
    HopperSummary, MixingSummary, ReposeSummary, FLOW_STOPPED, FLOW_WINDOW,
};
pub use run_time::WALL_TIME_FILE;
use session::{ReplicaStates, ReplicaView, SceneRun};
pub use state_file::{
    check_belongs, read_state_file, write_state_file, StateFile, MSGPACK_MAGIC, STATE_FORMAT,
};
pub use view::RunView;

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Step(#[from] StepError),
    #[error("cannot build the initial fill: {0}")]
    Fill(#[from] crate::setup::FillError),
    #[error("{path}: {source}; no end-of-run file was written or changed (the analyses, plots and summary.json are written all or none), and the final state {state} is whole: make room and run the same command again with --resume to write them")]
    EndOfRunFiles {
        path: PathBuf,
        source: std::io::Error,
        state: PathBuf,
    },
    #[error("{}: a file the run writes would have a path it cannot create ({reason}); choose a shorter output folder (--output, output.folder) or shorter series names", shortened(path))]
    PathTooLong { path: PathBuf, reason: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Memory(#[from] crate::gpu::memory::MemoryError),
    #[error("{path}: the run was made with another scenario: {}; resume it with the scenario and --set arguments it was started with{}, or start a new run from it with the changes (kiln run SCENARIO --restart-from {path} --output NEW_FOLDER)", changes.iter().map(|c| c.to_string()).collect::<Vec<_>>().join("; "), restoring_sets(changes))]
    ChangedScenario { path: PathBuf, changes: Vec<Change> },
    #[error("{folder} is in use by another kiln run ({holder}); wait for it, or give this run its own --output")]
    FolderInUse { folder: PathBuf, holder: String },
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
    #[error("the sweep's shared GPU state failed: {reason}")]
    SharedState { reason: String },
    #[error("{scene}: not run, the sweep was interrupted before it")]
    Interrupted { scene: String },
    #[error("time step {dt:.3e} s exceeds the stability limit {limit:.3e} s (a tenth of the shortest Hertz contact time of the scene's materials); lower time.dt, use dt = \"auto\", or pass --unsafe-dt to run anyway at the risk of overlap runaway and NaN")]
    UnstableTimeStep { dt: f64, limit: f64 },
}

/// The `--set`s that bring a scenario back to the run's, as a clause of the message.
fn restoring_sets(changes: &[Change]) -> String {
    let sets: Vec<String> = changes
        .iter()
        .filter_map(Change::restoring_set)
        .map(|s| format!("--set {}", crate::scene::overrides::shell_quote(&s)))
        .collect();
    let unset: Vec<&str> = changes
        .iter()
        .filter(|c| c.was.is_none())
        .map(|c| c.key.as_str())
        .collect();
    let mut parts = Vec::new();
    if !sets.is_empty() {
        parts.push(sets.join(" "));
    }
    if !unset.is_empty() {
        parts.push(format!("without {}", unset.join(", ")));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" (here: {})", parts.join(", and "))
    }
}

/// A path for a message: whole up to 160 characters, else its ends around an ellipsis.
fn shortened(path: &Path) -> String {
    let text = path.display().to_string();
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= 160 {
        return text;
    }
    let head: String = chars[..60].iter().collect();
    let tail: String = chars[chars.len() - 60..].iter().collect();
    format!("{head}…{tail}")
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
    /// The step the run ended at.
    pub steps: u64,
    /// The step it started from (0, or the step of the state it resumed).
    pub first_step: u64,
    pub complete: bool,
    /// Stopped by the interrupt flag (a signal) before the end.
    pub interrupted: bool,
    /// The state file the run continued from.
    pub resumed_from: Option<PathBuf>,
    pub last: Stats,
    /// Wall seconds of this session's stepping.
    pub wall_seconds: f64,
    /// Wall seconds of the whole run, this session and the ones it resumed from
    /// (`wall_time.csv`); None where the resumed state's time is not recorded.
    pub run_wall_seconds: Option<f64>,
    pub particles: usize,
    pub rebuilds: u64,
    pub skin_violations: u64,
    pub state_path: PathBuf,
    pub stats_path: PathBuf,
    /// Images written during the run.
    pub images: Vec<PathBuf>,
    /// Heated tumblers: the heating curve's fit after settling.
    pub heating: Option<HeatingSummary>,
    /// Heated tumblers with `[heat.companion]`: the companion field's heating, Pe and Nu.
    pub companion: Option<report::CompanionSummary>,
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
    let mut run = SceneRun::open(ctx, scene, opts)?;
    let mut sim = GpuSimulation::new(ctx, scene, &run.initial)?;
    // The stop's state reads share one download.
    let states = ReplicaStates::default();
    run.begin(&ReplicaView::of(&sim, 0, &states))?;
    let end = run.end();
    let mut progress = progress::Progress::new(opts.progress, scene.time.total_steps, sim.step());
    let start = std::time::Instant::now();
    let mut interrupted = false;
    let mut result: Result<(), RunError> = Ok(());
    while sim.step() < end && !run.flow_stopped {
        // Advance in slices so that an interrupt is noticed within a fraction of a second; a
        // collision rig goes step by step so that its contact force history is exact.
        let slice = if run.step_by_step() {
            1
        } else {
            4 * crate::gpu::simulation::MAX_BATCH
        };
        let slice_end = (sim.step() + slice).min(run.next_stop(sim.step()));
        if let Err(e) = sim.advance_to(slice_end) {
            result = Err(e.into());
            break;
        }
        if let Some(recorder) = run.record.collision.as_mut() {
            recorder.record(&sim.read_leading_particles(2)?);
        }
        if let Err(e) = run.at_stop(&ReplicaView::of(&sim, 0, &states)) {
            result = Err(e);
            break;
        }
        // (The stop's state is not kept past it: a large bed's would double the host's.)
        states.clear();
        progress.update(&run.position(sim.step(), start.elapsed().as_secs_f64()));
        if interrupt_requested(opts) {
            interrupted = true;
            break;
        }
    }
    progress.finish();
    run.finish(
        &ReplicaView::of(&sim, 0, &states),
        result,
        interrupted,
        start.elapsed().as_secs_f64(),
    )
}

/// Whether a signal asked the run to stop.
pub(crate) fn interrupt_requested(opts: &RunOptions) -> bool {
    opts.interrupt
        .as_ref()
        .is_some_and(|f| f.load(Ordering::Relaxed))
}

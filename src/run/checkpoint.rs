//! Periodic checkpoints and finding the state to resume from.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::state_file::{read_state_file, StateFile};
use super::RunError;
use crate::scene::Scene;

/// File name of the checkpoint in the scene's checkpoint folder (JSON).
pub const CHECKPOINT_FILE: &str = "checkpoint.json";
/// File name of the state at the end (or interruption) of a run, in the output folder (JSON).
pub const STATE_FILE: &str = "state.json";

/// `name` (`state.json`, `checkpoint.json`) as the scene writes it for `particles` particles:
/// `.msgpack` where its `state_format` picks MessagePack.
fn named_for(scene: &Scene, name: &str, particles: usize) -> String {
    if scene.checkpoints.format.msgpack_for(particles) {
        name.replace(".json", ".msgpack")
    } else {
        name.to_owned()
    }
}

/// Where the run's checkpoint goes, for a state of `particles` particles.
pub fn checkpoint_path(scene: &Scene, particles: usize) -> PathBuf {
    checkpoint_folder(scene).join(named_for(scene, CHECKPOINT_FILE, particles))
}

/// Where the run's final (or interrupted) state goes, for a state of `particles` particles.
pub fn state_path(scene: &Scene, particles: usize) -> PathBuf {
    scene.output.join(named_for(scene, STATE_FILE, particles))
}

/// Every file a run of `scene` may have left a state in: the final state and the checkpoint,
/// each as JSON and as MessagePack.
fn state_candidates(scene: &Scene) -> [PathBuf; 4] {
    let msgpack = |p: PathBuf| p.with_extension("msgpack");
    let (state, checkpoint) = (
        scene.output.join(STATE_FILE),
        checkpoint_folder(scene).join(CHECKPOINT_FILE),
    );
    [
        msgpack(state.clone()),
        state,
        msgpack(checkpoint.clone()),
        checkpoint,
    ]
}

/// The run's final state file, where one exists (the newer, were both formats there).
pub fn final_state_path(scene: &Scene) -> Option<PathBuf> {
    let [msgpack, json, ..] = state_candidates(scene);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    [msgpack, json]
        .into_iter()
        .filter(|p| p.exists())
        .max_by_key(|p| modified(p))
}

/// The scene's checkpoint folder: its own, or the output folder.
pub fn checkpoint_folder(scene: &Scene) -> &Path {
    scene.checkpoints.folder.as_deref().unwrap_or(&scene.output)
}

/// When the next checkpoint is due: a step interval, a wall-clock interval, or both.
pub(super) struct CheckpointClock {
    every_steps: Option<u64>,
    wall: Option<Duration>,
    last_wall: Instant,
    last_step: u64,
}

impl CheckpointClock {
    pub(super) fn new(scene: &Scene, step: u64) -> Self {
        CheckpointClock {
            every_steps: scene.checkpoints.every_steps,
            wall: scene.checkpoints.wall_seconds.map(Duration::from_secs_f64),
            last_wall: Instant::now(),
            last_step: step,
        }
    }

    /// The next step at which a step-interval checkpoint falls (u64::MAX: none).
    pub(super) fn next_step(&self, step: u64) -> u64 {
        self.every_steps.map_or(u64::MAX, |n| (step / n + 1) * n)
    }

    /// Whether a checkpoint is due at `step` (called at slice boundaries).
    pub(super) fn due(&self, step: u64) -> bool {
        if step == self.last_step {
            return false;
        }
        self.every_steps.is_some_and(|n| step.is_multiple_of(n))
            || self.wall.is_some_and(|w| self.last_wall.elapsed() >= w)
    }

    pub(super) fn written(&mut self, step: u64) {
        self.last_wall = Instant::now();
        self.last_step = step;
    }
}

/// The newest whole state of `scene`'s run: the end-of-run state file or the checkpoint,
/// whichever has taken more steps. A damaged candidate is reported and passed over.
/// Whether the scene's output (or checkpoint) folder holds a state to resume from.
pub fn has_state(scene: &Scene) -> bool {
    state_candidates(scene).iter().any(|p| p.exists())
}

pub fn latest_state(scene: &Scene) -> Result<(PathBuf, StateFile), RunError> {
    let candidates = state_candidates(scene);
    let mut best: Option<(PathBuf, StateFile)> = None;
    let mut refused = Vec::new();
    for path in candidates.iter().filter(|p| p.exists()) {
        match read_state_file(path, Some(scene)) {
            Ok(file) => {
                if best
                    .as_ref()
                    .is_none_or(|(_, b)| file.state.step > b.state.step)
                {
                    best = Some((path.clone(), file));
                }
            }
            Err(e) => refused.push(e.to_string()),
        }
    }
    for reason in &refused {
        eprintln!("kiln: passing over {reason}");
    }
    best.ok_or_else(|| RunError::NothingToResume {
        folder: scene.output.clone(),
        refused: refused.join("; "),
    })
}

/// Whether `path` can be written in (created if missing), checked before the first step.
pub(super) fn check_writable(folder: &Path) -> Result<(), RunError> {
    let io = |source| RunError::Io {
        path: folder.to_owned(),
        source,
    };
    std::fs::create_dir_all(folder).map_err(io)?;
    let probe = folder.join(".kiln-write-test");
    std::fs::write(&probe, b"").map_err(|source| RunError::Io {
        path: probe.clone(),
        source,
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// The longest path a file name may have on Linux, its terminating NUL aside (PATH_MAX 4096).
pub const MAX_PATH_BYTES: usize = 4095;
/// The longest name one component of a path may have (NAME_MAX on Linux, most file systems).
pub const MAX_NAME_BYTES: usize = 255;

/// The longest files a run of `scene` writes, relative to their folder (the output folder,
/// and the checkpoint folder last): its image and VTK series at its last step, its end-of-run
/// files as staged, its states' temporary files.
fn longest_output_names(scene: &Scene) -> (Vec<String>, Vec<String>) {
    let step = format!("{:08}", scene.time.total_steps);
    let mut names: Vec<String> = scene
        .images
        .iter()
        .map(|s| format!("{}_{step}.png", s.name))
        .collect();
    for v in &scene.vtk {
        names.push(format!("{}_contacts_{step}.vtp", v.name));
        names.push(format!("{}.pvd.tmp", v.name));
    }
    let staged = |name: &str| format!("{}/{name}", super::end_files::STAGING_FOLDER);
    names.push(staged("mixing_indices.png"));
    if let Some(c) = scene.companion() {
        names.push(staged(&format!("heating_{}.png", c.label)));
    }
    let states = vec!["checkpoint.msgpack.tmp".to_string()];
    names.push("state.msgpack.tmp".into());
    (names, states)
}

/// Refuses output and checkpoint folders under which the run's files would have paths or
/// names too long to create (found now, not at the first image hours in).
pub fn check_path_lengths(scene: &Scene) -> Result<(), RunError> {
    let (outputs, states) = longest_output_names(scene);
    let folders = [
        (&scene.output, outputs),
        (&checkpoint_folder(scene).to_owned(), states),
    ];
    for (folder, names) in folders {
        let folder = std::path::absolute(folder).unwrap_or_else(|_| folder.to_owned());
        for name in names {
            let path = folder.join(&name);
            let too_long = |reason: String| RunError::PathTooLong {
                path: path.clone(),
                reason,
            };
            if let Some(part) = path
                .components()
                .map(|c| c.as_os_str())
                .find(|c| c.len() > MAX_NAME_BYTES)
            {
                return Err(too_long(format!(
                    "a part of it is {} bytes, over the {MAX_NAME_BYTES} a file or folder name may have",
                    part.len()
                )));
            }
            let bytes = path.as_os_str().len();
            if bytes > MAX_PATH_BYTES {
                return Err(too_long(format!(
                    "{bytes} bytes, over the {MAX_PATH_BYTES} a path may have"
                )));
            }
        }
    }
    Ok(())
}

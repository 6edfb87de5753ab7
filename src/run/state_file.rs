//! The state file (`state.json`, `checkpoint.json`): what was run, everything needed to continue
//! it bit for bit, and what the end-of-run analyses have gathered so far. Files are written
//! atomically and checked on load, so a damaged or foreign file is refused with what is wrong.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::record::RunRecord;
use super::{io_err, RunError};
use crate::scene::Scene;
use crate::state::SimState;

/// The state file format tag (2: the run record, contact ages and unfolded temperatures).
pub const STATE_FORMAT: &str = "kiln-state-2";

/// Contents of a state file.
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
    /// Whether the run reached its end (false: interrupted or a checkpoint).
    pub complete: bool,
    /// The scenario text of the run.
    pub scenario: String,
    pub state: SimState,
    /// What the end-of-run analyses have gathered up to `state.step`.
    #[serde(default)]
    pub record: RunRecord,
}

fn bad(path: &Path, reason: impl Into<String>) -> RunError {
    RunError::BadState {
        path: path.to_owned(),
        reason: reason.into(),
    }
}

/// Reads a state file, checks that it is whole and consistent, and, given a scene, that it
/// belongs to that scene.
pub fn read_state_file(path: &Path, scene: Option<&Scene>) -> Result<StateFile, RunError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    // The format tag first, so that another version is named as such rather than as a
    // missing field.
    #[derive(Deserialize)]
    struct Tag {
        format: Option<String>,
    }
    let tag: Tag = serde_json::from_str(&text).map_err(|e| {
        let reason = if e.is_eof() {
            format!("truncated ({e}); use an earlier checkpoint or restart the run")
        } else {
            format!("not JSON ({e})")
        };
        bad(path, reason)
    })?;
    match tag.format.as_deref() {
        Some(STATE_FORMAT) => {}
        Some(other) => {
            return Err(bad(
                path,
                format!("format \"{other}\", this kiln reads \"{STATE_FORMAT}\" (written by another version of kiln)"),
            ))
        }
        None => return Err(bad(path, "no \"format\" field: not a kiln state file")),
    }
    let file: StateFile = serde_json::from_str(&text).map_err(|e| bad(path, e.to_string()))?;
    file.state.check().map_err(|reason| bad(path, reason))?;
    if !(file.dt.is_finite() && file.dt > 0.0) {
        return Err(bad(path, format!("dt = {}: not a time step", file.dt)));
    }
    if let Some(scene) = scene {
        check_belongs(path, &file, scene)?;
    }
    Ok(file)
}

/// Refuses a state file written by another scene (name, time step, species).
pub fn check_belongs(path: &Path, file: &StateFile, scene: &Scene) -> Result<(), RunError> {
    if file.scene != scene.name || file.dt != scene.time.dt {
        return Err(bad(
            path,
            format!(
                "it was written by scene \"{}\" with dt = {:e} s, not \"{}\" with dt = {:e} s",
                file.scene, file.dt, scene.name, scene.time.dt
            ),
        ));
    }
    let species = scene.species.len() as u32;
    let p = &file.state.particles;
    if let Some(i) = (0..p.n_free).find(|&i| p.body[i] >= species) {
        return Err(bad(
            path,
            format!(
                "particle {i} is of species {}, the scene has {species}",
                p.body[i]
            ),
        ));
    }
    if let Some(i) = (p.n_free..p.len()).find(|&i| p.body[i] != species) {
        return Err(bad(
            path,
            format!(
                "wall particle {i} has body type {}, expected {species}",
                p.body[i]
            ),
        ));
    }
    if let Some(c) = file
        .state
        .plane_contacts
        .iter()
        .find(|c| c.j as usize >= scene.planes.len())
    {
        return Err(bad(
            path,
            format!(
                "a wall contact names wall {}, the scene has {} planar walls",
                c.j,
                scene.planes.len()
            ),
        ));
    }
    let companion = scene.heat.as_ref().and_then(|h| h.companion.as_ref());
    if p.companion_temperature.is_empty() != companion.is_none() {
        return Err(bad(
            path,
            match companion {
                Some(c) => format!(
                    "it has no companion temperatures, the scene has [heat.companion] \"{}\" \
                     (a companion field starts with the run: start it again, or drop the table)",
                    c.label
                ),
                None => "it has companion temperatures, the scene has no [heat.companion]".into(),
            },
        ));
    }
    if p.temperature.is_empty() != scene.heat.is_none() {
        return Err(bad(
            path,
            if scene.heat.is_some() {
                "it has no temperatures, the scene is heated"
            } else {
                "it has temperatures, the scene is not heated"
            },
        ));
    }
    Ok(())
}

/// Writes a state file atomically: a temporary file beside it, synced, renamed over the old one
/// (which stays whole until then), and the folder synced so that the rename survives a crash.
pub fn write_state_file(path: &Path, file: &StateFile) -> Result<(), RunError> {
    let tmp: PathBuf = path.with_extension("json.tmp");
    {
        let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io_err(&tmp))?);
        serde_json::to_writer(&mut out, file).map_err(|e| RunError::Io {
            path: tmp.clone(),
            source: e.into(),
        })?;
        out.flush().map_err(io_err(&tmp))?;
        let f = out.into_inner().map_err(|e| RunError::Io {
            path: tmp.clone(),
            source: e.into_error(),
        })?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, path).map_err(io_err(path))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        // Best effort: not every file system lets a folder be opened for syncing.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

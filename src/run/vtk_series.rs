//! The `[[output.vtk]]` series of a run: `<name>_<step>.vtp` (free particles) and
//! `<name>_walls_<step>.vtp` (wall particles, if any), `<name>_planes_<step>.vtp` (planar walls,
//! if any) and, if asked, `<name>_contacts_<step>.vtp` (contacts as lines) at the scheduled
//! steps, each series indexed by its `.pvd`, rewritten after every frame so that a stopped run
//! leaves collections that open (listing the frames the output folder holds).

use super::view::RunView;
use super::{RunError, RunRecord};
use crate::scene::Scene;
use crate::vtk::{write_collection, write_contacts, write_particles, write_planes, Part};

/// Writes the frames due at the simulation's current step.
pub(super) fn write_due(
    scene: &Scene,
    sim: &dyn RunView,
    frames: &mut Vec<(u64, usize)>,
    record: &mut RunRecord,
) -> Result<(), RunError> {
    let io = |path: &std::path::Path, e: String| RunError::Io {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    };
    while let Some(&(step, k)) = frames.first() {
        if step != sim.step() {
            break;
        }
        frames.remove(0);
        let series = &scene.vtk[k];
        let state = sim.read_state()?;
        let has_walls = state.particles.len() > state.particles.n_free;
        for (part, suffix) in [(Part::Free, ""), (Part::Walls, "_walls")] {
            if part == Part::Walls && !has_walls {
                continue;
            }
            let file = format!("{}{suffix}_{step:08}.{}", series.name, series.extension);
            let path = scene.output.join(&file);
            write_particles(&path, &state, part).map_err(|e| io(&path, e))?;
            record
                .vtk_frames
                .push((format!("{}{suffix}", series.name), step, file));
        }
        if !scene.planes.is_empty() {
            let stem = format!("{}_planes", series.name);
            let file = format!("{stem}_{step:08}.vtp");
            let path = scene.output.join(&file);
            write_planes(&path, scene, &state, step as f64 * scene.time.dt)
                .map_err(|e| io(&path, e))?;
            record.vtk_frames.push((stem, step, file));
        }
        if series.contacts {
            let stem = format!("{}_contacts", series.name);
            let file = format!("{stem}_{step:08}.vtp");
            let path = scene.output.join(&file);
            write_contacts(&path, scene, &state).map_err(|e| io(&path, e))?;
            record.vtk_frames.push((stem, step, file));
        }
        for stem in ["", "_walls", "_planes", "_contacts"].map(|s| format!("{}{s}", series.name)) {
            // Frames of earlier sessions that this folder no longer holds (a run resumed
            // from a state copied elsewhere) are left out: a collection naming a missing
            // file does not open in ParaView.
            let listed: Vec<(f64, String)> = record
                .vtk_frames
                .iter()
                .filter(|(s, _, f)| *s == stem && scene.output.join(f).exists())
                .map(|(_, st, f)| (*st as f64 * scene.time.dt, f.clone()))
                .collect();
            if listed.is_empty() {
                continue;
            }
            let path = scene.output.join(format!("{stem}.pvd"));
            write_collection(&path, &listed).map_err(|e| io(&path, e.to_string()))?;
        }
    }
    Ok(())
}

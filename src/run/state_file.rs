//! The state file (`state.json`, `checkpoint.json`): what was run, everything needed to continue
//! it bit for bit, and what the end-of-run analyses have gathered so far. Files are written
//! atomically and checked on load, so a damaged or foreign file is refused with what is wrong.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::atomic_file::write_atomically;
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

/// Reads a state file (JSON or MessagePack, told apart by their first bytes), checks that it
/// is whole and consistent, and, given a scene, that it belongs to that scene.
pub fn read_state_file(path: &Path, scene: Option<&Scene>) -> Result<StateFile, RunError> {
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    let file = match bytes.strip_prefix(MSGPACK_MAGIC) {
        Some(rest) => decode_msgpack(rest).map_err(|reason| bad(path, reason))?,
        None => decode_json(&bytes).map_err(|reason| bad(path, reason))?,
    };
    file.state.check().map_err(|reason| bad(path, reason))?;
    if !(file.dt.is_finite() && file.dt > 0.0) {
        return Err(bad(path, format!("dt = {}: not a time step", file.dt)));
    }
    if let Some(scene) = scene {
        check_belongs(path, &file, scene)?;
    }
    Ok(file)
}

/// The format tag, so that another version is named as such rather than as a missing field.
fn check_format(format: Option<&str>) -> Result<(), String> {
    match format {
        Some(STATE_FORMAT) => Ok(()),
        Some(other) => Err(format!(
            "format \"{other}\", this kiln reads \"{STATE_FORMAT}\" (written by another version of kiln)"
        )),
        None => Err("no \"format\" field: not a kiln state file".into()),
    }
}

fn decode_json(bytes: &[u8]) -> Result<StateFile, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("not JSON (not UTF-8 text: {e})"))?;
    #[derive(Deserialize)]
    struct Tag {
        format: Option<String>,
        checksum: Option<String>,
    }
    let tag: Tag = serde_json::from_str(text).map_err(|e| {
        if e.is_eof() {
            format!("truncated ({e}); use an earlier checkpoint or restart the run")
        } else {
            format!("not JSON ({e})")
        }
    })?;
    check_format(tag.format.as_deref())?;
    if let Some(stated) = &tag.checksum {
        check_digest(text, stated)?;
    }
    serde_json::from_str(text).map_err(|e| e.to_string())
}

/// A MessagePack state after its magic line: the sha256 of the rest (32 bytes), then the
/// [`StateFile`] as a MessagePack map with the JSON's keys.
fn decode_msgpack(rest: &[u8]) -> Result<StateFile, String> {
    let truncated = "truncated; use an earlier checkpoint or restart the run";
    let (digest, body) = rest.split_at_checked(32).ok_or(truncated)?;
    if sha256(body) != digest {
        return Err(CHECKSUM_MISMATCH.into());
    }
    #[derive(Deserialize)]
    struct Tag {
        format: Option<String>,
    }
    let tag: Tag = rmp_serde::from_slice(body).map_err(|e| format!("not a kiln state ({e})"))?;
    check_format(tag.format.as_deref())?;
    rmp_serde::from_slice(body).map_err(|e| e.to_string())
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
    check_values(scene, &file.state).map_err(|reason| bad(path, reason))?;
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

/// Deepest overlap of two particles of a loaded state, as a fraction of the smaller radius.
/// The contact laws are small-strain laws: runs keep overlaps of a few percent (chapter 3's
/// case b, adhesive, 5 rpm: at most 1.8 %), packings are read up to 5 %; a quarter of a radius
/// is a particle set on another, an edited or damaged file.
pub const MAX_STATE_OVERLAP: f64 = 0.25;

/// A state's particles against its scene, as a packing's are: each free particle's radius is
/// its species', no particle moves more than its radius in one step (it would pass through
/// contacts), every particle lies in the state's grid (a far particle is a damaged file:
/// the run would hash it nowhere), and no two overlap by more than [`MAX_STATE_OVERLAP`].
fn check_values(scene: &Scene, state: &SimState) -> Result<(), String> {
    use crate::setup::packing::RADIUS_TOLERANCE;
    let p = &state.particles;
    for i in 0..p.n_free {
        let want = scene.species[p.body[i] as usize].radius;
        if ((p.radius[i] - want) / want).abs() > RADIUS_TOLERANCE {
            return Err(format!(
                "particle {i} has radius {:e} m, its species \"{}\" {want:e} m",
                p.radius[i], scene.species[p.body[i] as usize].name
            ));
        }
        let dt = scene.time.dt;
        if crate::setup::packing::moves_too_far(p.velocity[i], p.omega[i], p.radius[i], dt) {
            return Err(format!(
                "particle {i} moves {:e} m/s and spins {:e} rad/s: more than its radius (or a radian) in one step of {dt:e} s",
                p.velocity[i].length(),
                p.omega[i].length()
            ));
        }
    }
    if let Some(grid) = &state.grid {
        let size = grid.cell_size;
        let cells = grid.dims.iter().map(|&d| d as f64).product::<f64>();
        if !(size.is_finite() && size.min_element() > 0.0) || cells > u32::MAX as f64 {
            return Err(format!(
                "its grid ({:?} cells of {size} m) is not one kiln builds",
                grid.dims
            ));
        }
        let periodic = scene.container.periodic_length().is_some();
        let lo = grid.origin - 2.0 * size;
        let hi = grid.origin
            + size
                * glam::DVec3::new(
                    grid.dims[0] as f64,
                    grid.dims[1] as f64,
                    grid.dims[2] as f64,
                )
            + 2.0 * size;
        let outside = |x: glam::DVec3| {
            x.x < lo.x
                || x.x > hi.x
                || x.y < lo.y
                || x.y > hi.y
                || (!periodic && (x.z < lo.z || x.z > hi.z))
        };
        if let Some(i) = (0..p.len()).find(|&i| outside(p.position[i])) {
            let x = p.position[i];
            return Err(format!(
                "particle {i} at ({:e}, {:e}, {:e}) m lies outside the run's grid ({lo} to {hi} m)",
                x.x, x.y, x.z
            ));
        }
    }
    let period = scene.container.periodic_length();
    if let Some((i, j, depth)) = crate::setup::packing::first_deep_overlap(
        &p.position,
        &p.radius,
        p.n_free,
        period,
        MAX_STATE_OVERLAP,
    ) {
        let wall = if j >= p.n_free { "wall " } else { "" };
        return Err(format!(
            "particle {i} overlaps {wall}particle {j} by {:.1} % of the smaller radius: \
             deeper than any contact a run keeps (at most {} %); the file was changed",
            100.0 * depth,
            100.0 * MAX_STATE_OVERLAP
        ));
    }
    Ok(())
}

/// Writes a state file atomically ([`write_atomically`]): MessagePack where the path ends in
/// `.msgpack` ([`MSGPACK_MAGIC`], the digest, the map), else JSON with its digest last.
pub fn write_state_file(path: &Path, file: &StateFile) -> Result<(), RunError> {
    let encode_error = |e: String| RunError::Io {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    };
    if path.extension().is_some_and(|e| e == "msgpack") {
        let body = rmp_serde::to_vec_named(file).map_err(|e| encode_error(e.to_string()))?;
        return write_atomically(path, |out| {
            use std::io::Write;
            out.write_all(MSGPACK_MAGIC)?;
            out.write_all(&sha256(&body))?;
            out.write_all(&body)
        });
    }
    let json = serde_json::to_vec(file).map_err(|e| encode_error(e.to_string()))?;
    write_atomically(path, |out| {
        use std::io::Write;
        // `{...}` becomes `{...,"checksum":"sha256:<hex>"}`: the digest covers every byte
        // before it, so a reader checks the bytes it read, not a re-serialisation.
        let body = &json[..json.len() - 1];
        out.write_all(body)?;
        write!(out, "{CHECKSUM_KEY}sha256:{}\"}}", hex(&sha256(body)))
    })
}

/// The first bytes of a MessagePack state file; a reader skips them and the 32-byte digest
/// that follows (`msgpack.unpackb(data[len(MAGIC) + 32:])` in Python).
pub const MSGPACK_MAGIC: &[u8] = b"kiln-state msgpack\n";

const CHECKSUM_MISMATCH: &str =
    "checksum mismatch: the file was changed after kiln wrote it; use an earlier checkpoint, or restart the run";

/// What precedes a state file's digest, at its very end.
const CHECKSUM_KEY: &str = ",\"checksum\":\"";

fn sha256(bytes: &[u8]) -> [u8; 32] {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).into()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Checks the digest `stated` in a state file: kiln writes it as the file's last key, over
/// every byte before it (files written before kiln wrote digests have none, and are read as
/// they are). A file reformatted or edited since fails it.
fn check_digest(text: &str, stated: &str) -> Result<(), String> {
    let end = text.trim_end();
    let tail = format!("{CHECKSUM_KEY}{stated}\"}}");
    let actual = end
        .strip_suffix(&tail)
        .map(|body| hex(&sha256(body.as_bytes())));
    if stated
        .strip_prefix("sha256:")
        .is_some_and(|d| actual.as_deref() == Some(d))
    {
        Ok(())
    } else {
        Err(CHECKSUM_MISMATCH.into())
    }
}

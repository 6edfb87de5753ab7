//! Packings from files: the free particles of a scene read from CSV, a kiln state file or a VTK
//! `.vtp` file, checked before the first step (overlaps, the container, species, values); and
//! the CSV writer that `kiln export` uses, whose output reads back bit for bit.
//!
//! CSV columns (a header row names them, in any order): `x, y, z` [m], `radius` [m], `species`
//! (a name or an index) are required; `vx, vy, vz` [m/s], `wx, wy, wz` [rad/s], `temperature`
//! [K], `qw, qx, qy, qz` (orientation, body → world) are optional, each group whole.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};

use crate::scene::{Container, Scene};

/// Largest overlap of two imported particles, or of one with the container wall, as a fraction
/// of the smaller radius: deeper overlaps start with forces far beyond any the run would build.
/// A deep settled bed of reduced-stiffness beads holds a few percent itself (the 120 d deep bed
/// of `scripts/settled_drum.sh`: 2.3 %), and must read back.
pub const MAX_IMPORT_OVERLAP: f64 = 0.05;
/// Largest relative difference between an imported radius and its species' radius (a species
/// has one radius; f32 round trips differ by about 6e-8).
pub const RADIUS_TOLERANCE: f64 = 1e-5;

/// One free particle of a packing.
#[derive(Clone, Debug, PartialEq)]
pub struct PackedParticle {
    pub position: DVec3,
    pub species: u32,
    pub velocity: DVec3,
    pub omega: DVec3,
    /// Absent: the species' initial orientation (Janus species: `[species.janus] axis`, or
    /// random).
    pub orientation: Option<DQuat>,
    /// Absent: the species' initial temperature.
    pub temperature: Option<f64>,
}

/// A packing file read and checked: its free particles, and where it is a state of a drum that
/// turned, its wall particles at their recorded pose (the new run starts with the walls
/// there, so the bed nests between them as it did).
#[derive(Clone, Debug, PartialEq)]
pub struct Packing {
    pub particles: Vec<PackedParticle>,
    pub walls: Option<Vec<DVec3>>,
}

/// Whether a particle of `radius` at `velocity` and spin `omega` moves more than its radius
/// (or turns more than a radian) in one step of `dt`: it would pass through its contacts.
/// Packings and loaded states are held to it alike.
pub fn moves_too_far(velocity: DVec3, omega: DVec3, radius: f64, dt: f64) -> bool {
    velocity.length() * dt > radius || omega.length() * dt > 1.0
}

/// Why a packing was refused: the file, the row (1-based, the header is row 1) or particle,
/// and what is wrong.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {reason}", path.display(), at.as_ref().map(|a| format!(", {a}")).unwrap_or_default())]
pub struct PackingError {
    pub path: PathBuf,
    pub at: Option<String>,
    pub reason: String,
}

pub(super) fn refuse(path: &Path, at: Option<String>, reason: impl Into<String>) -> PackingError {
    PackingError {
        path: path.to_owned(),
        at,
        reason: reason.into(),
    }
}

/// Reads the packing named by the scene's `fill.file` and checks it against the scene.
pub fn read_packing(scene: &Scene, path: &Path) -> Result<Packing, PackingError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (particles, rows, walls) = match ext.as_str() {
        "csv" => with_no_walls(read_csv(scene, path)?),
        "json" | "msgpack" => read_state(scene, path)?,
        "vtp" => with_no_walls(read_vtp(scene, path)?),
        "data" => with_no_walls(atoms(super::lammps::read_data(scene, path)?)),
        "dump" => with_no_walls(atoms(super::lammps::read_dump(scene, path)?)),
        other => {
            return Err(refuse(
                path,
                None,
                format!("unknown packing format \".{other}\"; kiln reads .csv, .json or .msgpack (a kiln state file), .vtp, and LAMMPS/LIGGGHTS .data and .dump"),
            ))
        }
    };
    let wall_centres = walls
        .clone()
        .unwrap_or_else(|| super::walls::wall_centres(scene));
    check_packing(scene, path, &particles, rows, &wall_centres)?;
    Ok(Packing { particles, walls })
}

type Read = (Vec<PackedParticle>, Rows, Option<Vec<DVec3>>);

fn with_no_walls((particles, rows): (Vec<PackedParticle>, Rows)) -> Read {
    (particles, rows, None)
}

/// LAMMPS atoms as particles, named by their line and id.
fn atoms(atoms: Vec<super::lammps::Atom>) -> (Vec<PackedParticle>, Rows) {
    let names = atoms.iter().map(|(id, line, _)| (*id, *line)).collect();
    (atoms.into_iter().map(|a| a.2).collect(), Rows::Atoms(names))
}

/// How each particle is named in messages: a CSV row, a particle index, or a LAMMPS atom
/// (its id and line).
#[derive(Clone)]
enum Rows {
    Csv,
    Index,
    Atoms(Vec<(u64, usize)>),
}

impl Rows {
    fn name(&self, k: usize) -> String {
        match self {
            Rows::Csv => format!("row {}", k + 2),
            Rows::Index => format!("particle {k}"),
            Rows::Atoms(names) => format!("line {} (atom {})", names[k].1, names[k].0),
        }
    }
}

fn species_index(scene: &Scene, text: &str) -> Option<u32> {
    let text = text.trim();
    scene
        .species
        .iter()
        .position(|s| s.name == text)
        .map(|k| k as u32)
        .or_else(|| {
            text.parse::<u32>()
                .ok()
                .filter(|&k| (k as usize) < scene.species.len())
        })
}

const CSV_COLUMNS: [&str; 16] = [
    "x",
    "y",
    "z",
    "radius",
    "species",
    "vx",
    "vy",
    "vz",
    "wx",
    "wy",
    "wz",
    "temperature",
    "qw",
    "qx",
    "qy",
    "qz",
];

fn read_csv(scene: &Scene, path: &Path) -> Result<(Vec<PackedParticle>, Rows), PackingError> {
    // The csv crate: a UTF-8 byte-order mark, quoted fields and CRLF line ends as spreadsheets
    // and pandas write them.
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .map_err(|e| refuse(path, None, e.to_string()))?;
    let header = reader
        .headers()
        .map_err(|e| refuse(path, Some("row 1".into()), e.to_string()))?
        .clone();
    if header.is_empty() {
        return Err(refuse(
            path,
            None,
            "empty: expected a header row and one row per particle",
        ));
    }
    let names: Vec<&str> = header.iter().collect();
    // A leading index column (pandas' to_csv writes one, named "" or "Unnamed: 0"; others
    // "index" or "id") numbers the rows and is passed over.
    let is_index = |k: usize, n: &str| k == 0 && ["", "Unnamed: 0", "index", "id"].contains(&n);
    for (k, name) in names.iter().enumerate() {
        if !CSV_COLUMNS.contains(name) && !is_index(k, name) {
            return Err(refuse(
                path,
                Some("row 1".into()),
                format!(
                    "unknown column \"{name}\"; known: {} (and a first column of row numbers named \"\", \"Unnamed: 0\", \"index\" or \"id\")",
                    CSV_COLUMNS.join(", ")
                ),
            ));
        }
    }
    let column = |name: &str| names.iter().position(|n| *n == name);
    for required in ["x", "y", "z", "radius", "species"] {
        if column(required).is_none() {
            return Err(refuse(
                path,
                Some("row 1".into()),
                format!("missing column \"{required}\" (x, y, z, radius and species are required)"),
            ));
        }
    }
    let group = |cols: &[&str]| -> Result<Option<Vec<usize>>, PackingError> {
        let found: Vec<Option<usize>> = cols.iter().map(|c| column(c)).collect();
        match found.iter().filter(|f| f.is_some()).count() {
            0 => Ok(None),
            n if n == cols.len() => Ok(Some(found.into_iter().flatten().collect())),
            _ => Err(refuse(
                path,
                Some("row 1".into()),
                format!("give all of the columns {} or none", cols.join(", ")),
            )),
        }
    };
    let pos = group(&["x", "y", "z"])?.unwrap_or_default();
    let vel = group(&["vx", "vy", "vz"])?;
    let spin = group(&["wx", "wy", "wz"])?;
    let quat = group(&["qw", "qx", "qy", "qz"])?;
    let (radius_col, species_col, temp_col) = (
        column("radius").unwrap_or(0),
        column("species").unwrap_or(0),
        column("temperature"),
    );
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let row = e.position().map(|p| format!("row {}", p.line()));
            refuse(path, row, e.to_string())
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let at = || Some(format!("row {line}"));
        let fields: Vec<&str> = record.iter().collect();
        if fields.len() != names.len() {
            return Err(refuse(
                path,
                at(),
                format!("{} fields, the header names {}", fields.len(), names.len()),
            ));
        }
        let num = |c: usize| -> Result<f64, PackingError> {
            fields[c].parse::<f64>().map_err(|_| {
                refuse(
                    path,
                    at(),
                    format!("{} = \"{}\" is not a number", names[c], fields[c]),
                )
            })
        };
        let v3 = |cols: &[usize]| -> Result<DVec3, PackingError> {
            Ok(DVec3::new(num(cols[0])?, num(cols[1])?, num(cols[2])?))
        };
        let species = species_index(scene, fields[species_col]).ok_or_else(|| {
            let known: Vec<_> = scene.species.iter().map(|s| s.name.as_str()).collect();
            refuse(
                path,
                at(),
                format!(
                    "species \"{}\" is not a species of the scene (names: {}; or an index below {})",
                    fields[species_col],
                    known.join(", "),
                    known.len()
                ),
            )
        })?;
        let radius = num(radius_col)?;
        check_radius(scene, path, at(), radius, species)?;
        out.push(PackedParticle {
            position: v3(&pos)?,
            species,
            velocity: vel.as_deref().map(v3).transpose()?.unwrap_or(DVec3::ZERO),
            omega: spin.as_deref().map(v3).transpose()?.unwrap_or(DVec3::ZERO),
            orientation: match &quat {
                Some(q) => Some(DQuat::from_xyzw(
                    num(q[1])?,
                    num(q[2])?,
                    num(q[3])?,
                    num(q[0])?,
                )),
                None => None,
            },
            temperature: temp_col.map(num).transpose()?,
        });
    }
    Ok((out, Rows::Csv))
}

pub(super) fn check_radius(
    scene: &Scene,
    path: &Path,
    at: Option<String>,
    radius: f64,
    species: u32,
) -> Result<(), PackingError> {
    let want = scene.species[species as usize].radius;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(refuse(
            path,
            at,
            format!("radius {radius} is not a positive length"),
        ));
    }
    if ((radius - want) / want).abs() > RADIUS_TOLERANCE {
        return Err(refuse(
            path,
            at,
            format!(
                "radius {radius:e} m, but species \"{}\" has radius {want:e} m (a species has one radius; define one species per size)",
                scene.species[species as usize].name
            ),
        ));
    }
    Ok(())
}

fn read_state(scene: &Scene, path: &Path) -> Result<Read, PackingError> {
    let file =
        crate::run::read_state_file(path, None).map_err(|e| refuse(path, None, e.to_string()))?;
    let p = &file.state.particles;
    let walls = recorded_walls(scene, path, p)?;
    let mut out = Vec::with_capacity(p.n_free);
    for i in 0..p.n_free {
        let at = || Some(format!("particle {i}"));
        let species = p.body[i];
        if species as usize >= scene.species.len() {
            return Err(refuse(
                path,
                at(),
                format!("species {species}, the scene has {}", scene.species.len()),
            ));
        }
        check_radius(scene, path, at(), p.radius[i], species)?;
        out.push(PackedParticle {
            position: p.position[i],
            species,
            velocity: p.velocity[i],
            omega: p.omega[i],
            orientation: Some(p.orientation[i]),
            temperature: p.temperature.get(i).copied(),
        });
    }
    Ok((out, Rows::Index, walls))
}

/// The wall particles of a state whose drum turned, where they are the scene's own lattice (the
/// same drum) turned about its axis: a circle looks the same at any angle, so the new run
/// starts with its walls at the recorded pose. A turned square or ellipse would start turned,
/// which the scene's outline does not follow: refused with how to get a packing it takes.
fn recorded_walls(
    scene: &Scene,
    path: &Path,
    p: &crate::state::Particles,
) -> Result<Option<Vec<DVec3>>, PackingError> {
    let reference = super::walls::wall_centres(scene);
    // The GPU frames positions in f32 offsets: a state's walls sit within ~1e-9 m of the
    // lattice; a thousandth of the wall radius tells "the same" from "moved".
    let tolerance = 1e-3 * scene.max_radius();
    let near = |a: &DVec3, b: &DVec3| (*a - *b).length() <= tolerance;
    let same_lattice = p.wall_reference.len() == reference.len()
        && p.wall_reference
            .iter()
            .zip(&reference)
            .all(|(a, b)| near(a, b));
    let walls = &p.position[p.n_free..];
    let turned = walls
        .iter()
        .zip(&p.wall_reference)
        .any(|(a, b)| !near(a, b));
    if !(same_lattice && turned) {
        return Ok(None);
    }
    match scene.container {
        crate::scene::Container::Tumbler {
            shape: crate::scene::Shape::Circle,
            ..
        } => Ok(Some(walls.to_vec())),
        _ => Err(refuse(
            path,
            None,
            "a state of a drum that turned: a square or elliptical drum's walls would start turned away from its outline; continue the run with --resume, or export the bed with kiln export --csv from a state at a whole turn",
        )),
    }
}

fn read_vtp(scene: &Scene, path: &Path) -> Result<(Vec<PackedParticle>, Rows), PackingError> {
    use vtkio::model::{Attribute, DataSet, Piece};
    let bad = |reason: String| refuse(path, None, reason);
    let mut vtk = vtkio::Vtk::import(path).map_err(|e| bad(format!("not a VTK file ({e})")))?;
    vtk.load_all_pieces()
        .map_err(|e| bad(format!("cannot load its pieces ({e})")))?;
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        return Err(bad(
            "not PolyData: kiln reads particles as the points of a .vtp file".into(),
        ));
    };
    let mut out = Vec::new();
    for piece in pieces {
        let Piece::Inline(piece) = piece else {
            return Err(bad("a piece is not inline".into()));
        };
        let points: Vec<f64> = piece
            .points
            .cast_into::<f64>()
            .ok_or_else(|| bad("points are not numbers".into()))?;
        let n = points.len() / 3;
        let array = |name: &str, comps: usize| -> Result<Option<Vec<f64>>, PackingError> {
            let found = piece.data.point.iter().find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(d),
                _ => None,
            });
            let Some(d) = found else { return Ok(None) };
            let v: Vec<f64> = d
                .data
                .clone()
                .cast_into::<f64>()
                .ok_or_else(|| bad(format!("point array \"{name}\" is not numeric")))?;
            if v.len() != n * comps {
                return Err(bad(format!(
                    "point array \"{name}\" has {} values, expected {} ({n} points × {comps})",
                    v.len(),
                    n * comps
                )));
            }
            Ok(Some(v))
        };
        let radius = array("radius", 1)?.ok_or_else(|| bad("no point array \"radius\"".into()))?;
        let species = array("species", 1)?
            .ok_or_else(|| bad("no point array \"species\" (species indices)".into()))?;
        let velocity = array("velocity", 3)?;
        let omega = array("angular_velocity", 3)?;
        let axis = array("orientation_axis", 3)?;
        let temperature = array("temperature", 1)?;
        let v3 = |v: &Option<Vec<f64>>, i: usize| {
            v.as_ref().map_or(DVec3::ZERO, |v| {
                DVec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2])
            })
        };
        let base = out.len();
        for i in 0..n {
            let at = || Some(format!("particle {}", base + i));
            let s = species[i];
            if !(s >= 0.0 && s.fract() == 0.0 && (s as usize) < scene.species.len()) {
                return Err(refuse(
                    path,
                    at(),
                    format!(
                        "species {s}: not a species index below {}",
                        scene.species.len()
                    ),
                ));
            }
            check_radius(scene, path, at(), radius[i], s as u32)?;
            let a = v3(&axis, i);
            out.push(PackedParticle {
                position: DVec3::new(points[3 * i], points[3 * i + 1], points[3 * i + 2]),
                species: s as u32,
                velocity: v3(&velocity, i),
                omega: v3(&omega, i),
                // A face direction fixes the orientation up to a spin about it.
                orientation: (axis.is_some() && a.length() > 0.5)
                    .then(|| DQuat::from_rotation_arc(DVec3::Z, a.normalize())),
                temperature: temperature.as_ref().map(|t| t[i]),
            });
        }
    }
    Ok((out, Rows::Index))
}

/// Values, container and overlaps of a packing.
fn check_packing(
    scene: &Scene,
    path: &Path,
    particles: &[PackedParticle],
    rows: Rows,
    walls: &[DVec3],
) -> Result<(), PackingError> {
    if particles.is_empty() {
        return Err(refuse(path, None, "holds no particles"));
    }
    if let Container::Collision { .. } = scene.container {
        let allowed = if scene.planes.is_empty() {
            2..=2
        } else {
            1..=2
        };
        if !allowed.contains(&particles.len()) {
            return Err(refuse(
                path,
                None,
                format!(
                    "a collision rig takes two particles (or one with a [[wall]] to hit), the file has {}",
                    particles.len()
                ),
            ));
        }
    }
    let radius = |p: &PackedParticle| scene.species[p.species as usize].radius;
    for (k, p) in particles.iter().enumerate() {
        let at = || Some(rows.name(k));
        let finite = p.position.is_finite()
            && p.velocity.is_finite()
            && p.omega.is_finite()
            && p.orientation.is_none_or(|q| q.is_finite());
        if !finite {
            return Err(refuse(
                path,
                at(),
                "a position, velocity, spin or orientation is not finite",
            ));
        }
        // Faster than a radius a step, a particle passes through its contacts (and huge
        // finite values overflow to inf within a step).
        let dt = scene.time.dt;
        if moves_too_far(p.velocity, p.omega, radius(p), dt) {
            return Err(refuse(
                path,
                at(),
                format!(
                    "velocity {:e} m/s or spin {:e} rad/s moves the particle more than its radius (or a radian) in one step of {dt:e} s",
                    p.velocity.length(),
                    p.omega.length()
                ),
            ));
        }
        if let Some(q) = p.orientation.filter(|q| (q.length() - 1.0).abs() > 1e-6) {
            return Err(refuse(
                path,
                at(),
                format!("orientation {q} is not a unit quaternion"),
            ));
        }
        match (p.temperature, &scene.heat) {
            (Some(t), Some(_)) if !(t.is_finite() && t > 0.0) => {
                return Err(refuse(
                    path,
                    at(),
                    format!("temperature {t} K is not a positive absolute temperature"),
                ))
            }
            (Some(_), None) => {
                return Err(refuse(
                    path,
                    at(),
                    "has a temperature, but the scene has no [heat] table",
                ))
            }
            _ => {}
        }
        // A wall of particles is checked below, particle by particle: a settled particle nests
        // between wall particles, beyond the smooth outline by up to a fraction of its radius.
        let margin = if walls.is_empty() {
            radius(p) * (1.0 - MAX_IMPORT_OVERLAP)
        } else {
            0.0
        };
        if !scene.container.contains(p.position, margin) {
            return Err(refuse(
                path,
                at(),
                format!(
                    "the particle at ({:?}, {:?}, {:?}) m does not lie inside the container (within {} % of its radius)",
                    p.position.x,
                    p.position.y,
                    p.position.z,
                    100.0 * MAX_IMPORT_OVERLAP
                ),
            ));
        }
        if let Some(length) = scene.container.periodic_length() {
            if !(0.0..length).contains(&p.position.z) {
                return Err(refuse(
                    path,
                    at(),
                    format!(
                        "z = {:?} m lies outside the periodic axis [0, {length:?}) m",
                        p.position.z
                    ),
                ));
            }
        }
    }
    // Overlaps, with each other and with the wall particles (sized as the largest species).
    let n = particles.len();
    let mut centres: Vec<DVec3> = particles.iter().map(|p| p.position).collect();
    centres.extend_from_slice(walls);
    let mut radii: Vec<f64> = particles.iter().map(radius).collect();
    radii.resize(centres.len(), scene.max_radius());
    let period = scene.container.periodic_length();
    if let Some((at, other, depth)) =
        first_deep_overlap(&centres, &radii, n, period, MAX_IMPORT_OVERLAP)
    {
        let other = if other < n {
            rows.name(other)
        } else {
            let w = centres[other];
            format!(
                "the wall particle at ({:.6}, {:.6}, {:.6}) m",
                w.x, w.y, w.z
            )
        };
        return Err(refuse(
            path,
            Some(rows.name(at)),
            format!(
                "overlaps {other} by {:.3} % of the smaller radius (at most {} % is accepted)",
                100.0 * depth,
                100.0 * MAX_IMPORT_OVERLAP
            ),
        ));
    }
    Ok(())
}

/// The first pair whose overlap passes `limit` of the smaller radius, among the first `free`
/// of `centres` and between them and the rest (wall particles, not checked against each
/// other): (the later free particle of the pair, the other one, the overlap as a fraction of
/// the smaller radius). Found through a hash of cells one largest diameter wide; along a
/// periodic axis of length `period` (z) the last cell takes the remainder, so the cells close
/// the period.
pub fn first_deep_overlap(
    centres: &[DVec3],
    radii: &[f64],
    free: usize,
    period: Option<f64>,
    limit: f64,
) -> Option<(usize, usize, f64)> {
    let cell = 2.0 * radii.iter().copied().fold(0.0, f64::max);
    if !(cell > 0.0 && cell.is_finite()) {
        return None;
    }
    let nz = period.map(|l| ((l / cell).floor() as i64).max(1));
    let key = |x: DVec3| {
        let z = (x.z / cell).floor() as i64;
        (
            (x.x / cell).floor() as i64,
            (x.y / cell).floor() as i64,
            nz.map_or(z, |nz| z.clamp(0, nz - 1)),
        )
    };
    let mut cells: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (k, &x) in centres.iter().enumerate() {
        cells.entry(key(x)).or_default().push(k);
    }
    for k in 0..free {
        let (cx, cy, cz) = key(centres[k]);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let z = nz.map_or(cz + dz, |nz| (cz + dz).rem_euclid(nz));
                    let Some(list) = cells.get(&(cx + dx, cy + dy, z)) else {
                        continue;
                    };
                    for &m in list.iter().filter(|&&m| m > k) {
                        let mut d = centres[m] - centres[k];
                        if let Some(l) = period {
                            d.z -= l * (d.z / l).round();
                        }
                        let smaller = radii[k].min(radii[m]);
                        let overlap = radii[k] + radii[m] - d.length();
                        if overlap > limit * smaller {
                            // Named at the later free particle, against the other one.
                            let (at, other) = if m < free { (m, k) } else { (k, m) };
                            return Some((at, other, overlap / smaller));
                        }
                    }
                }
            }
        }
    }
    None
}

/// The free particles of a state as packing CSV (every column; floats written shortest
/// round-trip, so that reading the file back gives the same numbers bit for bit).
pub fn packing_csv(scene: &Scene, state: &crate::state::SimState) -> String {
    laid_csv(scene, state, 1, None)
}

/// The free particles as packing CSV, the bed laid `copies` times end to end along the
/// container's periodic axis: a bed settled in a short periodic slice becomes the settled bed of
/// a drum `copies` times as long (by periodicity, each copy's neighbours across a seam are the
/// slice's own periodic neighbours, so the long bed starts as settled as the slice ended). With
/// one copy the positions are written as they are (the CSV reads back bit for bit); with more,
/// each axial coordinate is first wrapped into the slice's period.
pub fn repeated_packing_csv(
    scene: &Scene,
    state: &crate::state::SimState,
    copies: usize,
) -> Result<String, String> {
    let period = match (copies, scene.container.periodic_length()) {
        (0, _) => return Err("--repeat-axial must be at least 1".into()),
        (1, _) => None,
        (_, Some(length)) => Some(length),
        (_, None) => {
            return Err(
                "this container has no periodic axis to repeat the bed along (tumblers, boxes and hoppers have one; collision rigs do not)"
                    .into(),
            )
        }
    };
    if let (Some(length), Container::Tumbler { .. }) = (period, &scene.container) {
        let rows = super::walls::tumbler_wall_rows(length, scene.max_radius());
        if rows % 2 == 1 {
            return Err(format!(
                "the tumbler's wall has {rows} rows of particles along its axis, alternate rows shifted: with an odd count its copies' walls do not line up at the seams; settle a slice of an even length_d"
            ));
        }
    }
    Ok(laid_csv(scene, state, copies, period))
}

/// The CSV of `copies` copies of the free particles, each axial coordinate wrapped into
/// `period` and shifted by a period per copy (`None`: one copy, positions as they are).
fn laid_csv(
    scene: &Scene,
    state: &crate::state::SimState,
    copies: usize,
    period: Option<f64>,
) -> String {
    let p = &state.particles;
    let heated = !p.temperature.is_empty();
    let mut out = String::from("x,y,z,radius,species,vx,vy,vz,wx,wy,wz,qw,qx,qy,qz");
    if heated {
        out.push_str(",temperature");
    }
    out.push('\n');
    for copy in 0..copies {
        for i in 0..p.n_free {
            let (mut x, v, w, q) = (p.position[i], p.velocity[i], p.omega[i], p.orientation[i]);
            if let Some(length) = period {
                x.z = x.z.rem_euclid(length) + copy as f64 * length;
            }
            let species = scene
                .species
                .get(p.body[i] as usize)
                .map_or_else(|| p.body[i].to_string(), |s| s.name.clone());
            out.push_str(&format!(
                "{:?},{:?},{:?},{:?},{species},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
                x.x, x.y, x.z, p.radius[i], v.x, v.y, v.z, w.x, w.y, w.z, q.w, q.x, q.y, q.z
            ));
            if heated {
                out.push_str(&format!(",{:?}", p.temperature[i]));
            }
            out.push('\n');
        }
    }
    out
}

//! LAMMPS and LIGGGHTS files as packings, and a state as a LAMMPS data file: a bed settled in
//! LIGGGHTS starts a kiln run (`fill.file`), and a kiln bed starts a LIGGGHTS one
//! (`kiln export --lammps-data`, read by `read_data`).
//!
//! * Data files (`.data`), atom style granular or sphere: `Atoms` lines `id type diameter
//!   density x y z [ix iy iz]`, an optional `Velocities` section `id vx vy vz wx wy wz`.
//! * Custom dumps (`.dump`): the last snapshot; `ITEM: ATOMS` names the columns: `id`, `type`,
//!   `x y z` (or unwrapped `xu yu zu`, or scaled `xs ys zs`), `radius` or `diameter`, and
//!   optionally `vx vy vz`, `omegax omegay omegaz` (or `wx wy wz`) and a temperature
//!   (`temperature`, or LIGGGHTS' `f_Temp[0]`).
//!
//! Atom type k is species k − 1, or the species `fill.types` names. The file's box must hold
//! the container (its periodic length along z included); z is taken relative to the box's
//! lower bound and wrapped into the period.

use std::path::Path;

use glam::DVec3;

use super::packing::{check_radius, refuse, PackedParticle, PackingError};
use crate::scene::{Container, Scene};
use crate::state::SimState;

/// A box's bounds, [lo, hi] along x, y and z.
type Bounds = [[f64; 2]; 3];

/// One atom as read: its id, its line (1-based) and the particle.
pub(super) type Atom = (u64, usize, PackedParticle);

fn number(path: &Path, line: usize, text: &str, what: &str) -> Result<f64, PackingError> {
    text.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            refuse(
                path,
                Some(format!("line {line}")),
                format!("{what} \"{text}\" is not a finite number"),
            )
        })
}

/// An atom's id.
fn atom_id(path: &Path, line: usize, text: &str) -> Result<u64, PackingError> {
    text.parse().map_err(|_| {
        refuse(
            path,
            Some(format!("line {line}")),
            format!("atom id \"{text}\" is not an integer"),
        )
    })
}

/// The species of atom type `t` (1-based).
fn species_of(
    scene: &Scene,
    path: &Path,
    line: usize,
    id: u64,
    t: &str,
) -> Result<u32, PackingError> {
    let at = || Some(format!("line {line} (atom {id})"));
    let n = scene.species.len();
    let map = &scene.fill.types;
    let t: usize = t.parse().map_err(|_| {
        refuse(
            path,
            at(),
            format!("atom type \"{t}\" is not a positive integer"),
        )
    })?;
    let known = if map.is_empty() { n } else { map.len() };
    if t == 0 || t > known {
        return Err(refuse(
            path,
            at(),
            format!(
                "atom type {t}, but the scene maps types 1 to {known} ({})",
                if map.is_empty() {
                    "type k is the k-th species; name them with fill.types"
                } else {
                    "fill.types"
                }
            ),
        ));
    }
    Ok(if map.is_empty() {
        t as u32 - 1
    } else {
        map[t - 1]
    })
}

/// The container's extent in x and y, and its periodic length along z.
fn container_extent(scene: &Scene) -> Option<([[f64; 2]; 2], Option<f64>)> {
    let length = scene.container.periodic_length();
    Some(match scene.container {
        Container::Tumbler {
            shape, diameter, ..
        } => {
            let (a, b) = match shape {
                crate::scene::Shape::Ellipse { aspect } => {
                    (diameter / 2.0, aspect * diameter / 2.0)
                }
                _ => (diameter / 2.0, diameter / 2.0),
            };
            ([[-a, a], [-b, b]], length)
        }
        Container::Box { width, height, .. } => {
            ([[-width / 2.0, width / 2.0], [0.0, height]], length)
        }
        Container::Hopper { width, height, .. } => ([[0.0, width], [-height, height]], length),
        Container::Collision { .. } => return None,
    })
}

/// Refuses a box that does not hold the container.
fn check_box(scene: &Scene, path: &Path, bounds: &Bounds) -> Result<(), PackingError> {
    let Some((xy, length)) = container_extent(scene) else {
        return Ok(());
    };
    let tolerance = 1e-6 * scene.max_radius();
    for (axis, (name, want)) in ["x", "y"].iter().zip(xy).enumerate() {
        let [lo, hi] = bounds[axis];
        if lo > want[0] + tolerance || hi < want[1] - tolerance {
            return Err(refuse(
                path,
                None,
                format!(
                    "its box spans {name} = {lo} to {hi} m, which does not hold the container ({} to {} m)",
                    want[0], want[1]
                ),
            ));
        }
    }
    if let Some(l) = length {
        let [lo, hi] = bounds[2];
        if ((hi - lo) - l).abs() > 1e-6 * l {
            return Err(refuse(
                path,
                None,
                format!(
                    "its box is {} m long along z, the container's periodic length is {l} m",
                    hi - lo
                ),
            ));
        }
    }
    Ok(())
}

/// z relative to the box's lower bound, wrapped into the period (periodic containers).
fn along_axis(scene: &Scene, bounds: &Bounds, z: f64) -> f64 {
    match scene.container.periodic_length() {
        Some(l) => (z - bounds[2][0])
            .rem_euclid(l)
            .min(l * (1.0 - f64::EPSILON)),
        None => z,
    }
}

/// A LAMMPS data file of atom style granular or sphere.
pub(super) fn read_data(scene: &Scene, path: &Path) -> Result<Vec<Atom>, PackingError> {
    let text = std::fs::read_to_string(path).map_err(|e| refuse(path, None, e.to_string()))?;
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.split('#').next().unwrap_or("").trim()))
        .collect();
    let full: Vec<&str> = text.lines().collect();
    let mut bounds: Bounds = [[f64::NAN; 2]; 3];
    let mut count: Option<usize> = None;
    let mut section = "";
    let mut atoms: Vec<Atom> = Vec::new();
    let mut velocities: Vec<(u64, usize, DVec3, DVec3)> = Vec::new();
    // The first line is a title, whatever it says.
    for &(line, l) in lines.iter().skip(1) {
        if l.is_empty() {
            continue;
        }
        let words: Vec<&str> = l.split_whitespace().collect();
        if words[0].starts_with(|c: char| c.is_ascii_alphabetic()) {
            section = words[0];
            if section == "Atoms" {
                let style = full[line - 1].split('#').nth(1).map(str::trim);
                if let Some(style) = style.filter(|s| !["granular", "sphere"].contains(s)) {
                    return Err(refuse(
                        path,
                        Some(format!("line {line}")),
                        format!("atom style \"{style}\"; kiln reads granular or sphere (id type diameter density x y z)"),
                    ));
                }
            }
            continue;
        }
        let num = |k: usize, what: &str| number(path, line, words[k], what);
        match section {
            "" => {
                let tail = &words[1..];
                match tail {
                    ["atoms"] => count = words[0].parse().ok(),
                    [_, "xlo", "xhi"] | [_, "ylo", "yhi"] | [_, "zlo", "zhi"] => {
                        let axis = ["x", "y", "z"]
                            .iter()
                            .position(|a| tail[1].starts_with(a))
                            .unwrap_or(0);
                        bounds[axis] = [num(0, "a box bound")?, num(1, "a box bound")?];
                    }
                    [_, _, "xy", "xz", "yz"] => {
                        return Err(refuse(
                            path,
                            Some(format!("line {line}")),
                            "a triclinic box; kiln reads orthogonal boxes",
                        ))
                    }
                    _ => {}
                }
            }
            "Atoms" => {
                if words.len() != 7 && words.len() != 10 {
                    return Err(refuse(
                        path,
                        Some(format!("line {line}")),
                        format!("{} values; an atom of style granular is id type diameter density x y z [ix iy iz]", words.len()),
                    ));
                }
                let id = atom_id(path, line, words[0])?;
                let species = species_of(scene, path, line, id, words[1])?;
                let radius = 0.5 * num(2, "the diameter")?;
                check_radius(
                    scene,
                    path,
                    Some(format!("line {line} (atom {id})")),
                    radius,
                    species,
                )?;
                let mut x = DVec3::new(num(4, "x")?, num(5, "y")?, num(6, "z")?);
                if words.len() == 10 {
                    for axis in 0..3 {
                        let image: f64 = num(7 + axis, "an image flag")?;
                        x[axis] += image * (bounds[axis][1] - bounds[axis][0]);
                    }
                }
                atoms.push((
                    id,
                    line,
                    PackedParticle {
                        position: x,
                        species,
                        velocity: DVec3::ZERO,
                        omega: DVec3::ZERO,
                        orientation: None,
                        temperature: None,
                    },
                ));
            }
            "Velocities" => {
                if words.len() != 7 {
                    return Err(refuse(
                        path,
                        Some(format!("line {line}")),
                        format!(
                            "{} values; a velocity of style granular is id vx vy vz wx wy wz",
                            words.len()
                        ),
                    ));
                }
                let id = atom_id(path, line, words[0])?;
                velocities.push((
                    id,
                    line,
                    DVec3::new(num(1, "vx")?, num(2, "vy")?, num(3, "vz")?),
                    DVec3::new(num(4, "wx")?, num(5, "wy")?, num(6, "wz")?),
                ));
            }
            _ => {}
        }
    }
    if bounds.iter().flatten().any(|b| b.is_nan()) {
        return Err(refuse(
            path,
            None,
            "no box (xlo xhi, ylo yhi, zlo zhi lines in its header)",
        ));
    }
    if count != Some(atoms.len()) {
        return Err(refuse(
            path,
            None,
            format!(
                "its header says {} atoms, its Atoms section has {}",
                count.map_or("no number of".into(), |c| c.to_string()),
                atoms.len()
            ),
        ));
    }
    check_box(scene, path, &bounds)?;
    atoms.sort_by_key(|a| a.0);
    for (id, line, v, w) in velocities {
        let Ok(k) = atoms.binary_search_by_key(&id, |a| a.0) else {
            return Err(refuse(
                path,
                Some(format!("line {line}")),
                format!("a velocity of atom {id}, which the Atoms section lacks"),
            ));
        };
        atoms[k].2.velocity = v;
        atoms[k].2.omega = w;
    }
    for a in &mut atoms {
        a.2.position.z = along_axis(scene, &bounds, a.2.position.z);
    }
    Ok(atoms)
}

/// The last snapshot of a LAMMPS/LIGGGHTS custom dump.
pub(super) fn read_dump(scene: &Scene, path: &Path) -> Result<Vec<Atom>, PackingError> {
    let text = std::fs::read_to_string(path).map_err(|e| refuse(path, None, e.to_string()))?;
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .rposition(|l| l.trim() == "ITEM: TIMESTEP")
        .ok_or_else(|| refuse(path, None, "not a LAMMPS dump (no \"ITEM: TIMESTEP\")"))?;
    let at = |k: usize| Some(format!("line {}", k + 1));
    let mut bounds: Bounds = [[f64::NAN; 2]; 3];
    let mut k = start + 1;
    let mut count = None;
    let mut columns: Vec<&str> = Vec::new();
    while k < lines.len() {
        let l = lines[k].trim();
        k += 1;
        if l.starts_with("ITEM: NUMBER OF ATOMS") {
            count = lines.get(k).and_then(|n| n.trim().parse::<usize>().ok());
            k += 1;
        } else if l.starts_with("ITEM: BOX BOUNDS") {
            if l.contains("xy") {
                return Err(refuse(
                    path,
                    at(k - 1),
                    "a triclinic box; kiln reads orthogonal boxes",
                ));
            }
            for bound in &mut bounds {
                let words: Vec<&str> = lines
                    .get(k)
                    .map_or(vec![], |l| l.split_whitespace().collect());
                if words.len() < 2 {
                    return Err(refuse(path, at(k), "a box bound line needs lo and hi"));
                }
                *bound = [
                    number(path, k + 1, words[0], "a box bound")?,
                    number(path, k + 1, words[1], "a box bound")?,
                ];
                k += 1;
            }
        } else if let Some(names) = l.strip_prefix("ITEM: ATOMS") {
            columns = names.split_whitespace().collect();
            break;
        }
    }
    let count = count.ok_or_else(|| {
        refuse(
            path,
            None,
            "no \"ITEM: NUMBER OF ATOMS\" in its last snapshot",
        )
    })?;
    if bounds.iter().flatten().any(|b| b.is_nan()) {
        return Err(refuse(
            path,
            None,
            "no \"ITEM: BOX BOUNDS\" in its last snapshot",
        ));
    }
    let column = |names: &[&str]| columns.iter().position(|c| names.contains(c));
    let need = |names: &[&str]| {
        column(names).ok_or_else(|| {
            refuse(
                path,
                at(k - 1),
                format!(
                    "its ATOMS columns ({}) lack {}",
                    columns.join(" "),
                    names.join(" or ")
                ),
            )
        })
    };
    let id = need(&["id"])?;
    let ty = need(&["type"])?;
    let scaled = column(&["xs"]).is_some();
    let pos = [
        need(&["x", "xu", "xs"])?,
        need(&["y", "yu", "ys"])?,
        need(&["z", "zu", "zs"])?,
    ];
    let (size, diameter) = match (column(&["radius"]), column(&["diameter"])) {
        (Some(r), _) => (r, false),
        (None, Some(d)) => (d, true),
        (None, None) => {
            return Err(refuse(
                path,
                at(k - 1),
                format!(
                    "its ATOMS columns ({}) have no radius or diameter",
                    columns.join(" ")
                ),
            ))
        }
    };
    let triple = |names: [&[&str]; 3]| -> Option<[usize; 3]> {
        Some([column(names[0])?, column(names[1])?, column(names[2])?])
    };
    let vel = triple([&["vx"], &["vy"], &["vz"]]);
    let spin = triple([&["omegax", "wx"], &["omegay", "wy"], &["omegaz", "wz"]]);
    let temperature = column(&["temperature", "f_Temp[0]", "f_Temp"]);
    if temperature.is_some() && scene.heat.is_none() {
        return Err(refuse(
            path,
            at(k - 1),
            "it has temperatures, but the scene has no [heat] table",
        ));
    }
    let mut atoms = Vec::with_capacity(count);
    for (j, l) in lines[k..].iter().enumerate().take(count) {
        let line = k + j + 1;
        let words: Vec<&str> = l.split_whitespace().collect();
        if words.len() != columns.len() {
            return Err(refuse(
                path,
                Some(format!("line {line}")),
                format!("{} values for {} columns", words.len(), columns.len()),
            ));
        }
        let num = |c: usize, what: &str| number(path, line, words[c], what);
        let atom = atom_id(path, line, words[id])?;
        let species = species_of(scene, path, line, atom, words[ty])?;
        let size_value = num(size, "the radius")?;
        let radius = if diameter {
            0.5 * size_value
        } else {
            size_value
        };
        check_radius(
            scene,
            path,
            Some(format!("line {line} (atom {atom})")),
            radius,
            species,
        )?;
        let mut x = DVec3::new(num(pos[0], "x")?, num(pos[1], "y")?, num(pos[2], "z")?);
        if scaled {
            for a in 0..3 {
                x[a] = bounds[a][0] + x[a] * (bounds[a][1] - bounds[a][0]);
            }
        }
        let read3 = |c: Option<[usize; 3]>| -> Result<DVec3, PackingError> {
            Ok(match c {
                Some([a, b, d]) => DVec3::new(
                    num(a, "a velocity")?,
                    num(b, "a velocity")?,
                    num(d, "a velocity")?,
                ),
                None => DVec3::ZERO,
            })
        };
        atoms.push((
            atom,
            line,
            PackedParticle {
                position: x,
                species,
                velocity: read3(vel)?,
                omega: read3(spin)?,
                orientation: None,
                temperature: temperature.map(|c| num(c, "the temperature")).transpose()?,
            },
        ));
    }
    if atoms.len() != count {
        return Err(refuse(
            path,
            None,
            format!(
                "its last snapshot says {count} atoms and holds {}",
                atoms.len()
            ),
        ));
    }
    check_box(scene, path, &bounds)?;
    atoms.sort_by_key(|a| a.0);
    for a in &mut atoms {
        a.2.position.z = along_axis(scene, &bounds, a.2.position.z);
    }
    Ok(atoms)
}

/// How far the free particles reach from the z axis [m] (centre distance plus radius): kiln's
/// drum walls are particles the bed nests between, so a smooth cylinder (LIGGGHTS'
/// `zcylinder`) holding the same bed needs at least this radius, a little over the drum's.
pub fn reach_from_axis(state: &SimState) -> f64 {
    let p = &state.particles;
    (0..p.n_free)
        .map(|i| p.position[i].truncate().length() + p.radius[i])
        .fold(0.0, f64::max)
}

/// The free particles of a state as a LAMMPS data file of atom style granular (LIGGGHTS'
/// `read_data`): atom type k + 1 is species k, the box the container's with two diameters
/// of margin (z: its periodic length from 0), velocities and spins in `Velocities`.
pub fn lammps_data(scene: &Scene, state: &SimState) -> String {
    let p = &state.particles;
    let n = p.n_free;
    let d = 2.0 * scene.max_radius();
    let bounds: Bounds = match container_extent(scene) {
        Some((xy, length)) => [
            [xy[0][0] - 2.0 * d, xy[0][1] + 2.0 * d],
            [xy[1][0] - 2.0 * d, xy[1][1] + 2.0 * d],
            length.map_or([-2.0 * d, 2.0 * d], |l| [0.0, l]),
        ],
        None => {
            let mut b = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
            for x in &p.position[..n] {
                for a in 0..3 {
                    b[a] = [b[a][0].min(x[a] - 5.0 * d), b[a][1].max(x[a] + 5.0 * d)];
                }
            }
            b
        }
    };
    let reach = match scene.container {
        Container::Tumbler { .. } => format!(
            "; the bed reaches {:.6} m from the axis",
            reach_from_axis(state)
        ),
        _ => String::new(),
    };
    let mut out = format!(
        "LAMMPS data file of kiln's \"{}\" at step {} (t = {:?} s; atom style granular, SI{reach})\n\n{n} atoms\n{} atom types\n\n",
        scene.name,
        state.step,
        state.step as f64 * scene.time.dt,
        scene.species.len()
    );
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        out.push_str(&format!(
            "{:?} {:?} {name}lo {name}hi\n",
            bounds[a][0], bounds[a][1]
        ));
    }
    out.push_str("\nAtoms # granular\n\n");
    for i in 0..n {
        let s = p.body[i] as usize;
        let x = p.position[i];
        let density = scene.materials[scene.species[s].material].density;
        out.push_str(&format!(
            "{} {} {:?} {density:?} {:?} {:?} {:?}\n",
            i + 1,
            s + 1,
            2.0 * p.radius[i],
            x.x,
            x.y,
            x.z
        ));
    }
    out.push_str("\nVelocities\n\n");
    for i in 0..n {
        let (v, w) = (p.velocity[i], p.omega[i]);
        out.push_str(&format!(
            "{} {:?} {:?} {:?} {:?} {:?} {:?}\n",
            i + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        ));
    }
    out
}

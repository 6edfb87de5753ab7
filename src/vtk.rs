//! VTK XML output for ParaView and other tools: particles as PolyData (`.vtp`, one vertex per
//! particle, zlib-compressed binary arrays via the `vtkio` crate) and the `.pvd` collection that
//! indexes a time series.
//!
//! Point arrays of a particle file: `radius` [m], `velocity` [m/s], `angular_velocity`
//! [rad/s], `species` (body type: the species index; walls are `n_species`), `temperature` [K]
//! (heated scenes), `orientation_axis` (the body z axis in the world frame: the direction of a
//! Janus particle's face A), `contacts` (open contacts of each particle), `id` (index in the
//! state). Positions and arrays are Float64, as the state holds them. Contacts are a line set
//! ([`write_contacts`]).

use std::path::Path;

use glam::DVec3;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

use crate::scene::Scene;
use crate::state::SimState;

/// zlib level of the arrays (1: fastest; positions compress little whatever the level).
const COMPRESSION_LEVEL: u32 = 1;

/// Which particles of a state a file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The free (integrated) particles.
    Free,
    /// The kinematic wall particles.
    Walls,
}

/// Writes the particles of `state` (the free ones or the walls) as a `.vtp` file, or as a
/// `.vtu` (an unstructured grid of vertex cells, with the same arrays) where `path` ends so:
/// readers without PolyData, meshio among them, read that.
pub fn write_particles(path: &Path, state: &SimState, part: Part) -> Result<(), String> {
    let p = &state.particles;
    let range = match part {
        Part::Free => 0..p.n_free,
        Part::Walls => p.n_free..p.len(),
    };
    let n = range.len();
    let mut contacts = vec![0i32; p.len()];
    for c in &state.contacts {
        contacts[c.i as usize] += 1;
        contacts[c.j as usize] += 1;
    }
    let flat =
        |v: &[DVec3]| -> Vec<f64> { v[range.clone()].iter().flat_map(|x| x.to_array()).collect() };
    let axis: Vec<DVec3> = p.orientation.iter().map(|q| *q * DVec3::Z).collect();
    let mut point = vec![
        scalar("radius", IOBuffer::F64(p.radius[range.clone()].to_vec())),
        vector("velocity", flat(&p.velocity)),
        vector("angular_velocity", flat(&p.omega)),
        scalar(
            "species",
            IOBuffer::I32(p.body[range.clone()].iter().map(|&b| b as i32).collect()),
        ),
        vector("orientation_axis", flat(&axis)),
        scalar("contacts", IOBuffer::I32(contacts[range.clone()].to_vec())),
        scalar(
            "id",
            IOBuffer::I64(range.clone().map(|i| i as i64).collect()),
        ),
    ];
    if !p.temperature.is_empty() {
        point.push(scalar(
            "temperature",
            IOBuffer::F64(p.temperature[range.clone()].to_vec()),
        ));
    }
    if !p.companion_temperature.is_empty() {
        // (A data array of its own: the label is in the scene the frame comes with.)
        point.push(scalar(
            "companion_temperature",
            IOBuffer::F64(p.companion_temperature[range.clone()].to_vec()),
        ));
    }
    let piece = PolyDataPiece {
        points: IOBuffer::F64(flat(&p.position)),
        verts: Some(VertexNumbers::XML {
            connectivity: (0..n as u64).collect(),
            offsets: (1..=n as u64).collect(),
        }),
        lines: None,
        polys: None,
        strips: None,
        data: Attributes {
            point,
            cell: Vec::new(),
        },
    };
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("vtu"))
    {
        return export(path, DataSet::from(as_unstructured(piece)));
    }
    export(path, DataSet::from(piece))
}

/// Particles (PolyData vertices) as an unstructured grid of vertex cells.
fn as_unstructured(piece: PolyDataPiece) -> vtkio::model::UnstructuredGridPiece {
    let n = piece.num_points();
    vtkio::model::UnstructuredGridPiece {
        points: piece.points,
        cells: vtkio::model::Cells {
            cell_verts: VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: (1..=n as u64).collect(),
            },
            types: vec![vtkio::model::CellType::Vertex; n],
        },
        data: piece.data,
    }
}

/// Writes a `.pvd` collection: (time [s], file name relative to the collection) per frame.
pub fn write_collection(path: &Path, frames: &[(f64, String)]) -> std::io::Result<()> {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (time, file) in frames {
        out.push_str(&format!(
            "    <DataSet timestep=\"{time:?}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
            xml_escape(file)
        ));
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    let tmp = path.with_extension("pvd.tmp");
    std::fs::write(&tmp, out)?;
    std::fs::rename(&tmp, path)
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes the open contacts of `state` as a line set: one line per contact from particle i to
/// particle j (the nearest periodic image). Cell arrays: `overlap` [m], `normal_force` [N]
/// (the elastic and adhesive part of the normal law at this overlap and history, positive
/// when repulsive; contact damping, which needs the step's relative velocity, is left out),
/// `tangential_force` on i [N] (the contact's history), `contact_radius` [m], `heat_flow` into
/// i [W] (heated scenes), `i` and `j`.
pub fn write_contacts(path: &Path, scene: &Scene, state: &SimState) -> Result<(), String> {
    use crate::laws::adhesion::thornton_ning_normal;
    use crate::laws::contact::contact_conductance;
    use crate::laws::normal::thornton_normal;
    use crate::materials::effective_radius;

    let p = &state.particles;
    let period = scene.container.periodic_length();
    let heated = !p.temperature.is_empty();
    let n = state.contacts.len();
    let mut points = Vec::with_capacity(6 * n);
    let (mut overlap, mut normal_force, mut radius, mut heat) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut tangential = Vec::with_capacity(3 * n);
    let (mut ids_i, mut ids_j) = (Vec::new(), Vec::new());
    for c in &state.contacts {
        let (i, j) = (c.i as usize, c.j as usize);
        let mut d = p.position[j] - p.position[i];
        if let Some(l) = period {
            d.z -= l * (d.z / l).round();
        }
        let eta = p.radius[i] + p.radius[j] - d.length();
        let h = c.history();
        // The faces the contact formed with (Janus particles), as the step evaluates it.
        let table = &scene.pairs;
        let pair = table.face_pair(
            table.face(p.body[i] as usize, h.faces[0]),
            table.face(p.body[j] as usize, h.faces[1]),
        );
        let r_star = effective_radius(p.radius[i], p.radius[j]);
        let normal = if pair.surface_energy > 0.0 {
            thornton_ning_normal(
                eta,
                &h.normal,
                pair.e_star,
                r_star,
                pair.surface_energy,
                pair.yield_pressure,
            )
            .map(|a| a.normal)
        } else {
            Some(thornton_normal(
                eta,
                h.normal.eta_max.max(eta),
                pair.e_star,
                r_star,
                pair.yield_pressure,
            ))
        };
        let (force, a) = normal.map_or((0.0, 0.0), |n| (n.force, n.contact_radius));
        points.extend(p.position[i].to_array());
        points.extend((p.position[i] + d).to_array());
        overlap.push(eta);
        normal_force.push(force);
        radius.push(a);
        tangential.extend(c.tangential_force.to_array());
        if heated {
            heat.push(contact_conductance(pair, a) * (p.temperature[j] - p.temperature[i]));
        }
        ids_i.push(c.i as i64);
        ids_j.push(c.j as i64);
    }
    let mut cell = vec![
        scalar("overlap", IOBuffer::F64(overlap)),
        scalar("normal_force", IOBuffer::F64(normal_force)),
        vector("tangential_force", tangential),
        scalar("contact_radius", IOBuffer::F64(radius)),
        scalar("i", IOBuffer::I64(ids_i)),
        scalar("j", IOBuffer::I64(ids_j)),
    ];
    if heated {
        cell.push(scalar("heat_flow", IOBuffer::F64(heat)));
    }
    let piece = PolyDataPiece {
        points: IOBuffer::F64(points),
        verts: None,
        lines: Some(VertexNumbers::XML {
            connectivity: (0..2 * n as u64).collect(),
            offsets: (1..=n as u64).map(|k| 2 * k).collect(),
        }),
        polys: None,
        strips: None,
        data: Attributes {
            point: Vec::new(),
            cell,
        },
    };
    export(path, DataSet::from(piece))
}

fn vector(name: &str, data: Vec<f64>) -> Attribute {
    Attribute::DataArray(DataArray {
        name: name.into(),
        elem: ElementType::Vectors,
        data: IOBuffer::F64(data),
    })
}

fn scalar(name: &str, data: IOBuffer) -> Attribute {
    Attribute::DataArray(DataArray {
        name: name.into(),
        elem: ElementType::Scalars {
            num_comp: 1,
            lookup_table: None,
        },
        data,
    })
}

fn export(path: &Path, data: DataSet) -> Result<(), String> {
    let vtk = Vtk {
        version: Version::XML { major: 1, minor: 0 },
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data,
        file_path: None,
    };
    let xml = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, COMPRESSION_LEVEL)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    xml.export(path)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes the scene's planar walls at time `t` as quads: a rectangle as itself, an infinite
/// plane as a square around its point as wide as the particles' extent. Cell arrays: `wall`
/// (index in `[[wall]]`), `temperature` [K] (−1: insulated), `velocity` [m/s].
pub fn write_planes(path: &Path, scene: &Scene, state: &SimState, t: f64) -> Result<(), String> {
    let p = &state.particles;
    let (lo, hi) = p
        .position
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(*x), hi.max(*x))
        });
    let span = if lo.is_finite() {
        (hi - lo).length().max(10.0 * scene.max_radius())
    } else {
        10.0 * scene.max_radius()
    };
    let mut points = Vec::new();
    let (mut index, mut temperature, mut velocity) = (Vec::new(), Vec::new(), Vec::new());
    for (k, plane) in scene.planes.iter().enumerate() {
        let pose = plane.pose(t);
        let centre = pose.point;
        let (u, hu, hv) = pose.rectangle.unwrap_or_else(|| {
            let u = pose.normal.any_orthonormal_vector();
            (u, span, span)
        });
        let v = pose.normal.cross(u);
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            points.extend((centre + u * (a * hu) + v * (b * hv)).to_array());
        }
        index.push(k as i32);
        temperature.push(plane.temperature.unwrap_or(-1.0));
        velocity.extend(plane.surface_velocity(t, centre).to_array());
    }
    let n = scene.planes.len() as u64;
    let piece = PolyDataPiece {
        points: IOBuffer::F64(points),
        verts: None,
        lines: None,
        polys: Some(VertexNumbers::XML {
            connectivity: (0..4 * n).collect(),
            offsets: (1..=n).map(|k| 4 * k).collect(),
        }),
        strips: None,
        data: Attributes {
            point: Vec::new(),
            cell: vec![
                scalar("wall", IOBuffer::I32(index)),
                scalar("temperature", IOBuffer::F64(temperature)),
                vector("velocity", velocity),
            ],
        },
    };
    export(path, DataSet::from(piece))
}

//! VTK XML output for ParaView and other tools: particles as PolyData (`.vtp`, one vertex per
//! particle, zlib-compressed binary arrays via the `vtkio` crate) and the `.pvd` collection that
//! indexes a time series.
//!
//! Point arrays of a particle file: `radius` [m], `velocity` [m/s], `angular_velocity`
//! [rad/s], `species` (body type: the species index; walls are `n_species`), `temperature` [K]
//! (heated scenes), `orientation_axis` (the body z axis in the world frame: the direction of a
//! Janus particle's face A), `contacts` (open contacts of each particle), `id` (index in the
//! state). Positions and arrays are Float64, as the state holds them.

use std::path::Path;

use glam::DVec3;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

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

/// Writes the particles of `state` (the free ones or the walls) as a `.vtp` file.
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
    let vector = |name: &str, data: Vec<f64>| {
        Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Vectors,
            data: IOBuffer::F64(data),
        })
    };
    let scalar = |name: &str, data: IOBuffer| {
        Attribute::DataArray(DataArray {
            name: name.into(),
            elem: ElementType::Scalars {
                num_comp: 1,
                lookup_table: None,
            },
            data,
        })
    };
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
    let vtk = Vtk {
        version: Version::XML { major: 1, minor: 0 },
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::from(piece),
        file_path: None,
    };
    let xml = vtk
        .try_into_xml_format(vtkio::xml::Compressor::ZLib, COMPRESSION_LEVEL)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    xml.export(path)
        .map_err(|e| format!("{}: {e}", path.display()))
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

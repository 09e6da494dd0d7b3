//! Particles as XML VTK PolyData (`.vtp`): one vertex per particle with its id,
//! radius, velocity, angular velocity and force.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, Piece, PolyDataPiece, Version, VertexNumbers, Vtk,
};

use super::fields::encode;
use super::{OutputError, WriteHook};

/// The particle state to write; every slice has one entry per particle.
#[derive(Clone, Copy, Debug)]
pub struct ParticleData<'a> {
    /// Identifiers.
    pub ids: &'a [u64],
    /// Centres (m).
    pub positions: &'a [[f64; 3]],
    /// Radii (m).
    pub radii: &'a [f64],
    /// Velocities (m/s).
    pub velocities: &'a [[f64; 3]],
    /// Angular velocities (rad/s).
    pub angular_velocities: &'a [[f64; 3]],
    /// Total forces (N).
    pub forces: &'a [[f64; 3]],
}

/// Writes particles as an XML PolyData file at `path` (conventionally `*.vtp`) with
/// point arrays `id`, `radius`, `velocity`, `angular_velocity` and `force`, replaced
/// atomically. Errors, naming the array, when a slice's length differs from
/// `positions.len()`.
pub fn write_particles_vtp(
    path: impl AsRef<Path>,
    data: &ParticleData<'_>,
    compress: bool,
) -> Result<(), OutputError> {
    write_particles_vtp_hooked(path, data, compress, &WriteHook::none())
}

/// [`write_particles_vtp`] with every write admitted first by `hook`.
pub fn write_particles_vtp_hooked(
    path: impl AsRef<Path>,
    data: &ParticleData<'_>,
    compress: bool,
    hook: &WriteHook,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let n = data.positions.len();
    let lengths = [
        ("id", data.ids.len()),
        ("radius", data.radii.len()),
        ("velocity", data.velocities.len()),
        ("angular_velocity", data.angular_velocities.len()),
        ("force", data.forces.len()),
    ];
    for (name, len) in lengths {
        if len != n {
            return Err(OutputError::Length {
                name: name.into(),
                expected: n,
                found: len,
                what: "the number of particle positions",
            });
        }
    }
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    let point = vec![
        Attribute::scalars("id", 1).with_data(data.ids.to_vec()),
        Attribute::scalars("radius", 1).with_data(data.radii.to_vec()),
        Attribute::vectors("velocity").with_data(flat(data.velocities)),
        Attribute::vectors("angular_velocity").with_data(flat(data.angular_velocities)),
        Attribute::vectors("force").with_data(flat(data.forces)),
    ];
    let verts = VertexNumbers::XML {
        connectivity: (0..n as u64).collect(),
        offsets: (1..=n as u64).collect(),
    };
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::PolyData {
            meta: None,
            pieces: vec![Piece::Inline(Box::new(PolyDataPiece {
                points: flat(data.positions).into(),
                verts: Some(verts),
                lines: None,
                polys: None,
                strips: None,
                data: Attributes {
                    point,
                    cell: Vec::new(),
                },
            }))],
        },
    };
    encode(vtk, compress, path, hook)
}

//! Cell fields as XML VTK ImageData (`.vti`) cell data.

use std::io::Write;
use std::path::Path;

use sluice_mesh::Grid;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, Extent, ImageDataPiece, Piece, Version, Vtk,
};
use vtkio::xml::Compressor;

use super::{OutputError, WriteHook, write_atomic_hooked};

/// One cell field, over the grid's cells in linear order (x fastest).
#[derive(Clone, Copy, Debug)]
pub enum FieldData<'a> {
    /// One value per cell.
    Scalar(&'a [f64]),
    /// One 3-vector per cell.
    Vector(&'a [[f64; 3]]),
}

impl FieldData<'_> {
    fn len(&self) -> usize {
        match self {
            FieldData::Scalar(v) => v.len(),
            FieldData::Vector(v) => v.len(),
        }
    }
}

pub(crate) fn check_names<'n>(names: impl Iterator<Item = &'n str>) -> Result<(), OutputError> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if n.is_empty() || !seen.insert(n) {
            return Err(OutputError::Name(n.to_string()));
        }
    }
    Ok(())
}

/// Writes `vtk` as XML at `path` (atomically, through `hook`), zlib-compressed when
/// `compress`.
pub(crate) fn encode(
    vtk: Vtk,
    compress: bool,
    path: &Path,
    hook: &WriteHook,
) -> Result<(), OutputError> {
    let (compressor, level) = if compress {
        (Compressor::ZLib, 6)
    } else {
        (Compressor::None, 0)
    };
    let file = vtk
        .try_into_xml_format(compressor, level)
        .map_err(|e| OutputError::Vtk {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    write_atomic_hooked(path, hook, |w| {
        let mut kept = KeepError {
            inner: w,
            error: None,
        };
        file.write(&mut kept).map_err(|e| match kept.error.take() {
            // vtkio's serializer replaces the writer's error by a formatting one: the
            // file system's own is the one to report.
            Some(source) => OutputError::Io {
                path: path.to_path_buf(),
                source,
            },
            None => OutputError::Vtk {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        })
    })
}

/// A writer that keeps the first error of the writer under it.
struct KeepError<'a> {
    inner: &'a mut dyn Write,
    error: Option<std::io::Error>,
}

impl KeepError<'_> {
    fn keep<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        r.inspect_err(|e| {
            if self.error.is_none() {
                self.error = Some(std::io::Error::new(e.kind(), e.to_string()));
            }
        })
    }
}

impl Write for KeepError<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

/// Writes `fields` of `grid` as cell data of an XML ImageData file at `path`
/// (conventionally `*.vti`), arrays base64-inline, zlib-compressed when `compress`.
/// The file is replaced atomically. Errors, naming the field, when an array's length
/// is not the grid's cell count, and when names are empty or repeated.
pub fn write_fields_vti(
    path: impl AsRef<Path>,
    grid: &Grid,
    fields: &[(&str, FieldData<'_>)],
    compress: bool,
) -> Result<(), OutputError> {
    write_fields_vti_hooked(path, grid, fields, compress, &WriteHook::none())
}

/// [`write_fields_vti`] with every write admitted first by `hook`.
pub fn write_fields_vti_hooked(
    path: impl AsRef<Path>,
    grid: &Grid,
    fields: &[(&str, FieldData<'_>)],
    compress: bool,
    hook: &WriteHook,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let cells = grid.cell_count();
    check_names(fields.iter().map(|f| f.0))?;
    let mut cell = Vec::with_capacity(fields.len());
    for (name, data) in fields {
        if data.len() != cells {
            return Err(OutputError::Length {
                name: name.to_string(),
                expected: cells,
                found: data.len(),
                what: "the grid's cell count",
            });
        }
        cell.push(match data {
            FieldData::Scalar(v) => Attribute::scalars(*name, 1).with_data(v.to_vec()),
            FieldData::Vector(v) => Attribute::vectors(*name)
                .with_data(v.iter().flatten().copied().collect::<Vec<f64>>()),
        });
    }
    let [nx, ny, nz] = grid.cells().map(|n| n as i32);
    let extent = Extent::Ranges([0..=nx, 0..=ny, 0..=nz]);
    let vtk = Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::ImageData {
            extent: extent.clone(),
            origin: grid.origin().map(|v| v as f32),
            spacing: grid.spacing().map(|v| v as f32),
            meta: None,
            pieces: vec![Piece::Inline(Box::new(ImageDataPiece {
                extent,
                data: Attributes {
                    point: Vec::new(),
                    cell,
                },
            }))],
        },
    };
    encode(vtk, compress, path, hook)
}

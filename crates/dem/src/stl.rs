//! A small STL reader (binary and ASCII) for wall meshes.
//!
//! Binary STL: an 80-byte header, a little-endian `u32` triangle count n, then n records
//! of 50 bytes (normal and three vertices as 12 `f32`, a `u16` attribute); the file size
//! must be exactly 84 + 50 n bytes. ASCII STL: `solid … facet normal … outer loop
//! vertex x y z ×3 endloop endfacet … endsolid`. A file of that exact binary size is read
//! as binary even if it begins with `solid` (some exporters write that). Vertices shared
//! bit-for-bit are merged, so the mesh is indexed. Coordinates are in the file's unit
//! (use [`StlMesh::scale`] to convert to metres). Every malformed input is an error.

use crate::DemError;
use std::collections::HashMap;

/// An indexed triangle mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct StlMesh {
    /// Vertex coordinates.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl StlMesh {
    /// Multiplies every coordinate by `factor` (e.g. 1e-3 for a file in mm).
    pub fn scale(mut self, factor: f64) -> StlMesh {
        for v in &mut self.vertices {
            for c in v.iter_mut() {
                *c *= factor;
            }
        }
        self
    }
}

fn err(name: &str, reason: impl Into<String>) -> DemError {
    DemError::Stl {
        source_name: name.into(),
        reason: reason.into(),
    }
}

/// Reads an STL file.
pub fn read_stl(path: impl AsRef<std::path::Path>) -> Result<StlMesh, DemError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| DemError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_stl(&bytes, &path.display().to_string())
}

/// Parses STL bytes; `name` labels errors.
pub fn parse_stl(bytes: &[u8], name: &str) -> Result<StlMesh, DemError> {
    let soup = if bytes.len() >= 84 && {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        84 + 50 * n == bytes.len() as u64
    } {
        parse_binary(bytes, name)?
    } else if bytes.trim_ascii_start().starts_with(b"solid") {
        let text =
            std::str::from_utf8(bytes).map_err(|_| err(name, "ASCII STL is not valid UTF-8"))?;
        parse_ascii(text, name)?
    } else if bytes.len() >= 84 {
        return Err(err(
            name,
            format!(
                "binary STL of {} bytes does not match its triangle count (needs 84 + 50 n bytes)",
                bytes.len()
            ),
        ));
    } else {
        return Err(err(
            name,
            "neither a binary STL (too short) nor an ASCII STL (no `solid`)",
        ));
    };
    if soup.is_empty() {
        return Err(err(name, "no triangles"));
    }
    index(soup, name)
}

fn parse_binary(b: &[u8], name: &str) -> Result<Vec<[[f64; 3]; 3]>, DemError> {
    let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as usize;
    let mut out = Vec::with_capacity(n);
    for t in 0..n {
        let rec = &b[84 + 50 * t..84 + 50 * (t + 1)];
        let f = |k: usize| {
            f32::from_le_bytes([rec[4 * k], rec[4 * k + 1], rec[4 * k + 2], rec[4 * k + 3]]) as f64
        };
        let mut tri = [[0.0; 3]; 3];
        for (v, vert) in tri.iter_mut().enumerate() {
            for (c, x) in vert.iter_mut().enumerate() {
                *x = f(3 + 3 * v + c);
            }
        }
        if tri.iter().flatten().any(|x| !x.is_finite()) {
            return Err(err(name, format!("triangle {t} has a non-finite vertex")));
        }
        out.push(tri);
    }
    Ok(out)
}

fn parse_ascii(text: &str, name: &str) -> Result<Vec<[[f64; 3]; 3]>, DemError> {
    let mut out = Vec::new();
    let mut current: Vec<[f64; 3]> = Vec::with_capacity(3);
    let mut in_loop = false;
    let mut ended = false;
    for (ln, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        let Some(key) = w.next() else { continue };
        let at = |r: &str| err(name, format!("line {}: {r}", ln + 1));
        match key {
            "solid" | "facet" | "endfacet" => {}
            "outer" => {
                if in_loop {
                    return Err(at("`outer loop` inside a loop"));
                }
                in_loop = true;
                current.clear();
            }
            "vertex" => {
                if !in_loop {
                    return Err(at("`vertex` outside `outer loop`"));
                }
                let mut v = [0.0; 3];
                for c in &mut v {
                    let s = w.next().ok_or_else(|| at("vertex needs 3 coordinates"))?;
                    *c = s
                        .parse::<f64>()
                        .map_err(|_| at(&format!("bad coordinate `{s}`")))?;
                    if !c.is_finite() {
                        return Err(at("non-finite coordinate"));
                    }
                }
                current.push(v);
            }
            "endloop" => {
                if !in_loop || current.len() != 3 {
                    return Err(at(&format!(
                        "loop with {} vertices (need 3)",
                        current.len()
                    )));
                }
                out.push([current[0], current[1], current[2]]);
                in_loop = false;
            }
            "endsolid" => {
                ended = true;
                break;
            }
            other => return Err(at(&format!("unexpected keyword `{other}`"))),
        }
    }
    if in_loop || !ended {
        return Err(err(
            name,
            "truncated ASCII STL (missing endloop or endsolid)",
        ));
    }
    Ok(out)
}

fn index(soup: Vec<[[f64; 3]; 3]>, name: &str) -> Result<StlMesh, DemError> {
    let mut map: HashMap<[u64; 3], u32> = HashMap::new();
    let mut vertices = Vec::new();
    let mut triangles = Vec::with_capacity(soup.len());
    for (t, tri) in soup.iter().enumerate() {
        let mut idx = [0u32; 3];
        for (k, v) in tri.iter().enumerate() {
            // +0.0 merges −0.0 and 0.0.
            let key = [
                (v[0] + 0.0).to_bits(),
                (v[1] + 0.0).to_bits(),
                (v[2] + 0.0).to_bits(),
            ];
            idx[k] = *map.entry(key).or_insert_with(|| {
                vertices.push(*v);
                (vertices.len() - 1) as u32
            });
        }
        if idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2] {
            return Err(err(
                name,
                format!("triangle {t} is degenerate (repeated vertex)"),
            ));
        }
        triangles.push(idx);
    }
    Ok(StlMesh {
        vertices,
        triangles,
    })
}

/// Writes `mesh` as binary STL bytes (for tests and for exporting geometry).
pub fn write_binary_stl(mesh: &StlMesh) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(mesh.triangles.len() as u32).to_le_bytes());
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.vertices[i as usize]);
        let (u, v) = (
            [0, 1, 2].map(|c| p[1][c] - p[0][c]),
            [0, 1, 2].map(|c| p[2][c] - p[0][c]),
        );
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
            .sqrt()
            .max(f64::MIN_POSITIVE);
        for c in n {
            b.extend_from_slice(&((c / len) as f32).to_le_bytes());
        }
        for q in p {
            for c in q {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&0u16.to_le_bytes());
    }
    b
}

//! Packed states as CSV `id,x,y,z,d` (m), plain or gzip (detected by its magic bytes
//! 1f 8b), the format of the settled beds in the sluice repository's `examples/beds/`. Lines starting with `#`
//! and a header line are skipped; every other malformed line is an error with its number.

use crate::{DemError, Vec3, World};
use std::io::{BufRead, Read, Write};

/// One row of a packed state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BedParticle {
    /// Id in the file.
    pub id: u64,
    /// Centre (m).
    pub position: Vec3,
    /// Diameter (m).
    pub diameter: f64,
}

/// Reads a bed file (plain or gzip CSV).
pub fn read_bed(path: impl AsRef<std::path::Path>) -> Result<Vec<BedParticle>, DemError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| DemError::Io {
        path: name.clone(),
        source,
    })?;
    parse_bed(&bytes, &name)
}

/// Parses bed bytes (plain or gzip CSV); `name` labels errors.
pub fn parse_bed(bytes: &[u8], name: &str) -> Result<Vec<BedParticle>, DemError> {
    let text = if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut s = String::new();
        flate2::read::GzDecoder::new(bytes)
            .read_to_string(&mut s)
            .map_err(|source| DemError::Io {
                path: name.into(),
                source,
            })?;
        s
    } else {
        String::from_utf8(bytes.to_vec()).map_err(|_| DemError::Parse {
            source_name: name.into(),
            line: 0,
            reason: "not UTF-8 text".into(),
        })?
    };
    let mut out = Vec::new();
    for (k, line) in text.as_bytes().lines().enumerate() {
        let line = line.map_err(|source| DemError::Io {
            path: name.into(),
            source,
        })?;
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') || t.starts_with("id") {
            continue;
        }
        let err = |reason: String| DemError::Parse {
            source_name: name.into(),
            line: k + 1,
            reason,
        };
        let f: Vec<&str> = t.split(',').map(str::trim).collect();
        if f.len() != 5 {
            return Err(err(format!(
                "expected 5 fields id,x,y,z,d, found {}",
                f.len()
            )));
        }
        let id = f[0]
            .parse::<u64>()
            .map_err(|_| err(format!("bad id `{}`", f[0])))?;
        let mut v = [0.0; 4];
        for (x, s) in v.iter_mut().zip(&f[1..]) {
            *x = s
                .parse::<f64>()
                .map_err(|_| err(format!("bad number `{s}`")))?;
            if !x.is_finite() {
                return Err(err(format!("non-finite value `{s}`")));
            }
        }
        if v[3] <= 0.0 {
            return Err(err(format!("diameter {} must be > 0", v[3])));
        }
        out.push(BedParticle {
            id,
            position: Vec3::new(v[0], v[1], v[2]),
            diameter: v[3],
        });
    }
    Ok(out)
}

/// Writes the world's particles as `id,x,y,z,d` CSV, ordered by id.
pub fn write_bed(world: &World, out: &mut impl Write) -> std::io::Result<()> {
    let p = world.particles();
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_unstable_by_key(|&i| p.ids()[i]);
    writeln!(out, "id,x,y,z,d")?;
    for i in order {
        let x = p.positions()[i];
        writeln!(
            out,
            "{},{:.10e},{:.10e},{:.10e},{:.10e}",
            p.ids()[i],
            x.x,
            x.y,
            x.z,
            2.0 * p.radii()[i]
        )?;
    }
    Ok(())
}

/// Writes the world's particles to a file (atomically: a temporary file then a rename).
pub fn save_bed(world: &World, path: impl AsRef<std::path::Path>) -> Result<(), DemError> {
    let path = path.as_ref();
    let tmp = path.with_extension("csv.tmp");
    let io = |source| DemError::Io {
        path: path.display().to_string(),
        source,
    };
    let mut f = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io)?);
    write_bed(world, &mut f).map_err(io)?;
    f.flush().map_err(io)?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io)
}

//! Packed particle states: CSV files with the header `id,x,y,z,d` (SI units: m),
//! optionally gzip-compressed (detected by the gzip magic bytes).

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// One particle of a packed state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PackedParticle {
    /// Identifier from the file.
    pub id: u64,
    /// Centre (m).
    pub position: [f64; 3],
    /// Diameter (m).
    pub diameter: f64,
}

/// Why a packed-state file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum PackedError {
    /// The file could not be opened or read.
    #[error("{}: cannot read the packed state: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A line is not `id,x,y,z,d`.
    #[error("{}:{line}: {message}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads a packed state (`id,x,y,z,d` CSV, plain or gzip).
pub fn read_packed_bed(path: impl AsRef<Path>) -> Result<Vec<PackedParticle>, PackedError> {
    let path = path.as_ref();
    let io = |source| PackedError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(io)?;
    let reader: Box<dyn BufRead> = if bytes.starts_with(&[0x1f, 0x8b]) {
        Box::new(BufReader::new(flate2::read::MultiGzDecoder::new(
            &bytes[..],
        )))
    } else {
        Box::new(BufReader::new(&bytes[..]))
    };
    let format = |line: usize, message: String| PackedError::Format {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut out = Vec::new();
    for (n, line) in reader.lines().enumerate() {
        let line = line.map_err(io)?;
        let line = line.trim();
        if n == 0 {
            let header: Vec<&str> = line.split(',').map(str::trim).collect();
            if header != ["id", "x", "y", "z", "d"] {
                return Err(format(1, format!("header '{line}'; expected 'id,x,y,z,d'")));
            }
            continue;
        }
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        if cols.len() != 5 {
            return Err(format(
                n + 1,
                format!("{} columns; expected 5 (id,x,y,z,d)", cols.len()),
            ));
        }
        let id = cols[0]
            .parse::<u64>()
            .map_err(|_| format(n + 1, format!("id '{}'; expected a whole number", cols[0])))?;
        let mut v = [0.0; 4];
        for k in 0..4 {
            v[k] = cols[k + 1]
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    format(
                        n + 1,
                        format!("'{}'; expected a finite number (m)", cols[k + 1]),
                    )
                })?;
        }
        if v[3] <= 0.0 {
            return Err(format(
                n + 1,
                format!("diameter {}; expected a positive diameter in m", v[3]),
            ));
        }
        out.push(PackedParticle {
            id,
            position: [v[0], v[1], v[2]],
            diameter: v[3],
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn reads_plain_and_gzip_and_reports_bad_lines() {
        let dir = std::env::temp_dir().join(format!("sluice-io-packed-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = "id,x,y,z,d\n1,8.3830514e-02,7.9274449e-03,7.1740169e-03,2.50000e-03\n2,0.1,0.011,0.048,2.5e-3\n";
        let plain = dir.join("bed.csv");
        std::fs::write(&plain, text).unwrap();
        let gz = dir.join("bed.csv.gz");
        let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        enc.write_all(text.as_bytes()).unwrap();
        std::fs::write(&gz, enc.finish().unwrap()).unwrap();
        for path in [&plain, &gz] {
            let bed = read_packed_bed(path).unwrap();
            assert_eq!(bed.len(), 2);
            assert_eq!(
                bed[0],
                PackedParticle {
                    id: 1,
                    position: [8.3830514e-02, 7.9274449e-03, 7.1740169e-03],
                    diameter: 2.5e-3
                }
            );
        }
        std::fs::write(&plain, "id,x,y,z,d\n1,0.1,0.2,0.3,-1\n").unwrap();
        let err = read_packed_bed(&plain).unwrap_err().to_string();
        assert!(
            err.ends_with("bed.csv:2: diameter -1; expected a positive diameter in m"),
            "{err}"
        );
        std::fs::write(&plain, "x,y,z\n").unwrap();
        assert!(
            read_packed_bed(&plain)
                .unwrap_err()
                .to_string()
                .contains("expected 'id,x,y,z,d'")
        );
        assert!(matches!(
            read_packed_bed(dir.join("none.csv")),
            Err(PackedError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

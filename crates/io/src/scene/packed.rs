//! Packed particle states: CSV files with the header `id,x,y,z,d` (SI units: m),
//! optionally gzip-compressed (detected by the gzip magic bytes), an optional UTF-8
//! byte-order mark before the header.
//!
//! The reader streams the file and bounds what it takes in ([`PackedLimits`]): a line
//! longer than [`MAX_PACKED_LINE`] bytes or a text (after inflating) longer than
//! [`MAX_PACKED_BYTES`] is refused with the file and line, so that `/dev/zero` or a
//! gzip bomb fails after a few kilobytes or the size cap, never by exhausting memory.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// The longest line of a packed state (bytes): `id,x,y,z,d` in full 17-digit precision
/// takes about 120, so a line 32 times longer is not one.
pub const MAX_PACKED_LINE: usize = 4096;

/// The longest text of a packed state (bytes, after inflating gzip): 64 MiB, about a
/// million particles at 64 bytes a line, twenty times the largest case of the paper
/// (52,000). The particles read from it take at most 48 bytes per 10 bytes of text
/// (the shortest line, `1,0,0,0,1`), so a file at the cap costs at most 320 MB.
pub const MAX_PACKED_BYTES: u64 = 64 << 20;

/// The bounds of [`read_packed_bed_with`]: the longest line and the longest text
/// (bytes, after inflating).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PackedLimits {
    /// The longest line (bytes, without its line break).
    pub max_line: usize,
    /// The longest text (bytes, after inflating).
    pub max_bytes: u64,
}

impl Default for PackedLimits {
    /// [`MAX_PACKED_LINE`] and [`MAX_PACKED_BYTES`].
    fn default() -> Self {
        PackedLimits {
            max_line: MAX_PACKED_LINE,
            max_bytes: MAX_PACKED_BYTES,
        }
    }
}

/// One particle of a packed state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PackedParticle {
    /// Identifier from the file.
    pub id: u64,
    /// Centre (m).
    pub position: [f64; 3],
    /// Diameter (m).
    pub diameter: f64,
    /// The line of the file it was read from (from 1), for messages.
    pub line: usize,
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
    /// A line is not `id,x,y,z,d`, or the file is longer than its bounds.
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

/// Reads a packed state (`id,x,y,z,d` CSV, plain or gzip) within the default
/// [`PackedLimits`].
pub fn read_packed_bed(path: impl AsRef<Path>) -> Result<Vec<PackedParticle>, PackedError> {
    read_packed_bed_with(path, PackedLimits::default())
}

/// Reads a packed state (`id,x,y,z,d` CSV, plain or gzip) within `limits`.
pub fn read_packed_bed_with(
    path: impl AsRef<Path>,
    limits: PackedLimits,
) -> Result<Vec<PackedParticle>, PackedError> {
    let path = path.as_ref();
    let io = |source| PackedError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut file = BufReader::new(std::fs::File::open(path).map_err(io)?);
    let gzip = file.fill_buf().map_err(io)?.starts_with(&[0x1f, 0x8b]);
    let inner: Box<dyn Read> = if gzip {
        Box::new(flate2::read::MultiGzDecoder::new(file))
    } else {
        Box::new(file)
    };
    // One byte past the cap, so that a text longer than it is told from one as long.
    let mut reader = BufReader::new(inner.take(limits.max_bytes.saturating_add(1)));
    let format = |line: usize, message: String| PackedError::Format {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut out = Vec::new();
    let mut raw = Vec::new();
    let mut read = 0u64;
    for n in 1.. {
        raw.clear();
        let got = (&mut reader)
            .take(limits.max_line as u64 + 2)
            .read_until(b'\n', &mut raw)
            .map_err(io)?;
        if got == 0 {
            break;
        }
        read += got as u64;
        if read > limits.max_bytes {
            return Err(format(
                n,
                format!(
                    "the text passes {} bytes{}; expected a packed state of at most that size",
                    limits.max_bytes,
                    if gzip { " once inflated" } else { "" }
                ),
            ));
        }
        let body = raw.strip_suffix(b"\n").unwrap_or(&raw);
        let body = body.strip_suffix(b"\r").unwrap_or(body);
        if body.len() > limits.max_line {
            return Err(format(
                n,
                format!(
                    "a line of more than {} bytes; expected lines id,x,y,z,d (is this a packed-state CSV file?)",
                    limits.max_line
                ),
            ));
        }
        let Ok(text) = std::str::from_utf8(body) else {
            return Err(format(
                n,
                "a line that is not UTF-8 text; expected id,x,y,z,d".into(),
            ));
        };
        let line = if n == 1 {
            text.strip_prefix('\u{feff}').unwrap_or(text).trim()
        } else {
            text.trim()
        };
        if n == 1 {
            let header: Vec<&str> = line.split(',').map(str::trim).collect();
            if header != ["id", "x", "y", "z", "d"] {
                return Err(format(1, format!("header '{line}'; expected 'id,x,y,z,d'")));
            }
            continue;
        }
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        out.push(parse_line(line).map_err(|m| format(n, m))?.at(n));
    }
    if out.is_empty() && read == 0 {
        return Err(format(
            1,
            "an empty file; expected the header 'id,x,y,z,d'".into(),
        ));
    }
    Ok(out)
}

/// The particle of one data line `id,x,y,z,d` (its `line` left 0), or what is wrong.
fn parse_line(line: &str) -> Result<PackedParticle, String> {
    let cols: Vec<&str> = line.split(',').map(str::trim).collect();
    if cols.len() != 5 {
        return Err(format!("{} columns; expected 5 (id,x,y,z,d)", cols.len()));
    }
    let id = cols[0]
        .parse::<u64>()
        .map_err(|_| format!("id '{}'; expected a whole number", cols[0]))?;
    let mut v = [0.0; 4];
    for k in 0..4 {
        v[k] = cols[k + 1]
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("'{}'; expected a finite number (m)", cols[k + 1]))?;
    }
    if v[3] <= 0.0 {
        return Err(format!(
            "diameter {}; expected a positive diameter in m",
            v[3]
        ));
    }
    Ok(PackedParticle {
        id,
        position: [v[0], v[1], v[2]],
        diameter: v[3],
        line: 0,
    })
}

impl PackedParticle {
    fn at(self, line: usize) -> PackedParticle {
        PackedParticle { line, ..self }
    }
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
                    diameter: 2.5e-3,
                    line: 2,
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

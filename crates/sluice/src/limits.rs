//! What a run may take of the machine, checked from the scene alone before anything is
//! allocated: its memory against the memory available ([`Limits::max_memory`], else
//! `MemAvailable` of `/proc/meminfo`), and the number of output files against
//! [`MAX_OUTPUT_FILES`]. A scene past either is refused with the estimate, the limit and
//! the keys that set them, instead of aborting at allocation or filling a disk.

use crate::PlanError;

/// Most output files a run may write: `end_time / output.interval + 1` outputs times
/// the VTK series (fields, particles; at least one, for the diagnostics rows). A
/// ParaView series of a hundred thousand files is already past what a user opens; an
/// interval far below that is a slip of the exponent (`1e-300`).
pub const MAX_OUTPUT_FILES: f64 = 100_000.0;

/// The limits a run is checked against.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    /// Most bytes of memory the run may take; `None`: the machine's `MemAvailable`
    /// (no limit where `/proc/meminfo` cannot be read).
    pub max_memory: Option<f64>,
}

/// Where a memory limit came from, for the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitSource {
    /// `--max-memory` ([`Limits::max_memory`]).
    Given,
    /// `MemAvailable` of `/proc/meminfo`.
    Available,
}

impl Limits {
    /// The memory limit in bytes and where it came from (`None`: no limit known).
    pub fn memory(&self) -> Option<(f64, LimitSource)> {
        match self.max_memory {
            Some(m) => Some((m, LimitSource::Given)),
            None => available_memory().map(|m| (m, LimitSource::Available)),
        }
    }

    /// Refuses an estimate of `estimate` bytes above the limit.
    pub fn check_memory(&self, estimate: f64) -> Result<(), PlanError> {
        match self.memory() {
            Some((limit, set_by)) if estimate > limit => Err(PlanError::Memory {
                estimate,
                limit,
                set_by,
            }),
            _ => Ok(()),
        }
    }
}

/// `MemAvailable` of `/proc/meminfo` in bytes: what the kernel can give a new process
/// without swapping.
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    meminfo_available(&text)
}

/// `MemAvailable` of a `/proc/meminfo` text, in bytes.
fn meminfo_available(text: &str) -> Option<f64> {
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// `v` as Rust prints it between 10⁻⁴ and 10⁶, else in exponent form (`1e300`, not
/// three hundred digits).
pub(crate) fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Parses a size with an optional unit: bytes, `K`/`KB`/`KiB` (× 1024), `M`, `G`,
/// `T` (powers of 1024), e.g. `512M`, `1.5G`, `8GiB`. Errors say what was expected.
pub fn parse_size(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale = match unit.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 1.0,
        "K" | "KB" | "KIB" => 1024.0,
        "M" | "MB" | "MIB" => 1024.0_f64.powi(2),
        "G" | "GB" | "GIB" => 1024.0_f64.powi(3),
        "T" | "TB" | "TIB" => 1024.0_f64.powi(4),
        u => {
            return Err(format!(
                "'{s}': unknown unit '{u}'; expected a size such as 512M, 8G or 4096 (bytes)"
            ));
        }
    };
    match number.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => Err(format!(
            "'{s}' is not a positive size; expected a size such as 512M, 8G or 4096 (bytes)"
        )),
    }
}

/// Refuses a scene whose `end_time / output.interval + 1` outputs times `series` VTK
/// series exceed [`MAX_OUTPUT_FILES`].
pub fn check_output_files(end_time: f64, interval: f64, series: usize) -> Result<(), PlanError> {
    let outputs = (end_time / interval).floor() + 1.0;
    let files = outputs * series.max(1) as f64;
    if files > MAX_OUTPUT_FILES || !files.is_finite() {
        return Err(PlanError::OutputFiles {
            files,
            end_time,
            interval,
            series: series.max(1),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_with_their_units() {
        assert_eq!(parse_size("4096").unwrap(), 4096.0);
        assert_eq!(parse_size("512M").unwrap(), 512.0 * 1024.0 * 1024.0);
        assert_eq!(parse_size("1.5GiB").unwrap(), 1.5 * 1024.0_f64.powi(3));
        assert_eq!(parse_size("2 t").unwrap(), 2.0 * 1024.0_f64.powi(4));
        assert!(parse_size("8X").unwrap_err().contains("unknown unit 'X'"));
        assert!(parse_size("-1G").is_err() && parse_size("0").is_err());
    }

    #[test]
    fn mem_available_is_read_in_bytes() {
        let text =
            "MemTotal:       16000000 kB\nMemFree:         1000 kB\nMemAvailable:    8000000 kB\n";
        assert_eq!(meminfo_available(text), Some(8_000_000.0 * 1024.0));
        assert_eq!(meminfo_available("MemTotal: 1 kB\n"), None);
    }

    #[test]
    fn the_output_file_count_is_bounded() {
        // 0.4 s every 0.01 s: 41 outputs, two series.
        assert!(check_output_files(0.4, 0.01, 2).is_ok());
        let e = check_output_files(1e-9 * 8e3, 1e-300, 1).unwrap_err();
        assert!(e.to_string().contains("output.interval"), "{e}");
        // Exactly at the limit passes, one past it does not.
        assert!(check_output_files(99_999.0, 1.0, 1).is_ok());
        assert!(check_output_files(100_000.0, 1.0, 1).is_err());
    }
}

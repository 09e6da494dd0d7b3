//! CSV time series with units in the header (`t [s],mass [kg],…`), appended row by
//! row and flushed after each row, so rows already written survive a crash.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::{OutputError, WriteHook};

/// An append-only CSV series.
#[derive(Debug)]
pub struct CsvSeries {
    path: PathBuf,
    file: File,
    /// Per column, whether it is dimensionless (unit `"1"`): its whole values are
    /// counts (steps, iterations, contacts), written without a fraction.
    dimensionless: Vec<bool>,
    hook: WriteHook,
}

/// The largest integer every smaller one of which an f64 holds exactly (2⁵³).
const EXACT_INTEGERS: f64 = 9_007_199_254_740_992.0;

/// `v` in its shortest round-trip form, or as an integer when `count` and it is whole.
fn cell(v: f64, count: bool) -> String {
    if count && v.fract() == 0.0 && v.abs() <= EXACT_INTEGERS {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

fn header_line(columns: &[(&str, &str)]) -> String {
    columns
        .iter()
        .map(|(name, unit)| format!("{name} [{unit}]"))
        .collect::<Vec<_>>()
        .join(",")
}

impl CsvSeries {
    /// Opens the series at `path` with `columns` as `(name, unit)` pairs (unit `"1"`
    /// for dimensionless), e.g. `[("t", "s"), ("mass", "kg")]`.
    ///
    /// A new or empty file gets the header. An existing file must have the same header
    /// (else an error, nothing is changed) and is appended to; after a crash, a torn
    /// last line (no final newline) is dropped, complete rows are kept.
    pub fn open(
        path: impl AsRef<Path>,
        columns: &[(&str, &str)],
    ) -> Result<CsvSeries, OutputError> {
        let path = path.as_ref().to_path_buf();
        let header = header_line(columns);
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(&path)
            .map_err(OutputError::io(&path))?;
        let mut text = String::new();
        file.read_to_string(&mut text)
            .map_err(OutputError::io(&path))?;
        if text.is_empty() {
            file.write_all(format!("{header}\n").as_bytes())
                .map_err(OutputError::io(&path))?;
        } else {
            let first = text.lines().next().unwrap_or("");
            if first != header {
                return Err(OutputError::Csv {
                    path,
                    message: format!(
                        "existing header '{first}'; expected '{header}' (use a new file for other columns)"
                    ),
                });
            }
            if !text.ends_with('\n') {
                let keep = text.rfind('\n').map_or(0, |i| i + 1) as u64;
                file.set_len(keep).map_err(OutputError::io(&path))?;
                file.seek(SeekFrom::End(0))
                    .map_err(OutputError::io(&path))?;
                if keep == 0 {
                    file.write_all(format!("{header}\n").as_bytes())
                        .map_err(OutputError::io(&path))?;
                }
            }
        }
        file.flush().map_err(OutputError::io(&path))?;
        Ok(CsvSeries {
            path,
            file,
            dimensionless: columns.iter().map(|c| c.1 == "1").collect(),
            hook: WriteHook::none(),
        })
    }

    /// Re-opens the series at `path` after a restart from time `until` (s): rows whose
    /// first column (the time) is later than `until` — written by the run after its
    /// checkpoint — are dropped (the file is rewritten atomically), earlier rows are
    /// kept and new rows are appended. The header must match, as for
    /// [`CsvSeries::open`]; an absent file is created.
    pub fn reopen(
        path: impl AsRef<Path>,
        columns: &[(&str, &str)],
        until: f64,
    ) -> Result<CsvSeries, OutputError> {
        let path = path.as_ref();
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(source) => {
                return Err(OutputError::Io {
                    path: path.to_path_buf(),
                    source,
                });
            }
        };
        let header = header_line(columns);
        let mut lines = text.split_inclusive('\n');
        if let Some(first) = lines.next() {
            if first.trim_end() != header {
                return Err(OutputError::Csv {
                    path: path.to_path_buf(),
                    message: format!(
                        "existing header '{}'; expected '{header}' (use a new file for other columns)",
                        first.trim_end()
                    ),
                });
            }
            let mut kept = format!("{header}\n");
            for line in lines.filter(|l| l.ends_with('\n')) {
                let t = line.split(',').next().unwrap_or("").trim().parse::<f64>();
                if matches!(t, Ok(t) if t <= until) {
                    kept.push_str(line);
                }
            }
            super::write_atomic(path, |w| {
                w.write_all(kept.as_bytes()).map_err(OutputError::io(path))
            })?;
        }
        CsvSeries::open(path, columns)
    }

    /// Every later row is admitted first by `hook`.
    pub fn set_hook(&mut self, hook: WriteHook) {
        self.hook = hook;
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one row (one value per column, in the header's order) and flushes it.
    /// Values are written in Rust's shortest round-trip form, so they read back exactly;
    /// a whole value of a dimensionless column (unit `"1"`: a count of steps, iterations
    /// or contacts) is written as an integer (`2515`, not `2515.0`). A row that fails to
    /// write (a full disk, a short write) is cut off again, so the file keeps only
    /// complete rows.
    pub fn append(&mut self, row: &[f64]) -> Result<(), OutputError> {
        if row.len() != self.dimensionless.len() {
            return Err(OutputError::Csv {
                path: self.path.clone(),
                message: format!(
                    "a row of {} values; expected {} (one per column)",
                    row.len(),
                    self.dimensionless.len()
                ),
            });
        }
        let mut line = row
            .iter()
            .zip(&self.dimensionless)
            .map(|(&v, &count)| cell(v, count))
            .collect::<Vec<_>>()
            .join(",");
        line.push('\n');
        let io = OutputError::io(&self.path);
        let before = self
            .file
            .metadata()
            .map_err(OutputError::io(&self.path))?
            .len();
        let written = self
            .hook
            .write_all(&self.path, &mut self.file, line.as_bytes())
            .and_then(|()| self.file.flush());
        if written.is_err() {
            // Best effort: a file system that refused the row may refuse this too, and
            // a torn last row is dropped when the series is opened again.
            let _ = self.file.set_len(before);
        }
        written.map_err(io)
    }
}

/// Reads a CSV series back: the header cells and the rows as numbers.
pub fn read_csv(path: impl AsRef<Path>) -> Result<(Vec<String>, Vec<Vec<f64>>), OutputError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(OutputError::io(path))?;
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect::<Vec<_>>();
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate() {
        let row = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| OutputError::Csv {
                path: path.to_path_buf(),
                message: format!("line {}: {e}", n + 2),
            })?;
        rows.push(row);
    }
    Ok((header, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_written_as_integers_and_other_values_round_trip() {
        assert_eq!(cell(2515.0, true), "2515");
        assert_eq!(cell(0.0, true), "0");
        assert_eq!(cell(0.5, true), "0.5");
        assert_eq!(cell(2515.0, false), "2515.0");
        // Past 2⁵³ not every integer is an f64: the float form keeps the exact value.
        assert_eq!(cell(1e300, true), format!("{:?}", 1e300));
        for v in [0.1, 1.0 / 3.0, -2.5e-17] {
            assert_eq!(cell(v, true).parse::<f64>().unwrap(), v);
        }
    }
}

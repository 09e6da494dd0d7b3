//! Crash-safe file replacement: write a temporary file in the same directory, flush it
//! to disk, then rename it over the target (atomic on POSIX file systems).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::OutputError;
use super::hook::{Hooked, WriteHook};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp-{}-{n}", std::process::id()))
}

/// Writes `path` through `fill`: the bytes go to a temporary file in the same
/// directory, which is synced and renamed over `path` only when `fill` succeeds. On an
/// error the temporary file is removed and `path` is left as it was.
pub fn write_atomic(
    path: impl AsRef<Path>,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    write_atomic_hooked(path, &WriteHook::none(), fill)
}

/// [`write_atomic`] with every write to the file admitted first by `hook`; a write the
/// hook fails (or that the file system fails) is reported with `path`, the file being
/// produced, and leaves `path` as it was.
pub fn write_atomic_hooked(
    path: impl AsRef<Path>,
    hook: &WriteHook,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let tmp = temp_name(path);
    let result = (|| {
        let file = File::create(&tmp).map_err(OutputError::io(path))?;
        let mut w = BufWriter::new(Hooked {
            inner: file,
            path,
            hook,
        });
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| OutputError::Io {
            path: path.to_path_buf(),
            source: e.into_error(),
        })?;
        file.inner.sync_all().map_err(OutputError::io(path))?;
        std::fs::rename(&tmp, path).map_err(OutputError::io(path))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("sluice-io-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.txt");
        write_atomic(&path, |w| {
            w.write_all(b"old").map_err(OutputError::io(Path::new("a")))
        })
        .unwrap();
        let err = write_atomic(&path, |w| {
            w.write_all(b"half")
                .map_err(OutputError::io(Path::new("a")))?;
            Err(OutputError::Name("boom".into()))
        });
        assert!(err.is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left.len(), 1, "temporary file left behind: {left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

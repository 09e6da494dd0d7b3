//! Temporary files a killed run left behind. Every file of a run is written to
//! `.NAME.tmp-PID-N` beside its target and renamed over it
//! ([`sluice_io::output::write_atomic`]); a run killed between the two leaves the
//! temporary file, which no later write reuses (the name carries the process id).

use std::path::{Path, PathBuf};

/// Whether `name` is a temporary name of the atomic writer: `.` + target +
/// `.tmp-` + process id + `-` + counter.
fn is_temporary(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    let Some((_, tail)) = rest.rsplit_once(".tmp-") else {
        return false;
    };
    let mut parts = tail.split('-');
    let digits =
        |p: Option<&str>| p.is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_none()
}

/// Removes the temporary files of killed runs in `dir` and its sub-directories (the
/// checkpoint directory); returns the files removed. Files that cannot be removed are
/// left (the run goes on: they hold nothing it reads).
pub(crate) fn remove_leftovers(dir: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return removed;
    };
    for e in entries.flatten() {
        let path = e.path();
        let Ok(kind) = e.file_type() else { continue };
        if kind.is_dir() {
            removed.extend(remove_leftovers(&path));
        } else if kind.is_file()
            && e.file_name().to_str().is_some_and(is_temporary)
            && std::fs::remove_file(&path).is_ok()
        {
            removed.push(path);
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_atomic_writers_names_are_temporary() {
        assert!(is_temporary(".flow.ckpt.tmp-4242-0"));
        assert!(is_temporary(".fields.pvd.tmp-17-123"));
        for name in [
            "flow.ckpt",
            "fields_0003.vtr",
            ".flow.ckpt.tmp-42",
            ".flow.ckpt.tmp-a-1",
            "flow.ckpt.tmp-1-2",
            ".x.tmp-1-2-3",
        ] {
            assert!(!is_temporary(name), "{name}");
        }
    }

    #[test]
    fn leftovers_are_removed_and_other_files_kept() {
        let dir = std::env::temp_dir().join(format!("sluice-leftovers-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("checkpoint")).unwrap();
        for f in [
            "fields.pvd",
            ".fields.pvd.tmp-9-1",
            "checkpoint/.flow.ckpt.tmp-9-2",
        ] {
            std::fs::write(dir.join(f), "x").unwrap();
        }
        let removed = remove_leftovers(&dir);
        assert_eq!(removed.len(), 2, "{removed:?}");
        assert!(dir.join("fields.pvd").exists());
        assert!(!dir.join("checkpoint/.flow.ckpt.tmp-9-2").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

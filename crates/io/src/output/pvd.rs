//! ParaView `.pvd` collections: the list of a run's files with their times.

use std::path::{Path, PathBuf};

use super::{OutputError, WriteHook, write_atomic_hooked};

/// A `.pvd` collection, rewritten atomically after each added file.
#[derive(Clone, Debug)]
pub struct PvdCollection {
    path: PathBuf,
    entries: Vec<(f64, String)>,
    hook: WriteHook,
}

impl PvdCollection {
    /// An empty collection to be written at `path` (nothing is written yet).
    pub fn new(path: impl Into<PathBuf>) -> PvdCollection {
        PvdCollection {
            path: path.into(),
            entries: Vec::new(),
            hook: WriteHook::none(),
        }
    }

    /// Re-opens the collection at `path` after a restart, keeping entries with a time
    /// up to `until` (s) and dropping later ones; an absent file gives an empty
    /// collection.
    pub fn reopen(path: impl Into<PathBuf>, until: f64) -> Result<PvdCollection, OutputError> {
        let path = path.into();
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(PvdCollection::new(path));
            }
            Err(source) => return Err(OutputError::Io { path, source }),
        };
        let entries = parse_entries(&text)
            .into_iter()
            .filter(|e| e.0 <= until)
            .collect();
        Ok(PvdCollection {
            path,
            entries,
            hook: WriteHook::none(),
        })
    }

    /// Every later write of the collection is admitted first by `hook`.
    pub fn set_hook(&mut self, hook: WriteHook) {
        self.hook = hook;
    }

    /// Where the collection is written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `(time [s], file name relative to the .pvd)` in the order added.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Adds `file` (relative to the `.pvd`'s directory) at `time` (s) and rewrites the
    /// collection atomically; when the rewrite fails the entry is dropped again, so the
    /// collection stays the one on disk.
    pub fn add(&mut self, time: f64, file: impl Into<String>) -> Result<(), OutputError> {
        self.entries.push((time, file.into()));
        let written = self.write();
        if written.is_err() {
            self.entries.pop();
        }
        written
    }

    /// Writes the collection (atomically).
    pub fn write(&self) -> Result<(), OutputError> {
        let path = self.path.clone();
        write_atomic_hooked(&self.path, &self.hook, |w| {
            let io = OutputError::io(&path);
            let mut s = String::from(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
            );
            for (t, f) in &self.entries {
                s.push_str(&format!(
                    "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                    escape(f)
                ));
            }
            s.push_str("  </Collection>\n</VTKFile>\n");
            w.write_all(s.as_bytes()).map_err(io)
        })
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

fn attribute(tag: &str, name: &str) -> Option<String> {
    let key = format!("{name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')? + start;
    Some(unescape(&tag[start..end]))
}

/// `(timestep, file)` of every `<DataSet …/>` in a `.pvd` text.
pub(crate) fn parse_entries(text: &str) -> Vec<(f64, String)> {
    text.split("<DataSet")
        .skip(1)
        .filter_map(|rest| {
            let tag = &rest[..rest.find('>')?];
            let t = attribute(tag, "timestep")?.parse().ok()?;
            Some((t, attribute(tag, "file")?))
        })
        .collect()
}

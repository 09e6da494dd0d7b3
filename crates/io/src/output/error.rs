//! Errors of the output writers.

use std::path::PathBuf;

/// Why output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be created, written, renamed or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An array has the wrong length for the grid or the particle count.
    #[error("array '{name}' has {found} entries; expected {expected} ({what})")]
    Length {
        /// Array (field) name.
        name: String,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        found: usize,
        /// What the length should match.
        what: &'static str,
    },
    /// Two arrays share a name, or a name is empty.
    #[error("array name '{0}' is empty or used twice; expected unique non-empty names")]
    Name(String),
    /// vtkio could not encode the data.
    #[error("{}: VTK encoding failed: {message}", path.display())]
    Vtk {
        /// The file.
        path: PathBuf,
        /// vtkio's message.
        message: String,
    },
    /// A CSV file exists with another header, or a row has the wrong width.
    #[error("{}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl OutputError {
    pub(crate) fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
        move |source| OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

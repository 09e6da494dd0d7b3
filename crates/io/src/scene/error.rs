//! The error of loading a scene: every problem found, each with its key path and the
//! line:column of that key in the file.

use std::fmt;
use std::path::PathBuf;

/// One problem in a scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Key path of the offending value, e.g. `fluids.liquid.density` or
    /// `particles[0].diameter` (`.` when the problem concerns the whole file).
    pub path: String,
    /// Line of the key in the file, from 1 (0 when unknown, e.g. a scene built in code).
    pub line: usize,
    /// Column of the key in the file, from 1 (0 when unknown).
    pub column: usize,
    /// What is wrong: the offending value and what was expected.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}: {}: {}",
                self.line, self.column, self.path, self.message
            )
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// Why a scene could not be loaded.
///
/// `Display` writes one problem per line, each as `origin:line:col: key.path: message`.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("{}: cannot read the scene file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file was read but is not a valid scene: a syntax error, an unknown key, a
    /// wrong type, or one or more impossible physical values.
    #[error("{}", format_problems(origin, problems))]
    Invalid {
        /// Name of the source (usually the file path) used in messages.
        origin: String,
        /// Every problem found, in file order where known.
        problems: Vec<Problem>,
    },
    /// A packed-bed file the scene names cannot be read, or holds particles the scene
    /// cannot start from (outside the domain, overlapping); the bed's file and line are
    /// in `source`.
    #[error("{key}: {source}")]
    PackedBed {
        /// Key path of the file, e.g. `particles[0].file`.
        key: String,
        /// What is wrong, with the bed's file and line.
        source: super::PackedError,
    },
}

impl SceneError {
    /// The problems of an invalid scene (empty for an I/O error or a packed bed's).
    pub fn problems(&self) -> &[Problem] {
        match self {
            SceneError::Io { .. } | SceneError::PackedBed { .. } => &[],
            SceneError::Invalid { problems, .. } => problems,
        }
    }
}

fn format_problems(origin: &str, problems: &[Problem]) -> String {
    let mut s = String::new();
    for (n, p) in problems.iter().enumerate() {
        if n > 0 {
            s.push('\n');
        }
        s.push_str(origin);
        s.push(':');
        s.push_str(&p.to_string());
    }
    s
}

//! A registered case: its name, whether it is in the quick subset, and the function that
//! runs it in a [`Mode`] and returns its [`Outcome`].

use crate::{Chart, Metric};
use serde::Serialize;

/// Whether the run is the CI subset or the full release set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The subset that fits in CI (minutes on 2 cores).
    Quick,
    /// Everything, at every resolution.
    Full,
}

/// What a case returns.
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    /// The figures.
    pub metrics: Vec<Metric>,
    /// Charts for the report.
    pub charts: Vec<Chart>,
}

/// A registered case.
pub struct Case {
    /// Name, `group/case`, e.g. `mesh/laplacian-order`.
    pub name: &'static str,
    /// One line on what the case shows.
    pub description: &'static str,
    /// Whether the case belongs to the `--quick` subset.
    pub quick: bool,
    /// Runs the case. An `Err` is a case that could not run (it fails the report).
    pub run: fn(Mode) -> Result<Outcome, String>,
}

//! Errors of the mesh crate.

/// What went wrong building a grid, a boundary or a field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// A grid with a zero cell count or a non-positive spacing.
    #[error("invalid grid: {0}")]
    InvalidGrid(String),
    /// A patch outside its side, overlapping patches, unmatched periodic sides.
    #[error("invalid boundary: {0}")]
    InvalidBoundary(String),
}

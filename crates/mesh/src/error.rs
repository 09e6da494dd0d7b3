//! Errors of the mesh crate.

/// What went wrong building a grid, a boundary or a field, or combining fields.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// A grid with a zero cell count or a non-positive spacing.
    #[error("invalid grid: {0}")]
    InvalidGrid(String),
    /// A patch outside its side, overlapping patches, unmatched periodic sides.
    #[error("invalid boundary: {0}")]
    InvalidBoundary(String),
    /// Fields, boundaries or buffers built for different grids or of different lengths.
    #[error("mismatch: {0}")]
    Mismatch(String),
    /// A sphere with a non-finite centre or a negative or non-finite radius.
    #[error("invalid sphere: {0}")]
    InvalidSphere(String),
}

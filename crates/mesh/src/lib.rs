//! # sluice-mesh
//!
//! The uniform Cartesian staggered (MAC) grid of sluice: cell-centred and face-normal
//! fields whose location is part of their type, boundary patches with one ghost-fill
//! routine for every field and side, finite-volume operators, interpolation, and exact
//! sphere–cell overlap volumes for the void fraction of Li & Li (2017), equation (6).
//!
//! ```
//! use sluice_mesh::{Axis, Grid};
//! let grid = Grid::from_extent([0.0; 3], [0.2, 0.01, 0.3], [40, 1, 60]).unwrap();
//! assert_eq!(grid.cell_count(), 2400);
//! assert!(!grid.is_active(Axis::Y)); // a 2-D scene: y is flat
//! ```

mod error;
mod grid;
mod patch;

pub use error::MeshError;
pub use grid::{Axis, Grid, Side};
pub use patch::{Boundaries, Patch, PatchKind, TimeFunction};

/// The real number type of sluice: every quantity is SI in `f64`.
pub type Real = f64;
/// A 3-vector (m, m/s, N, …).
pub type Vec3 = nalgebra::Vector3<Real>;

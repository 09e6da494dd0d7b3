//! # sluice-mesh
//!
//! The uniform Cartesian staggered (MAC) grid of sluice: cell-centred and face-normal
//! fields whose location is part of their type, boundary patches with one ghost-fill
//! routine for every field and side, finite-volume operators, interpolation, and exact
//! sphere–cell overlap volumes for the void fraction of Li & Li (2017), equation (6).
//!
//! Layers, each a module with one job: [`Grid`] (geometry, indices; a flat `ny = 1` axis
//! makes a 2-D scene from the 3-D code) → [`Field`] (located storage with ghosts) →
//! [`Boundaries`] + [`fill_ghosts`] (boundary conditions) → operators ([`laplacian`],
//! [`divergence`], [`face_gradient`], …) and interpolation ([`interpolate`]) →
//! [`Grid::sphere_overlaps`] / [`SolidVolume`] (particles to cells).
//!
//! ```
//! use sluice_mesh::{
//!     fill_ghosts, laplacian_const, pressure_bc, Axis, Boundaries, CellField, Grid,
//! };
//! // A 2-D scene: 40 × 1 × 60 cells, y flat.
//! let grid = Grid::from_extent([0.0; 3], [0.2, 0.01, 0.3], [40, 1, 60]).unwrap();
//! assert_eq!(grid.cell_count(), 2400);
//! assert!(!grid.is_active(Axis::Y));
//!
//! // A hydrostatic pressure, walls all round (zero normal gradient of p is not
//! // consistent with it at the bottom, but the Laplacian of a linear field is zero).
//! let mut p = CellField::from_fn(&grid, |x| 1000.0 * 9.81 * (0.3 - x.z));
//! let walls = Boundaries::walls(&grid);
//! fill_ghosts(&mut p, &walls, 0.0, pressure_bc).unwrap();
//! let mut lap = CellField::zeros(&grid);
//! laplacian_const(&p, 1.0, &mut lap).unwrap();
//! assert!(lap.get(20, 0, 30).abs() < 1e-6);
//!
//! // Volume of a 2 mm bead inside the cell that holds it.
//! let mut inside = 0.0;
//! grid.sphere_overlaps([0.1, 0.005, 0.1].into(), 0.001, |_, v| inside += v).unwrap();
//! assert!((inside - 4.0 / 3.0 * std::f64::consts::PI * 1e-9).abs() < 1e-20);
//! ```

mod error;
mod field;
mod ghost;
mod grid;
mod interp;
mod ops;
mod overlap;
pub mod par;
mod patch;

pub use error::MeshError;
pub use field::{
    AxisVisitor, Cell, CellField, CellVectorField, FaceField, FaceLocation, FaceVelocity, Field,
    GHOST, Location, StaggeredVector, XFace, YFace, ZFace,
};
pub use ghost::{
    Bc, fill_ghosts, fill_ghosts_at, fill_velocity_ghosts, liquid_fraction_bc, normal_velocity_bc,
    pressure_bc, tangential_velocity_bc, velocity_bc, zero_gradient_bc,
};
pub use grid::{Axis, Grid, Side};
pub use interp::{
    interpolate, interpolate_cell_vector, interpolate_velocity, par_interpolate,
    par_interpolate_velocity,
};
pub use ops::{
    cell_to_face, cell_to_face_axis, cell_to_face_harmonic, divergence, face_gradient,
    face_gradient_axis, face_to_cell, face_to_cell_axis, laplacian, laplacian_const,
};
pub use overlap::{OverlapScratch, SolidVolume, sphere_box_volume};
pub use patch::{Boundaries, Patch, PatchKind, TimeFunction};

/// The real number type of sluice: every quantity is SI in `f64`.
pub type Real = f64;
/// A 3-vector (m, m/s, N, …).
pub type Vec3 = nalgebra::Vector3<Real>;

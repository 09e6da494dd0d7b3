//! Why a coupling step could not be taken.

use sluice_mesh::MeshError;

use crate::void_fraction::VoidFractionError;

/// A coupling error: a refused setting, a particle the void fraction cannot place, or a
/// field on the wrong grid. Each message names the key or the particle and the value.
#[derive(Debug, thiserror::Error)]
pub enum CouplingError {
    /// A setting outside its range.
    #[error("{name} = {value}; expected {expected}")]
    InvalidParameter {
        /// The setting's name (the scene key under `coupling`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// The void fraction or the exchange failed (a particle outside the domain, a
    /// domain too full for the floor ε_min).
    #[error(transparent)]
    VoidFraction(#[from] VoidFractionError),
    /// The floor ε_min moved more of the particles' volume than the tolerance allows
    /// ([`crate::UnresolvedCoupler::with_floor_tolerance`]).
    #[error(
        "the void fraction's floor moved {moved:.3e} m³ of the particles' {solid:.3e} m³ \
         ({:.2} %, {cells} cells at the floor) to neighbouring cells, above the tolerance of \
         {:.2} % (coupling.max_floor_moved_fraction): the cells are too small for the \
         particles; use the smoothed void fraction or larger cells",
        100.0 * moved / solid,
        100.0 * tolerance
    )]
    FloorOverflow {
        /// The solid volume moved (m³).
        moved: f64,
        /// The particles' volume in the domain (m³).
        solid: f64,
        /// The largest share allowed.
        tolerance: f64,
        /// Cells at the floor.
        cells: usize,
    },
    /// A field operation failed (a field on another grid).
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

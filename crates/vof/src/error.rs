//! Errors of the flow solver: typed, with the data needed to diagnose them; nothing in
//! the solver panics on bad numbers.

use sluice_mesh::MeshError;

/// A pressure solve that failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// CG reached its iteration limit.
    #[error(
        "pressure solve did not converge: relative residual {residual:.3e} after {iterations} iterations"
    )]
    NoConvergence {
        /// Iterations done (the limit).
        iterations: usize,
        /// Final relative residual `‖b − Ap‖/‖b‖`.
        residual: f64,
        /// Relative residual before each iteration, the initial one first.
        history: Vec<f64>,
    },
    /// CG met a direction of non-positive curvature: the operator or the preconditioner
    /// is not positive definite (a negative or non-finite coefficient).
    #[error("pressure solve: the {what} is not positive definite")]
    NotPositiveDefinite {
        /// `"operator"` or `"preconditioner"`.
        what: &'static str,
    },
    /// The sparse matrix could not be built.
    #[error("pressure matrix assembly: {0}")]
    Assembly(String),
    /// Fields or boundaries of mismatched grids.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// A flow step that failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// The pressure solve failed.
    #[error("step {step}: {source}")]
    Pressure {
        /// The step number (0 = the first step of the model).
        step: u64,
        /// What the solver reported.
        source: SolveError,
    },
    /// A non-finite value appeared.
    #[error("step {step}: non-finite value {value} in {field} at sample {sample:?}")]
    NonFinite {
        /// The field, e.g. `"velocity.x"` or `"pressure"`.
        field: &'static str,
        /// The sample index `(i, j, k)` (cell, or face for a velocity component).
        sample: [isize; 3],
        /// The step number.
        step: u64,
        /// The value found.
        value: f64,
    },
    /// In a domain sealed by walls and periodic sides, the void fraction's volume
    /// changed over the step: the mixture is incompressible, so the change is a volume
    /// source that the pressure solve cannot satisfy (a particle leaving the fluid's
    /// grid, a void fraction that does not conserve the particles' volume).
    #[error(
        "step {step}: the void fraction's volume changed by {change:.3e} m³ ({relative:.3e} of the particles' {solid:.3e} m³) in a domain sealed by walls; expected a change under {max:e} of it",
        max = crate::MAX_VOLUME_SOURCE
    )]
    VolumeSource {
        /// The step number.
        step: u64,
        /// Σ (εⁿ⁺¹ − εⁿ) V (m³).
        change: f64,
        /// Σ (1 − εⁿ⁺¹) V (m³).
        solid: f64,
        /// `|change| / solid`.
        relative: f64,
    },
    /// An input that cannot be used (a non-positive time step, a wrong grid, …).
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// Fields or boundaries of mismatched grids.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

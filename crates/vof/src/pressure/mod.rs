//! The pressure Poisson equation of the projection and its solvers.
//!
//! Solves `∇·(β ∇p) = f` on the interior cells, `β` on faces (for the projection
//! `β = ε_f/ρ_f`, m³ kg⁻¹, with `f = (∇·(ε u*) − S)/Δt`, s⁻²), boundary conditions from
//! the mesh's patches: walls and inlets zero normal gradient, pressure outlets Dirichlet,
//! periodic sides coupled. The operator `A = −∇·(β∇·)` ([`PoissonOperator`], a
//! matrix-free stencil and a faer [`LinOp`](faer::matrix_free::LinOp); [`PoissonMatrix`]
//! is the same operator assembled as a faer sparse matrix) is symmetric positive
//! definite with a Dirichlet face, semi-definite with the constants as null space in a
//! closed domain. A closed domain gets its pressure reference by projection: the
//! right-hand side loses its mean (its component outside the range of `A`) and the
//! returned pressure has zero mean.
//!
//! [`PcgSolver`] runs faer's conjugate gradients
//! ([`faer::matrix_free::conjugate_gradient`], `InitialGuessStatus::MaybeNonZero`,
//! warm-started from the pressure passed in) with a [`Preconditioner`]: [`Jacobi`] or a
//! geometric [`Multigrid`] V-cycle. Parameters in [`SolveParams`], outcome in
//! [`SolveInfo`] or a [`SolveError`] with the residual history. Work vectors are
//! allocated at construction; a solve allocates nothing unless it fails.

mod assemble;
mod cg;
mod jacobi;
mod multigrid;
mod operator;
mod rows;
mod stencil;

pub use assemble::PoissonMatrix;
pub use cg::{PcgSolver, Preconditioner};
pub use jacobi::Jacobi;
pub use multigrid::{MAX_DENSE_COARSE, Multigrid};
pub use operator::PoissonOperator;

use sluice_mesh::{Boundaries, CellField, Side, StaggeredVector};

use crate::SolveError;

/// Which preconditioner a [`PcgSolver`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PreconditionerKind {
    /// Inverse diagonal ([`Jacobi`]).
    Jacobi,
    /// One geometric multigrid V-cycle ([`Multigrid`]).
    #[default]
    Multigrid,
}

impl PreconditionerKind {
    /// Name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            PreconditionerKind::Jacobi => "jacobi",
            PreconditionerKind::Multigrid => "multigrid",
        }
    }
}

/// Parameters of the pressure solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveParams {
    /// Converged when `‖b − A p‖₂ ≤ rel_tolerance ‖b‖₂` (b the right-hand side of the
    /// linear system, mean removed in a closed domain).
    pub rel_tolerance: f64,
    /// Converged also when `‖b − A p‖₂ ≤ abs_tolerance` (units of the right-hand side,
    /// s⁻², in the 2-norm over cells); 0 disables it.
    pub abs_tolerance: f64,
    /// Iteration limit; reaching it is a [`SolveError::NoConvergence`].
    pub max_iters: usize,
    /// The preconditioner.
    pub preconditioner: PreconditionerKind,
    /// Multigrid smoothing sweeps before and after each coarse correction.
    pub smoothing_sweeps: usize,
}

impl Default for SolveParams {
    fn default() -> Self {
        SolveParams {
            rel_tolerance: 1e-8,
            abs_tolerance: 0.0,
            max_iters: 1000,
            preconditioner: PreconditionerKind::Multigrid,
            smoothing_sweeps: 2,
        }
    }
}

/// What a converged pressure solve did.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SolveInfo {
    /// CG iterations.
    pub iterations: usize,
    /// Final `‖b − A p‖₂ / ‖b‖₂` (0 for a zero right-hand side).
    pub residual: f64,
    /// Initial relative residual of the warm start, `‖b − A p₀‖₂ / ‖b‖₂`.
    pub initial_residual: f64,
    /// Wall time of the solve (s): for the benchmarks' share of time in the pressure
    /// equation, never for a decision of the solver.
    pub seconds: f64,
    /// In a closed domain, the share of the right-hand side removed as its mean,
    /// `|Σ b| / Σ |b|`: round-off when no volume source acts, up to O(1) when the
    /// right-hand side itself is round-off (a fluid at rest); 0 with an open boundary.
    /// [`crate::FlowModel`] refuses the source this would hide, a void fraction whose
    /// volume changes in a sealed domain ([`crate::MAX_VOLUME_SOURCE`]).
    pub incompatibility: f64,
}

/// A method for the pressure equation `∇·(β∇p) = f`.
pub trait PressureSolver: Send + std::fmt::Debug {
    /// Refreshes the coefficients `β` (face field) and boundary kinds at time `t`.
    fn refresh(
        &mut self,
        beta: &StaggeredVector,
        boundaries: &Boundaries,
        t: f64,
    ) -> Result<(), SolveError>;

    /// Sets the pressure of each Dirichlet boundary face (Pa) from `pressure(side,
    /// [t_a, t_b])`, the coefficients unchanged
    /// ([`PoissonOperator::set_boundary_pressure`]); [`PressureSolver::refresh`] resets
    /// them to the patches' pressures.
    fn set_boundary_pressure(&mut self, pressure: &dyn Fn(Side, [usize; 2]) -> f64);

    /// Solves `∇·(β∇p) = rhs` for the interior of `p`, starting from the interior of `p`
    /// (warm start); ghosts of `p` are not touched.
    fn solve(&mut self, rhs: &CellField, p: &mut CellField) -> Result<SolveInfo, SolveError>;

    /// The operator being solved.
    fn operator(&self) -> &PoissonOperator;
}

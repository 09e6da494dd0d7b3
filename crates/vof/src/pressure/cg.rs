//! Preconditioned conjugate gradients through faer's matrix-free Krylov solver.
//!
//! [`faer::matrix_free::conjugate_gradient`] with the stencil [`PoissonOperator`] as the
//! matrix and a [`Preconditioner`] (Jacobi or multigrid). faer's `InitialGuessStatus::Zero`
//! leaves the residual uninitialised in 0.24.4, so the solver always passes
//! `MaybeNonZero` with the warm start (the last pressure). The residual history is
//! recorded by the preconditioner wrapper, which sees every residual CG forms: the
//! preconditioner is applied to `r₀` and then to each `r_k` that has not converged.
//! In a closed domain the wrapper also removes the mean of `M⁻¹ r` (the operator's null
//! space), which keeps CG from false breakdowns near round-off. Each solve first scales
//! `b` and the warm start by a power of two ([`binary_scale`]): exact, and it keeps faer's
//! residual norm out of subnormal arithmetic.

use std::sync::Mutex;

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::conjugate_gradient::{
    CgError, CgParams, conjugate_gradient, conjugate_gradient_scratch,
};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::{Mat, MatMut, MatRef, Par};
use sluice_mesh::{Boundaries, CellField, Side, StaggeredVector};

use super::operator::{column, column_mut};
use super::{
    Jacobi, Multigrid, PoissonOperator, PreconditionerKind, PressureSolver, SolveInfo, SolveParams,
};
use crate::SolveError;

/// A preconditioner of the pressure operator: one type for every kind.
#[derive(Debug)]
pub enum Preconditioner {
    /// Inverse diagonal.
    Jacobi(Jacobi),
    /// Geometric multigrid V-cycle.
    Multigrid(Multigrid),
}

impl Preconditioner {
    /// A preconditioner of `kind` for `op`.
    pub fn new(kind: PreconditionerKind, op: &PoissonOperator, sweeps: usize) -> Preconditioner {
        match kind {
            PreconditionerKind::Jacobi => Preconditioner::Jacobi(Jacobi::new(op.diagonal())),
            PreconditionerKind::Multigrid => Preconditioner::Multigrid(Multigrid::new(op, sweeps)),
        }
    }

    /// Refreshes it from the coefficients of `op`.
    pub fn refresh(&mut self, op: &PoissonOperator) {
        match self {
            Preconditioner::Jacobi(j) => j.refresh(op.diagonal()),
            Preconditioner::Multigrid(m) => m.refresh(op),
        }
    }

    /// `z = M⁻¹ r`.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        match self {
            Preconditioner::Jacobi(j) => j.apply(r, z),
            Preconditioner::Multigrid(m) => m.apply(r, z),
        }
    }
}

/// The preconditioner as seen by faer, recording the norm of every residual it gets.
///
/// In a closed domain (`closed`) the operator is singular with the constants as null
/// space; the preconditioned residual is projected onto zero mean, so that round-off
/// in a nearly converged residual cannot grow a constant component
/// in the search direction (whose curvature `pᵀAp` is then round-off, and may come out
/// non-positive: a false breakdown).
#[derive(Debug)]
struct Recording<'a> {
    inner: &'a Preconditioner,
    n: usize,
    history: &'a Mutex<Vec<f64>>,
    closed: bool,
}

/// Subtracts the mean of `v`.
fn remove_mean(v: &mut [f64]) {
    if v.is_empty() {
        return;
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter_mut().for_each(|x| *x -= mean);
}

impl LinOp<f64> for Recording<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.n
    }
    fn ncols(&self) -> usize {
        self.n
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        let r = column(rhs);
        let norm = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut h = self.history.lock().unwrap_or_else(|e| e.into_inner());
        if h.len() < h.capacity() {
            h.push(norm);
        }
        drop(h);
        let z = column_mut(out);
        self.inner.apply(r, z);
        if self.closed {
            // r has zero mean up to round-off (the range of A); z loses its mean so the
            // search directions stay in the range (no allocation).
            remove_mean(z);
        }
    }
    fn conj_apply(
        &self,
        out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        stack: &mut MemStack,
    ) {
        self.apply(out, rhs, par, stack);
    }
}

impl Precond<f64> for Recording<'_> {}

/// The binary exponent that [`binary_scale`] brings the largest component to.
const SCALED_EXPONENT: i32 = 300;

/// A power of two `s` that brings the largest `|b_i|` or `|x_i|` to `[2^300, 2^301)` (1
/// when both vectors are zero).
///
/// faer's `norm_l2` (0.24) sums `(x·2^-511)²` beside `x²` to guard against overflow, and
/// for every component `|x| < 1` that product is subnormal: on x86 each such operation
/// takes a microcode assist. The residual norm CG checks each iteration then cost as
/// much as the multigrid smoothing (13 % of a 2-D dam-break run). Scaling `b` and the
/// warm start `x` by `s` scales every CG iterate by `s` exactly (a power of two, far
/// from overflow: the squares of 2^300 √n stay below `f64::MAX`), so the solution is the
/// same to the bit, and components down to 2^-300 of the largest stay out of the
/// subnormal range whatever the units of `b`.
fn binary_scale(b: &[f64], x: &[f64]) -> f64 {
    let largest = b.iter().chain(x).fold(0.0f64, |m, v| m.max(v.abs()));
    if !(largest.is_finite() && largest > 0.0) {
        return 1.0;
    }
    let exponent = largest.log2().floor() as i32;
    2f64.powi((SCALED_EXPONENT - exponent).clamp(-1000, 1000))
}

/// Conjugate gradients on the pressure operator with a Jacobi or multigrid preconditioner.
pub struct PcgSolver {
    op: PoissonOperator,
    precond: Preconditioner,
    params: SolveParams,
    x: Mat<f64>,
    b: Mat<f64>,
    scratch: MemBuffer,
    history: Mutex<Vec<f64>>,
}

impl PcgSolver {
    /// A solver for `op` (its current coefficients) with `params`.
    pub fn new(op: PoissonOperator, params: SolveParams) -> PcgSolver {
        let n = op.len();
        let precond = Preconditioner::new(params.preconditioner, &op, params.smoothing_sweeps);
        let history = Mutex::new(Vec::with_capacity(params.max_iters + 2));
        let req = {
            let rec = Recording {
                inner: &precond,
                n,
                history: &history,
                closed: false,
            };
            conjugate_gradient_scratch(rec, &op, 1, Par::Seq)
        };
        PcgSolver {
            op,
            precond,
            params,
            x: Mat::zeros(n, 1),
            b: Mat::zeros(n, 1),
            scratch: MemBuffer::new(req),
            history,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &SolveParams {
        &self.params
    }

    /// The preconditioner.
    pub fn preconditioner(&self) -> &Preconditioner {
        &self.precond
    }

    /// Solves `A x = b` for vectors in cell order, `x` in/out (warm start). `b` is used
    /// as given (no mean removal).
    pub fn solve_system(&mut self, b: &[f64], x: &mut [f64]) -> Result<SolveInfo, SolveError> {
        column_mut(self.b.as_mut()).copy_from_slice(b);
        column_mut(self.x.as_mut()).copy_from_slice(x);
        let info = self.run()?;
        x.copy_from_slice(column(self.x.as_ref()));
        Ok(info)
    }

    fn run(&mut self) -> Result<SolveInfo, SolveError> {
        let start = std::time::Instant::now();
        let binary = binary_scale(column(self.b.as_ref()), column(self.x.as_ref()));
        column_mut(self.b.as_mut())
            .iter_mut()
            .for_each(|v| *v *= binary);
        column_mut(self.x.as_mut())
            .iter_mut()
            .for_each(|v| *v *= binary);
        let b_norm = self.b.norm_l2();
        let mut h = self.history.lock().unwrap_or_else(|e| e.into_inner());
        h.clear();
        drop(h);
        let params = CgParams {
            initial_guess: InitialGuessStatus::MaybeNonZero,
            rel_tolerance: self.params.rel_tolerance,
            abs_tolerance: self.params.abs_tolerance * binary,
            max_iters: self.params.max_iters,
            ..Default::default()
        };
        let rec = Recording {
            inner: &self.precond,
            n: self.op.len(),
            history: &self.history,
            closed: self.op.is_closed(),
        };
        let result = conjugate_gradient(
            self.x.as_mut(),
            rec,
            &self.op,
            self.b.as_ref(),
            params,
            |_| {},
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
        let unscale = 1.0 / binary;
        column_mut(self.x.as_mut())
            .iter_mut()
            .for_each(|v| *v *= unscale);
        let scale = if b_norm > 0.0 { 1.0 / b_norm } else { 0.0 };
        let history = self.history.lock().unwrap_or_else(|e| e.into_inner());
        let initial_residual = history.first().map_or(0.0, |r| r * scale);
        match result {
            Ok(info) => Ok(SolveInfo {
                iterations: info.iter_count,
                residual: info.rel_residual,
                initial_residual,
                seconds: start.elapsed().as_secs_f64(),
                incompatibility: 0.0,
            }),
            Err(CgError::NoConvergence { rel_residual, .. }) => Err(SolveError::NoConvergence {
                iterations: self.params.max_iters,
                residual: rel_residual,
                history: history.iter().map(|r| r * scale).collect(),
            }),
            Err(CgError::NonPositiveDefiniteOperator) => {
                Err(SolveError::NotPositiveDefinite { what: "operator" })
            }
            Err(CgError::NonPositiveDefinitePreconditioner) => {
                Err(SolveError::NotPositiveDefinite {
                    what: "preconditioner",
                })
            }
        }
    }
}

impl std::fmt::Debug for PcgSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PcgSolver")
            .field("cells", &self.op.len())
            .field("params", &self.params)
            .field("preconditioner", &self.precond)
            .finish_non_exhaustive()
    }
}

impl PressureSolver for PcgSolver {
    fn refresh(
        &mut self,
        beta: &StaggeredVector,
        boundaries: &Boundaries,
        t: f64,
    ) -> Result<(), SolveError> {
        self.op.refresh(beta, boundaries, t)?;
        self.precond.refresh(&self.op);
        Ok(())
    }

    fn set_boundary_pressure(&mut self, pressure: &dyn Fn(Side, [usize; 2]) -> f64) {
        self.op.set_boundary_pressure(pressure);
    }

    fn solve(&mut self, rhs: &CellField, p: &mut CellField) -> Result<SolveInfo, SolveError> {
        rhs.check_same_grid(self.op.grid())?;
        p.check_same_grid(self.op.grid())?;
        let mut incompatibility = 0.0;
        {
            let b = column_mut(self.b.as_mut());
            let x = column_mut(self.x.as_mut());
            let dir = self.op.dirichlet_rhs();
            let mut c = 0;
            rhs.for_each_interior(|_, v| {
                b[c] = dir[c] - v;
                c += 1;
            });
            let mut c = 0;
            p.for_each_interior(|_, v| {
                x[c] = v;
                c += 1;
            });
            if self.op.is_closed() {
                let sum = b.iter().sum::<f64>();
                let size = b.iter().map(|v| v.abs()).sum::<f64>();
                incompatibility = if size > 0.0 { sum.abs() / size } else { 0.0 };
                let mean = sum / b.len() as f64;
                b.iter_mut().for_each(|v| *v -= mean);
            }
        }
        let mut info = self.run()?;
        info.incompatibility = incompatibility;
        let x = column_mut(self.x.as_mut());
        if self.op.is_closed() {
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            x.iter_mut().for_each(|v| *v -= mean);
        }
        let x: &[f64] = x;
        let n = self.op.grid().cells()[0];
        p.par_for_each_interior_mut(|[i, j, k], v| {
            let g = self.op.grid();
            *v = x[i as usize + n * (j as usize + g.cells()[1] * k as usize)];
        });
        Ok(info)
    }

    fn operator(&self) -> &PoissonOperator {
        &self.op
    }
}

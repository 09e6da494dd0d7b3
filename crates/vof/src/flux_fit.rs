//! Fitting the volume flux of the interface transport to the void fraction of the step.
//!
//! The two-phase step transports γ with the flux `φ = ε_f^n u^n` of the last projection,
//! which satisfies `∇·φ = −(ε^n − ε^{n−1})/Δt_n`, the previous step's continuity. With
//! moving particles the step's own pair needs `∇·φ = −(ε^{n+1} − ε^n)/Δt`: transported
//! with the old flux, a cell full of liquid leaves γ = 1 (by the second difference of ε
//! in time), and dividing by another ε than the flux's breaks the conservation of
//! `Σ εγV`. [`FluxFit`] adds the potential correction `∇ψ`, `∇²ψ = −(ε^{n+1} − ε^n)/Δt −
//! ∇·φ` (zero normal gradient at walls and inlets, ψ fixed at outlets), on the faces the
//! projection solves, so that both hold to the solver's tolerance: γ = 1 stays 1 and the
//! liquid volume is conserved. The correction is the residual of one step's change of
//! ∂ε/∂t, small beside φ, and costs one constant-coefficient Poisson solve by the
//! scene's pressure solver settings; scenes without particles never build it.

use sluice_mesh::{
    Boundaries, CellField, PatchKind, Side, StaggeredVector, divergence, face_gradient,
    fill_ghosts, pressure_bc,
};

use crate::projection::unknown_faces;
use crate::{FlowError, PcgSolver, PoissonOperator, PressureSolver, SolveParams};

/// The potential correction of the transport flux (module docs).
#[derive(Debug)]
pub(crate) struct FluxFit {
    solver: PcgSolver,
    mask: StaggeredVector,
    psi: CellField,
    rhs: CellField,
    grad: StaggeredVector,
    velocity: StaggeredVector,
}

/// The pressures of the outlets of `boundaries` (sides and patches).
fn outlet_pressures(boundaries: &Boundaries) -> Vec<f64> {
    let kinds = Side::ALL
        .iter()
        .map(|&s| boundaries.default_kind(s))
        .chain(boundaries.patches().iter().map(|p| &p.kind));
    kinds
        .filter_map(|k| match k {
            PatchKind::PressureOutlet { pressure, .. } => Some(*pressure),
            _ => None,
        })
        .collect()
}

impl FluxFit {
    /// The correction on the grid of `boundaries`, solved with `params`.
    pub(crate) fn new(
        grid: &sluice_mesh::Grid,
        boundaries: &Boundaries,
        params: SolveParams,
    ) -> Result<FluxFit, FlowError> {
        // ψ takes the outlets' pressure as its boundary value: with one pressure on every
        // outlet that is a constant, which ∇ψ does not see. Outlets at different
        // pressures would add a flow between them.
        let pressures = outlet_pressures(boundaries);
        if pressures.iter().any(|p| *p != pressures[0]) {
            return Err(FlowError::InvalidInput(format!(
                "outlets at pressures {pressures:?} Pa; a two-phase flow with a void fraction needs its outlets at one pressure"
            )));
        }
        let mut op = PoissonOperator::new(grid, boundaries)?;
        op.refresh(&StaggeredVector::filled(grid, 1.0), boundaries, 0.0)?;
        let mut mask = StaggeredVector::zeros(grid);
        unknown_faces(boundaries, &mut mask);
        Ok(FluxFit {
            solver: PcgSolver::new(op, params),
            mask,
            psi: CellField::zeros(grid),
            rhs: CellField::zeros(grid),
            grad: StaggeredVector::zeros(grid),
            velocity: StaggeredVector::zeros(grid),
        })
    }

    /// The potential ψ of the last fit (zero before the first), the warm start of the
    /// next fit's solve.
    pub(crate) fn potential(&self) -> &CellField {
        &self.psi
    }

    /// Sets the interior of ψ, the warm start of the next fit's solve (a restored run's),
    /// and fills its ghosts as a fit does.
    pub(crate) fn set_potential(
        &mut self,
        psi: &CellField,
        boundaries: &Boundaries,
    ) -> Result<(), FlowError> {
        self.psi.copy_from(psi)?;
        fill_ghosts(&mut self.psi, boundaries, 0.0, pressure_bc)?;
        Ok(())
    }

    /// A face field for the caller to build the corrected velocity in.
    pub(crate) fn velocity_mut(&mut self) -> &mut StaggeredVector {
        &mut self.velocity
    }

    /// Adds `∇ψ` to `flux` on the solved faces, so that `∇·flux = −(new − old)/dt`.
    pub(crate) fn apply(
        &mut self,
        flux: &mut StaggeredVector,
        old: &CellField,
        new: &CellField,
        boundaries: &Boundaries,
        dt: f64,
        step: u64,
    ) -> Result<(), FlowError> {
        divergence(flux, &mut self.rhs)?;
        let inv = 1.0 / dt;
        self.rhs.par_for_each_interior_mut(|[i, j, k], d| {
            *d = -(new.get(i, j, k) - old.get(i, j, k)) * inv - *d;
        });
        self.solver
            .solve(&self.rhs, &mut self.psi)
            .map_err(|source| FlowError::Pressure { step, source })?;
        fill_ghosts(&mut self.psi, boundaries, 0.0, pressure_bc)?;
        face_gradient(&self.psi, &mut self.grad)?;
        let (g, m) = (&self.grad, &self.mask);
        flux.x
            .par_for_each_interior_mut(|[i, j, k], v| *v += m.x.get(i, j, k) * g.x.get(i, j, k));
        flux.y
            .par_for_each_interior_mut(|[i, j, k], v| *v += m.y.get(i, j, k) * g.y.get(i, j, k));
        flux.z
            .par_for_each_interior_mut(|[i, j, k], v| *v += m.z.get(i, j, k) * g.z.get(i, j, k));
        Ok(())
    }
}

//! The two-phase model's state: accessors, checkpoints (state and restore), the surface
//! tension, the void fraction and the flux fit's potential, and the step limits.

use sluice_mesh::{
    Axis, CellField, cell_to_face, fill_ghosts, liquid_fraction_bc, zero_gradient_bc,
};

use super::{FlowState, TwoPhaseLimits, TwoPhaseModel};
use crate::flux_fit::FluxFit;
use crate::interface::{InterfaceScheme, liquid_volume};
use crate::surface_tension::{SurfaceForce, SurfaceTension, capillary_dt};
use crate::timestep::DtLimit;
use crate::{FlowError, FlowModel, Mixture};

impl TwoPhaseModel {
    /// The state to save in a checkpoint (copies of γ, u and p with the time and step).
    /// A coupled run also saves the void fraction of the last step (restored with
    /// [`TwoPhaseModel::set_void_fraction`]) and the flux fit's potential
    /// ([`TwoPhaseModel::flux_fit_potential`]).
    pub fn state(&self) -> FlowState {
        FlowState {
            time: self.flow.time(),
            steps: self.flow.steps(),
            liquid_fraction: self.gamma.clone(),
            velocity: self.flow.velocity().clone(),
            pressure: self.flow.pressure().clone(),
        }
    }

    /// Continues from `state`, saved by [`TwoPhaseModel::state`] from a model built with
    /// the same grid, boundaries, mixture, parameters, scheme and surface tension: the
    /// steps that follow are those the saved run would have taken, bit for bit. Errors on
    /// another grid and on a γ outside [0, 1] by more than round-off (naming the cell); the model is unchanged
    /// on an error.
    pub fn restore(&mut self, state: &FlowState) -> Result<(), FlowError> {
        state.liquid_fraction.check_same_grid(self.flow.grid())?;
        check_fraction(
            &state.liquid_fraction,
            RESTORE_TOLERANCE,
            "restored liquid fraction",
        )?;
        let mut gamma = state.liquid_fraction.clone();
        fill_ghosts(
            &mut gamma,
            self.flow.boundaries(),
            state.time,
            liquid_fraction_bc,
        )?;
        self.flow
            .restore(state.time, state.steps, &state.velocity, &state.pressure)?;
        self.gamma = gamma;
        self.update_properties()
    }

    /// Sets the surface tension (σ = 0, the default, switches it off and frees its work
    /// fields). Errors as [`SurfaceTension::validate`], and on a contact angle for a
    /// patch the boundaries do not have as a wall ([`SurfaceTension::check_patches`]).
    pub fn set_surface_tension(&mut self, surface: SurfaceTension) -> Result<(), FlowError> {
        surface.validate()?;
        surface.check_patches(self.flow.boundaries())?;
        self.surface = if surface.is_active() {
            Some(
                SurfaceForce::new(self.flow.grid(), surface)?
                    .with_interface_tolerance(self.scheme.interface_tolerance())?,
            )
        } else {
            None
        };
        Ok(())
    }

    /// The surface-tension parameters (σ = 0 when off).
    pub fn surface_tension(&self) -> SurfaceTension {
        self.surface
            .as_ref()
            .map_or_else(SurfaceTension::default, |s| s.params().clone())
    }

    /// The surface force of the last step (curvature, face force), `None` when σ = 0.
    pub fn surface_force(&self) -> Option<&SurfaceForce> {
        self.surface.as_ref()
    }

    /// The flow part (velocity, pressure, properties).
    pub fn flow(&self) -> &FlowModel {
        &self.flow
    }

    /// The liquid fraction γ of the cells (ghosts filled after a step).
    pub fn liquid_fraction(&self) -> &CellField {
        &self.gamma
    }

    /// The mixture.
    pub fn mixture(&self) -> &Mixture {
        &self.mixture
    }

    /// The interface scheme.
    pub fn scheme(&self) -> &dyn InterfaceScheme {
        self.scheme.as_ref()
    }

    /// Liquid volume `Σ ε γ V` (m³) with the fluid fraction of the last step (1 before).
    pub fn liquid_volume(&self) -> f64 {
        liquid_volume(&self.gamma, Some(&self.eps_cell))
    }

    /// Time (s) reached.
    pub fn time(&self) -> f64 {
        self.flow.time()
    }

    /// Sets the void fraction ε of the cells as it is now, before the first step of a
    /// coupled run (each step then takes ε from its [`Forcing`](crate::Forcing)): the
    /// liquid volume `Σ εγV` counts it from the start. Errors on another grid or ε outside (0, 1].
    pub fn set_void_fraction(&mut self, eps: &CellField) -> Result<(), FlowError> {
        if let Some((cell, e)) = eps.find_interior(|e| !(e > 0.0 && e <= 1.0)) {
            return Err(FlowError::InvalidInput(format!(
                "void fraction {e} at cell {cell:?}; expected 0 < ε ≤ 1"
            )));
        }
        self.eps_cell.copy_from(eps)?;
        let (t, boundaries) = (self.flow.time(), self.flow.boundaries().clone());
        fill_ghosts(&mut self.eps_cell, &boundaries, t, zero_gradient_bc)?;
        cell_to_face(&self.eps_cell, &mut self.eps_face)?;
        Ok(())
    }

    /// The potential ψ of the last fit of the transport flux to a step's void fractions
    /// (`∇²ψ = −(ε^{n+1} − ε^n)/Δt − ∇·φ`, which [`TwoPhaseModel::step`] solves so that
    /// γ = 1 stays 1 among moving particles), the warm start of the next fit's solve; `None` before the first step with a void fraction. With
    /// [`TwoPhaseModel::state`] and the void fraction
    /// ([`TwoPhaseModel::set_void_fraction`]) it is what a coupled run's checkpoint
    /// saves of the model.
    pub fn flux_fit_potential(&self) -> Option<&CellField> {
        self.flux_fit.as_ref().map(FluxFit::potential)
    }

    /// Sets ψ, saved by [`TwoPhaseModel::flux_fit_potential`] from a model built the
    /// same way, so the next fit starts where the saved run's would have (building the
    /// fit if this model has not taken a step with a void fraction yet). Errors on
    /// another grid, a non-finite ψ (naming the cell), or outlets at different pressures
    /// (as the first step with a void fraction would).
    pub fn restore_flux_fit_potential(&mut self, psi: &CellField) -> Result<(), FlowError> {
        psi.check_same_grid(self.flow.grid())?;
        if let Some((cell, v)) = psi.find_interior(|v| !v.is_finite()) {
            return Err(FlowError::InvalidInput(format!(
                "flux-fit potential {v} at cell {cell:?}; expected a finite value"
            )));
        }
        let boundaries = self.flow.boundaries().clone();
        if self.flux_fit.is_none() {
            let params = self.flow.params().pressure;
            self.flux_fit = Some(FluxFit::new(self.flow.grid(), &boundaries, params)?);
        }
        self.flux_fit
            .as_mut()
            .expect("built above")
            .set_potential(psi, &boundaries)
    }

    /// Sets the face velocity (e.g. an initial stream); see [`FlowModel::set_velocity`].
    pub fn set_velocity(&mut self, u: &sluice_mesh::FaceVelocity) -> Result<(), FlowError> {
        self.flow.set_velocity(u)
    }

    /// The limits of the next step: the flow's, the interface scheme's (with the face
    /// flux `ε_f u` of the current state) and the capillary one.
    pub fn max_dt(&mut self) -> TwoPhaseLimits {
        self.volume_flux();
        let grid = self.flow.grid();
        let h = Axis::ALL
            .into_iter()
            .filter(|a| grid.is_active(*a))
            .map(|a| grid.h(a))
            .fold(f64::INFINITY, f64::min);
        // σ read in place: `surface_tension()` clones the parameters, contact angles
        // and all, which a limit taken every step must not allocate.
        let sigma = self
            .surface
            .as_ref()
            .map_or(0.0, |s| s.params().coefficient);
        TwoPhaseLimits {
            flow: self.flow.max_dt(),
            interface: self.scheme.max_dt(&self.flux, Some(&self.eps_cell)),
            capillary: DtLimit {
                name: "capillary",
                dt: capillary_dt(&self.mixture, sigma, h),
            },
        }
    }
}

/// How far a restored γ may lie outside [0, 1]: the schemes keep γ bounded to round-off
/// (1e-12), so a saved state may hold 1 + 1e-13; anything further is not a state of a
/// run.
const RESTORE_TOLERANCE: f64 = 1e-9;

/// Errors on the first cell of `gamma` outside [−tol, 1 + tol] (or not a number), with
/// `what`.
pub(super) fn check_fraction(gamma: &CellField, tol: f64, what: &str) -> Result<(), FlowError> {
    let mut bad = None;
    gamma.for_each_interior(|ijk, g| {
        if bad.is_none() && !(-tol..=1.0 + tol).contains(&g) {
            bad = Some((ijk, g));
        }
    });
    match bad {
        Some((ijk, g)) => Err(FlowError::InvalidInput(format!(
            "{what} {g} at cell {ijk:?}; expected 0 ≤ γ ≤ 1"
        ))),
        None => Ok(()),
    }
}

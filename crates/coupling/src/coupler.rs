//! The one trait where fluid and particles meet.
//!
//! A coupled step of `Δt` (the order the facade runs, ARCHITECTURE.md):
//!
//! 1. [`Coupler::to_fluid`]: from the particles at `x^n, v^n` the void fraction
//!    `ε^{n+1}` of the cells (the previous one kept as `ε^n`, so `∂ε/∂t` enters the
//!    continuity), the implicit drag coefficient `K` and the explicit momentum source on
//!    the faces; [`Coupler::forcing`] hands them to the fluid step as a
//!    [`sluice_vof::Forcing`].
//! 2. the fluid step (`sluice-vof`).
//! 3. [`Coupler::to_particles`]: from the new fluid fields the force on each particle —
//!    the drag as a coefficient and a fluid velocity that the DEM treats implicitly,
//!    the added mass as an effective mass, the rest as external forces — held over the
//!    DEM sub-steps.
//! 4. the DEM sub-steps (`sluice-dem`).
//! 5. [`Coupler::after_particles`]: what the particles received over the sub-steps, so
//!    that the fluid gets exactly minus it (the part the fluid step did not already give
//!    is carried to the next step's source).
//!
//! The coupler reads the fluid and the particles through their public APIs only
//! (`sluice_vof::FlowModel`'s fields, `sluice_dem::World`'s particles and fluid terms):
//! neither model knows the other.

use sluice_dem::World;
use sluice_mesh::CellField;
use sluice_vof::{DtLimit, FlowModel, Forcing};

use crate::{CouplerState, CouplingError};

/// What the coupler reads from the fluid after a step.
#[derive(Clone, Copy, Debug)]
pub struct FluidView<'a> {
    /// The flow: face velocity, pressure, cell density and viscosity (the mixture's),
    /// grid, boundaries, gravity and formulation.
    pub flow: &'a FlowModel,
    /// The liquid fraction γ, for the capillary force (`None` for one fluid).
    pub liquid_fraction: Option<&'a CellField>,
}

/// Fluid–particle coupling (module docs).
pub trait Coupler: Send + std::fmt::Debug {
    /// A short name for plans and logs.
    fn name(&self) -> &'static str;

    /// Particles → fluid before the fluid step of `dt` seconds: void fraction, drag
    /// coefficient and momentum source from the particles as they are now.
    fn to_fluid(
        &mut self,
        world: &World,
        fluid: FluidView<'_>,
        dt: f64,
    ) -> Result<(), CouplingError>;

    /// The inputs of the fluid step computed by [`Coupler::to_fluid`]
    /// ([`Forcing::default`] when the particles do not act on the fluid).
    fn forcing(&self) -> Forcing<'_>;

    /// Fluid → particles after the fluid step: the force on each particle, held as
    /// fluid terms and external forces of `world` over its sub-steps.
    fn to_particles(
        &mut self,
        fluid: FluidView<'_>,
        world: &mut World,
        dt: f64,
    ) -> Result<(), CouplingError>;

    /// After the DEM sub-steps of the step: the impulse the particles received, so the
    /// fluid can be given its reaction.
    fn after_particles(&mut self, world: &mut World, dt: f64) -> Result<(), CouplingError>;

    /// The coupling's own step limit (infinite when it has none).
    fn max_dt(&self) -> DtLimit;

    /// The void fraction of the cells after the last [`Coupler::to_fluid`] (`None`
    /// when the coupling keeps ε = 1).
    fn void_fraction(&self) -> Option<&CellField>;

    /// The solid volume (m³) the floor ε_min moved to neighbouring cells at the last
    /// [`Coupler::to_fluid`] (0 without a void fraction).
    fn floor_moved_volume(&self) -> f64 {
        0.0
    }

    /// The momentum (N s) the particles have received from the fluid that the fluid has
    /// not yet been given back: it enters the next fluid step's source, so the fluid's
    /// momentum plus the particles' plus this is conserved to round-off.
    fn pending_momentum(&self) -> [f64; 3];

    /// What the coupling carries from this step to the next ([`CouplerState`]: the
    /// void fraction, the momentum still owed to the fluid, the last fluid velocity and
    /// the last step's report), for a checkpoint. A coupling without such state returns
    /// the default.
    fn state(&self) -> CouplerState {
        CouplerState::default()
    }

    /// Continues from `state`, saved by [`Coupler::state`] from a coupler built the same
    /// way for the same grid, so that the next steps are those the saved run took, bit
    /// for bit. Errors on a field of another grid; a coupling without state ignores it.
    fn restore(&mut self, state: &CouplerState) -> Result<(), CouplingError> {
        let _ = state;
        Ok(())
    }
}

/// No coupling: the fluid and the particles ignore each other (a DEM in vacuum beside a
/// fluid, or a check of either alone).
#[derive(Clone, Copy, Debug, Default)]
pub struct NoCoupling;

impl Coupler for NoCoupling {
    fn name(&self) -> &'static str {
        "none"
    }

    fn to_fluid(&mut self, _: &World, _: FluidView<'_>, _: f64) -> Result<(), CouplingError> {
        Ok(())
    }

    fn forcing(&self) -> Forcing<'_> {
        Forcing::default()
    }

    fn to_particles(
        &mut self,
        _: FluidView<'_>,
        _: &mut World,
        _: f64,
    ) -> Result<(), CouplingError> {
        Ok(())
    }

    fn after_particles(&mut self, _: &mut World, _: f64) -> Result<(), CouplingError> {
        Ok(())
    }

    fn max_dt(&self) -> DtLimit {
        DtLimit {
            name: "coupling",
            dt: f64::INFINITY,
        }
    }

    fn void_fraction(&self) -> Option<&CellField> {
        None
    }

    fn pending_momentum(&self) -> [f64; 3] {
        [0.0; 3]
    }
}

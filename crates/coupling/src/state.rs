//! What a coupler carries from one fluid step to the next, for checkpoints: a run saved
//! after a step and restored from it continues bit for bit only if the next step reads
//! the same values (see [`crate::Coupler::state`]).

use sluice_mesh::{CellField, StaggeredVector};

use crate::unresolved::CouplingInfo;

/// The state of a [`crate::Coupler`] between two steps ([`crate::Coupler::state`],
/// [`crate::Coupler::restore`]); a coupling that keeps none (`NoCoupling`) saves the
/// default.
#[derive(Clone, Debug, Default)]
pub struct CouplerState {
    /// ε of the cells after the last [`crate::Coupler::to_fluid`], equation (6) of Li &
    /// Li (2017): the next step's ε^n in the continuity's ∂ε/∂t (`None` before the
    /// first).
    pub void_fraction: Option<CellField>,
    /// The impulse density (N s m⁻³) the particles received that the fluid has not been
    /// given yet, per face: it joins the next step's source, so fluid + particle +
    /// pending momentum is conserved (`None` for a coupling without a reaction).
    pub owed: Option<StaggeredVector>,
    /// The face velocity of the last fluid step (m/s), for the fluid acceleration
    /// ∂u_f/∂t of the added mass, equation (15) (`None` before the first step).
    pub previous_velocity: Option<StaggeredVector>,
    /// What the last step did: its drag relaxation rate bounds the next step
    /// ([`crate::Coupler::max_dt`]), its floor report is a diagnostic.
    pub info: CouplingInfo,
}

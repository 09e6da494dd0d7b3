//! # sluice-coupling
//!
//! Unresolved CFD–DEM coupling for sluice (Li & Li 2017, equations (6), (9), (11)–(16)):
//! the [`Coupler`] trait where the flow of `sluice-vof` and the spheres of `sluice-dem`
//! meet, the [`UnresolvedCoupler`] (one-way or two-way), the void fraction and the
//! particle ↔ cell exchange ([`void_fraction`]), the drag laws ([`drag`]) and the cell ↔
//! face maps ([`faces`]). The volume-averaged formulation (which phase carries ∇p, Zhou
//! et al. 2010 sets I and II) is documented in the README and in
//! `sluice_vof::Formulation`.
//!
//! ```
//! use sluice_coupling::drag::{terminal_velocity, DragInput, DuPlessisMasliyah};
//! let water = DragInput { void_fraction: 1.0, density: 998.2, viscosity: 1.0e-3, diameter: 2e-3, slip: 0.0 };
//! let u = terminal_velocity(&DuPlessisMasliyah, 2500.0, 9.81, water);
//! assert!((u - 0.172).abs() < 1e-3); // the porous-media law's known low settling speed
//! ```

#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod coupler;
pub mod drag;
mod error;
pub mod faces;
pub mod lift;
mod momentum;
mod state;
mod step;
mod unresolved;
pub mod void_fraction;

pub use coupler::{Coupler, FluidView, NoCoupling};
pub use error::CouplingError;
pub use momentum::total_momentum;
pub use state::CouplerState;
pub use step::{StepError, step_flow, step_two_phase};
pub use unresolved::{
    CouplingInfo, CouplingParams, Direction, DragTreatment, Forces, UnresolvedCoupler,
};

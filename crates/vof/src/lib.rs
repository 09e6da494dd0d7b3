//! # sluice-vof
//!
//! Incompressible flow for sluice on the staggered grid of [`sluice_mesh`]: the
//! gas–liquid mixture of Li & Li (2017), equations (4)–(5); the momentum equation (3) in
//! its volume-averaged form with the fluid fraction ε; and the pressure projection with
//! faer's conjugate gradients; the interface transport of equations (1)–(2) behind
//! [`InterfaceScheme`] ([`AlgebraicScheme`]: Weller's compression with a MULES/Zalesak
//! limiter; [`GeometricScheme`]: PLIC with Weymouth & Yue's conservative split
//! advection) and the two-phase step [`TwoPhaseModel`], whose momentum is advected by
//! the mass flux of the VOF step.
//!
//! Layers: [`pressure`] (the Poisson operator, its sparse matrix, Jacobi and multigrid
//! preconditioners, [`PcgSolver`]) → [`momentum`] (advection, viscous stress,
//! mass-consistent advection) → [`projection`] (predictor, pressure, correction) →
//! [`timestep`] (limits) → [`FlowModel`] (one step, no time loop); [`interface`]
//! (γ transport) → [`TwoPhaseModel`] (γ, ρ(γ), μ(γ), then the flow step);
//! [`surface_tension`] (CSF curvature, balanced-force face force, capillary limit),
//! switched on with [`TwoPhaseModel::set_surface_tension`].
//!
//! ```
//! use sluice_mesh::{Boundaries, Grid};
//! use sluice_vof::{Fluid, FlowModel, FlowParams, Forcing, Mixture};
//! let m = Mixture {
//!     liquid: Fluid { density: 1000.0, viscosity: 1e-3 },
//!     gas: Fluid { density: 1.0, viscosity: 1.8e-5 },
//! };
//! assert_eq!(m.density(0.5), 500.5);
//!
//! // A 2-D box of water at rest under gravity stays at rest, hydrostatic.
//! let grid = Grid::from_extent([0.0; 3], [0.1, 0.01, 0.1], [16, 1, 16]).unwrap();
//! let walls = Boundaries::walls(&grid);
//! let params = FlowParams { gravity: [0.0, 0.0, -9.81], ..FlowParams::default() };
//! let mut flow = FlowModel::new(&grid, walls, m.liquid, params).unwrap();
//! let dt = flow.max_dt().min();
//! let info = flow.step(dt.min(1e-3), &Forcing::default()).unwrap();
//! assert!(info.max_speed < 1e-9);
//! let dp = flow.pressure().get(8, 0, 0) - flow.pressure().get(8, 0, 15);
//! assert!((dp - 1000.0 * 9.81 * 15.0 * 0.1 / 16.0).abs() < 1e-6);
//! ```
//!
//! A two-phase flow (water under air, an interface on cell faces) is advanced with the
//! limits of both the flow and the interface scheme:
//!
//! ```
//! use sluice_mesh::{Boundaries, CellField, Grid};
//! use sluice_vof::{
//!     AlgebraicParams, Fluid, FlowParams, Forcing, Mixture, TimeStepControl, TwoPhaseModel,
//! };
//! let m = Mixture {
//!     liquid: Fluid { density: 1000.0, viscosity: 1e-3 },
//!     gas: Fluid { density: 1.0, viscosity: 1.8e-5 },
//! };
//! let grid = Grid::from_extent([0.0; 3], [0.1, 0.01, 0.1], [16, 1, 16]).unwrap();
//! let gamma = CellField::from_fn(&grid, |x| if x.z < 0.05 { 1.0 } else { 0.0 });
//! let params = FlowParams { gravity: [0.0, 0.0, -9.81], ..FlowParams::default() };
//! let mut vof = TwoPhaseModel::algebraic(
//!     &grid, Boundaries::walls(&grid), m, params, AlgebraicParams::default(), &gamma,
//! ).unwrap();
//! let v0 = vof.liquid_volume();
//! let mut control = TimeStepControl::new(1e-3, 1.2);
//! for _ in 0..5 {
//!     let dt = control.next(&vof.max_dt().all());
//!     let info = vof.step(dt, &Forcing::default()).unwrap();
//!     // Bounded up to Δt × the projection's divergence residual (≈1e-12 here).
//!     assert!(info.interface.min >= -1e-9 && info.interface.max <= 1.0 + 1e-9);
//! }
//! assert!(((vof.liquid_volume() - v0) / v0).abs() < 1e-12);
//! ```

#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

mod error;
mod flow;
mod flux_fit;
mod formulation;
pub mod interface;
mod mixture;
pub mod momentum;
mod outlet;
pub mod pressure;
pub mod projection;
pub mod surface_tension;
pub mod timestep;
mod two_phase;

pub use error::{FlowError, SolveError};
pub use flow::{
    FlowModel, FlowParams, Forcing, MAX_VOLUME_SOURCE, MassTransport, StepInfo, VoidFraction,
};
pub use formulation::Formulation;
pub use interface::{
    AlgebraicParams, AlgebraicScheme, GeometricParams, GeometricScheme, InterfaceScheme,
    NormalMethod, TransportInfo, TransportInput,
};
pub use mixture::{Fluid, Mixture};
pub use pressure::{
    Jacobi, Multigrid, PcgSolver, PoissonMatrix, PoissonOperator, Preconditioner,
    PreconditionerKind, PressureSolver, SolveInfo, SolveParams,
};
pub use surface_tension::{
    ContactAngles, CurvatureMethod, NEUTRAL_ANGLE, SurfaceForce, SurfaceTension, capillary_dt,
};
pub use timestep::{DtLimit, DtLimits, TimeStepControl};
pub use two_phase::{FlowState, TwoPhaseLimits, TwoPhaseModel, TwoPhaseStepInfo};

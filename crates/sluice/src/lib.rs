//! # sluice
//!
//! Gas–liquid–solid flow simulation: a VOF free surface, DEM spheres and two-way
//! coupling through the void fraction (after Li & Li, Particuology 2017). This facade
//! re-exports the crates and decides, once per scene, which physics to build: a scene
//! without particles carries no DEM and no coupling, one fluid no interface transport.
//!
//! ```
//! let scene = sluice::io::parse_scene(
//!     "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)),
//!       fluids: (liquid: (density: 998.2, viscosity: 1.0e-3)),
//!       end_time: 1.0)",
//!     "tank.ron",
//! )
//! .unwrap();
//! let plan = sluice::Plan::new(&scene, "tank.ron").unwrap();
//! assert_eq!(plan.solvers(), ["incompressible flow"]);
//! assert!(plan.dem.is_none() && plan.coupling.is_none());
//! ```

mod build;
mod checkpoint;
mod flow_run;
mod fluid_solver;
mod plan;
mod simulation;

pub use checkpoint::flow_checkpoint_path;
pub use flow_run::{
    FLOW_DIAGNOSTICS, FlowProgress, FlowSimulation, REGION_SAMPLES, initial_liquid_fraction,
};
pub use fluid_solver::{FluidSolver, SINGLE_PHASE, StepSummary};
pub use plan::{
    BYTES_PER_CELL_COUPLING, BYTES_PER_CELL_FLOW, BYTES_PER_CELL_INTERFACE, BYTES_PER_PARTICLE,
    CouplingModel, DemModel, FluidModel, Plan, PlanError, check,
};
pub use simulation::{DIAGNOSTICS, Progress, RunError, Simulation};
pub use sluice_coupling as coupling;
pub use sluice_dem as dem;
pub use sluice_io as io;
pub use sluice_mesh as mesh;
pub use sluice_vof as vof;

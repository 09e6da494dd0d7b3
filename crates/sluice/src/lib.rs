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
mod dem_messages;
pub mod drag_range;
mod error;
mod fluid_part;
mod fluid_solver;
mod forces;
mod leftovers;
mod limits;
mod particle_part;
mod plan;
mod run_control;
mod simulation;
pub mod speed_bound;
pub mod step_watch;

pub use build::{dem_world, drag_law, material};
pub use checkpoint::flow_checkpoint_path;
pub use checkpoint::info::CheckpointInfo;
pub use checkpoint::scene::{RESTART_MAY_CHANGE, SceneRecord};
pub use error::RunError;
pub use fluid_part::{FLOW_DIAGNOSTICS, FluidPart, REGION_SAMPLES, initial_liquid_fraction};
pub use fluid_solver::{FluidSolver, SINGLE_PHASE, StepSummary};
pub use forces::{ForceChoice, NEGLIGIBLE_DENSITY_RATIO, coupling_forces, density_ratio};
pub use limits::{LimitSource, Limits, MAX_OUTPUT_FILES, available_memory, parse_size};
pub use particle_part::{PARTICLE_DIAGNOSTICS, ParticlePart};
pub use plan::{
    BYTES_BASE, BYTES_PER_CELL_COUPLING, BYTES_PER_CELL_FLOW, BYTES_PER_CELL_INTERFACE,
    BYTES_PER_PARTICLE, CouplingModel, DemModel, FluidModel, Plan, PlanError, check, check_within,
    ghosted_cells, memory_estimate,
};
pub use run_control::{RunControl, RunEnd, Timings};
pub use simulation::{COUPLED_DIAGNOSTICS, DIAGNOSTICS, ParticleProgress, Progress, Simulation};
pub use sluice_coupling as coupling;
pub use sluice_dem as dem;
pub use sluice_io as io;
pub use sluice_mesh as mesh;
pub use sluice_vof as vof;

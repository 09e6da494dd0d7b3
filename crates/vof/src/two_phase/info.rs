//! What a two-phase step reports, its limits, and the state a checkpoint saves.

use sluice_mesh::CellField;

use crate::interface::TransportInfo;
use crate::timestep::DtLimit;
use crate::{DtLimits, StepInfo};

/// What one two-phase step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPhaseStepInfo {
    /// The momentum and pressure part.
    pub flow: StepInfo,
    /// The interface transport.
    pub interface: TransportInfo,
}

/// The limits of a two-phase step: the flow's, the interface scheme's and the
/// capillary one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoPhaseLimits {
    /// Advective and viscous limits of the flow.
    pub flow: DtLimits,
    /// The interface scheme's limit.
    pub interface: DtLimit,
    /// The capillary limit `"capillary"` of explicit surface tension
    /// ([`capillary_dt`](crate::capillary_dt)); infinite for σ = 0.
    pub capillary: DtLimit,
}

impl TwoPhaseLimits {
    /// All limits.
    pub fn all(&self) -> [DtLimit; 4] {
        [
            self.flow.advective,
            self.flow.viscous,
            self.interface,
            self.capillary,
        ]
    }

    /// The smallest.
    pub fn min(&self) -> f64 {
        self.flow
            .min()
            .min(self.interface.dt)
            .min(self.capillary.dt)
    }
}

/// The state a two-phase run carries from one step to the next — all a checkpoint
/// needs to continue the run bit for bit on the same grid, boundaries and parameters
/// ([`TwoPhaseModel::state`](crate::TwoPhaseModel::state),
/// [`TwoPhaseModel::restore`](crate::TwoPhaseModel::restore)). Everything else (ρ, μ,
/// masses, curvature, the pressure coefficients) is recomputed from it.
#[derive(Clone, Debug)]
pub struct FlowState {
    /// Time reached (s).
    pub time: f64,
    /// Steps taken (the geometric scheme's sweep order rotates with it).
    pub steps: u64,
    /// Liquid fraction γ of the cells.
    pub liquid_fraction: CellField,
    /// Face-normal velocity (m/s).
    pub velocity: sluice_mesh::FaceVelocity,
    /// Pressure (Pa), the warm start of the next solve.
    pub pressure: CellField,
}

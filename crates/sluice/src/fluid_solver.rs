//! The fluid solver a scene needs (DESIGN.md, "the facade builds only
//! what the scene uses"): one fluid is `sluice-vof`'s [`FlowModel`] alone — no
//! interface transport, no γ, no surface tension; a gas and a liquid are a
//! [`TwoPhaseModel`].

use std::borrow::Cow;

use sluice_mesh::CellField;
use sluice_vof::{DtLimit, FlowError, FlowModel, FlowState, Forcing, SurfaceForce, TwoPhaseModel};

/// The scheme name a single-phase checkpoint records in place of an interface scheme's.
pub const SINGLE_PHASE: &str = "single-phase";

/// What one step reports to the run's diagnostics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSummary {
    /// CG iterations of the pressure solve.
    pub pressure_iterations: usize,
    /// Its final relative residual.
    pub pressure_residual: f64,
    /// Wall time of the pressure solve (s), as the solver measured it.
    pub pressure_seconds: f64,
    /// How far γ left [0, 1] after transport (0 for one fluid).
    pub gamma_overshoot: f64,
    /// Largest face speed after the step (m/s).
    pub max_speed: f64,
}

/// One fluid or two.
#[derive(Debug)]
pub enum FluidSolver {
    /// A single fluid (`fluids.liquid` or `fluids.gas` alone); `liquid` says which, so
    /// that a checkpoint records γ = 1 or 0.
    Single {
        /// The flow.
        flow: Box<FlowModel>,
        /// Whether the fluid is the scene's liquid.
        liquid: bool,
    },
    /// Gas and liquid with an interface.
    TwoPhase(Box<TwoPhaseModel>),
}

impl FluidSolver {
    /// The flow part (velocity, pressure, properties, time, steps).
    pub fn flow(&self) -> &FlowModel {
        match self {
            FluidSolver::Single { flow, .. } => flow,
            FluidSolver::TwoPhase(m) => m.flow(),
        }
    }

    /// The two-phase model, `None` for one fluid.
    pub fn two_phase(&self) -> Option<&TwoPhaseModel> {
        match self {
            FluidSolver::Single { .. } => None,
            FluidSolver::TwoPhase(m) => Some(m.as_ref()),
        }
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.flow().time()
    }

    /// The step limits of the current state, each with its name, into `out` (cleared
    /// first; a buffer the caller keeps, so a step allocates nothing for them).
    pub fn limits(&mut self, out: &mut Vec<DtLimit>) {
        out.clear();
        match self {
            FluidSolver::Single { flow, .. } => out.extend(flow.max_dt().all()),
            FluidSolver::TwoPhase(m) => out.extend(m.max_dt().all()),
        }
    }

    /// One step of `dt` (s) with the coupling's `forcing` ([`Forcing::default`] without
    /// particles).
    pub fn step(&mut self, dt: f64, forcing: &Forcing<'_>) -> Result<StepSummary, FlowError> {
        Ok(match self {
            FluidSolver::Single { flow, .. } => {
                let i = flow.step(dt, forcing)?;
                StepSummary {
                    pressure_iterations: i.pressure.iterations,
                    pressure_residual: i.pressure.residual,
                    pressure_seconds: i.pressure.seconds,
                    gamma_overshoot: 0.0,
                    max_speed: i.max_speed,
                }
            }
            FluidSolver::TwoPhase(m) => {
                let i = m.step(dt, forcing)?;
                StepSummary {
                    pressure_iterations: i.flow.pressure.iterations,
                    pressure_residual: i.flow.pressure.residual,
                    pressure_seconds: i.flow.pressure.seconds,
                    gamma_overshoot: (-i.interface.min).max(i.interface.max - 1.0).max(0.0),
                    max_speed: i.flow.max_speed,
                }
            }
        })
    }

    /// γ of every cell: the two-phase model's, or for one fluid 1 (liquid) or 0 (gas)
    /// everywhere, for output and checkpoints.
    pub fn liquid_fraction_or_uniform(&self) -> Cow<'_, CellField> {
        match self {
            FluidSolver::Single { flow, liquid } => Cow::Owned(CellField::filled(
                flow.grid(),
                if *liquid { 1.0 } else { 0.0 },
            )),
            FluidSolver::TwoPhase(m) => Cow::Borrowed(m.liquid_fraction()),
        }
    }

    /// Sets the void fraction of the cells before the first coupled step
    /// ([`TwoPhaseModel::set_void_fraction`]; one fluid has no liquid volume to count).
    pub fn set_void_fraction(&mut self, eps: &CellField) -> Result<(), FlowError> {
        match self {
            FluidSolver::Single { .. } => Ok(()),
            FluidSolver::TwoPhase(m) => m.set_void_fraction(eps),
        }
    }

    /// `Σ εγV` (m³), `None` for one fluid.
    pub fn liquid_volume(&self) -> Option<f64> {
        self.two_phase().map(TwoPhaseModel::liquid_volume)
    }

    /// The surface force of the last step, `None` for one fluid or σ = 0.
    pub fn surface_force(&self) -> Option<&SurfaceForce> {
        self.two_phase().and_then(TwoPhaseModel::surface_force)
    }

    /// The name a checkpoint records: the interface scheme's, or [`SINGLE_PHASE`].
    pub fn scheme_name(&self) -> &'static str {
        match self {
            FluidSolver::Single { .. } => SINGLE_PHASE,
            FluidSolver::TwoPhase(m) => m.scheme().name(),
        }
    }

    /// The state a checkpoint saves; for one fluid γ is 1 (liquid) or 0 (gas)
    /// everywhere.
    pub fn state(&self) -> FlowState {
        match self {
            FluidSolver::Single { flow, .. } => FlowState {
                time: flow.time(),
                steps: flow.steps(),
                liquid_fraction: self.liquid_fraction_or_uniform().into_owned(),
                velocity: flow.velocity().clone(),
                pressure: flow.pressure().clone(),
            },
            FluidSolver::TwoPhase(m) => m.state(),
        }
    }

    /// Continues from `state` ([`TwoPhaseModel::restore`], [`FlowModel::restore`]); the
    /// model is unchanged on an error.
    pub fn restore(&mut self, state: &FlowState) -> Result<(), FlowError> {
        match self {
            FluidSolver::Single { flow, .. } => {
                flow.restore(state.time, state.steps, &state.velocity, &state.pressure)
            }
            FluidSolver::TwoPhase(m) => m.restore(state),
        }
    }
}

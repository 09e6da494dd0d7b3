//! The inputs and outputs of a flow step: the model's parameters, the optional forcing
//! from other components (void fraction, implicit drag, sources), the two-phase mass
//! transport, and what a step did.

use sluice_mesh::{CellField, StaggeredVector};

use crate::momentum::AdvectionScheme;
use crate::{Formulation, SolveInfo, SolveParams};

/// Parameters of the flow model.
#[derive(Clone, Debug, PartialEq)]
pub struct FlowParams {
    /// Gravity (m s⁻²), e.g. `[0, 0, −9.81]`.
    pub gravity: [f64; 3],
    /// Reconstruction of the advected velocity.
    pub advection: AdvectionScheme,
    /// Courant number of the advective limit.
    pub cfl: f64,
    /// Safety factor of the explicit viscous limit.
    pub viscous_safety: f64,
    /// The pressure solve.
    pub pressure: SolveParams,
    /// Which phase carries `∇p` and `∇·τ` in a porous (particle-laden) flow
    /// ([`Formulation`], default model A); without a void fraction both are the same.
    pub formulation: Formulation,
    /// Tangential velocity (m s⁻¹) of the no-slip walls of each side, in
    /// [`Side::ALL`](sluice_mesh::Side::ALL) order (the component normal to the side is
    /// ignored): a lid-driven cavity moves its `ZMax` wall.
    pub wall_velocity: [[f64; 3]; 6],
}

impl Default for FlowParams {
    fn default() -> Self {
        FlowParams {
            gravity: [0.0; 3],
            advection: AdvectionScheme::VanLeer,
            cfl: 0.5,
            viscous_safety: 0.5,
            pressure: SolveParams::default(),
            formulation: Formulation::default(),
            wall_velocity: [[0.0; 3]; 6],
        }
    }
}

/// The fluid (void) fraction of the cells at the start and end of the step, from the
/// particle coupling.
#[derive(Clone, Copy, Debug)]
pub struct VoidFraction<'a> {
    /// ε at `t` (cell field; ghosts need not be filled).
    pub old: &'a CellField,
    /// ε at `t + Δt`.
    pub new: &'a CellField,
}

/// Optional inputs of a step from other components; [`Forcing::default`] is none (and
/// costs nothing).
#[derive(Clone, Copy, Debug, Default)]
pub struct Forcing<'a> {
    /// External force per unit volume on the faces (N m⁻³).
    pub source: Option<&'a StaggeredVector>,
    /// Implicit momentum coefficient `K ≥ 0` on the faces (kg m⁻³ s⁻¹): the force
    /// `−K u^{n+1}` (semi-implicit drag).
    pub implicit: Option<&'a StaggeredVector>,
    /// Cell fluid fraction ε; `None` is ε = 1.
    pub void_fraction: Option<VoidFraction<'a>>,
}

/// The mass-consistent momentum transport of a two-phase step
/// ([`crate::momentum::consistent`]), built by [`crate::TwoPhaseModel`] from the VOF
/// fluxes.
#[derive(Clone, Copy, Debug)]
pub struct MassTransport<'a> {
    /// Face mass flux `m` per unit area (kg m⁻² s⁻¹), ghosts filled.
    pub mass_flux: &'a StaggeredVector,
    /// Control-volume mass `M^n = (ρε)^n_f` at the start of the step (kg m⁻³).
    pub mass_old: &'a StaggeredVector,
    /// Control-volume mass `M* = M^n − Δt ∇·m_cv` at the end (kg m⁻³).
    pub mass_new: &'a StaggeredVector,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// Time at the end of the step (s).
    pub time: f64,
    /// The step (s).
    pub dt: f64,
    /// The pressure solve.
    pub pressure: SolveInfo,
    /// Largest |∇·(ε_f u)| − S| of the corrected field over the cells (s⁻¹).
    pub max_divergence: f64,
    /// Largest |u_a| over all faces (m s⁻¹).
    pub max_speed: f64,
    /// Largest change `|u^{n+1} − u^n|/Δt` over the faces (m s⁻²): a steady-state
    /// residual.
    pub max_acceleration: f64,
}

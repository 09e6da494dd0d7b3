//! Interface transport: the liquid fraction γ of Li & Li (2017), equation (1),
//!
//! `∂(εγ)/∂t + ∇·(εγu) + ∇·(ε u_c γ(1 − γ)) = 0`,
//!
//! with ε the cell fluid (void) fraction and `u_c` the compression velocity of
//! equation (2) (Weller 2008). A scheme advances γ over one step with the face volume
//! flux `φ = ε_f u` (m s⁻¹, per unit face area, consistent with the fluid continuity
//! `ε^{n+1} − ε^n = −Δt ∇·φ`) and returns the *liquid volume flux* it used on every face
//! (`φ γ_f` plus compression, m s⁻¹): the two-phase momentum builds its mass flux from
//! it ([`crate::TwoPhaseModel`]), so that mass and momentum move together.
//!
//! Schemes sit behind [`InterfaceScheme`]: [`AlgebraicScheme`] (the paper's
//! compression with a MULES/FCT limiter, [`limiter`]) and [`GeometricScheme`] (PLIC
//! reconstruction with Weymouth & Yue's conservative split advection, [`geometric`]).
//!
//! Boundaries: γ ghosts come from the mesh rule [`liquid_fraction_bc`] (used for
//! gradients and the high-order reconstruction); the flux through a boundary face is
//! upwind with [`boundary_liquid_fraction`] for inflow (inlet `liquid_fraction`, outlet
//! `backflow_liquid_fraction`), which needs the flux direction the ghost fill cannot see.
//!
//! [`liquid_fraction_bc`]: sluice_mesh::liquid_fraction_bc

mod algebraic;
pub mod geometric;
pub mod limiter;

pub use algebraic::{AlgebraicParams, AlgebraicScheme, SMEARED_INTERFACE_TOLERANCE};
pub use geometric::{GeometricParams, GeometricScheme, NormalMethod};

use sluice_mesh::{Boundaries, CellField, FaceLocation, Field, Grid, PatchKind, StaggeredVector};

use crate::timestep::DtLimit;
use crate::{FlowError, VoidFraction};

/// Inputs of one interface step.
#[derive(Clone, Copy, Debug)]
pub struct TransportInput<'a> {
    /// Face volume flux `φ = ε_f u` per unit area (m s⁻¹) on every face sample
    /// (boundary faces included; walls carry 0).
    pub flux: &'a StaggeredVector,
    /// Cell fluid fraction at the start and end of the step; `None` is ε = 1.
    pub void_fraction: Option<VoidFraction<'a>>,
    /// The boundaries (γ ghosts and inflow γ).
    pub boundaries: &'a Boundaries,
    /// Time at the start of the step (s).
    pub time: f64,
    /// Step number (from 0): for error reports, and the sweep order of a split scheme,
    /// which rotates with it.
    pub step: u64,
}

/// What one interface step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransportInfo {
    /// Smallest γ over the cells after the step.
    pub min: f64,
    /// Largest γ over the cells after the step.
    pub max: f64,
    /// Liquid volume `Σ ε γ V` after the step (m³).
    pub liquid_volume: f64,
    /// Liquid volume that entered through the boundary during the step, `−Δt Σ_b F A`
    /// (m³); in a closed box 0.
    pub boundary_inflow: f64,
}

/// A method for equation (1): advances γ by one step.
pub trait InterfaceScheme: Send + std::fmt::Debug {
    /// Short name for reports, e.g. `"algebraic"`.
    fn name(&self) -> &'static str;

    /// Advances `gamma` (interior samples; ghosts are refilled) by `dt` seconds and
    /// writes the liquid volume flux per unit area used on every face into
    /// `liquid_flux` (m s⁻¹). Errors on mismatched grids, a bad `dt`, and a non-finite
    /// γ (with the field, cell and step).
    fn advance(
        &mut self,
        gamma: &mut CellField,
        input: &TransportInput<'_>,
        dt: f64,
        liquid_flux: &mut StaggeredVector,
    ) -> Result<TransportInfo, FlowError>;

    /// The largest stable step for the face flux `flux` and cell fluid fraction `eps`
    /// (`None`: 1).
    fn max_dt(&self, flux: &StaggeredVector, eps: Option<&CellField>) -> DtLimit;

    /// The liquid fraction `ε` below which a cell counts as empty, and above `1 − ε` as
    /// full, wherever the interface geometry is read from γ (the height functions and
    /// the interface cells of the face force, [`crate::surface_tension`]): the level
    /// below which the scheme's γ beside the interface is debris or tail. The default is
    /// [`INTERFACE_TOLERANCE`](crate::surface_tension::height::INTERFACE_TOLERANCE)
    /// (1e-6); the geometric scheme states 1e-10
    /// ([`geometric::SHARP_INTERFACE_TOLERANCE`]), the algebraic one 1e-2
    /// ([`SMEARED_INTERFACE_TOLERANCE`]).
    fn interface_tolerance(&self) -> f64 {
        crate::surface_tension::height::INTERFACE_TOLERANCE
    }
}

/// γ of the fluid entering through a boundary face of kind `kind`: the inlet's
/// `liquid_fraction`, the outlet's `backflow_liquid_fraction`, otherwise (walls, which
/// carry no flux) `interior`.
pub fn boundary_liquid_fraction(kind: &PatchKind, interior: f64) -> f64 {
    match kind {
        PatchKind::VelocityInlet {
            liquid_fraction, ..
        } => *liquid_fraction,
        PatchKind::PressureOutlet {
            backflow_liquid_fraction,
            ..
        } => *backflow_liquid_fraction,
        _ => interior,
    }
}

/// The liquid volume `Σ ε γ V` (m³) of the interior cells (`eps` `None`: ε = 1).
pub fn liquid_volume(gamma: &CellField, eps: Option<&CellField>) -> f64 {
    let v = gamma.grid().cell_volume();
    match eps {
        Some(e) => gamma.par_sum(|[i, j, k], g| g * e.get(i, j, k)) * v,
        None => gamma.par_sum(|_, g| g) * v,
    }
}

/// `Δt Σ_b (−F n_out) A` over the boundary faces of the liquid volume flux `flux`: the
/// liquid volume that entered during a step (m³). Periodic axes carry none.
pub(crate) fn boundary_inflow(flux: &StaggeredVector, boundaries: &Boundaries, dt: f64) -> f64 {
    inflow_axis(&flux.x, boundaries, dt)
        + inflow_axis(&flux.y, boundaries, dt)
        + inflow_axis(&flux.z, boundaries, dt)
}

fn inflow_axis<L: FaceLocation>(field: &Field<L>, boundaries: &Boundaries, dt: f64) -> f64 {
    let axis = L::AXIS;
    let grid = field.grid();
    if !grid.is_active(axis) || boundaries.is_periodic_axis(axis) {
        return 0.0;
    }
    let area = grid.face_area(axis);
    let n = grid.n(axis) as isize;
    let a = axis.index();
    let mut total = 0.0;
    field.for_each_interior(|f, v| {
        if f[a] == 0 {
            total += v * area * dt;
        } else if f[a] == n {
            total -= v * area * dt;
        }
    });
    total
}

/// The extremes of γ after a step, or its first non-finite sample as an error naming
/// the field, the cell and the step.
pub(crate) fn check_finite(gamma: &CellField, step: u64) -> Result<(f64, f64), FlowError> {
    match gamma.find_interior(|v| !v.is_finite()) {
        Some((sample, value)) => Err(FlowError::NonFinite {
            field: "liquid fraction",
            sample,
            step,
            value,
        }),
        None => {
            let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
            gamma.for_each_interior(|_, v| {
                min = min.min(v);
                max = max.max(v);
            });
            Ok((min, max))
        }
    }
}

/// The checks every scheme makes before a step: a positive finite `dt`, fields and
/// boundaries on the scheme's `grid`, and a finite γ (its first non-finite sample is
/// reported where it is, before transport would spread it).
pub(crate) fn check_inputs(
    grid: &Grid,
    gamma: &CellField,
    input: &TransportInput<'_>,
    dt: f64,
    liquid_flux: &StaggeredVector,
) -> Result<(), FlowError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(FlowError::InvalidInput(format!(
            "interface time step {dt} s; expected a positive finite number"
        )));
    }
    gamma.check_same_grid(grid)?;
    input.flux.x.check_same_grid(grid)?;
    liquid_flux.x.check_same_grid(grid)?;
    if !input.boundaries.fits(grid) {
        return Err(FlowError::InvalidInput(
            "boundaries do not fit the interface grid".into(),
        ));
    }
    if let Some(vf) = input.void_fraction {
        vf.old.check_same_grid(grid)?;
        vf.new.check_same_grid(grid)?;
    }
    check_finite(gamma, input.step)?;
    Ok(())
}

//! Surface tension, equation (7) of Li & Li (2017): `F_s = σκ∇γ` (the continuum surface
//! force, Brackbill, Kothe & Zemach 1992, J. Comput. Phys. 100:335), in balanced-force
//! form (Francois et al. 2006, J. Comput. Phys. 213:141).
//!
//! The force lives on the faces where the pressure gradient lives, with the same face
//! difference for `∇γ` as for `∇p`:
//!
//! `F_f = σ κ_f (γ_c − γ_{c−e_a})/h_a`, `κ_f = (κ_{c−e_a} + κ_c)/2`,
//!
//! and it enters the momentum predictor beside `ρ_f g` ([`crate::projection`]). The
//! projection then balances it face by face: with a curvature that is constant over the
//! interface (a circle or sphere with exact `κ`, [`CurvatureMethod::Prescribed`]), `F` is
//! the discrete gradient of `σκγ` and the pressure absorbs it exactly, so a static drop
//! stays at rest to the solver tolerance and `p_in − p_out = σκ`. With an estimated
//! curvature the residual ("spurious") currents are set by the curvature error alone.
//!
//! The curvature is CSF's, equation (8), from a smoothed γ ([`curvature`]), or the
//! height functions of Popinet (2009, J. Comput. Phys. 228:5838) ([`height`],
//! [`CurvatureMethod::HeightFunction`]). With height functions the face curvature is
//! averaged over the interface cells only (Basilisk's `tension.h`): `κ_f` is the mean of
//! the two cells where both are interface cells (`0 < γ < 1`), the one interface cell's
//! `κ` where only one is. The explicit treatment limits the step by the capillary-wave
//! condition [`capillary_dt`].
//! `σ = 0` switches the force off and costs nothing.

pub mod contact;
pub mod curvature;
mod fit;
pub mod height;

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceLocation, Field, Grid, PatchKind, StaggeredVector,
    fill_ghosts, liquid_fraction_bc, zero_gradient_bc,
};

pub use contact::{ContactAngles, NEUTRAL_ANGLE};
pub use curvature::CsfCurvature;
pub use height::{HeightCurvature, HeightStats};

use crate::{FlowError, Mixture};

/// How the interface curvature is estimated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CurvatureMethod {
    /// CSF, equation (8): `κ = −∇·(∇γ̃/|∇γ̃|)` from `γ` smoothed by
    /// `smoothing_passes` passes of the 1-2-1 filter ([`CsfCurvature`]).
    Csf {
        /// Passes of the 1-2-1 filter (4 is the default: see `tests/surface_tension.rs`
        /// for the cell errors at 0–8 passes; 0 differentiates the raw γ).
        smoothing_passes: usize,
    },
    /// A curvature given everywhere (m⁻¹), e.g. `1/R` for a circle: the verification
    /// device of Francois et al. (2006, § 4.1) that separates the balance of the force
    /// from the accuracy of the curvature.
    Prescribed(f64),
    /// Height functions (Popinet 2009, J. Comput. Phys. 228:5838, § 3): in each interface
    /// cell, γ summed over bounded columns (from the first full to the first empty cell,
    /// at most 5 cells either side) along the axis of the largest normal component,
    /// `κ = −H''/(1 + H'²)^{3/2}` (2-D) or the mean-curvature formula (3-D) from centred
    /// differences of the 3 (3×3) heights; where no axis gives consistent heights, the
    /// mean of the neighbours that have them, else the cell's CSF value (4 passes). See
    /// [`HeightCurvature`].
    HeightFunction,
}

impl Default for CurvatureMethod {
    fn default() -> Self {
        CurvatureMethod::Csf {
            smoothing_passes: 4,
        }
    }
}

/// The surface-tension parameters of a two-phase flow.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceTension {
    /// Surface-tension coefficient σ (N m⁻¹); 0 switches the force off.
    pub coefficient: f64,
    /// The curvature estimate.
    pub curvature: CurvatureMethod,
    /// Static contact angles θ (radians, measured through the liquid) at the wall faces,
    /// per side of the box and per named wall patch ([`ContactAngles`]); π/2, the
    /// default, is the neutral wall. Other angles need
    /// [`CurvatureMethod::HeightFunction`], which imposes them through the heights of
    /// the columns across the wall (Afkhami & Bussmann 2008; see
    /// [`height::HeightCurvature::with_contact_angles`]); inlets, outlets and periodic
    /// sides have none.
    pub contact_angles: ContactAngles,
}

impl Default for SurfaceTension {
    /// No surface tension (σ = 0), CSF curvature if switched on.
    fn default() -> Self {
        SurfaceTension {
            coefficient: 0.0,
            curvature: CurvatureMethod::default(),
            contact_angles: ContactAngles::neutral(),
        }
    }
}

impl SurfaceTension {
    /// σ (N m⁻¹) with the default CSF curvature.
    pub fn csf(coefficient: f64) -> SurfaceTension {
        SurfaceTension {
            coefficient,
            curvature: CurvatureMethod::default(),
            contact_angles: ContactAngles::neutral(),
        }
    }

    /// Whether the force is on (σ > 0).
    pub fn is_active(&self) -> bool {
        self.coefficient > 0.0
    }

    /// Errors on a negative or non-finite σ or a non-finite prescribed curvature.
    pub fn validate(&self) -> Result<(), FlowError> {
        if !(self.coefficient >= 0.0 && self.coefficient.is_finite()) {
            return Err(FlowError::InvalidInput(format!(
                "surface tension {} N/m; expected σ ≥ 0",
                self.coefficient
            )));
        }
        if let CurvatureMethod::Prescribed(k) = self.curvature
            && !k.is_finite()
        {
            return Err(FlowError::InvalidInput(format!(
                "prescribed curvature {k} 1/m; expected a finite number"
            )));
        }
        for (place, theta) in self.contact_angles.all() {
            if !(theta > 0.0 && theta < std::f64::consts::PI) {
                return Err(FlowError::InvalidInput(format!(
                    "contact angle {theta} rad at {place}; expected 0 < θ < π"
                )));
            }
            if theta != NEUTRAL_ANGLE && self.curvature != CurvatureMethod::HeightFunction {
                return Err(FlowError::InvalidInput(format!(
                    "contact angle {:.1}° at {place} needs height-function curvature; {:?} imposes only 90°",
                    theta.to_degrees(),
                    self.curvature
                )));
            }
        }
        Ok(())
    }

    /// Errors on a patch angle whose name is not a wall patch of `boundaries` (naming
    /// it and the wall patches there are).
    pub fn check_patches(&self, boundaries: &Boundaries) -> Result<(), FlowError> {
        for (name, _) in &self.contact_angles.patches {
            match boundaries.patches().iter().find(|p| &p.name == name) {
                Some(p) if matches!(p.kind, PatchKind::NoSlipWall | PatchKind::FreeSlipWall) => {}
                Some(p) => {
                    return Err(FlowError::InvalidInput(format!(
                        "contact angle for patch '{name}', a {} patch; expected a wall patch",
                        p.kind.name()
                    )));
                }
                None => {
                    let walls: Vec<&str> = boundaries
                        .patches()
                        .iter()
                        .filter(|p| {
                            matches!(p.kind, PatchKind::NoSlipWall | PatchKind::FreeSlipWall)
                        })
                        .map(|p| p.name.as_str())
                        .collect();
                    return Err(FlowError::InvalidInput(format!(
                        "contact angle for patch '{name}', which the boundaries do not have; wall patches: {walls:?}"
                    )));
                }
            }
        }
        Ok(())
    }
}

/// The capillary time-step limit of explicit surface tension (Brackbill et al.
/// 1992): `Δt ≤ sqrt((ρ_l + ρ_g) h³ / (4π σ))`, `h` the smallest active spacing;
/// `f64::INFINITY` for σ = 0.
pub fn capillary_dt(mixture: &Mixture, coefficient: f64, h: f64) -> f64 {
    if coefficient > 0.0 {
        let rho = mixture.liquid.density + mixture.gas.density;
        (rho * h.powi(3) / (4.0 * std::f64::consts::PI * coefficient)).sqrt()
    } else {
        f64::INFINITY
    }
}

/// The balanced-force surface tension of a grid: curvature and face force, with their
/// work fields (allocated once).
#[derive(Debug, Clone)]
pub struct SurfaceForce {
    params: SurfaceTension,
    tolerance: f64,
    work: Work,
    kappa: CellField,
    force: StaggeredVector,
}

/// The work fields of the curvature method: the height functions keep their own
/// ghost-filled copy of γ; CSF and a prescribed curvature use one here (and CSF its
/// smoothing fields). Only the method's own are allocated.
// One per force: the variants' sizes (a few hundred bytes of handles) do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Work {
    Heights(HeightCurvature),
    Cells {
        csf: Option<CsfCurvature>,
        gamma: CellField,
    },
}

impl SurfaceForce {
    /// Work fields for `grid`; errors as [`SurfaceTension::validate`].
    pub fn new(grid: &Grid, params: SurfaceTension) -> Result<SurfaceForce, FlowError> {
        params.validate()?;
        let work = match params.curvature {
            CurvatureMethod::HeightFunction => Work::Heights(HeightCurvature::with_contact_angles(
                grid,
                params.contact_angles.clone(),
            )),
            CurvatureMethod::Csf { .. } => Work::Cells {
                csf: Some(CsfCurvature::new(grid)),
                gamma: CellField::zeros(grid),
            },
            CurvatureMethod::Prescribed(_) => Work::Cells {
                csf: None,
                gamma: CellField::zeros(grid),
            },
        };
        Ok(SurfaceForce {
            params,
            tolerance: height::INTERFACE_TOLERANCE,
            work,
            kappa: CellField::zeros(grid),
            force: StaggeredVector::zeros(grid),
        })
    }

    /// The same with the interface tolerance `tolerance` of the interface scheme
    /// ([`crate::InterfaceScheme::interface_tolerance`]; default
    /// [`height::INTERFACE_TOLERANCE`]): the height functions and the interface cells
    /// of the face force read γ with it. Errors unless `0 ≤ tolerance < 0.5`.
    pub fn with_interface_tolerance(mut self, tolerance: f64) -> Result<SurfaceForce, FlowError> {
        if !(0.0..0.5).contains(&tolerance) {
            return Err(FlowError::InvalidInput(format!(
                "interface tolerance {tolerance}; expected a liquid fraction in [0, 0.5)"
            )));
        }
        self.tolerance = tolerance;
        if let Work::Heights(hf) = &mut self.work {
            hf.set_tolerance(tolerance);
        }
        Ok(self)
    }

    /// The interface tolerance.
    pub fn interface_tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The parameters.
    pub fn params(&self) -> &SurfaceTension {
        &self.params
    }

    /// The face force `σ κ_f (∇γ)_f` (N m⁻³) of the liquid fraction `gamma` (interior
    /// samples) at time `time`, on every face (boundary faces included; the projection
    /// uses only its unknown faces).
    pub fn compute(
        &mut self,
        gamma: &CellField,
        boundaries: &Boundaries,
        time: f64,
    ) -> Result<&StaggeredVector, FlowError> {
        // γ with its ghosts filled: the height functions keep their own copy, which the
        // force then reads; the other methods use the one in `Work::Cells`.
        let filled: &CellField = match &mut self.work {
            Work::Heights(hf) => {
                let k = hf.compute(gamma, boundaries, time)?;
                self.kappa.copy_from(k)?;
                hf.liquid_fraction()
            }
            Work::Cells { csf, gamma: g } => {
                g.copy_from(gamma)?;
                fill_ghosts(g, boundaries, time, liquid_fraction_bc)?;
                match (self.params.curvature, csf) {
                    (CurvatureMethod::Csf { smoothing_passes }, Some(csf)) => {
                        let k = csf.compute(g, boundaries, time, smoothing_passes)?;
                        self.kappa.copy_from(k)?;
                    }
                    (CurvatureMethod::Prescribed(k), _) => self.kappa.fill(k),
                    _ => {}
                }
                g
            }
        };
        fill_ghosts(&mut self.kappa, boundaries, time, zero_gradient_bc)?;
        let sigma = self.params.coefficient;
        // Interface cells by the tolerance (height functions); `None`: every cell.
        let only =
            (self.params.curvature == CurvatureMethod::HeightFunction).then_some(self.tolerance);
        force_axis(filled, &self.kappa, sigma, only, &mut self.force.x);
        force_axis(filled, &self.kappa, sigma, only, &mut self.force.y);
        force_axis(filled, &self.kappa, sigma, only, &mut self.force.z);
        Ok(&self.force)
    }

    /// The cell curvature of the last [`SurfaceForce::compute`] (m⁻¹; meaningful in
    /// and next to interface cells).
    pub fn curvature(&self) -> &CellField {
        &self.kappa
    }

    /// How the height-function curvature of the last [`SurfaceForce::compute`] was
    /// obtained (`None` for the other methods).
    pub fn height_stats(&self) -> Option<HeightStats> {
        match &self.work {
            Work::Heights(hf) => Some(hf.stats()),
            Work::Cells { .. } => None,
        }
    }

    /// The face force of the last [`SurfaceForce::compute`] (N m⁻³).
    pub fn force(&self) -> &StaggeredVector {
        &self.force
    }
}

/// `σ κ_f (γ_c − γ_{c−e})/h` on the faces normal to `L::AXIS`, `κ_f = (κ_{c−e} + κ_c)/2`,
/// or with `interface_only` (the interface tolerance) the mean over those of the two
/// cells that are interface cells (both cells' mean where neither is).
fn force_axis<L: FaceLocation>(
    gamma: &CellField,
    kappa: &CellField,
    sigma: f64,
    interface_only: Option<f64>,
    out: &mut Field<L>,
) {
    let axis: Axis = L::AXIS;
    if !gamma.grid().is_active(axis) {
        out.par_set_interior(|_| 0.0);
        return;
    }
    let a = axis.index();
    let inv_h = 1.0 / gamma.grid().h(axis);
    out.par_set_interior(|[i, j, k]| {
        let mut lo = [i, j, k];
        lo[a] -= 1;
        let (g_hi, g_lo) = (gamma.get(i, j, k), gamma.get(lo[0], lo[1], lo[2]));
        let dg = g_hi - g_lo;
        if dg == 0.0 {
            return 0.0;
        }
        let (k_hi, k_lo) = (kappa.get(i, j, k), kappa.get(lo[0], lo[1], lo[2]));
        let kf = match interface_only
            .map(|t| (height::is_interface(g_hi, t), height::is_interface(g_lo, t)))
        {
            Some((true, false)) => k_hi,
            Some((false, true)) => k_lo,
            _ => 0.5 * (k_hi + k_lo),
        };
        sigma * kf * dg * inv_h
    });
}

//! The two-phase (gas–liquid) flow of Li & Li (2017): interface transport, equations
//! (1)–(2), mixture properties (4)–(5) and the momentum equation (3) with a mass flux
//! consistent with the VOF fluxes.
//!
//! [`TwoPhaseModel::step`] advances one step `Δt` in this order:
//!
//! 1. the face volume flux `φ = ε_f^n u^n` of the last projection (divergence-free, or
//!    `−∂ε/∂t`, to the solver tolerance) transports γ with the [`InterfaceScheme`], which
//!    returns the liquid volume flux `F_γ` it used;
//! 2. the face mass flux `m = ρ_g φ + (ρ_l − ρ_g) F_γ` and the control-volume masses
//!    `M^n = ((ρε)^n)_f`, `M* = M^n − Δt ∇·m_cv` ([`crate::momentum::consistent`]);
//! 3. ρ and μ of the cells from γ^{n+1}, equations (4)–(5) ([`Mixture`]), and the face
//!    density `ρ_f` (arithmetic mean of the two cells, the same in `β` and in `ρ_f g`);
//! 4. the momentum predictor in conservative form with `m`, and the projection
//!    ([`FlowModel::step_with_transport`]).
//!
//! Gravity enters as `ρ_f g` on the faces where `∇p` lives, with `ρ_f` from the same
//! interpolation as the pressure coefficient `β = ε_f²/(ρ_f ε_f + Δt K_f)`: a liquid at
//! rest under a gas then stays at rest with `∇p = ρ_f g` face by face, to the solver
//! tolerance, for an interface on cell faces (balanced force). The ghost-fluid form
//! `−(g·x)∇ρ` would also balance a tilted interface better, but it needs the
//! reference-height bookkeeping of a modified pressure at every outlet; the scenes
//! here do not need it yet.
//!
//! Surface tension (off unless [`TwoPhaseModel::set_surface_tension`] gives σ > 0) is
//! the face force `σ κ_f (∇γ)_f` of [`crate::surface_tension`], computed from γ^{n+1}
//! and added to the step's face source, so it sits beside `ρ_f g` in the predictor and
//! is balanced by `∇p` in the same way; its capillary limit joins [`TwoPhaseLimits`].

use sluice_mesh::{
    Axis, Bc, Boundaries, CellField, FaceLocation, Field, Grid, PatchKind, Side, StaggeredVector,
    cell_to_face, fill_ghosts, liquid_fraction_bc,
};

use crate::flux_fit::FluxFit;
use crate::interface::{InterfaceScheme, TransportInfo, TransportInput, liquid_volume};
use crate::momentum::control_volume_mass_change;
use crate::surface_tension::{SurfaceForce, SurfaceTension, capillary_dt};
use crate::timestep::DtLimit;
use crate::{
    AlgebraicParams, AlgebraicScheme, DtLimits, FlowError, FlowModel, FlowParams, Forcing,
    MassTransport, Mixture, StepInfo,
};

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
    /// ([`capillary_dt`]); infinite for σ = 0.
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
/// ([`TwoPhaseModel::state`], [`TwoPhaseModel::restore`]). Everything else (ρ, μ,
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

/// Gas–liquid flow: a [`FlowModel`] whose properties follow γ.
#[derive(Debug)]
pub struct TwoPhaseModel {
    flow: FlowModel,
    mixture: Mixture,
    scheme: Box<dyn InterfaceScheme>,
    gamma: CellField,
    density: CellField,
    viscosity: CellField,
    cell_mass: CellField,
    eps_cell: CellField,
    eps_face: StaggeredVector,
    /// The transport flux's fit to a step's void fractions, built at the first step
    /// with one.
    flux_fit: Option<FluxFit>,
    flux: StaggeredVector,
    liquid_flux: StaggeredVector,
    mass_flux: StaggeredVector,
    mass_old: StaggeredVector,
    mass_new: StaggeredVector,
    surface: Option<SurfaceForce>,
    source: Option<StaggeredVector>,
}

/// Ghost rule of the mass flux: a boundary face keeps its value (normal component),
/// tangential ghosts copy the interior (only an outlet's control volume reads them).
fn mass_flux_rule(component: Axis) -> impl Fn(&PatchKind, Side, f64) -> Bc + Copy {
    move |_, side, _| {
        if side.axis() == component {
            Bc::Extrapolate
        } else {
            Bc::Neumann(0.0)
        }
    }
}

fn zero_gradient(_: &PatchKind, _: Side, _: f64) -> Bc {
    Bc::Neumann(0.0)
}

impl TwoPhaseModel {
    /// A two-phase flow at rest with the initial liquid fraction `gamma` (interior
    /// samples, each in [0, 1]) and the algebraic scheme with `interface` parameters.
    pub fn algebraic(
        grid: &Grid,
        boundaries: Boundaries,
        mixture: Mixture,
        params: FlowParams,
        interface: AlgebraicParams,
        gamma: &CellField,
    ) -> Result<TwoPhaseModel, FlowError> {
        let scheme = Box::new(AlgebraicScheme::new(grid, interface)?);
        TwoPhaseModel::new(grid, boundaries, mixture, params, scheme, gamma)
    }

    /// A two-phase flow at rest with the initial liquid fraction `gamma` and the
    /// geometric (PLIC, Weymouth & Yue) scheme with `interface` parameters.
    pub fn geometric(
        grid: &Grid,
        boundaries: Boundaries,
        mixture: Mixture,
        params: FlowParams,
        interface: crate::GeometricParams,
        gamma: &CellField,
    ) -> Result<TwoPhaseModel, FlowError> {
        let scheme = Box::new(crate::GeometricScheme::new(grid, interface)?);
        TwoPhaseModel::new(grid, boundaries, mixture, params, scheme, gamma)
    }

    /// A two-phase flow at rest with the initial liquid fraction `gamma` and a given
    /// interface scheme. Errors on fluids with ρ ≤ 0 or μ < 0, and on a γ outside [0, 1]
    /// or non-finite (naming the cell).
    pub fn new(
        grid: &Grid,
        boundaries: Boundaries,
        mixture: Mixture,
        params: FlowParams,
        scheme: Box<dyn InterfaceScheme>,
        gamma: &CellField,
    ) -> Result<TwoPhaseModel, FlowError> {
        for (name, f) in [("liquid", mixture.liquid), ("gas", mixture.gas)] {
            if !(f.density > 0.0 && f.density.is_finite() && f.viscosity >= 0.0) {
                return Err(FlowError::InvalidInput(format!(
                    "{name}: density {} kg/m³, viscosity {} Pa s; expected ρ > 0, μ ≥ 0",
                    f.density, f.viscosity
                )));
            }
        }
        gamma.check_same_grid(grid)?;
        check_fraction(gamma, 0.0, "initial liquid fraction")?;
        let flow = FlowModel::new(grid, boundaries, mixture.liquid, params)?;
        let mut m = TwoPhaseModel {
            flow,
            mixture,
            scheme,
            gamma: gamma.clone(),
            density: CellField::zeros(grid),
            viscosity: CellField::zeros(grid),
            cell_mass: CellField::zeros(grid),
            eps_cell: CellField::filled(grid, 1.0),
            eps_face: StaggeredVector::filled(grid, 1.0),
            flux_fit: None,
            flux: StaggeredVector::zeros(grid),
            liquid_flux: StaggeredVector::zeros(grid),
            mass_flux: StaggeredVector::zeros(grid),
            mass_old: StaggeredVector::zeros(grid),
            mass_new: StaggeredVector::zeros(grid),
            surface: None,
            source: None,
        };
        m.update_properties()?;
        Ok(m)
    }

    /// The state to save in a checkpoint (copies of γ, u and p with the time and step).
    /// A coupled run also saves the void fraction of the last step (restored with
    /// [`TwoPhaseModel::set_void_fraction`]) and the flux fit's potential
    /// ([`TwoPhaseModel::flux_fit_potential`]).
    pub fn state(&self) -> FlowState {
        FlowState {
            time: self.flow.time(),
            steps: self.flow.steps(),
            liquid_fraction: self.gamma.clone(),
            velocity: self.flow.velocity().clone(),
            pressure: self.flow.pressure().clone(),
        }
    }

    /// Continues from `state`, saved by [`TwoPhaseModel::state`] from a model built with
    /// the same grid, boundaries, mixture, parameters, scheme and surface tension: the
    /// steps that follow are those the saved run would have taken, bit for bit. Errors on
    /// another grid and on a γ outside [0, 1] by more than round-off (naming the cell); the model is unchanged
    /// on an error.
    pub fn restore(&mut self, state: &FlowState) -> Result<(), FlowError> {
        state.liquid_fraction.check_same_grid(self.flow.grid())?;
        check_fraction(
            &state.liquid_fraction,
            RESTORE_TOLERANCE,
            "restored liquid fraction",
        )?;
        let mut gamma = state.liquid_fraction.clone();
        fill_ghosts(
            &mut gamma,
            self.flow.boundaries(),
            state.time,
            liquid_fraction_bc,
        )?;
        self.flow
            .restore(state.time, state.steps, &state.velocity, &state.pressure)?;
        self.gamma = gamma;
        self.update_properties()
    }

    /// ρ, μ of the cells from γ, handed to the flow.
    fn update_properties(&mut self) -> Result<(), FlowError> {
        let (g, mix) = (&self.gamma, self.mixture);
        self.density
            .par_set_interior(|[i, j, k]| mix.density(g.get(i, j, k)));
        self.viscosity
            .par_set_interior(|[i, j, k]| mix.viscosity(g.get(i, j, k)));
        self.flow.set_properties(&self.density, &self.viscosity)
    }

    /// Sets the surface tension (σ = 0, the default, switches it off and frees its work
    /// fields). Errors as [`SurfaceTension::validate`], and on a contact angle for a
    /// patch the boundaries do not have as a wall ([`SurfaceTension::check_patches`]).
    pub fn set_surface_tension(&mut self, surface: SurfaceTension) -> Result<(), FlowError> {
        surface.validate()?;
        surface.check_patches(self.flow.boundaries())?;
        self.surface = if surface.is_active() {
            Some(
                SurfaceForce::new(self.flow.grid(), surface)?
                    .with_interface_tolerance(self.scheme.interface_tolerance())?,
            )
        } else {
            None
        };
        Ok(())
    }

    /// The surface-tension parameters (σ = 0 when off).
    pub fn surface_tension(&self) -> SurfaceTension {
        self.surface
            .as_ref()
            .map_or_else(SurfaceTension::default, |s| s.params().clone())
    }

    /// The surface force of the last step (curvature, face force), `None` when σ = 0.
    pub fn surface_force(&self) -> Option<&SurfaceForce> {
        self.surface.as_ref()
    }

    /// The flow part (velocity, pressure, properties).
    pub fn flow(&self) -> &FlowModel {
        &self.flow
    }

    /// The liquid fraction γ of the cells (ghosts filled after a step).
    pub fn liquid_fraction(&self) -> &CellField {
        &self.gamma
    }

    /// The mixture.
    pub fn mixture(&self) -> &Mixture {
        &self.mixture
    }

    /// The interface scheme.
    pub fn scheme(&self) -> &dyn InterfaceScheme {
        self.scheme.as_ref()
    }

    /// Liquid volume `Σ ε γ V` (m³) with the fluid fraction of the last step (1 before).
    pub fn liquid_volume(&self) -> f64 {
        liquid_volume(&self.gamma, Some(&self.eps_cell))
    }

    /// Time (s) reached.
    pub fn time(&self) -> f64 {
        self.flow.time()
    }

    /// Sets the void fraction ε of the cells as it is now, before the first step of a
    /// coupled run (each step then takes ε from its [`Forcing`]): the liquid volume
    /// `Σ εγV` counts it from the start. Errors on another grid or ε outside (0, 1].
    pub fn set_void_fraction(&mut self, eps: &CellField) -> Result<(), FlowError> {
        if let Some((cell, e)) = eps.find_interior(|e| !(e > 0.0 && e <= 1.0)) {
            return Err(FlowError::InvalidInput(format!(
                "void fraction {e} at cell {cell:?}; expected 0 < ε ≤ 1"
            )));
        }
        self.eps_cell.copy_from(eps)?;
        let (t, boundaries) = (self.flow.time(), self.flow.boundaries().clone());
        fill_ghosts(&mut self.eps_cell, &boundaries, t, zero_gradient)?;
        cell_to_face(&self.eps_cell, &mut self.eps_face)?;
        Ok(())
    }

    /// The potential ψ of the last fit of the transport flux to a step's void fractions
    /// (`∇²ψ = −(ε^{n+1} − ε^n)/Δt − ∇·φ`, which [`TwoPhaseModel::step`] solves so that
    /// γ = 1 stays 1 among moving particles), the warm start of the next fit's solve; `None` before the first step with a void fraction. With
    /// [`TwoPhaseModel::state`] and the void fraction
    /// ([`TwoPhaseModel::set_void_fraction`]) it is what a coupled run's checkpoint
    /// saves of the model.
    pub fn flux_fit_potential(&self) -> Option<&CellField> {
        self.flux_fit.as_ref().map(FluxFit::potential)
    }

    /// Sets ψ, saved by [`TwoPhaseModel::flux_fit_potential`] from a model built the
    /// same way, so the next fit starts where the saved run's would have (building the
    /// fit if this model has not taken a step with a void fraction yet). Errors on
    /// another grid, a non-finite ψ (naming the cell), or outlets at different pressures
    /// (as the first step with a void fraction would).
    pub fn restore_flux_fit_potential(&mut self, psi: &CellField) -> Result<(), FlowError> {
        psi.check_same_grid(self.flow.grid())?;
        if let Some((cell, v)) = psi.find_interior(|v| !v.is_finite()) {
            return Err(FlowError::InvalidInput(format!(
                "flux-fit potential {v} at cell {cell:?}; expected a finite value"
            )));
        }
        let boundaries = self.flow.boundaries().clone();
        if self.flux_fit.is_none() {
            let params = self.flow.params().pressure;
            self.flux_fit = Some(FluxFit::new(self.flow.grid(), &boundaries, params)?);
        }
        self.flux_fit
            .as_mut()
            .expect("built above")
            .set_potential(psi, &boundaries)
    }

    /// Sets the face velocity (e.g. an initial stream); see [`FlowModel::set_velocity`].
    pub fn set_velocity(&mut self, u: &sluice_mesh::FaceVelocity) -> Result<(), FlowError> {
        self.flow.set_velocity(u)
    }

    /// The limits of the next step: the flow's, the interface scheme's (with the face
    /// flux `ε_f u` of the current state) and the capillary one.
    pub fn max_dt(&mut self) -> TwoPhaseLimits {
        self.volume_flux();
        let grid = self.flow.grid();
        let h = Axis::ALL
            .into_iter()
            .filter(|a| grid.is_active(*a))
            .map(|a| grid.h(a))
            .fold(f64::INFINITY, f64::min);
        let sigma = self.surface_tension().coefficient;
        TwoPhaseLimits {
            flow: self.flow.max_dt(),
            interface: self.scheme.max_dt(&self.flux, Some(&self.eps_cell)),
            capillary: DtLimit {
                name: "capillary",
                dt: capillary_dt(&self.mixture, sigma, h),
            },
        }
    }

    /// `φ = ε_f u` from the flow velocity and the stored face fluid fraction.
    fn volume_flux(&mut self) {
        let (u, e) = (self.flow.velocity(), &self.eps_face);
        self.flux
            .x
            .par_set_interior(|[i, j, k]| e.x.get(i, j, k) * u.x.get(i, j, k));
        self.flux
            .y
            .par_set_interior(|[i, j, k]| e.y.get(i, j, k) * u.y.get(i, j, k));
        self.flux
            .z
            .par_set_interior(|[i, j, k]| e.z.get(i, j, k) * u.z.get(i, j, k));
    }

    /// Advances one step of `dt` seconds.
    pub fn step(&mut self, dt: f64, forcing: &Forcing<'_>) -> Result<TwoPhaseStepInfo, FlowError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "time step {dt} s; expected a positive finite number"
            )));
        }
        let t = self.flow.time();
        let step = self.flow.steps();
        let boundaries = self.flow.boundaries().clone();
        if let Some(vf) = forcing.void_fraction {
            self.eps_cell.copy_from(vf.old)?;
            fill_ghosts(&mut self.eps_cell, &boundaries, t, zero_gradient)?;
            cell_to_face(&self.eps_cell, &mut self.eps_face)?;
        }
        self.volume_flux();
        // (ρε)^n of the cells and the control volumes.
        {
            let (g, e, mix) = (&self.gamma, &self.eps_cell, self.mixture);
            self.cell_mass
                .par_set_interior(|[i, j, k]| mix.density(g.get(i, j, k)) * e.get(i, j, k));
        }
        fill_ghosts(&mut self.cell_mass, &boundaries, t, zero_gradient)?;
        cell_to_face(&self.cell_mass, &mut self.mass_old)?;
        // The flux of the last projection fits the previous step's pair of void
        // fractions; fitted to this step's ([`crate::flux_fit`]), γ = 1 stays 1 among
        // moving particles and Σ εγV is conserved.
        if let Some(vf) = forcing.void_fraction {
            if self.flux_fit.is_none() {
                let params = self.flow.params().pressure;
                self.flux_fit = Some(FluxFit::new(self.flow.grid(), &boundaries, params)?);
            }
            let fit = self.flux_fit.as_mut().expect("built above");
            fit.apply(&mut self.flux, vf.old, vf.new, &boundaries, dt, step)?;
            // The velocity takes the same potential correction, u = φ/ε_f, so the
            // momentum is advected by the mass flux of the velocity it carries.
            let (flux, e) = (&self.flux, &self.eps_face);
            let u = fit.velocity_mut();
            u.x.par_set_interior(|[i, j, k]| flux.x.get(i, j, k) / e.x.get(i, j, k));
            u.y.par_set_interior(|[i, j, k]| flux.y.get(i, j, k) / e.y.get(i, j, k));
            u.z.par_set_interior(|[i, j, k]| flux.z.get(i, j, k) / e.z.get(i, j, k));
            let u = std::mem::replace(fit.velocity_mut(), StaggeredVector::zeros(self.flow.grid()));
            self.flow.set_velocity(&u)?;
            *self.flux_fit.as_mut().expect("built above").velocity_mut() = u;
        }
        let input = TransportInput {
            flux: &self.flux,
            void_fraction: forcing.void_fraction,
            boundaries: &boundaries,
            time: t,
            step,
        };
        let interface = self
            .scheme
            .advance(&mut self.gamma, &input, dt, &mut self.liquid_flux)?;
        let (rg, dr) = (
            self.mixture.gas.density,
            self.mixture.liquid.density - self.mixture.gas.density,
        );
        mass_flux_axis(
            &self.flux.x,
            &self.liquid_flux.x,
            rg,
            dr,
            &mut self.mass_flux.x,
        );
        mass_flux_axis(
            &self.flux.y,
            &self.liquid_flux.y,
            rg,
            dr,
            &mut self.mass_flux.y,
        );
        mass_flux_axis(
            &self.flux.z,
            &self.liquid_flux.z,
            rg,
            dr,
            &mut self.mass_flux.z,
        );
        fill_ghosts(
            &mut self.mass_flux.x,
            &boundaries,
            t,
            mass_flux_rule(Axis::X),
        )?;
        fill_ghosts(
            &mut self.mass_flux.y,
            &boundaries,
            t,
            mass_flux_rule(Axis::Y),
        )?;
        fill_ghosts(
            &mut self.mass_flux.z,
            &boundaries,
            t,
            mass_flux_rule(Axis::Z),
        )?;
        control_volume_mass_change(&self.mass_flux, &mut self.mass_new);
        let m_old = &self.mass_old;
        self.mass_new.x.par_for_each_interior_mut(|[i, j, k], v| {
            *v = m_old.x.get(i, j, k) - dt * *v;
        });
        self.mass_new.y.par_for_each_interior_mut(|[i, j, k], v| {
            *v = m_old.y.get(i, j, k) - dt * *v;
        });
        self.mass_new.z.par_for_each_interior_mut(|[i, j, k], v| {
            *v = m_old.z.get(i, j, k) - dt * *v;
        });
        check_positive(&self.mass_new, step)?;
        if let Some(vf) = forcing.void_fraction {
            self.eps_cell.copy_from(vf.new)?;
            fill_ghosts(&mut self.eps_cell, &boundaries, t + dt, zero_gradient)?;
            cell_to_face(&self.eps_cell, &mut self.eps_face)?;
        }
        self.update_properties()?;
        let transport = MassTransport {
            mass_flux: &self.mass_flux,
            mass_old: &self.mass_old,
            mass_new: &self.mass_new,
        };
        let mut forcing = *forcing;
        if let Some(surface) = self.surface.as_mut() {
            let force = surface.compute(&self.gamma, &boundaries, t + dt)?;
            forcing.source = Some(match forcing.source {
                None => force,
                Some(user) => {
                    user.x.check_same_grid(force.grid())?;
                    let sum = self
                        .source
                        .get_or_insert_with(|| StaggeredVector::zeros(force.grid()));
                    add_into(user, force, sum);
                    sum
                }
            });
        }
        let flow = self
            .flow
            .step_with_transport(dt, &forcing, Some(transport))?;
        Ok(TwoPhaseStepInfo { flow, interface })
    }
}

/// How far a restored γ may lie outside [0, 1]: the schemes keep γ bounded to round-off
/// (1e-12), so a saved state may hold 1 + 1e-13; anything further is not a state of a
/// run.
const RESTORE_TOLERANCE: f64 = 1e-9;

/// Errors on the first cell of `gamma` outside [−tol, 1 + tol] (or not a number), with
/// `what`.
fn check_fraction(gamma: &CellField, tol: f64, what: &str) -> Result<(), FlowError> {
    let mut bad = None;
    gamma.for_each_interior(|ijk, g| {
        if bad.is_none() && !(-tol..=1.0 + tol).contains(&g) {
            bad = Some((ijk, g));
        }
    });
    match bad {
        Some((ijk, g)) => Err(FlowError::InvalidInput(format!(
            "{what} {g} at cell {ijk:?}; expected 0 ≤ γ ≤ 1"
        ))),
        None => Ok(()),
    }
}

/// `out = a + b` on every interior face.
fn add_into(a: &StaggeredVector, b: &StaggeredVector, out: &mut StaggeredVector) {
    out.x
        .par_set_interior(|[i, j, k]| a.x.get(i, j, k) + b.x.get(i, j, k));
    out.y
        .par_set_interior(|[i, j, k]| a.y.get(i, j, k) + b.y.get(i, j, k));
    out.z
        .par_set_interior(|[i, j, k]| a.z.get(i, j, k) + b.z.get(i, j, k));
}

fn mass_flux_axis<L: FaceLocation>(
    phi: &Field<L>,
    liquid: &Field<L>,
    rho_gas: f64,
    delta_rho: f64,
    out: &mut Field<L>,
) {
    out.par_rows_mut(|j, k, row| {
        let n = row.len();
        let (phi, liquid) = (phi.line(0, j, k, n), liquid.line(0, j, k, n));
        for (i, v) in row.iter_mut().enumerate() {
            *v = rho_gas * phi[i] + delta_rho * liquid[i];
        }
    });
}

/// The control-volume masses after the step must stay positive: a step far beyond the
/// interface limit would empty a control volume.
fn check_positive(m: &StaggeredVector, step: u64) -> Result<(), FlowError> {
    let bad = |v: f64| !(v > 0.0 && v.is_finite());
    let found =
        m.x.find_interior(bad)
            .or_else(|| m.y.find_interior(bad))
            .or_else(|| m.z.find_interior(bad));
    match found {
        None => Ok(()),
        Some((sample, value)) if !value.is_finite() => Err(FlowError::NonFinite {
            field: "control-volume mass",
            sample,
            step,
            value,
        }),
        Some((sample, value)) => Err(FlowError::InvalidInput(format!(
            "step {step}: control-volume mass {value} kg/m³ at face {sample:?}; the time step is too large"
        ))),
    }
}

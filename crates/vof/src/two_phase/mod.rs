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

mod info;
mod mass;
mod state;

pub use info::{FlowState, TwoPhaseLimits, TwoPhaseStepInfo};

use sluice_mesh::{
    Boundaries, CellField, Grid, StaggeredVector, cell_to_face, fill_ghosts, zero_gradient_bc,
};

use crate::flux_fit::FluxFit;
use crate::interface::{InterfaceScheme, TransportInput};
use crate::momentum::control_volume_mass_change;
use crate::surface_tension::SurfaceForce;
use crate::{
    AlgebraicParams, AlgebraicScheme, FlowError, FlowModel, FlowParams, Forcing, MassTransport,
    Mixture,
};
use mass::{MassAfter, MassStep, Product, add_into, check_positive};
use state::check_fraction;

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
        let mut flow = FlowModel::new(grid, boundaries, mixture.liquid, params)?;
        flow.set_backflow_mixture(mixture);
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

    /// ρ, μ of the cells from γ, handed to the flow.
    fn update_properties(&mut self) -> Result<(), FlowError> {
        let (g, mix) = (&self.gamma, self.mixture);
        self.density
            .par_set_interior(|[i, j, k]| mix.density(g.get(i, j, k)));
        self.viscosity
            .par_set_interior(|[i, j, k]| mix.viscosity(g.get(i, j, k)));
        self.flow.set_properties(&self.density, &self.viscosity)
    }

    /// `φ = ε_f u` from the flow velocity and the stored face fluid fraction.
    fn volume_flux(&mut self) {
        StaggeredVector::visit_axes(&mut Product {
            a: &self.eps_face,
            b: self.flow.velocity(),
            out: &mut self.flux,
        });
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
            fill_ghosts(&mut self.eps_cell, &boundaries, t, zero_gradient_bc)?;
            cell_to_face(&self.eps_cell, &mut self.eps_face)?;
        }
        self.volume_flux();
        // (ρε)^n of the cells and the control volumes.
        {
            let (g, e, mix) = (&self.gamma, &self.eps_cell, self.mixture);
            self.cell_mass
                .par_set_interior(|[i, j, k]| mix.density(g.get(i, j, k)) * e.get(i, j, k));
        }
        fill_ghosts(&mut self.cell_mass, &boundaries, t, zero_gradient_bc)?;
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
        let mut mass = MassStep {
            flux: &self.flux,
            liquid_flux: &self.liquid_flux,
            rho_gas: rg,
            delta_rho: dr,
            boundaries: &boundaries,
            time: t,
            mass_flux: &mut self.mass_flux,
            result: Ok(()),
        };
        StaggeredVector::visit_axes(&mut mass);
        mass.result?;
        control_volume_mass_change(&self.mass_flux, &mut self.mass_new);
        StaggeredVector::visit_axes(&mut MassAfter {
            mass_old: &self.mass_old,
            dt,
            mass_new: &mut self.mass_new,
        });
        check_positive(&self.mass_new, step)?;
        if let Some(vf) = forcing.void_fraction {
            self.eps_cell.copy_from(vf.new)?;
            fill_ghosts(&mut self.eps_cell, &boundaries, t + dt, zero_gradient_bc)?;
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

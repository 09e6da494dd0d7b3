//! The incompressible flow model: state, inputs and one step of the projection method.
//!
//! [`FlowModel::step`] advances the face velocity and the pressure by one step `Δt` in
//! this order (see [`crate::projection`] for the equations): ghosts of `u^n` at `t` →
//! advection and viscous terms → predictor `u*` on the unknown faces → ghosts of `u*`
//! at `t + Δt` (walls, inlets: the prescribed normal velocity; outlets keep their
//! predicted face) → pressure coefficient `β` (refreshed only when ρ, ε or `K` change) →
//! right-hand side `(∇·(ε_f u*) − S)/Δt` → PCG → correction → ghosts at `t + Δt` →
//! checks for non-finite values. The model owns no time loop: the caller picks `Δt`
//! from [`FlowModel::max_dt`] and, with other components, through
//! [`crate::TimeStepControl`].
//!
//! Velocity boundary conditions come from the mesh's ghost fill with the mesh's
//! [`velocity_bc`](sluice_mesh::velocity_bc) rule (the normal velocity on a pressure
//! outlet is a solver unknown that [`Bc::Extrapolate`](sluice_mesh::Bc::Extrapolate)
//! keeps, so the outflow and any backflow follow from the pressure), with two additions:
//! the tangential velocity of a no-slip wall may be set per side
//! ([`FlowParams::wall_velocity`], a moving lid), and a pressure outlet takes the
//! total-pressure condition where fluid flows back in (`outlet.rs`: the face pressure
//! `p₀ − ½ρu_n²` in the pressure solve and its ghosts, zero tangential velocity on
//! inflow faces).

mod boundary;
mod checks;
mod inputs;
mod state;

pub use checks::MAX_VOLUME_SOURCE;
pub use inputs::{FlowParams, Forcing, MassTransport, StepInfo, VoidFraction};

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceVelocity, Grid, StaggeredVector, cell_to_face, divergence,
    face_gradient, fill_ghosts, fill_ghosts_at, zero_gradient_bc,
};

use crate::momentum::{advection, mass_flux_advection, viscous};
use crate::outlet::Outlets;
use crate::projection::{
    PredictorTerms, correct, face_flux, predict, pressure_coefficient, unknown_faces,
};
use crate::{FlowError, Fluid, Mixture, PcgSolver, PoissonOperator, PressureSolver};
use boundary::{fill_face_ghosts, superficial_inlets};
use checks::{max_diff, volume_source};

/// An incompressible (variable-density-ready) flow on a MAC grid.
#[derive(Debug)]
pub struct FlowModel {
    grid: Grid,
    boundaries: Boundaries,
    params: FlowParams,
    time: f64,
    steps: u64,
    velocity: FaceVelocity,
    pressure: CellField,
    density: CellField,
    viscosity: CellField,
    rho_face: StaggeredVector,
    /// [`viscous_rate`] of the current properties (s⁻¹).
    viscous_stiffness: f64,
    coefficients_dirty: bool,
    mask: StaggeredVector,
    adv: FaceVelocity,
    visc: FaceVelocity,
    star: FaceVelocity,
    beta: StaggeredVector,
    grad: StaggeredVector,
    flux: FaceVelocity,
    eps_cell: [CellField; 2],
    eps_face: [StaggeredVector; 2],
    div: CellField,
    rhs: CellField,
    solver: Box<dyn PressureSolver>,
    /// The pressure-outlet faces' backflow state ([`crate::outlet`]).
    outlets: Outlets,
    /// The two fluids of a two-phase flow, whose mixture density at an outlet's
    /// `backflow_liquid_fraction` is the density of its backflow; `None` for one fluid.
    backflow_mixture: Option<Mixture>,
}

impl FlowModel {
    /// A fluid at rest with uniform properties `fluid`, pressure zero, solver from
    /// `params.pressure` (a [`PcgSolver`]).
    pub fn new(
        grid: &Grid,
        boundaries: Boundaries,
        fluid: Fluid,
        params: FlowParams,
    ) -> Result<FlowModel, FlowError> {
        if !boundaries.fits(grid) {
            return Err(FlowError::InvalidInput(format!(
                "boundaries do not fit the {:?} grid",
                grid.cells()
            )));
        }
        if !(fluid.density > 0.0 && fluid.viscosity >= 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "fluid density {} kg/m³ and viscosity {} Pa s; expected ρ > 0, μ ≥ 0",
                fluid.density, fluid.viscosity
            )));
        }
        let op = PoissonOperator::new(grid, &boundaries)?;
        let solver = Box::new(PcgSolver::new(op, params.pressure));
        FlowModel::with_solver(grid, boundaries, fluid, params, solver)
    }

    /// As [`FlowModel::new`] with a given pressure solver (built for `grid`).
    pub fn with_solver(
        grid: &Grid,
        boundaries: Boundaries,
        fluid: Fluid,
        params: FlowParams,
        solver: Box<dyn PressureSolver>,
    ) -> Result<FlowModel, FlowError> {
        if solver.operator().grid() != grid {
            return Err(FlowError::InvalidInput(
                "the pressure solver was built for another grid".into(),
            ));
        }
        let mut mask = StaggeredVector::zeros(grid);
        unknown_faces(&boundaries, &mut mask);
        let outlets = Outlets::new(grid, &boundaries);
        let mut m = FlowModel {
            grid: grid.clone(),
            boundaries,
            params,
            time: 0.0,
            steps: 0,
            velocity: FaceVelocity::zeros(grid),
            pressure: CellField::zeros(grid),
            density: CellField::filled(grid, fluid.density),
            viscosity: CellField::filled(grid, fluid.viscosity),
            rho_face: StaggeredVector::filled(grid, fluid.density),
            viscous_stiffness: 0.0,
            coefficients_dirty: true,
            mask,
            adv: FaceVelocity::zeros(grid),
            visc: FaceVelocity::zeros(grid),
            star: FaceVelocity::zeros(grid),
            beta: StaggeredVector::zeros(grid),
            grad: StaggeredVector::zeros(grid),
            flux: FaceVelocity::zeros(grid),
            eps_cell: [CellField::filled(grid, 1.0), CellField::filled(grid, 1.0)],
            eps_face: [
                StaggeredVector::filled(grid, 1.0),
                StaggeredVector::filled(grid, 1.0),
            ],
            div: CellField::zeros(grid),
            rhs: CellField::zeros(grid),
            solver,
            outlets,
            backflow_mixture: None,
        };
        m.fill_velocity_ghosts(0.0)?;
        m.update_viscous_stiffness();
        Ok(m)
    }

    fn fill_velocity_ghosts(&mut self, t: f64) -> Result<(), FlowError> {
        fill_face_ghosts(
            &mut self.velocity,
            &self.boundaries,
            &self.outlets,
            self.params.wall_velocity,
            t,
        )
    }

    fn fill_star_ghosts(&mut self, t: f64) -> Result<(), FlowError> {
        fill_face_ghosts(
            &mut self.star,
            &self.boundaries,
            &self.outlets,
            self.params.wall_velocity,
            t,
        )
    }

    /// Sets the fluids whose mixture gives the density of an outlet's backflow (a
    /// two-phase flow); without it the backflow has the boundary face's density.
    pub(crate) fn set_backflow_mixture(&mut self, mixture: Mixture) {
        self.backflow_mixture = Some(mixture);
    }

    /// Refuses a step whose void fraction changes its volume in a sealed domain
    /// ([`FlowError::VolumeSource`]).
    fn check_volume_source(&self) -> Result<(), FlowError> {
        volume_source(&self.boundaries, &self.grid, &self.eps_cell, self.steps)
    }

    /// Advances one step of `dt` seconds with the optional `forcing`.
    pub fn step(&mut self, dt: f64, forcing: &Forcing<'_>) -> Result<StepInfo, FlowError> {
        self.step_with_transport(dt, forcing, None)
    }

    /// As [`FlowModel::step`], with the momentum advected by the mass flux of `transport`
    /// in conservative form when given ([`MassTransport`]; the two-phase step).
    pub fn step_with_transport(
        &mut self,
        dt: f64,
        forcing: &Forcing<'_>,
        transport: Option<MassTransport<'_>>,
    ) -> Result<StepInfo, FlowError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "time step {dt} s; expected a positive finite number"
            )));
        }
        let t_new = self.time + dt;
        self.fill_velocity_ghosts(self.time)?;
        let with_eps = if let Some(vf) = forcing.void_fraction {
            for (c, src) in [vf.old, vf.new].into_iter().enumerate() {
                self.eps_cell[c].copy_from(src)?;
                fill_ghosts(
                    &mut self.eps_cell[c],
                    &self.boundaries,
                    self.time,
                    zero_gradient_bc,
                )?;
                cell_to_face(&self.eps_cell[c], &mut self.eps_face[c])?;
            }
            self.check_volume_source()?;
            superficial_inlets(&mut self.velocity, &self.eps_face[0], &self.boundaries);
            true
        } else {
            false
        };
        for f in [forcing.source, forcing.implicit].into_iter().flatten() {
            f.x.check_same_grid(&self.grid)?;
        }
        if let Some(tr) = transport {
            tr.mass_flux.x.check_same_grid(&self.grid)?;
            tr.mass_old.x.check_same_grid(&self.grid)?;
            tr.mass_new.x.check_same_grid(&self.grid)?;
            mass_flux_advection(
                &self.velocity,
                tr.mass_flux,
                self.params.advection,
                &mut self.adv,
            );
        } else {
            advection(
                &self.velocity,
                with_eps.then_some(&self.eps_cell[0]),
                self.params.advection,
                &mut self.adv,
            );
        }
        viscous(&self.velocity, &self.viscosity, &mut self.visc);
        let eps_pair = with_eps.then_some((&self.eps_face[0], &self.eps_face[1]));
        let terms = PredictorTerms {
            advection: &self.adv,
            viscous: &self.visc,
            density: &self.rho_face,
            gravity: self.params.gravity,
            formulation: self.params.formulation,
            source: forcing.source,
            implicit: forcing.implicit,
            eps: eps_pair,
            mask: &self.mask,
            mass: transport.map(|t| (t.mass_old, t.mass_new)),
        };
        predict(&self.velocity, &terms, dt, &mut self.star)?;
        self.check_finite_star()?;
        self.fill_star_ghosts(t_new)?;
        if with_eps {
            superficial_inlets(&mut self.star, &self.eps_face[1], &self.boundaries);
        }

        let eps_new = with_eps.then_some(&self.eps_face[1]);
        if self.coefficients_dirty || with_eps || forcing.implicit.is_some() {
            pressure_coefficient(
                &self.rho_face,
                forcing.implicit,
                eps_new,
                self.params.formulation,
                dt,
                &mut self.beta,
            );
            self.solver
                .refresh(&self.beta, &self.boundaries, t_new)
                .map_err(|source| FlowError::Pressure {
                    step: self.steps,
                    source,
                })?;
            self.coefficients_dirty = false;
        }
        if self.outlets.any() {
            self.outlets.set_pressure(
                &self.boundaries,
                &self.rho_face,
                self.backflow_mixture.as_ref(),
            );
            let outlets = &self.outlets;
            self.solver
                .set_boundary_pressure(&|side, t| outlets.pressure_at(side, t));
        }
        flux_divergence(&self.star, eps_new, &mut self.flux, &mut self.div)?;
        let (inv_dt, e0, e1) = (1.0 / dt, &self.eps_cell[0], &self.eps_cell[1]);
        let div = &self.div;
        self.rhs.par_set_interior(|[i, j, k]| {
            let source = if with_eps {
                -(e1.get(i, j, k) - e0.get(i, j, k)) * inv_dt
            } else {
                0.0
            };
            (div.get(i, j, k) - source) * inv_dt
        });
        let info = self
            .solver
            .solve(&self.rhs, &mut self.pressure)
            .map_err(|source| FlowError::Pressure {
                step: self.steps,
                source,
            })?;
        fill_ghosts_at(
            &mut self.pressure,
            &self.boundaries,
            t_new,
            self.outlets.pressure_rule(),
        )?;
        face_gradient(&self.pressure, &mut self.grad)?;
        // Keep u^n in `adv` for the steady-state residual.
        self.adv.x.copy_from(&self.velocity.x)?;
        self.adv.y.copy_from(&self.velocity.y)?;
        self.adv.z.copy_from(&self.velocity.z)?;
        correct(
            &self.star,
            &self.grad,
            &self.beta,
            eps_new,
            &self.mask,
            dt,
            &mut self.velocity,
        );
        self.outlets.read_velocity(&self.boundaries, &self.velocity);
        fill_face_ghosts(
            &mut self.velocity,
            &self.boundaries,
            &self.outlets,
            self.params.wall_velocity,
            t_new,
        )?;
        if with_eps {
            superficial_inlets(&mut self.velocity, &self.eps_face[1], &self.boundaries);
        }
        flux_divergence(&self.velocity, eps_new, &mut self.flux, &mut self.div)?;
        let (e0, e1) = (&self.eps_cell[0], &self.eps_cell[1]);
        let max_divergence = {
            let mut m: f64 = 0.0;
            self.div.for_each_interior(|[i, j, k], d| {
                let s = if with_eps {
                    -(e1.get(i, j, k) - e0.get(i, j, k)) * inv_dt
                } else {
                    0.0
                };
                m = m.max((d - s).abs());
            });
            m
        };
        self.check_finite()?;
        let max_speed = self
            .velocity
            .x
            .interior_max_abs()
            .max(self.velocity.y.interior_max_abs())
            .max(self.velocity.z.interior_max_abs());
        let mut max_acceleration: f64 = 0.0;
        for axis in Axis::ALL {
            let d = match axis {
                Axis::X => max_diff(&self.velocity.x, &self.adv.x),
                Axis::Y => max_diff(&self.velocity.y, &self.adv.y),
                Axis::Z => max_diff(&self.velocity.z, &self.adv.z),
            };
            max_acceleration = max_acceleration.max(d * inv_dt);
        }
        self.time = t_new;
        self.steps += 1;
        Ok(StepInfo {
            time: t_new,
            dt,
            pressure: info,
            max_divergence,
            max_speed,
            max_acceleration,
        })
    }
}

/// `div = ∇·(ε_f u)` (`ε_f = 1` when `eps` is `None`).
fn flux_divergence(
    u: &FaceVelocity,
    eps: Option<&StaggeredVector>,
    flux: &mut FaceVelocity,
    div: &mut CellField,
) -> Result<(), FlowError> {
    match eps {
        Some(e) => {
            face_flux(u, e, flux);
            divergence(flux, div)?;
        }
        None => divergence(u, div)?,
    }
    Ok(())
}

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
//! [`velocity_bc`] rule (the normal velocity on a pressure outlet is a solver unknown
//! that [`Bc::Extrapolate`] keeps, so the outflow and any backflow follow from the
//! pressure), with one addition: the tangential velocity of a no-slip wall may be set
//! per side ([`FlowParams::wall_velocity`], a moving lid).

use sluice_mesh::{
    Axis, Bc, Boundaries, CellField, FaceVelocity, Field, Grid, Location, PatchKind, Side,
    StaggeredVector, cell_to_face, divergence, face_gradient, fill_ghosts, pressure_bc,
    velocity_bc,
};

use crate::momentum::{AdvectionScheme, advection, mass_flux_advection, viscous, viscous_rate};
use crate::projection::{
    PredictorTerms, correct, face_flux, predict, pressure_coefficient, unknown_faces,
};
use crate::timestep::{DtLimit, DtLimits};
use crate::{
    FlowError, Fluid, Formulation, PcgSolver, PoissonOperator, PressureSolver, SolveInfo,
    SolveParams,
};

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
    /// Tangential velocity (m s⁻¹) of the no-slip walls of each side, in [`Side::ALL`]
    /// order (the component normal to the side is ignored): a lid-driven cavity moves
    /// its `ZMax` wall.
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

/// Makes the prescribed speed of every velocity-inlet face a superficial one: the face
/// velocity becomes `speed / ε_face`, the interstitial speed, so that the volume flux
/// `ε u A` through the face is `speed × A`, the gas flow a fluidised bed is run at,
/// whether or not particles lie on the inlet. Without particles (ε = 1) nothing changes.
fn superficial_inlets(u: &mut StaggeredVector, eps: &StaggeredVector, b: &Boundaries) {
    use sluice_mesh::Side;
    for side in Side::ALL {
        match side.axis() {
            Axis::X => superficial_side(&mut u.x, &eps.x, b, side),
            Axis::Y => superficial_side(&mut u.y, &eps.y, b, side),
            Axis::Z => superficial_side(&mut u.z, &eps.z, b, side),
        }
    }
}

/// [`superficial_inlets`] on the boundary faces of `side`, for the velocity component
/// `u` normal to it and its face void fraction `eps`.
fn superficial_side<L: sluice_mesh::Location>(
    u: &mut sluice_mesh::Field<L>,
    eps: &sluice_mesh::Field<L>,
    b: &Boundaries,
    side: sluice_mesh::Side,
) {
    let axis = side.axis();
    let n = u.grid().cells();
    if !u.grid().is_active(axis) {
        return;
    }
    let [ta, tb] = axis.others();
    let face = if side.is_max() { n[axis.index()] } else { 0 } as isize;
    for t1 in 0..n[tb.index()] {
        for t0 in 0..n[ta.index()] {
            if !matches!(
                b.kind_at(side, [t0, t1]),
                sluice_mesh::PatchKind::VelocityInlet { .. }
            ) {
                continue;
            }
            let mut ijk = [0isize; 3];
            ijk[axis.index()] = face;
            ijk[ta.index()] = t0 as isize;
            ijk[tb.index()] = t1 as isize;
            let [i, j, k] = ijk;
            *u.get_mut(i, j, k) /= eps.get(i, j, k);
        }
    }
}

/// The largest change of the void fraction's volume over a step, relative to the
/// particles' volume `Σ (1 − ε) V`, that a domain sealed by walls and periodic sides
/// accepts. The mixture is incompressible, so in a sealed domain `Σ ∂ε/∂t V` is zero
/// but for the caps of particles pressed into a wall by their DEM contacts, which lie
/// outside the grid: their change is a few 1e-7 of the particles' volume per step in a
/// suspension of 1 mm beads against the walls (overlaps of ~1e-3 d). 1e-5 passes that
/// and stops a void fraction that loses volume or a source from outside, which removing
/// the mean of the pressure equation's right-hand side would hide.
pub const MAX_VOLUME_SOURCE: f64 = 1e-5;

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
}

/// The ghost rule of velocity component `component`.
fn flow_velocity_rule(
    component: Axis,
    wall: [[f64; 3]; 6],
) -> impl Fn(&PatchKind, Side, f64) -> Bc + Copy {
    move |kind, side, t| match kind {
        PatchKind::NoSlipWall if side.axis() != component => {
            Bc::Dirichlet(wall[side as usize][component.index()])
        }
        _ => velocity_bc(component)(kind, side, t),
    }
}

fn zero_gradient(_: &PatchKind, _: Side, _: f64) -> Bc {
    Bc::Neumann(0.0)
}

/// A field name and its first non-finite sample, if any.
type Check = (&'static str, Option<([isize; 3], f64)>);

fn first_non_finite<L: Location>(f: &Field<L>) -> Option<([isize; 3], f64)> {
    // One serial pass, no allocation (the mesh's parallel sum collects slab sums).
    f.find_interior(|v| !v.is_finite())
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
        };
        m.fill_velocity_ghosts(0.0)?;
        m.update_viscous_stiffness();
        Ok(m)
    }

    fn fill_velocity_ghosts(&mut self, t: f64) -> Result<(), FlowError> {
        let w = self.params.wall_velocity;
        let b = &self.boundaries;
        fill_ghosts(&mut self.velocity.x, b, t, flow_velocity_rule(Axis::X, w))?;
        fill_ghosts(&mut self.velocity.y, b, t, flow_velocity_rule(Axis::Y, w))?;
        fill_ghosts(&mut self.velocity.z, b, t, flow_velocity_rule(Axis::Z, w))?;
        Ok(())
    }

    fn fill_star_ghosts(&mut self, t: f64) -> Result<(), FlowError> {
        let w = self.params.wall_velocity;
        let b = &self.boundaries;
        fill_ghosts(&mut self.star.x, b, t, flow_velocity_rule(Axis::X, w))?;
        fill_ghosts(&mut self.star.y, b, t, flow_velocity_rule(Axis::Y, w))?;
        fill_ghosts(&mut self.star.z, b, t, flow_velocity_rule(Axis::Z, w))?;
        Ok(())
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The boundaries.
    pub fn boundaries(&self) -> &Boundaries {
        &self.boundaries
    }

    /// The parameters.
    pub fn params(&self) -> &FlowParams {
        &self.params
    }

    /// Time (s) reached.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The face velocity (m s⁻¹), ghosts filled.
    pub fn velocity(&self) -> &FaceVelocity {
        &self.velocity
    }

    /// The pressure (Pa), ghosts filled after a step.
    pub fn pressure(&self) -> &CellField {
        &self.pressure
    }

    /// The cell density (kg m⁻³).
    pub fn density(&self) -> &CellField {
        &self.density
    }

    /// The cell viscosity (Pa s).
    pub fn viscosity(&self) -> &CellField {
        &self.viscosity
    }

    /// Sets the face velocity (interior samples; ghosts are refilled at the model time).
    pub fn set_velocity(&mut self, u: &FaceVelocity) -> Result<(), FlowError> {
        self.velocity.x.copy_from(&u.x)?;
        self.velocity.y.copy_from(&u.y)?;
        self.velocity.z.copy_from(&u.z)?;
        self.fill_velocity_ghosts(self.time)
    }

    /// Restores the time, the step count, the face velocity and the pressure of a state
    /// saved from a model of the same grid and boundaries (a checkpoint): ghosts are
    /// refilled for `time` and the pressure coefficients are marked for refresh, so the
    /// next step is the one the saved run took. Errors on another grid or a negative or
    /// non-finite time.
    pub fn restore(
        &mut self,
        time: f64,
        steps: u64,
        velocity: &FaceVelocity,
        pressure: &CellField,
    ) -> Result<(), FlowError> {
        if !(time.is_finite() && time >= 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "restored time {time} s; expected a finite time ≥ 0"
            )));
        }
        pressure.check_same_grid(&self.grid)?;
        self.time = time;
        self.steps = steps;
        self.set_velocity(velocity)?;
        self.pressure.copy_from(pressure)?;
        fill_ghosts(&mut self.pressure, &self.boundaries, time, pressure_bc)?;
        self.coefficients_dirty = true;
        Ok(())
    }

    /// Sets the cell density and viscosity (the mixture of the VOF step), which marks
    /// the pressure coefficients for refresh. Errors on a non-positive density.
    pub fn set_properties(
        &mut self,
        density: &CellField,
        viscosity: &CellField,
    ) -> Result<(), FlowError> {
        self.density.copy_from(density)?;
        self.viscosity.copy_from(viscosity)?;
        if self
            .density
            .find_interior(|v| !(v > 0.0 && v.is_finite()))
            .is_some()
        {
            return Err(FlowError::InvalidInput(
                "density must be positive and finite in every cell".into(),
            ));
        }
        fill_ghosts(
            &mut self.density,
            &self.boundaries,
            self.time,
            zero_gradient,
        )?;
        fill_ghosts(
            &mut self.viscosity,
            &self.boundaries,
            self.time,
            zero_gradient,
        )?;
        cell_to_face(&self.density, &mut self.rho_face)?;
        self.coefficients_dirty = true;
        self.update_viscous_stiffness();
        Ok(())
    }

    /// The viscous step limit's stiffness for the current μ and ρ_f (they change only
    /// here and at construction); `grad`, free between steps, holds the scratch.
    fn update_viscous_stiffness(&mut self) {
        self.viscous_stiffness = viscous_rate(&self.viscosity, &self.rho_face, &mut self.grad);
    }

    /// The flow's time-step limits at the current state ([`crate::timestep`]).
    pub fn max_dt(&self) -> DtLimits {
        let h = self.grid.spacing();
        let mut rate = 0.0;
        for axis in Axis::ALL {
            if !self.grid.is_active(axis) {
                continue;
            }
            let a = axis.index();
            let umax = match axis {
                Axis::X => self.velocity.x.interior_max_abs(),
                Axis::Y => self.velocity.y.interior_max_abs(),
                Axis::Z => self.velocity.z.interior_max_abs(),
            };
            rate += umax / h[a];
        }
        let stiffness = self.viscous_stiffness;
        let advective = if rate > 0.0 {
            self.params.cfl / rate
        } else {
            f64::INFINITY
        };
        // `4S / r`: with S = ½ the Gershgorin bound 2/r itself, which for uniform fluid
        // is the classical `S / (2ν Σ h⁻²)`.
        let viscous = if stiffness > 0.0 {
            4.0 * self.params.viscous_safety / stiffness
        } else {
            f64::INFINITY
        };
        DtLimits {
            advective: DtLimit {
                name: "advective",
                dt: advective,
            },
            viscous: DtLimit {
                name: "viscous",
                dt: viscous,
            },
        }
    }

    /// Refuses a step whose void fraction changes its volume in a sealed domain
    /// ([`FlowError::VolumeSource`]).
    fn check_volume_source(&self) -> Result<(), FlowError> {
        use sluice_mesh::{PatchKind, Side};
        let b = &self.boundaries;
        let sealed = Side::ALL
            .iter()
            .map(|&s| b.default_kind(s))
            .chain(b.patches().iter().map(|p| &p.kind))
            .all(|k| {
                matches!(
                    k,
                    PatchKind::NoSlipWall | PatchKind::FreeSlipWall | PatchKind::Periodic
                )
            });
        if !sealed {
            return Ok(());
        }
        let v = self.grid.cell_volume();
        let (mut change, mut solid) = (0.0, 0.0);
        self.eps_cell[1].for_each_interior(|[i, j, k], e1| {
            change += (e1 - self.eps_cell[0].get(i, j, k)) * v;
            solid += (1.0 - e1) * v;
        });
        let relative = if solid > 0.0 {
            change.abs() / solid
        } else {
            0.0
        };
        if relative > MAX_VOLUME_SOURCE || (solid == 0.0 && change != 0.0) {
            return Err(FlowError::VolumeSource {
                step: self.steps,
                change,
                solid,
                relative,
            });
        }
        Ok(())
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
                    zero_gradient,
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
        predict(&self.velocity, &terms, dt, &mut self.star);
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
        fill_ghosts(&mut self.pressure, &self.boundaries, t_new, pressure_bc)?;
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
        let w = self.params.wall_velocity;
        let b = &self.boundaries;
        fill_ghosts(
            &mut self.velocity.x,
            b,
            t_new,
            flow_velocity_rule(Axis::X, w),
        )?;
        fill_ghosts(
            &mut self.velocity.y,
            b,
            t_new,
            flow_velocity_rule(Axis::Y, w),
        )?;
        fill_ghosts(
            &mut self.velocity.z,
            b,
            t_new,
            flow_velocity_rule(Axis::Z, w),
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

    /// The predictor is checked before the solve, so a bad force or coefficient is
    /// reported where it entered rather than as a failed solve.
    fn check_finite_star(&self) -> Result<(), FlowError> {
        let checks: [Check; 3] = [
            ("predicted velocity.x", first_non_finite(&self.star.x)),
            ("predicted velocity.y", first_non_finite(&self.star.y)),
            ("predicted velocity.z", first_non_finite(&self.star.z)),
        ];
        report(checks, self.steps)
    }

    fn check_finite(&self) -> Result<(), FlowError> {
        let checks: [Check; 4] = [
            ("velocity.x", first_non_finite(&self.velocity.x)),
            ("velocity.y", first_non_finite(&self.velocity.y)),
            ("velocity.z", first_non_finite(&self.velocity.z)),
            ("pressure", first_non_finite(&self.pressure)),
        ];
        report(checks, self.steps)
    }
}

fn max_diff<L: Location>(a: &Field<L>, b: &Field<L>) -> f64 {
    let mut m: f64 = 0.0;
    a.for_each_interior(|[i, j, k], v| m = m.max((v - b.get(i, j, k)).abs()));
    m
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

fn report<const N: usize>(checks: [Check; N], step: u64) -> Result<(), FlowError> {
    for (field, found) in checks {
        if let Some((sample, value)) = found {
            return Err(FlowError::NonFinite {
                field,
                sample,
                step,
                value,
            });
        }
    }
    Ok(())
}

//! Unresolved CFD–DEM coupling (Li & Li 2017, equations (6), (9), (11)–(16)): particles
//! smaller than, or about as large as, a cell act on the fluid through the void
//! fraction and a momentum exchange, and the fluid acts on each particle through the
//! drag and the other fluid forces.
//!
//! # Forces on particle p
//!
//! With the fluid velocity `u_f`, pressure gradient `∇p`, density ρ, viscosity μ and
//! void fraction ε gathered at the particle by the kernel (the same weights that build ε):
//!
//! * drag (11): `c_p (u_f − v_p)`, `c_p = V_p β/(1 − ε)` from the [`DragLaw`] at the
//!   particle Reynolds number of the slip (model B: `c_p/ε`, Zhou et al. 2010), handed to
//!   the DEM as a coefficient and a velocity so that each half kick treats it implicitly;
//! * pressure gradient (model A): `−V_p ∇p`, at rest the buoyancy `−ρ V_p g`; model B
//!   gives the buoyancy `−ρ V_p g` directly ([`sluice_vof::Formulation`]);
//! * added mass (15): `C_a ρ V_p (Du_f/Dt − dv_p/dt)`, `C_a = ½` for a sphere: the
//!   `−C_a ρ V_p dv_p/dt` part as an added mass of the DEM (implicit, so light particles
//!   in a liquid stay stable), the fluid acceleration `∂u_f/∂t` from the last two fluid
//!   steps as an external force (the convective part of `Du_f/Dt` is left out);
//! * capillary (16): `C m_p ∇γ` with the scene's coefficient C.
//!
//! # Reaction on the fluid
//!
//! The drag enters the fluid step semi-implicitly: `K = spread(c_p)/V` on the face
//! diagonal and `spread(c_p v_p)/V` as a source, so small particles do not make the
//! fluid step unstable. The particles then receive, over the DEM sub-steps, a drag
//! impulse `J_p` summed by the DEM at every half kick, and the other reacting forces
//! (added mass, capillary, model B's buoyancy; model A's `−V_p∇p` is the particles' share
//! of `−∇p` and has no reaction). What the fluid should have received is
//! `−spread(J_p + Δt F_p − m_a Δv_p)`; the difference from what its step gave is carried
//! as an explicit source into the next step. So the fluid's momentum, the particles' and
//! [`Coupler::pending_momentum`] add up to a constant to round-off (Newton's third law
//! through one linear map and its transpose, see [`crate::faces`]).
//!
//! # Drag treatment
//!
//! [`DragTreatment::SemiImplicit`] (above, the default) is stable for any step. With
//! [`DragTreatment::Explicit`] the drag `F_p = c_p (u_f^n − v_p^n)` is evaluated once,
//! in [`Coupler::to_fluid`] from the fields at the start of the step, held as a constant
//! external force over the DEM sub-steps (drag coefficient 0 in the DEM's fluid terms),
//! and its reaction `−spread(F_p)/V` enters the fluid step as an explicit source (K = 0
//! on the faces). The particles then receive exactly `Δt F_p` and the fluid exactly
//! minus it, so the owed-momentum ledger stays at round-off. It is the classic explicit
//! coupling: for a particle of effective mass `m_eff = m + m_a` relaxing towards a fluid
//! velocity `u`, one step is forward Euler on `m_eff dv/dt = c (u − v)`,
//!
//! `v^{n+1} − u = (1 − Δt/τ_p)(v^n − u)`,   `τ_p = m_eff/c`,
//!
//! first-order accurate (the error after relaxing is `O(Δt/τ_p)` of the slip) and
//! unstable once `|1 − Δt/τ_p| > 1`, i.e. for `Δt > 2τ_p`. The fluid side is forward
//! Euler too, `ρε du/dt = −K (u − v)`, stable only for `Δt < 2ρε/K`: the fluid's drag
//! relaxation time, which [`Coupler::max_dt`] reports (from the coefficients spread,
//! as for the semi-implicit treatment). The particles' bound `2τ_p` is not in
//! [`Coupler::max_dt`]: the explicit treatment is the reference against which the
//! semi-implicit one is judged (`cargo xtask validate --case coupling/stability`).
//!
//! # Time levels
//!
//! `to_fluid` builds `ε^{n+1}` from the particles where the last DEM sub-steps left them
//! and keeps the previous ε as `ε^n`, so `∂ε/∂t` enters the continuity; the fluid step
//! is then followed by the DEM step over the same interval (the positions lag the fluid
//! by one step, as in CFDEMcoupling).

use sluice_dem::{Vec3, WetCollisions, World};
use sluice_mesh::{
    Bc, CellField, FaceLocation, Field, Grid, StaggeredVector, cell_to_face, face_gradient,
    fill_ghosts,
};
use sluice_vof::{DtLimit, Forcing, Formulation, VoidFraction};

use crate::coupler::{Coupler, FluidView};
use crate::drag::{DragInput, DragLaw};
use crate::faces::{FaceMap, face_total};
use crate::void_fraction::{ParticleExchange, VoidFractionInfo, VoidFractionMethod};
use crate::{CouplerState, CouplingError};

/// Which way the coupling acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// The fluid moves the particles; the particles do not act on the fluid (ε = 1, no
    /// reaction): dilute suspensions, tracer studies, and a check of the forces alone.
    OneWay,
    /// Both act on each other: the paper's model.
    TwoWay,
}

/// How the drag between fluid and particles is advanced in time (module docs, "Drag
/// treatment").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DragTreatment {
    /// Implicit in each DEM half kick and on the fluid's momentum diagonal (K): stable
    /// for any step.
    #[default]
    SemiImplicit,
    /// The drag `c_p (u_f^n − v_p^n)` of the start of the step held constant on both
    /// sides: forward Euler, unstable for `Δt > 2 m_eff/c_p`.
    Explicit,
}

/// The fluid forces a coupling applies besides the drag (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces {
    /// The pressure-gradient force `−V_p∇p` (model A) or the buoyancy (model B).
    pub pressure_gradient: bool,
    /// The added-mass coefficient `C_a` of equation (15) (½ for a sphere), `None` off.
    pub added_mass: Option<f64>,
    /// The capillary coefficient C of equation (16) (m² s⁻²... per unit of `∇γ`,
    /// `F = C m_p ∇γ`), `None` off.
    pub capillary: Option<f64>,
}

impl Default for Forces {
    fn default() -> Self {
        Forces {
            pressure_gradient: true,
            added_mass: Some(0.5),
            capillary: None,
        }
    }
}

/// The settings of an [`UnresolvedCoupler`].
#[derive(Debug)]
pub struct CouplingParams {
    /// The drag law.
    pub drag: Box<dyn DragLaw>,
    /// How particles map to cells: the kernel of the void fraction, the gather and the
    /// spread.
    pub void_fraction: VoidFractionMethod,
    /// The floor ε_min of the void fraction, equation (6).
    pub min_void_fraction: f64,
    /// The other forces.
    pub forces: Forces,
    /// One-way or two-way.
    pub direction: Direction,
    /// Semi-implicit (default) or explicit drag (module docs, "Drag treatment").
    pub drag_treatment: DragTreatment,
    /// The wet-collision model of the DEM contacts (Legendre et al. 2006,
    /// [`sluice_dem::contact::wet`]), `None` off: each contact's restitution becomes
    /// e_dry exp(−β/St) of its impact Stokes number, with the viscosity and density of
    /// the fluid gathered at each particle every step.
    pub wet_collisions: Option<WetCollisions>,
}

/// What the last coupled step did, for a run's diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CouplingInfo {
    /// The void fraction of [`Coupler::to_fluid`] (the volume its floor moved).
    pub void_fraction: VoidFractionInfo,
    /// Largest drag coefficient `K/(ρ ε)` over the faces (s⁻¹): the inverse of the
    /// fluid's drag relaxation time.
    pub max_drag_rate: f64,
    /// The drag force on the fluid summed over the faces (N).
    pub drag_on_fluid: [f64; 3],
}

/// Unresolved CFD–DEM coupling, one-way or two-way (module docs).
#[derive(Debug)]
pub struct UnresolvedCoupler {
    params: CouplingParams,
    faces: FaceMap,
    map: ParticleExchange,
    /// ε at the start (0) and end (1) of the fluid step.
    eps: [CellField; 2],
    first: bool,
    implicit: StaggeredVector,
    source: StaggeredVector,
    /// The impulse density (N s m⁻³) still owed to the fluid, per face.
    owed: StaggeredVector,
    /// The impulse density the fluid step gave for the current particles.
    given: StaggeredVector,
    /// Scratch: cell fields of one component each.
    cells: [CellField; 3],
    scalar: CellField,
    grad: StaggeredVector,
    /// Scratch of [`UnresolvedCoupler::wall_pressure_force`]: the spread solid fraction
    /// and the face mean of ε.
    face_scratch: [StaggeredVector; 2],
    /// The face velocity of the previous fluid step, for `∂u/∂t` of the added mass.
    previous_velocity: Option<StaggeredVector>,
    /// Per particle of the map (in the map's order): id, volume, velocity at
    /// `to_particles`, added mass, reacting external force.
    ids: Vec<u64>,
    volume: Vec<f64>,
    v_start: Vec<Vec3>,
    added: Vec<f64>,
    reacting: Vec<Vec3>,
    /// Per particle gathers (scratch).
    gather: [Vec<f64>; 3],
    rho_at: Vec<f64>,
    mu_at: Vec<f64>,
    eps_at: Vec<f64>,
    coefficient: Vec<f64>,
    /// The explicit drag force `c_p (u_f^n − v_p^n)` of each particle (map order) from
    /// `to_fluid`, with [`DragTreatment::Explicit`].
    explicit_drag: Vec<Vec3>,
    info: CouplingInfo,
}

impl UnresolvedCoupler {
    /// A coupler for the fluid of `fluid` (its grid and boundaries). Errors on an ε_min
    /// outside (0, 1) or an added-mass or capillary coefficient that is not finite.
    pub fn new(
        params: CouplingParams,
        fluid: FluidView<'_>,
    ) -> Result<UnresolvedCoupler, CouplingError> {
        let e = params.min_void_fraction;
        if !(e > 0.0 && e < 1.0) {
            return Err(CouplingError::InvalidParameter {
                name: "min_void_fraction",
                value: e,
                expected: "a void fraction in (0, 1)",
            });
        }
        if let Some(c) = params.forces.added_mass
            && !(c.is_finite() && c >= 0.0)
        {
            return Err(CouplingError::InvalidParameter {
                name: "added_mass",
                value: c,
                expected: "a finite coefficient ≥ 0 (½ for a sphere)",
            });
        }
        if let Some(c) = params.forces.capillary
            && !c.is_finite()
        {
            return Err(CouplingError::InvalidParameter {
                name: "capillary",
                value: c,
                expected: "a finite coefficient in m²/s²",
            });
        }
        if let Some(wet) = &params.wet_collisions
            && let Err(sluice_dem::DemError::InvalidParameter { name, value, .. }) = wet.validate()
        {
            return Err(CouplingError::InvalidParameter {
                name,
                value,
                expected: "a finite value ≥ 0 (wet_collisions: β = 35, St_c = 10, C_M = ½)",
            });
        }
        let grid = fluid.flow.grid().clone();
        let faces = FaceMap::new(&grid, fluid.flow.boundaries());
        let cell = || CellField::filled(&grid, 1.0);
        let map = ParticleExchange::with_method(params.void_fraction, e)?;
        Ok(UnresolvedCoupler {
            params,
            map,
            eps: [cell(), cell()],
            first: true,
            implicit: StaggeredVector::zeros(&grid),
            source: StaggeredVector::zeros(&grid),
            owed: StaggeredVector::zeros(&grid),
            given: StaggeredVector::zeros(&grid),
            cells: [cell(), cell(), cell()],
            scalar: cell(),
            grad: StaggeredVector::zeros(&grid),
            face_scratch: [StaggeredVector::zeros(&grid), StaggeredVector::zeros(&grid)],
            previous_velocity: None,
            ids: Vec::new(),
            volume: Vec::new(),
            v_start: Vec::new(),
            added: Vec::new(),
            reacting: Vec::new(),
            gather: [Vec::new(), Vec::new(), Vec::new()],
            rho_at: Vec::new(),
            mu_at: Vec::new(),
            eps_at: Vec::new(),
            coefficient: Vec::new(),
            explicit_drag: Vec::new(),
            info: CouplingInfo::default(),
            faces,
        })
    }

    /// What the last step did.
    pub fn info(&self) -> &CouplingInfo {
        &self.info
    }

    /// The settings.
    pub fn params(&self) -> &CouplingParams {
        &self.params
    }

    /// Model A: the pressure-gradient force (N) the particles of the last step received
    /// through faces next to walls and inlets beyond what the fluid's `ε_f∇p` carries
    /// there, from the pressure of `fluid` (zero in model B or without the force).
    ///
    /// The particles receive `−V_p∇p` gathered through the face map, so face `f` hands
    /// them `S_f ∇p_f` per unit volume, `S_f` the solid fraction spread to it; the fluid
    /// carries `ε_f∇p_f` with the arithmetic face mean `ε_f`. Away from walls
    /// `S_f = 1 − ε_f`. A cell next to a wall or an inlet hands its whole solid volume to
    /// its one unknown face ([`crate::faces`]), so there `S_f` exceeds `1 − ε_f` by half
    /// the cell's solid fraction: the half cell between the wall and the cell's centre is
    /// the prescribed face's control volume, which the fluid does not solve. The force
    /// returned, `−V Σ_f (S_f − (1 − ε_f))∇p_f`, is what the prescribed faces carry: for
    /// a bed resting on an inlet the pressure on the inlet face is the bottom row's
    /// pressure plus its normal component over the inlet's area, and the drop from there
    /// across the bed is the fluid's force on the particles (Zhou et al. 2010, set I).
    pub fn wall_pressure_force(&mut self, fluid: FluidView<'_>) -> Result<[f64; 3], CouplingError> {
        let flow = fluid.flow;
        if !self.params.forces.pressure_gradient
            || flow.params().formulation != Formulation::A
            || self.volume.is_empty()
        {
            return Ok([0.0; 3]);
        }
        let v = self.grid().cell_volume();
        let solid: Vec<f64> = self.volume.iter().map(|vp| vp / v).collect();
        self.map.spread(&solid, &mut self.scalar)?;
        let [excess, eps_face] = &mut self.face_scratch;
        self.faces.scalar_to_faces(&self.scalar, excess);
        // ε with zero-gradient ghosts, as the fluid forms its face mean.
        let eps = &mut self.cells[0];
        eps.copy_from(&self.eps[1])?;
        fill_ghosts(eps, flow.boundaries(), flow.time(), |_, _, _| {
            Bc::Neumann(0.0)
        })?;
        cell_to_face(eps, eps_face)?;
        let grad = &mut self.grad;
        face_gradient(flow.pressure(), grad)?;
        let mask = self.faces.mask();
        Ok([
            -v * excess_sum(&excess.x, &mask.x, &eps_face.x, &grad.x),
            -v * excess_sum(&excess.y, &mask.y, &eps_face.y, &grad.y),
            -v * excess_sum(&excess.z, &mask.z, &eps_face.z, &grad.z),
        ])
    }

    fn grid(&self) -> &Grid {
        self.faces.grid()
    }

    /// The number of particles of the map.
    fn len(&self) -> usize {
        self.map.map().len()
    }

    /// Gathers the face field `f` at the particles into `self.gather`.
    fn gather_faces(&mut self, f: &StaggeredVector) -> Result<(), CouplingError> {
        self.faces.to_cells(f, &mut self.cells);
        let n = self.len();
        for a in 0..3 {
            let out = &mut self.gather[a];
            out.resize(n, 0.0);
            self.map.gather(&self.cells[a], out)?;
        }
        Ok(())
    }

    /// Gathers a cell field at the particles into `out`.
    fn gather_cells(
        map: &mut ParticleExchange,
        f: &CellField,
        out: &mut Vec<f64>,
    ) -> Result<(), CouplingError> {
        out.resize(map.map().len(), 0.0);
        map.gather(f, out)?;
        Ok(())
    }

    /// Spreads per-particle vectors (`value(p)`, in the map's order) to the cells as a
    /// density per unit volume, one component per field of `self.cells`.
    fn spread_vectors(&mut self, value: impl Fn(usize) -> Vec3) -> Result<(), CouplingError> {
        let v = self.grid().cell_volume();
        let n = self.len();
        let mut values = vec![0.0; n];
        for a in 0..3 {
            for (p, x) in values.iter_mut().enumerate() {
                *x = value(p)[a] / v;
            }
            self.map.spread(&values, &mut self.cells[a])?;
        }
        Ok(())
    }

    /// The explicit drag forces `c_p (u_f − v_p)` into `self.explicit_drag`, from the
    /// coefficients of [`Self::drag_coefficients`] and the fluid velocity in
    /// `self.gather`.
    fn explicit_drag_forces(&mut self, world: &World) {
        let p = world.particles();
        let n = self.len();
        self.explicit_drag.resize(n, Vec3::zeros());
        for k in 0..n {
            let idx = p.index_of(self.ids[k]).expect("mapped particle exists");
            let u = Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
            self.explicit_drag[k] = self.coefficient[k] * (u - p.velocities()[idx]);
        }
    }

    /// Drag coefficients `c_p` at the current slips (`self.gather` holds `u_f`).
    fn drag_coefficients(&mut self, world: &World, formulation: Formulation) {
        let p = world.particles();
        let n = self.len();
        self.coefficient.resize(n, 0.0);
        for k in 0..n {
            let idx = p.index_of(self.ids[k]).expect("mapped particle exists");
            let v = p.velocities()[idx];
            let u = Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
            let eps = self.eps_at[k].clamp(self.params.min_void_fraction, 1.0);
            let input = DragInput {
                void_fraction: eps,
                density: self.rho_at[k],
                viscosity: self.mu_at[k],
                diameter: 2.0 * p.radii()[idx],
                slip: (u - v).norm(),
            };
            let c = self.params.drag.coefficient(&input);
            self.coefficient[k] = match formulation {
                Formulation::A => c,
                Formulation::B => c / eps,
            };
        }
    }
}

impl Coupler for UnresolvedCoupler {
    fn name(&self) -> &'static str {
        match self.params.direction {
            Direction::OneWay => "one-way CFD–DEM",
            Direction::TwoWay => "two-way CFD–DEM",
        }
    }

    fn to_fluid(
        &mut self,
        world: &World,
        fluid: FluidView<'_>,
        dt: f64,
    ) -> Result<(), CouplingError> {
        let p = world.particles();
        let [old, new] = &mut self.eps;
        std::mem::swap(old, new);
        self.info.void_fraction = self.map.update(p.positions(), p.radii(), new)?;
        self.ids.clear();
        self.ids.extend_from_slice(p.ids());
        self.volume.clear();
        self.volume.extend_from_slice(self.map.map().volumes());
        if self.first {
            old.copy_from(new).expect("same grid");
            self.first = false;
        }
        // Properties and velocity at the particles: the drag the fluid step treats
        // semi-implicitly.
        Self::gather_cells(&mut self.map, fluid.flow.density(), &mut self.rho_at)?;
        Self::gather_cells(&mut self.map, fluid.flow.viscosity(), &mut self.mu_at)?;
        Self::gather_cells(&mut self.map, &self.eps[1], &mut self.eps_at)?;
        self.gather_faces(fluid.flow.velocity())?;
        self.drag_coefficients(world, fluid.flow.params().formulation);
        let explicit = self.params.drag_treatment == DragTreatment::Explicit;
        if explicit {
            self.explicit_drag_forces(world);
        }
        if self.params.direction == Direction::OneWay {
            return Ok(());
        }
        let v = self.grid().cell_volume();
        let values: Vec<f64> = self.coefficient.iter().map(|c| c / v).collect();
        self.map.spread(&values, &mut self.scalar)?;
        self.faces.scalar_to_faces(&self.scalar, &mut self.implicit);
        // Semi-implicit: the source c_p v_p beside K; explicit: the whole reaction
        // −F_p = c_p (v_p − u_f) as a source, and no K.
        let momentum: Vec<Vec3> = if explicit {
            self.implicit.x.fill(0.0);
            self.implicit.y.fill(0.0);
            self.implicit.z.fill(0.0);
            self.explicit_drag.iter().map(|f| -*f).collect()
        } else {
            self.ids
                .iter()
                .zip(&self.coefficient)
                .map(|(id, c)| *c * p.velocities()[p.index_of(*id).expect("mapped")])
                .collect()
        };
        self.spread_vectors(|k| momentum[k])?;
        self.faces.to_faces(&self.cells, &mut self.source);
        // The impulse still owed to the fluid from the previous step joins the source.
        add_scaled(&mut self.source, &self.owed, 1.0 / dt);
        // K/(ρε) on the faces: the fluid's drag relaxation rate (of the coefficients
        // spread, also when the explicit treatment leaves K off the diagonal).
        let rho = fluid.flow.density();
        let eps = &self.eps[1];
        let k = &self.scalar;
        self.info.max_drag_rate =
            rho.par_max(|[i, j, l], r| k.get(i, j, l) / (r * eps.get(i, j, l)));
        Ok(())
    }

    fn forcing(&self) -> Forcing<'_> {
        match self.params.direction {
            Direction::OneWay => Forcing::default(),
            Direction::TwoWay => Forcing {
                source: Some(&self.source),
                implicit: Some(&self.implicit),
                void_fraction: Some(VoidFraction {
                    old: &self.eps[0],
                    new: &self.eps[1],
                }),
            },
        }
    }

    fn to_particles(
        &mut self,
        fluid: FluidView<'_>,
        world: &mut World,
        dt: f64,
    ) -> Result<(), CouplingError> {
        let flow = fluid.flow;
        let formulation = flow.params().formulation;
        let g = flow.params().gravity;
        let gravity = Vec3::new(g[0], g[1], g[2]);
        let two_way = self.params.direction == Direction::TwoWay;
        // What the fluid step gave the particles' drag: Δt (S − K u^{n+1}), the owed part
        // of S included (it is settled now).
        if two_way {
            let u = flow.velocity();
            combine(&mut self.given, &self.source, &self.implicit, u, dt);
            add_scaled(&mut self.given, &self.owed, -1.0);
        }
        Self::gather_cells(&mut self.map, flow.density(), &mut self.rho_at)?;
        Self::gather_cells(&mut self.map, flow.viscosity(), &mut self.mu_at)?;
        // ∂u/∂t at the particles for the added mass.
        let n = self.len();
        let mut accel = vec![Vec3::zeros(); n];
        if let (Some(ca), Some(prev)) = (self.params.forces.added_mass, &self.previous_velocity) {
            let mut d = prev.clone();
            let u = flow.velocity();
            d.x.par_set_interior(|[i, j, k]| (u.x.get(i, j, k) - prev.x.get(i, j, k)) / dt);
            d.y.par_set_interior(|[i, j, k]| (u.y.get(i, j, k) - prev.y.get(i, j, k)) / dt);
            d.z.par_set_interior(|[i, j, k]| (u.z.get(i, j, k) - prev.z.get(i, j, k)) / dt);
            self.gather_faces(&d)?;
            for (k, a) in accel.iter_mut().enumerate() {
                *a = ca * Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
            }
        }
        // ∇p at the particles (model A).
        let mut grad_p = vec![Vec3::zeros(); n];
        if self.params.forces.pressure_gradient && formulation == Formulation::A {
            face_gradient(flow.pressure(), &mut self.grad)?;
            let grad = std::mem::replace(&mut self.grad, StaggeredVector::zeros(self.faces.grid()));
            self.gather_faces(&grad)?;
            self.grad = grad;
            for (k, gp) in grad_p.iter_mut().enumerate() {
                *gp = Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
            }
        }
        // ∇γ at the particles (capillary).
        let mut grad_gamma = vec![Vec3::zeros(); n];
        if let (Some(_), Some(gamma)) = (self.params.forces.capillary, fluid.liquid_fraction) {
            face_gradient(gamma, &mut self.grad)?;
            let grad = std::mem::replace(&mut self.grad, StaggeredVector::zeros(self.faces.grid()));
            self.gather_faces(&grad)?;
            self.grad = grad;
            for (k, gg) in grad_gamma.iter_mut().enumerate() {
                *gg = Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
            }
        }
        self.gather_faces(flow.velocity())?;
        self.drag_coefficients(world, formulation);
        self.v_start.resize(n, Vec3::zeros());
        self.added.resize(n, 0.0);
        self.reacting.resize(n, Vec3::zeros());
        let ids = self.ids.clone();
        // Read through `particles()` and write through the fluid-term and external-force
        // views: `particles_mut()` would make the DEM re-initialise its lists.
        let particles = world.particles();
        let index: Vec<usize> = ids
            .iter()
            .map(|id| particles.index_of(*id).expect("mapped particle exists"))
            .collect();
        for (k, &idx) in index.iter().enumerate() {
            self.v_start[k] = particles.velocities()[idx];
        }
        let masses: Vec<f64> = index.iter().map(|&i| particles.masses()[i]).collect();
        {
            let terms = world.fluid_terms_mut();
            let explicit = self.params.drag_treatment == DragTreatment::Explicit;
            for (k, &idx) in index.iter().enumerate() {
                let vp = self.volume[k];
                let rho = self.rho_at[k];
                // The explicit drag is an external force below, not a DEM coefficient.
                terms.drag[idx] = if explicit { 0.0 } else { self.coefficient[k] };
                terms.fluid_velocity[idx] =
                    Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
                let ma = self.params.forces.added_mass.map_or(0.0, |_| rho * vp);
                // accel holds C_a ∂u/∂t, so ρ V_p accel is C_a ρ V_p ∂u/∂t.
                terms.added_mass[idx] = self.params.forces.added_mass.map_or(0.0, |ca| ca * ma);
                self.added[k] = terms.added_mass[idx];
            }
        }
        if let Some(wet) = self.params.wet_collisions {
            set_wet_fluid(world, wet, &index, &self.mu_at, &self.rho_at)?;
        }
        let ext = world.external_forces_mut();
        for (k, &idx) in index.iter().enumerate() {
            let vp = self.volume[k];
            let rho = self.rho_at[k];
            let mut reacting = rho * vp * accel[k];
            if let Some(c) = self.params.forces.capillary {
                reacting += c * masses[k] * grad_gamma[k];
            }
            if let Some(drag) = self.explicit_drag.get(k)
                && self.params.drag_treatment == DragTreatment::Explicit
            {
                reacting += *drag;
            }
            let mut f = reacting;
            if self.params.forces.pressure_gradient {
                match formulation {
                    Formulation::A => f += -vp * grad_p[k],
                    Formulation::B => {
                        let buoyancy = -rho * vp * gravity;
                        f += buoyancy;
                        reacting += buoyancy;
                    }
                }
            }
            ext[idx] = f;
            self.reacting[k] = reacting;
        }
        world.reset_fluid_impulse();
        let mut prev = self
            .previous_velocity
            .take()
            .unwrap_or_else(|| StaggeredVector::zeros(self.faces.grid()));
        let u = flow.velocity();
        prev.x.copy_from(&u.x)?;
        prev.y.copy_from(&u.y)?;
        prev.z.copy_from(&u.z)?;
        self.previous_velocity = Some(prev);
        Ok(())
    }

    fn after_particles(&mut self, world: &mut World, dt: f64) -> Result<(), CouplingError> {
        if self.params.direction == Direction::OneWay {
            return Ok(());
        }
        let p = world.particles();
        let n = self.len();
        let mut reaction = vec![Vec3::zeros(); n];
        for (k, r) in reaction.iter_mut().enumerate() {
            let idx = p.index_of(self.ids[k]).expect("mapped particle exists");
            let dv = p.velocities()[idx] - self.v_start[k];
            let impulse = p.fluid_impulse()[idx] + dt * self.reacting[k] - self.added[k] * dv;
            *r = -impulse;
        }
        // owed = −spread(J)/V − given.
        self.spread_vectors(|k| reaction[k])?;
        self.faces.to_faces(&self.cells, &mut self.owed);
        self.info.drag_on_fluid = face_total(&self.faces, &self.owed).map(|x| x / dt);
        add_scaled(&mut self.owed, &self.given, -1.0);
        Ok(())
    }

    fn max_dt(&self) -> DtLimit {
        // The implicit drag keeps both sides stable; the impulse carried to the next step
        // is explicit, and stays a small correction while the step is within the fluid's
        // drag relaxation time ρε/K.
        DtLimit {
            name: "coupling",
            dt: if self.info.max_drag_rate > 0.0 {
                1.0 / self.info.max_drag_rate
            } else {
                f64::INFINITY
            },
        }
    }

    fn void_fraction(&self) -> Option<&CellField> {
        (self.params.direction == Direction::TwoWay).then_some(&self.eps[1])
    }

    fn pending_momentum(&self) -> [f64; 3] {
        face_total(&self.faces, &self.owed)
    }

    fn floor_moved_volume(&self) -> f64 {
        self.info.void_fraction.moved_volume
    }

    fn state(&self) -> CouplerState {
        CouplerState {
            void_fraction: (!self.first).then(|| self.eps[1].clone()),
            owed: Some(self.owed.clone()),
            previous_velocity: self.previous_velocity.clone(),
            info: self.info,
        }
    }

    /// Restores ε (the interior; ε^n of the next step), the owed impulse, the last
    /// fluid velocity and the last report. What `to_fluid` and `to_particles` rebuild
    /// every step (the particle map, K, the source, the gathers) is not state.
    fn restore(&mut self, state: &CouplerState) -> Result<(), CouplingError> {
        let grid = self.grid().clone();
        if let Some(e) = &state.void_fraction {
            e.check_same_grid(&grid)?;
        }
        for v in [&state.owed, &state.previous_velocity]
            .into_iter()
            .flatten()
        {
            v.x.check_same_grid(&grid)?;
            v.y.check_same_grid(&grid)?;
            v.z.check_same_grid(&grid)?;
        }
        match &state.void_fraction {
            Some(e) => {
                self.eps[1].par_set_interior(|[i, j, k]| e.get(i, j, k));
                self.first = false;
            }
            None => self.first = true,
        }
        match &state.owed {
            Some(o) => copy_faces(&mut self.owed, o)?,
            None => self.owed = StaggeredVector::zeros(&grid),
        }
        self.previous_velocity = state.previous_velocity.clone();
        self.info = state.info;
        Ok(())
    }
}

/// `out = a` on every face (ghosts included).
/// `Σ_f m_f (S_f − (1 − ε_f)) ∇p_f` over one axis's faces (ghost faces have `m = 0`).
fn excess_sum<L: FaceLocation>(
    solid: &Field<L>,
    mask: &Field<L>,
    eps_face: &Field<L>,
    grad: &Field<L>,
) -> f64 {
    solid
        .data()
        .iter()
        .zip(mask.data())
        .zip(eps_face.data())
        .zip(grad.data())
        .map(|(((s, m), e), g)| m * (s - (1.0 - e)) * g)
        .sum()
}

fn copy_faces(out: &mut StaggeredVector, a: &StaggeredVector) -> Result<(), CouplingError> {
    out.x.copy_from(&a.x)?;
    out.y.copy_from(&a.y)?;
    out.z.copy_from(&a.z)?;
    Ok(())
}

/// Switches the world's wet-collision model on (once) and gives each particle (storage
/// index `index[k]`) the viscosity `mu[k]` and density `rho[k]` gathered at it.
fn set_wet_fluid(
    world: &mut World,
    wet: WetCollisions,
    index: &[usize],
    mu: &[f64],
    rho: &[f64],
) -> Result<(), CouplingError> {
    if world.wet_collisions() != Some(&wet) {
        world
            .set_wet_collisions(Some(wet))
            .map_err(|_| CouplingError::InvalidParameter {
                name: "wet_collisions",
                value: wet.beta,
                expected: "a contact law with a dashpot (damping tsuji or linear)",
            })?;
    }
    let f = world.wet_fluid_mut();
    for (k, &idx) in index.iter().enumerate() {
        f.viscosity[idx] = mu[k];
        f.density[idx] = rho[k];
    }
    Ok(())
}

/// `out += s · a` on every face.
fn add_scaled(out: &mut StaggeredVector, a: &StaggeredVector, s: f64) {
    out.x
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.x.get(i, j, k));
    out.y
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.y.get(i, j, k));
    out.z
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.z.get(i, j, k));
}

/// `out = Δt (S − K u)` on every face: the impulse density the fluid step gave.
fn combine(
    out: &mut StaggeredVector,
    source: &StaggeredVector,
    implicit: &StaggeredVector,
    u: &StaggeredVector,
    dt: f64,
) {
    out.x.par_set_interior(|[i, j, k]| {
        dt * (source.x.get(i, j, k) - implicit.x.get(i, j, k) * u.x.get(i, j, k))
    });
    out.y.par_set_interior(|[i, j, k]| {
        dt * (source.y.get(i, j, k) - implicit.y.get(i, j, k) * u.y.get(i, j, k))
    });
    out.z.par_set_interior(|[i, j, k]| {
        dt * (source.z.get(i, j, k) - implicit.z.get(i, j, k) * u.z.get(i, j, k))
    });
}

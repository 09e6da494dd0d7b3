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
//! * capillary (16): `C m_p ∇γ` with the scene's coefficient C;
//! * shear lift (optional, [`crate::lift`]): Saffman (1965) with Mei's (1992) correction,
//!   from the slip at the start of the step and the vorticity of the cell-centred
//!   velocity gathered at the particle, held over the sub-steps like the capillary force.
//!
//! # Reaction on the fluid
//!
//! The drag enters the fluid step semi-implicitly: `K = spread(c_p)/V` on the face
//! diagonal and `spread(c_p v_p)/V` as a source, so small particles do not make the
//! fluid step unstable. The particles then receive, over the DEM sub-steps, a drag
//! impulse `J_p` summed by the DEM at every half kick, and the other reacting forces
//! (added mass, capillary, lift, model B's buoyancy; model A's `−V_p∇p` is the particles' share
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

mod faces_ops;
mod params;
mod step;
mod wall_pressure;

pub use params::{CouplingInfo, CouplingParams, Direction, DragTreatment, Forces};

use sluice_dem::{Vec3, World};
use sluice_mesh::{CellField, Grid, StaggeredVector};
use sluice_vof::Formulation;

use crate::CouplingError;
use crate::coupler::FluidView;
use crate::drag::DragInput;
use crate::faces::FaceMap;
use crate::void_fraction::ParticleExchange;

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
    /// The largest share of the particles' volume the floor ε_min may move to
    /// neighbouring cells before a step fails ([`UnresolvedCoupler::with_floor_tolerance`]).
    floor_tolerance: Option<f64>,
    /// The vorticity at the cell centres, made on the first step with the lift on.
    vorticity: Option<[CellField; 3]>,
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
            floor_tolerance: None,
            vorticity: None,
            faces,
        })
    }

    /// Fails every later [`Coupler::to_fluid`](crate::Coupler::to_fluid) whose void
    /// fraction's floor moves more than `fraction` of the particles' volume in the domain
    /// to neighbouring cells ([`crate::void_fraction`]'s conservative floor of Li & Li
    /// 2017, eq. 6). The moved solid is no longer where the particles are: ε is then too
    /// high in the cells that hold them and too low around, and the drag, steep in ε
    /// (`(1 − ε)²/ε³` in Ergun's term), follows. A packed bed whose cells are a few
    /// diameters wide moves nothing (random close packing keeps ε ≈ 0.36 above the
    /// default floor 0.3); a share that grows says the cells are too small for the
    /// particles, and the smoothed void fraction is the remedy. Without this call the
    /// share is only reported ([`CouplingInfo::void_fraction`]). Errors unless `fraction`
    /// lies in [0, 1].
    pub fn with_floor_tolerance(mut self, fraction: f64) -> Result<Self, CouplingError> {
        if !(0.0..=1.0).contains(&fraction) {
            return Err(CouplingError::InvalidParameter {
                name: "max_floor_moved_fraction",
                value: fraction,
                expected: "a share of the particles' volume in [0, 1]",
            });
        }
        self.floor_tolerance = Some(fraction);
        Ok(self)
    }

    /// What the last step did.
    pub fn info(&self) -> &CouplingInfo {
        &self.info
    }

    /// The settings.
    pub fn params(&self) -> &CouplingParams {
        &self.params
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

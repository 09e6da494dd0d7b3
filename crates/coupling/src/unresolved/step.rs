//! The three halves of a coupled step ([`Coupler`]): particles → fluid, fluid →
//! particles, and the reaction owed after the DEM sub-steps.

use sluice_dem::{Vec3, WetCollisions, World};
use sluice_mesh::{Axis, CellField, StaggeredVector, face_gradient};
use sluice_vof::{DtLimit, Forcing, Formulation, VoidFraction};

use super::faces_ops::{add_scaled, combine, copy_faces};
use super::{Direction, DragTreatment, UnresolvedCoupler};
use crate::coupler::{Coupler, FluidView};
use crate::faces::face_total;
use crate::lift::{saffman_mei_lift, vorticity};
use crate::{CouplerState, CouplingError};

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
        let vf = self.info.void_fraction;
        if let Some(tolerance) = self.floor_tolerance
            && vf.moved_volume > tolerance * vf.solid_volume
        {
            return Err(CouplingError::FloorOverflow {
                moved: vf.moved_volume,
                solid: vf.solid_volume,
                tolerance,
                cells: vf.cells_at_floor,
            });
        }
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
        // ω at the particles (the Saffman–Mei lift).
        let mut omega = Vec::new();
        if self.params.forces.lift {
            self.faces.to_cells(flow.velocity(), &mut self.cells);
            let periodic =
                [Axis::X, Axis::Y, Axis::Z].map(|a| flow.boundaries().is_periodic_axis(a));
            let grid = self.faces.grid();
            let vort = self
                .vorticity
                .get_or_insert_with(|| std::array::from_fn(|_| CellField::zeros(grid)));
            vorticity(&self.cells, periodic, vort);
            for (field, out) in vort.iter().zip(self.gather.iter_mut()) {
                Self::gather_cells(&mut self.map, field, out)?;
            }
            omega.extend(
                (0..n).map(|k| Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k])),
            );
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
        // The diameters the lift needs (read now: the loop below writes the world).
        let diameters: Vec<f64> = if self.params.forces.lift {
            index.iter().map(|&i| 2.0 * particles.radii()[i]).collect()
        } else {
            Vec::new()
        };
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
            if self.params.forces.lift {
                let u = Vec3::new(self.gather[0][k], self.gather[1][k], self.gather[2][k]);
                reacting += saffman_mei_lift(
                    u - self.v_start[k],
                    omega[k],
                    diameters[k],
                    rho,
                    self.mu_at[k],
                );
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

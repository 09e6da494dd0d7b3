//! Spheres as a structure of arrays.
//!
//! Each sphere has a stable id (never reused), position x (m), velocity v (m/s), angular
//! velocity ω (rad/s), radius R (m), mass m = ρ (4/3) π R³ (kg), moment of inertia
//! I = (2/5) m R² (kg m², solid sphere), a material index, the contact force and torque
//! of the current step (N, N m), and an external force and torque (N, N m) set by a
//! coupling and held over DEM sub-steps. Storage order is not stable (the world sorts
//! particles by cell for locality and removal swaps in the last particle): look a
//! particle up by id with [`Particles::index_of`].
//!
//! A fluid coupling may also give each sphere *fluid terms*, held over the sub-steps like
//! the external force (Li & Li 2017, Particuology, eq. (9) with the drag of eq. (11)–(14) and the
//! added mass of eq. (15)): a drag coefficient c ≥ 0 (kg/s) with the fluid velocity u_f
//! at the sphere (m/s), so that the drag force is F_d = c (u_f − v), and an added mass
//! m_a ≥ 0 (kg), the implicit part of the added-mass force, −m_a dv/dt (m_a = ½ ρ_f V_p
//! for a sphere). The integrator treats both implicitly ([`crate::integrate`]) and sums
//! the drag impulse each sphere received, J = ∫ F_d dt, for the coupling to hand minus it
//! to the fluid. These four arrays are allocated by the first
//! [`Particles::fluid_terms_mut`] and empty before: a run without a fluid neither stores
//! nor reads them.

use crate::{DemError, Vec3};

/// What is needed to insert one sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleSpec {
    /// Centre (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vec3,
    /// Radius (m).
    pub radius: f64,
    /// Index in the material table.
    pub material: usize,
}

impl ParticleSpec {
    /// A sphere at rest: centre (m), radius (m), index in the material table.
    pub fn at_rest(position: Vec3, radius: f64, material: usize) -> ParticleSpec {
        ParticleSpec {
            position,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            radius,
            material,
        }
    }

    /// The same sphere moving at `velocity` (m/s).
    pub fn with_velocity(mut self, velocity: Vec3) -> ParticleSpec {
        self.velocity = velocity;
        self
    }

    /// The same sphere spinning at `angular_velocity` (rad/s).
    pub fn with_angular_velocity(mut self, angular_velocity: Vec3) -> ParticleSpec {
        self.angular_velocity = angular_velocity;
        self
    }

    /// The same sphere of material `material` (index in the material table).
    pub fn with_material(mut self, material: usize) -> ParticleSpec {
        self.material = material;
        self
    }
}

/// The fluid terms of every particle, by storage index, for writing
/// ([`Particles::fluid_terms_mut`]). They are held until changed; each follows its particle
/// through re-sorts and removals.
#[derive(Debug)]
pub struct FluidTermsMut<'a> {
    /// Drag coefficient c ≥ 0 (kg/s) of the drag force F_d = c (u_f − v) in the particle
    /// momentum equation (Li & Li 2017, Particuology, eq. (9)); the coupling's drag law (eq. (11)–(14))
    /// gives c, the DEM needs only the coefficient. Zero when first allocated.
    pub drag: &'a mut [f64],
    /// Fluid velocity u_f at the particle (m/s), zero when first allocated.
    pub fluid_velocity: &'a mut [Vec3],
    /// Added mass m_a ≥ 0 (kg): the particle is accelerated as if its mass were m + m_a
    /// (the −m_a dv/dt part of the added-mass force of Li & Li 2017, Particuology, eq. (15), m_a =
    /// C_a ρ_f V_p with C_a = ½ for a sphere). Zero when first allocated.
    pub added_mass: &'a mut [f64],
}

/// The surrounding fluid of every particle, by storage index, for the wet-collision
/// model ([`crate::contact::wet`], [`Particles::wet_fluid_mut`]): held until changed,
/// each entry following its particle through re-sorts and removals.
#[derive(Debug)]
pub struct WetFluidMut<'a> {
    /// Dynamic viscosity μ ≥ 0 of the fluid around the particle (Pa s); 0 (the default)
    /// makes its contacts dry (St = ∞).
    pub viscosity: &'a mut [f64],
    /// Density ρ_f ≥ 0 of the fluid around the particle (kg/m³), for the added mass of
    /// the Stokes number; 0 when first allocated.
    pub density: &'a mut [f64],
}

/// The particle arrays.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    pub(crate) id: Vec<u64>,
    pub(crate) position: Vec<Vec3>,
    pub(crate) velocity: Vec<Vec3>,
    pub(crate) omega: Vec<Vec3>,
    pub(crate) radius: Vec<f64>,
    pub(crate) mass: Vec<f64>,
    pub(crate) inertia: Vec<f64>,
    pub(crate) material: Vec<u32>,
    pub(crate) force: Vec<Vec3>,
    pub(crate) torque: Vec<Vec3>,
    pub(crate) ext_force: Vec<Vec3>,
    pub(crate) ext_torque: Vec<Vec3>,
    /// Whether the external force or torque was ever handed out for writing: until then
    /// both are zero and the kicks skip reading them.
    pub(crate) external: bool,
    /// Drag coefficient c (kg/s), fluid velocity u_f (m/s), added mass m_a (kg) and the
    /// drag impulse summed since its last reset (N s); empty until `fluid` is set.
    pub(crate) drag: Vec<f64>,
    pub(crate) fluid_velocity: Vec<Vec3>,
    pub(crate) added_mass: Vec<f64>,
    pub(crate) fluid_impulse: Vec<Vec3>,
    /// Whether the fluid terms were ever handed out for writing: until then the four
    /// arrays above are empty and the kicks are those of a dry run.
    pub(crate) fluid: bool,
    /// Viscosity μ (Pa s) and density ρ_f (kg/m³) of the fluid around each particle, for
    /// wet collisions; empty until `wet` is set.
    pub(crate) fluid_viscosity: Vec<f64>,
    pub(crate) fluid_density: Vec<f64>,
    /// Whether the wet fluid properties were ever handed out for writing.
    pub(crate) wet: bool,
    /// index of each id, `u32::MAX` once removed.
    index_of_id: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// The id the next pushed sphere will get.
    pub(crate) fn next_id(&self) -> u64 {
        self.index_of_id.len() as u64
    }

    /// Appends a sphere of density `density` (kg/m³); returns its new id.
    pub(crate) fn push(&mut self, s: &ParticleSpec, density: f64) -> Result<u64, DemError> {
        let id = self.next_id();
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        let field = if !finite(&s.position) {
            Some("position")
        } else if !finite(&s.velocity) {
            Some("velocity")
        } else if !finite(&s.angular_velocity) {
            Some("angular velocity")
        } else if !(s.radius.is_finite() && s.radius > 0.0) {
            Some("radius")
        } else {
            None
        };
        if let Some(field) = field {
            return Err(DemError::NonFinite { id, field, step: 0 });
        }
        if self.len() >= NONE as usize - 1 {
            return Err(DemError::InvalidParameter {
                name: "particle count",
                value: self.len() as f64,
                reason: "at most 2³² − 2 particles",
            });
        }
        let m = density * 4.0 / 3.0 * std::f64::consts::PI * s.radius.powi(3);
        self.index_of_id.push(self.id.len() as u32);
        self.id.push(id);
        self.position.push(s.position);
        self.velocity.push(s.velocity);
        self.omega.push(s.angular_velocity);
        self.radius.push(s.radius);
        self.mass.push(m);
        self.inertia.push(0.4 * m * s.radius * s.radius);
        self.material.push(s.material as u32);
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.ext_force.push(Vec3::zeros());
        self.ext_torque.push(Vec3::zeros());
        if self.fluid {
            self.drag.push(0.0);
            self.fluid_velocity.push(Vec3::zeros());
            self.added_mass.push(0.0);
            self.fluid_impulse.push(Vec3::zeros());
        }
        if self.wet {
            self.fluid_viscosity.push(0.0);
            self.fluid_density.push(0.0);
        }
        Ok(id)
    }

    /// Removes the particle `id` (the last particle takes its slot).
    pub(crate) fn remove(&mut self, id: u64) -> Result<(), DemError> {
        let i = self.index_of(id).ok_or(DemError::UnknownId(id))?;
        let last = self.len() - 1;
        let moved = self.id[last];
        self.id.swap_remove(i);
        self.position.swap_remove(i);
        self.velocity.swap_remove(i);
        self.omega.swap_remove(i);
        self.radius.swap_remove(i);
        self.mass.swap_remove(i);
        self.inertia.swap_remove(i);
        self.material.swap_remove(i);
        self.force.swap_remove(i);
        self.torque.swap_remove(i);
        self.ext_force.swap_remove(i);
        self.ext_torque.swap_remove(i);
        if self.fluid {
            self.drag.swap_remove(i);
            self.fluid_velocity.swap_remove(i);
            self.added_mass.swap_remove(i);
            self.fluid_impulse.swap_remove(i);
        }
        if self.wet {
            self.fluid_viscosity.swap_remove(i);
            self.fluid_density.swap_remove(i);
        }
        self.index_of_id[moved as usize] = i as u32;
        self.index_of_id[id as usize] = NONE;
        Ok(())
    }

    /// Reorders every array so that new slot k holds old slot `order[k]`.
    pub(crate) fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let p: Vec<T> = order.iter().map(|&o| v[o as usize]).collect();
            *v = p;
        }
        apply(&mut self.id, order);
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.omega, order);
        apply(&mut self.radius, order);
        apply(&mut self.mass, order);
        apply(&mut self.inertia, order);
        apply(&mut self.material, order);
        apply(&mut self.force, order);
        apply(&mut self.torque, order);
        apply(&mut self.ext_force, order);
        apply(&mut self.ext_torque, order);
        if self.fluid {
            apply(&mut self.drag, order);
            apply(&mut self.fluid_velocity, order);
            apply(&mut self.added_mass, order);
            apply(&mut self.fluid_impulse, order);
        }
        if self.wet {
            apply(&mut self.fluid_viscosity, order);
            apply(&mut self.fluid_density, order);
        }
        for (k, &id) in self.id.iter().enumerate() {
            self.index_of_id[id as usize] = k as u32;
        }
    }

    /// Storage index of particle `id`, if present.
    pub fn index_of(&self, id: u64) -> Option<usize> {
        match self.index_of_id.get(id as usize) {
            Some(&i) if i != NONE => Some(i as usize),
            _ => None,
        }
    }

    /// Ids, by storage index.
    pub fn ids(&self) -> &[u64] {
        &self.id
    }
    /// Centres (m).
    pub fn positions(&self) -> &[Vec3] {
        &self.position
    }
    /// Velocities (m/s).
    pub fn velocities(&self) -> &[Vec3] {
        &self.velocity
    }
    /// Velocities, mutable (m/s).
    pub fn velocities_mut(&mut self) -> &mut [Vec3] {
        &mut self.velocity
    }
    /// Angular velocities (rad/s).
    pub fn angular_velocities(&self) -> &[Vec3] {
        &self.omega
    }
    /// Angular velocities, mutable (rad/s).
    pub fn angular_velocities_mut(&mut self) -> &mut [Vec3] {
        &mut self.omega
    }
    /// Radii (m).
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }
    /// Masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }
    /// Moments of inertia (kg m²).
    pub fn inertias(&self) -> &[f64] {
        &self.inertia
    }
    /// Material indices (into the material table, as [`ParticleSpec::material`]), by
    /// storage index; stored as 4 bytes each.
    pub fn materials(&self) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.material.iter().map(|&m| m as usize)
    }
    /// Material index of the particle at storage index `index`, if there is one.
    pub fn material(&self, index: usize) -> Option<usize> {
        self.material.get(index).map(|&m| m as usize)
    }
    /// Contact forces of the last step (N): the sum of every particle–particle and
    /// particle–wall contact force on each particle; gravity, external forces and the
    /// fluid terms excluded. The walls' share is [`crate::World::wall_contacts`].
    pub fn contact_forces(&self) -> &[Vec3] {
        &self.force
    }
    /// Contact torques of the last step (N m), particle and wall contacts.
    pub fn contact_torques(&self) -> &[Vec3] {
        &self.torque
    }
    /// External forces (N), held until changed.
    pub fn external_forces(&self) -> &[Vec3] {
        &self.ext_force
    }
    /// External forces, mutable (N): what a fluid coupling sets.
    pub fn external_forces_mut(&mut self) -> &mut [Vec3] {
        self.external = true;
        &mut self.ext_force
    }
    /// External torques (N m).
    pub fn external_torques(&self) -> &[Vec3] {
        &self.ext_torque
    }
    /// External torques, mutable (N m).
    pub fn external_torques_mut(&mut self) -> &mut [Vec3] {
        self.external = true;
        &mut self.ext_torque
    }

    /// The fluid terms, mutable, by storage index: what a coupling sets once per fluid
    /// step (the drag coefficient c, the fluid velocity u_f and the added mass m_a; see
    /// [`FluidTermsMut`]). The first call allocates them, zero, for every particle and
    /// switches the kicks to the implicit drag of [`crate::integrate`]: with m_eff =
    /// m + m_a, each half kick of length h/2 solves
    /// v' = v + (h/2) [F_c + F_ext + m g + c (u_f − v')]/m_eff. Particles added later
    /// start with zero terms. The values are checked (finite, c and m_a ≥ 0) at the next
    /// [`crate::World::run`].
    pub fn fluid_terms_mut(&mut self) -> FluidTermsMut<'_> {
        if !self.fluid {
            let n = self.len();
            self.drag = vec![0.0; n];
            self.fluid_velocity = vec![Vec3::zeros(); n];
            self.added_mass = vec![0.0; n];
            self.fluid_impulse = vec![Vec3::zeros(); n];
            self.fluid = true;
        }
        FluidTermsMut {
            drag: &mut self.drag,
            fluid_velocity: &mut self.fluid_velocity,
            added_mass: &mut self.added_mass,
        }
    }
    /// Whether fluid terms are set ([`Particles::fluid_terms_mut`] was called).
    pub fn has_fluid_terms(&self) -> bool {
        self.fluid
    }
    /// Drag coefficients c (kg/s), by storage index; empty without fluid terms.
    pub fn drag_coefficients(&self) -> &[f64] {
        &self.drag
    }
    /// Fluid velocities u_f at the particles (m/s), by storage index; empty without fluid
    /// terms.
    pub fn fluid_velocities(&self) -> &[Vec3] {
        &self.fluid_velocity
    }
    /// Added masses m_a (kg), by storage index; empty without fluid terms.
    pub fn added_masses(&self) -> &[f64] {
        &self.added_mass
    }
    /// The drag impulse each particle received since the last reset (N s), by storage
    /// index; empty without fluid terms: J = Σ (h/2) c (u_f − v') over every half kick,
    /// v' the velocity that half kick ended with. The fluid is owed −J (Newton's third
    /// law). The storage is re-sorted by cell inside the sub-steps and a removal moves
    /// the last particle into the removed slot, and J moves with its particle: entry i
    /// belongs to the particle `ids()[i]` of the same moment.
    pub fn fluid_impulse(&self) -> &[Vec3] {
        &self.fluid_impulse
    }
    /// Sets every drag impulse to zero (nothing without fluid terms).
    pub fn reset_fluid_impulse(&mut self) {
        self.fluid_impulse
            .iter_mut()
            .for_each(|j| *j = Vec3::zeros());
    }

    /// The surrounding fluid's viscosity and density, mutable, by storage index: what a
    /// coupling sets for the wet-collision model ([`WetFluidMut`]). The first call
    /// allocates them, zero (dry), for every particle; particles added later start at
    /// zero. The values are checked (finite, ≥ 0) at the next [`crate::World::run`].
    pub fn wet_fluid_mut(&mut self) -> WetFluidMut<'_> {
        if !self.wet {
            let n = self.len();
            self.fluid_viscosity = vec![0.0; n];
            self.fluid_density = vec![0.0; n];
            self.wet = true;
        }
        WetFluidMut {
            viscosity: &mut self.fluid_viscosity,
            density: &mut self.fluid_density,
        }
    }
    /// Viscosity of the fluid around each particle (Pa s), by storage index; empty until
    /// [`Particles::wet_fluid_mut`] is first called.
    pub fn fluid_viscosities(&self) -> &[f64] {
        &self.fluid_viscosity
    }
    /// Density of the fluid around each particle (kg/m³), by storage index; empty until
    /// [`Particles::wet_fluid_mut`] is first called.
    pub fn fluid_densities(&self) -> &[f64] {
        &self.fluid_density
    }

    /// Heap bytes held by the arrays (the fluid terms' 64 B a particle included once
    /// allocated).
    pub fn memory_bytes(&self) -> usize {
        let v3 = std::mem::size_of::<Vec3>();
        self.id.capacity() * 8
            + (self.position.capacity()
                + self.velocity.capacity()
                + self.omega.capacity()
                + self.force.capacity()
                + self.torque.capacity()
                + self.ext_force.capacity()
                + self.ext_torque.capacity()
                + self.fluid_velocity.capacity()
                + self.fluid_impulse.capacity())
                * v3
            + (self.radius.capacity()
                + self.mass.capacity()
                + self.inertia.capacity()
                + self.drag.capacity()
                + self.added_mass.capacity()
                + self.fluid_viscosity.capacity()
                + self.fluid_density.capacity())
                * 8
            + self.material.capacity() * 4
            + self.index_of_id.capacity() * 4
    }
}

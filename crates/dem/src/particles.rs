//! Spheres as a structure of arrays.
//!
//! Each sphere has a stable id (never reused), position x (m), velocity v (m/s), angular
//! velocity ω (rad/s), radius R (m), mass m = ρ (4/3) π R³ (kg), moment of inertia
//! I = (2/5) m R² (kg m², solid sphere), a material index, the contact force and torque
//! of the current step (N, N m), and an external force and torque (N, N m) set by a
//! coupling and held over DEM sub-steps. Storage order is not stable (the world sorts
//! particles by cell for locality and removal swaps in the last particle): look a
//! particle up by id with [`Particles::index_of`].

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
    /// A sphere at rest.
    pub fn at_rest(position: Vec3, radius: f64, material: usize) -> ParticleSpec {
        ParticleSpec {
            position,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            radius,
            material,
        }
    }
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

    /// Appends a sphere of density `density` (kg/m³); returns its new id.
    pub(crate) fn push(&mut self, s: &ParticleSpec, density: f64) -> Result<u64, DemError> {
        let id = self.index_of_id.len() as u64;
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
    /// Material indices.
    pub fn materials(&self) -> &[u32] {
        &self.material
    }
    /// Contact forces of the last step, walls and gravity excluded (N).
    pub fn contact_forces(&self) -> &[Vec3] {
        &self.force
    }
    /// Contact torques of the last step (N m).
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

    /// Heap bytes held by the arrays.
    pub fn memory_bytes(&self) -> usize {
        let v3 = std::mem::size_of::<Vec3>();
        self.id.capacity() * 8
            + (self.position.capacity()
                + self.velocity.capacity()
                + self.omega.capacity()
                + self.force.capacity()
                + self.torque.capacity()
                + self.ext_force.capacity()
                + self.ext_torque.capacity())
                * v3
            + (self.radius.capacity() + self.mass.capacity() + self.inertia.capacity()) * 8
            + self.material.capacity() * 4
            + self.index_of_id.capacity() * 4
    }
}

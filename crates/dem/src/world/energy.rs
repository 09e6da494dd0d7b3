//! Energies, contacts (particle pairs, and each wall's count and load) and memory of a
//! world.

use super::World;
use super::forces::wall_contact;
use crate::Vec3;
use crate::contact::wet::NOT_STARTED;
use crate::pair_pass::FarShare;

/// The particles touching one wall and the force they exert on it
/// ([`World::wall_contacts`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallContacts {
    /// Number of particles touching the wall (overlap δ = R − g > 0).
    pub count: usize,
    /// Total force the particles exert on the wall (N): minus the sum of the wall's
    /// contact forces on them (normal, tangential and damping parts). A sphere of mass
    /// m resting on a floor under gravity g presses it with m g.
    pub force: Vec3,
}

impl World {
    /// Translational plus rotational kinetic energy (J).
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .map(|i| {
                0.5 * p.mass[i] * p.velocity[i].norm_squared()
                    + 0.5 * p.inertia[i] * p.omega[i].norm_squared()
            })
            .sum()
    }

    /// Gravitational potential energy −Σ m g·x (J).
    pub fn gravitational_energy(&self) -> f64 {
        let p = &self.particles;
        p.mass
            .iter()
            .zip(&p.position)
            .map(|(m, x)| -m * self.params.gravity.dot(x))
            .sum()
    }

    /// Elastic energy stored in the normal springs of particle and wall contacts (J).
    pub fn elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let mut e = 0.0;
        for (i, j) in self.nlist.pairs() {
            let delta = p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
            if delta > 0.0 {
                let r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                let pp = self
                    .materials
                    .pair(p.material[i] as usize, p.material[j] as usize);
                e += self.law.normal_energy(pp, r_star, delta);
            }
        }
        // Before the first step the wall lists are not built yet: no wall contact is
        // listed, so none is counted (regression: this indexed an empty list).
        for i in 0..p.len() {
            for k in self.wlists.row(i) {
                let wall = &self.walls[self.wlists.wall[k] as usize];
                if let Some((g, _)) = wall.gap(&p.position[i], p.radius[i]) {
                    let pp = self.materials.pair(p.material[i] as usize, wall.material);
                    e += self.law.normal_energy(pp, p.radius[i], p.radius[i] - g);
                }
            }
        }
        e
    }

    /// Kinetic energy per particle (J).
    pub fn kinetic_energy_per_particle(&self) -> f64 {
        if self.particles.is_empty() {
            0.0
        } else {
            self.kinetic_energy() / self.particles.len() as f64
        }
    }

    /// The contacts of each wall, in wall order ([`World::walls`]): how many particles
    /// touch it and the force they exert on it (N). The contact law is evaluated at the
    /// current positions and velocities with the tangential springs the last step left
    /// (without advancing them), so after a step it is the force that step's force
    /// pass would give at the end-of-step velocities; for contacts at rest the two agree.
    /// Uses the wall lists of the last step: before the first step (or after
    /// [`World::particles_mut`] moved particles) no contact is listed yet.
    pub fn wall_contacts(&self) -> Vec<WallContacts> {
        let mut out = vec![WallContacts::default(); self.walls.len()];
        let p = &self.particles;
        let wl = &self.wlists;
        let wet = self.wet.is_some() && wl.wet.len() == wl.history.len();
        for i in 0..p.len() {
            for k in wl.row(i) {
                let w = wl.wall[k] as usize;
                let wall = &self.walls[w];
                let (x, v, om) = (&p.position[i], &p.velocity[i], &p.omega[i]);
                let contact =
                    wall_contact(wall, x, v, om, p.radius[i], p.mass[i], p.inertia[i], 0.0);
                let Some((input, _)) = contact else {
                    continue;
                };
                let mut pair = *self.materials.pair(p.material[i] as usize, wall.material);
                if wet && wl.wet[k] != NOT_STARTED {
                    pair.damping = wl.wet[k];
                }
                let mut spring = wl.history[k];
                let o = self.law.evaluate(&pair, &input, &mut spring);
                out[w].count += 1;
                out[w].force -= o.force;
            }
        }
        out
    }

    /// Number of particle–particle pairs currently in contact (wall contacts are
    /// [`World::wall_contacts`]).
    pub fn contact_count(&self) -> usize {
        let p = &self.particles;
        self.nlist
            .pairs()
            .filter(|&(i, j)| (p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j])
            .count()
    }

    /// Heap bytes held by the world: particles, neighbour list with contact history, wall
    /// lists and force buffers.
    pub fn memory_bytes(&self) -> usize {
        let far: usize = self.far.iter().map(|b| b.capacity()).sum();
        self.particles.memory_bytes()
            + self.nlist.memory_bytes()
            + self.wlists.memory_bytes()
            + far * std::mem::size_of::<FarShare>()
            + self.far.capacity() * std::mem::size_of::<Vec<FarShare>>()
            + self.ids_at_build.as_ref().map_or(0, |v| v.capacity() * 8)
            + self.wall_disp_at_build.capacity() * std::mem::size_of::<Vec3>()
    }
}

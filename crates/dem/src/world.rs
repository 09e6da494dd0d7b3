//! The DEM world: particles, materials, contact law, walls, neighbour list and the step.
//!
//! One step of size h (velocity Verlet, see [`crate::integrate`]):
//! 1. half kick with the forces of the previous step and drift, in one pass that also
//!    zeroes the contact forces and finds the largest displacement; walls translate;
//! 2. rebuild the neighbour and wall lists if some particle may have moved more than half
//!    the skin (re-sorting the storage by cell every `resort_interval` rebuilds), or else
//!    the contact list alone if some particle moved more than half the contact skin (see
//!    [`crate::neighbour`]); 3. contact forces: every pair of the contact list is
//!    evaluated once, by fixed chunks of `ROWS` owner rows in three
//!    phases (chunks c ≡ 0, 1, 2 mod 3), each chunk adding the owner's and the partner's
//!    share at once into its window of rows c − 1 … c + 1, which the other chunks of its
//!    phase do not touch; the order of the additions is fixed by the list alone, so 1 and
//!    N threads give bitwise the same result; then walls, per particle; 4. half kick;
//!    non-finite check (after the drift and after the kick). With fluid terms both half
//!    kicks are implicit in the drag (see *Coupling to a fluid* below).
//!
//! A requested step above the stable one ([`crate::timestep`]) is refused, or split into
//! sub-steps when [`SubCycling::Allow`] is given; external forces are held over sub-steps.
//!
//! # Coupling to a fluid
//!
//! A coupling sets, once per fluid step, the external force and torque
//! ([`World::external_forces_mut`]: buoyancy and pressure gradient, the fluid-acceleration
//! part of the added mass, lift, capillary force) and the fluid terms
//! ([`World::fluid_terms_mut`]: drag coefficient c, fluid velocity u_f, added mass m_a;
//! Li & Li 2017, Particuology, eq. (9), (11)–(15)), all held over the sub-steps of [`World::step`]. The
//! half kicks are then implicit in the drag ([`crate::integrate`]), stable for any
//! relaxation time m_eff/c, and each adds its drag impulse (h/2) c (u_f − v') to the
//! particle's sum J. After the step the coupling reads J ([`World::take_fluid_impulse`],
//! which also resets it) and gives the fluid −J: over the step, for each particle,
//!
//! (m + m_a)(v_end − v_start) = J + the sum over the half kicks of (h/2)(F_c + F_ext + m g),
//!
//! so the momentum the drag gives the particles is exactly what the fluid loses. The
//! reaction to the implicit added mass, m_a (v_end − v_start), is the coupling's to
//! form from the velocities. The storage is re-sorted by cell inside the sub-steps (and
//! a removal moves the last particle into the freed slot); every per-particle array,
//! J included, moves with its particle, so entry i of any array after the step belongs to
//! `particles().ids()[i]`. A world that never had fluid terms set runs the plain kicks,
//! which read none of them.

use crate::neighbour::NeighbourList;
use crate::pair_pass::FarShare;
use crate::particles::{ParticleSpec, Particles};
use crate::timestep::SubCycling;
use crate::walls::{Wall, WallLists};
use crate::{ContactLaw, DemError, MaterialTable, PairProperties, Vec3};

mod coupling;
mod energy;
mod forces;
mod limits;
mod params;
mod run;
mod state;
use crate::contact::wet::WetModel;
pub use energy::WallContacts;
use params::check_policy;
pub use params::{INITIAL_OVERLAP_TOLERANCE, OverlapPolicy, WorldParams};
pub use state::{WORLD_STATE_FORMAT, WorldState};

/// A DEM simulation.
#[derive(Clone, Debug)]
pub struct World {
    particles: Particles,
    materials: MaterialTable,
    law: ContactLaw,
    walls: Vec<Wall>,
    params: WorldParams,
    nlist: NeighbourList,
    wlists: WallLists,
    wall_disp_at_build: Vec<Vec3>,
    /// The pair properties when every particle has the same material, found at each list
    /// build (every change of the particle set goes through one).
    uniform_pair: Option<PairProperties>,
    /// Partner shares of contacts whose partner lies outside the owner's window, one
    /// buffer per chunk of `ROWS` owner rows (empty when the storage is sorted by cell
    /// and a cell layer holds fewer than `ROWS` particles).
    far: Vec<Vec<FarShare>>,
    /// The ids of the storage slots at the last list build, kept only from a re-sort or
    /// a removal until the next build (the springs are carried over by id).
    ids_at_build: Option<Vec<u64>>,
    dt: f64,
    substeps: usize,
    /// The sub-steps the last [`World::step`] or [`World::run`] step took (0 before).
    last_substeps: usize,
    sub_cycling: SubCycling,
    step: u64,
    time: f64,
    needs_init: bool,
    /// The wet-collision model, when on ([`World::set_wet_collisions`]).
    wet: Option<WetModel>,
}

impl World {
    /// An empty world.
    pub fn new(
        materials: MaterialTable,
        law: ContactLaw,
        params: WorldParams,
    ) -> Result<World, DemError> {
        if !(params.skin_fraction.is_finite() && params.skin_fraction > 0.0) {
            return Err(DemError::InvalidParameter {
                name: "skin_fraction",
                value: params.skin_fraction,
                reason: "must be finite and > 0",
            });
        }
        let c = params.contact_skin_fraction;
        if !(c.is_finite() && c > 0.0 && c <= 1.0) {
            return Err(DemError::InvalidParameter {
                name: "contact_skin_fraction",
                value: c,
                reason: "must be in (0, 1]",
            });
        }
        if !params.gravity.iter().all(|g| g.is_finite()) {
            return Err(DemError::InvalidParameter {
                name: "gravity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        check_policy(&params.time_step)?;
        if materials.damping_model() != law.damping {
            return Err(DemError::Unsupported(format!(
                "the material table was solved for damping {:?}, the contact law has {:?}; \
                 build the table with MaterialTable::for_law(materials, &law)",
                materials.damping_model(),
                law.damping
            )));
        }
        Ok(World {
            particles: Particles::default(),
            materials,
            law,
            walls: Vec::new(),
            params,
            nlist: NeighbourList::new(0.0),
            wlists: WallLists::default(),
            wall_disp_at_build: Vec::new(),
            uniform_pair: None,
            far: Vec::new(),
            ids_at_build: None,
            dt: 0.0,
            substeps: 1,
            last_substeps: 0,
            sub_cycling: SubCycling::Refuse,
            step: 0,
            time: 0.0,
            needs_init: true,
            wet: None,
        })
    }

    /// Adds a sphere; returns its id. Refused with [`DemError::OutsideWall`] when its
    /// centre lies outside a wall (the wall's index and the distance in the error), with
    /// [`DemError::UnknownMaterial`] for a material not in the table, and for a non-finite
    /// position, velocity or radius.
    pub fn add_particle(&mut self, spec: ParticleSpec) -> Result<u64, DemError> {
        let m = self
            .materials
            .material(spec.material)
            .ok_or(DemError::UnknownMaterial(spec.material))?;
        if !m.youngs_modulus.is_finite() {
            return Err(DemError::InvalidParameter {
                name: "particle youngs_modulus",
                value: m.youngs_modulus,
                reason: "particles must have a finite E (only walls may be rigid)",
            });
        }
        let density = m.density;
        // A non-finite position is the push's error (it names the field).
        if spec.position.iter().all(|c| c.is_finite()) {
            self.inside_walls(self.particles.next_id(), &spec.position, &self.walls)?;
        }
        self.needs_init = true;
        self.particles.push(&spec, density)
    }

    /// Refuses a centre `x` (of particle `id`) outside any of `walls`, naming the first
    /// such wall (its index in the world) and the distance.
    fn inside_walls(&self, id: u64, x: &Vec3, walls: &[Wall]) -> Result<(), DemError> {
        let first = self.walls.len() - walls.len();
        match walls.iter().position(|w| !w.contains(x)) {
            None => Ok(()),
            Some(k) => Err(DemError::OutsideWall {
                id,
                x: x.x,
                y: x.y,
                z: x.z,
                wall: first + k,
                distance: walls[k].distance_outside(x),
            }),
        }
    }

    /// Removes the particle `id`.
    pub fn remove_particle(&mut self, id: u64) -> Result<(), DemError> {
        if self.particles.index_of(id).is_some() && self.ids_at_build.is_none() {
            self.ids_at_build = Some(self.particles.id.clone());
        }
        self.particles.remove(id)?;
        self.needs_init = true;
        Ok(())
    }

    /// Adds a wall; returns its index. Refused with [`DemError::OutsideWall`] when a
    /// particle already added lies outside it.
    pub fn add_wall(&mut self, wall: Wall) -> Result<usize, DemError> {
        if self.materials.material(wall.material).is_none() {
            return Err(DemError::UnknownMaterial(wall.material));
        }
        if !wall.velocity.iter().all(|c| c.is_finite()) {
            return Err(DemError::InvalidParameter {
                name: "wall velocity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        self.walls.push(wall);
        let p = &self.particles;
        let new = std::slice::from_ref(&self.walls[self.walls.len() - 1]);
        if let Some(e) =
            p.id.iter()
                .zip(&p.position)
                .find_map(|(&id, x)| self.inside_walls(id, x, new).err())
        {
            self.walls.pop();
            return Err(e);
        }
        self.needs_init = true;
        Ok(self.walls.len() - 1)
    }

    /// The particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// The particles, mutable (velocities, external forces…); the lists and forces are
    /// refreshed before the next step.
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.needs_init = true;
        &mut self.particles
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Sets the velocity of wall `index` (m/s).
    pub fn set_wall_velocity(&mut self, index: usize, velocity: Vec3) -> Result<(), DemError> {
        if !velocity.iter().all(|c| c.is_finite()) {
            return Err(DemError::InvalidParameter {
                name: "wall velocity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        let n = self.walls.len();
        let w = self
            .walls
            .get_mut(index)
            .ok_or(DemError::InvalidParameter {
                name: "wall index",
                value: index as f64,
                reason: if n == 0 {
                    "there are no walls"
                } else {
                    "out of range"
                },
            })?;
        w.velocity = velocity;
        Ok(())
    }

    /// The material table.
    pub fn materials(&self) -> &MaterialTable {
        &self.materials
    }

    /// The contact law.
    pub fn law(&self) -> &ContactLaw {
        &self.law
    }

    /// The neighbour list.
    pub fn neighbour_list(&self) -> &NeighbourList {
        &self.nlist
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sub-steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The step of one [`World::step`] call (s).
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Sub-steps per [`World::step`] call, as planned now (re-planned at the next step
    /// when the particles or walls changed).
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Sub-steps the last [`World::step`] took (each step of the last [`World::run`]);
    /// 0 before the first step. Its sub-step is `time_step() / last_substeps()` unless
    /// the step was changed since.
    pub fn last_substeps(&self) -> usize {
        self.last_substeps
    }

    /// The world settings.
    pub fn params(&self) -> &WorldParams {
        &self.params
    }
}

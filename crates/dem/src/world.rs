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
//! Li & Li 2017, eq. (9), (11)–(15)), all held over the sub-steps of [`World::step`]. The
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

use crate::contact::wet::{CoefficientTable, NOT_STARTED, WetCollisions, WetModel};
use crate::contact::{ContactInput, ContactLaw};
use crate::integrate::{MIN_LEN, first_non_finite, kick_check, kick_drift};
use crate::neighbour::{NeighbourList, ROWS};
use crate::pair_pass::{FarShare, PairPass, WetPass, Window};
use crate::particles::{FluidTermsMut, ParticleSpec, Particles, WetFluidMut};
use crate::timestep::{StepLimits, SubCycling, TimeStepPolicy, hertz_contact_time, rayleigh_time};
use crate::walls::{Wall, WallLists};
use crate::{DemError, MaterialTable, NormalModel, PairProperties, Vec3};
use rayon::prelude::*;

mod state;
pub use state::{WORLD_STATE_FORMAT, WorldState};

/// What to do with particles overlapping at the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OverlapPolicy {
    /// Overlaps above 5 % of the smaller radius are an error listing the first pairs.
    Error,
    /// Push overlapping pairs apart (and out of walls) for at most `iterations` sweeps.
    Relax {
        /// Maximum number of relaxation sweeps.
        iterations: usize,
    },
}

/// The fraction of the smaller radius an initial overlap may reach.
pub const INITIAL_OVERLAP_TOLERANCE: f64 = 0.05;

/// World settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldParams {
    /// Gravity (m/s²), default (0, 0, −9.81).
    pub gravity: Vec3,
    /// Verlet skin as a fraction of the largest diameter (default 0.2).
    pub skin_fraction: f64,
    /// Skin of the contact list, the pairs the force pass walks, as a fraction of the
    /// Verlet skin, in (0, 1] (default 0.05; 1 walks the whole Verlet list). Results do
    /// not depend on it; a thinner skin walks fewer pairs but rebuilds the contact list
    /// (from the Verlet list, without a grid) more often.
    pub contact_skin_fraction: f64,
    /// Re-sort the particle storage by cell every this many list builds (0 = never;
    /// default 10).
    pub resort_interval: u64,
    /// Initial-overlap policy (default [`OverlapPolicy::Error`]).
    pub overlap_policy: OverlapPolicy,
    /// Time-step policy.
    pub time_step: TimeStepPolicy,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            skin_fraction: 0.2,
            contact_skin_fraction: 0.05,
            resort_interval: 10,
            overlap_policy: OverlapPolicy::Error,
            time_step: TimeStepPolicy::default(),
        }
    }
}

/// Checks that every field of a time-step policy is finite and positive.
fn check_policy(tp: &TimeStepPolicy) -> Result<(), DemError> {
    for (name, v) in [
        ("rayleigh_fraction", tp.rayleigh_fraction),
        ("contact_fraction", tp.contact_fraction),
        ("max_impact_speed", tp.max_impact_speed),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(DemError::InvalidParameter {
                name,
                value: v,
                reason: "must be finite and > 0",
            });
        }
    }
    Ok(())
}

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
            return Err(DemError::Unsupported(
                "the material table was solved for a different damping model than the contact law's".into(),
            ));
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

    /// Adds a sphere; returns its id.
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
        self.needs_init = true;
        self.particles.push(&spec, density)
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

    /// Adds a wall; returns its index.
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

    /// External forces, mutable (N), without forcing a list rebuild: the coupling hook.
    pub fn external_forces_mut(&mut self) -> &mut [Vec3] {
        self.particles.external_forces_mut()
    }

    /// External torques, mutable (N m), without forcing a list rebuild.
    pub fn external_torques_mut(&mut self) -> &mut [Vec3] {
        self.particles.external_torques_mut()
    }

    /// The fluid terms, mutable, by storage index, without forcing a list rebuild: the
    /// drag coefficient c ≥ 0 (kg/s), the fluid velocity u_f (m/s) and the added mass
    /// m_a ≥ 0 (kg) of each particle, held over the sub-steps until changed (see
    /// [`Particles::fluid_terms_mut`] and the module docs). The first call allocates them
    /// (zero) and switches the kicks to the implicit drag; [`World::run`] checks them.
    pub fn fluid_terms_mut(&mut self) -> FluidTermsMut<'_> {
        self.particles.fluid_terms_mut()
    }

    /// Copies the drag impulse J of each particle (N s, by storage index, see
    /// [`Particles::fluid_impulse`]) into `out` and resets it to zero; `out` must hold
    /// one vector a particle. Without fluid terms `out` is zeroed. The fluid is owed −J.
    pub fn take_fluid_impulse(&mut self, out: &mut [Vec3]) -> Result<(), DemError> {
        let p = &mut self.particles;
        if out.len() != p.len() {
            return Err(DemError::InvalidParameter {
                name: "impulse buffer length",
                value: out.len() as f64,
                reason: "must equal the particle count",
            });
        }
        if p.fluid {
            out.copy_from_slice(&p.fluid_impulse);
            p.reset_fluid_impulse();
        } else {
            out.iter_mut().for_each(|j| *j = Vec3::zeros());
        }
        Ok(())
    }

    /// Switches the wet-collision model of Legendre et al. (2006) on (`Some`) or off
    /// (see [`crate::contact::wet`]): each contact that starts takes the restitution
    /// e_dry exp(−β/St) of its impact Stokes number, none below St_c, and keeps it until
    /// it ends (a contact touching when the model is switched on takes it from its
    /// approach speed at the next step). The fluid around each particle is set with
    /// [`World::wet_fluid_mut`] (allocated here, zero: dry, until set). Switching it on
    /// tabulates the damping coefficient against the restitution (64 integrations of
    /// the contact oscillator, about 0.1 s) unless the model is on already; refused for
    /// damping `none` or a parameter out of range.
    pub fn set_wet_collisions(&mut self, model: Option<WetCollisions>) -> Result<(), DemError> {
        match model {
            None => self.wet = None,
            Some(params) => {
                params.validate()?;
                match &mut self.wet {
                    Some(w) => w.params = params,
                    None => {
                        let table = CoefficientTable::new(self.law.damping)?;
                        self.wet = Some(WetModel { params, table });
                        self.particles.wet_fluid_mut();
                    }
                }
            }
        }
        // The lists take their slots now (a contact already touching starts its wet
        // restitution at the next step) and carry them from their next builds on,
        // without re-initialising the world.
        let on = self.wet.is_some();
        self.nlist = std::mem::take(&mut self.nlist).with_wet(on);
        let slots = |n: usize| if on { vec![NOT_STARTED; n] } else { Vec::new() };
        if self.nlist.contacts.wet.len() != self.nlist.contacts.spring.len() || !on {
            self.nlist.contacts.wet = slots(self.nlist.contacts.spring.len());
        }
        if self.wlists.wet.len() != self.wlists.history.len() || !on {
            self.wlists.wet = slots(self.wlists.history.len());
        }
        Ok(())
    }

    /// The wet-collision parameters, when the model is on.
    pub fn wet_collisions(&self) -> Option<&WetCollisions> {
        self.wet.as_ref().map(|w| &w.params)
    }

    /// The viscosity and density of the fluid around each particle, mutable, by storage
    /// index, without forcing a list rebuild: the wet-collision model's inputs, set by a
    /// coupling once per fluid step (a bead may be in air or in water). Read only while
    /// the model is on ([`World::set_wet_collisions`]); checked at the next
    /// [`World::run`] (finite, ≥ 0).
    pub fn wet_fluid_mut(&mut self) -> WetFluidMut<'_> {
        self.particles.wet_fluid_mut()
    }

    /// Resets the drag impulse of every particle to zero, without forcing a list rebuild.
    pub fn reset_fluid_impulse(&mut self) {
        self.particles.reset_fluid_impulse();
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

    /// Changes the time-step policy (e.g. the largest expected impact speed from a
    /// scene's jet speed) and re-plans the sub-steps of the step set by
    /// [`World::set_time_step`], if one was set. An invalid policy, or one under which
    /// that step is refused ([`SubCycling::Refuse`]), is an error and leaves the policy
    /// unchanged.
    pub fn set_time_step_policy(&mut self, policy: TimeStepPolicy) -> Result<(), DemError> {
        check_policy(&policy)?;
        let old = std::mem::replace(&mut self.params.time_step, policy);
        if self.dt > 0.0 {
            let substeps = self.substeps;
            if let Err(e) = self.plan_substeps() {
                self.params.time_step = old;
                self.substeps = substeps;
                return Err(e);
            }
        }
        Ok(())
    }

    /// Time-step limits of the current particles, walls and materials.
    pub fn step_limits(&self) -> StepLimits {
        let p = &self.particles;
        let nm = self.materials.len();
        let mut r_min = vec![f64::INFINITY; nm];
        for (r, &m) in p.radius.iter().zip(&p.material) {
            r_min[m as usize] = r_min[m as usize].min(*r);
        }
        let v = self.params.time_step.max_impact_speed;
        let (mut t_r, mut t_c) = (f64::INFINITY, f64::INFINITY);
        let contact = |pp: &crate::PairProperties, m_star: f64, r_star: f64| match self.law.normal {
            NormalModel::Hertz => hertz_contact_time(m_star, r_star, pp.e_star, v),
            NormalModel::Linear { stiffness } => std::f64::consts::PI * (m_star / stiffness).sqrt(),
        };
        let mass = |a: usize, r: f64| {
            self.materials.material(a).map_or(0.0, |m| m.density) * 4.0 / 3.0
                * std::f64::consts::PI
                * r.powi(3)
        };
        for a in 0..nm {
            if !r_min[a].is_finite() {
                continue;
            }
            let Some(ma) = self.materials.material(a) else {
                continue;
            };
            t_r = t_r.min(rayleigh_time(
                r_min[a],
                ma.density,
                ma.youngs_modulus,
                ma.poisson_ratio,
            ));
            for b in 0..nm {
                if r_min[b].is_finite() {
                    let (m1, m2) = (mass(a, r_min[a]), mass(b, r_min[b]));
                    let (r1, r2) = (r_min[a], r_min[b]);
                    t_c = t_c.min(contact(
                        self.materials.pair(a, b),
                        m1 * m2 / (m1 + m2),
                        r1 * r2 / (r1 + r2),
                    ));
                }
            }
            for w in &self.walls {
                t_c = t_c.min(contact(
                    self.materials.pair(a, w.material),
                    mass(a, r_min[a]),
                    r_min[a],
                ));
            }
        }
        let tp = self.params.time_step;
        StepLimits {
            rayleigh: t_r,
            contact: t_c,
            stable: (tp.rayleigh_fraction * t_r).min(tp.contact_fraction * t_c),
        }
    }

    /// Sets the step of [`World::step`] (s); returns the sub-step used. A step above the
    /// stable one is refused unless `sub_cycling` is [`SubCycling::Allow`].
    pub fn set_time_step(&mut self, dt: f64, sub_cycling: SubCycling) -> Result<f64, DemError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: dt,
                reason: "must be finite and > 0",
            });
        }
        self.dt = dt;
        self.sub_cycling = sub_cycling;
        self.plan_substeps()?;
        Ok(self.dt / self.substeps as f64)
    }

    fn plan_substeps(&mut self) -> Result<(), DemError> {
        let lim = self.step_limits();
        if self.dt <= lim.stable {
            self.substeps = 1;
            return Ok(());
        }
        match self.sub_cycling {
            SubCycling::Allow => {
                self.substeps = (self.dt / lim.stable).ceil() as usize;
                Ok(())
            }
            SubCycling::Refuse => Err(DemError::TimeStepTooLarge {
                requested: self.dt,
                stable: lim.stable,
                rayleigh: lim.rayleigh,
                hertz: lim.contact,
                speed: self.params.time_step.max_impact_speed,
            }),
        }
    }

    /// Advances by one step ([`World::time_step`]), in [`World::substeps`] sub-steps.
    pub fn step(&mut self) -> Result<(), DemError> {
        self.run(1)
    }

    /// Runs `n` steps.
    ///
    /// Between two sub-steps the closing half kick of the one and the opening half kick
    /// and drift of the next are made in one pass over the particles: the same
    /// operations in the same order (both kicks use the same forces; with fluid terms the
    /// implicit half kick is applied twice in sequence), so the result is bitwise that of
    /// `n` calls of [`World::step`], with one pass less per sub-step. Fluid terms, when
    /// set, are checked first: c and m_a finite and ≥ 0, u_f finite.
    pub fn run(&mut self, n: usize) -> Result<(), DemError> {
        if self.dt <= 0.0 {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: self.dt,
                reason: "call set_time_step first",
            });
        }
        if n == 0 {
            return Ok(());
        }
        if self.particles.fluid {
            self.check_fluid_terms()?;
        }
        if self.wet.is_some() {
            self.check_wet_fluid()?;
        }
        if self.needs_init {
            self.plan_substeps()?;
            self.initialize()?;
        }
        self.last_substeps = self.substeps;
        let h = self.dt / self.substeps as f64;
        let total = n * self.substeps;
        for k in 0..total {
            self.substep(h, k > 0, k + 1 == total)?;
        }
        Ok(())
    }

    /// One sub-step of size `h`. With `fused`, the previous sub-step left its closing
    /// half kick to this one; with `close`, this one makes its own.
    fn substep(&mut self, h: f64, fused: bool, close: bool) -> Result<(), DemError> {
        let g = self.params.gravity;
        let (reference, margin) = self.nlist.reference();
        let (closed_bad, d2, bad) = kick_drift(&mut self.particles, reference, g, h, fused);
        if closed_bad {
            self.non_finite()?;
        }
        // Since the contact-list build; plus the drift, a bound since the Verlet build.
        let moved = if reference.len() == self.particles.len() && self.nlist.builds() > 0 {
            d2.sqrt() + margin
        } else {
            f64::INFINITY
        };
        for w in &mut self.walls {
            w.displacement += w.velocity * h;
        }
        self.step += 1;
        self.time += h;
        if bad {
            self.non_finite()?;
        }
        if self.needs_rebuild(self.nlist.drift() + moved) {
            self.rebuild();
        } else if 2.0 * moved > self.nlist.contact_skin() {
            let p = &self.particles;
            self.nlist
                .build_contacts(&p.position, &p.radius, &p.id, moved);
        }
        self.compute_forces(h);
        if close && kick_check(&mut self.particles, g, 0.5 * h) {
            self.non_finite()?;
        }
        Ok(())
    }

    /// The wet fluid properties' check of [`World::run`].
    fn check_wet_fluid(&self) -> Result<(), DemError> {
        let p = &self.particles;
        for (name, values) in [
            ("fluid viscosity", &p.fluid_viscosity),
            ("fluid density", &p.fluid_density),
        ] {
            if let Some(&v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
                return Err(DemError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and ≥ 0",
                });
            }
        }
        Ok(())
    }

    /// The fluid terms' check of [`World::run`].
    fn check_fluid_terms(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let bad = |name: &'static str, value: f64| DemError::InvalidParameter {
            name,
            value,
            reason: "must be finite and ≥ 0",
        };
        for i in 0..p.len() {
            let (c, ma, uf) = (p.drag[i], p.added_mass[i], p.fluid_velocity[i]);
            if !(c.is_finite() && c >= 0.0) {
                return Err(bad("drag coefficient", c));
            }
            if !(ma.is_finite() && ma >= 0.0) {
                return Err(bad("added mass", ma));
            }
            if !uf.iter().all(|u| u.is_finite()) {
                return Err(DemError::NonFinite {
                    id: p.id[i],
                    field: "fluid velocity",
                    step: self.step,
                });
            }
        }
        Ok(())
    }

    fn non_finite(&self) -> Result<(), DemError> {
        match first_non_finite(&self.particles) {
            Some((i, field)) => Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            }),
            None => Ok(()),
        }
    }

    fn initialize(&mut self) -> Result<(), DemError> {
        if let Some((i, field)) = first_non_finite(&self.particles) {
            return Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            });
        }
        self.check_walls()?;
        self.rebuild();
        if let OverlapPolicy::Relax { iterations } = self.params.overlap_policy {
            self.relax(iterations);
            self.rebuild();
        }
        self.check_overlaps()?;
        // Forces at the current state; the tangential springs are not advanced (Δt = 0).
        let p = &mut self.particles;
        p.force.iter_mut().for_each(|f| *f = Vec3::zeros());
        p.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
        self.compute_forces(0.0);
        self.needs_init = false;
        Ok(())
    }

    fn check_walls(&self) -> Result<(), DemError> {
        let p = &self.particles;
        for (i, x) in p.position.iter().enumerate() {
            if let Some(w) = self.walls.iter().position(|w| !w.contains(x)) {
                return Err(DemError::OutsideWall {
                    id: p.id[i],
                    x: x.x,
                    y: x.y,
                    z: x.z,
                    wall: w,
                });
            }
        }
        Ok(())
    }

    fn check_overlaps(&self) -> Result<(), DemError> {
        let p = &self.particles;
        let mut first = Vec::new();
        let mut count = 0;
        for (i, j) in self.nlist.pairs() {
            let d = (p.position[i] - p.position[j]).norm();
            let rel = (p.radius[i] + p.radius[j] - d) / p.radius[i].min(p.radius[j]);
            if rel > INITIAL_OVERLAP_TOLERANCE {
                count += 1;
                if first.len() < 5 {
                    first.push((p.id[i], p.id[j], rel));
                }
            }
        }
        if count > 0 {
            return Err(DemError::InitialOverlap { count, first });
        }
        Ok(())
    }

    /// Jacobi sweeps that move each overlapping pair apart by half its overlap each, and
    /// particles out of walls.
    fn relax(&mut self, iterations: usize) {
        let n = self.particles.len();
        let mut shift = vec![Vec3::zeros(); n];
        for _ in 0..iterations {
            shift.iter_mut().for_each(|s| *s = Vec3::zeros());
            let p = &self.particles;
            let mut worst: f64 = 0.0;
            for (i, j) in self.nlist.pairs() {
                let d = p.position[i] - p.position[j];
                let dist = d.norm();
                let ov = p.radius[i] + p.radius[j] - dist;
                if ov > 0.0 && dist > 0.0 {
                    worst = worst.max(ov / p.radius[i].min(p.radius[j]));
                    let u = d / dist * (0.5 * ov);
                    shift[i] += u;
                    shift[j] -= u;
                }
            }
            for (i, s) in shift.iter_mut().enumerate() {
                for w in &self.walls {
                    if let Some((g, nrm)) = w.gap(&(p.position[i] + *s), p.radius[i]) {
                        *s += nrm * (p.radius[i] - g);
                    }
                }
            }
            for (x, s) in self.particles.position.iter_mut().zip(&shift) {
                *x += s;
            }
            if worst <= 0.5 * INITIAL_OVERLAP_TOLERANCE {
                break;
            }
        }
    }

    fn skin(&self) -> f64 {
        let r_max = self.particles.radius.iter().cloned().fold(0.0, f64::max);
        self.params.skin_fraction * 2.0 * r_max
    }

    fn needs_rebuild(&self, d: f64) -> bool {
        let w = self
            .walls
            .iter()
            .zip(&self.wall_disp_at_build)
            .map(|(w, d0)| (w.displacement - d0).norm())
            .fold(0.0, f64::max);
        let s = self.nlist.skin();
        !(2.0 * d <= s && d + w <= s)
    }

    fn rebuild(&mut self) {
        let skin = self.skin();
        let interval = self.params.resort_interval;
        if interval > 0 && self.nlist.builds() % interval == 0 && !self.particles.is_empty() {
            let r_max = self.particles.radius.iter().cloned().fold(0.0, f64::max);
            let mut grid = crate::neighbour::CellGrid::default();
            grid.build(&self.particles.position, 2.0 * r_max + skin);
            let p = &self.particles;
            let mut order: Vec<u32> = (0..p.len() as u32).collect();
            let keys: Vec<(usize, u64)> = p
                .position
                .iter()
                .zip(&p.id)
                .map(|(x, &id)| (grid.cell_index(x), id))
                .collect();
            order.sort_unstable_by_key(|&k| keys[k as usize]);
            if self.ids_at_build.is_none() {
                self.ids_at_build = Some(self.particles.id.clone());
            }
            self.particles.permute(&order);
        }
        let wet = self.wet.is_some();
        self.nlist = std::mem::take(&mut self.nlist)
            .with_skins(skin, skin * self.params.contact_skin_fraction)
            .with_wet(wet);
        let old_ids = self.ids_at_build.take();
        let p = &self.particles;
        let old = old_ids.as_deref().unwrap_or(&p.id);
        self.nlist.build(&p.position, &p.radius, &p.id, old);
        self.wlists
            .build(&self.walls, &p.position, &p.radius, &p.id, old, skin, wet);
        self.wall_disp_at_build = self.walls.iter().map(|w| w.displacement).collect();
        self.uniform_pair = self.uniform_pair_of();
    }

    /// The pair properties when every particle has the same material.
    fn uniform_pair_of(&self) -> Option<PairProperties> {
        let mat = &self.particles.material;
        match mat.first() {
            Some(&m) if mat.iter().all(|&k| k == m) => {
                Some(*self.materials.pair(m as usize, m as usize))
            }
            _ => None,
        }
    }

    /// Adds the contact forces and torques of the current state to the (zeroed) force
    /// and torque arrays.
    ///
    /// Contact-list pairs, by chunks of `ROWS` owner rows: chunk c writes only to its
    /// *window*, the rows of chunks c − 1, c and c + 1, so chunks c ≡ k (mod 3) have
    /// disjoint windows and run in parallel in phase k (k = 0, 1, 2). Each chunk walks its
    /// rows and entries in order, evaluates each pair once, sums the owner's share in
    /// entry order and adds the partner's share at once (partners outside the window,
    /// rare once the storage is sorted by cell, go to the chunk's `far` buffer, added
    /// after phase 2 in chunk order). Which chunk adds what, and in which order, depends
    /// only on the list, never on the thread count, so 1 and N threads give bitwise the
    /// same sums. Then the walls, per particle in wall order.
    fn compute_forces(&mut self, h: f64) {
        let p = &mut self.particles;
        let n = p.len();
        let nl = &mut self.nlist;
        let n_chunks = n.div_ceil(ROWS);
        self.far.resize_with(n_chunks, Vec::new);
        let cl = &mut nl.contacts;
        // The springs of each chunk's entries.
        // The wet slots of each chunk's entries (empty slices without the wet model).
        let wet_on = cl.wet.len() == cl.spring.len() && self.wet.is_some();
        let mut slots = Vec::with_capacity(n_chunks);
        let mut rest = &mut cl.spring[..];
        let mut wet_rest = &mut cl.wet[..];
        for c in 0..n_chunks {
            let (a, b) = (cl.offsets[c * ROWS], cl.offsets[((c + 1) * ROWS).min(n)]);
            let (head, tail) = std::mem::take(&mut rest).split_at_mut((b - a) as usize);
            let len = if wet_on { (b - a) as usize } else { 0 };
            let (wet_head, wet_tail) = std::mem::take(&mut wet_rest).split_at_mut(len);
            slots.push(Some((head, wet_head)));
            rest = tail;
            wet_rest = wet_tail;
        }
        let ctx = PairPass {
            law: self.law,
            mats: &self.materials,
            offsets: &cl.offsets,
            partner: &cl.partner,
            pos: &p.position,
            vel: &p.velocity,
            om: &p.omega,
            rad: &p.radius,
            mass: &p.mass,
            inr: &p.inertia,
            mat: &p.material,
            uniform: self.uniform_pair,
            wet: self.wet.as_ref().filter(|_| wet_on).map(|model| WetPass {
                model,
                viscosity: &p.fluid_viscosity,
                density: &p.fluid_density,
                added_mass: &p.added_mass,
            }),
            h,
        };
        for phase in 0..3 {
            let mut tasks = Vec::with_capacity(n_chunks / 3 + 1);
            let (mut f_rest, mut t_rest) = (&mut p.force[..], &mut p.torque[..]);
            let mut done = 0;
            for (c, (slot, far)) in slots
                .iter_mut()
                .zip(self.far.iter_mut())
                .enumerate()
                .skip(phase)
                .step_by(3)
            {
                let Some((springs, wet)) = slot.take() else {
                    continue;
                };
                let (ws, we) = ((c * ROWS).saturating_sub(ROWS), ((c + 2) * ROWS).min(n));
                let (_, f) = std::mem::take(&mut f_rest).split_at_mut(ws - done);
                let (fw, f) = f.split_at_mut(we - ws);
                let (_, t) = std::mem::take(&mut t_rest).split_at_mut(ws - done);
                let (tw, t) = t.split_at_mut(we - ws);
                f_rest = f;
                t_rest = t;
                done = we;
                tasks.push(Window {
                    chunk: c,
                    start: ws,
                    force: fw,
                    torque: tw,
                    springs,
                    wet,
                    far,
                });
            }
            tasks
                .into_par_iter()
                .with_max_len(1)
                .for_each(|w| ctx.chunk(w));
        }
        for far in &self.far {
            for s in far {
                p.force[s.partner as usize] -= s.force;
                p.torque[s.partner as usize] += s.torque;
            }
        }
        self.wall_forces(h);
    }

    fn wall_forces(&mut self, h: f64) {
        if self.wlists.is_empty() {
            return;
        }
        let law = self.law;
        let mats = &self.materials;
        let walls = &self.walls;
        let wl = &mut self.wlists;
        let p = &mut self.particles;
        let wet = self
            .wet
            .as_ref()
            .filter(|_| wl.wet.len() == wl.history.len());
        let (viscosity, fluid_density) = (&p.fluid_viscosity, &p.fluid_density);
        let added_mass = &p.added_mass;
        let (pos, vel, om, rad, mass, inr, mat) = (
            &p.position,
            &p.velocity,
            &p.omega,
            &p.radius,
            &p.mass,
            &p.inertia,
            &p.material,
        );
        let offsets = &wl.offsets;
        let wall_of = &wl.wall;
        // Rows of MIN_LEN particles, with the springs of their entries.
        let n = pos.len();
        let mut hist_rows = Vec::with_capacity(n.div_ceil(MIN_LEN));
        let mut rest = &mut wl.history[..];
        let mut wet_rest = &mut wl.wet[..];
        for c in 0..n.div_ceil(MIN_LEN) {
            let len = (offsets[((c + 1) * MIN_LEN).min(n)] - offsets[c * MIN_LEN]) as usize;
            let (a, b) = std::mem::take(&mut rest).split_at_mut(len);
            let wet_len = if wet.is_some() { len } else { 0 };
            let (wa, wb) = std::mem::take(&mut wet_rest).split_at_mut(wet_len);
            hist_rows.push((a, wa));
            rest = b;
            wet_rest = wb;
        }
        p.force
            .par_chunks_mut(MIN_LEN)
            .zip(p.torque.par_chunks_mut(MIN_LEN))
            .zip(hist_rows.into_par_iter())
            .enumerate()
            .for_each(|(c, ((fo, to), (hist, slots)))| {
                let base = offsets[c * MIN_LEN] as usize;
                for (k, (f, t)) in fo.iter_mut().zip(to.iter_mut()).enumerate() {
                    let i = c * MIN_LEN + k;
                    for e in offsets[i] as usize..offsets[i + 1] as usize {
                        let wall = &walls[wall_of[e] as usize];
                        let hist = &mut hist[e - base];
                        let slot = slots.get_mut(e - base);
                        let r = rad[i];
                        let Some((gap, n)) = wall.gap(&pos[i], r) else {
                            *hist = Vec3::zeros();
                            if let Some(slot) = slot {
                                *slot = NOT_STARTED;
                            }
                            continue;
                        };
                        let delta = r - gap;
                        let li = r - 0.5 * delta;
                        let vc = vel[i] - om[i].cross(&n) * li - wall.velocity;
                        let input = ContactInput {
                            normal: n,
                            overlap: delta,
                            relative_velocity: vc,
                            relative_omega: om[i],
                            r_star: r,
                            m_star: mass[i],
                            i_star: inr[i],
                            dt: h,
                        };
                        let mut pair = *mats.pair(mat[i] as usize, wall.material);
                        if let (Some(w), Some(slot)) = (wet, slot) {
                            if *slot == NOT_STARTED {
                                // A wall has infinite mass and radius: m* and R* are the
                                // particle's own (with its added mass).
                                let m_eff = w.params.effective_mass(mass[i], r, fluid_density[i]);
                                let speed = (-vc.dot(&n)).max(0.0);
                                // The inertia the DEM accelerates, with the coupling's
                                // added mass.
                                let ma = added_mass.get(i).copied().unwrap_or(0.0);
                                let ratio = (mass[i] + ma) / mass[i];
                                *slot = w.coefficient(&pair, m_eff, r, speed, viscosity[i], ratio);
                            }
                            pair.damping = *slot;
                        }
                        let o = law.evaluate(&pair, &input, hist);
                        let arm = n.cross(&o.tangential_force);
                        *f += o.force;
                        *t += -arm * li + o.rolling_torque;
                    }
                }
            });
    }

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

    /// Number of particle–particle pairs currently in contact.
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

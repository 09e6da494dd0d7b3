//! The DEM world: particles, materials, contact law, walls, neighbour list and the step.
//!
//! One step of size h (velocity Verlet, see [`crate::integrate`]):
//! 1. half kick with the forces of the previous step; 2. drift, walls translate;
//! 3. rebuild the neighbour and wall lists if some particle moved more than half the skin
//!    (re-sorting the storage by cell every `resort_interval` rebuilds); 4. contact forces:
//!    every listed pair is evaluated once, in parallel by fixed chunks of owner rows: the
//!    owner sums its share in entry order, the partner's share of each *contact* is stored
//!    in the chunk's buffer; then each particle adds its partner shares in the fixed order
//!    of the transposed index (so 1 and N threads give bitwise the same result), then
//!    walls; 5. half kick; 6. non-finite check.
//!
//! A requested step above the stable one ([`crate::timestep`]) is refused, or split into
//! sub-steps when [`SubCycling::Allow`] is given; external forces are held over sub-steps.

use crate::contact::{ContactInput, ContactLaw};
use crate::integrate::{MIN_LEN, drift, first_non_finite, kick};
use crate::neighbour::NeighbourList;
use crate::particles::{ParticleSpec, Particles};
use crate::timestep::{StepLimits, SubCycling, TimeStepPolicy, hertz_contact_time, rayleigh_time};
use crate::walls::{Wall, WallLists};
use crate::{DemError, MaterialTable, NormalModel, Vec3};
use rayon::prelude::*;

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
            resort_interval: 10,
            overlap_policy: OverlapPolicy::Error,
            time_step: TimeStepPolicy::default(),
        }
    }
}

/// The share of a contact that goes to the second body of a pair (the partner of a
/// particle pair): the force on the *first* body (subtracted) and the torque on the second.
/// Also the force and torque of a wall contact on its particle.
#[derive(Clone, Copy, Debug, Default)]
struct PartnerForce {
    force: Vec3,
    torque: Vec3,
}

/// Owner rows per chunk of the force pass (fixed, so the result is thread-independent).
const ROWS: usize = MIN_LEN;
/// `pair_slot` of a listed pair that is not in contact.
const NO_CONTACT: u32 = u32::MAX;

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
    /// Partner shares of the contacts, one buffer per chunk of `ROWS` owner rows.
    pair_bufs: Vec<Vec<PartnerForce>>,
    /// Per listed pair: its index in its chunk's buffer, or `NO_CONTACT`.
    pair_slot: Vec<u32>,
    wall_buf: Vec<PartnerForce>,
    dt: f64,
    substeps: usize,
    sub_cycling: SubCycling,
    step: u64,
    time: f64,
    needs_init: bool,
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
        if !params.gravity.iter().all(|g| g.is_finite()) {
            return Err(DemError::InvalidParameter {
                name: "gravity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        let tp = params.time_step;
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
            pair_bufs: Vec::new(),
            pair_slot: Vec::new(),
            wall_buf: Vec::new(),
            dt: 0.0,
            substeps: 1,
            sub_cycling: SubCycling::Refuse,
            step: 0,
            time: 0.0,
            needs_init: true,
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

    /// Sub-steps per [`World::step`] call.
    pub fn substeps(&self) -> usize {
        self.substeps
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
        if self.dt <= 0.0 {
            return Err(DemError::InvalidParameter {
                name: "time step",
                value: self.dt,
                reason: "call set_time_step first",
            });
        }
        if self.needs_init {
            self.plan_substeps()?;
            self.initialize()?;
        }
        let h = self.dt / self.substeps as f64;
        for _ in 0..self.substeps {
            self.substep(h)?;
        }
        Ok(())
    }

    /// Runs `n` steps.
    pub fn run(&mut self, n: usize) -> Result<(), DemError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    fn substep(&mut self, h: f64) -> Result<(), DemError> {
        let g = self.params.gravity;
        kick(&mut self.particles, g, 0.5 * h);
        drift(&mut self.particles, h);
        for w in &mut self.walls {
            w.displacement += w.velocity * h;
        }
        self.step += 1;
        self.time += h;
        if let Some((i, field)) = first_non_finite(&self.particles) {
            return Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            });
        }
        if self.needs_rebuild() {
            self.rebuild();
        }
        self.compute_forces(h);
        kick(&mut self.particles, g, 0.5 * h);
        if let Some((i, field)) = first_non_finite(&self.particles) {
            return Err(DemError::NonFinite {
                id: self.particles.id[i],
                field,
                step: self.step,
            });
        }
        Ok(())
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

    fn needs_rebuild(&self) -> bool {
        let d = self.nlist.max_displacement(&self.particles.position);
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
            self.nlist
                .grid
                .build(&self.particles.position, 2.0 * r_max + skin);
            let grid = &self.nlist.grid;
            let p = &self.particles;
            let mut order: Vec<u32> = (0..p.len() as u32).collect();
            let keys: Vec<(usize, u64)> = p
                .position
                .iter()
                .zip(&p.id)
                .map(|(x, &id)| (grid.cell_index(x), id))
                .collect();
            order.sort_unstable_by_key(|&k| keys[k as usize]);
            self.particles.permute(&order);
        }
        self.nlist = std::mem::take(&mut self.nlist).with_skin(skin);
        let p = &self.particles;
        self.nlist.build(&p.position, &p.radius, &p.id);
        self.wlists
            .build(&self.walls, &p.position, &p.radius, &p.id, skin);
        self.wall_disp_at_build = self.walls.iter().map(|w| w.displacement).collect();
    }

    fn compute_forces(&mut self, h: f64) {
        let law = self.law;
        let mats = &self.materials;
        let p = &mut self.particles;
        let nl = &mut self.nlist;
        let n = p.len();
        let n_chunks = n.div_ceil(ROWS);
        self.pair_bufs.resize_with(n_chunks, Vec::new);
        self.pair_slot.resize(nl.partner.len(), NO_CONTACT);
        // The entries of each chunk of rows, for disjoint mutable slices.
        let offsets = &nl.offsets;
        let mut hist_chunks = Vec::with_capacity(n_chunks);
        let mut slot_chunks = Vec::with_capacity(n_chunks);
        let (mut h_rest, mut s_rest) = (&mut nl.history[..], &mut self.pair_slot[..]);
        for c in 0..n_chunks {
            let len = (offsets[((c + 1) * ROWS).min(n)] - offsets[c * ROWS]) as usize;
            let (hc, hr) = std::mem::take(&mut h_rest).split_at_mut(len);
            let (sc, sr) = std::mem::take(&mut s_rest).split_at_mut(len);
            hist_chunks.push(hc);
            slot_chunks.push(sc);
            h_rest = hr;
            s_rest = sr;
        }
        let partner = &nl.partner;
        let (pos, vel, om, rad, mass, inr, mat) = (
            &p.position,
            &p.velocity,
            &p.omega,
            &p.radius,
            &p.mass,
            &p.inertia,
            &p.material,
        );
        // Pass 1, by chunks of owner rows: each pair is evaluated once; the owner's share
        // is summed in entry order, the partner's share is stored for pass 2 (contacts
        // only, `pair_slot` tells where).
        p.force
            .par_chunks_mut(ROWS)
            .zip(p.torque.par_chunks_mut(ROWS))
            .zip(hist_chunks.into_par_iter())
            .zip(slot_chunks.into_par_iter())
            .zip(self.pair_bufs.par_iter_mut())
            .enumerate()
            .for_each(|(c, ((((fo, to), hist), slot), buf))| {
                buf.clear();
                let base = offsets[c * ROWS] as usize;
                for (k, (f, t)) in fo.iter_mut().zip(to.iter_mut()).enumerate() {
                    let i = c * ROWS + k;
                    let (mut fs, mut ts) = (Vec3::zeros(), Vec3::zeros());
                    for e in offsets[i] as usize..offsets[i + 1] as usize {
                        let j = partner[e] as usize;
                        let hist = &mut hist[e - base];
                        let d = pos[i] - pos[j];
                        let rs = rad[i] + rad[j];
                        let dist2 = d.norm_squared();
                        if dist2 >= rs * rs {
                            *hist = Vec3::zeros();
                            slot[e - base] = NO_CONTACT;
                            continue;
                        }
                        let dist = dist2.sqrt();
                        let n = if dist > 0.0 { d / dist } else { Vec3::z() };
                        let delta = rs - dist;
                        let (li, lj) = (rad[i] - 0.5 * delta, rad[j] - 0.5 * delta);
                        let vc = (vel[i] - om[i].cross(&n) * li) - (vel[j] + om[j].cross(&n) * lj);
                        let input = ContactInput {
                            normal: n,
                            overlap: delta,
                            relative_velocity: vc,
                            relative_omega: om[i] - om[j],
                            r_star: rad[i] * rad[j] / rs,
                            m_star: mass[i] * mass[j] / (mass[i] + mass[j]),
                            i_star: inr[i] * inr[j] / (inr[i] + inr[j]),
                            dt: h,
                        };
                        let o =
                            law.evaluate(mats.pair(mat[i] as usize, mat[j] as usize), &input, hist);
                        let arm = n.cross(&o.tangential_force);
                        fs += o.force;
                        ts += -arm * li + o.rolling_torque;
                        slot[e - base] = buf.len() as u32;
                        if buf.len() == buf.capacity() {
                            // Grow by 1/8, not 2×: the buffer is kept between steps.
                            buf.reserve_exact(buf.len() / 8 + 64);
                        }
                        buf.push(PartnerForce {
                            force: o.force,
                            torque: -arm * lj - o.rolling_torque,
                        });
                    }
                    *f = fs;
                    *t = ts;
                }
            });
        // Pass 2, by particle: the partner shares, in the fixed order of the transposed
        // index, so 1 and N threads give bitwise the same sums.
        let bufs = &self.pair_bufs;
        let slots = &self.pair_slot;
        let nl = &self.nlist;
        let chunk_of = |e: usize| {
            // The chunk whose entries hold e: the last c with offsets[c·ROWS] ≤ e.
            let (mut lo, mut hi) = (0usize, n_chunks);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if nl.offsets[mid * ROWS] as usize <= e {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
        p.force
            .par_iter_mut()
            .zip(p.torque.par_iter_mut())
            .enumerate()
            .with_min_len(MIN_LEN)
            .for_each(|(i, (f, t))| {
                for &e in &nl.t_entries[nl.t_offsets[i] as usize..nl.t_offsets[i + 1] as usize] {
                    let s = slots[e as usize];
                    if s == NO_CONTACT {
                        continue;
                    }
                    let b = &bufs[chunk_of(e as usize)][s as usize];
                    *f -= b.force;
                    *t += b.torque;
                }
            });
        self.wall_forces(h);
    }

    fn wall_forces(&mut self, h: f64) {
        let law = self.law;
        for (w, wall) in self.walls.iter().enumerate() {
            let p = &self.particles;
            let list = &self.wlists.particle[w];
            self.wall_buf.resize(list.len(), PartnerForce::default());
            let mats = &self.materials;
            list.par_iter()
                .zip(self.wlists.history[w].par_iter_mut())
                .zip(self.wall_buf.par_iter_mut())
                .with_min_len(MIN_LEN)
                .for_each(|((&i, hist), out)| {
                    let i = i as usize;
                    let r = p.radius[i];
                    let Some((gap, n)) = wall.gap(&p.position[i], r) else {
                        *hist = Vec3::zeros();
                        *out = PartnerForce::default();
                        return;
                    };
                    let delta = r - gap;
                    let li = r - 0.5 * delta;
                    let vc = p.velocity[i] - p.omega[i].cross(&n) * li - wall.velocity;
                    let input = ContactInput {
                        normal: n,
                        overlap: delta,
                        relative_velocity: vc,
                        relative_omega: p.omega[i],
                        r_star: r,
                        m_star: p.mass[i],
                        i_star: p.inertia[i],
                        dt: h,
                    };
                    let o = law.evaluate(
                        mats.pair(p.material[i] as usize, wall.material),
                        &input,
                        hist,
                    );
                    let arm = n.cross(&o.tangential_force);
                    *out = PartnerForce {
                        force: o.force,
                        torque: -arm * li + o.rolling_torque,
                    };
                });
            let p = &mut self.particles;
            for (&i, e) in list.iter().zip(&self.wall_buf) {
                p.force[i as usize] += e.force;
                p.torque[i as usize] += e.torque;
            }
        }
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
        for (w, wall) in self.walls.iter().enumerate() {
            let Some(listed) = self.wlists.particle.get(w) else {
                continue;
            };
            for &i in listed {
                let i = i as usize;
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
        let pf = std::mem::size_of::<PartnerForce>();
        let bufs: usize = self.pair_bufs.iter().map(|b| b.capacity()).sum();
        self.particles.memory_bytes()
            + self.nlist.memory_bytes()
            + self.wlists.memory_bytes()
            + (bufs + self.wall_buf.capacity()) * pf
            + self.pair_slot.capacity() * 4
            + self.pair_bufs.capacity() * std::mem::size_of::<Vec<PartnerForce>>()
    }
}

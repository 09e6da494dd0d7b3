//! The force pass: list rebuilds (with the re-sort by cell), the particle pairs of the
//! contact list by chunks in three phases, and the walls per particle.

use super::World;
use crate::contact::ContactInput;
use crate::contact::wet::NOT_STARTED;
use crate::integrate::MIN_LEN;
use crate::neighbour::ROWS;
use crate::pair_pass::{PairPass, WetPass, Window};
use crate::{PairProperties, Vec3, Wall};
use rayon::prelude::*;

impl World {
    fn skin(&self) -> f64 {
        let r_max = self.particles.radius.iter().cloned().fold(0.0, f64::max);
        self.params.skin_fraction * 2.0 * r_max
    }

    pub(super) fn needs_rebuild(&self, d: f64) -> bool {
        let w = self
            .walls
            .iter()
            .zip(&self.wall_disp_at_build)
            .map(|(w, d0)| (w.displacement - d0).norm())
            .fold(0.0, f64::max);
        let s = self.nlist.skin();
        !(2.0 * d <= s && d + w <= s)
    }

    pub(super) fn rebuild(&mut self) {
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
    pub(super) fn uniform_pair_of(&self) -> Option<PairProperties> {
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
    pub(super) fn compute_forces(&mut self, h: f64) {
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
                        let Some((input, li)) =
                            wall_contact(wall, &pos[i], &vel[i], &om[i], r, mass[i], inr[i], h)
                        else {
                            *hist = Vec3::zeros();
                            if let Some(slot) = slot {
                                *slot = NOT_STARTED;
                            }
                            continue;
                        };
                        let (n, vc) = (input.normal, input.relative_velocity);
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
}

/// The contact of a sphere (centre `x`, velocity `v`, angular velocity `om`, radius `r`,
/// mass `m`, moment of inertia `inertia`) with `wall`, if they touch: the law's input for
/// a step `h` (a wall has infinite mass and radius, so m* = m and R* = R) and the lever
/// arm R − δ/2 from the centre to the contact point.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn wall_contact(
    wall: &Wall,
    x: &Vec3,
    v: &Vec3,
    om: &Vec3,
    r: f64,
    m: f64,
    inertia: f64,
    h: f64,
) -> Option<(ContactInput, f64)> {
    let (gap, n) = wall.gap(x, r)?;
    let delta = r - gap;
    let li = r - 0.5 * delta;
    let vc = v - om.cross(&n) * li - wall.velocity;
    let input = ContactInput {
        normal: n,
        overlap: delta,
        relative_velocity: vc,
        relative_omega: *om,
        r_star: r,
        m_star: m,
        i_star: inertia,
        dt: h,
    };
    Some((input, li))
}

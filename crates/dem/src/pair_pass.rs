//! The particle–particle part of the force pass: the contact-list pairs of one chunk of
//! `ROWS` owner rows (see [`crate::World`] for how chunks are scheduled so that 1 and N
//! threads give bitwise the same sums).
//!
//! The contact list holds the pairs within a thin skin of touching (see
//! [`crate::neighbour`]), most of them touching, so no filter pass is needed: a chunk is
//! walked in groups of [`GROUP_ROWS`] rows, each in two sweeps:
//! 1. *gather* and *law*: every entry is copied into a [`Block`] lane (positions,
//!    velocities, radii, masses, pair properties, old spring), and the blocks are
//!    evaluated, [`LANES`] entries at a time, by the vector form of the law
//!    ([`crate::contact::block`]) or, for laws without one, lane by lane by
//!    [`ContactLaw::evaluate`] for the touching lanes only; the lanes do not depend on one
//!    another, so the processor overlaps them instead of discarding their work at each
//!    mispredicted contact test; a lane whose pair does not touch comes out as zero
//!    spring, force and torques;
//! 2. *sum*, without a branch on contact: in entry order, each pair's new spring is
//!    stored and its shares added to its owner's sum and to its partner (or queued in the
//!    far buffer); a pair that does not touch has a zero spring and zero shares (+0.0).
//!
//! Every sum is formed with the same operations in the same order as a single loop over
//! the touching pairs would form it (adding +0.0 changes no bit of a sum that starts at
//! +0.0), so neither the grouping nor the contact skin changes a bit of the result.

use crate::contact::block::{self, Block, LANES};
use crate::contact::wet::{NOT_STARTED, WetModel};
use crate::contact::{ContactInput, ContactLaw};
use crate::neighbour::ROWS;
use crate::{MaterialTable, PairProperties, Vec3};

/// Owner rows per group: small enough that a group's blocks stay in the L1 cache.
pub(crate) const GROUP_ROWS: usize = 16;

/// The share of a contact that goes to a partner outside its owner's window (see
/// [`crate::World`]'s force pass): the force on the *owner* (subtracted from the
/// partner's) and the torque on the partner.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct FarShare {
    pub(crate) partner: u32,
    pub(crate) force: Vec3,
    pub(crate) torque: Vec3,
}

/// One chunk's share of the pair pass: its rows, and mutable views of the force and
/// torque of its window (rows `start..`), the springs of its contact-list entries and its
/// far buffer.
pub(crate) struct Window<'a> {
    pub(crate) chunk: usize,
    pub(crate) start: usize,
    pub(crate) force: &'a mut [Vec3],
    pub(crate) torque: &'a mut [Vec3],
    pub(crate) springs: &'a mut [Vec3],
    /// The wet damping slots of its entries (empty without the wet model).
    pub(crate) wet: &'a mut [f64],
    pub(crate) far: &'a mut Vec<FarShare>,
}

/// The wet-collision model and the surrounding fluid of each particle, for the pair
/// pass ([`crate::contact::wet`]).
pub(crate) struct WetPass<'a> {
    pub(crate) model: &'a WetModel,
    pub(crate) viscosity: &'a [f64],
    pub(crate) density: &'a [f64],
    /// The coupling's added masses m_a (kg), empty without fluid terms.
    pub(crate) added_mass: &'a [f64],
}

/// The read-only inputs of the pair pass: the contact list's rows and the particles.
pub(crate) struct PairPass<'a> {
    pub(crate) law: ContactLaw,
    pub(crate) mats: &'a MaterialTable,
    pub(crate) offsets: &'a [u32],
    pub(crate) partner: &'a [u32],
    pub(crate) pos: &'a [Vec3],
    pub(crate) vel: &'a [Vec3],
    pub(crate) om: &'a [Vec3],
    pub(crate) rad: &'a [f64],
    pub(crate) mass: &'a [f64],
    pub(crate) inr: &'a [f64],
    pub(crate) mat: &'a [u32],
    /// The pair properties when every particle has the same material (then set once per
    /// block instead of once per lane).
    pub(crate) uniform: Option<PairProperties>,
    /// The wet model, when on: every lane then takes the scalar law with the damping
    /// fixed at the start of its contact.
    pub(crate) wet: Option<WetPass<'a>>,
    pub(crate) h: f64,
}

/// The particle arrays the gather reads, cut to one length so that the compiler checks
/// each index once instead of once an array.
struct Kin<'a> {
    pos: &'a [Vec3],
    vel: &'a [Vec3],
    om: &'a [Vec3],
    rad: &'a [f64],
    mass: &'a [f64],
    mat: &'a [u32],
}

#[inline(always)]
fn put(v: &mut [[f64; LANES]; 3], s: usize, x: &Vec3) {
    v[0][s] = x.x;
    v[1][s] = x.y;
    v[2][s] = x.z;
}

#[inline(always)]
fn get(v: &[[f64; LANES]; 3], s: usize) -> Vec3 {
    Vec3::new(v[0][s], v[1][s], v[2][s])
}

impl PairPass<'_> {
    /// The pairs owned by one chunk's rows, in entry order (see the module notes).
    pub(crate) fn chunk(&self, w: Window<'_>) {
        let Window {
            chunk,
            start,
            force,
            torque,
            springs,
            wet,
            far,
        } = w;
        let n = self.pos.len();
        let rows = chunk * ROWS..((chunk + 1) * ROWS).min(n);
        let base = self.offsets[rows.start] as usize;
        let end = start + force.len();
        far.clear();
        let form = match self.wet {
            Some(_) => None,
            None => block::block_form(&self.law),
        };
        let damped = form.is_some_and(|f| f.0);
        let kin = Kin {
            pos: &self.pos[..n],
            vel: &self.vel[..n],
            om: &self.om[..n],
            rad: &self.rad[..n],
            mass: &self.mass[..n],
            mat: &self.mat[..n],
        };
        let mut blocks: Vec<Block> = Vec::new();
        let mut owner: Vec<u32> = Vec::new();
        let mut g0 = rows.start;
        while g0 < rows.end {
            let g1 = (g0 + GROUP_ROWS).min(rows.end);
            let e0 = self.offsets[g0] as usize;
            let entries = self.offsets[g1] as usize - e0;
            let used = entries.div_ceil(LANES);
            if blocks.len() < used {
                let mut fresh = Block::default();
                if let Some(p) = &self.uniform {
                    (0..LANES).for_each(|s| fresh.set_pair(s, p, damped));
                }
                blocks.resize(used, fresh);
            }
            // Each entry's owner, without a branch per row: mark where each row starts
            // (a later, empty row overwrites the mark of its successor's start), then
            // carry the marks forward, rows being in increasing order.
            owner.clear();
            owner.resize(entries, 0);
            for i in g0..g1 {
                if let Some(o) = owner.get_mut(self.offsets[i] as usize - e0) {
                    *o = i as u32;
                }
            }
            let mut cur = g0 as u32;
            for o in owner.iter_mut() {
                cur = cur.max(*o);
                *o = cur;
            }
            let e1 = e0 + entries;
            let (own, part) = (&owner[..entries], &self.partner[e0..e1]);
            let old = &springs[e0 - base..e1 - base];
            for (c, b) in blocks[..used].iter_mut().enumerate() {
                let l0 = c * LANES;
                for s in 0..LANES.min(entries - l0) {
                    let l = l0 + s;
                    let (i, j) = (own[l] as usize, part[l] as usize);
                    self.gather(&kin, b, s, i, j, &old[l], damped);
                }
            }
            match form {
                Some((_, ratio)) => {
                    for b in &mut blocks[..used] {
                        block::evaluate(b, ratio, self.h);
                    }
                }
                None => {
                    for l in 0..entries {
                        let (b, s) = (&mut blocks[l / LANES], l % LANES);
                        let slot = wet.get_mut(e0 + l - base);
                        if touches(b, s) {
                            self.scalar_lane(b, s, own[l] as usize, part[l] as usize, slot);
                        } else {
                            for v in [&mut b.hist, &mut b.force, &mut b.torque_i, &mut b.torque_j] {
                                put(v, s, &Vec3::zeros());
                            }
                            if let Some(slot) = slot {
                                *slot = NOT_STARTED;
                            }
                        }
                    }
                }
            }
            for i in g0..g1 {
                let (mut fs, mut ts) = (Vec3::zeros(), Vec3::zeros());
                for e in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                    // A pair that does not touch has zero spring and shares.
                    let (b, s) = (&blocks[(e - e0) / LANES], (e - e0) % LANES);
                    springs[e - base] = get(&b.hist, s);
                    let f = get(&b.force, s);
                    let tj = get(&b.torque_j, s);
                    fs += f;
                    ts += get(&b.torque_i, s);
                    let j = self.partner[e] as usize;
                    if (start..end).contains(&j) {
                        force[j - start] -= f;
                        torque[j - start] += tj;
                    } else {
                        if far.len() == far.capacity() {
                            far.reserve_exact(far.len() / 8 + 16);
                        }
                        far.push(FarShare {
                            partner: j as u32,
                            force: f,
                            torque: tj,
                        });
                    }
                }
                force[i - start] += fs;
                torque[i - start] += ts;
            }
            g0 = g1;
        }
    }

    /// Gathers the pair (i, j) with old spring `old` into lane `s` of block `b`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn gather(
        &self,
        k: &Kin<'_>,
        b: &mut Block,
        s: usize,
        i: usize,
        j: usize,
        old: &Vec3,
        damped: bool,
    ) {
        let d = k.pos[i] - k.pos[j];
        put(&mut b.d, s, &d);
        b.dist2[s] = d.norm_squared();
        (b.ri[s], b.rj[s]) = (k.rad[i], k.rad[j]);
        (b.mi[s], b.mj[s]) = (k.mass[i], k.mass[j]);
        put(&mut b.vi, s, &k.vel[i]);
        put(&mut b.vj, s, &k.vel[j]);
        put(&mut b.wi, s, &k.om[i]);
        put(&mut b.wj, s, &k.om[j]);
        put(&mut b.hist, s, old);
        if self.uniform.is_none() {
            b.set_pair(
                s,
                self.mats.pair(k.mat[i] as usize, k.mat[j] as usize),
                damped,
            );
        }
    }

    /// Lane `s` of `b`, the pair (i, j), by the scalar law, for laws without a block form
    /// and for wet collisions (`slot`: the pair's wet damping slot).
    fn scalar_lane(&self, b: &mut Block, s: usize, i: usize, j: usize, slot: Option<&mut f64>) {
        let (ri, rj) = (b.ri[s], b.rj[s]);
        let rs = ri + rj;
        let dist = b.dist2[s].sqrt();
        let d = get(&b.d, s);
        let nrm = if dist > 0.0 { d / dist } else { Vec3::z() };
        let delta = rs - dist;
        let (li, lj) = (ri - 0.5 * delta, rj - 0.5 * delta);
        let (om, inr) = (self.om, self.inr);
        let vc = (self.vel[i] - om[i].cross(&nrm) * li) - (self.vel[j] + om[j].cross(&nrm) * lj);
        let input = ContactInput {
            normal: nrm,
            overlap: delta,
            relative_velocity: vc,
            relative_omega: om[i] - om[j],
            r_star: ri * rj / rs,
            m_star: b.mi[s] * b.mj[s] / (b.mi[s] + b.mj[s]),
            // Read by the rolling model only (saves a division per contact).
            i_star: if self.law.rolling != crate::RollingModel::None {
                inr[i] * inr[j] / (inr[i] + inr[j])
            } else {
                0.0
            },
            dt: self.h,
        };
        let mut hist = get(&b.hist, s);
        let mut pair = *self.mats.pair(self.mat[i] as usize, self.mat[j] as usize);
        if let (Some(w), Some(slot)) = (&self.wet, slot) {
            if *slot == NOT_STARTED {
                // The pair is in one fluid: the mean of what its two particles see.
                let mu = 0.5 * (w.viscosity[i] + w.viscosity[j]);
                let rho_f = 0.5 * (w.density[i] + w.density[j]);
                let mi = w.model.params.effective_mass(b.mi[s], ri, rho_f);
                let mj = w.model.params.effective_mass(b.mj[s], rj, rho_f);
                let speed = (-vc.dot(&nrm)).max(0.0);
                // The inertia the DEM accelerates, with the coupling's added masses.
                let ma = |k: usize| w.added_mass.get(k).copied().unwrap_or(0.0);
                let (ii, ij) = (b.mi[s] + ma(i), b.mj[s] + ma(j));
                let ratio = ii * ij / (ii + ij) / input.m_star;
                *slot =
                    w.model
                        .coefficient(&pair, mi * mj / (mi + mj), input.r_star, speed, mu, ratio);
            }
            pair.damping = *slot;
        }
        let o = self.law.evaluate(&pair, &input, &mut hist);
        let arm = nrm.cross(&o.tangential_force);
        put(&mut b.hist, s, &hist);
        put(&mut b.force, s, &o.force);
        put(&mut b.torque_i, s, &(-arm * li + o.rolling_torque));
        put(&mut b.torque_j, s, &(-arm * lj - o.rolling_torque));
    }
}

/// Whether the pair in lane `s` of `b` touches: |x_i − x_j|² < (R_i + R_j)².
#[inline(always)]
fn touches(b: &Block, s: usize) -> bool {
    let rs = b.ri[s] + b.rj[s];
    b.dist2[s] < rs * rs
}

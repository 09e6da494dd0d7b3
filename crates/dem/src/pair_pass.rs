//! The particle–particle part of the force pass: the listed pairs of one chunk of
//! `ROWS` owner rows (see [`crate::World`] for how chunks are scheduled so that 1 and N
//! threads give bitwise the same sums).
//!
//! A chunk is walked in groups of [`GROUP_ROWS`] rows, each in three sweeps:
//! 1. *filter* (branch-free): every listed pair is tested for contact, its contact bit
//!    updated, and the touching pairs listed with the queue index of their old springs;
//! 2. *gather* and *law*: each contact is copied into a [`Block`] lane (positions,
//!    velocities, radii, masses, pair properties, old spring), and the blocks are
//!    evaluated, [`LANES`] contacts at a time, by the vector form of the law
//!    ([`crate::contact::block`]) or, for laws without one, lane by lane by
//!    [`ContactLaw::evaluate`]; the lanes do not depend on one another, so the processor
//!    overlaps them instead of discarding their work at each mispredicted contact test;
//! 3. *sum*: in entry order, the owner's shares are summed, the partner's are added (or
//!    queued in the far buffer) and the new springs are queued; then the group's old
//!    springs (those of pairs that separated included) leave the front of the queue.
//!
//! Every sum is formed with the same operations in the same order as a single sweep
//! would form it, so the grouping changes no bit of the result.

use crate::contact::block::{self, Block, LANES};
use crate::contact::{ContactInput, ContactLaw};
use crate::neighbour::{ChunkSprings, ROWS};
use crate::{MaterialTable, Vec3};
use std::collections::VecDeque;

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
/// torque of its window (rows `start..`), its springs and its far buffer.
pub(crate) struct Window<'a> {
    pub(crate) chunk: usize,
    pub(crate) start: usize,
    pub(crate) force: &'a mut [Vec3],
    pub(crate) torque: &'a mut [Vec3],
    pub(crate) springs: &'a mut ChunkSprings,
    pub(crate) far: &'a mut Vec<FarShare>,
}

/// The read-only inputs of the pair pass.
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
    pub(crate) h: f64,
}

/// No old spring (the pair was not in contact at the last step).
const NO_SPRING: u32 = u32::MAX;

/// The contacts of one group: their blocks, and each lane's owner, partner and old
/// spring (an index into the chunk's queue, or [`NO_SPRING`]). The index arrays have a
/// slot per listed pair of the group: the filter writes every pair into the next slot
/// and advances only past contacts, so it needs no branch.
#[derive(Default)]
struct Lanes {
    len: usize,
    blocks: Vec<Block>,
    owner: Vec<u32>,
    partner: Vec<u32>,
    spring: Vec<u32>,
}

impl Lanes {
    /// Empties the lanes and makes room for a group of `entries` listed pairs.
    fn clear(&mut self, entries: usize) {
        self.len = 0;
        for v in [&mut self.owner, &mut self.partner, &mut self.spring] {
            v.resize(entries.max(v.len()), 0);
        }
        let blocks = entries.div_ceil(LANES);
        if self.blocks.len() < blocks {
            self.blocks.resize(blocks, Block::default());
        }
    }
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
            far,
        } = w;
        let n = self.pos.len();
        let rows = chunk * ROWS..((chunk + 1) * ROWS).min(n);
        let base = self.offsets[rows.start] as usize;
        let end = start + force.len();
        far.clear();
        let ChunkSprings {
            in_contact,
            springs,
        } = springs;
        let form = block::block_form(&self.law);
        let damped = form.is_some_and(|f| f.0);
        let mut lanes = Lanes::default();
        let mut row_end = [0usize; GROUP_ROWS];
        let mut g0 = rows.start;
        while g0 < rows.end {
            let g1 = (g0 + GROUP_ROWS).min(rows.end);
            let entries = (self.offsets[g1] - self.offsets[g0]) as usize;
            lanes.clear(entries);
            let cursor = self.filter(g0..g1, base, in_contact, &mut lanes, &mut row_end);
            for l in 0..lanes.len {
                self.gather(&mut lanes, l, springs, damped);
            }
            let used = lanes.len.div_ceil(LANES);
            match form {
                Some((_, ratio)) => {
                    for b in &mut lanes.blocks[..used] {
                        block::evaluate(b, ratio, self.h);
                    }
                }
                None => {
                    for l in 0..lanes.len {
                        self.scalar_lane(&mut lanes, l);
                    }
                }
            }
            let mut l0 = 0;
            for (r, i) in (g0..g1).enumerate() {
                let (mut fs, mut ts) = (Vec3::zeros(), Vec3::zeros());
                for l in l0..row_end[r] {
                    let (b, s) = (&lanes.blocks[l / LANES], l % LANES);
                    if springs.len() == springs.capacity() {
                        // Grow by 1/8, not 2×: the queue is kept between steps.
                        springs.reserve_exact(springs.len() / 8 + 16);
                    }
                    springs.push_back(get(&b.hist, s));
                    let f = get(&b.force, s);
                    let tj = get(&b.torque_j, s);
                    fs += f;
                    ts += get(&b.torque_i, s);
                    let j = lanes.partner[l] as usize;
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
                l0 = row_end[r];
                force[i - start] += fs;
                torque[i - start] += ts;
            }
            springs.drain(..cursor);
            g0 = g1;
        }
    }

    /// The filter of the group's `rows`: marks which entries touch and lists the contacts
    /// with the queue index of their old springs; `row_end[r]` is the lane count after
    /// row r. Returns the number of old springs the rows held. The contact bits of the
    /// current 64-entry word are kept in a register, so consecutive entries do not wait
    /// on one another through memory.
    #[inline(always)]
    fn filter(
        &self,
        rows: std::ops::Range<usize>,
        base: usize,
        in_contact: &mut [u64],
        lanes: &mut Lanes,
        row_end: &mut [usize; GROUP_ROWS],
    ) -> usize {
        let mut cursor = 0;
        let first = self.offsets[rows.start] as usize - base;
        let (mut word, mut bits) = (first / 64, in_contact.get(first / 64).copied().unwrap_or(0));
        for (r, i) in rows.enumerate() {
            let (pi, ri) = (self.pos[i], self.rad[i]);
            for e in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                let j = self.partner[e];
                let k = e - base;
                if k / 64 != word {
                    in_contact[word] = bits;
                    word = k / 64;
                    bits = in_contact[word];
                }
                let shift = k % 64;
                let had = (bits >> shift) & 1;
                let rs = ri + self.rad[j as usize];
                let hit = (pi - self.pos[j as usize]).norm_squared() < rs * rs;
                bits = (bits & !(1 << shift)) | ((hit as u64) << shift);
                let l = lanes.len;
                lanes.owner[l] = i as u32;
                lanes.partner[l] = j;
                lanes.spring[l] = if had != 0 { cursor as u32 } else { NO_SPRING };
                lanes.len += hit as usize;
                cursor += had as usize;
            }
            row_end[r] = lanes.len;
        }
        if let Some(w) = in_contact.get_mut(word) {
            *w = bits;
        }
        cursor
    }

    /// Gathers contact `l` into its block lane, with its old spring from the queue.
    #[inline(always)]
    fn gather(&self, lanes: &mut Lanes, l: usize, springs: &VecDeque<Vec3>, damped: bool) {
        let (i, j) = (lanes.owner[l] as usize, lanes.partner[l] as usize);
        let old = match lanes.spring[l] {
            NO_SPRING => Vec3::zeros(),
            k => springs.get(k as usize).copied().unwrap_or_else(Vec3::zeros),
        };
        let d = self.pos[i] - self.pos[j];
        let (b, s) = (&mut lanes.blocks[l / LANES], l % LANES);
        put(&mut b.d, s, &d);
        b.dist2[s] = d.norm_squared();
        (b.ri[s], b.rj[s]) = (self.rad[i], self.rad[j]);
        (b.mi[s], b.mj[s]) = (self.mass[i], self.mass[j]);
        put(&mut b.vi, s, &self.vel[i]);
        put(&mut b.vj, s, &self.vel[j]);
        put(&mut b.wi, s, &self.om[i]);
        put(&mut b.wj, s, &self.om[j]);
        put(&mut b.hist, s, &old);
        b.set_pair(
            s,
            self.mats.pair(self.mat[i] as usize, self.mat[j] as usize),
            damped,
        );
    }

    /// Lane `l` by the scalar law, for laws without a block form.
    fn scalar_lane(&self, lanes: &mut Lanes, l: usize) {
        let (i, j) = (lanes.owner[l] as usize, lanes.partner[l] as usize);
        let (b, s) = (&mut lanes.blocks[l / LANES], l % LANES);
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
        let o = self.law.evaluate(
            self.mats.pair(self.mat[i] as usize, self.mat[j] as usize),
            &input,
            &mut hist,
        );
        let arm = nrm.cross(&o.tangential_force);
        put(&mut b.hist, s, &hist);
        put(&mut b.force, s, &o.force);
        put(&mut b.torque_i, s, &(-arm * li + o.rolling_torque));
        put(&mut b.torque_j, s, &(-arm * lj - o.rolling_torque));
    }
}

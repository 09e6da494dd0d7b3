//! Cell-linked list with a Verlet skin (Verlet 1967; Allen & Tildesley 1987, §5.3).
//!
//! Pairs (i, j) with |x_i − x_j| < R_i + R_j + s are listed once, owned by the particle of
//! lower id, in compressed rows by owner index. The cell size is at least
//! 2 R_max + s (m), so the 27 cells around a particle hold all its partners for any size
//! ratio. The list stays valid while no particle has moved more than s/2 since the build.
//! The tangential spring of each pair *in contact* is stored by chunk of `ROWS` owner rows
//! (a bit per listed pair says which entries hold one, the springs follow in entry order),
//! so a listed pair that does not touch costs no spring. Springs are carried across
//! rebuilds (and across re-sorts of the particle storage) by matching ids, so they never
//! depend on storage order. The cell grid exists only during a build; the reference
//! positions of the skin test are kept in f32 with a bound on their rounding.

use crate::Vec3;
use crate::remap::{OldRows, set_bits};
use rayon::prelude::*;

/// A uniform grid of cells over the bounding box of the particles, filled by counting sort.
#[derive(Clone, Debug, Default)]
pub(crate) struct CellGrid {
    origin: Vec3,
    inv_h: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl CellGrid {
    /// Rebuilds for `pos` with cells of edge ≥ `h_min`; at most about 8 cells a particle.
    pub(crate) fn build(&mut self, pos: &[Vec3], h_min: f64) {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for p in pos {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if pos.is_empty() {
            lo = Vec3::zeros();
            hi = Vec3::zeros();
        }
        let mut ext = hi - lo;
        if !ext.iter().all(|e| e.is_finite()) {
            // Non-finite positions are caught by the caller; keep the grid finite anyway.
            ext = Vec3::zeros();
            lo = Vec3::zeros();
        }
        let limit = (8 * pos.len()).max(64) as f64;
        let mut h = h_min.max(1e-12);
        loop {
            let d = ext.map(|e| (e / h).floor() + 1.0);
            if d.x * d.y * d.z <= limit {
                self.dims = [d.x as usize, d.y as usize, d.z as usize];
                break;
            }
            h *= 1.26;
        }
        self.origin = lo;
        self.inv_h = 1.0 / h;
        let n_cells = self.dims[0] * self.dims[1] * self.dims[2];
        self.start.clear();
        self.start.resize(n_cells + 1, 0);
        for p in pos {
            let c = self.cell_index(p);
            self.start[c + 1] += 1;
        }
        for c in 0..n_cells {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(pos.len(), 0);
        let mut fill: Vec<u32> = self.start[..n_cells].to_vec();
        for (i, p) in pos.iter().enumerate() {
            let c = self.cell_index(p);
            self.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
    }

    #[inline]
    fn coords(&self, p: &Vec3) -> [usize; 3] {
        let r = (p - self.origin) * self.inv_h;
        [
            (r.x.max(0.0) as usize).min(self.dims[0] - 1),
            (r.y.max(0.0) as usize).min(self.dims[1] - 1),
            (r.z.max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    /// Linear cell index of a point (z slowest).
    #[inline]
    pub(crate) fn cell_index(&self, p: &Vec3) -> usize {
        let c = self.coords(p);
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Calls `f` for every particle index in the 27 cells around `p`.
    #[inline]
    fn for_each_near(&self, p: &Vec3, mut f: impl FnMut(usize)) {
        let c = self.coords(p);
        for z in c[2].saturating_sub(1)..(c[2] + 2).min(self.dims[2]) {
            for y in c[1].saturating_sub(1)..(c[1] + 2).min(self.dims[1]) {
                let row = (z * self.dims[1] + y) * self.dims[0];
                let x0 = row + c[0].saturating_sub(1);
                let x1 = row + (c[0] + 2).min(self.dims[0]);
                for &j in &self.items[self.start[x0] as usize..self.start[x1] as usize] {
                    f(j as usize);
                }
            }
        }
    }
}

/// Owner rows per chunk of the force pass and of the spring storage (fixed, so that the
/// result does not depend on the thread count).
pub(crate) const ROWS: usize = 1024;

/// The tangential springs of the pairs of one chunk of `ROWS` owner rows that are in
/// contact: bit k of `in_contact` is set when entry k of the chunk (counted from the
/// chunk's first entry) holds a spring, and `springs` holds those springs in entry order.
/// A pair that is listed but not touching has no spring (it would be zero), so the
/// storage is 24 B per *contact*, not per listed pair. The force pass reads the old
/// springs from the front and pushes the new ones at the back, so the queue never holds
/// much more than the chunk's contacts and needs no second buffer.
#[derive(Clone, Debug, Default)]
pub(crate) struct ChunkSprings {
    pub(crate) in_contact: Vec<u64>,
    pub(crate) springs: std::collections::VecDeque<Vec3>,
}

impl ChunkSprings {
    fn memory_bytes(&self) -> usize {
        self.in_contact.capacity() * 8 + self.springs.capacity() * std::mem::size_of::<Vec3>()
    }
}

/// The Verlet neighbour list with contact history.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    skin: f64,
    pub(crate) offsets: Vec<u32>,
    pub(crate) partner: Vec<u32>,
    /// Springs by chunk of `ROWS` owner rows.
    pub(crate) springs: Vec<ChunkSprings>,
    /// Positions at the build, in f32 (12 B instead of 24 B a particle); the rounding is
    /// bounded by `ref_margin` and added to the displacement, so the rebuild test stays
    /// conservative.
    ref_pos: Vec<[f32; 3]>,
    ref_margin: f64,
    builds: u64,
}

/// Particles per parallel chunk when building.
const CHUNK: usize = 512;

impl NeighbourList {
    /// An empty list with skin `skin` (m).
    pub fn new(skin: f64) -> NeighbourList {
        NeighbourList {
            skin,
            ..Default::default()
        }
    }

    /// The skin s (m).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// How many times the list was built.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Number of listed pairs.
    pub fn len(&self) -> usize {
        self.partner.len()
    }

    /// Whether no pair is listed.
    pub fn is_empty(&self) -> bool {
        self.partner.is_empty()
    }

    /// The listed pairs as (owner index, partner index).
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.offsets.windows(2).enumerate().flat_map(move |(i, w)| {
            self.partner[w[0] as usize..w[1] as usize]
                .iter()
                .map(move |&j| (i, j as usize))
        })
    }

    /// Number of pairs holding a tangential spring (those in contact at the last force
    /// evaluation).
    pub fn spring_count(&self) -> usize {
        self.springs.iter().map(|c| c.springs.len()).sum()
    }

    /// The tangential spring of each listed pair, aligned with [`NeighbourList::pairs`]
    /// (m): zero for a pair not in contact.
    pub fn histories(&self) -> Vec<Vec3> {
        let mut out = vec![Vec3::zeros(); self.partner.len()];
        for (c, cs) in self.springs.iter().enumerate() {
            let base = self.offsets[c * ROWS] as usize;
            for (k, h) in set_bits(&cs.in_contact).zip(cs.springs.iter()) {
                out[base + k] = *h;
            }
        }
        out
    }

    /// Largest displacement since the last build (m), rounding margin of the f32
    /// reference included; infinite before the first build or after the particle count
    /// changed.
    pub fn max_displacement(&self, pos: &[Vec3]) -> f64 {
        if self.ref_pos.len() != pos.len() || self.builds == 0 {
            return f64::INFINITY;
        }
        pos.par_iter()
            .zip(&self.ref_pos)
            .with_min_len(4096)
            .map(|(p, r)| displacement2(p, r))
            .reduce(|| 0.0, f64::max)
            .sqrt()
            + self.ref_margin
    }

    /// Reference positions and their rounding margin (m), for a fused displacement test.
    pub(crate) fn reference(&self) -> (&[[f32; 3]], f64) {
        (&self.ref_pos, self.ref_margin)
    }

    /// Rebuilds the list for the particles, carrying the springs of surviving pairs.
    /// `old_ids` are the ids of the storage slots as they were at the last build (equal
    /// to `ids` unless the storage was re-sorted or a particle removed since).
    pub fn build(&mut self, pos: &[Vec3], radius: &[f64], ids: &[u64], old_ids: &[u64]) {
        let n = pos.len();
        let r_max = radius.iter().cloned().fold(0.0, f64::max);
        let skin = self.skin;
        // The grid lives only during the build (it is rebuilt every time anyway).
        let mut grid = CellGrid::default();
        grid.build(pos, 2.0 * r_max + skin);
        let grid = &grid;
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
                let mut counts = Vec::with_capacity(b - a);
                let mut partners = Vec::with_capacity((b - a) * 8);
                for i in a..b {
                    let before = partners.len();
                    let (pi, ri, idi) = (pos[i], radius[i], ids[i]);
                    grid.for_each_near(&pi, |j| {
                        if ids[j] > idi {
                            let cut = ri + radius[j] + skin;
                            if (pos[j] - pi).norm_squared() < cut * cut {
                                partners.push(j as u32);
                            }
                        }
                    });
                    partners[before..].sort_unstable();
                    counts.push((partners.len() - before) as u32);
                }
                (counts, partners)
            })
            .collect();
        // Old state, for the spring transfer by id: the spring of every old entry, or
        // none (a flat, transient copy).
        let old_offsets = std::mem::take(&mut self.offsets);
        let old_partner = std::mem::take(&mut self.partner);
        let old_springs = std::mem::take(&mut self.springs);
        let mut old_slot = vec![u32::MAX; old_partner.len()];
        let mut old_flat: Vec<Vec3> =
            Vec::with_capacity(old_springs.iter().map(|c| c.springs.len()).sum());
        for (c, cs) in old_springs.into_iter().enumerate() {
            let base = old_offsets[c * ROWS] as usize;
            for (k, h) in set_bits(&cs.in_contact).zip(cs.springs) {
                old_slot[base + k] = old_flat.len() as u32;
                old_flat.push(h);
            }
        }
        let old_rows = OldRows::new(old_ids, ids);

        self.offsets.reserve_exact(n + 1);
        self.offsets.push(0);
        let total: usize = chunks.iter().map(|c| c.1.len()).sum();
        self.partner.reserve_exact(total);
        for (counts, partners) in &chunks {
            for &c in counts {
                let last = *self.offsets.last().unwrap_or(&0);
                self.offsets.push(last + c);
            }
            self.partner.extend_from_slice(partners);
        }
        drop(chunks);
        let n_chunks = n.div_ceil(ROWS);
        self.springs = Vec::with_capacity(n_chunks);
        for c in 0..n_chunks {
            let (a, b) = (c * ROWS, ((c + 1) * ROWS).min(n));
            let base = self.offsets[a] as usize;
            let len = self.offsets[b] as usize - base;
            let mut cs = ChunkSprings {
                in_contact: vec![0; len.div_ceil(64)],
                springs: Default::default(),
            };
            if !old_flat.is_empty() {
                for i in a..b {
                    let Some(oi) = old_rows.of(i, ids[i]) else {
                        continue;
                    };
                    if oi + 1 >= old_offsets.len() {
                        continue;
                    }
                    let old = old_offsets[oi] as usize..old_offsets[oi + 1] as usize;
                    for e in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                        let pid = ids[self.partner[e] as usize];
                        for oe in old.clone() {
                            if old_ids[old_partner[oe] as usize] == pid {
                                let s = old_slot[oe];
                                if s != u32::MAX {
                                    let k = e - base;
                                    cs.in_contact[k / 64] |= 1 << (k % 64);
                                    cs.springs.push_back(old_flat[s as usize]);
                                }
                                break;
                            }
                        }
                    }
                }
            }
            // Room for a few new contacts without growing in the time loop.
            let room = cs.springs.len() / 8 + 16;
            cs.springs.reserve_exact(room);
            self.springs.push(cs);
        }
        self.ref_pos.clear();
        self.ref_pos.reserve_exact(n);
        let mut max_abs: f64 = 0.0;
        for x in pos {
            self.ref_pos.push([x.x as f32, x.y as f32, x.z as f32]);
            max_abs = max_abs.max(x.x.abs()).max(x.y.abs()).max(x.z.abs());
        }
        // Each f32 coordinate is within |x| 2^-24 of the f64 one; √3 |x|max 2^-23 bounds
        // the length of the rounding with a factor 2 to spare.
        self.ref_margin = 3f64.sqrt() * max_abs * f64::from(f32::EPSILON);
        self.builds += 1;
    }

    /// Heap bytes held (entries, springs, reference positions).
    pub fn memory_bytes(&self) -> usize {
        (self.offsets.capacity() + self.partner.capacity()) * 4
            + self
                .springs
                .iter()
                .map(ChunkSprings::memory_bytes)
                .sum::<usize>()
            + self.springs.capacity() * std::mem::size_of::<ChunkSprings>()
            + self.ref_pos.capacity() * 12
    }
}

/// |x − r|² with the f32 reference r widened to f64.
#[inline]
pub(crate) fn displacement2(x: &Vec3, r: &[f32; 3]) -> f64 {
    let d = Vec3::new(
        x.x - f64::from(r[0]),
        x.y - f64::from(r[1]),
        x.z - f64::from(r[2]),
    );
    d.norm_squared()
}

impl NeighbourList {
    /// The same list, to be built next with skin `skin` (m).
    pub(crate) fn with_skin(mut self, skin: f64) -> NeighbourList {
        self.skin = skin;
        self
    }
}

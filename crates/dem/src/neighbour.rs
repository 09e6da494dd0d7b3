//! Cell-linked list with a Verlet skin (Verlet 1967; Allen & Tildesley 1987, §5.3).
//!
//! Pairs (i, j) with |x_i − x_j| < R_i + R_j + s are listed once, owned by the particle of
//! lower id, in compressed rows by owner index. The cell size is at least
//! 2 R_max + s (m), so the 27 cells around a particle hold all its partners for any size
//! ratio. The list stays valid while no particle has moved more than s/2 since the build.
//! The tangential spring history lives in an array aligned with the entries and is carried
//! across rebuilds (and across re-sorts of the particle storage) by matching ids, so it
//! never depends on storage order. A transposed index (entries where a particle is the
//! partner, in entry order) lets forces be gathered per particle in a fixed order, which
//! makes the result independent of the thread count.

use crate::Vec3;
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

    fn memory_bytes(&self) -> usize {
        (self.start.capacity() + self.items.capacity()) * 4
    }
}

/// The Verlet neighbour list with contact history.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    skin: f64,
    pub(crate) offsets: Vec<u32>,
    pub(crate) partner: Vec<u32>,
    pub(crate) history: Vec<Vec3>,
    pub(crate) t_offsets: Vec<u32>,
    pub(crate) t_entries: Vec<u32>,
    ref_pos: Vec<Vec3>,
    built_ids: Vec<u64>,
    pub(crate) grid: CellGrid,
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

    /// The tangential spring of each listed pair, aligned with [`NeighbourList::pairs`] (m).
    pub fn histories(&self) -> &[Vec3] {
        &self.history
    }

    /// Largest displacement since the last build (m); infinite before the first build or
    /// after the particle count changed.
    pub fn max_displacement(&self, pos: &[Vec3]) -> f64 {
        if self.ref_pos.len() != pos.len() || self.builds == 0 {
            return f64::INFINITY;
        }
        pos.par_iter()
            .zip(&self.ref_pos)
            .with_min_len(4096)
            .map(|(p, r)| (p - r).norm_squared())
            .reduce(|| 0.0, f64::max)
            .sqrt()
    }

    /// Rebuilds the list for the particles, carrying the history of surviving pairs.
    pub fn build(&mut self, pos: &[Vec3], radius: &[f64], ids: &[u64]) {
        let n = pos.len();
        let r_max = radius.iter().cloned().fold(0.0, f64::max);
        let skin = self.skin;
        self.grid.build(pos, 2.0 * r_max + skin);
        let grid = &self.grid;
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
        // Old state, for the history transfer by id.
        let old_offsets = std::mem::take(&mut self.offsets);
        let old_partner = std::mem::take(&mut self.partner);
        let old_history = std::mem::take(&mut self.history);
        let old_ids = std::mem::take(&mut self.built_ids);
        let mut old_index: Vec<(u64, u32)> = old_ids
            .iter()
            .enumerate()
            .map(|(k, &id)| (id, k as u32))
            .collect();
        old_index.sort_unstable();

        self.offsets.reserve(n + 1);
        self.offsets.push(0);
        let total: usize = chunks.iter().map(|c| c.1.len()).sum();
        self.partner.reserve(total);
        for (counts, partners) in &chunks {
            for &c in counts {
                let last = *self.offsets.last().unwrap_or(&0);
                self.offsets.push(last + c);
            }
            self.partner.extend_from_slice(partners);
        }
        self.history.clear();
        self.history.resize(total, Vec3::zeros());
        if !old_partner.is_empty() {
            for i in 0..n {
                let Ok(k) = old_index.binary_search_by_key(&ids[i], |e| e.0) else {
                    continue;
                };
                let oi = old_index[k].1 as usize;
                let old = old_offsets[oi] as usize..old_offsets[oi + 1] as usize;
                for e in self.offsets[i] as usize..self.offsets[i + 1] as usize {
                    let pid = ids[self.partner[e] as usize];
                    for oe in old.clone() {
                        if old_ids[old_partner[oe] as usize] == pid {
                            self.history[e] = old_history[oe];
                            break;
                        }
                    }
                }
            }
        }
        // Transposed index: entries where each particle is the partner, in entry order.
        self.t_offsets.clear();
        self.t_offsets.resize(n + 1, 0);
        for &j in &self.partner {
            self.t_offsets[j as usize + 1] += 1;
        }
        for k in 0..n {
            self.t_offsets[k + 1] += self.t_offsets[k];
        }
        self.t_entries.clear();
        self.t_entries.resize(total, 0);
        let mut fill: Vec<u32> = self.t_offsets[..n].to_vec();
        for (e, &j) in self.partner.iter().enumerate() {
            self.t_entries[fill[j as usize] as usize] = e as u32;
            fill[j as usize] += 1;
        }
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(pos);
        self.built_ids.clear();
        self.built_ids.extend_from_slice(ids);
        self.builds += 1;
    }

    /// Heap bytes held (entries, history, transpose, reference positions, grid).
    pub fn memory_bytes(&self) -> usize {
        (self.offsets.capacity()
            + self.partner.capacity()
            + self.t_offsets.capacity()
            + self.t_entries.capacity())
            * 4
            + (self.history.capacity() + self.ref_pos.capacity()) * std::mem::size_of::<Vec3>()
            + self.built_ids.capacity() * 8
            + self.grid.memory_bytes()
    }
}

impl NeighbourList {
    /// The same list, to be built next with skin `skin` (m).
    pub(crate) fn with_skin(mut self, skin: f64) -> NeighbourList {
        self.skin = skin;
        self
    }
}

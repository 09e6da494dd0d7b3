//! Cell-linked list with a Verlet skin (Verlet 1967; Allen & Tildesley 1987, §5.3), and
//! inside it a contact list with a thinner skin.
//!
//! Pairs (i, j) with |x_i − x_j| < R_i + R_j + s are listed once, owned by the particle of
//! lower id, in compressed rows by owner index. The cell size is at least
//! 2 R_max + s (m), so the 27 cells around a particle hold all its partners for any size
//! ratio. The list stays valid while no particle has moved more than s/2 since the build.
//!
//! The force pass walks the *contact list* instead: the Verlet pairs whose gap was below
//! a thinner skin s_c ≤ s at its build, a subset in the same order, rebuilt from the
//! Verlet list (no grid) once some particle has moved more than s_c/2 since. In a dense,
//! slow bed it holds little more than the contacts (1.2 entries a contact in the settled
//! spout bed at s_c = s/20) where the Verlet list holds two, so the pass gathers about
//! 40 % fewer pairs and needs no filter sweep. The Verlet list's own test bounds each particle's
//! displacement since the Verlet build by the sum of the largest displacements of the
//! contact epochs (triangle inequality), so one reference position a particle serves
//! both. This is a two-level Verlet list in the sense of the multiple-time-step neighbour
//! lists of molecular dynamics (e.g. Yao, Wang & Cheng 2004, Comput. Phys. Commun. 161:27).
//!
//! Each contact-list entry holds its tangential spring, zero while the pair does not
//! touch. Springs are carried across rebuilds (and across re-sorts of the particle
//! storage) by matching ids, so they never depend on storage order. The cell grid exists
//! only during a build; the reference positions of the skin tests are kept in f32 with a
//! bound on their rounding.

use crate::Vec3;
use crate::contact::wet::NOT_STARTED;
use crate::remap::OldRows;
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

/// Owner rows per chunk of the force pass (fixed, so that the result does not depend on
/// the thread count).
pub(crate) const ROWS: usize = 1024;

/// The contact list: the Verlet pairs whose gap was below the contact skin at its build,
/// in compressed rows by owner (a subset of the Verlet rows, in their order), with the
/// tangential spring of each entry (m; zero while the pair does not touch).
#[derive(Clone, Debug, Default)]
pub(crate) struct ContactList {
    pub(crate) offsets: Vec<u32>,
    pub(crate) partner: Vec<u32>,
    pub(crate) spring: Vec<Vec3>,
    /// The damping coefficient each entry's contact took when it started, for wet
    /// collisions ([`crate::contact::wet`]; `NOT_STARTED` while the pair does not
    /// touch); empty unless the world has the wet model.
    pub(crate) wet: Vec<f64>,
}

/// The Verlet neighbour list, its contact list and the contact history.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    skin: f64,
    contact_skin: f64,
    pub(crate) offsets: Vec<u32>,
    pub(crate) partner: Vec<u32>,
    pub(crate) contacts: ContactList,
    /// Positions at the contact-list build, in f32 (12 B instead of 24 B a particle); the
    /// rounding is bounded by `ref_margin` and added to the displacement, so the rebuild
    /// tests stay conservative.
    ref_pos: Vec<[f32; 3]>,
    ref_margin: f64,
    /// Bound on every particle's displacement from the Verlet build to the last
    /// contact-list build (m): the sum of the epochs' largest displacements.
    drift: f64,
    builds: u64,
    contact_builds: u64,
    /// Whether the contact list carries the wet damping slots.
    wet: bool,
}

/// Particles per parallel chunk when building.
const CHUNK: usize = 512;

impl NeighbourList {
    /// An empty list with Verlet skin `skin` (m) and a contact list of the same skin.
    pub fn new(skin: f64) -> NeighbourList {
        NeighbourList {
            skin,
            contact_skin: skin,
            ..Default::default()
        }
    }

    /// The Verlet skin s (m).
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The contact-list skin s_c ≤ s (m).
    pub fn contact_skin(&self) -> f64 {
        self.contact_skin
    }

    /// How many times the Verlet list was built.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// How many times the contact list was built (with each Verlet build, and between).
    pub fn contact_builds(&self) -> u64 {
        self.contact_builds
    }

    /// Number of pairs in the contact list, each with a spring slot.
    pub fn contact_list_len(&self) -> usize {
        self.contacts.partner.len()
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

    /// The tangential spring of each listed pair, aligned with [`NeighbourList::pairs`]
    /// (m): zero for a pair not in contact.
    pub fn histories(&self) -> Vec<Vec3> {
        let mut out = vec![Vec3::zeros(); self.partner.len()];
        let c = &self.contacts;
        for i in 0..c.offsets.len().saturating_sub(1) {
            let mut e = self.offsets[i] as usize;
            for k in c.offsets[i] as usize..c.offsets[i + 1] as usize {
                // The contact row is a subsequence of the Verlet row.
                while e < self.offsets[i + 1] as usize && self.partner[e] != c.partner[k] {
                    e += 1;
                }
                if let Some(h) = out.get_mut(e) {
                    *h = c.spring[k];
                }
            }
        }
        out
    }

    /// Bound on the largest displacement since the last Verlet build (m): the epochs'
    /// largest displacements since then summed, rounding margins of the f32 references
    /// included; infinite before the first build or after the particle count changed.
    pub fn max_displacement(&self, pos: &[Vec3]) -> f64 {
        if self.ref_pos.len() != pos.len() || self.builds == 0 {
            return f64::INFINITY;
        }
        self.drift
            + pos
                .par_iter()
                .zip(&self.ref_pos)
                .with_min_len(4096)
                .map(|(p, r)| displacement2(p, r))
                .reduce(|| 0.0, f64::max)
                .sqrt()
            + self.ref_margin
    }

    /// Reference positions of the contact-list build and their rounding margin (m), for a
    /// fused displacement test.
    pub(crate) fn reference(&self) -> (&[[f32; 3]], f64) {
        (&self.ref_pos, self.ref_margin)
    }

    /// Bound on the displacement from the Verlet build to the last contact-list build (m).
    pub(crate) fn drift(&self) -> f64 {
        self.drift
    }

    /// Rebuilds the Verlet list and its contact list for the particles, carrying the
    /// springs of surviving pairs. `old_ids` are the ids of the storage slots as they were
    /// at the last build (equal to `ids` unless the storage was re-sorted or a particle
    /// removed since).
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
        self.offsets.clear();
        self.offsets.reserve_exact(n + 1);
        self.offsets.push(0);
        let total: usize = chunks.iter().map(|c| c.1.len()).sum();
        self.partner.clear();
        self.partner.reserve_exact(total);
        for (counts, partners) in &chunks {
            push_rows(&mut self.offsets, counts);
            self.partner.extend_from_slice(partners);
        }
        drop(chunks);
        self.builds += 1;
        self.drift = 0.0;
        self.fill_contacts(pos, radius, ids, old_ids);
    }

    /// Rebuilds the contact list alone from the Verlet list, for the same storage order,
    /// once some particle has moved `moved` (m, a bound) since the last contact build.
    pub(crate) fn build_contacts(&mut self, pos: &[Vec3], radius: &[f64], ids: &[u64], moved: f64) {
        self.drift += moved;
        self.fill_contacts(pos, radius, ids, ids);
    }

    /// Fills the contact list from the Verlet list, carrying the springs of the old
    /// contact list by id (`old_ids`: the ids of the storage slots at its build), and
    /// takes the reference positions.
    fn fill_contacts(&mut self, pos: &[Vec3], radius: &[f64], ids: &[u64], old_ids: &[u64]) {
        let n = pos.len();
        let old = std::mem::take(&mut self.contacts);
        let old_rows = OldRows::new(old_ids, ids);
        let (offsets, partner, sc) = (&self.offsets, &self.partner, self.contact_skin);
        let wet = self.wet;
        // The wet slots are carried only when the old list had them too.
        let old_wet = wet && old.wet.len() == old.spring.len();
        let old = &old;
        type Rows = (Vec<u32>, Vec<u32>, Vec<Vec3>, Vec<f64>);
        let chunks: Vec<Rows> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
                let mut counts = Vec::with_capacity(b - a);
                let mut partners = Vec::with_capacity((b - a) * 4);
                let mut springs = Vec::with_capacity((b - a) * 4);
                let mut slots = Vec::new();
                for i in a..b {
                    let before = partners.len();
                    let (pi, ri) = (pos[i], radius[i]);
                    let old_row = old_rows
                        .of(i, ids[i])
                        .filter(|&oi| oi + 1 < old.offsets.len())
                        .map_or(0..0, |oi| {
                            old.offsets[oi] as usize..old.offsets[oi + 1] as usize
                        });
                    for &j in &partner[offsets[i] as usize..offsets[i + 1] as usize] {
                        let cut = ri + radius[j as usize] + sc;
                        if (pos[j as usize] - pi).norm_squared() < cut * cut {
                            let pid = ids[j as usize];
                            let found = old_row
                                .clone()
                                .find(|&oe| old_ids[old.partner[oe] as usize] == pid);
                            partners.push(j);
                            springs.push(found.map_or(Vec3::zeros(), |oe| old.spring[oe]));
                            if wet {
                                slots.push(match found {
                                    Some(oe) if old_wet => old.wet[oe],
                                    _ => NOT_STARTED,
                                });
                            }
                        }
                    }
                    counts.push((partners.len() - before) as u32);
                }
                (counts, partners, springs, slots)
            })
            .collect();
        let total: usize = chunks.iter().map(|c| c.1.len()).sum();
        let mut cl = ContactList {
            offsets: Vec::with_capacity(n + 1),
            partner: Vec::with_capacity(total),
            spring: Vec::with_capacity(total),
            wet: Vec::with_capacity(if wet { total } else { 0 }),
        };
        cl.offsets.push(0);
        for (counts, partners, springs, slots) in &chunks {
            push_rows(&mut cl.offsets, counts);
            cl.partner.extend_from_slice(partners);
            cl.spring.extend_from_slice(springs);
            cl.wet.extend_from_slice(slots);
        }
        self.contacts = cl;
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
        self.contact_builds += 1;
    }

    /// Heap bytes held (Verlet and contact entries, springs, reference positions).
    pub fn memory_bytes(&self) -> usize {
        let c = &self.contacts;
        (self.offsets.capacity() + self.partner.capacity()) * 4
            + (c.offsets.capacity() + c.partner.capacity()) * 4
            + c.spring.capacity() * std::mem::size_of::<Vec3>()
            + c.wet.capacity() * 8
            + self.ref_pos.capacity() * 12
    }
}
/// Appends the row ends of rows with `counts` entries to compressed-row `offsets`.
fn push_rows(offsets: &mut Vec<u32>, counts: &[u32]) {
    for &c in counts {
        let last = *offsets.last().unwrap_or(&0);
        offsets.push(last + c);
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
    /// The same list, to be built next with Verlet skin `skin` and contact skin
    /// `contact_skin` (m).
    pub(crate) fn with_skins(mut self, skin: f64, contact_skin: f64) -> NeighbourList {
        self.skin = skin;
        self.contact_skin = contact_skin.min(skin);
        self
    }

    /// The same list, whose next builds carry (`true`) or drop the wet damping slots of
    /// the contact list.
    pub(crate) fn with_wet(mut self, wet: bool) -> NeighbourList {
        self.wet = wet;
        self
    }
}

/// What a list keeps besides its rows and springs: the skins, the reference positions
/// and margin of the skin tests, the drift since the Verlet build and the build counts
/// (the re-sort of the storage follows the Verlet build count). A saved world state
/// ([`crate::world::WorldState`]) carries it, so that a restored list rebuilds when the
/// saved one would have.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Bookkeeping {
    pub(crate) skin: f64,
    pub(crate) contact_skin: f64,
    pub(crate) ref_pos: Vec<[f32; 3]>,
    pub(crate) ref_margin: f64,
    pub(crate) drift: f64,
    pub(crate) builds: u64,
    pub(crate) contact_builds: u64,
}

impl NeighbourList {
    /// A copy of the list's [`Bookkeeping`].
    pub(crate) fn bookkeeping(&self) -> Bookkeeping {
        Bookkeeping {
            skin: self.skin,
            contact_skin: self.contact_skin,
            ref_pos: self.ref_pos.clone(),
            ref_margin: self.ref_margin,
            drift: self.drift,
            builds: self.builds,
            contact_builds: self.contact_builds,
        }
    }

    /// Sets the list's [`Bookkeeping`] (the rows and springs are the caller's to set).
    pub(crate) fn set_bookkeeping(&mut self, b: Bookkeeping) {
        self.skin = b.skin;
        self.contact_skin = b.contact_skin;
        self.ref_pos = b.ref_pos;
        self.ref_margin = b.ref_margin;
        self.drift = b.drift;
        self.builds = b.builds;
        self.contact_builds = b.contact_builds;
    }
}

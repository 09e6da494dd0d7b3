//! Exact volume of a sphere inside boxes and grid cells, for the void fraction of Li & Li
//! (2017), equation (6): `ε = max(1 − Σ_p f_p V_p / V_cell, ε_min)`, where `f_p V_p` is the
//! volume of sphere `p` inside the cell.
//!
//! # Method
//!
//! The indicator of a box `[lo, hi]` is the product over axes of `H(x − lo) − H(x − hi)`;
//! expanded, the volume of a ball inside the box is the signed sum over the 8 box corners
//! `c` of `W(c − centre)`, the volume of the ball inside the octant-type region
//! `{x > a, y > b, z > c}` (inclusion–exclusion, as in Strobl, Formella & Pöschel 2016,
//! "Exact calculation of the overlap volume of spheres and mesh elements", J. Comput.
//! Phys. 311, doi:10.1016/j.jcp.2016.02.003). Reflections reduce `W` with negative
//! offsets to `W` with non-negative ones, to the two-plane wedge and to the spherical cap
//! `π(r − c)²(2r + c)/3`. For `a, b, c ≥ 0`,
//!
//! `W = ∫∫_D (√(r² − x² − y²) − c) dx dy`, `D = {x > a, y > b, x² + y² < r² − c²}`,
//!
//! which in polar coordinates splits at the diagonal of the corner into two integrals of
//! the form `I(d, u) = ∫₀^u G(d / cos φ) dφ`, `G(ρ) = (r² − ρ²)^{3/2}/3 − c³/3 −
//! c(r² − c² − ρ²)/2`; with `t = tan φ`, `q = d t`, `k² = r² − d²`, `S = √(k² − q²)`:
//!
//! `I = r³ atan2(r q, d S)/3 − d(r² + k²/2) asin(q/k)/3 − d q S/6 − (c(r² − c²)/2 + c³/3) φ + c d q/2`,
//!
//! with `asin(q/k)` written `atan2(q, S)` and `S` formed without cancellation (`S = c` at
//! the upper limits), which keeps the error at a few ulps of `r³` even for planes through
//! the centre and corners grazing the sphere.
//!
//! Every term is bounded (no division by a vanishing quantity), so spheres touching faces,
//! edges and corners exactly give finite volumes.
//!
//! On a grid the corner terms are shared: [`Grid::sphere_overlaps`] evaluates `W` once at
//! each grid node of the sphere's bounding cell range and takes mixed differences, and node
//! planes outside the ball make `W` collapse to cheaper lower-dimensional forms. Cells are
//! clipped to the domain, so the visited volumes sum to the part of the sphere inside it.
//! Along a flat axis the single cell spans its full depth like any other cell.

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::field::CellField;
use crate::{Grid, MeshError, Real, Vec3};

/// Volume of the cap `{z > c}` of a ball of radius `r` centred at the origin.
#[inline]
fn cap(r: Real, c: Real) -> Real {
    if c >= r {
        0.0
    } else if c <= -r {
        4.0 / 3.0 * PI * r * r * r
    } else {
        PI * (r - c) * (r - c) * (2.0 * r + c) / 3.0
    }
}

/// Volume of the ball (radius `r`, origin) inside `{y > b, z > c}`, any signs.
#[inline]
fn wedge(r: Real, b: Real, c: Real) -> Real {
    if b >= r || c >= r {
        0.0
    } else if b <= -r {
        cap(r, c)
    } else if c <= -r {
        cap(r, b)
    } else if b < 0.0 {
        cap(r, c) - wedge(r, -b, c)
    } else if c < 0.0 {
        cap(r, b) - wedge(r, b, -c)
    } else {
        2.0 * octant_pos(r, 0.0, b, c)
    }
}

/// Volume of the ball (radius `r`, origin) inside `{x > a, y > b, z > c}`, any signs.
#[inline]
fn octant(r: Real, a: Real, b: Real, c: Real) -> Real {
    if a >= r || b >= r || c >= r {
        0.0
    } else if a <= -r {
        wedge(r, b, c)
    } else if b <= -r {
        wedge(r, a, c)
    } else if c <= -r {
        wedge(r, a, b)
    } else if a < 0.0 {
        wedge(r, b, c) - octant(r, -a, b, c)
    } else if b < 0.0 {
        wedge(r, a, c) - octant(r, a, -b, c)
    } else if c < 0.0 {
        wedge(r, a, b) - octant(r, a, b, -c)
    } else {
        octant_pos(r, a, b, c)
    }
}

/// `I(d, φ)` of the module docs, with `q = d tan φ`, `φ = atan2(q, d)` and
/// `s = S = √(r² − d² − q²)` passed in (computed by the caller without cancellation).
/// `asin(q/k)` is evaluated as `atan2(q, S)`: well conditioned where `q/k → 1`.
#[inline]
fn corner_integral(r: Real, c: Real, d: Real, q: Real, s: Real) -> Real {
    let k2 = r * r - d * d;
    let phi = q.atan2(d);
    let asin = q.atan2(s);
    r * r * r * (r * q).atan2(d * s) / 3.0
        - d * (r * r + 0.5 * k2) * asin / 3.0
        - d * q * s / 6.0
        - (0.5 * c * (r * r - c * c) + c * c * c / 3.0) * phi
        + 0.5 * c * d * q
}

/// Volume of the ball (radius `r`, origin) inside `{x > a, y > b, z > c}`, `a, b, c ≥ 0`.
#[inline]
fn octant_pos(r: Real, a: Real, b: Real, c: Real) -> Real {
    if a * a + b * b + c * c >= r * r {
        return 0.0;
    }
    if a == 0.0 && b == 0.0 {
        return 0.25 * cap(r, c);
    }
    // (r − c)(r + c) keeps the digits of r² − c² when c ≈ r.
    let rp2 = (r - c) * (r + c);
    let qa = (rp2 - a * a).max(0.0).sqrt();
    let qb = (rp2 - b * b).max(0.0).sqrt();
    // S at the corner (the lower limits); at the upper limits S = c exactly.
    let s_corner = ((r - a) * (r + a) - b * b).max(0.0).sqrt();
    let v = corner_integral(r, c, a, qa, c) - corner_integral(r, c, a, b, s_corner)
        + corner_integral(r, c, b, qb, c)
        - corner_integral(r, c, b, a, s_corner);
    v.max(0.0)
}

/// Exact volume (m³) of the sphere of `centre` and radius `r` inside the box
/// `[lo, hi]`. Zero for an empty box, a zero radius or non-finite input.
pub fn sphere_box_volume(centre: Vec3, r: Real, lo: Vec3, hi: Vec3) -> Real {
    let finite = centre
        .iter()
        .chain(lo.iter())
        .chain(hi.iter())
        .all(|v| v.is_finite());
    if !(r > 0.0 && r.is_finite() && finite) {
        return 0.0;
    }
    if (0..3).any(|a| hi[a] <= lo[a]) {
        return 0.0;
    }
    let mut v = 0.0;
    for s in 0..8u32 {
        let corner = |a: usize| if s >> a & 1 == 1 { hi[a] } else { lo[a] };
        let w = octant(
            r,
            corner(0) - centre.x,
            corner(1) - centre.y,
            corner(2) - centre.z,
        );
        v += if s.count_ones() % 2 == 0 { w } else { -w };
    }
    let bx = (hi - lo).product();
    v.clamp(0.0, bx)
}

/// Largest node count per sphere handled with a buffer on the stack by
/// [`Grid::sphere_overlaps`] (10 nodes, so 9 cells, per axis).
const STACK_NODES: usize = 1000;

/// Reusable workspace of the overlap routines: the node values of one sphere. Reusing it
/// means no allocation per sphere, whatever the sphere's size.
#[derive(Clone, Debug, Default)]
pub struct OverlapScratch {
    nodes: Vec<Real>,
}

impl OverlapScratch {
    /// An empty workspace (it grows to the largest sphere seen).
    pub fn new() -> OverlapScratch {
        OverlapScratch::default()
    }
}

/// The cell range `[lo, hi]` along each axis touched by the sphere's bounding box, clipped
/// to the grid; `None` when the sphere misses the domain.
#[inline]
fn cell_range(grid: &Grid, centre: Vec3, r: Real) -> Option<[[usize; 2]; 3]> {
    let (o, h, n) = (grid.origin(), grid.spacing(), grid.cells());
    let mut out = [[0; 2]; 3];
    for a in 0..3 {
        let lo = ((centre[a] - r - o[a]) / h[a]).floor();
        let hi = ((centre[a] + r - o[a]) / h[a]).floor();
        if hi < 0.0 || lo >= n[a] as Real {
            return None;
        }
        out[a] = [lo.max(0.0) as usize, (hi as usize).min(n[a] - 1)];
    }
    Some(out)
}

/// Checks a sphere: finite centre, finite non-negative radius.
fn check_sphere(n: usize, centre: Vec3, r: Real) -> Result<(), MeshError> {
    if centre.iter().all(|v| v.is_finite()) && r.is_finite() && r >= 0.0 {
        Ok(())
    } else {
        Err(MeshError::InvalidSphere(format!(
            "sphere {n} has centre ({}, {}, {}) and radius {r}; expected finite numbers and r ≥ 0",
            centre.x, centre.y, centre.z
        )))
    }
}

/// Visits every cell of `range` with non-zero overlap; `nodes` holds at least the node
/// count of `range`.
fn visit_range(
    grid: &Grid,
    centre: Vec3,
    r: Real,
    range: [[usize; 2]; 3],
    nodes: &mut [Real],
    mut f: impl FnMut([usize; 3], Real),
) {
    let (o, h) = (grid.origin(), grid.spacing());
    let m = range.map(|[lo, hi]| hi - lo + 2);
    // Offset of node plane `p` (relative to range start) along axis `a` from the centre.
    let plane = |a: usize, p: usize| o[a] + (range[a][0] + p) as Real * h[a] - centre[a];
    for k in 0..m[2] {
        let c = plane(2, k);
        for j in 0..m[1] {
            let b = plane(1, j);
            for i in 0..m[0] {
                nodes[i + m[0] * (j + m[1] * k)] = octant(r, plane(0, i), b, c);
            }
        }
    }
    let cell_volume = grid.cell_volume();
    let r2 = r * r;
    let node = |i: usize, j: usize, k: usize| nodes[i + m[0] * (j + m[1] * k)];
    for k in 0..m[2] - 1 {
        let dz = gap(plane(2, k), plane(2, k + 1));
        for j in 0..m[1] - 1 {
            let dy = gap(plane(1, j), plane(1, j + 1));
            for i in 0..m[0] - 1 {
                let dx = gap(plane(0, i), plane(0, i + 1));
                if dx * dx + dy * dy + dz * dz >= r2 {
                    continue;
                }
                let v = node(i, j, k) - node(i + 1, j, k) - node(i, j + 1, k)
                    + node(i + 1, j + 1, k)
                    - node(i, j, k + 1)
                    + node(i + 1, j, k + 1)
                    + node(i, j + 1, k + 1)
                    - node(i + 1, j + 1, k + 1);
                let v = v.clamp(0.0, cell_volume);
                if v > 0.0 {
                    f([range[0][0] + i, range[1][0] + j, range[2][0] + k], v);
                }
            }
        }
    }
}

/// Distance from the centre (offset 0) to the interval `[lo, hi]` of offsets.
#[inline]
fn gap(lo: Real, hi: Real) -> Real {
    if lo > 0.0 {
        lo
    } else if hi < 0.0 {
        -hi
    } else {
        0.0
    }
}

fn node_count(range: &[[usize; 2]; 3]) -> usize {
    range.iter().map(|[lo, hi]| hi - lo + 2).product()
}

impl Grid {
    /// Calls `f([i, j, k], volume)` for every cell holding a non-zero volume (m³) of the
    /// sphere of `centre` and radius `r`, exact (module docs). Cells outside the domain
    /// are not visited, so the volumes sum to the part of the sphere inside it. Spheres
    /// spanning up to 9 cells per axis use a stack buffer; larger ones allocate once per
    /// call (use [`Grid::sphere_overlaps_with`] to reuse a workspace). Errors on a
    /// non-finite centre or a negative or non-finite radius.
    pub fn sphere_overlaps(
        &self,
        centre: Vec3,
        r: Real,
        f: impl FnMut([usize; 3], Real),
    ) -> Result<(), MeshError> {
        check_sphere(0, centre, r)?;
        let Some(range) = cell_range(self, centre, r).filter(|_| r > 0.0) else {
            return Ok(());
        };
        let count = node_count(&range);
        if count <= STACK_NODES {
            let mut nodes = [0.0; STACK_NODES];
            visit_range(self, centre, r, range, &mut nodes, f);
        } else {
            let mut nodes = vec![0.0; count];
            visit_range(self, centre, r, range, &mut nodes, f);
        }
        Ok(())
    }

    /// [`Grid::sphere_overlaps`] with a caller-owned workspace: no allocation once the
    /// workspace has grown to the largest sphere.
    pub fn sphere_overlaps_with(
        &self,
        scratch: &mut OverlapScratch,
        centre: Vec3,
        r: Real,
        f: impl FnMut([usize; 3], Real),
    ) -> Result<(), MeshError> {
        check_sphere(0, centre, r)?;
        let Some(range) = cell_range(self, centre, r).filter(|_| r > 0.0) else {
            return Ok(());
        };
        let count = node_count(&range);
        if scratch.nodes.len() < count {
            scratch.nodes.resize(count, 0.0);
        }
        visit_range(self, centre, r, range, &mut scratch.nodes, f);
        Ok(())
    }
}

/// Solid volume per cell of many spheres, the input of the void fraction (6):
/// `ε = max(1 − V_solid / V_cell, ε_min)` (the floor `ε_min` belongs to the coupling).
///
/// Holds the sphere-to-slab lists between calls, so a coupling step allocates nothing once
/// warmed up. Parallel over z-slabs: each slab sums the spheres touching it in sphere
/// order, so the result is bitwise independent of the number of threads.
#[derive(Clone, Debug, Default)]
pub struct SolidVolume {
    slab_start: Vec<usize>,
    cursor: Vec<usize>,
    entries: Vec<u32>,
}

impl SolidVolume {
    /// An empty workspace.
    pub fn new() -> SolidVolume {
        SolidVolume::default()
    }

    /// Writes into the interior of `out` the volume (m³) of the spheres (`centres`,
    /// `radii`) inside each cell; ghosts are untouched. Errors when the slices differ in
    /// length, a sphere is not finite or has a negative radius, or there are more than
    /// `u32::MAX` spheres.
    pub fn compute(
        &mut self,
        centres: &[Vec3],
        radii: &[Real],
        out: &mut CellField,
    ) -> Result<(), MeshError> {
        if centres.len() != radii.len() {
            return Err(MeshError::Mismatch(format!(
                "{} sphere centres but {} radii",
                centres.len(),
                radii.len()
            )));
        }
        if centres.len() > u32::MAX as usize {
            return Err(MeshError::Mismatch(format!(
                "{} spheres; at most {} supported",
                centres.len(),
                u32::MAX
            )));
        }
        for (n, (&c, &r)) in centres.iter().zip(radii).enumerate() {
            check_sphere(n, c, r)?;
        }
        let grid = out.grid().clone();
        let nz = grid.cells()[2];
        // Counting sort of spheres by the z-slabs they touch (deterministic order).
        self.slab_start.clear();
        self.slab_start.resize(nz + 1, 0);
        let zr = |c: Vec3, r: Real| cell_range(&grid, c, r).filter(|_| r > 0.0).map(|rg| rg[2]);
        for (&c, &r) in centres.iter().zip(radii) {
            if let Some([k0, k1]) = zr(c, r) {
                for k in k0..=k1 {
                    self.slab_start[k + 1] += 1;
                }
            }
        }
        for k in 0..nz {
            self.slab_start[k + 1] += self.slab_start[k];
        }
        self.entries.clear();
        self.entries.resize(self.slab_start[nz], 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.slab_start);
        for (p, (&c, &r)) in centres.iter().zip(radii).enumerate() {
            if let Some([k0, k1]) = zr(c, r) {
                for slot in &mut self.cursor[k0..=k1] {
                    self.entries[*slot] = p as u32;
                    *slot += 1;
                }
            }
        }
        let (g, stride, dims) = (out.ghosts(), out.strides(), out.dims());
        let (starts, entries) = (&self.slab_start, &self.entries);
        // Interior slabs sliced out first (rayon's `skip` spawns a task on every call).
        out.data_mut()[g[2] * stride[2]..(g[2] + dims[2]) * stride[2]]
            .par_chunks_mut(stride[2])
            .with_min_len(crate::par::min_slabs(dims[0] * dims[1]))
            .enumerate()
            .for_each_init(Vec::new, |nodes: &mut Vec<Real>, (k, chunk)| {
                for j in 0..dims[1] {
                    let row = (j + g[1]) * stride[1] + g[0];
                    chunk[row..row + dims[0]].fill(0.0);
                }
                for &p in &entries[starts[k]..starts[k + 1]] {
                    let (c, r) = (centres[p as usize], radii[p as usize]);
                    let Some(mut range) = cell_range(&grid, c, r) else {
                        continue;
                    };
                    range[2] = [k, k];
                    let count = node_count(&range);
                    if nodes.len() < count {
                        nodes.resize(count, 0.0);
                    }
                    visit_range(&grid, c, r, range, nodes, |[i, j, _], v| {
                        chunk[(j + g[1]) * stride[1] + g[0] + i] += v;
                    });
                }
            });
        Ok(())
    }
}

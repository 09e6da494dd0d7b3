//! The pressure operator as a matrix-free 7-point stencil on the interior cells.
//!
//! With face conductances `β_f` (m³ kg⁻¹ for `β = ε/ρ`), the discrete operator is
//!
//! `(A p)_c = Σ_a Σ_{f ∈ {lo, hi}} w_f (p_c − p_nb(f))`,
//!
//! the negative of the finite-volume `∇·(β∇p)`, so that `A` is symmetric positive
//! (semi-)definite and conjugate gradients apply. The weights are `w_f = β_f / h_a²` on
//! interior and periodic faces; on a boundary face with a Dirichlet pressure (a pressure
//! outlet) the ghost value `2p_b − p_c` makes the face contribute `2β_f/h_a²` to the
//! diagonal and `2β_f p_b/h_a²` to the right-hand side; walls and inlets (zero normal
//! gradient, their normal velocity is prescribed) contribute nothing. The weight of a face
//! depends only on the face, so `A` is symmetric in every pair of cells. Flat axes carry
//! no faces.
//!
//! Vectors are the interior cells in the grid's storage order (x fastest); the operator
//! is applied in parallel over z-slabs, each output computed independently, so the
//! result does not depend on the number of threads.

use rayon::prelude::*;

use super::rows::{Across, Row};

/// Cells below which a kernel runs on the calling thread: rayon's per-call cost (µs)
/// exceeds the work of a small multigrid level. Each output is computed the same way
/// either way, so results do not change.
pub(crate) const SERIAL_CELLS: usize = 16384;

/// The minimum number of slabs per rayon task for slabs of `slab` cells.
#[inline]
pub(crate) fn min_slabs(slab: usize) -> usize {
    sluice_mesh::par::slabs_per_task(slab, SERIAL_CELLS)
}

/// Face conductances of one grid level: per axis a flat array over the faces normal to
/// it (`n_a + 1` along the axis, x fastest); boundary faces hold `β` where the pressure
/// is Dirichlet and 0 where it is not.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Conductance {
    pub n: [usize; 3],
    pub h: [f64; 3],
    pub active: [bool; 3],
    pub periodic: [bool; 3],
    pub beta: [Vec<f64>; 3],
}

impl Conductance {
    /// Face dims along `a`.
    pub fn face_dims(n: [usize; 3], a: usize) -> [usize; 3] {
        let mut d = n;
        d[a] += 1;
        d
    }

    /// Linear face index.
    #[inline]
    pub fn face(n: [usize; 3], a: usize, ijk: [usize; 3]) -> usize {
        let d = Self::face_dims(n, a);
        ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2])
    }

    /// Whether active axis `a` is halved on the next level: at least 2 cells, 4 on a
    /// periodic axis (whose coarse cells must still pair across the seam); an odd count
    /// is rounded up, its last coarse cell covering one fine cell.
    pub fn halves(&self, a: usize) -> bool {
        let least = if self.periodic[a] { 4 } else { 2 };
        self.active[a] && self.n[a] >= least
    }

    /// Whether a coarser level exists: some active axis can be halved and the level is
    /// larger than 64 cells. An axis too short to halve (down to one cell) keeps its
    /// count while the others coarsen (semi-coarsening), so that a thin column's
    /// hierarchy still reaches a small coarsest level.
    pub fn can_coarsen(&self) -> bool {
        (0..3).any(|a| self.halves(a)) && self.n.iter().product::<usize>() > 64
    }

    /// The conductances of the grid with every axis that [`Conductance::halves`] halved
    /// (`⌈n/2⌉` cells of `2h`), the others as they are: each coarse face takes the mean
    /// of the fine faces it covers (face averaging). With an odd count the last coarse cell is treated as a full `2h` cell
    /// although it covers one fine cell: the level is a preconditioner, and the operator
    /// stays a symmetric graph Laplacian with non-negative weights.
    pub fn coarsen(&self) -> Conductance {
        let f = |a: usize, v: usize| if self.halves(a) { v.div_ceil(2) } else { v };
        let n = [f(0, self.n[0]), f(1, self.n[1]), f(2, self.n[2])];
        let h = [0, 1, 2].map(|a| {
            if self.halves(a) {
                2.0 * self.h[a]
            } else {
                self.h[a]
            }
        });
        let beta = [0, 1, 2].map(|a| {
            if self.active[a] {
                let d = Self::face_dims(n, a);
                vec![0.0; d[0] * d[1] * d[2]]
            } else {
                Vec::new()
            }
        });
        let mut out = Conductance {
            n,
            h,
            active: self.active,
            periodic: self.periodic,
            beta,
        };
        self.coarsen_into(&mut out);
        out
    }

    /// Face averaging into the storage of a coarse level made by [`Conductance::coarsen`]
    /// (no allocation). Coarse face `c` along a halved axis `a` sits on fine face
    /// `min(2c, n_a)` (the boundary face when `n_a` is odd), along an axis kept as it is
    /// on fine face `c`; across it, the fine faces of the children that exist are
    /// averaged (two along each halved transverse axis, one along a kept one).
    pub fn coarsen_into(&self, coarse: &mut Conductance) {
        let n = coarse.n;
        let halved = [0, 1, 2].map(|a| n[a] != self.n[a]);
        for a in 0..3 {
            if !self.active[a] {
                continue;
            }
            let d = Self::face_dims(n, a);
            let mut tang = [0usize; 2];
            let mut nt = 0;
            for (b, _) in halved.iter().enumerate().filter(|&(b, &h)| b != a && h) {
                tang[nt] = b;
                nt += 1;
            }
            let children = 1usize << nt;
            let out = &mut coarse.beta[a];
            for k in 0..d[2] {
                for j in 0..d[1] {
                    for i in 0..d[0] {
                        let c = [i, j, k];
                        let mut base = c;
                        for (b, _) in halved.iter().enumerate().filter(|&(_, &h)| h) {
                            base[b] = 2 * c[b];
                        }
                        base[a] = base[a].min(self.n[a]);
                        let (mut s, mut count) = (0.0, 0usize);
                        for m in 0..children {
                            let mut fi = base;
                            for (t, &b) in tang[..nt].iter().enumerate() {
                                fi[b] += (m >> t) & 1;
                            }
                            if tang[..nt].iter().all(|&b| fi[b] < self.n[b]) {
                                s += self.beta[a][Self::face(self.n, a, fi)];
                                count += 1;
                            }
                        }
                        out[Self::face(n, a, c)] = s / count as f64;
                    }
                }
            }
        }
    }
}

/// The assembled weights of one level: per cell the diagonal and, per active axis, the
/// weights to the low and high neighbours (0 where there is none).
#[derive(Clone, Debug)]
pub(crate) struct Stencil {
    pub n: [usize; 3],
    pub active: [bool; 3],
    pub periodic: [bool; 3],
    pub diag: Vec<f64>,
    /// `1/diag`, 0 for a cell without weights (the relaxation leaves it at 0).
    pub inv_diag: Vec<f64>,
    pub lo: [Vec<f64>; 3],
    pub hi: [Vec<f64>; 3],
    /// Whether no face carries a Dirichlet pressure: `A` is singular with the constants as
    /// its null space.
    pub closed: bool,
    /// One row of zeros: the values of a missing neighbour row (its weights are 0).
    zeros: Vec<f64>,
}

impl Stencil {
    /// Allocates a stencil for `n` cells.
    pub fn new(n: [usize; 3], active: [bool; 3], periodic: [bool; 3]) -> Stencil {
        let len = n[0] * n[1] * n[2];
        let arr = |a: usize| {
            if active[a] {
                vec![0.0; len]
            } else {
                Vec::new()
            }
        };
        Stencil {
            n,
            active,
            periodic,
            diag: vec![0.0; len],
            inv_diag: vec![0.0; len],
            lo: [arr(0), arr(1), arr(2)],
            hi: [arr(0), arr(1), arr(2)],
            closed: true,
            zeros: vec![0.0; n[0]],
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// Refreshes the weights from conductances (no allocation).
    pub fn refresh(&mut self, c: &Conductance) {
        debug_assert_eq!(c.n, self.n);
        let n = self.n;
        self.diag.fill(0.0);
        let mut closed = true;
        for a in 0..3 {
            if !self.active[a] {
                continue;
            }
            let inv_h2 = 1.0 / (c.h[a] * c.h[a]);
            let periodic = self.periodic[a];
            let beta = &c.beta[a];
            for k in 0..n[2] {
                for j in 0..n[1] {
                    let start = n[0] * (j + n[1] * k);
                    let s = [0, j, k][a];
                    // The row's low faces, and its high faces (the first face of the
                    // line again across a periodic end).
                    let f_lo = Conductance::face(n, a, [0, j, k]);
                    let lo_faces = &beta[f_lo..f_lo + n[0]];
                    let hi_faces = if a == 0 {
                        &beta[f_lo + 1..f_lo + 1 + n[0]]
                    } else {
                        let mut up = [0, j, k];
                        up[a] = if periodic && s + 1 == n[a] { 0 } else { s + 1 };
                        let f = Conductance::face(n, a, up);
                        &beta[f..f + n[0]]
                    };
                    let lo_w = &mut self.lo[a][start..start + n[0]];
                    let hi_w = &mut self.hi[a][start..start + n[0]];
                    let diag = &mut self.diag[start..start + n[0]];
                    for i in 0..n[0] {
                        let pos = if a == 0 { i } else { s };
                        let blo = lo_faces[i];
                        let bhi = if a == 0 && periodic && i + 1 == n[0] {
                            lo_faces[0]
                        } else {
                            hi_faces[i]
                        };
                        let boundary_lo = pos == 0 && !periodic;
                        let boundary_hi = pos + 1 == n[a] && !periodic;
                        let (wl, dl) = if boundary_lo {
                            (0.0, 2.0 * blo * inv_h2)
                        } else {
                            (blo * inv_h2, blo * inv_h2)
                        };
                        let (wh, dh) = if boundary_hi {
                            (0.0, 2.0 * bhi * inv_h2)
                        } else {
                            (bhi * inv_h2, bhi * inv_h2)
                        };
                        if (boundary_lo && blo != 0.0) || (boundary_hi && bhi != 0.0) {
                            closed = false;
                        }
                        lo_w[i] = wl;
                        hi_w[i] = wh;
                        diag[i] += dl + dh;
                    }
                }
            }
        }
        self.closed = closed;
        for (v, &d) in self.inv_diag.iter_mut().zip(&self.diag) {
            *v = if d > 0.0 { 1.0 / d } else { 0.0 };
        }
    }

    /// Index offsets of the low and high neighbour of line position `s` along an axis of
    /// `n` samples and stride `st` (wrapping when periodic; 0 where there is no
    /// neighbour, whose weight is 0).
    #[inline]
    fn neighbours(s: usize, n: usize, st: usize, periodic: bool) -> (isize, isize) {
        let st = st as isize;
        let lo = if s > 0 {
            -st
        } else if periodic {
            (n as isize - 1) * st
        } else {
            0
        };
        let hi = if s + 1 < n {
            st
        } else if periodic {
            -(n as isize - 1) * st
        } else {
            0
        };
        (lo, hi)
    }

    /// The kernel view of row `(j, k)`, whose first cell is `start`: its weights, and
    /// the transverse neighbour rows' values from `x_row(offset)` (the `n_x` values
    /// starting `offset` cells from `start`), zeros where a boundary has none.
    #[inline]
    fn row<'a>(
        &'a self,
        start: usize,
        j: usize,
        k: usize,
        x_row: impl Fn(isize) -> &'a [f64],
    ) -> Row<'a> {
        let n = self.n;
        let len = n[0];
        let cut = |v: &'a [f64]| &v[start..start + len];
        let strides = [1, n[0], n[0] * n[1]];
        let zero = Across {
            wl: &self.zeros,
            xl: &self.zeros,
            wh: &self.zeros,
            xh: &self.zeros,
        };
        let mut across = [zero; 2];
        let mut m = 0;
        for (a, s) in [(1, j), (2, k)] {
            if !self.active[a] {
                continue;
            }
            let (lo, hi) = Self::neighbours(s, n[a], strides[a], self.periodic[a]);
            let values = |o: isize| if o == 0 { &self.zeros[..] } else { x_row(o) };
            across[m] = Across {
                wl: cut(&self.lo[a]),
                xl: values(lo),
                wh: cut(&self.hi[a]),
                xh: values(hi),
            };
            m += 1;
        }
        let (wl, wh) = if self.active[0] {
            (cut(&self.lo[0]), cut(&self.hi[0]))
        } else {
            (&self.zeros[..], &self.zeros[..])
        };
        Row {
            wl,
            wh,
            periodic: self.active[0] && self.periodic[0],
            across,
            m,
        }
    }

    /// Calls `f(j, k, start, row)` for every row along x of the cell vector `v` of this
    /// level (`start` the row's first cell), in parallel over z-slabs of at least
    /// [`min_slabs`] per task: the one row loop of the level's kernels.
    pub(crate) fn par_rows(
        &self,
        v: &mut [f64],
        f: impl Fn(usize, usize, usize, &mut [f64]) + Sync,
    ) {
        let n = self.n;
        let slab = n[0] * n[1];
        v.par_chunks_mut(slab)
            .with_min_len(min_slabs(slab))
            .enumerate()
            .for_each(|(k, vs)| {
                for (j, row) in vs.chunks_exact_mut(n[0]).enumerate() {
                    f(j, k, n[0] * j + slab * k, row);
                }
            });
    }

    /// The neighbour rows of the row starting at cell `start`, read from `x`: offset
    /// `o` gives the `n_x` values from `start + o`.
    fn rows_of<'a>(&self, x: &'a [f64], start: usize) -> impl Fn(isize) -> &'a [f64] + use<'a> {
        let len = self.n[0];
        move |o| {
            let s = (start as isize + o) as usize;
            &x[s..s + len]
        }
    }

    /// `y = A x`, in parallel over z-slabs.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        self.rows(x, y, None);
    }

    /// `y = b − A x`, in parallel over z-slabs.
    pub fn residual(&self, b: &[f64], x: &[f64], y: &mut [f64]) {
        self.rows(x, y, Some(b));
    }

    /// `y = A x`, or `y = b − A x` with `b`, in parallel over z-slabs: the one row loop
    /// behind [`Self::apply`] and [`Self::residual`].
    fn rows(&self, x: &[f64], y: &mut [f64], b: Option<&[f64]>) {
        let len = self.n[0];
        self.par_rows(y, |j, k, start, yr| {
            let row = self.row(start, j, k, self.rows_of(x, start));
            row.product(&x[start..start + len], &self.diag[start..], yr);
            if let Some(b) = b {
                for (y, &b) in yr.iter_mut().zip(&b[start..start + len]) {
                    *y = b - *y;
                }
            }
        });
    }

    /// Relaxes row `(j, k)` (first cell `start`) of `x` in place for `colour`, its
    /// neighbour rows read from `x` too (they hold only cells of other rows).
    fn relax_in_place(
        &self,
        b: &[f64],
        x: &mut [f64],
        start: usize,
        j: usize,
        k: usize,
        colour: usize,
    ) {
        let len = self.n[0];
        let (before, rest) = x.split_at_mut(start);
        let (row, after) = rest.split_at_mut(len);
        let (before, after): (&[f64], &[f64]) = (before, after);
        let at = |o: isize| {
            if o < 0 {
                let s = (start as isize + o) as usize;
                &before[s..s + len]
            } else {
                let s = o as usize - len;
                &after[s..s + len]
            }
        };
        self.row(start, j, k, at).relax(
            row,
            &b[start..],
            &self.inv_diag[start..],
            (colour + j + k) % 2,
        );
    }

    /// The first half sweep of [`Self::gauss_seidel_colour`] from `x = 0`: `x = b/d` on
    /// the cells of `colour` (their neighbours are all 0, so the neighbour sum is exactly
    /// 0) and 0 on the others, without reading any neighbour.
    pub fn relax_from_zero(&self, b: &[f64], x: &mut [f64], colour: usize) {
        let len = self.n[0];
        self.par_rows(x, |j, k, start, row| {
            let (b, inv_d) = (&b[start..start + len], &self.inv_diag[start..start + len]);
            let first = (colour + j + k) % 2;
            for (i, v) in row.iter_mut().enumerate() {
                *v = if i % 2 == first {
                    (b[i] + 0.0) * inv_d[i]
                } else {
                    0.0
                };
            }
        });
    }

    /// One red–black Gauss–Seidel half sweep over the cells of `colour` (`(i+j+k) % 2`).
    /// A cell's update reads only cells of the other colour, so updating in place gives
    /// the same values in any order: on one thread (or a grid of fewer than two parallel
    /// tasks) the sweep runs in place; otherwise each row is copied to `tmp`, relaxed
    /// there from the neighbours in `x`, and copied back. The result is the same for any thread
    /// count.
    pub fn gauss_seidel_colour(&self, b: &[f64], x: &mut [f64], tmp: &mut [f64], colour: usize) {
        let n = self.n;
        let slab = n[0] * n[1];
        if rayon::current_num_threads() == 1 || n[2] < 2 * min_slabs(slab) {
            for k in 0..n[2] {
                for j in 0..n[1] {
                    self.relax_in_place(b, x, n[0] * j + slab * k, j, k, colour);
                }
            }
            return;
        }
        {
            let xr: &[f64] = x;
            self.par_rows(tmp, |j, k, start, tr| {
                tr.copy_from_slice(&xr[start..start + n[0]]);
                self.row(start, j, k, self.rows_of(xr, start)).relax(
                    tr,
                    &b[start..],
                    &self.inv_diag[start..],
                    (colour + j + k) % 2,
                );
            });
        }
        x.par_chunks_mut(slab)
            .zip(tmp.par_chunks(slab))
            .with_min_len(min_slabs(slab))
            .for_each(|(xs, ts)| xs.copy_from_slice(ts));
    }

    /// Calls `f(row, col, value)` for the diagonal then the neighbours of every cell, in
    /// cell order (neighbours across interior and periodic faces only).
    pub fn for_each_entry(&self, mut f: impl FnMut(usize, usize, f64)) {
        let n = self.n;
        let strides = [1, n[0], n[0] * n[1]];
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let ijk = [i, j, k];
                    let cell = i + n[0] * (j + n[1] * k);
                    f(cell, cell, self.diag[cell]);
                    for a in 0..3 {
                        if !self.active[a] {
                            continue;
                        }
                        let (lo, hi) = Self::neighbours(ijk[a], n[a], strides[a], self.periodic[a]);
                        if ijk[a] > 0 || self.periodic[a] {
                            f(cell, (cell as isize + lo) as usize, -self.lo[a][cell]);
                        }
                        if ijk[a] + 1 < n[a] || self.periodic[a] {
                            f(cell, (cell as isize + hi) as usize, -self.hi[a][cell]);
                        }
                    }
                }
            }
        }
    }
}

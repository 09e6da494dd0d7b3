//! Cell iteration in parallel over z-slabs, with results independent of thread count.
//!
//! A z-slab (all cells of one `k`) is the unit of work: it is contiguous in every
//! field's storage. Reductions are summed per slab, then the slab sums in slab order, so
//! the floating-point result is the same with 1 thread or 64.

use rayon::prelude::*;

use crate::{Grid, Real};

/// Calls `f([i, j, k])` for every cell, in parallel over z-slabs (x fastest within a
/// slab). For writing a field use [`crate::Field::par_set_interior`].
pub fn par_for_each_cell(grid: &Grid, f: impl Fn([usize; 3]) + Sync) {
    let n = grid.cells();
    (0..n[2]).into_par_iter().for_each(|k| {
        for j in 0..n[1] {
            for i in 0..n[0] {
                f([i, j, k]);
            }
        }
    });
}

/// Deterministic parallel sum of `f([i, j, k])` over every cell (per-slab sums added in
/// slab order).
pub fn par_sum_cells(grid: &Grid, f: impl Fn([usize; 3]) -> Real + Sync) -> Real {
    let n = grid.cells();
    let slabs: Vec<Real> = (0..n[2])
        .into_par_iter()
        .map(|k| {
            let mut s = 0.0;
            for j in 0..n[1] {
                for i in 0..n[0] {
                    s += f([i, j, k]);
                }
            }
            s
        })
        .collect();
    slabs.iter().sum()
}

//! Cell iteration in parallel over z-slabs, with results independent of thread count.
//!
//! A z-slab (all cells of one `k`) is the unit of work: it is contiguous in every
//! field's storage. Reductions are summed per slab, then the slab sums in slab order, so
//! the floating-point result is the same with 1 thread or 64.

use rayon::prelude::*;

use crate::{Grid, Real};

/// Samples below which a parallel loop runs as one task on the calling thread: rayon's
/// cost per task (waking and joining a worker, several µs on a shared VM) exceeds the
/// work of a smaller loop (a few ns a sample). A 2-D grid of 2,000 cells thus runs its
/// kernels serially and no slower on two threads than on one; the 2-D dam break's
/// kernels split into at most 2 tasks at a/20 (8,000 cells) and 8 at a/40. Each sample
/// is computed the same way either way: results do not change. (The pressure levels
/// keep their own, larger bound: their kernels are lighter.)
pub const SERIAL_SAMPLES: usize = 2048;

/// The fewest z-slabs of `slab` samples each that one rayon task takes, so that every
/// task holds at least `samples` samples (at least 1 slab).
#[inline]
pub fn slabs_per_task(slab: usize, samples: usize) -> usize {
    samples.div_ceil(slab.max(1)).max(1)
}

/// [`slabs_per_task`] with [`SERIAL_SAMPLES`].
#[inline]
pub fn min_slabs(slab: usize) -> usize {
    slabs_per_task(slab, SERIAL_SAMPLES)
}

/// Calls `f([i, j, k])` for every cell, in parallel over z-slabs (x fastest within a
/// slab). For writing a field use [`crate::Field::par_set_interior`].
pub fn par_for_each_cell(grid: &Grid, f: impl Fn([usize; 3]) + Sync) {
    let n = grid.cells();
    (0..n[2])
        .into_par_iter()
        .with_min_len(min_slabs(n[0] * n[1]))
        .for_each(|k| {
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
        .with_min_len(min_slabs(n[0] * n[1]))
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

//! Geometric multigrid V-cycle used as a fixed SPD preconditioner for CG.
//!
//! Levels halve every active axis of at least 2 cells (4 when periodic; flat axes stay
//! flat, so a 2-D `ny = 1` grid coarsens in x and z only; an odd count `n` gives
//! `⌈n/2⌉`, the last coarse cell covering one fine cell; an axis down to one cell keeps
//! it while the others go on: semi-coarsening, so the 3 cells across a thin column do
//! not stop the hierarchy) while some axis can be halved and the level has more than
//! 64 cells. Coarse operators are rediscretised: a coarse face takes the mean of the fine
//! face conductances it covers (face averaging), which carries a variable `β = ε/ρ` with
//! jumps and the Dirichlet faces of pressure outlets down the hierarchy. Restriction is
//! `2^{-d}` times the sum of the children, prolongation injects (piecewise constant), so
//! restriction is a constant multiple of the transpose of prolongation, also where a
//! coarse cell has fewer than `2^d` children.
//!
//! Smoother: red–black Gauss–Seidel, `ν` sweeps red→black before the coarse correction
//! and `ν` sweeps black→red after it; with the zero initial guess, fixed sweep counts
//! and an exact (fixed, symmetric) coarsest solve, one V-cycle is a fixed symmetric
//! positive-definite linear operator, as conjugate gradients require. The coarsest level
//! is solved by a dense Cholesky factorisation when it has at most
//! [`MAX_DENSE_COARSE`] cells (with the constants added to the matrix, `A + α 11ᵀ`, when
//! the domain is closed and `A` singular), otherwise by `4ν` symmetric sweeps.
//!
//! References: Trottenberg, Oosterlee & Schüller (2001), *Multigrid*, Academic Press,
//! §2.9 and §5.6; Tatebe (1993), "The multigrid preconditioned conjugate gradient
//! method", NASA CP-3224.

use std::sync::Mutex;

use rayon::prelude::*;

use super::PoissonOperator;
use super::stencil::{Conductance, Stencil, min_slabs};

/// Largest coarsest level solved by dense Cholesky.
pub const MAX_DENSE_COARSE: usize = 512;

#[derive(Clone, Debug)]
struct Level {
    conductance: Conductance,
    stencil: Stencil,
}

#[derive(Clone, Debug)]
struct Buffers {
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    tmp: Vec<f64>,
}

impl Buffers {
    fn new(n: usize) -> Buffers {
        Buffers {
            x: vec![0.0; n],
            b: vec![0.0; n],
            r: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }
}

/// A geometric multigrid V-cycle on the pressure operator's grid.
#[derive(Debug)]
pub struct Multigrid {
    levels: Vec<Level>,
    sweeps: usize,
    /// Lower triangle of the Cholesky factor of the coarsest matrix (row-major), empty
    /// when the coarsest level is smoothed instead.
    chol: Vec<f64>,
    buffers: Mutex<Vec<Buffers>>,
}

impl Multigrid {
    /// A hierarchy for `op` with `sweeps` (≥ 1) pre- and post-smoothing sweeps.
    pub fn new(op: &PoissonOperator, sweeps: usize) -> Multigrid {
        let mut levels = vec![Level {
            conductance: op.conductance.clone(),
            stencil: op.stencil.clone(),
        }];
        while levels.last().is_some_and(|l| l.conductance.can_coarsen()) {
            let fine = &levels[levels.len() - 1].conductance;
            let conductance = fine.coarsen();
            let mut stencil = Stencil::new(conductance.n, conductance.active, conductance.periodic);
            stencil.refresh(&conductance);
            levels.push(Level {
                conductance,
                stencil,
            });
        }
        let buffers = levels
            .iter()
            .map(|l| Buffers::new(l.stencil.len()))
            .collect();
        let coarse = levels[levels.len() - 1].stencil.len();
        let mut mg = Multigrid {
            levels,
            sweeps: sweeps.max(1),
            chol: if coarse <= MAX_DENSE_COARSE {
                vec![0.0; coarse * coarse]
            } else {
                Vec::new()
            },
            buffers: Mutex::new(buffers),
        };
        mg.factor_coarse();
        mg
    }

    /// Number of levels (1 = no coarsening possible).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Cell counts of each level, finest first.
    pub fn level_cells(&self) -> Vec<[usize; 3]> {
        self.levels.iter().map(|l| l.stencil.n).collect()
    }

    /// Refreshes every level from the fine operator (no allocation).
    pub fn refresh(&mut self, op: &PoissonOperator) {
        self.levels[0].conductance.clone_from(&op.conductance);
        self.levels[0].stencil.clone_from(&op.stencil);
        for l in 1..self.levels.len() {
            let (fine, coarse) = self.levels.split_at_mut(l);
            restrict_conductance(&fine[l - 1].conductance, &mut coarse[0].conductance);
            coarse[0].stencil.refresh(&coarse[0].conductance);
        }
        self.factor_coarse();
    }

    fn factor_coarse(&mut self) {
        if self.chol.is_empty() {
            return;
        }
        let s = &self.levels[self.levels.len() - 1].stencil;
        let n = s.len();
        let a = &mut self.chol;
        a.fill(0.0);
        s.for_each_entry(|i, j, v| a[i * n + j] += v);
        if s.closed {
            let alpha = s.diag.iter().cloned().fold(0.0, f64::max) / n as f64;
            a.iter_mut().for_each(|v| *v += alpha);
        }
        // In-place Cholesky, lower triangle.
        for j in 0..n {
            let mut d = a[j * n + j];
            for k in 0..j {
                d -= a[j * n + k] * a[j * n + k];
            }
            let d = d.max(f64::MIN_POSITIVE).sqrt();
            a[j * n + j] = d;
            for i in j + 1..n {
                let mut v = a[i * n + j];
                for k in 0..j {
                    v -= a[i * n + k] * a[j * n + k];
                }
                a[i * n + j] = v / d;
            }
        }
    }

    /// `z = B r`, one V-cycle from a zero initial guess.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        let mut bufs = self.buffers.lock().unwrap_or_else(|e| e.into_inner());
        bufs[0].b.copy_from_slice(r);
        self.vcycle(0, &mut bufs);
        z.copy_from_slice(&bufs[0].x);
    }

    fn vcycle(&self, l: usize, bufs: &mut [Buffers]) {
        let s = &self.levels[l].stencil;
        if l + 1 == self.levels.len() {
            self.coarse_solve(s, &mut bufs[l]);
            return;
        }
        let coarse = &self.levels[l + 1].stencil;
        {
            let (here, below) = bufs.split_at_mut(l + 1);
            let me = &mut here[l];
            // From the zero initial guess the first half sweep is `x = b/d` on colour
            // 0 (its neighbours are 0) and 0 elsewhere.
            s.relax_from_zero(&me.b, &mut me.x, 0);
            s.gauss_seidel_colour(&me.b, &mut me.x, &mut me.tmp, 1);
            for _ in 1..self.sweeps {
                s.gauss_seidel_colour(&me.b, &mut me.x, &mut me.tmp, 0);
                s.gauss_seidel_colour(&me.b, &mut me.x, &mut me.tmp, 1);
            }
            s.residual(&me.b, &me.x, &mut me.r);
            restrict(s, coarse, &me.r, &mut below[0].b);
        }
        self.vcycle(l + 1, bufs);
        let (here, below) = bufs.split_at_mut(l + 1);
        let me = &mut here[l];
        prolong_add(s, coarse, &below[0].x, &mut me.x);
        for _ in 0..self.sweeps {
            s.gauss_seidel_colour(&me.b, &mut me.x, &mut me.tmp, 1);
            s.gauss_seidel_colour(&me.b, &mut me.x, &mut me.tmp, 0);
        }
    }

    fn coarse_solve(&self, s: &Stencil, buf: &mut Buffers) {
        if self.chol.is_empty() {
            buf.x.fill(0.0);
            for _ in 0..4 * self.sweeps {
                s.gauss_seidel_colour(&buf.b, &mut buf.x, &mut buf.tmp, 0);
                s.gauss_seidel_colour(&buf.b, &mut buf.x, &mut buf.tmp, 1);
            }
            for _ in 0..4 * self.sweeps {
                s.gauss_seidel_colour(&buf.b, &mut buf.x, &mut buf.tmp, 1);
                s.gauss_seidel_colour(&buf.b, &mut buf.x, &mut buf.tmp, 0);
            }
            return;
        }
        let n = s.len();
        let a = &self.chol;
        let x = &mut buf.x;
        for i in 0..n {
            let mut v = buf.b[i];
            for k in 0..i {
                v -= a[i * n + k] * x[k];
            }
            x[i] = v / a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut v = x[i];
            for k in i + 1..n {
                v -= a[k * n + i] * x[k];
            }
            x[i] = v / a[i * n + i];
        }
    }
}

/// Coarse conductances by face averaging, into existing storage.
fn restrict_conductance(fine: &Conductance, coarse: &mut Conductance) {
    fine.coarsen_into(coarse);
}

/// The coarse index of fine index `s` along an axis (halved or kept).
#[inline]
fn coarse(s: usize, halved: bool) -> usize {
    if halved { s / 2 } else { s }
}

/// Which axes the coarse level halves: those whose count changed.
fn halved(fine: &Stencil, coarse_level: &Stencil) -> [bool; 3] {
    [0, 1, 2].map(|a| fine.n[a] != coarse_level.n[a])
}

/// Coarse residual: `2^{-d}` times the sum of the children (the mean of the `2^d`
/// children where all exist), summed child by child in fine storage order.
fn restrict(fine: &Stencil, coarse_level: &Stencil, r: &[f64], out: &mut [f64]) {
    let nf = fine.n;
    let nc = coarse_level.n;
    let act = halved(fine, coarse_level);
    let children = act.iter().filter(|&&a| a).count();
    let w = 1.0 / (1usize << children) as f64;
    let per_x = if act[0] { 2 } else { 1 };
    let cslab = nc[0] * nc[1];
    out.par_chunks_mut(cslab)
        .with_min_len(min_slabs(4 * cslab))
        .enumerate()
        .for_each(|(kc, os)| {
            os.fill(0.0);
            let ks = if act[2] {
                2 * kc..(2 * kc + 2).min(nf[2])
            } else {
                kc..kc + 1
            };
            for k in ks {
                for j in 0..nf[1] {
                    let start = nf[0] * (j + nf[1] * k);
                    let rf = &r[start..start + nf[0]];
                    let cj = coarse(j, act[1]);
                    let oc = &mut os[nc[0] * cj..nc[0] * (cj + 1)];
                    // The children of coarse cell i along x: 2i and 2i + 1 (one cell
                    // where x is flat).
                    for (o, children) in oc.iter_mut().zip(rf.chunks(per_x)) {
                        for &v in children {
                            *o += w * v;
                        }
                    }
                }
            }
        });
}

/// `x_fine += P x_coarse` (injection).
fn prolong_add(fine: &Stencil, coarse_level: &Stencil, xc: &[f64], x: &mut [f64]) {
    let nc = coarse_level.n;
    let act = halved(fine, coarse_level);
    let per_x = if act[0] { 2 } else { 1 };
    fine.par_rows(x, |j, k, _, row| {
        let start = nc[0] * (coarse(j, act[1]) + nc[1] * coarse(k, act[2]));
        let rc = &xc[start..start + nc[0]];
        for (children, &c) in row.chunks_mut(per_x).zip(rc) {
            for v in children {
                *v += c;
            }
        }
    });
}

//! The flux limiter of the algebraic scheme: Zalesak's (1979) flux-corrected transport
//! (J. Comput. Phys. 31:335, doi 10.1016/0021-9991(79)90051-2), iterated as OpenFOAM's
//! MULES does, in the volume-averaged form of equation (1).
//!
//! With the low-order (upwind) update `(εγ)^L = ε^nγ^n − Δt ∇·F^L` and
//! `γ^L = (εγ)^L/ε^{n+1}`, the local bounds `γ^min_c`, `γ^max_c` are the extremes of γ^n
//! and γ^L over the cell and its face neighbours, clipped to [0, 1]. Per cell, `P^±` is
//! the antidiffusive volume (per unit cell volume) that would enter (+) or leave (−),
//! `Q^+ = ε^{n+1}(γ^max − γ^L)`, `Q^− = ε^{n+1}(γ^L − γ^min)`, `R^± = min(1, Q^±/P^±)`;
//! a face flux `A` from cell `d` to cell `r` is scaled by `λ = min(R^+_r, R^−_d)`. Each
//! pass adds `λA` to the accepted flux, updates `(εγ)^L` and `γ^L`, and leaves `(1 − λ)A`
//! for the next pass (bounds fixed from the first pass), so the result stays within the
//! bounds after every pass and every update is a flux difference: `Σ εγV` changes only
//! by the boundary fluxes.

use sluice_mesh::{
    Axis, CellField, FaceLocation, Field, Grid, StaggeredVector, divergence, fill_ghosts,
    zero_gradient_bc,
};

use super::TransportInput;
use crate::FlowError;

/// Work fields of the limiter, allocated once per grid.
#[derive(Debug)]
pub struct Limiter {
    mass: CellField,
    low: CellField,
    div: CellField,
    gmin: CellField,
    gmax: CellField,
    rplus: CellField,
    rminus: CellField,
    accepted: StaggeredVector,
}

impl Limiter {
    /// Work fields for `grid`.
    pub fn new(grid: &Grid) -> Limiter {
        Limiter {
            mass: CellField::zeros(grid),
            low: CellField::zeros(grid),
            div: CellField::zeros(grid),
            gmin: CellField::zeros(grid),
            gmax: CellField::zeros(grid),
            rplus: CellField::zeros(grid),
            rminus: CellField::zeros(grid),
            accepted: StaggeredVector::zeros(grid),
        }
    }

    /// Advances `gamma` (ghosts filled) with the low-order face flux `low` plus the
    /// limited part of `anti` (consumed: it holds the rejected rest on return), in
    /// `passes` passes. Writes the total accepted liquid flux into `flux`.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &mut self,
        gamma: &mut CellField,
        input: &TransportInput<'_>,
        dt: f64,
        passes: usize,
        low: &StaggeredVector,
        anti: &mut StaggeredVector,
        flux: &mut StaggeredVector,
    ) -> Result<(), FlowError> {
        let b = input.boundaries;
        let t = input.time;
        let (e0, e1) = match input.void_fraction {
            Some(v) => (Some(v.old), Some(v.new)),
            None => (None, None),
        };
        flux.x.copy_from(&low.x)?;
        flux.y.copy_from(&low.y)?;
        flux.z.copy_from(&low.z)?;
        divergence(low, &mut self.div)?;
        {
            let (g, d) = (&*gamma, &self.div);
            self.mass.par_rows_mut(|j, k, m| {
                let n = m.len();
                let (g, d) = (g.line(0, j, k, n), d.line(0, j, k, n));
                let e = e0.map(|e| e.line(0, j, k, n));
                for (i, v) in m.iter_mut().enumerate() {
                    *v = e.map_or(1.0, |e| e[i]) * g[i] - dt * d[i];
                }
            });
        }
        self.update_low(e1, b, t)?;
        // Bounds from γ^n and the first γ^L.
        let grid = gamma.grid().clone();
        let active = Axis::ALL.map(|a| grid.is_active(a));
        {
            let (g, l) = (&*gamma, &self.low);
            let extreme = |j: isize, k: isize, out: &mut [f64], pick: fn(f64, f64) -> f64| {
                let n = out.len();
                let (g0, l0) = (g.line(0, j, k, n), l.line(0, j, k, n));
                for (i, v) in out.iter_mut().enumerate() {
                    *v = pick(g0[i], l0[i]);
                }
                for axis in Axis::ALL {
                    if !active[axis.index()] {
                        continue;
                    }
                    for s in [-1, 1] {
                        let gs = g.line_shifted(axis, s, j, k, n);
                        let ls = l.line_shifted(axis, s, j, k, n);
                        for (i, v) in out.iter_mut().enumerate() {
                            *v = pick(*v, pick(gs[i], ls[i]));
                        }
                    }
                }
            };
            self.gmax.par_rows_mut(|j, k, o| {
                extreme(j, k, o, f64::max);
                o.iter_mut().for_each(|v| *v = v.min(1.0));
            });
            self.gmin.par_rows_mut(|j, k, o| {
                extreme(j, k, o, f64::min);
                o.iter_mut().for_each(|v| *v = v.max(0.0));
            });
        }
        let h = grid.spacing();
        for _ in 0..passes {
            {
                let anti = &*anti;
                let (l, gmax, gmin) = (&self.low, &self.gmax, &self.gmin);
                // `out ← P`, the antidiffusive inflow (`into`) or outflow of each cell
                // of row (j, k), summed over the axes in order.
                let inflow = |j: isize, k: isize, out: &mut [f64], into: bool| {
                    let n = out.len();
                    out.fill(0.0);
                    let faces = [
                        active[0].then(|| (anti.x.line(0, j, k, n), anti.x.line(1, j, k, n))),
                        active[1].then(|| (anti.y.line(0, j, k, n), anti.y.line(0, j + 1, k, n))),
                        active[2].then(|| (anti.z.line(0, j, k, n), anti.z.line(0, j, k + 1, n))),
                    ];
                    for (a, f) in faces.iter().enumerate() {
                        let Some((lo, hi)) = f else { continue };
                        for (i, p) in out.iter_mut().enumerate() {
                            *p += if into {
                                dt * (lo[i].max(0.0) + (-hi[i]).max(0.0)) / h[a]
                            } else {
                                dt * ((-lo[i]).max(0.0) + hi[i].max(0.0)) / h[a]
                            };
                        }
                    }
                };
                // `out` holding `P` ← `R = min(1, max(Q, 0)/P)` (1 without flow), with
                // `Q` the room below the upper (`into`) or above the lower bound.
                let ratio = |j: isize, k: isize, out: &mut [f64], into: bool| {
                    let n = out.len();
                    let (l0, gx, gn) = (
                        l.line(0, j, k, n),
                        gmax.line(0, j, k, n),
                        gmin.line(0, j, k, n),
                    );
                    let e = e1.map(|e| e.line(0, j, k, n));
                    for (i, r) in out.iter_mut().enumerate() {
                        let room = if into { gx[i] - l0[i] } else { l0[i] - gn[i] };
                        let q = e.map_or(1.0, |e| e[i]) * room;
                        let p = *r;
                        *r = if p > 0.0 {
                            (q.max(0.0) / p).min(1.0)
                        } else {
                            1.0
                        };
                    }
                };
                self.rplus.par_rows_mut(|j, k, o| {
                    inflow(j, k, o, true);
                    ratio(j, k, o, true);
                });
                self.rminus.par_rows_mut(|j, k, o| {
                    inflow(j, k, o, false);
                    ratio(j, k, o, false);
                });
            }
            fill_ghosts(&mut self.rplus, b, t, zero_gradient_bc)?;
            fill_ghosts(&mut self.rminus, b, t, zero_gradient_bc)?;
            let (rp, rm) = (&self.rplus, &self.rminus);
            limit_axis(&mut anti.x, &mut self.accepted.x, rp, rm);
            limit_axis(&mut anti.y, &mut self.accepted.y, rp, rm);
            limit_axis(&mut anti.z, &mut self.accepted.z, rp, rm);
            add_to(flux, &self.accepted);
            divergence(&self.accepted, &mut self.div)?;
            let d = &self.div;
            self.mass.par_rows_mut(|j, k, m| {
                let d = d.line(0, j, k, m.len());
                for (i, v) in m.iter_mut().enumerate() {
                    *v -= dt * d[i];
                }
            });
            self.update_low(e1, b, t)?;
        }
        let l = &self.low;
        gamma.par_rows_mut(|j, k, g| g.copy_from_slice(l.line(0, j, k, g.len())));
        Ok(())
    }

    /// `γ^L = (εγ)^L / ε^{n+1}` with zero-gradient ghosts.
    fn update_low(
        &mut self,
        e1: Option<&CellField>,
        b: &sluice_mesh::Boundaries,
        t: f64,
    ) -> Result<(), FlowError> {
        let m = &self.mass;
        self.low.par_rows_mut(|j, k, l| {
            let n = l.len();
            let m = m.line(0, j, k, n);
            let e = e1.map(|e| e.line(0, j, k, n));
            for (i, v) in l.iter_mut().enumerate() {
                *v = m[i] / e.map_or(1.0, |e| e[i]);
            }
        });
        fill_ghosts(&mut self.low, b, t, zero_gradient_bc)?;
        Ok(())
    }
}

/// `accepted = λ A`, `A ← (1 − λ) A` on the faces of one axis, `λ = min(R^+_r, R^−_d)`
/// for the flux from cell `d` to cell `r` (the cells below and above each face).
fn limit_axis<L: FaceLocation>(
    anti: &mut Field<L>,
    accepted: &mut Field<L>,
    rp: &CellField,
    rm: &CellField,
) {
    let axis = L::AXIS;
    if !anti.grid().is_active(axis) {
        accepted.par_rows_mut(|_, _, o| o.fill(0.0));
        return;
    }
    {
        let an = &*anti;
        accepted.par_rows_mut(|j, k, o| {
            let n = o.len();
            let v = an.line(0, j, k, n);
            let (rp_hi, rm_hi) = (rp.line(0, j, k, n), rm.line(0, j, k, n));
            let (rp_lo, rm_lo) = (
                rp.line_shifted(axis, -1, j, k, n),
                rm.line_shifted(axis, -1, j, k, n),
            );
            for (i, out) in o.iter_mut().enumerate() {
                let lambda = if v[i] >= 0.0 {
                    rp_hi[i].min(rm_lo[i])
                } else {
                    rp_lo[i].min(rm_hi[i])
                };
                *out = lambda * v[i];
            }
        });
    }
    let acc = &*accepted;
    anti.par_rows_mut(|j, k, v| {
        let a = acc.line(0, j, k, v.len());
        for (i, x) in v.iter_mut().enumerate() {
            *x -= a[i];
        }
    });
}

/// `flux += inc` on the interior faces of every axis.
fn add_to(flux: &mut StaggeredVector, inc: &StaggeredVector) {
    add_axis(&mut flux.x, &inc.x);
    add_axis(&mut flux.y, &inc.y);
    add_axis(&mut flux.z, &inc.z);
}

fn add_axis<L: FaceLocation>(flux: &mut Field<L>, inc: &Field<L>) {
    flux.par_rows_mut(|j, k, f| {
        let d = inc.line(0, j, k, f.len());
        for (i, v) in f.iter_mut().enumerate() {
            *v += d[i];
        }
    });
}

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
    Axis, Bc, CellField, Grid, PatchKind, Side, StaggeredVector, divergence, fill_ghosts,
};

use super::TransportInput;
use crate::FlowError;
use crate::momentum::{View, shift};

/// Zero-gradient ghost rule (periodic sides copy).
pub(crate) fn neumann(_: &PatchKind, _: Side, _: f64) -> Bc {
    Bc::Neumann(0.0)
}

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
        let eps = |f: Option<&CellField>, c: [isize; 3]| f.map_or(1.0, |e| e.get(c[0], c[1], c[2]));
        flux.x.copy_from(&low.x)?;
        flux.y.copy_from(&low.y)?;
        flux.z.copy_from(&low.z)?;
        divergence(low, &mut self.div)?;
        {
            let (g, d) = (&*gamma, &self.div);
            self.mass.par_set_interior(|c| {
                eps(e0, c) * g.get(c[0], c[1], c[2]) - dt * d.get(c[0], c[1], c[2])
            });
        }
        self.update_low(e1, b, t)?;
        // Bounds from γ^n and the first γ^L.
        let grid = gamma.grid().clone();
        let active = Axis::ALL.map(|a| grid.is_active(a));
        {
            let (g, l) = (View::new(gamma), View::new(&self.low));
            let extreme = |c: [isize; 3], pick: fn(f64, f64) -> f64| {
                let mut m = pick(g.at(c), l.at(c));
                for (a, &on) in active.iter().enumerate() {
                    if on {
                        for s in [-1, 1] {
                            let nb = shift(c, a, s);
                            m = pick(m, pick(g.at(nb), l.at(nb)));
                        }
                    }
                }
                m
            };
            self.gmax
                .par_set_interior(|c| extreme(c, f64::max).min(1.0));
            self.gmin
                .par_set_interior(|c| extreme(c, f64::min).max(0.0));
        }
        let h = grid.spacing();
        for _ in 0..passes {
            {
                let av = [View::new(&anti.x), View::new(&anti.y), View::new(&anti.z)];
                let (l, gmax, gmin) = (&self.low, &self.gmax, &self.gmin);
                // The antidiffusive inflow (`into`) or outflow of cell `c`.
                let sum = |c: [isize; 3], into: bool| {
                    let mut p = 0.0;
                    for a in 0..3 {
                        if !active[a] {
                            continue;
                        }
                        let lo = av[a].at(c);
                        let hi = av[a].at(shift(c, a, 1));
                        p += if into {
                            dt * (lo.max(0.0) + (-hi).max(0.0)) / h[a]
                        } else {
                            dt * ((-lo).max(0.0) + hi.max(0.0)) / h[a]
                        };
                    }
                    p
                };
                let ratio = |q: f64, p: f64| {
                    if p > 0.0 {
                        (q.max(0.0) / p).min(1.0)
                    } else {
                        1.0
                    }
                };
                self.rplus.par_set_interior(|c| {
                    let q = eps(e1, c) * (gmax.get(c[0], c[1], c[2]) - l.get(c[0], c[1], c[2]));
                    ratio(q, sum(c, true))
                });
                self.rminus.par_set_interior(|c| {
                    let q = eps(e1, c) * (l.get(c[0], c[1], c[2]) - gmin.get(c[0], c[1], c[2]));
                    ratio(q, sum(c, false))
                });
            }
            fill_ghosts(&mut self.rplus, b, t, neumann)?;
            fill_ghosts(&mut self.rminus, b, t, neumann)?;
            let (rp, rm) = (View::new(&self.rplus), View::new(&self.rminus));
            limit_axis(&mut anti.x, &mut self.accepted.x, rp, rm);
            limit_axis(&mut anti.y, &mut self.accepted.y, rp, rm);
            limit_axis(&mut anti.z, &mut self.accepted.z, rp, rm);
            add_to(flux, &self.accepted);
            divergence(&self.accepted, &mut self.div)?;
            let d = &self.div;
            self.mass
                .par_for_each_interior_mut(|[i, j, k], m| *m -= dt * d.get(i, j, k));
            self.update_low(e1, b, t)?;
        }
        let l = &self.low;
        gamma.par_set_interior(|[i, j, k]| l.get(i, j, k));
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
        self.low
            .par_set_interior(|[i, j, k]| m.get(i, j, k) / e1.map_or(1.0, |e| e.get(i, j, k)));
        fill_ghosts(&mut self.low, b, t, neumann)?;
        Ok(())
    }
}

/// `accepted = λ A`, `A ← (1 − λ) A` on the faces of one axis.
fn limit_axis<L: sluice_mesh::FaceLocation>(
    anti: &mut sluice_mesh::Field<L>,
    accepted: &mut sluice_mesh::Field<L>,
    rp: View<'_>,
    rm: View<'_>,
) {
    let a = L::AXIS.index();
    if !anti.grid().is_active(L::AXIS) {
        accepted.par_set_interior(|_| 0.0);
        return;
    }
    {
        let an = &*anti;
        accepted.par_set_interior(|f| {
            let v = an.get(f[0], f[1], f[2]);
            let lo = shift(f, a, -1);
            let lambda = if v >= 0.0 {
                rp.at(f).min(rm.at(lo))
            } else {
                rp.at(lo).min(rm.at(f))
            };
            lambda * v
        });
    }
    let acc = &*accepted;
    anti.par_for_each_interior_mut(|[i, j, k], v| *v -= acc.get(i, j, k));
}

fn add_to(flux: &mut StaggeredVector, inc: &StaggeredVector) {
    flux.x
        .par_for_each_interior_mut(|[i, j, k], v| *v += inc.x.get(i, j, k));
    flux.y
        .par_for_each_interior_mut(|[i, j, k], v| *v += inc.y.get(i, j, k));
    flux.z
        .par_for_each_interior_mut(|[i, j, k], v| *v += inc.z.get(i, j, k));
}

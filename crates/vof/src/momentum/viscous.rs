//! The viscous term `∇·(μ(∇u + ∇uᵀ))` on the MAC control volumes (N m⁻³).
//!
//! For component `a` on its faces: `Σ_b ∂_b τ_ab` with `τ_aa = 2μ ∂_a u_a` at cell
//! centres (μ of the cell) and `τ_ab = μ_e (∂_b u_a + ∂_a u_b)` at the cell edges, μ_e the
//! mean of the four cells around the edge. Second order on a uniform grid; the full
//! tensor (not `μ∇²u`) so that a variable viscosity and the interface of a two-phase flow
//! get the right stress. Explicit in time: stable for
//! `Δt ≤ ρ / (2μ Σ_a h_a⁻²)` times a safety factor ([`crate::timestep`]).

use sluice_mesh::{Axis, CellField, FaceLocation, FaceVelocity, Field};

use super::{View, shift};

/// Writes the viscous force per unit volume for every component of `u` into `out`
/// (every face sample; flat components zero). `mu` is the cell viscosity with ghosts
/// filled.
pub fn viscous(u: &FaceVelocity, mu: &CellField, out: &mut FaceVelocity) {
    viscous_axis(u, mu, &mut out.x);
    viscous_axis(u, mu, &mut out.y);
    viscous_axis(u, mu, &mut out.z);
}

fn viscous_axis<L: FaceLocation>(u: &FaceVelocity, mu: &CellField, out: &mut Field<L>) {
    let grid = u.grid().clone();
    let a = L::AXIS.index();
    if !grid.is_active(L::AXIS) {
        out.par_set_interior(|_| 0.0);
        return;
    }
    let comps = [View::new(&u.x), View::new(&u.y), View::new(&u.z)];
    let m = View::new(mu);
    let ua = comps[a];
    let h = grid.spacing();
    let active = Axis::ALL.map(|b| grid.is_active(b));
    out.par_set_interior(|f| {
        let mut total = 0.0;
        for b in 0..3 {
            if !active[b] {
                continue;
            }
            if b == a {
                let tau = |c: [isize; 3]| 2.0 * m.at(c) * (ua.at(shift(c, a, 1)) - ua.at(c)) / h[a];
                total += (tau(f) - tau(shift(f, a, -1))) / h[a];
            } else {
                let ub = comps[b];
                // Edge at b-face index f_b + lo (lo = 0: low edge, 1: high edge).
                let tau = |lo: isize| {
                    let e = shift(f, b, lo);
                    let below = shift(e, b, -1);
                    let mu_e = 0.25
                        * (m.at(e)
                            + m.at(below)
                            + m.at(shift(e, a, -1))
                            + m.at(shift(below, a, -1)));
                    let dua = (ua.at(e) - ua.at(below)) / h[b];
                    let dub = (ub.at(e) - ub.at(shift(e, a, -1))) / h[a];
                    mu_e * (dua + dub)
                };
                total += (tau(1) - tau(0)) / h[b];
            }
        }
        total
    });
}

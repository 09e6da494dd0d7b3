//! The viscous term `∇·(μ(∇u + ∇uᵀ))` on the MAC control volumes (N m⁻³).
//!
//! For component `a` on its faces: `Σ_b ∂_b τ_ab` with `τ_aa = 2μ ∂_a u_a` at cell
//! centres (μ of the cell) and `τ_ab = μ_e (∂_b u_a + ∂_a u_b)` at the cell edges, μ_e the
//! mean of the four cells around the edge. Second order on a uniform grid; the full
//! tensor (not `μ∇²u`) so that a variable viscosity and the interface of a two-phase flow
//! get the right stress. Explicit in time: stable for
//! `Δt ≤ ρ / (2μ Σ_a h_a⁻²)` times a safety factor ([`crate::timestep`]).

use sluice_mesh::{Axis, CellField, FaceLocation, FaceVelocity, Field};

use super::View;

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
    // Storage positions: every sample is at a fixed stride from the face's position in
    // its own field (`u_a`, `u_b`, μ).
    out.par_set_interior(|f| {
        let pa = ua.index(f);
        let pm = m.index(f);
        let mut total = 0.0;
        for b in 0..3 {
            if !active[b] {
                continue;
            }
            if b == a {
                let (su, sm) = (ua.stride(a), m.stride(a));
                let tau = |lo: isize| {
                    let (pu, pc) = (pa + lo * su, pm + lo * sm);
                    2.0 * m.get(pc) * (ua.get(pu + su) - ua.get(pu)) / h[a]
                };
                total += (tau(0) - tau(-1)) / h[a];
            } else {
                let ub = comps[b];
                let pb = ub.index(f);
                let (sub, sua) = (ua.stride(b), ub.stride(a));
                let (smb, sma) = (m.stride(b), m.stride(a));
                let sbb = ub.stride(b);
                // Edge at b-face index f_b + lo (lo = 0: low edge, 1: high edge).
                let tau = |lo: isize| {
                    let e = pm + lo * smb;
                    let below = e - smb;
                    let mu_e =
                        0.25 * (m.get(e) + m.get(below) + m.get(e - sma) + m.get(below - sma));
                    let eu = pa + lo * sub;
                    let dua = (ua.get(eu) - ua.get(eu - sub)) / h[b];
                    let eb = pb + lo * sbb;
                    let dub = (ub.get(eb) - ub.get(eb - sua)) / h[a];
                    mu_e * (dua + dub)
                };
                total += (tau(1) - tau(0)) / h[b];
            }
        }
        total
    });
}

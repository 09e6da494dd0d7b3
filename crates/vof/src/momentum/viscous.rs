//! The viscous term `∇·(μ(∇u + ∇uᵀ))` on the MAC control volumes (N m⁻³).
//!
//! For component `a` on its faces: `Σ_b ∂_b τ_ab` with `τ_aa = 2μ ∂_a u_a` at cell
//! centres (μ of the cell) and `τ_ab = μ_e (∂_b u_a + ∂_a u_b)` at the cell edges, μ_e the
//! mean of the four cells around the edge. Second order on a uniform grid; the full
//! tensor (not `μ∇²u`) so that a variable viscosity and the interface of a two-phase flow
//! get the right stress. Explicit in time: stable for
//! `Δt ≤ ρ / (2μ Σ_a h_a⁻²)` times a safety factor ([`crate::timestep`]).

use rayon::prelude::*;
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

/// The largest stiffness of the explicit viscous term over the velocity control volumes
/// (s⁻¹), from which [`crate::FlowModel::max_dt`] takes the viscous step limit.
///
/// The term is `M⁻¹K u`, `K` the symmetric matrix of the stencil of [`viscous`] (cell μ
/// for the normal stress, the four-cell edge means μ_e for the shear) and `M` the
/// diagonal of the face densities `rho`. Its eigenvalues are those of the symmetric
/// `M^{-1/2} K M^{-1/2}`, so by Gershgorin's theorem they lie within
/// `r_f = (K_ff + Σ_g |K_fg| √(ρ_f/ρ_g)) / ρ_f` of the origin for some control volume `f`,
/// and forward Euler is stable for `Δt ≤ 2 / max_f r_f`. With uniform μ and ρ on a cubic
/// grid this is the classical `Δt ≤ 1 / (4ν Σ_a h_a⁻²)`. Where a viscous liquid meets a
/// light gas the gas control volumes next to the interface bind: their edge viscosities
/// carry the liquid's μ while their density is the gas's, a stiff mode that a bound from
/// the cell-wise ν = μ/ρ misses (a glycerol column under air blew up at that bound). The
/// √(ρ_f/ρ_g) scaling keeps the heavy neighbours of such a control volume, which barely
/// move, from counting at full weight. A neighbour outside the domain (a ghost) counts
/// with the density of `f`. `scratch` receives 1/√ρ of every face sample.
pub fn viscous_rate(mu: &CellField, rho: &FaceVelocity, scratch: &mut FaceVelocity) -> f64 {
    // 1/√ρ of every sample, ghosts included (0 where a ghost holds no density).
    for (out, inp) in [
        (scratch.x.data_mut(), rho.x.data()),
        (scratch.y.data_mut(), rho.y.data()),
        (scratch.z.data_mut(), rho.z.data()),
    ] {
        out.par_iter_mut().zip(inp.par_iter()).for_each(|(o, &r)| {
            *o = if r > 0.0 && r.is_finite() {
                1.0 / r.sqrt()
            } else {
                0.0
            };
        });
    }
    let isr: &FaceVelocity = scratch;
    rate_axis(mu, isr, &rho.x)
        .max(rate_axis(mu, isr, &rho.y))
        .max(rate_axis(mu, isr, &rho.z))
}

fn rate_axis<L: FaceLocation>(mu: &CellField, isr: &FaceVelocity, rho: &Field<L>) -> f64 {
    let grid = rho.grid();
    let a = L::AXIS.index();
    if !grid.is_active(L::AXIS) {
        return 0.0;
    }
    let m = View::new(mu);
    let r = [View::new(&isr.x), View::new(&isr.y), View::new(&isr.z)];
    let h = grid.spacing();
    let active = Axis::ALL.map(|b| grid.is_active(b));
    rho.par_max(|f, rho_f| {
        let (pa, sra) = (r[a].index(f), r[a].stride(a));
        let sqrt_f = 1.0 / r[a].get(pa);
        // √(ρ_f/ρ_g) of the sample at storage position `p` of component `c`.
        let weight = |c: usize, p: isize| {
            let w = r[c].get(p);
            if w > 0.0 { sqrt_f * w } else { 1.0 }
        };
        let (pm, sma) = (m.index(f), m.stride(a));
        // Normal stress: 2μ/h_a² to the neighbours along a, through the two cells.
        let (mu_lo, mu_hi) = (m.get(pm - sma), m.get(pm));
        let na = 2.0 / (h[a] * h[a]);
        let mut diag = na * (mu_lo + mu_hi);
        let mut off = na * (mu_lo * weight(a, pa - sra) + mu_hi * weight(a, pa + sra));
        for b in 0..3 {
            if b == a || !active[b] {
                continue;
            }
            let smb = m.stride(b);
            let edge = |lo: isize| {
                let e = pm + lo * smb;
                let below = e - smb;
                0.25 * (m.get(e) + m.get(below) + m.get(e - sma) + m.get(below - sma))
            };
            let (e_lo, e_hi) = (edge(0), edge(1));
            let nb = 1.0 / (h[b] * h[b]);
            let srb = r[a].stride(b);
            // Shear of u_a along b: the neighbours of f across its two b-edges.
            diag += nb * (e_lo + e_hi);
            off += nb * (e_lo * weight(a, pa - srb) + e_hi * weight(a, pa + srb));
            // Cross coupling to u_b on the four b-faces around those edges.
            let (pb, sbb, sba) = (r[b].index(f), r[b].stride(b), r[b].stride(a));
            let nab = 1.0 / (h[a] * h[b]);
            for (lo, mu_e) in [(0, e_lo), (1, e_hi)] {
                let q = pb + lo * sbb;
                off += nab * mu_e * (weight(b, q) + weight(b, q - sba));
            }
        }
        (diag + off) / rho_f
    })
    .max(0.0)
}

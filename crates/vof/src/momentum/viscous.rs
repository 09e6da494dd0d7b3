//! The viscous term `∇·(μ(∇u + ∇uᵀ))` on the MAC control volumes (N m⁻³).
//!
//! For component `a` on its faces: `Σ_b ∂_b τ_ab` with `τ_aa = 2μ ∂_a u_a` at cell
//! centres (μ of the cell) and `τ_ab = μ_e (∂_b u_a + ∂_a u_b)` at the cell edges, μ_e the
//! mean of the four cells around the edge. Second order on a uniform grid; the full
//! tensor (not `μ∇²u`) so that a variable viscosity and the interface of a two-phase flow
//! get the right stress. Explicit in time: stable for
//! `Δt ≤ ρ / (2μ Σ_a h_a⁻²)` times a safety factor ([`crate::timestep`]).

use rayon::prelude::*;
use sluice_mesh::par::SERIAL_SAMPLES;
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

fn viscous_axis<'a, L: FaceLocation>(u: &'a FaceVelocity, mu: &'a CellField, out: &mut Field<L>) {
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
    // Every sample is at a fixed offset from the face in its own field (`u_a`, `u_b`,
    // μ): the kernel walks rows with a line per offset.
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let line = |v: View<'a>, d: [isize; 3]| v.line(d, j, k, n);
        o.fill(0.0);
        for b in 0..3 {
            if !active[b] {
                continue;
            }
            if b == a {
                // τ_aa = 2μ ∂_a u_a at the cells f − e_a (lo = −1) and f (lo = 0).
                let (u_m, u_0, u_p) = (
                    line(ua, offset(&[(a, -1)])),
                    line(ua, [0; 3]),
                    line(ua, offset(&[(a, 1)])),
                );
                let (m_m, m_0) = (line(m, offset(&[(a, -1)])), line(m, [0; 3]));
                for (i, v) in o.iter_mut().enumerate() {
                    let hi = 2.0 * m_0[i] * (u_p[i] - u_0[i]) / h[a];
                    let lo = 2.0 * m_m[i] * (u_0[i] - u_m[i]) / h[a];
                    *v += (hi - lo) / h[a];
                }
            } else {
                let ub = comps[b];
                // Edges at b-face index f_b (low) and f_b + 1 (high): μ_e the mean of
                // the four cells around the edge, τ_ab = μ_e (∂_b u_a + ∂_a u_b).
                let (m_m, m_0, m_p) = (
                    line(m, offset(&[(b, -1)])),
                    line(m, [0; 3]),
                    line(m, offset(&[(b, 1)])),
                );
                let (ma_m, ma_0, ma_p) = (
                    line(m, offset(&[(b, -1), (a, -1)])),
                    line(m, offset(&[(a, -1)])),
                    line(m, offset(&[(b, 1), (a, -1)])),
                );
                let (ua_m, ua_0, ua_p) = (
                    line(ua, offset(&[(b, -1)])),
                    line(ua, [0; 3]),
                    line(ua, offset(&[(b, 1)])),
                );
                let (ub_0, uba_0, ub_1, uba_1) = (
                    line(ub, [0; 3]),
                    line(ub, offset(&[(a, -1)])),
                    line(ub, offset(&[(b, 1)])),
                    line(ub, offset(&[(b, 1), (a, -1)])),
                );
                for (i, v) in o.iter_mut().enumerate() {
                    let mu_hi = 0.25 * (m_p[i] + m_0[i] + ma_p[i] + ma_0[i]);
                    let tau_hi = mu_hi * ((ua_p[i] - ua_0[i]) / h[b] + (ub_1[i] - uba_1[i]) / h[a]);
                    let mu_lo = 0.25 * (m_0[i] + m_m[i] + ma_0[i] + ma_m[i]);
                    let tau_lo = mu_lo * ((ua_0[i] - ua_m[i]) / h[b] + (ub_0[i] - uba_0[i]) / h[a]);
                    *v += (tau_hi - tau_lo) / h[b];
                }
            }
        }
    });
}

/// The sample offset `Σ s e_ax` over the `(axis, shift)` pairs `terms`.
fn offset(terms: &[(usize, isize)]) -> [isize; 3] {
    let mut d = [0; 3];
    for &(ax, s) in terms {
        d[ax] += s;
    }
    d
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
        out.par_iter_mut()
            .zip(inp.par_iter())
            .with_min_len(SERIAL_SAMPLES)
            .for_each(|(o, &r)| {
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
    rho.par_max_rows(|j, k, rho_f| {
        let n = rho_f.len();
        let ln = |c: usize, d: [isize; 3]| r[c].line(d, j, k, n);
        let lm = |d: [isize; 3]| m.line(d, j, k, n);
        let r_f = ln(a, [0; 3]);
        let (r_lo, r_hi) = (ln(a, offset(&[(a, -1)])), ln(a, offset(&[(a, 1)])));
        let (mu_lo, mu_hi) = (lm(offset(&[(a, -1)])), lm([0; 3]));
        let na = 2.0 / (h[a] * h[a]);
        // 1/√ρ_f, and √(ρ_f/ρ_g) of a sample holding 1/√ρ_g (1 where it holds none).
        let weight = |i: usize, w: f64| if w > 0.0 { (1.0 / r_f[i]) * w } else { 1.0 };
        // Normal stress: 2μ/h_a² to the neighbours along a, through the two cells.
        let mut diag: Vec<f64> = (0..n).map(|i| na * (mu_lo[i] + mu_hi[i])).collect();
        let mut offd: Vec<f64> = (0..n)
            .map(|i| na * (mu_lo[i] * weight(i, r_lo[i]) + mu_hi[i] * weight(i, r_hi[i])))
            .collect();
        for b in (0..3).filter(|&b| b != a && active[b]) {
            // The four cells around each of the two b-edges (low at s = −1, 0; high at
            // s = 0, 1), u_a's neighbours across them and the four b-faces around them.
            let (c_m, c_0, c_p) = (lm(offset(&[(b, -1)])), lm([0; 3]), lm(offset(&[(b, 1)])));
            let (ca_m, ca_0, ca_p) = (
                lm(offset(&[(b, -1), (a, -1)])),
                lm(offset(&[(a, -1)])),
                lm(offset(&[(b, 1), (a, -1)])),
            );
            let (ra_lo, ra_hi) = (ln(a, offset(&[(b, -1)])), ln(a, offset(&[(b, 1)])));
            let (fb_0, fba_0, fb_1, fba_1) = (
                ln(b, [0; 3]),
                ln(b, offset(&[(a, -1)])),
                ln(b, offset(&[(b, 1)])),
                ln(b, offset(&[(b, 1), (a, -1)])),
            );
            let nb = 1.0 / (h[b] * h[b]);
            let nab = 1.0 / (h[a] * h[b]);
            for (i, (d, o)) in diag.iter_mut().zip(offd.iter_mut()).enumerate() {
                let e_lo = 0.25 * (c_0[i] + c_m[i] + ca_0[i] + ca_m[i]);
                let e_hi = 0.25 * (c_p[i] + c_0[i] + ca_p[i] + ca_0[i]);
                // Shear of u_a along b: the neighbours of f across its two b-edges.
                *d += nb * (e_lo + e_hi);
                *o += nb * (e_lo * weight(i, ra_lo[i]) + e_hi * weight(i, ra_hi[i]));
                // Cross coupling to u_b on the four b-faces around those edges.
                *o += nab * e_lo * (weight(i, fb_0[i]) + weight(i, fba_0[i]));
                *o += nab * e_hi * (weight(i, fb_1[i]) + weight(i, fba_1[i]));
            }
        }
        let mut best = f64::NEG_INFINITY;
        for i in 0..n {
            best = best.max((diag[i] + offd[i]) / rho_f[i]);
        }
        best
    })
    .max(0.0)
}

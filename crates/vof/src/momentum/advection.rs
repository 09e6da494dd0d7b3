//! Conservative advection `∇·(ε u u_a)` of each MAC velocity component (m s⁻²).
//!
//! On the control volume of an `a`-face the flux through its face normal to `b` is
//! `U_b q` with the transport velocity `U_b` the mean of the two nearest `b`-components
//! (times ε interpolated there) and `q` the transported `u_a` reconstructed from the
//! upwind side: van Leer's limiter (van Leer 1974, J. Comput. Phys. 14:361, doi
//! 10.1016/0021-9991(74)90019-9) gives `q = q_u + c d/(c + d)` with `c = q_u − q_uu`,
//! `d = q_d − q_u` when `c d > 0` and `q = q_u` otherwise — bounded (TVD), second order
//! away from extrema. The term is the difference of these fluxes over the control volume:
//! momentum is conserved to round-off by construction (each flux leaves one volume and
//! enters its neighbour).

use sluice_mesh::{Axis, CellField, FaceLocation, FaceVelocity, Field};

use super::{View, shift};

/// The reconstruction of the transported velocity on control-volume faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AdvectionScheme {
    /// First-order upwind (monotone, diffusive).
    Upwind,
    /// Van Leer's TVD limiter (second order where smooth).
    #[default]
    VanLeer,
}

impl AdvectionScheme {
    /// The face value from far-upwind, upwind and downwind samples.
    #[inline]
    pub fn reconstruct(self, q_uu: f64, q_u: f64, q_d: f64) -> f64 {
        match self {
            AdvectionScheme::Upwind => q_u,
            AdvectionScheme::VanLeer => {
                let c = q_u - q_uu;
                let d = q_d - q_u;
                if c * d > 0.0 {
                    q_u + c * d / (c + d)
                } else {
                    q_u
                }
            }
        }
    }

    /// The upwinded flux `U q` between samples `q[0..4]` (the face lies between `q[1]`
    /// and `q[2]`).
    #[inline]
    fn flux(self, u: f64, q: [f64; 4]) -> f64 {
        if u >= 0.0 {
            u * self.reconstruct(q[0], q[1], q[2])
        } else {
            u * self.reconstruct(q[3], q[2], q[1])
        }
    }
}

/// Writes `∇·(ε u u_a)` for every component of `u` into `out` (every face sample;
/// flat components are zero). `eps` is the cell fluid fraction with ghosts filled
/// (`None`: ε = 1).
pub fn advection(
    u: &FaceVelocity,
    eps: Option<&CellField>,
    scheme: AdvectionScheme,
    out: &mut FaceVelocity,
) {
    advection_axis(u, eps, scheme, &mut out.x);
    advection_axis(u, eps, scheme, &mut out.y);
    advection_axis(u, eps, scheme, &mut out.z);
}

fn advection_axis<L: FaceLocation>(
    u: &FaceVelocity,
    eps: Option<&CellField>,
    scheme: AdvectionScheme,
    out: &mut Field<L>,
) {
    let grid = u.grid().clone();
    let a = L::AXIS.index();
    if !grid.is_active(L::AXIS) {
        out.par_set_interior(|_| 0.0);
        return;
    }
    let comps = [View::new(&u.x), View::new(&u.y), View::new(&u.z)];
    let e = eps.map(View::new);
    let ua = comps[a];
    let h = grid.spacing();
    let active = Axis::ALL.map(|b| grid.is_active(b));
    out.par_set_interior(|f| {
        let mut total = 0.0;
        for b in 0..3 {
            if !active[b] {
                continue;
            }
            let flux_at = |lo: isize| -> f64 {
                // Control-volume face between u_a samples at offsets lo and lo + 1
                // along b from f.
                if b == a {
                    // At the cell centre f + lo along a (faces f+lo, f+lo+1).
                    let c = shift(f, a, lo);
                    let mut ut = 0.5 * (ua.at(c) + ua.at(shift(c, a, 1)));
                    if let Some(e) = e {
                        ut *= e.at(c);
                    }
                    let q = [-1, 0, 1, 2].map(|m| ua.at(shift(c, a, m)));
                    scheme.flux(ut, q)
                } else {
                    // At the edge: b-face index f_b + lo + 1, between cells f−e_a and f.
                    let fb = shift(f, b, lo + 1);
                    let ub = comps[b];
                    let mut ut = 0.5 * (ub.at(fb) + ub.at(shift(fb, a, -1)));
                    if let Some(e) = e {
                        let c = shift(f, b, lo);
                        let c2 = shift(c, b, 1);
                        ut *= 0.25
                            * (e.at(c) + e.at(c2) + e.at(shift(c, a, -1)) + e.at(shift(c2, a, -1)));
                    }
                    let q = [-1, 0, 1, 2].map(|m| ua.at(shift(f, b, lo + m)));
                    scheme.flux(ut, q)
                }
            };
            total += (flux_at(0) - flux_at(-1)) / h[b];
        }
        total
    });
}

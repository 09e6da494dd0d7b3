//! One direction-split sweep of Weymouth & Yue (2010), "Conservative volume-of-fluid
//! method for free-surface simulations on Cartesian grids", J. Comput. Phys.
//! 229:2853–2865, doi 10.1016/j.jcp.2009.12.018, eq. (13), in the volume-averaged form
//! of equation (1) (liquid volume per cell volume `m = εγ`).
//!
//! Along the sweep axis `a` (spacing `h`), on each face the liquid volume flux per unit
//! area and time is `F = φ Γ`, `φ` the fluid-volume flux, `Γ` the liquid fraction of
//! the slab of the donor (upwind) cell that the fluid crossing the face in `Δt` came
//! from: the fluid volume `|φ|Δt` per unit area fills a slab of width
//! `w = |φ|Δt/(ε_d h)` (cell units) of a donor whose fluid fraction is `ε_d`, next to the
//! face; `Γ` is the PLIC volume of that slab ([`super::plane::slab_volume`]). Then
//!
//! `m^{(s)} = m^{(s−1)} + Δt/h (F_lo − F_hi) + c [Δt/h (φ_hi − φ_lo) + ε^{(s)} − ε^{(s−1)}]`,
//!
//! `γ^{(s)} = m^{(s)}/ε^{(s)}`, with `c = 1` where `γⁿ > ½` and 0 elsewhere (WY eq. (13):
//! their `c_{ijk}`, fixed over the step). The bracket is the fluid-volume mismatch of
//! the sweep (the split divergence of WY's incompressible case, here with the change of
//! ε over the sweep); filled with the phase `c`, it keeps `γ^{(s)}` bounded. Over the
//! sweeps it telescopes to `c [Δt ∇·φ + ε^{end} − εⁿ]`, which is zero cell by cell for
//! `ε^{end} = εⁿ − Δt ∇·φ` (see the scheme's docs), so the step is `m^{n+1} = mⁿ − Δt ∇·F`:
//! conservative to round-off, and the face fluxes are the ones the momentum sees.
//!
//! Boundary faces (not periodic): outflow takes the donor slab as inside; inflow
//! carries the patch's γ ([`super::super::boundary_liquid_fraction`]). On a periodic
//! axis the donor of face 0 is the ghost copy of the last cell, and face `n` (the same
//! face) carries the flux of face 0.

use sluice_mesh::{Boundaries, CellField, FaceLocation, Field, Side};

use super::normal::{Block, NormalMethod, normal};
use super::plane::{plane_alpha, slab_volume};
use crate::interface::boundary_liquid_fraction;
use crate::momentum::{View, shift};

/// What one sweep reads.
pub(crate) struct Sweep<'a> {
    /// γ at the start of the sweep, ghosts filled.
    pub gamma: View<'a>,
    /// ε at the start of the sweep, ghosts filled.
    pub eps: View<'a>,
    /// The boundaries.
    pub boundaries: &'a Boundaries,
    /// The normal estimate.
    pub method: NormalMethod,
    /// The time step (s).
    pub dt: f64,
    /// The active axes of the grid.
    pub active: [bool; 3],
}

impl Sweep<'_> {
    /// Liquid fraction of the slab of width `w` (cell units, clamped to 1) of cell
    /// `donor` next to its high (`high`) or low face normal to `a`.
    fn slab(&self, donor: [isize; 3], a: usize, high: bool, w: f64) -> f64 {
        let g = self.gamma.at(donor);
        // Empty and full cells (and round-off beyond) carry their own γ; so does a
        // cell whose block gives no normal (an isolated drop of one cell).
        if g <= 0.0 || g >= 1.0 {
            return g;
        }
        let block = Block::gather(self.active, |o| {
            self.gamma
                .at([donor[0] + o[0], donor[1] + o[1], donor[2] + o[2]])
        });
        let m = normal(&block, self.method);
        let Some(alpha) = plane_alpha(m, g) else {
            return g;
        };
        let w = w.min(1.0);
        let lo = if high { 1.0 - w } else { 0.0 };
        slab_volume(m, alpha, a, lo, w)
    }

    /// The liquid flux `F = φΓ` on every face of `L::AXIS` into `out`.
    pub(crate) fn fluxes<L: FaceLocation>(&self, phi: &Field<L>, out: &mut Field<L>) {
        let axis = L::AXIS;
        let a = axis.index();
        let grid = phi.grid().clone();
        let n = grid.n(axis) as isize;
        let h = grid.h(axis);
        let periodic = self.boundaries.is_periodic_axis(axis);
        let [ub, vb] = axis.others();
        let width = |p: f64, donor: [isize; 3]| p.abs() * self.dt / (self.eps.at(donor) * h);
        out.par_set_interior(|f| {
            let s = f[a];
            if !periodic && (s == 0 || s == n) {
                let side = Side::new(axis, s == n);
                let t = [f[ub.index()] as usize, f[vb.index()] as usize];
                let inside = if s == n { shift(f, a, -1) } else { f };
                let p = phi.get(f[0], f[1], f[2]);
                if p * side.outward_sign() > 0.0 {
                    return p * self.slab(inside, a, s == n, width(p, inside));
                }
                let kind = self.boundaries.kind_at(side, t);
                return p * boundary_liquid_fraction(kind, self.gamma.at(inside));
            }
            // Periodic: face n is face 0.
            let f = if s == n { shift(f, a, -n) } else { f };
            let p = phi.get(f[0], f[1], f[2]);
            if p == 0.0 {
                return 0.0;
            }
            let high = p > 0.0;
            let donor = if high { shift(f, a, -1) } else { f };
            p * self.slab(donor, a, high, width(p, donor))
        });
    }
}

/// The update of one sweep along `L::AXIS`: `mass` (interior) gains the flux
/// difference of `flux` and the dilatation `c[Δt/h (φ_hi − φ_lo) + ε_new − ε_old]`.
pub(crate) fn update<L: FaceLocation>(
    mass: &mut CellField,
    flux: &Field<L>,
    phi: &Field<L>,
    indicator: &CellField,
    eps_old: &CellField,
    eps_new: &CellField,
    dt: f64,
) {
    let a = L::AXIS.index();
    let k = dt / phi.grid().h(L::AXIS);
    let (fv, pv) = (View::new(flux), View::new(phi));
    mass.par_for_each_interior_mut(|c, v| {
        let hi = shift(c, a, 1);
        let [i, j, l] = c;
        let dilatation = k * (pv.at(hi) - pv.at(c)) + eps_new.get(i, j, l) - eps_old.get(i, j, l);
        *v += k * (fv.at(c) - fv.at(hi)) + indicator.get(i, j, l) * dilatation;
    });
}

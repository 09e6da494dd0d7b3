//! Momentum advection consistent with the interface transport (Rudman 1998, Int. J.
//! Numer. Meth. Fluids 28:357; Fuster & Popinet 2018, J. Comput. Phys. 374:752; on the MAC
//! grid as in Nangia et al. 2019): the momentum `M u_a` of the control volume of each
//! `a`-face is advected by the *mass* flux `m = ρ_g φ + (ρ_l − ρ_g) F_γ` that the VOF step
//! used (kg m⁻² s⁻¹, `F_γ` the liquid volume flux), not by `ρ_f` times the velocity.
//!
//! On the control volume of face `f` (half of each neighbouring cell) the mass fluxes
//! through its faces are the means of the two nearest cell-face mass fluxes, so that its
//! mass obeys `M* = M^n − Δt ∇·m_cv` ([`control_volume_mass_change`]) and `M*` equals the
//! mean of the two cells' new mass `(ρε)^{n+1}` exactly when the cell fluxes are
//! consistent. The momentum flux through the same faces is `m_cv u_a` with `u_a`
//! reconstructed upwind of `m_cv` ([`AdvectionScheme`], van Leer by default)
//! ([`mass_flux_advection`]). A uniform velocity then stays uniform across a density
//! jump of 1000 (`M* u = M^n u − Δt u ∇·m_cv`), which is what keeps the interface of a
//! dam break from blowing up. Both read ghosts of `u` and `m` (fill them first).

use sluice_mesh::{Axis, FaceLocation, FaceVelocity, Field, StaggeredVector};

use super::{AdvectionScheme, View};

/// Writes `∇·(m_cv u_a)` (kg m⁻² s⁻²) for every component into `out`.
pub fn mass_flux_advection(
    u: &FaceVelocity,
    mass_flux: &StaggeredVector,
    scheme: AdvectionScheme,
    out: &mut FaceVelocity,
) {
    cv_axis(Some((u, scheme)), mass_flux, &mut out.x);
    cv_axis(Some((u, scheme)), mass_flux, &mut out.y);
    cv_axis(Some((u, scheme)), mass_flux, &mut out.z);
}

/// Writes `∇·m_cv` (kg m⁻³ s⁻¹) on the control volume of every face into `out`.
pub fn control_volume_mass_change(mass_flux: &StaggeredVector, out: &mut StaggeredVector) {
    cv_axis(None, mass_flux, &mut out.x);
    cv_axis(None, mass_flux, &mut out.y);
    cv_axis(None, mass_flux, &mut out.z);
}

/// The control-volume divergence of `m_cv q`, `q = u_a` reconstructed with the scheme
/// (`Some`) or 1 (`None`).
fn cv_axis<'a, L: FaceLocation>(
    carry: Option<(&'a FaceVelocity, AdvectionScheme)>,
    m: &'a StaggeredVector,
    out: &mut Field<L>,
) {
    let grid = m.grid().clone();
    let a = L::AXIS.index();
    if !grid.is_active(L::AXIS) {
        out.par_set_interior(|_| 0.0);
        return;
    }
    let mass = [View::new(&m.x), View::new(&m.y), View::new(&m.z)];
    // Without a velocity the carried quantity is 1: read the mass flux as a stand-in
    // field (its values are not used).
    let (ua, scheme) = match carry {
        Some((u, s)) => (
            [View::new(&u.x), View::new(&u.y), View::new(&u.z)][a],
            Some(s),
        ),
        None => (mass[a], None),
    };
    let h = grid.spacing();
    let active = Axis::ALL.map(|b| grid.is_active(b));
    let carried = |mt: f64, q: [f64; 4]| match scheme {
        None => mt,
        Some(s) => {
            if mt >= 0.0 {
                mt * s.reconstruct(q[0], q[1], q[2])
            } else {
                mt * s.reconstruct(q[3], q[2], q[1])
            }
        }
    };
    // Each flux reads two mass-flux samples and four samples of `u_a` along `b`, at
    // fixed offsets from the face: the kernel walks rows with a line per offset.
    let unit = |ax: usize, s: isize| {
        let mut d = [0; 3];
        d[ax] = s;
        d
    };
    let minus_a = |mut d: [isize; 3]| {
        d[a] -= 1;
        d
    };
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        o.fill(0.0);
        for b in 0..3 {
            if !active[b] {
                continue;
            }
            let mb = mass[b];
            let line = |v: View<'a>, d: [isize; 3]| v.line(d, j, k, n);
            // u_a at offsets −2 … 2 along b.
            let q = [-2, -1, 0, 1, 2].map(|s| line(ua, unit(b, s)));
            // The mass fluxes through the control volume's low (lo = −1) and high
            // (lo = 0) faces normal to b, each the mean of two samples.
            let m = if b == a {
                // Cell centres f − e_a and f: between a-faces f + lo and f + lo + 1.
                let (m0, m1, m2) = (
                    line(mb, unit(b, -1)),
                    line(mb, [0; 3]),
                    line(mb, unit(b, 1)),
                );
                [[m0, m1], [m1, m2]]
            } else {
                // Edges at b-face index f_b + lo + 1, between cells f − e_a and f.
                [
                    [line(mb, [0; 3]), line(mb, minus_a([0; 3]))],
                    [line(mb, unit(b, 1)), line(mb, minus_a(unit(b, 1)))],
                ]
            };
            let hb = h[b];
            for (i, v) in o.iter_mut().enumerate() {
                let low = carried(
                    0.5 * (m[0][0][i] + m[0][1][i]),
                    [q[0][i], q[1][i], q[2][i], q[3][i]],
                );
                let high = carried(
                    0.5 * (m[1][0][i] + m[1][1][i]),
                    [q[1][i], q[2][i], q[3][i], q[4][i]],
                );
                *v += (high - low) / hb;
            }
        }
    });
}

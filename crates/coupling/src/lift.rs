//! The shear-induced lift force on a sphere: Saffman (1965) with the finite-Reynolds-number
//! correction of Mei (1992), and the vorticity of the fluid it needs.
//!
//! A sphere moving with the slip `u_r = u − v` (fluid velocity minus particle velocity)
//! through a flow of vorticity `ω = ∇ × u` feels
//!
//! `F_L = 1.615 d² √(ρ μ / |ω|) f(Re_p, β) (u_r × ω)`,
//!
//! Saffman's small-Reynolds-number result (P.G. Saffman, "The lift on a small sphere in a
//! slow shear flow", J. Fluid Mech. 22 (1965) 385–400; the coefficient 1.615 = 6.46/4 with
//! the corrigendum of J. Fluid Mech. 31 (1968) 624) times Mei's fit to numerical solutions
//! (R. Mei, "An approximate expression for the shear lift force on a spherical particle at
//! finite Reynolds number", Int. J. Multiphase Flow 18 (1992) 145–147):
//!
//! - `f = (1 − 0.3314 √β) e^{−Re_p/10} + 0.3314 √β` for `Re_p ≤ 40`,
//! - `f = 0.0524 √(β Re_p)` for `Re_p > 40`,
//!
//! with `Re_p = ρ |u_r| d / μ`, the shear Reynolds number `Re_s = ρ |ω| d² / μ` and
//! `β = Re_s / (2 Re_p)` (Mei writes it for `0.005 < β < 0.4`; outside that range it is
//! an extrapolation). A particle that lags the fluid in a shear flow is pushed towards the
//! faster fluid. Written as `F_L = V_p ρ C_L (u_r × ω)` with
//! `C_L = 3·6.46 f / (2π √Re_s)` it is the form of OpenFOAM's `SaffmanMeiLiftForce`.

use sluice_mesh::{CellField, Grid, Real, Vec3};

/// Saffman's coefficient 6.46/4 (Saffman 1965, with his 1968 corrigendum).
const SAFFMAN: Real = 1.615;

/// The Saffman–Mei lift force (N) on a sphere of diameter `d` (m) with slip `slip`
/// (`u − v`, m/s) in fluid of density `rho` (kg/m³) and viscosity `mu` (Pa s) whose
/// vorticity at the sphere is `vorticity` (1/s). Zero where either the slip or the
/// vorticity vanishes (the limit of the formula: `|F| ∝ |u_r| √|ω|`).
pub fn saffman_mei_lift(slip: Vec3, vorticity: Vec3, d: Real, rho: Real, mu: Real) -> Vec3 {
    let w = vorticity.norm();
    let ur = slip.norm();
    if w == 0.0 || ur == 0.0 {
        return Vec3::zeros();
    }
    let re_p = rho * ur * d / mu;
    let re_s = rho * w * d * d / mu;
    SAFFMAN * d * d * (rho * mu / w).sqrt() * mei_factor(re_p, re_s) * slip.cross(&vorticity)
}

/// Mei's (1992) ratio `f` of the lift at particle Reynolds number `re_p` and shear
/// Reynolds number `re_s` to Saffman's (module docs); 1 in the limit `Re_p → 0` at a
/// fixed `β → 0`.
pub fn mei_factor(re_p: Real, re_s: Real) -> Real {
    let beta = 0.5 * re_s / re_p;
    if re_p <= 40.0 {
        let a = 0.3314 * beta.sqrt();
        (1.0 - a) * (-0.1 * re_p).exp() + a
    } else {
        0.0524 * (beta * re_p).sqrt()
    }
}

/// The vorticity `ω = ∇ × u` (1/s) at the cell centres of the cell-centred velocity
/// `u` (one field per component), into `out`: central differences inside, one-sided ones
/// in the first and last cell of an axis, zero derivatives along an axis of one cell (a
/// flat axis of a 2-D grid) or a periodic axis's wrap (central differences across it).
pub fn vorticity(u: &[CellField; 3], periodic: [bool; 3], out: &mut [CellField; 3]) {
    let grid: &Grid = u[0].grid();
    let n = grid.cells();
    let h = grid.spacing();
    // ∂u_c/∂x_a at cell (i, j, k).
    let derivative = |c: usize, a: usize, ijk: [isize; 3]| -> Real {
        let na = n[a] as isize;
        if na == 1 {
            return 0.0;
        }
        let at = |m: isize| {
            let mut p = ijk;
            p[a] = if periodic[a] { m.rem_euclid(na) } else { m };
            u[c].get(p[0], p[1], p[2])
        };
        let i = ijk[a];
        if periodic[a] || (i > 0 && i < na - 1) {
            (at(i + 1) - at(i - 1)) / (2.0 * h[a])
        } else if i == 0 {
            (at(1) - at(0)) / h[a]
        } else {
            (at(i) - at(i - 1)) / h[a]
        }
    };
    for (a, field) in out.iter_mut().enumerate() {
        // ω_a = ∂u_c/∂x_b − ∂u_b/∂x_c for (a, b, c) a cyclic permutation.
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        field.par_set_interior(|ijk| derivative(c, b, ijk) - derivative(b, c, ijk));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_reduces_to_saffman_at_small_reynolds_numbers_and_pushes_a_lagging_sphere_to_the_faster_fluid()
     {
        // Water, a 0.1 mm sphere lagging the fluid by 1 mm/s in the shear u = (G z, 0, 0),
        // G = 1 /s: Re_p = 0.1, Re_s = 0.01, β = 0.05.
        let (rho, mu, d) = (1000.0, 1e-3, 1e-4);
        let slip = Vec3::new(1e-3, 0.0, 0.0);
        let omega = Vec3::new(0.0, 1.0, 0.0);
        let f = saffman_mei_lift(slip, omega, d, rho, mu);
        // Saffman by hand: 1.615 d² √(ρμ/|ω|) |u_r| |ω| = 1.615e-8 · 1 · 1e-3 = 1.615e-11 N,
        // times Mei's f = (1 − 0.3314√0.05) e^{−0.01} + 0.3314√0.05 = 0.99079 (to 5
        // digits, worked with √0.05 = 0.223607, e^{−0.01} = 0.990050).
        let a = 0.3314 * 0.05f64.sqrt();
        let mei = (1.0 - a) * (-0.01f64).exp() + a;
        assert!((mei - 0.99079).abs() < 1e-5, "Mei factor {mei}");
        let expected = 1.615e-11 * mei;
        // Direction: u_r × ω = x × y = +z, towards the faster fluid (larger z).
        assert!(
            (f.z - expected).abs() < 1e-12 * expected,
            "{f:?} against {expected}"
        );
        assert_eq!((f.x, f.y), (0.0, 0.0));
        // A particle leading the fluid is pushed the other way.
        let back = saffman_mei_lift(-slip, omega, d, rho, mu);
        assert_eq!(back.z, -f.z);
    }

    #[test]
    fn mei_factor_follows_both_branches_and_the_lift_vanishes_without_shear_or_slip() {
        // At Re_p = 40, β = 0.1 the two branches are Mei's separate fits, worked by hand:
        // (1 − 0.3314√0.1) e^{−4} + 0.3314√0.1 = 0.12119 below, 0.0524 √(0.1 · 40) =
        // 0.1048 above (the fits meet only approximately: Mei quotes them to about 10 %).
        let below = mei_factor(40.0, 8.0);
        let above = mei_factor(40.0 + 1e-9, 8.0);
        assert!((below - 0.12119).abs() < 1e-5, "{below}");
        assert!((above - 0.1048).abs() < 1e-5, "{above}");
        assert_eq!(
            saffman_mei_lift(Vec3::x(), Vec3::zeros(), 1e-3, 1.0, 1e-5),
            Vec3::zeros()
        );
        assert_eq!(
            saffman_mei_lift(Vec3::zeros(), Vec3::y(), 1e-3, 1.0, 1e-5),
            Vec3::zeros()
        );
    }

    #[test]
    fn vorticity_of_a_linear_shear_and_a_solid_rotation_is_exact() {
        // Central and one-sided differences are exact for linear fields: the shear
        // u = (G z, 0, 0) has ω = (0, G, 0), the rotation u = Ω × x has ω = 2Ω.
        let grid = Grid::from_extent([0.0; 3], [1.0, 2.0, 3.0], [5, 6, 7]).unwrap();
        let omega = Vec3::new(0.3, -0.7, 1.1);
        let comp = |a: usize| CellField::from_fn(&grid, move |x| omega.cross(&x)[a]);
        let u = [comp(0), comp(1), comp(2)];
        let mut out = [
            CellField::zeros(&grid),
            CellField::zeros(&grid),
            CellField::zeros(&grid),
        ];
        vorticity(&u, [false; 3], &mut out);
        for (a, f) in out.iter().enumerate() {
            f.for_each_interior(|_, w| {
                assert!((w - 2.0 * omega[a]).abs() < 1e-12, "ω_{a} = {w}");
            });
        }
        // A shear on a 2-D grid (one cell along y): the flat axis adds nothing.
        let flat = Grid::from_extent([0.0; 3], [1.0, 0.1, 1.0], [8, 1, 8]).unwrap();
        let g = 2.5;
        let u = [
            CellField::from_fn(&flat, move |x| g * x.z),
            CellField::zeros(&flat),
            CellField::zeros(&flat),
        ];
        let mut out = [
            CellField::zeros(&flat),
            CellField::zeros(&flat),
            CellField::zeros(&flat),
        ];
        vorticity(&u, [false; 3], &mut out);
        out[1].for_each_interior(|_, w| assert!((w - g).abs() < 1e-12));
        out[0].for_each_interior(|_, w| assert_eq!(w, 0.0));
        out[2].for_each_interior(|_, w| assert_eq!(w, 0.0));
    }
}

//! Trilinear interpolation: exact on linear fields (near walls too, through the ghosts),
//! second order on smooth ones.

mod common;

use common::{box_grid, observed_order, set_everywhere};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Bc, Boundaries, CellField, Grid, PatchKind, Side, StaggeredVector, Vec3, fill_ghosts,
    fill_velocity_ghosts, interpolate, interpolate_velocity, par_interpolate, pressure_bc,
};

fn random_points(grid: &Grid, count: usize, seed: u64) -> Vec<Vec3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (o, s) = (grid.origin(), grid.size());
    (0..count)
        .map(|_| Vec3::from_fn(|a, _| o[a] + s[a] * rng.random::<f64>()))
        .collect()
}

/// Points within half a cell of a z wall: between the wall and the first centre.
fn near_z_walls(grid: &Grid, count: usize) -> Vec<Vec3> {
    let (o, s, h) = (grid.origin(), grid.size(), grid.spacing());
    let mut pts = random_points(grid, count, 7);
    for (n, p) in pts.iter_mut().enumerate() {
        let f = (n as f64 + 0.5) / count as f64 * 0.5 * h[2];
        p.z = if n % 2 == 0 {
            o[2] + f
        } else {
            o[2] + s[2] - f
        };
    }
    pts
}

#[test]
fn linear_fields_are_interpolated_exactly_everywhere_in_the_domain() {
    for three_d in [false, true] {
        let grid = box_grid(6, three_d);
        let cy = if three_d { 0.8 } else { 0.0 };
        let f = move |p: Vec3| 2.0 - p.x + cy * p.y + 3.0 * p.z;
        let mut phi = CellField::from_fn(&grid, f);
        fill_ghosts(&mut phi, &Boundaries::walls(&grid), 0.0, |_, _, _| {
            Bc::Extrapolate
        })
        .unwrap();
        let mut u = StaggeredVector::from_fn(&grid, |p| Vec3::new(f(p), -f(p), 0.5 * f(p)));
        fill_ghosts(&mut u.x, &Boundaries::walls(&grid), 0.0, |_, _, _| {
            Bc::Extrapolate
        })
        .unwrap();
        fill_ghosts(&mut u.y, &Boundaries::walls(&grid), 0.0, |_, _, _| {
            Bc::Extrapolate
        })
        .unwrap();
        fill_ghosts(&mut u.z, &Boundaries::walls(&grid), 0.0, |_, _, _| {
            Bc::Extrapolate
        })
        .unwrap();
        let mut pts = random_points(&grid, 400, 1);
        // domain corners and faces exactly
        pts.push(Vec3::from(grid.origin()));
        pts.push(Vec3::from(grid.max_corner()));
        for p in pts {
            assert!((interpolate(&phi, p) - f(p)).abs() < 1e-12, "{p:?}");
            let v = interpolate_velocity(&u, p);
            assert!(
                (v - Vec3::new(f(p), -f(p), 0.5 * f(p))).norm() < 1e-12,
                "{p:?}"
            );
        }
    }
}

#[test]
fn hydrostatic_pressure_between_outlets_is_exact_next_to_the_walls() {
    // p = p0 + G (z − z0): Dirichlet at both z outlets and zero gradient on the x, y
    // walls are consistent with it, so the mirror ghosts keep it linear.
    for three_d in [false, true] {
        let grid = box_grid(5, three_d);
        let (z0, z1) = (grid.origin()[2], grid.max_corner()[2]);
        let (p0, g) = (1.0e5, -9810.0);
        let f = move |p: Vec3| p0 + g * (p.z - z0);
        let mut defaults: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
        defaults[Side::ZMin as usize] = PatchKind::PressureOutlet {
            pressure: p0,
            backflow_liquid_fraction: 1.0,
        };
        defaults[Side::ZMax as usize] = PatchKind::PressureOutlet {
            pressure: f(Vec3::new(0.0, 0.0, z1)),
            backflow_liquid_fraction: 0.0,
        };
        let b = Boundaries::new(&grid, defaults, vec![]).unwrap();
        let mut p = CellField::from_fn(&grid, f);
        fill_ghosts(&mut p, &b, 0.0, pressure_bc).unwrap();
        for q in near_z_walls(&grid, 100) {
            // |p| ~ 1e5: 1e-12 relative
            assert!((interpolate(&p, q) - f(q)).abs() < 1e-7, "{q:?}");
        }
    }
}

#[test]
fn couette_profile_is_exact_between_no_slip_wall_and_first_centre() {
    // u = U (z − z0)/Lz: no-slip at the bottom (standard rule), a wall moving at U on
    // top (a custom rule: Dirichlet U for the tangential x component).
    for three_d in [false, true] {
        let grid = box_grid(6, three_d);
        let (z0, lz) = (grid.origin()[2], grid.size()[2]);
        let big_u = 2.5;
        let f = move |p: Vec3| big_u * (p.z - z0) / lz;
        let b = Boundaries::walls(&grid);
        let mut u = StaggeredVector::from_fn(&grid, |p| Vec3::new(f(p), 0.0, 0.0));
        fill_velocity_ghosts(&mut u, &b, 0.0).unwrap();
        let std_rule = sluice_mesh::velocity_bc(sluice_mesh::Axis::X);
        // x sides: normal component of a field independent of x → zero gradient.
        fill_ghosts(&mut u.x, &b, 0.0, |kind, side, t| match side {
            Side::ZMax => Bc::Dirichlet(big_u),
            Side::XMin | Side::XMax => Bc::Neumann(0.0),
            Side::YMin | Side::YMax => Bc::Neumann(0.0),
            Side::ZMin => std_rule(kind, side, t),
        })
        .unwrap();
        for q in near_z_walls(&grid, 100) {
            let v = interpolate_velocity(&u, q);
            assert!((v.x - f(q)).abs() < 1e-12, "{q:?}: {} vs {}", v.x, f(q));
            assert!(v.z.abs() < 1e-14 && v.y.abs() < 1e-14);
        }
    }
}

#[test]
fn interpolation_converges_at_second_order() {
    for three_d in [false, true] {
        let f = move |p: Vec3| {
            (2.0 * p.x + 0.3).sin()
                * (1.5 * p.z).cos()
                * if three_d { (1.7 * p.y).cos() } else { 1.0 }
        };
        let (mut hs, mut es) = (vec![], vec![]);
        let ns: [usize; 3] = if three_d { [10, 20, 40] } else { [16, 32, 64] };
        for n in ns {
            let grid = box_grid(n, three_d);
            let mut phi = CellField::zeros(&grid);
            set_everywhere(&mut phi, f);
            let pts = random_points(&grid, 2000, 3);
            let mut out = vec![0.0; pts.len()];
            par_interpolate(&phi, &pts, &mut out).unwrap();
            let e = pts
                .iter()
                .zip(&out)
                .map(|(p, v)| (v - f(*p)).powi(2))
                .sum::<f64>()
                / pts.len() as f64;
            hs.push(grid.h(sluice_mesh::Axis::X));
            es.push(e.sqrt());
        }
        let order = observed_order(&hs, &es);
        assert!(
            (order - 2.0).abs() < 0.1,
            "3-D {three_d}: order {order} errors {es:?}"
        );
    }
}

#[test]
fn points_outside_and_nan_are_clamped_not_panicking() {
    let grid = box_grid(4, true);
    let phi = CellField::from_fn(&grid, |p| p.x);
    let v = interpolate(&phi, Vec3::new(1e9, f64::NAN, -1e9));
    assert!(v.is_finite());
    let mut out = vec![0.0; 1];
    assert!(par_interpolate(&phi, &[Vec3::zeros(); 2], &mut out).is_err());
}

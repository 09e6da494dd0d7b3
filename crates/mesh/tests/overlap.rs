//! Sphere–cell overlap volumes: exact single-cell cases, conservation for random spheres,
//! domain-cut spheres against the cap formula and an independent quadrature.

use std::f64::consts::PI;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{CellField, Grid, OverlapScratch, SolidVolume, Vec3, sphere_box_volume};

fn ball(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}

/// Sum of the visited volumes, checking each is finite and within its cell.
fn total(grid: &Grid, c: Vec3, r: f64) -> f64 {
    let mut s = 0.0;
    grid.sphere_overlaps(c, r, |_, v| {
        assert!(v.is_finite() && v > 0.0 && v <= grid.cell_volume() * (1.0 + 1e-15));
        s += v;
    })
    .unwrap();
    s
}

/// Relative tolerance of closed-form volumes: a few ulps of r³ times the ~10 terms.
const CLOSED: f64 = 1e-13;

#[test]
fn single_cell_exact_cases() {
    let lo = Vec3::zeros();
    let hi = Vec3::repeat(10.0);
    let r = 1.3;
    let cases = [
        (Vec3::repeat(5.0), ball(r), "centred"),
        (Vec3::new(0.0, 5.0, 5.0), ball(r) / 2.0, "half on a face"),
        (
            Vec3::new(0.0, 10.0, 5.0),
            ball(r) / 4.0,
            "quarter on an edge",
        ),
        (
            Vec3::new(10.0, 0.0, 10.0),
            ball(r) / 8.0,
            "eighth on a corner",
        ),
        (
            Vec3::new(r, 5.0, 10.0 - r),
            ball(r),
            "touching two faces from inside",
        ),
        (Vec3::new(-r, 5.0, 5.0), 0.0, "touching a face from outside"),
    ];
    for (c, want, what) in cases {
        let v = sphere_box_volume(c, r, lo, hi);
        assert!(
            (v - want).abs() <= CLOSED * ball(r),
            "{what}: {v} vs {want}"
        );
    }
    // a sphere centred on the node shared by 8 cells: an eighth in each
    let grid = Grid::new([0.0; 3], [2, 2, 2], [3.0; 3]).unwrap();
    let mut n = 0;
    grid.sphere_overlaps(Vec3::repeat(3.0), r, |_, v| {
        assert!((v - ball(r) / 8.0).abs() < CLOSED * ball(r));
        n += 1;
    })
    .unwrap();
    assert_eq!(n, 8);
}

#[test]
fn random_spheres_sum_to_their_volume() {
    let grid = Grid::new([-1.0, 0.5, 2.0], [14, 12, 13], [1.0, 0.9, 1.1]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    let (o, s) = (grid.origin(), grid.size());
    let mut worst: f64 = 0.0;
    let mut scratch = OverlapScratch::new();
    for _ in 0..400 {
        let r = rng.random_range(0.1..3.0);
        let c = Vec3::from_fn(|a, _| o[a] + r + (s[a] - 2.0 * r) * rng.random::<f64>());
        worst = worst.max((total(&grid, c, r) / ball(r) - 1.0).abs());
        let mut t = 0.0;
        grid.sphere_overlaps_with(&mut scratch, c, r, |_, v| t += v)
            .unwrap();
        assert_eq!(
            t,
            total(&grid, c, r),
            "workspace and stack paths agree bitwise"
        );
    }
    assert!(worst < 1e-9, "worst relative error {worst}");
    // a much tighter figure is observed; pin it loosely so a regression shows
    assert!(worst < 1e-12, "worst relative error {worst}");
}

#[test]
fn spheres_on_nodes_faces_and_edges_exactly_are_finite_and_conserved() {
    let grid = Grid::new([0.0; 3], [10, 10, 10], [1.0; 3]).unwrap();
    for (c, r) in [
        (Vec3::new(5.0, 5.0, 5.0), 1.0),
        (Vec3::new(5.0, 5.0, 5.0), 2.0),
        (Vec3::new(5.0, 5.5, 5.0), 1.5),
        (Vec3::new(4.5, 4.5, 4.5), 0.5),
        (Vec3::new(4.5, 5.0, 4.5), 3.0),
        (Vec3::new(5.0, 5.0, 4.5), 0.5),
    ] {
        let v = total(&grid, c, r);
        assert!((v / ball(r) - 1.0).abs() < 1e-12, "{c:?} {r}: {v}");
    }
}

#[test]
fn sphere_cut_by_one_domain_plane_keeps_the_cap() {
    let grid = Grid::new([0.0; 3], [8, 8, 8], [0.5; 3]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..50 {
        let r = rng.random_range(0.3..1.5);
        let d = rng.random_range(-0.99..0.99) * r; // centre height above the z = 0 plane
        let c = Vec3::new(2.0, 2.0, d);
        let cap = PI * (r + d).powi(2) * (2.0 * r - d) / 3.0;
        let v = total(&grid, c, r);
        assert!((v - cap).abs() < 1e-12 * ball(r), "{d}/{r}: {v} vs {cap}");
    }
}

/// Area of the disk of radius ρ (origin) inside `{x > a, y > b}`, by circular segments.
fn disk_area(rho: f64, a: f64, b: f64) -> f64 {
    let seg = |p: f64| {
        if p >= rho {
            0.0
        } else if p <= -rho {
            PI * rho * rho
        } else {
            rho * rho * (p / rho).acos() - p * (rho * rho - p * p).sqrt()
        }
    };
    if a < 0.0 {
        return seg(b) - disk_area(rho, -a, b);
    }
    if b < 0.0 {
        return seg(a) - disk_area(rho, a, -b);
    }
    if a * a + b * b >= rho * rho {
        return 0.0;
    }
    let f = |x: f64| {
        0.5 * (x * (rho * rho - x * x).max(0.0).sqrt()
            + rho * rho * (x / rho).clamp(-1.0, 1.0).asin())
    };
    let x1 = (rho * rho - b * b).sqrt();
    f(x1) - f(a) - b * (x1 - a)
}

/// Tanh–sinh quadrature of `f` on `[lo, hi]` (double-exponential: endpoint square-root
/// kinks cost nothing), step 1/64, |t| ≤ 4.
fn tanh_sinh(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let (m, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let h = 1.0 / 64.0;
    let mut s = 0.0;
    for k in -256i32..=256 {
        let t = k as f64 * h;
        let u = 0.5 * PI * t.sinh();
        let x = u.tanh();
        let w = 0.5 * PI * t.cosh() / u.cosh().powi(2);
        if w < 1e-300 {
            continue;
        }
        s += w * f(m + half * x);
    }
    s * h * half
}

/// Volume of the ball of radius r at the origin inside `{x > a, y > b, z > c}`, by
/// quadrature over z of the disk areas, split where the integrand has kinks.
fn quadrature_octant(r: f64, a: f64, b: f64, c: f64) -> f64 {
    let mut cuts = vec![c.max(-r), r];
    for p in [a.abs(), b.abs(), (a * a + b * b).sqrt()] {
        if p < r {
            let z = (r * r - p * p).sqrt();
            cuts.extend([z, -z]);
        }
    }
    cuts.retain(|&z| z >= c.max(-r));
    cuts.sort_by(f64::total_cmp);
    let area = |z: f64| disk_area((r * r - z * z).max(0.0).sqrt(), a, b);
    cuts.windows(2)
        .map(|w| {
            if w[1] > w[0] {
                tanh_sinh(&area, w[0], w[1])
            } else {
                0.0
            }
        })
        .sum()
}

#[test]
fn sphere_cut_by_a_domain_corner_matches_quadrature() {
    let grid = Grid::new([0.0; 3], [6, 6, 6], [0.4; 3]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..30 {
        let r = rng.random_range(0.2..1.2);
        let c = Vec3::from_fn(|_, _| rng.random_range(-0.9..0.9) * r);
        let want = quadrature_octant(r, -c.x, -c.y, -c.z);
        let v = total(&grid, c, r);
        assert!(
            (v - want).abs() < 1e-11 * ball(r),
            "{c:?} {r}: {v} vs {want}"
        );
    }
}

#[test]
fn solid_volume_of_many_spheres_equals_per_sphere_accumulation() {
    let grid = Grid::new([0.0; 3], [10, 1, 12], [1.0, 1.5, 1.0]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let centres: Vec<Vec3> = (0..300)
        .map(|_| {
            Vec3::new(
                rng.random_range(-1.0..11.0),
                rng.random_range(0.2..1.3),
                rng.random_range(-1.0..13.0),
            )
        })
        .collect();
    let radii: Vec<f64> = (0..300).map(|_| rng.random_range(0.05..1.6)).collect();
    let mut out = CellField::zeros(&grid);
    SolidVolume::new()
        .compute(&centres, &radii, &mut out)
        .unwrap();
    let mut serial = CellField::zeros(&grid);
    for (&c, &r) in centres.iter().zip(&radii) {
        grid.sphere_overlaps(c, r, |[i, j, k], v| {
            *serial.get_mut(i as isize, j as isize, k as isize) += v
        })
        .unwrap();
    }
    assert_eq!(
        out.data(),
        serial.data(),
        "bitwise equal to the serial accumulation"
    );
    assert!(
        SolidVolume::new()
            .compute(&centres, &radii[1..], &mut out)
            .is_err()
    );
    assert!(
        SolidVolume::new()
            .compute(&[Vec3::zeros()], &[f64::NAN], &mut out)
            .is_err()
    );
    assert!(
        grid.sphere_overlaps(Vec3::zeros(), -1.0, |_, _| ())
            .is_err()
    );
}

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use sluice_mesh::{Axis, Field, Grid, Location, Vec3};

/// Sets every sample of `field`, ghosts included, to `f(position)`.
pub fn set_everywhere<L: Location>(field: &mut Field<L>, f: impl Fn(Vec3) -> f64) {
    for k in field.extended(Axis::Z) {
        for j in field.extended(Axis::Y) {
            for i in field.extended(Axis::X) {
                let v = f(field.position([i, j, k]));
                field.set(i, j, k, v);
            }
        }
    }
}

/// Root-mean-square over interior samples of `a − f(position)`.
pub fn rms_error<L: Location>(a: &Field<L>, f: impl Fn(Vec3) -> f64) -> f64 {
    let mut s = 0.0;
    let mut n = 0usize;
    a.for_each_interior(|ijk, v| {
        let e = v - f(a.position(ijk));
        s += e * e;
        n += 1;
    });
    (s / n as f64).sqrt()
}

/// Max over interior samples of |a − f(position)|.
pub fn max_error<L: Location>(a: &Field<L>, f: impl Fn(Vec3) -> f64) -> f64 {
    let mut m: f64 = 0.0;
    a.for_each_interior(|ijk, v| m = m.max((v - f(a.position(ijk))).abs()));
    m
}

/// A 2-D (`ny = 1`) or 3-D grid of `n` cells per active axis on a box of sides
/// 1.0 × 0.7 × 1.3 at origin (0.2, −0.1, 0.3).
pub fn box_grid(n: usize, three_d: bool) -> Grid {
    let ny = if three_d { n } else { 1 };
    Grid::from_extent([0.2, -0.1, 0.3], [1.0, 0.7, 1.3], [n, ny, n]).unwrap()
}

/// Observed order of convergence from errors `e` at spacings `h` (least-squares slope
/// of log e against log h).
pub fn observed_order(h: &[f64], e: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

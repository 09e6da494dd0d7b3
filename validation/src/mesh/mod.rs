//! Verification cases of sluice-mesh: observed orders of the operators and of the
//! interpolation, and conservation of the sphere–cell overlap volumes.

pub mod bench;

use std::f64::consts::PI;
use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Axis, CellField, Field, Grid, Location, SolidVolume, StaggeredVector, Vec3, face_gradient,
    interpolate, laplacian,
};

use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};

/// The mesh cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "mesh/laplacian-order",
            description: "observed order of ∇·(β∇φ) with variable β on sin·cos fields, 2-D (ny = 1) and 3-D",
            quick: true,
            run: laplacian_order,
        },
        Case {
            name: "mesh/gradient-order",
            description: "observed order of the cell-to-face gradient on sin·cos fields, 2-D and 3-D",
            quick: true,
            run: gradient_order,
        },
        Case {
            name: "mesh/interpolation-order",
            description: "observed order of trilinear interpolation of a cell field at random points, 2-D and 3-D",
            quick: true,
            run: interpolation_order,
        },
        Case {
            name: "mesh/overlap-conservation",
            description: "sphere–cell overlap volumes sum to the sphere volume, and to the cap / quarter / eighth inside the domain",
            quick: true,
            run: overlap_conservation,
        },
    ]
}

/// φ = sin(2x + 0.3) cos(1.7y + 0.2) cos(1.5z) (no y factor in 2-D), β = 1 + ½ sin x cos y cos z.
#[derive(Clone, Copy)]
struct Smooth {
    three_d: bool,
}

impl Smooth {
    fn parts(self, p: Vec3) -> [[f64; 3]; 3] {
        let a = 2.0 * p.x + 0.3;
        let b = 1.7 * p.y + 0.2;
        let c = 1.5 * p.z;
        let y = if self.three_d {
            [b.cos(), -1.7 * b.sin(), -2.89 * b.cos()]
        } else {
            [1.0, 0.0, 0.0]
        };
        [
            [a.sin(), 2.0 * a.cos(), -4.0 * a.sin()],
            y,
            [c.cos(), -1.5 * c.sin(), -2.25 * c.cos()],
        ]
    }
    fn phi(self, p: Vec3) -> f64 {
        let [x, y, z] = self.parts(p);
        x[0] * y[0] * z[0]
    }
    fn grad(self, p: Vec3) -> Vec3 {
        let [x, y, z] = self.parts(p);
        Vec3::new(x[1] * y[0] * z[0], x[0] * y[1] * z[0], x[0] * y[0] * z[1])
    }
    fn beta_parts(self, p: Vec3) -> [[f64; 2]; 3] {
        let q = if self.three_d {
            [p.y.cos(), -p.y.sin()]
        } else {
            [1.0, 0.0]
        };
        [[p.x.sin(), p.x.cos()], q, [p.z.cos(), -p.z.sin()]]
    }
    fn beta(self, p: Vec3) -> f64 {
        let [a, b, c] = self.beta_parts(p);
        1.0 + 0.5 * a[0] * b[0] * c[0]
    }
    fn div_beta_grad(self, p: Vec3) -> f64 {
        let [x, y, z] = self.parts(p);
        let [a, b, c] = self.beta_parts(p);
        let lap = x[2] * y[0] * z[0] + x[0] * y[2] * z[0] + x[0] * y[0] * z[2];
        let gb = 0.5 * Vec3::new(a[1] * b[0] * c[0], a[0] * b[1] * c[0], a[0] * b[0] * c[1]);
        self.beta(p) * lap + gb.dot(&self.grad(p))
    }
}

fn grid(n: usize, three_d: bool) -> Result<Grid, String> {
    let ny = if three_d { n } else { 1 };
    Grid::from_extent([0.2, -0.1, 0.3], [1.0, 0.7, 1.3], [n, ny, n]).map_err(|e| e.to_string())
}

fn resolutions(mode: Mode, three_d: bool) -> Vec<usize> {
    match (mode, three_d) {
        (Mode::Quick, false) => vec![16, 32, 64],
        (Mode::Quick, true) => vec![10, 20, 40],
        (Mode::Full, false) => vec![16, 32, 64, 128, 256],
        (Mode::Full, true) => vec![10, 20, 40, 80],
    }
}

/// Sets every sample, ghosts included, from the exact function, so the measured error is
/// the operator's truncation error alone.
fn set_everywhere<L: Location>(f: &mut Field<L>, v: impl Fn(Vec3) -> f64) {
    for k in f.extended(Axis::Z) {
        for j in f.extended(Axis::Y) {
            for i in f.extended(Axis::X) {
                let x = v(f.position([i, j, k]));
                f.set(i, j, k, x);
            }
        }
    }
}

fn rms<L: Location>(a: &Field<L>, exact: impl Fn(Vec3) -> f64 + Sync) -> f64 {
    let n = a.dims().iter().product::<usize>() as f64;
    (a.par_sum(|ijk, v| (v - exact(a.position(ijk))).powi(2)) / n).sqrt()
}

/// Least-squares slope of log e against log h.
fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), (h, e)| {
        (a + h.ln() / n, b + e.ln() / n)
    });
    let sxy: f64 = points
        .iter()
        .map(|(h, e)| (h.ln() - mx) * (e.ln() - my))
        .sum();
    let sxx: f64 = points.iter().map(|(h, _)| (h.ln() - mx).powi(2)).sum();
    sxy / sxx
}

/// Runs `error(grid, smooth)` on the resolutions of both dimensions and reports the orders.
fn order_case(
    mode: Mode,
    what: &str,
    chart_name: &str,
    error: impl Fn(&Grid, Smooth) -> Result<f64, String>,
) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let mut series = Vec::new();
    for three_d in [false, true] {
        let dim = if three_d { "3d" } else { "2d" };
        let mut points = Vec::new();
        for n in resolutions(mode, three_d) {
            let g = grid(n, three_d)?;
            points.push((g.h(Axis::X), error(&g, Smooth { three_d })?));
        }
        let order = slope(&points);
        out.metrics.push(
            Metric::new(
                Kind::Order,
                format!("observed-order-{dim}"),
                order,
                "1",
                format!("{what}: second-order central differences on a uniform grid"),
            )
            .reference(2.0)
            .lower(1.9)
            .upper(2.1),
        );
        let (h, e) = points[points.len() - 1];
        out.metrics.push(Metric::info(
            format!("finest-l2-error-{dim}"),
            e,
            "1",
            format!("RMS error at h = {h:.4} m"),
        ));
        series.push(Series {
            label: format!("{dim} ({})", if three_d { "n³" } else { "n × 1 × n" }),
            points,
            line: true,
        });
    }
    out.charts.push(Chart {
        name: chart_name.into(),
        title: format!("{what}: RMS error against spacing"),
        x_label: "h (m)".into(),
        y_label: "RMS error".into(),
        log: true,
        series,
    });
    Ok(out)
}

fn laplacian_order(mode: Mode) -> Result<Outcome, String> {
    order_case(mode, "∇·(β∇φ)", "laplacian-error", |g, s| {
        let mut phi = CellField::zeros(g);
        set_everywhere(&mut phi, |p| s.phi(p));
        let beta = StaggeredVector::from_fn(g, |p| Vec3::repeat(s.beta(p)));
        let mut lap = CellField::zeros(g);
        laplacian(&phi, &beta, &mut lap).map_err(|e| e.to_string())?;
        Ok(rms(&lap, |p| s.div_beta_grad(p)))
    })
}

fn gradient_order(mode: Mode) -> Result<Outcome, String> {
    order_case(mode, "face gradient", "gradient-error", |g, s| {
        let mut phi = CellField::zeros(g);
        set_everywhere(&mut phi, |p| s.phi(p));
        let mut grad = StaggeredVector::zeros(g);
        face_gradient(&phi, &mut grad).map_err(|e| e.to_string())?;
        let mut e = rms(&grad.x, |p| s.grad(p).x).max(rms(&grad.z, |p| s.grad(p).z));
        if s.three_d {
            e = e.max(rms(&grad.y, |p| s.grad(p).y));
        }
        Ok(e)
    })
}

fn interpolation_order(mode: Mode) -> Result<Outcome, String> {
    let count = if mode == Mode::Quick { 2000 } else { 20000 };
    order_case(
        mode,
        "trilinear interpolation",
        "interpolation-error",
        |g, s| {
            let mut phi = CellField::zeros(g);
            set_everywhere(&mut phi, |p| s.phi(p));
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let (o, size) = (g.origin(), g.size());
            let mut sum = 0.0;
            for _ in 0..count {
                let p = Vec3::from_fn(|a, _| o[a] + size[a] * rng.random::<f64>());
                sum += (interpolate(&phi, p) - s.phi(p)).powi(2);
            }
            Ok((sum / count as f64).sqrt())
        },
    )
}

fn ball(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}

fn overlap_sum(g: &Grid, c: Vec3, r: f64) -> Result<f64, String> {
    let mut s = 0.0;
    g.sphere_overlaps(c, r, |_, v| s += v)
        .map_err(|e| e.to_string())?;
    Ok(s)
}

fn overlap_conservation(mode: Mode) -> Result<Outcome, String> {
    let count = if mode == Mode::Quick { 5000 } else { 50000 };
    let g = Grid::new([0.0; 3], [40, 30, 50], [1.0, 0.9, 1.1]).map_err(|e| e.to_string())?;
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    let (o, size) = (g.origin(), g.size());
    let mut centres = Vec::with_capacity(count);
    let mut radii = Vec::with_capacity(count);
    let mut worst: f64 = 0.0;
    let mut by_radius: Vec<(f64, f64)> = Vec::new();
    for n in 0..count {
        let r = rng.random_range(0.1..3.0);
        let c = Vec3::from_fn(|a, _| o[a] + r + (size[a] - 2.0 * r) * rng.random::<f64>());
        let e = (overlap_sum(&g, c, r)? / ball(r) - 1.0).abs();
        worst = worst.max(e);
        if n < 400 {
            by_radius.push((r, e.max(1e-17)));
        }
        centres.push(c);
        radii.push(r);
    }
    let mut out = Outcome::default();
    out.metrics.push(
        Metric::new(
            Kind::Conservation,
            "sum-rel-error-max",
            worst,
            "1",
            format!("{count} random spheres, r = 0.1–3 cells, inside the domain: Σ cell volumes vs 4/3 π r³"),
        )
        .reference(0.0)
        .upper(1e-9),
    );
    // Domain-cut spheres: one plane (cap formula), an edge (quarter) and a corner (eighth).
    let mut cut: f64 = 0.0;
    for _ in 0..200 {
        let r = rng.random_range(0.3..3.0);
        let d = rng.random_range(-0.99..0.99) * r;
        let c = Vec3::new(20.0, 15.0, d);
        let cap = PI * (r + d).powi(2) * (2.0 * r - d) / 3.0;
        cut = cut.max((overlap_sum(&g, c, r)? - cap).abs() / ball(r));
    }
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "plane-cut-rel-error-max",
            cut,
            "1",
            "200 spheres cut by z = 0: π(r + d)²(2r − d)/3",
        )
        .reference(0.0)
        .upper(1e-9),
    );
    let r = 2.7;
    let edge = (overlap_sum(&g, Vec3::new(0.0, 0.0, 20.0), r)? / (ball(r) / 4.0) - 1.0).abs();
    let corner = (overlap_sum(&g, Vec3::from(g.max_corner()), r)? / (ball(r) / 8.0) - 1.0).abs();
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "edge-rel-error",
            edge,
            "1",
            "sphere centred on a domain edge: ¼ ball",
        )
        .upper(1e-9),
    );
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "corner-rel-error",
            corner,
            "1",
            "sphere centred on a domain corner: ⅛ ball",
        )
        .upper(1e-9),
    );
    // Throughput of the many-sphere solid volume (the coupling step's kernel).
    let mut solid = CellField::zeros(&g);
    let mut work = SolidVolume::new();
    work.compute(&centres, &radii, &mut solid)
        .map_err(|e| e.to_string())?;
    let t = Instant::now();
    work.compute(&centres, &radii, &mut solid)
        .map_err(|e| e.to_string())?;
    let secs = t.elapsed().as_secs_f64();
    let total: f64 = radii.iter().map(|&r| ball(r)).sum();
    out.metrics.push(
        Metric::new(
            Kind::Conservation,
            "solid-volume-rel-error",
            (solid.interior_sum() / total - 1.0).abs(),
            "1",
            "SolidVolume::compute summed over cells vs Σ 4/3 π r³",
        )
        .upper(1e-9),
    );
    out.metrics.push(Metric::info(
        "solid-volume-throughput",
        count as f64 / secs,
        "spheres/s",
        "SolidVolume::compute, r = 0.1–3 cells, this machine",
    ));
    out.charts.push(Chart {
        name: "overlap-error".into(),
        title: "Relative error of Σ overlap volumes against the radius".into(),
        x_label: "r (cells)".into(),
        y_label: "|Σ V_cell / (4/3 π r³) − 1|".into(),
        log: true,
        series: vec![Series {
            label: "random spheres".into(),
            points: by_radius,
            line: false,
        }],
    });
    Ok(out)
}

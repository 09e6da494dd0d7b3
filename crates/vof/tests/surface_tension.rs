//! Surface tension: CSF curvature of circles and spheres, the balanced-force static drop
//! (exact curvature: at rest to the solver tolerance; CSF curvature: the Laplace jump),
//! σ = 0 unchanged, and the capillary limit.

mod common;

use std::f64::consts::PI;

use sluice_mesh::{Boundaries, CellField, Grid};
use sluice_vof::surface_tension::{CsfCurvature, HeightCurvature};
use sluice_vof::{
    CurvatureMethod, FlowParams, Fluid, Forcing, GeometricParams, Mixture, SolveParams,
    SurfaceTension, TwoPhaseModel, capillary_dt,
};

/// `∫ sqrt(R² − x²) dx`.
fn chord_primitive(x: f64, r: f64) -> f64 {
    let x = x.clamp(-r, r);
    0.5 * (x * (r * r - x * x).max(0.0).sqrt() + r * r * (x / r).asin())
}

/// Exact area of the disc (centre `c`, radius `r`) inside `[x0, x1] × [z0, z1]`: the
/// x-interval is split where the circle crosses z0, z1 or ends, and on each piece the
/// clipped chord is a constant or `z_c ± s(x)`, integrated in closed form.
fn disc_area(c: [f64; 2], r: f64, [x0, x1]: [f64; 2], [z0, z1]: [f64; 2]) -> f64 {
    let mut cuts = vec![x0, x1];
    for d in [z0 - c[1], z1 - c[1]] {
        if d.abs() < r {
            let w = (r * r - d * d).sqrt();
            cuts.extend([c[0] - w, c[0] + w]);
        }
    }
    cuts.extend([c[0] - r, c[0] + r]);
    cuts.retain(|x| *x >= x0 && *x <= x1);
    cuts.sort_by(f64::total_cmp);
    let s = |x: f64| (r * r - (x - c[0]).powi(2)).max(0.0).sqrt();
    let mut area = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let m = 0.5 * (a + b);
        if (m - c[0]).abs() >= r {
            continue;
        }
        let ds = chord_primitive(b - c[0], r) - chord_primitive(a - c[0], r);
        // Upper end: z1, z0 (empty) or z_c + s; lower end: z0, z1 (empty) or z_c − s.
        let top = c[1] + s(m);
        let bot = c[1] - s(m);
        if top <= z0 || bot >= z1 {
            continue;
        }
        let upper = if top >= z1 {
            z1 * (b - a)
        } else {
            c[1] * (b - a) + ds
        };
        let lower = if bot <= z0 {
            z0 * (b - a)
        } else {
            c[1] * (b - a) - ds
        };
        area += upper - lower;
    }
    area
}

/// Cell fractions of a disc on an x–z grid (y flat), or of a cylinder along y (a
/// liquid thread) on a 3-D grid.
fn disc_fractions(g: &Grid, c: [f64; 2], r: f64) -> CellField {
    let h = g.spacing();
    let o = g.origin();
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, _, k]| {
        let x0 = o[0] + i as f64 * h[0];
        let z0 = o[2] + k as f64 * h[2];
        disc_area(c, r, [x0, x0 + h[0]], [z0, z0 + h[2]]) / (h[0] * h[2])
    });
    f
}

/// Cell fractions of a sphere by a `q × q` midpoint rule in x–y of the exact z-length.
fn sphere_fractions(g: &Grid, c: [f64; 3], r: f64, q: usize) -> CellField {
    let h = g.spacing();
    let o = g.origin();
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, j, k]| {
        let lo = [
            o[0] + i as f64 * h[0],
            o[1] + j as f64 * h[1],
            o[2] + k as f64 * h[2],
        ];
        let centre = [lo[0] + 0.5 * h[0], lo[1] + 0.5 * h[1], lo[2] + 0.5 * h[2]];
        let d =
            ((centre[0] - c[0]).powi(2) + (centre[1] - c[1]).powi(2) + (centre[2] - c[2]).powi(2))
                .sqrt();
        let half_diag = 0.5 * (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        if d + half_diag <= r {
            return 1.0;
        }
        if d - half_diag >= r {
            return 0.0;
        }
        let mut sum = 0.0;
        for a in 0..q {
            for b in 0..q {
                let x = lo[0] + (a as f64 + 0.5) / q as f64 * h[0];
                let y = lo[1] + (b as f64 + 0.5) / q as f64 * h[1];
                let w2 = r * r - (x - c[0]).powi(2) - (y - c[1]).powi(2);
                if w2 > 0.0 {
                    let w = w2.sqrt();
                    sum += ((c[2] + w).min(lo[2] + h[2]) - (c[2] - w).max(lo[2])).max(0.0);
                }
            }
        }
        sum / ((q * q) as f64 * h[2])
    });
    f
}

/// Relative curvature errors over the interface cells (0 < γ < 1): RMS and max of
/// `κ/κ_exact − 1`, and the mean of `κ/κ_exact − 1` (what sets the Laplace jump).
fn curvature_errors(gamma: &CellField, kappa: &CellField, exact: f64) -> [f64; 3] {
    let (mut sum2, mut sum, mut n, mut max) = (0.0, 0.0, 0usize, 0.0_f64);
    gamma.for_each_interior(|[i, j, k], g| {
        if g > 1e-6 && g < 1.0 - 1e-6 {
            let e = kappa.get(i, j, k) / exact - 1.0;
            sum2 += e * e;
            sum += e;
            n += 1;
            max = max.max(e.abs());
        }
    });
    [(sum2 / n as f64).sqrt(), max, sum / n as f64]
}

fn order(e: &[(f64, f64)]) -> f64 {
    let (a, b) = (e[0], e[e.len() - 1]);
    (a.1 / b.1).ln() / (b.0 / a.0).ln()
}

/// A circle of radius R = 0.25 (centre off the grid's symmetry lines) in the unit square
/// at R/h = 8, 16, 32, CSF with the default 4 passes of 1-2-1.
///
/// Measured (relative to 1/R; interface cells): RMS 1.02e-1, 1.28e-1, 2.07e-1; max
/// 0.24, 0.31, 0.52; mean +6.2e-3, +5.0e-3, +5.4e-3. The cell-wise error does not
/// converge (observed order ≈ −0.5): the kernel has a fixed width in cells, so the
/// O(1) staircase noise of the fractions enters the second derivative as O(1/h)
/// relative to κ ∝ 1/R (Williams, Kothe & Puckett 1998; Cummins, Francois & Kothe 2005,
/// Comput. Struct. 83:425, the same divergence of convolved-VOF curvature).
/// The bound asserted is that growth, order ≥ −1, and the figures as a regression
/// guard; what converges — and sets the Laplace jump — is the interface mean, within 1 %.
/// (2 passes: RMS 0.21, 0.34, 0.62; 8 passes: 0.063, 0.056, 0.070.)
#[test]
fn csf_curvature_of_a_circle() {
    let (r, c) = (0.25, [0.5 + 0.013, 0.5 - 0.021]);
    let (mut rms, mut max) = (Vec::new(), Vec::new());
    for n in [32, 64, 128] {
        let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap();
        let gamma = disc_fractions(&g, c, r);
        let area = gamma.interior_sum() / (n * n) as f64;
        assert!((area - PI * r * r).abs() < 1e-12, "area {area}");
        let mut csf = CsfCurvature::new(&g);
        let method = CurvatureMethod::default();
        let CurvatureMethod::Csf { smoothing_passes } = method else {
            panic!("CSF is the default");
        };
        let kappa = csf
            .compute(&gamma, &Boundaries::walls(&g), 0.0, smoothing_passes)
            .unwrap();
        let [e2, emax, mean] = curvature_errors(&gamma, kappa, 1.0 / r);
        let rh = r * n as f64;
        println!("circle R/h = {rh}: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}");
        assert!(
            mean.abs() < 0.01,
            "mean curvature error {mean:e} at R/h = {rh}"
        );
        assert!(e2 < 0.25, "RMS curvature error {e2:e} at R/h = {rh}");
        rms.push((rh, e2));
        max.push((rh, emax));
    }
    let (o2, omax) = (order(&rms), order(&max));
    println!("observed order: rms {o2:.2}, max {omax:.2}");
    assert!(o2 > -1.0 && omax > -1.0, "orders {o2}, {omax}");
}

/// A sphere of radius R = 0.25 at R/h = 8 and 12 (CSF, 4 passes): κ → 2/R on average.
/// Measured: see the printed figures (mean within 2 %, RMS below 0.3).
#[test]
fn csf_curvature_of_a_sphere() {
    let (r, c) = (0.25, [0.5 + 0.013, 0.5 - 0.021, 0.5 + 0.007]);
    let mut rms = Vec::new();
    for n in [32, 48] {
        let g = Grid::from_extent([0.0; 3], [1.0; 3], [n; 3]).unwrap();
        let gamma = sphere_fractions(&g, c, r, 12);
        let mut csf = CsfCurvature::new(&g);
        let kappa = csf.compute(&gamma, &Boundaries::walls(&g), 0.0, 4).unwrap();
        let [e2, emax, mean] = curvature_errors(&gamma, kappa, 2.0 / r);
        let rh = r * n as f64;
        println!("sphere R/h = {rh}: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}");
        assert!(
            mean.abs() < 0.02,
            "mean curvature error {mean:e} at R/h = {rh}"
        );
        assert!(e2 < 0.3, "RMS curvature error {e2:e} at R/h = {rh}");
        rms.push((rh, e2));
    }
    println!("sphere observed order (rms) {:.2}", order(&rms));
}

/// Height functions (Popinet 2009): the circle of `csf_curvature_of_a_circle` at
/// R/h = 8, 16, 32.
///
/// Measured (relative to 1/R, interface cells): RMS 8.5e-3, 2.0e-3, 4.9e-4; max
/// 1.8e-2, 3.2e-3, 7.5e-4; observed order 2.1 (RMS), 2.3 (max); every cell from the
/// dominant axis (no fallback). The heights are second-order accurate and the centred
/// second difference keeps that order (Cummins, Francois & Kothe 2005 report ≈ 2 for
/// 7-cell columns), so the asserted bound is order ≥ 1.5 in the max norm, with the
/// figures as regression guards.
#[test]
fn height_function_curvature_of_a_circle() {
    let (r, c) = (0.25, [0.5 + 0.013, 0.5 - 0.021]);
    let (mut rms, mut max) = (Vec::new(), Vec::new());
    for n in [32, 64, 128] {
        let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap();
        let gamma = disc_fractions(&g, c, r);
        let mut hf = HeightCurvature::new(&g);
        let kappa = hf.compute(&gamma, &Boundaries::walls(&g), 0.0).unwrap();
        let [e2, emax, mean] = curvature_errors(&gamma, kappa, 1.0 / r);
        let rh = r * n as f64;
        let stats = hf.stats();
        println!("HF circle R/h = {rh}: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}, {stats:?}");
        assert_eq!(stats.dominant_axis, stats.interface_cells, "R/h = {rh}");
        assert!(
            emax < 0.025 * (8.0 / rh),
            "max error {emax:e} at R/h = {rh}"
        );
        rms.push((rh, e2));
        max.push((rh, emax));
    }
    let (o2, omax) = (order(&rms), order(&max));
    println!("HF observed order: rms {o2:.2}, max {omax:.2}");
    assert!(omax >= 1.5 && o2 >= 1.5, "orders {o2}, {omax}");
}

/// A circle 1.5 cells from each wall (the static drop of D/h = 12.8 in the unit box):
/// the wall's ghosts mirror the interface, so a 7-cell column through an interface
/// cell near the wall reads the mirror image. The bounded columns stop at the first
/// empty cell, so every interface cell has heights on its dominant axis and the
/// curvature error is that of a circle far from walls (measured: max 2.3 % at R/h =
/// 6.4; before the columns were bounded, 24 of the 52 interface cells had no heights and
/// the CSF fallback gave errors up to 24 %). The sphere of the same set-up: no cell
/// falls back to CSF, and the error stays within the sphere test's bounds.
#[test]
fn height_functions_next_to_a_wall() {
    let n = 16;
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap();
    let r = 0.4;
    let gamma = disc_fractions(&g, [0.5, 0.5], r);
    let mut hf = HeightCurvature::new(&g);
    let kappa = hf.compute(&gamma, &Boundaries::walls(&g), 0.0).unwrap();
    let [e2, emax, mean] = curvature_errors(&gamma, kappa, 1.0 / r);
    let stats = hf.stats();
    println!("HF circle by a wall: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}, {stats:?}");
    assert_eq!(stats.dominant_axis, stats.interface_cells);
    assert!(emax < 0.03, "max curvature error {emax:e}");
    let g = Grid::from_extent([0.0; 3], [1.0; 3], [n; 3]).unwrap();
    let gamma = sphere_fractions(&g, [0.5; 3], r, 64);
    let mut hf = HeightCurvature::new(&g);
    let kappa = hf.compute(&gamma, &Boundaries::walls(&g), 0.0).unwrap();
    let [e2, emax, mean] = curvature_errors(&gamma, kappa, 2.0 / r);
    let stats = hf.stats();
    println!("HF sphere by a wall: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}, {stats:?}");
    assert_eq!(stats.csf_fallback, 0);
    assert!(
        e2 < 0.01 && emax < 0.05,
        "curvature errors rms {e2:e}, max {emax:e}"
    );
}

/// Height functions on the sphere of `csf_curvature_of_a_sphere` at R/h = 8 and 16
/// (fractions by a 128² rule: at 12² the quadrature noise of γ, ≈ 1e-3, already gives
/// 20–50 % errors in single cells through the second difference).
///
/// Measured (relative to 2/R): R/h = 8: RMS 6.6e-3, max 3.0e-2, mean +2.9e-3; R/h = 16:
/// RMS 2.6e-3, max 2.1e-2, mean +4.6e-4. 11 % (8) and 1.2 % (16) of the interface cells
/// — small-γ corner cells where a neighbouring column misses the sphere — have no
/// consistent heights on any axis and take their neighbours' mean.
#[test]
fn height_function_curvature_of_a_sphere() {
    let (r, c) = (0.25, [0.5 + 0.013, 0.5 - 0.021, 0.5 + 0.007]);
    for n in [32, 64] {
        let g = Grid::from_extent([0.0; 3], [1.0; 3], [n; 3]).unwrap();
        let gamma = sphere_fractions(&g, c, r, 128);
        let mut hf = HeightCurvature::new(&g);
        let kappa = hf.compute(&gamma, &Boundaries::walls(&g), 0.0).unwrap();
        let [e2, emax, mean] = curvature_errors(&gamma, kappa, 2.0 / r);
        let rh = r * n as f64;
        let stats = hf.stats();
        println!("HF sphere R/h = {rh}: rms {e2:.3e}, max {emax:.3e}, mean {mean:.3e}, {stats:?}");
        assert!(e2 < 0.01, "RMS curvature error {e2:e} at R/h = {rh}");
        assert!(emax < 0.05, "max curvature error {emax:e} at R/h = {rh}");
        assert!(
            mean.abs() < 0.005,
            "mean curvature error {mean:e} at R/h = {rh}"
        );
        assert_eq!(stats.csf_fallback, 0);
        assert!(stats.dominant_axis as f64 > 0.85 * stats.interface_cells as f64);
    }
}

/// Interfaces under-resolved all around (R ≲ 2h), where no cell of the block has
/// consistent heights: the curvature fitted to the PLIC fragments (a paraboloid or a
/// sphere, whichever fits better) against CSF's. Measured r.m.s. relative errors, fit
/// and CSF: circle R/h = 1 0.044 and 0.76; sphere R/h = 1.5 0.092 and 0.35, R/h = 2
/// 0.047 and 0.24; thread R/h = 1.5 0.24 and 0.32, R/h = 2 0.17 and 0.26. The bounds
/// (half CSF's error for round drops, 0.85 of it for threads) fail if either fit is
/// dropped: the paraboloid alone gives 0.51 on the R/h = 1.5 sphere, the sphere alone
/// 0.84 on the R/h = 1.5 thread.
#[test]
fn height_function_fallback_on_under_resolved_interfaces() {
    let (cx, cy, cz) = (0.51, 0.47, 0.487);
    let flat = Grid::from_extent([0.0; 3], [1.0, 0.1, 1.0], [16, 1, 16]).unwrap();
    let cube = Grid::from_extent([0.0; 3], [1.0; 3], [12; 3]).unwrap();
    let h = 1.0 / 12.0;
    let cases = [
        (
            "circle R/h = 1",
            flat.clone(),
            disc_fractions(&flat, [cx, cz], 1.0 / 16.0),
            16.0,
            0.5,
        ),
        (
            "sphere R/h = 1.5",
            cube.clone(),
            sphere_fractions(&cube, [cx, cy, cz], 1.5 * h, 64),
            2.0 / (1.5 * h),
            0.5,
        ),
        (
            "sphere R/h = 2",
            cube.clone(),
            sphere_fractions(&cube, [cx, cy, cz], 2.0 * h, 64),
            2.0 / (2.0 * h),
            0.5,
        ),
        (
            "thread R/h = 1.5",
            cube.clone(),
            disc_fractions(&cube, [cx, cz], 1.5 * h),
            1.0 / (1.5 * h),
            0.85,
        ),
        (
            "thread R/h = 2",
            cube.clone(),
            disc_fractions(&cube, [cx, cz], 2.0 * h),
            1.0 / (2.0 * h),
            0.85,
        ),
    ];
    for (name, g, gamma, exact, ratio) in cases {
        let b = Boundaries::walls(&g);
        let mut hf = HeightCurvature::new(&g);
        let [e_fit, ..] = curvature_errors(&gamma, hf.compute(&gamma, &b, 0.0).unwrap(), exact);
        let stats = hf.stats();
        let mut csf = CsfCurvature::new(&g);
        let [e_csf, ..] = curvature_errors(&gamma, csf.compute(&gamma, &b, 0.0, 4).unwrap(), exact);
        println!("{name}: r.m.s. error fit {e_fit:.3e}, CSF {e_csf:.3e}; {stats:?}");
        assert!(
            stats.surface_fit * 2 > stats.interface_cells,
            "{name}: only {} of {} cells fitted",
            stats.surface_fit,
            stats.interface_cells
        );
        assert!(
            e_fit < ratio * e_csf,
            "{name}: fit {e_fit:e} against CSF {e_csf:e}"
        );
    }
}

/// Basilisk's spurious-currents drop (Popinet 2009): D = 0.8 in the unit square, ρ = 1
/// in both phases, σ = 1, La = σρD/μ² = 12 000, here 32² cells (D/h = 25.6), walls.
fn drop_model(curvature: CurvatureMethod, n: usize) -> (TwoPhaseModel, Grid, f64) {
    let d = 0.8;
    let mu = (d / 12_000.0_f64).sqrt();
    let fluid = Fluid {
        density: 1.0,
        viscosity: mu,
    };
    let mix = Mixture {
        liquid: fluid,
        gas: fluid,
    };
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap();
    let gamma = disc_fractions(&g, [0.5, 0.5], 0.5 * d);
    let params = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m = TwoPhaseModel::geometric(
        &g,
        Boundaries::walls(&g),
        mix,
        params,
        GeometricParams::default(),
        &gamma,
    )
    .unwrap();
    m.set_surface_tension(SurfaceTension {
        coefficient: 1.0,
        curvature,
        ..SurfaceTension::default()
    })
    .unwrap();
    (m, g, 0.5 * d)
}

/// Mean pressure inside (r < R/2) minus outside (r > R + 4h).
fn laplace_jump(m: &TwoPhaseModel, g: &Grid, r: f64) -> f64 {
    let p = m.flow().pressure();
    let h = g.h(sluice_mesh::Axis::X);
    let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0.0, 0.0, 0.0);
    p.for_each_interior(|[i, j, k], v| {
        let x = g.cell_centre([i as usize, j as usize, k as usize]);
        let d = ((x.x - 0.5).powi(2) + (x.z - 0.5).powi(2)).sqrt();
        if d < 0.5 * r {
            pin += v;
            nin += 1.0;
        } else if d > r + 4.0 * h {
            pout += v;
            nout += 1.0;
        }
    });
    pin / nin - pout / nout
}

/// Balanced force (Francois et al. 2006, § 4.1): with the exact curvature 1/R the force
/// is the discrete gradient of σγ/R, so the drop stays at rest to the solver tolerance
/// and the pressure jump is σ/R to round-off.
#[test]
fn static_drop_with_exact_curvature_stays_at_rest() {
    let (mut m, g, r) = drop_model(CurvatureMethod::Prescribed(1.0 / 0.4), 32);
    let mut max_speed: f64 = 0.0;
    for _ in 0..20 {
        let dt = m.max_dt().min().min(1e-2);
        max_speed = max_speed.max(m.step(dt, &Forcing::default()).unwrap().flow.max_speed);
    }
    let dp = laplace_jump(&m, &g, r);
    println!(
        "exact curvature: max speed {max_speed:e}, Δp R/σ − 1 = {:e}",
        dp * r - 1.0
    );
    assert!(max_speed < 1e-9, "spurious speed {max_speed:e}");
    assert!((dp * r - 1.0).abs() < 1e-8, "Δp = {dp}");
}

/// CSF curvature: the Laplace jump Δp = σ/R within 1 % (2-D) once the pressure has
/// balanced the force (measured +0.11 % after 1 step, +0.11 % after 10); then the
/// spurious currents deform the drop (La = 12 000: little damping) and the jump drifts
/// (+1.5 % after 50 steps, asserted below 3 % as a guard). The largest speed over 50
/// steps, 3.5e-2 √(σ/ρD), is the CSF figure; its guard is 0.05.
#[test]
fn static_drop_csf_laplace_jump() {
    let (mut m, g, r) = drop_model(CurvatureMethod::default(), 32);
    let mut max_speed: f64 = 0.0;
    let mut limits = m.max_dt();
    assert_eq!(limits.capillary.name, "capillary");
    for step in 0..50 {
        limits = m.max_dt();
        let dt = limits.min();
        max_speed = max_speed.max(m.step(dt, &Forcing::default()).unwrap().flow.max_speed);
        if step == 9 {
            let dp = laplace_jump(&m, &g, r);
            assert!((dp * r - 1.0).abs() < 0.01, "Δp R/σ = {}", dp * r);
        }
    }
    let dp = laplace_jump(&m, &g, r);
    let scale = (1.0_f64 / 0.8).sqrt();
    println!(
        "CSF: max speed {:.3e} √(σ/ρD), Δp R/σ − 1 = {:.3e}, capillary Δt {:e}",
        max_speed / scale,
        dp * r - 1.0,
        limits.capillary.dt
    );
    assert!((dp * r - 1.0).abs() < 0.03, "Δp R/σ = {}", dp * r);
    assert!(max_speed / scale < 0.05, "spurious speed {max_speed:e}");
}

/// Height functions + balanced force, the drop of `static_drop_csf_laplace_jump` over
/// 50 steps: measured largest speed 4.6e-4 √(σ/ρD) (CSF: 3.5e-2), 3.4e-4 at step 50;
/// Laplace jump +0.32 % after 1 and 10 steps, +0.30 % after 50. The speed is not yet
/// the 1e-8 of Basilisk's end of run: the currents decay as the drop relaxes to its
/// discrete equilibrium over the viscous time D²/μ ≈ 36 000 steps (see the xtask case);
/// asserted: speed below 1e-3 (CSF's figure / 35) and the jump within 1 %.
#[test]
fn static_drop_height_function() {
    let (mut m, g, r) = drop_model(CurvatureMethod::HeightFunction, 32);
    let scale = (1.0_f64 / 0.8).sqrt();
    let mut max_speed: f64 = 0.0;
    for step in 0..50 {
        let dt = m.max_dt().min();
        let speed = m.step(dt, &Forcing::default()).unwrap().flow.max_speed / scale;
        max_speed = max_speed.max(speed);
        if step == 0 || step == 9 || step == 49 {
            let dp = laplace_jump(&m, &g, r);
            println!(
                "HF step {}: speed {speed:.3e} √(σ/ρD), Δp R/σ − 1 = {:.3e}",
                step + 1,
                dp * r - 1.0
            );
            assert!((dp * r - 1.0).abs() < 0.01, "Δp R/σ = {}", dp * r);
        }
    }
    println!("HF: max speed {max_speed:.3e} √(σ/ρD)");
    assert!(max_speed < 1e-3, "spurious speed {max_speed:e}");
}

/// σ = 0 (set explicitly) gives bit for bit the results of a model never given surface
/// tension, and no capillary limit.
#[test]
fn zero_surface_tension_changes_nothing() {
    let run = |set: bool| {
        let (_, g, _) = drop_model(CurvatureMethod::default(), 16);
        let gamma = CellField::from_fn(&g, |x| if x.z < 0.3 + 0.1 * x.x { 1.0 } else { 0.0 });
        let mix = common::WATER_AIR;
        let params = FlowParams {
            gravity: [0.0, 0.0, -9.81],
            ..FlowParams::default()
        };
        let mut m = TwoPhaseModel::geometric(
            &g,
            Boundaries::walls(&g),
            mix,
            params,
            GeometricParams::default(),
            &gamma,
        )
        .unwrap();
        if set {
            m.set_surface_tension(SurfaceTension::csf(0.0)).unwrap();
        }
        assert_eq!(m.max_dt().capillary.dt, f64::INFINITY);
        for _ in 0..10 {
            m.step(1e-3, &Forcing::default()).unwrap();
        }
        let u = m.flow().velocity();
        (
            u.x.data().to_vec(),
            u.z.data().to_vec(),
            m.flow().pressure().data().to_vec(),
            m.liquid_fraction().data().to_vec(),
        )
    };
    assert_eq!(run(false), run(true));
}

/// `Δt = sqrt((ρ_l + ρ_g) h³ / (4πσ))` (Brackbill et al. 1992).
#[test]
fn capillary_limit_formula() {
    let mix = common::WATER_AIR;
    let (h, sigma) = (1e-3, 0.072);
    let dt = capillary_dt(&mix, sigma, h);
    assert!((dt - (1001.0 * 1e-9 / (4.0 * PI * 0.072)).sqrt()).abs() < 1e-15);
    assert!((dt - 1.0518e-3).abs() < 1e-7, "{dt}");
    assert_eq!(capillary_dt(&mix, 0.0, h), f64::INFINITY);
    assert!(SurfaceTension::csf(-1.0).validate().is_err());
}

/// The interface tolerance: a fraction of 1e-8 beside a circle is debris for the
/// default 1e-6 and an interface cell for the geometric scheme's 1e-10, and each
/// scheme hands its own to the surface force (geometric 1e-10: at 1e-6 the 3-D static
/// drop's currents stayed at 1e-6 instead of decaying below 1e-9, case
/// `interface/static-drop`; algebraic 1e-2: at 1e-6 its tails spoilt the rising bubble,
/// case `interface/rising-bubble`).
#[test]
fn interface_tolerance_follows_the_scheme() {
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / 32.0, 1.0], [32, 1, 32]).unwrap();
    let mut gamma = disc_fractions(&g, [0.5, 0.5], 0.3);
    assert_eq!(
        gamma.get(16, 0, 27),
        0.0,
        "the cell above the circle is empty"
    );
    gamma.set(16, 0, 27, 1e-8);
    let b = Boundaries::walls(&g);
    let count = |tol: f64| {
        let mut hf = HeightCurvature::new(&g).with_tolerance(tol);
        hf.compute(&gamma, &b, 0.0).unwrap();
        hf.stats().interface_cells
    };
    assert_eq!(count(1e-10), count(1e-6) + 1);
    assert_eq!(
        HeightCurvature::new(&g).tolerance(),
        sluice_vof::surface_tension::height::INTERFACE_TOLERANCE
    );

    let (m, _, _) = drop_model(CurvatureMethod::HeightFunction, 32);
    let force = m.surface_force().unwrap();
    assert_eq!(
        force.interface_tolerance(),
        m.scheme().interface_tolerance()
    );
    assert_eq!(
        force.interface_tolerance(),
        sluice_vof::interface::geometric::SHARP_INTERFACE_TOLERANCE
    );
    let mut alg = TwoPhaseModel::algebraic(
        &g,
        Boundaries::walls(&g),
        *m.mixture(),
        FlowParams::default(),
        sluice_vof::AlgebraicParams::default(),
        &gamma,
    )
    .unwrap();
    alg.set_surface_tension(SurfaceTension {
        coefficient: 1.0,
        curvature: CurvatureMethod::HeightFunction,
        ..SurfaceTension::default()
    })
    .unwrap();
    assert_eq!(
        alg.surface_force().unwrap().interface_tolerance(),
        sluice_vof::interface::SMEARED_INTERFACE_TOLERANCE
    );
    let err = sluice_vof::surface_tension::SurfaceForce::new(
        &g,
        SurfaceTension {
            coefficient: 1.0,
            curvature: CurvatureMethod::HeightFunction,
            ..SurfaceTension::default()
        },
    )
    .unwrap()
    .with_interface_tolerance(0.7)
    .unwrap_err()
    .to_string();
    assert!(err.contains("interface tolerance 0.7"), "{err}");
}

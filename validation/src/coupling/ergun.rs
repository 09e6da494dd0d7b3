//! Air through a fixed bed of 2.5 mm beads (ε ≈ 0.4): the pressure gradient against
//! Ergun (1952).

use super::*;

/// Ergun (1952): the pressure gradient (Pa/m) of superficial speed `u` through a bed of
/// void fraction `eps` and bead diameter `d`.
pub(crate) fn ergun_gradient(u: f64, eps: f64, d: f64, rho: f64, mu: f64) -> f64 {
    let s = 1.0 - eps;
    150.0 * mu * u * s * s / (eps.powi(3) * d * d) + 1.75 * rho * u * u * s / (eps.powi(3) * d)
}

/// The Ergun pressure gradient of a bed whose cells have the void fractions `columns`
/// (one list per vertical column of cells): each column carries its own superficial
/// speed through its cells in series (their gradients averaged), the columns share one
/// gradient in parallel, and their speeds average to `u`. A narrow bed is looser at its
/// walls, where more of the flow passes: Ergun at the mean ε would overstate the gradient.
pub(super) fn ergun_columns(u: f64, columns: &[Vec<f64>], d: f64, rho: f64, mu: f64) -> f64 {
    let column_gradient = |uc: f64, col: &[f64]| {
        col.iter()
            .map(|&e| ergun_gradient(uc, e, d, rho, mu))
            .sum::<f64>()
            / col.len() as f64
    };
    // The speed a column carries at gradient `g`, by bisection (Ergun grows with speed).
    let speed = |g: f64, col: &[f64]| {
        let (mut lo, mut hi) = (0.0, 100.0 * u);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if column_gradient(mid, col) > g {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let mean_speed =
        |g: f64| columns.iter().map(|c| speed(g, c)).sum::<f64>() / columns.len() as f64;
    let (mut lo, mut hi) = (0.0, 100.0 * column_gradient(u, &columns[0]).max(1.0));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mean_speed(mid) > u {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

pub(super) fn ergun(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/beds/bed_E6e10.csv.gz"
    );
    let bed = read_bed(path).map_err(e)?;
    // The spout bed's packing (LIGGGHTS, E = 6e10 Pa, 0.15 × 0.015 m, top at 0.150 m):
    // its first 5 cm across x, whose side at x = 0.05 m is cut through the packing and
    // made a free-slip wall of the fluid.
    let (centres, radii): (Vec<Vec3>, Vec<f64>) = bed
        .iter()
        .filter(|p| p.position.x < 0.05)
        .map(|p| (p.position, 0.5 * p.diameter))
        .unzip();
    let d = bed[0].diameter;
    let h = 5e-3;
    // A 2 cm plenum under the bed: the inlet's face must see ε = 1, or its speed is an
    // interstitial one and the superficial speed through the bed only εU.
    let g = Grid::from_extent([0.0, 0.0, -0.02], [0.05, 0.015, 0.25], [10, 3, 54]).map_err(e)?;
    let air = Fluid {
        density: 1.205,
        viscosity: 1.81e-5,
    };
    let speeds: &[f64] = match mode {
        Mode::Quick => &[0.4, 1.0],
        Mode::Full => &[0.2, 0.4, 0.6, 0.8, 1.0, 1.2],
    };
    let mut beads = world(2526.0, Vec3::zeros())?;
    for (c, r) in centres.iter().zip(&radii) {
        beads
            .add_particle(ParticleSpec::at_rest(*c, *r, 0))
            .map_err(e)?;
    }
    // The measuring window: rows 10..28 (z = 0.03 to 0.12 m), away from the inlet and the
    // bed's top at 0.150 m; its mean ε from the exact-overlap void fraction (rows k0..=k1
    // hold the cells whose centres span the window).
    let (k0, k1) = (10isize, 28isize);
    let mut laws_points: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut reference = Vec::new();
    // The Ergun law is checked; the paper's law is reported beside it (full mode).
    let labels: &[&str] = match mode {
        Mode::Quick => &["GidaspowErgunWenYu"],
        Mode::Full => &["GidaspowErgunWenYu", "DuPlessisMasliyah"],
    };
    for &label in labels {
        let mut points = Vec::new();
        for &u in speeds {
            let b = up_flow_column(&g, PatchKind::FreeSlipWall, TimeFunction::Constant(u), 0.0)?;
            let mut flow = FlowModel::new(&g, b, air, FlowParams::default()).map_err(e)?;
            let view = FluidView {
                flow: &flow,
                liquid_fraction: None,
            };
            let mut coupler = UnresolvedCoupler::new(
                CouplingParams {
                    void_fraction: VoidFractionMethod::Smoothed { bandwidth: 3.0 * d },
                    forces: Forces {
                        pressure_gradient: true,
                        added_mass: None,
                        capillary: None,
                        lift: false,
                    },
                    ..params(match label {
                        "GidaspowErgunWenYu" => Box::new(GidaspowErgunWenYu),
                        _ => Box::new(DuPlessisMasliyah),
                    })
                },
                view,
            )
            .map_err(e)?;
            let [nx, ny, _] = g.cells();
            let mean = |k: isize, f: &CellField| {
                let mut s = 0.0;
                for j in 0..ny as isize {
                    for i in 0..nx as isize {
                        s += f.get(i, j, k);
                    }
                }
                s / (nx * ny) as f64
            };
            // The bed is held: particles → fluid each step, no DEM step, at the flow's own
            // step; steady when the window's pressure gradient changes by less than 1e-5
            // over 100 steps (the drag's relaxation time ρε/β is under 1 ms).
            let mut last = f64::NAN;
            let mut gradient = f64::NAN;
            let mut steady = false;
            for s in 1..=20_000 {
                let view = FluidView {
                    flow: &flow,
                    liquid_fraction: None,
                };
                let dt = flow.max_dt().min().min(2e-3);
                coupler.to_fluid(&beads, view, dt).map_err(e)?;
                flow.step(dt, &coupler.forcing()).map_err(e)?;
                if s % 100 == 0 {
                    let p = flow.pressure();
                    gradient = (mean(k0, p) - mean(k1, p)) / ((k1 - k0) as f64 * h);
                    if ((gradient - last) / gradient).abs() < 1e-5 {
                        steady = true;
                        break;
                    }
                    last = gradient;
                }
            }
            if !steady {
                return Err(format!(
                    "{label}, U = {u} m/s: the flow through the bed did not settle"
                ));
            }
            let eps = coupler.void_fraction().expect("two-way");
            let eps_mean = (k0..=k1).map(|k| mean(k, eps)).sum::<f64>() / (k1 - k0 + 1) as f64;
            let columns: Vec<Vec<f64>> = (0..ny as isize)
                .flat_map(|j| (0..nx as isize).map(move |i| (i, j)))
                .map(|(i, j)| (k0..=k1).map(|k| eps.get(i, j, k)).collect())
                .collect();
            let expected = ergun_columns(u, &columns, d, air.density, air.viscosity);
            let rel = gradient / expected - 1.0;
            points.push((u, gradient));
            if label == "GidaspowErgunWenYu" {
                reference.push((u, expected));
                out.metrics.push(Metric::info(
                    format!("U = {u} m/s: Ergun at the mean ε against the columns' Ergun"),
                    ergun_gradient(u, eps_mean, d, air.density, air.viscosity) / expected - 1.0,
                    "1",
                    "the wall effect of a bed 6 beads deep: looser near the walls",
                ));
                out.metrics.push(
                    Metric::new(
                        Kind::Reference,
                        format!("U = {u} m/s, Ergun law: dp/dz error (bed ε = {eps_mean:.3})"),
                        rel,
                        "1",
                        "Ergun (1952) cell by cell, columns in parallel (validation/umf_ergun_glass_2p5mm_air.csv gives its U_mf form)",
                    )
                    .reference(0.0)
                    .lower(-0.05)
                    .upper(0.05),
                );
            } else {
                out.metrics.push(Metric::info(
                    format!("U = {u} m/s, Du Plessis–Masliyah: dp/dz against Ergun"),
                    rel,
                    "1",
                    "the paper's law: larger viscous and inertial coefficients than Ergun (A = 185 vs 150 at ε = 0.4)",
                ));
            }
        }
        laws_points.push((label.to_string(), points));
    }
    let mut series: Vec<Series> = laws_points
        .into_iter()
        .map(|(label, points)| Series {
            label,
            points,
            line: true,
        })
        .collect();
    series.push(Series {
        label: "Ergun (1952)".into(),
        points: reference,
        line: false,
    });
    out.charts.push(Chart {
        name: "pressure-gradient".into(),
        title: "pressure gradient through a fixed bed of 2.5 mm glass in air".into(),
        x_label: "superficial speed U [m/s]".into(),
        y_label: "−dp/dz [Pa/m]".into(),
        log: false,
        series,
    });
    Ok(out)
}

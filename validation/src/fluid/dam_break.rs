//! The dam break of Martin & Moyce (1952), n² = 2: the tank, the runs, the surge front
//! and residual height against the paper's Tables 2 and 6.

use super::*;

/// Martin & Moyce (1952), Table 2: surge front Z = z/a against T = t√(2g/a), n² = 2.
pub(super) const MM_FRONT: &str =
    include_str!("../../martin_moyce_1952_n2sq2_surge_front_table2.csv");

/// Martin & Moyce (1952), Table 6: residual height H = h/(2a) against τ = t√(g/a).
pub(super) const MM_HEIGHT: &str =
    include_str!("../../martin_moyce_1952_n2sq2_residual_height_table6.csv");

/// Martin & Moyce's residual heights, (τ, H) pairs of Table 6.
pub(crate) fn martin_moyce_height() -> Result<Vec<(f64, f64)>, String> {
    Table::parse(
        "martin_moyce_1952_n2sq2_residual_height_table6.csv",
        MM_HEIGHT,
    )?
    .points()
}

/// One dam-break run: the front and residual-height histories in the paper's units.
pub(crate) struct DamRun {
    /// Cells across the column width a.
    pub cells_per_a: usize,
    /// Front Z = x/a against T = t√(2g/a).
    pub front: Vec<(f64, f64)>,
    /// Residual height H = h/(2a) against τ = t√(g/a).
    pub height: Vec<(f64, f64)>,
    /// Relative liquid-volume drift at the end.
    pub drift: f64,
    /// Steps taken.
    pub steps: u64,
    /// Cells of the grid.
    pub cells: usize,
    /// Wall time of the stepping (s).
    pub seconds: f64,
    /// Wall time inside the pressure solves (s).
    pub pressure_seconds: f64,
    /// CG iterations of all the pressure solves.
    pub pressure_iterations: usize,
}

/// The column width a of Martin & Moyce's n² = 2 case (m).
pub(crate) const DAM_A: f64 = 0.05715;

/// The surge-front position x (m) on a floor row of `n` cells of size `h` whose γ is
/// `gamma(i)`: the last cell with γ > 0.5 and the γ = 0.5 crossing interpolated between
/// its centre and the next, `x = x_i + h (γ_i − 0.5)/(γ_i − γ_{i+1})`.
pub(crate) fn floor_front(n: usize, h: f64, gamma: impl Fn(usize) -> f64) -> f64 {
    let mut x = 0.0;
    for i in 0..n {
        let gi = gamma(i);
        if gi > 0.5 {
            x = if i + 1 < n {
                (i as f64 + 0.5) * h + h * (gi - 0.5) / (gi - gamma(i + 1))
            } else {
                n as f64 * h
            };
        }
    }
    x
}

/// Martin & Moyce's Table 2 (front) as (T, Z).
pub(crate) fn martin_moyce_front() -> Result<Vec<(f64, f64)>, String> {
    Table::parse("martin_moyce_1952_n2sq2_surge_front_table2.csv", MM_FRONT)?.points()
}

/// The surface tension of water against air at 20 °C (N m⁻¹): 72.74 mN/m rounded, the
/// IAPWS correlation of Vargaftik, Volkov & Voljak (1983, J. Phys. Chem. Ref. Data
/// 12:817).
pub(crate) const WATER_AIR_SIGMA: f64 = 0.0728;

/// The dam breaks' tank on grid `g`: no-slip walls with a pressure outlet on top, water
/// (998.2 kg/m³, 1 mPa s) under air (1.2 kg/m³, 18.5 µPa s), gravity, CFL 0.3, and
/// the surface tension of water against air ([`WATER_AIR_SIGMA`]) with height-function
/// curvature and neutral (90°) walls.
///
/// Surface tension matters at the surge's nose, a few millimetres thick, where the
/// Bond number `ρ g d²/σ` is of order one: without it the front runs 2.6 % faster than
/// Martin & Moyce's at a/40 (dZ/dT 1.358 against 1.324), with it 0.3 % (1.328).
pub(crate) fn dam_break_setup(
    g: &Grid,
) -> Result<(Boundaries, Mixture, FlowParams, SurfaceTension), String> {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(g, d, Vec::new()).map_err(|e| e.to_string())?;
    let mixture = Mixture {
        liquid: Fluid {
            density: 998.2,
            viscosity: 1.0e-3,
        },
        gas: Fluid {
            density: 1.2,
            viscosity: 1.85e-5,
        },
    };
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        cfl: DAM_CFL,
        ..FlowParams::default()
    };
    let surface = SurfaceTension {
        curvature: CurvatureMethod::HeightFunction,
        ..SurfaceTension::csf(WATER_AIR_SIGMA)
    };
    Ok((b, mixture, params, surface))
}

/// Which interface scheme a two-phase run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scheme {
    /// The paper's compression scheme (C_γ = 1, MULES).
    Algebraic,
    /// PLIC with ELVIRA normals, Weymouth–Yue split advection.
    Geometric,
}

impl Scheme {
    /// `algebraic` or `geometric`, for labels.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Scheme::Algebraic => "algebraic",
            Scheme::Geometric => "geometric",
        }
    }

    /// The two-phase model of this scheme on grid `g` from the liquid fraction `gamma`:
    /// the algebraic scheme with its default parameters, or the geometric one with
    /// ELVIRA normals.
    pub(crate) fn model(
        self,
        g: &Grid,
        b: Boundaries,
        mixture: Mixture,
        params: FlowParams,
        gamma: &CellField,
    ) -> Result<TwoPhaseModel, String> {
        match self {
            Scheme::Algebraic => {
                TwoPhaseModel::algebraic(g, b, mixture, params, AlgebraicParams::default(), gamma)
            }
            Scheme::Geometric => TwoPhaseModel::geometric(
                g,
                b,
                mixture,
                params,
                GeometricParams {
                    normal: NormalMethod::Elvira,
                    ..GeometricParams::default()
                },
                gamma,
            ),
        }
        .map_err(|e| e.to_string())
    }
}

/// Water column a wide and 2a high at the left wall of a tank 8a × 2.5a (the geometry
/// of `examples/dam-break-2d.ron`: water 998.2 kg/m³, air 1.2 kg/m³, walls, pressure
/// outlet on top, CFL 0.3, Δt ≤ 1 ms), a/`cells_per_a` cells, to time `t_end`.
///
/// Front: [`floor_front`] on the floor row. Residual height: `Σ_k γ h` in the column at
/// the left wall.
pub(crate) fn run_dam_break(
    cells_per_a: usize,
    t_end: f64,
    scheme: Scheme,
) -> Result<DamRun, String> {
    run_dam_break_at(cells_per_a, t_end, scheme, DAM_CFL)
}

/// The advective Courant number of the dam-break runs.
pub(crate) const DAM_CFL: f64 = 0.3;

/// [`run_dam_break`] at advective Courant number `cfl`.
pub(crate) fn run_dam_break_at(
    cells_per_a: usize,
    t_end: f64,
    scheme: Scheme,
    cfl: f64,
) -> Result<DamRun, String> {
    let a = DAM_A;
    let h = a / cells_per_a as f64;
    let (nx, nz) = (8 * cells_per_a, (2.5 * cells_per_a as f64).round() as usize);
    let g = Grid::from_extent([0.0; 3], [nx as f64 * h, 0.01, nz as f64 * h], [nx, 1, nz])
        .map_err(|e| e.to_string())?;
    let gamma = CellField::from_fn(&g, |x| if x.x < a && x.z < 2.0 * a { 1.0 } else { 0.0 });
    let (b, mixture, mut params, surface) = dam_break_setup(&g)?;
    params.cfl = cfl;
    let mut m = scheme.model(&g, b, mixture, params, &gamma)?;
    m.set_surface_tension(surface).map_err(|e| e.to_string())?;
    let v0 = m.liquid_volume();
    let mut control = TimeStepControl::new(1e-3, 1.2);
    let (t_front, t_height) = ((2.0 * 9.81 / a).sqrt(), (9.81 / a).sqrt());
    let mut front = vec![(0.0, 1.0)];
    let mut height = vec![(0.0, 1.0)];
    let start = Instant::now();
    let mut pressure_seconds = 0.0;
    let mut pressure_iterations = 0;
    while m.time() < t_end {
        let dt = control.next(&m.max_dt().all());
        let info = m
            .step(dt, &Forcing::default())
            .map_err(|e| format!("{cells_per_a} cells per a: {e}"))?;
        pressure_seconds += info.flow.pressure.seconds;
        pressure_iterations += info.flow.pressure.iterations;
        let gm = m.liquid_fraction();
        let x = floor_front(nx, h, |i| gm.get(i as isize, 0, 0));
        let mut col = 0.0;
        for k in 0..nz {
            col += gm.get(0, 0, k as isize) * h;
        }
        front.push((m.time() * t_front, x / a));
        height.push((m.time() * t_height, col / (2.0 * a)));
    }
    Ok(DamRun {
        cells_per_a,
        front,
        height,
        drift: ((m.liquid_volume() - v0) / v0).abs(),
        steps: m.flow().steps(),
        cells: nx * nz,
        seconds: start.elapsed().as_secs_f64(),
        pressure_seconds,
        pressure_iterations,
    })
}

/// Mean |sim − ref| over the reference points with x ≤ `x_max`, the simulation shifted
/// by `shift` along x (its point (x, y) plotted at x + shift).
pub(crate) fn mean_deviation(
    sim: &[(f64, f64)],
    reference: &[(f64, f64)],
    shift: f64,
    x_max: f64,
) -> f64 {
    let (mut sum, mut n) = (0.0, 0.0);
    for &(x, y) in reference.iter().filter(|p| p.0 <= x_max) {
        let xs = x - shift;
        let v = if xs <= 0.0 { sim[0].1 } else { interp(sim, xs) };
        sum += (v - y).abs();
        n += 1.0;
    }
    sum / n
}

/// The window of T over which the surge front's speed is fitted: after the collapse
/// (the front has left the column's foot by T ≈ 1.5) and before it nears the far wall.
pub(crate) const FRONT_SPEED_WINDOW: (f64, f64) = (1.5, 3.0);

/// The least-squares slope dZ/dT of the points of `front` with T in
/// [`FRONT_SPEED_WINDOW`]: the surge front's speed in Martin & Moyce's units, which does
/// not depend on when the gate opened (the time shift moves the curve, not its slope).
pub(crate) fn front_speed(front: &[(f64, f64)]) -> f64 {
    let (lo, hi) = FRONT_SPEED_WINDOW;
    let pts: Vec<(f64, f64)> = front
        .iter()
        .copied()
        .filter(|p| p.0 >= lo && p.0 <= hi)
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// The time shift in [0, 0.5] (steps of 0.005) that minimises the mean front deviation
/// over the points with T ≤ 3, and that deviation: how far the simulated front is from
/// the experiment once the gate's opening time is fitted rather than assumed.
pub(crate) fn best_shift(sim: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64) {
    (0..=100)
        .map(|k| {
            let s = 0.005 * k as f64;
            (s, mean_deviation(sim, reference, s, 3.0))
        })
        .fold((0.0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b })
}

pub(super) fn dam_break(mode: Mode) -> Result<Outcome, String> {
    // Window: the reference tables extend to T = 3.33 (front) and τ = 7.4 (height);
    // the front is compared for T ≤ 3 (before it nears the far wall at Z = 8) and the
    // height for τ ≤ 3 (before the reflected surge returns).
    let (sizes, t_end): (&[usize], f64) = match mode {
        Mode::Quick => (&[5, 10], 0.24),
        Mode::Full => (&[10, 20, 40], 0.24),
    };
    let front_ref = martin_moyce_front()?;
    let height_ref = martin_moyce_height()?;
    let shift = 0.175;
    let tau_shift = shift / 2f64.sqrt();
    let src_front = "Martin & Moyce (1952) Table 2, n² = 2, T = t√(2g/a) ≤ 3";
    let src_height = "Martin & Moyce (1952) Table 6, n² = 2, τ = t√(g/a) ≤ 3";
    let mut runs = Vec::new();
    for &c in sizes {
        runs.push(run_dam_break(c, t_end, Scheme::Algebraic)?);
    }
    let mut metrics = Vec::new();
    let finest = runs.len() - 1;
    for (idx, r) in runs.iter().enumerate() {
        let tag = format!("a{}", r.cells_per_a);
        let dz_raw = mean_deviation(&r.front, &front_ref, 0.0, 3.0);
        let dz_shift = mean_deviation(&r.front, &front_ref, shift, 3.0);
        let dh_raw = mean_deviation(&r.height, &height_ref, 0.0, 3.0);
        let dh_shift = mean_deviation(&r.height, &height_ref, tau_shift, 3.0);
        metrics.push(Metric::info(
            format!("{tag}-mean-dZ-raw"),
            dz_raw,
            "1",
            src_front,
        ));
        let m = Metric::new(
            Kind::Reference,
            format!("{tag}-mean-dZ-shifted"),
            dz_shift,
            "1",
            src_front,
        )
        .reference(0.0);
        // Window 0.05 at the finest grid, the project's goal. Measured a/10, a/20, a/40:
        // 0.033, 0.041, 0.044; interFoam on the same case with the same σ (`cargo xtask
        // bench fluid/interfoam`) 0.046, 0.043, 0.043 at its tutorial's Courant number 1.
        // Without surface tension the front ran ahead of the experiment, the further the
        // finer the grid: 0.046, 0.075, 0.085. The table's Z values are read on a 1/9
        // grid (±0.056 a point).
        metrics.push(if idx == finest { m.upper(0.05) } else { m });
        let speed = front_speed(&r.front);
        let speed_ref = front_speed(&front_ref);
        let m = Metric::new(
            Kind::Reference,
            format!("{tag}-front-speed"),
            speed,
            "1",
            "Martin & Moyce (1952) Table 2: least-squares dZ/dT over 1.5 ≤ T ≤ 3",
        )
        .reference(speed_ref);
        // Window ±5 % at the finest grid: the table's Z is read on a 1/9 grid, which
        // leaves the slope of its nine points over ΔT = 1.5 uncertain by about 3 %. The
        // speed does not depend on the gate's opening time, so it tests the flow where
        // the shifted error mostly tests the shift. Measured at a/10, a/20, a/40: 1.328,
        // 1.322, 1.328 against the experiment's 1.324 (+0.3 %, −0.2 %, +0.3 %); without
        // surface tension 1.345, 1.339, 1.358 (+1.6 %, +1.1 %, +2.6 %). With the shift
        // fitted, sluice's mean |ΔZ| is 0.027, 0.032, 0.032 (shifts 0.19, 0.195, 0.20,
        // near the customary 0.175).
        metrics.push(if idx == finest {
            m.lower(0.95 * speed_ref).upper(1.05 * speed_ref)
        } else {
            m
        });
        let (s_best, dz_best) = best_shift(&r.front, &front_ref);
        metrics.push(Metric::info(
            format!("{tag}-best-shift"),
            s_best,
            "1",
            "the T shift in [0, 0.5] that minimises the mean |dZ| for T ≤ 3",
        ));
        metrics.push(Metric::info(
            format!("{tag}-mean-dZ-best-shift"),
            dz_best,
            "1",
            src_front,
        ));
        metrics.push(Metric::info(
            format!("{tag}-mean-dH-raw"),
            dh_raw,
            "1",
            src_height,
        ));
        metrics.push(Metric::info(
            format!("{tag}-mean-dH-shifted"),
            dh_shift,
            "1",
            src_height,
        ));
        metrics.push(
            Metric::new(
                Kind::Conservation,
                format!("{tag}-liquid-volume-drift"),
                r.drift,
                "1",
                "Σ γV conserved: closed walls, gas-only outlet",
            )
            .reference(0.0)
            .upper(1e-6),
        );
        metrics.push(Metric::info(
            format!("{tag}-steps"),
            r.steps as f64,
            "1",
            "adaptive Δt, CFL 0.3",
        ));
        metrics.push(Metric::info(
            format!("{tag}-seconds"),
            r.seconds,
            "s",
            "wall time",
        ));
        metrics.push(Metric::info(
            format!("{tag}-cell-steps-per-s"),
            r.cells as f64 * r.steps as f64 / r.seconds,
            "1/s",
            "speed",
        ));
    }
    let last = &runs[finest];
    let mut front_series: Vec<Series> = runs
        .iter()
        .map(|r| Series {
            label: format!("sluice a/{}", r.cells_per_a),
            points: r.front.iter().copied().filter(|p| p.0 <= 3.5).collect(),
            line: true,
        })
        .collect();
    front_series.push(Series {
        label: format!("sluice a/{}, T + 0.175", last.cells_per_a),
        points: last
            .front
            .iter()
            .map(|&(t, z)| (t + shift, z))
            .filter(|p| p.0 <= 3.5)
            .collect(),
        line: true,
    });
    front_series.push(Series {
        label: "Martin & Moyce 1952".into(),
        points: front_ref.clone(),
        line: false,
    });
    let mut height_series: Vec<Series> = runs
        .iter()
        .map(|r| Series {
            label: format!("sluice a/{}", r.cells_per_a),
            points: r.height.clone(),
            line: true,
        })
        .collect();
    height_series.push(Series {
        label: format!("sluice a/{}, τ + 0.175/√2", last.cells_per_a),
        points: last
            .height
            .iter()
            .map(|&(t, z)| (t + tau_shift, z))
            .collect(),
        line: true,
    });
    height_series.push(Series {
        label: "Martin & Moyce 1952".into(),
        points: height_ref.into_iter().filter(|p| p.0 <= 3.5).collect(),
        line: false,
    });
    Ok(Outcome {
        metrics,
        charts: vec![
            Chart {
                name: "dam-break-front".into(),
                title: "dam break n² = 2: surge front".into(),
                x_label: "T = t √(2g/a)".into(),
                y_label: "Z = x/a".into(),
                log: false,
                series: front_series,
            },
            Chart {
                name: "dam-break-height".into(),
                title: "dam break n² = 2: residual height".into(),
                x_label: "τ = t √(g/a)".into(),
                y_label: "H = h/(2a)".into(),
                log: false,
                series: height_series,
            },
        ],
    })
}

//! Verification and validation cases of sluice-vof's incompressible flow solver: plane
//! Poiseuille flow (observed order), the lid-driven cavity against Ghia, Ghia & Shin
//! (1982), the iteration counts and times of the pressure preconditioners; and the
//! two-phase cases: hydrostatic water under air at a density ratio of 1000, and the
//! dam break of Martin & Moyce (1952).

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{Axis, Boundaries, CellField, FaceVelocity, Grid, PatchKind, Side, Vec3};
use sluice_vof::{
    AlgebraicParams, CurvatureMethod, FlowModel, FlowParams, Fluid, Forcing, GeometricParams,
    Mixture, NormalMethod, PcgSolver, PoissonOperator, PreconditionerKind, PressureSolver,
    SolveParams, SurfaceTension, TimeStepControl, TwoPhaseModel,
};

use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};

/// The table of Ghia, Ghia & Shin (1982), see the file's header.
const GHIA: &str = include_str!("../../../validation/ghia1982_cavity.csv");
/// Martin & Moyce (1952), Table 2: surge front Z = z/a against T = t√(2g/a), n² = 2.
const MM_FRONT: &str =
    include_str!("../../../validation/martin_moyce_1952_n2sq2_surge_front_table2.csv");
/// Martin & Moyce (1952), Table 6: residual height H = h/(2a) against τ = t√(g/a).
pub(crate) const MM_HEIGHT: &str =
    include_str!("../../../validation/martin_moyce_1952_n2sq2_residual_height_table6.csv");

/// The fluid cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "fluid/poiseuille",
            description: "plane channel flow periodic in x driven by a body force, walls at z: observed order of the L2 velocity error",
            quick: true,
            run: poiseuille,
        },
        Case {
            name: "fluid/cavity",
            description: "lid-driven cavity at Re 100 (and 1000) to steady state against the centre-line velocities of Ghia, Ghia & Shin (1982)",
            quick: true,
            run: cavity,
        },
        Case {
            name: "fluid/pressure-solver",
            description: "CG iterations and time with Jacobi and multigrid preconditioners from 64² to 512² and 32³ to 96³",
            quick: true,
            run: pressure_solver,
        },
        Case {
            name: "fluid/hydrostatic",
            description: "water under air at rest (density ratio 1000), closed box and pressure outlet on top, 1000 steps: largest speed and hydrostatic pressure",
            quick: true,
            run: hydrostatic,
        },
        Case {
            name: "fluid/dam-break-2d",
            description: "Martin & Moyce (1952) dam break, n² = 2, water under air with surface tension: surge front and residual height at three resolutions, raw and with the customary T + 0.175 shift",
            quick: true,
            run: dam_break,
        },
    ]
}

const WATER: Fluid = Fluid {
    density: 1000.0,
    viscosity: 1e-3,
};

/// Steady plane Poiseuille flow on `nz` cells across the channel: relative L2 error.
fn poiseuille_error(nz: usize) -> Result<f64, String> {
    let h = 0.01;
    let g = Grid::from_extent([0.0; 3], [4.0 * h / nz as f64, 1e-3, h], [4, 1, nz])
        .map_err(|e| e.to_string())?;
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::Periodic;
    d[Side::XMax as usize] = PatchKind::Periodic;
    let b = Boundaries::new(&g, d, Vec::new()).map_err(|e| e.to_string())?;
    let accel = 1e-3;
    let params = FlowParams {
        gravity: [accel, 0.0, 0.0],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, params).map_err(|e| e.to_string())?;
    let nu = WATER.viscosity / WATER.density;
    let exact = |z: f64| accel / (2.0 * nu) * z * (h - z);
    let umax = exact(h / 2.0);
    let u0 = FaceVelocity::from_fn(&g, |x| Vec3::new(0.5 * exact(x.z), 0.0, 0.0));
    flow.set_velocity(&u0).map_err(|e| e.to_string())?;
    let mut steady = false;
    for _ in 0..2_000_000 {
        let dt = flow.max_dt().min();
        let info = flow
            .step(dt, &Forcing::default())
            .map_err(|e| e.to_string())?;
        // Steady when the acceleration over a viscous time is below 1e-7 of the speed.
        if info.max_acceleration * (h * h / nu) < 1e-7 * umax {
            steady = true;
            break;
        }
    }
    if !steady {
        return Err(format!(
            "Poiseuille flow on {nz} cells did not reach steady state"
        ));
    }
    let mut sum = 0.0;
    for k in 0..nz {
        let z = g.centre_coordinate(Axis::Z, k);
        let e = flow.velocity().x.get(0, 0, k as isize) - exact(z);
        sum += e * e;
    }
    Ok((sum / nz as f64).sqrt() / umax)
}

fn poiseuille(mode: Mode) -> Result<Outcome, String> {
    let sizes: &[usize] = match mode {
        Mode::Quick => &[8, 16, 32],
        Mode::Full => &[8, 16, 32, 64],
    };
    let mut errors = Vec::new();
    for &n in sizes {
        errors.push((n as f64, poiseuille_error(n)?));
    }
    let mut metrics = Vec::new();
    let mut lowest = f64::INFINITY;
    for w in errors.windows(2) {
        let order = (w[0].1 / w[1].1).ln() / (w[1].0 / w[0].0).ln();
        lowest = lowest.min(order);
        metrics.push(Metric::info(
            format!("order-{}-{}", w[0].0, w[1].0),
            order,
            "1",
            "log(e_coarse/e_fine)/log 2",
        ));
    }
    for &(n, e) in &errors {
        metrics.push(Metric::info(
            format!("l2-error-{n}"),
            e,
            "1",
            "‖u − u_exact‖₂/u_max, u_exact = g z (H − z)/(2ν)",
        ));
    }
    metrics.insert(
        0,
        Metric::new(
            "observed-order-min",
            lowest,
            "1",
            "second-order MAC discretisation; exact profile g z (H − z)/(2ν)",
        )
        .reference(2.0)
        .lower(1.8),
    );
    let chart = Chart {
        name: "poiseuille-error".into(),
        title: "plane Poiseuille flow: L2 error of u".into(),
        x_label: "cells across the channel".into(),
        y_label: "relative L2 error".into(),
        log: true,
        series: vec![
            Series {
                label: "sluice-vof".into(),
                points: errors.clone(),
                line: true,
            },
            Series {
                label: "slope 2".into(),
                points: errors
                    .iter()
                    .map(|&(n, _)| (n, errors[0].1 * (errors[0].0 / n).powi(2)))
                    .collect(),
                line: true,
            },
        ],
    };
    Ok(Outcome {
        metrics,
        charts: vec![chart],
    })
}

/// Ghia's points for a component (`"u"` or `"v"`) and Reynolds number: (coordinate, value).
fn ghia(component: &str, re: u32) -> Result<Vec<(f64, f64)>, String> {
    let mut out = Vec::new();
    for line in GHIA.lines() {
        if line.starts_with('#') || line.starts_with("component") || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 4 {
            return Err(format!("bad line in ghia1982_cavity.csv: {line}"));
        }
        let parse = |s: &str| s.trim().parse::<f64>().map_err(|e| format!("{s}: {e}"));
        if f[0] == component && f[1].trim() == re.to_string() {
            out.push((parse(f[2])?, parse(f[3])?));
        }
    }
    if out.is_empty() {
        return Err(format!("no Ghia data for {component} at Re {re}"));
    }
    Ok(out)
}

/// Linear interpolation in sorted samples.
pub(crate) fn interp(samples: &[(f64, f64)], x: f64) -> f64 {
    for w in samples.windows(2) {
        if x >= w[0].0 && x <= w[1].0 {
            let s = (x - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    samples.last().map_or(0.0, |p| p.1)
}

struct CavityRun {
    u_line: Vec<(f64, f64)>,
    w_line: Vec<(f64, f64)>,
    steps: u64,
    time: f64,
    residual: f64,
    seconds: f64,
}

/// Unit cavity, lid speed 1 m/s along +x at z = 1, ν = 1/Re; runs to steady state.
fn run_cavity(n: usize, re: f64) -> Result<CavityRun, String> {
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n])
        .map_err(|e| e.to_string())?;
    let b = Boundaries::walls(&g);
    let mut wall = [[0.0; 3]; 6];
    wall[Side::ZMax as usize] = [1.0, 0.0, 0.0];
    let params = FlowParams {
        wall_velocity: wall,
        pressure: SolveParams {
            rel_tolerance: 1e-8,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let fluid = Fluid {
        density: 1.0,
        viscosity: 1.0 / re,
    };
    let mut flow = FlowModel::new(&g, b, fluid, params).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let tolerance = 1e-5;
    let mut residual = f64::INFINITY;
    let t_max = 400.0;
    while flow.time() < t_max {
        let dt = flow.max_dt().min().min(0.05);
        let info = flow
            .step(dt, &Forcing::default())
            .map_err(|e| e.to_string())?;
        // Steady: the largest acceleration, in units of U²/L, below the tolerance.
        residual = info.max_acceleration;
        if flow.time() > 1.0 && residual < tolerance {
            break;
        }
    }
    if residual >= tolerance {
        return Err(format!(
            "cavity {n}² Re {re} not steady at t = {t_max}: residual {residual:e}"
        ));
    }
    let u = &flow.velocity().x;
    let w = &flow.velocity().z;
    let mid = (n / 2) as isize;
    let mut u_line = vec![(0.0, 0.0)];
    for k in 0..n {
        u_line.push((g.centre_coordinate(Axis::Z, k), u.get(mid, 0, k as isize)));
    }
    u_line.push((1.0, 1.0));
    let mut w_line = vec![(0.0, 0.0)];
    for i in 0..n {
        w_line.push((g.centre_coordinate(Axis::X, i), w.get(i as isize, 0, mid)));
    }
    w_line.push((1.0, 0.0));
    Ok(CavityRun {
        u_line,
        w_line,
        steps: flow.steps(),
        time: flow.time(),
        residual,
        seconds: start.elapsed().as_secs_f64(),
    })
}

fn cavity(mode: Mode) -> Result<Outcome, String> {
    // 0.02 of the lid speed at 128² (the window); the quick 64² run meets it too.
    let runs: &[(usize, u32, f64)] = match mode {
        Mode::Quick => &[(64, 100, 0.02)],
        Mode::Full => &[(128, 100, 0.02), (128, 1000, 0.02)],
    };
    let mut metrics = Vec::new();
    let mut charts = Vec::new();
    let source = "Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387, Tables I–II";
    for &(n, re, window) in runs {
        let run = run_cavity(n, re as f64)?;
        let mut reference_u = ghia("u", re)?;
        let mut reference_v = ghia("v", re)?;
        reference_u.sort_by(|a, b| a.0.total_cmp(&b.0));
        reference_v.sort_by(|a, b| a.0.total_cmp(&b.0));
        let dev_u = reference_u
            .iter()
            .map(|&(z, v)| (interp(&run.u_line, z) - v).abs())
            .fold(0.0, f64::max);
        let dev_w = reference_v
            .iter()
            .map(|&(x, v)| (interp(&run.w_line, x) - v).abs())
            .fold(0.0, f64::max);
        let tag = format!("re{re}-{n}");
        metrics.push(
            Metric::new(format!("{tag}-max-dev-u"), dev_u, "U_lid", source)
                .reference(0.0)
                .upper(window),
        );
        metrics.push(
            Metric::new(format!("{tag}-max-dev-v"), dev_w, "U_lid", source)
                .reference(0.0)
                .upper(window),
        );
        metrics.push(Metric::info(
            format!("{tag}-steps"),
            run.steps as f64,
            "1",
            "steps to steady state",
        ));
        metrics.push(Metric::info(
            format!("{tag}-time"),
            run.time,
            "L/U",
            "time to steady state",
        ));
        metrics.push(Metric::info(
            format!("{tag}-residual"),
            run.residual,
            "U²/L",
            "max |Δu|/Δt at the last step",
        ));
        metrics.push(Metric::info(
            format!("{tag}-wall"),
            run.seconds,
            "s",
            "wall time",
        ));
        charts.push(Chart {
            name: format!("cavity-{tag}-u"),
            title: format!("cavity Re {re}, {n}²: u along x = 0.5"),
            x_label: "z/L".into(),
            y_label: "u/U".into(),
            log: false,
            series: vec![
                Series {
                    label: "sluice-vof".into(),
                    points: run.u_line.clone(),
                    line: true,
                },
                Series {
                    label: "Ghia et al. 1982".into(),
                    points: reference_u.clone(),
                    line: false,
                },
            ],
        });
        charts.push(Chart {
            name: format!("cavity-{tag}-v"),
            title: format!("cavity Re {re}, {n}²: w along z = 0.5"),
            x_label: "x/L".into(),
            y_label: "w/U".into(),
            log: false,
            series: vec![
                Series {
                    label: "sluice-vof".into(),
                    points: run.w_line.clone(),
                    line: true,
                },
                Series {
                    label: "Ghia et al. 1982".into(),
                    points: reference_v.clone(),
                    line: false,
                },
            ],
        });
    }
    Ok(Outcome { metrics, charts })
}

/// One cold solve of a seeded random right-hand side in a closed box: (iterations, s).
fn solve_once(n: [usize; 3], kind: PreconditionerKind) -> Result<(usize, f64), String> {
    let size = n.map(|c| if c > 1 { 1.0 } else { 1.0 / n[0] as f64 });
    let g = Grid::from_extent([0.0; 3], size, n).map_err(|e| e.to_string())?;
    let b = Boundaries::walls(&g);
    let op = PoissonOperator::new(&g, &b).map_err(|e| e.to_string())?;
    let params = SolveParams {
        rel_tolerance: 1e-8,
        max_iters: 20_000,
        preconditioner: kind,
        ..SolveParams::default()
    };
    let mut solver = PcgSolver::new(op, params);
    let mut rng = ChaCha8Rng::seed_from_u64(1982);
    let mut rhs = CellField::zeros(&g);
    rhs.data_mut()
        .iter_mut()
        .for_each(|v| *v = rng.random_range(-1.0..1.0));
    let mut p = CellField::zeros(&g);
    let start = Instant::now();
    let info = solver.solve(&rhs, &mut p).map_err(|e| e.to_string())?;
    Ok((info.iterations, start.elapsed().as_secs_f64()))
}

fn pressure_solver(mode: Mode) -> Result<Outcome, String> {
    let (two, three): (&[usize], &[usize]) = match mode {
        Mode::Quick => (&[64, 128, 256], &[32, 48]),
        Mode::Full => (&[64, 128, 256, 512], &[32, 64, 96]),
    };
    let mut metrics = Vec::new();
    let mut it_series = Vec::new();
    let mut time_series = Vec::new();
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::Multigrid] {
        for (dim, sizes) in [("2d", two), ("3d", three)] {
            let mut its = Vec::new();
            let mut times = Vec::new();
            for &n in sizes {
                let cells = if dim == "2d" { [n, 1, n] } else { [n, n, n] };
                let (it, s) = solve_once(cells, kind)?;
                metrics.push(Metric::info(
                    format!("{}-{dim}-{n}-iterations", kind.name()),
                    it as f64,
                    "1",
                    "CG to rel. residual 1e-8, random rhs, closed box",
                ));
                metrics.push(Metric::info(
                    format!("{}-{dim}-{n}-time", kind.name()),
                    s,
                    "s",
                    "wall time of one solve",
                ));
                its.push((n as f64, it as f64));
                times.push((n as f64, s));
            }
            if kind == PreconditionerKind::Multigrid {
                let ratio = its[its.len() - 1].1 / its[0].1;
                metrics.insert(
                    0,
                    Metric::new(
                        format!("multigrid-{dim}-iteration-ratio"),
                        ratio,
                        "1",
                        "iterations at the largest grid / at the smallest (grid-independent convergence)",
                    )
                    .reference(1.0)
                    .upper(2.0),
                );
            }
            it_series.push(Series {
                label: format!("{} {dim}", kind.name()),
                points: its,
                line: true,
            });
            time_series.push(Series {
                label: format!("{} {dim}", kind.name()),
                points: times,
                line: true,
            });
        }
    }
    Ok(Outcome {
        metrics,
        charts: vec![
            Chart {
                name: "pressure-iterations".into(),
                title: "pressure solve: CG iterations to 1e-8".into(),
                x_label: "cells per axis N".into(),
                y_label: "iterations".into(),
                log: true,
                series: it_series,
            },
            Chart {
                name: "pressure-time".into(),
                title: "pressure solve: wall time".into(),
                x_label: "cells per axis N".into(),
                y_label: "time [s]".into(),
                log: true,
                series: time_series,
            },
        ],
    })
}

/// Water (ρ = 1000) under air (ρ = 1) for the two-phase cases with density ratio 1000.
const WATER_AIR_1000: Mixture = Mixture {
    liquid: Fluid {
        density: 1000.0,
        viscosity: 1e-3,
    },
    gas: Fluid {
        density: 1.0,
        viscosity: 1.8e-5,
    },
};

/// Water below z = 0.05 m (on a cell face) under air in a 0.1 m box, closed and with a
/// pressure outlet on top, 1000 steps of 1 ms each: the largest speed and the error
/// against the discrete hydrostatic pressure `p_k − p_{k−1} = −ρ_f g h` (ρ_f the face
/// mean), relative to `ρ_l g H`.
fn hydrostatic(_mode: Mode) -> Result<Outcome, String> {
    let n = 16;
    let g = Grid::from_extent([0.0; 3], [0.1, 0.1 / n as f64, 0.1], [n, 1, n])
        .map_err(|e| e.to_string())?;
    let mut metrics = Vec::new();
    for open in [true, false] {
        let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
        if open {
            d[Side::ZMax as usize] = PatchKind::PressureOutlet {
                pressure: 0.0,
                backflow_liquid_fraction: 0.0,
            };
        }
        let b = Boundaries::new(&g, d, Vec::new()).map_err(|e| e.to_string())?;
        let tag = if open { "open" } else { "closed" };
        metrics.extend(hydrostatic_run(&g, b, tag)?);
    }
    Ok(Outcome {
        metrics,
        charts: Vec::new(),
    })
}

fn hydrostatic_run(g: &Grid, b: Boundaries, tag: &str) -> Result<Vec<Metric>, String> {
    let n = g.cells()[0];
    let gamma = CellField::from_fn(g, |x| if x.z < 0.05 { 1.0 } else { 0.0 });
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m = TwoPhaseModel::algebraic(
        g,
        b,
        WATER_AIR_1000,
        params,
        AlgebraicParams::default(),
        &gamma,
    )
    .map_err(|e| e.to_string())?;
    let v0 = m.liquid_volume();
    let start = Instant::now();
    let mut max_speed: f64 = 0.0;
    for _ in 0..1000 {
        let info = m
            .step(1e-3, &Forcing::default())
            .map_err(|e| format!("{tag}: {e}"))?;
        max_speed = max_speed.max(info.flow.max_speed);
    }
    let seconds = start.elapsed().as_secs_f64();
    let h = 0.1 / n as f64;
    let rho = |k: usize| WATER_AIR_1000.density(gamma.get(0, 0, k as isize));
    let mut exact = vec![0.0; n];
    for k in 1..n {
        exact[k] = exact[k - 1] - 0.5 * (rho(k - 1) + rho(k)) * 9.81 * h;
    }
    let scale = 1000.0 * 9.81 * 0.05;
    let p = m.flow().pressure();
    let mut err: f64 = 0.0;
    for i in 0..n as isize {
        let off = p.get(i, 0, 0) - exact[0];
        for (k, e) in exact.iter().enumerate() {
            err = err.max((p.get(i, 0, k as isize) - off - e).abs() / scale);
        }
    }
    let drift = ((m.liquid_volume() - v0) / v0).abs();
    let src = "balanced force: ρ_f g and ∇p on the same faces, ρ_f as in β; PCG to 1e-12";
    Ok(vec![
        Metric::new(format!("{tag}-max-speed"), max_speed, "m/s", src)
            .reference(0.0)
            .upper(1e-10),
        Metric::new(
            format!("{tag}-pressure-rel-error"),
            err,
            "1",
            "discrete hydrostatic p, relative to ρ_l g H",
        )
        .reference(0.0)
        .upper(1e-8),
        Metric::new(
            format!("{tag}-liquid-volume-drift"),
            drift,
            "1",
            "Σ γV conserved (no liquid at the boundary)",
        )
        .reference(0.0)
        .upper(1e-12),
        Metric::info(
            format!("{tag}-seconds"),
            seconds,
            "s",
            "1000 steps, 16² cells",
        ),
    ])
}

/// (x, y) pairs of a Martin & Moyce table.
pub(crate) fn table(text: &str, name: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let l = line.trim();
        if l.starts_with('#') || l.is_empty() || l.starts_with(|c: char| c.is_alphabetic()) {
            continue;
        }
        let f: Vec<&str> = l.split(',').collect();
        let parse = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|e| format!("{name}: {s}: {e}"))
        };
        if f.len() != 2 {
            return Err(format!("{name}: bad line {l}"));
        }
        out.push((parse(f[0])?, parse(f[1])?));
    }
    Ok(out)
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
    table(MM_FRONT, "surge front")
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

/// Which interface scheme a dam-break run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scheme {
    /// The paper's compression scheme (C_γ = 1, MULES).
    Algebraic,
    /// PLIC with ELVIRA normals, Weymouth–Yue split advection.
    Geometric,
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
    let mut m = match scheme {
        Scheme::Algebraic => {
            TwoPhaseModel::algebraic(&g, b, mixture, params, AlgebraicParams::default(), &gamma)
        }
        Scheme::Geometric => TwoPhaseModel::geometric(
            &g,
            b,
            mixture,
            params,
            GeometricParams {
                normal: NormalMethod::Elvira,
                ..GeometricParams::default()
            },
            &gamma,
        ),
    }
    .map_err(|e| e.to_string())?;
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

fn dam_break(mode: Mode) -> Result<Outcome, String> {
    // Window: the reference tables extend to T = 3.33 (front) and τ = 7.4 (height);
    // the front is compared for T ≤ 3 (before it nears the far wall at Z = 8) and the
    // height for τ ≤ 3 (before the reflected surge returns).
    let (sizes, t_end): (&[usize], f64) = match mode {
        Mode::Quick => (&[5, 10], 0.24),
        Mode::Full => (&[10, 20, 40], 0.24),
    };
    let front_ref = martin_moyce_front()?;
    let height_ref = table(MM_HEIGHT, "residual height")?;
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
        let m =
            Metric::new(format!("{tag}-mean-dZ-shifted"), dz_shift, "1", src_front).reference(0.0);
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

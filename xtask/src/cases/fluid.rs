//! Verification and validation cases of sluice-vof's incompressible flow solver: plane
//! Poiseuille flow (observed order), the lid-driven cavity against Ghia, Ghia & Shin
//! (1982), and the iteration counts and times of the pressure preconditioners.

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{Axis, Boundaries, CellField, FaceVelocity, Grid, PatchKind, Side, Vec3};
use sluice_vof::{
    FlowModel, FlowParams, Fluid, Forcing, PcgSolver, PoissonOperator, PreconditionerKind,
    PressureSolver, SolveParams,
};

use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};

/// The table of Ghia, Ghia & Shin (1982), see the file's header.
const GHIA: &str = include_str!("../../../validation/ghia1982_cavity.csv");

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
fn interp(samples: &[(f64, f64)], x: f64) -> f64 {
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

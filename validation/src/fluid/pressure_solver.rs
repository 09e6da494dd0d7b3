//! CG iterations and time of the pressure solve with the Jacobi and multigrid
//! preconditioners, from 64² to 512² and 32³ to 96³ cells.

use super::*;

/// One cold solve of a seeded random right-hand side in a closed box: (iterations, s).
pub(super) fn solve_once(n: [usize; 3], kind: PreconditionerKind) -> Result<(usize, f64), String> {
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

pub(super) fn pressure_solver(mode: Mode) -> Result<Outcome, String> {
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
                        Kind::Reference,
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

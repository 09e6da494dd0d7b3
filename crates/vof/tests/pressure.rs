//! The pressure operator, its matrix and the preconditioned CG solver.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Boundaries, CellField, Grid, PatchKind, Side, StaggeredVector, cell_to_face, fill_ghosts,
    laplacian, pressure_bc,
};
use sluice_vof::{
    PcgSolver, PoissonMatrix, PoissonOperator, PreconditionerKind, PressureSolver, SolveError,
    SolveParams,
};

fn grid(n: [usize; 3]) -> Grid {
    let size = n.map(|c| if c > 1 { 1.0 } else { 0.05 });
    Grid::from_extent([0.0; 3], size, n).unwrap()
}

/// Walls on every side but a pressure outlet at the top (`outlet`), or closed.
fn boundaries(g: &Grid, outlet: bool, periodic_x: bool) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    if outlet {
        d[Side::ZMax as usize] = PatchKind::PressureOutlet {
            pressure: 2.5,
            backflow_liquid_fraction: 0.0,
        };
    }
    if periodic_x {
        d[Side::XMin as usize] = PatchKind::Periodic;
        d[Side::XMax as usize] = PatchKind::Periodic;
    }
    Boundaries::new(g, d, Vec::new()).unwrap()
}

/// β = 1/ρ with ρ jumping 1000:1 across z = 0.5 (face-averaged cell values).
fn jump_beta(g: &Grid) -> StaggeredVector {
    let cell = CellField::from_fn(g, |x| if x.z < 0.5 { 1.0 } else { 1e-3 });
    let mut cell = cell;
    fill_ghosts(&mut cell, &Boundaries::walls(g), 0.0, pressure_bc).unwrap();
    let mut beta = StaggeredVector::zeros(g);
    cell_to_face(&cell, &mut beta).unwrap();
    beta
}

/// The operator on `g` with boundaries `b` and the 1000:1 jump of [`jump_beta`].
fn jump_operator(g: &Grid, b: &Boundaries) -> PoissonOperator {
    let mut op = PoissonOperator::new(g, b).unwrap();
    op.refresh(&jump_beta(g), b, 0.0).unwrap();
    op
}

fn exact(g: &Grid) -> CellField {
    CellField::from_fn(g, |x| {
        (2.0 * x.x + 0.3).sin() * (1.3 * x.y).cos() * (1.7 * x.z).cos() + 1.0
    })
}

fn manufactured(n: [usize; 3], kind: PreconditionerKind, outlet: bool) {
    let g = grid(n);
    let b = boundaries(&g, outlet, false);
    let beta = jump_beta(&g);
    // rhs = ∇·(β∇p) of the exact field with its boundary ghosts, through the mesh.
    let mut pe = exact(&g);
    fill_ghosts(&mut pe, &b, 0.0, pressure_bc).unwrap();
    let mut rhs = CellField::zeros(&g);
    laplacian(&pe, &beta, &mut rhs).unwrap();
    let mut op = PoissonOperator::new(&g, &b).unwrap();
    op.refresh(&beta, &b, 0.0).unwrap();
    let params = SolveParams {
        rel_tolerance: 1e-11,
        preconditioner: kind,
        ..SolveParams::default()
    };
    let mut solver = PcgSolver::new(op, params);
    let mut p = CellField::zeros(&g);
    let info = solver.solve(&rhs, &mut p).unwrap();
    assert!(info.residual <= 1e-11, "{info:?}");
    // With Neumann walls the pressure-outlet ghost makes the exact field not satisfy
    // the outlet value; compare to exact only up to the solver's reference: a closed
    // domain fixes the mean.
    let mean_e = if outlet {
        0.0
    } else {
        pe.interior_sum() / g.cell_count() as f64
    };
    let mut err: f64 = 0.0;
    let mut scale: f64 = 0.0;
    p.for_each_interior(|[i, j, k], v| {
        let e = pe.get(i, j, k) - mean_e;
        err = err.max((v - e).abs());
        scale = scale.max(e.abs());
    });
    assert!(
        err <= 1e-6 * scale,
        "{n:?} {kind:?} outlet={outlet}: max error {err:e} (scale {scale}) after {} iterations",
        info.iterations
    );
}

#[test]
fn manufactured_2d_jacobi_and_multigrid_with_jump() {
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::Multigrid] {
        manufactured([48, 1, 64], kind, true);
        manufactured([48, 1, 64], kind, false);
    }
}

#[test]
fn manufactured_3d_jacobi_and_multigrid_with_jump() {
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::Multigrid] {
        manufactured([16, 12, 20], kind, true);
        manufactured([16, 12, 20], kind, false);
    }
}

/// Iterations of a random right-hand side on an `n` grid, closed.
fn iterations(n: [usize; 3], kind: PreconditionerKind) -> usize {
    iterations_on(&grid(n), kind)
}

/// Iterations of a random right-hand side on `g`, closed.
fn iterations_on(g: &Grid, kind: PreconditionerKind) -> usize {
    let g = g.clone();
    let b = boundaries(&g, false, false);
    let op = PoissonOperator::new(&g, &b).unwrap();
    let params = SolveParams {
        rel_tolerance: 1e-8,
        preconditioner: kind,
        max_iters: 5000,
        ..SolveParams::default()
    };
    let mut solver = PcgSolver::new(op, params);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut rhs = CellField::zeros(&g);
    rhs.par_set_interior(|_| 0.0);
    rhs.data_mut()
        .iter_mut()
        .for_each(|v| *v = rng.random_range(-1.0..1.0));
    let mut p = CellField::zeros(&g);
    solver.solve(&rhs, &mut p).unwrap().iterations
}

#[test]
fn multigrid_iterations_do_not_grow_with_the_grid() {
    let small = iterations([32, 1, 32], PreconditionerKind::Multigrid);
    let large = iterations([256, 1, 256], PreconditionerKind::Multigrid);
    let jac = iterations([256, 1, 256], PreconditionerKind::Jacobi);
    eprintln!("mg 32² {small}, mg 256² {large}, jacobi 256² {jac}");
    assert!(large <= 2 * small, "multigrid {small} → {large}");
    assert!(jac > 3 * large);
}

#[test]
fn assembled_matrix_is_symmetric_with_zero_row_sums_away_from_dirichlet_faces() {
    for n in [[12, 1, 10], [6, 5, 7]] {
        let g = grid(n);
        let b = boundaries(&g, true, true);
        let mut op = jump_operator(&g, &b);
        let m = PoissonMatrix::new(&op).unwrap();
        let a = m.matrix().to_dense();
        let len = op.len();
        let top = n[2] - 1;
        for r in 0..len {
            let mut sum = 0.0;
            for c in 0..len {
                assert_eq!(a[(r, c)], a[(c, r)], "asymmetric at ({r}, {c})");
                sum += a[(r, c)];
            }
            let on_outlet = g.ijk(r)[2] == top;
            if on_outlet {
                assert!(sum > 0.0, "row {r} touches the outlet: sum {sum}");
            } else {
                assert!(sum.abs() <= 1e-12 * a[(r, r)], "row {r}: sum {sum}");
            }
        }
        // The matrix is the stencil.
        let x: Vec<f64> = (0..len).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let mut y = vec![0.0; len];
        op.apply_to(&x, &mut y);
        for r in 0..len {
            let row: f64 = (0..len).map(|c| a[(r, c)] * x[c]).sum();
            assert!((row - y[r]).abs() <= 1e-12 * y[r].abs().max(1.0));
        }
        // Refreshing values in place after a coefficient change matches a new assembly.
        let beta2 = StaggeredVector::filled(&g, 3.0);
        op.refresh(&beta2, &b, 0.0).unwrap();
        let mut m2 = m.clone();
        m2.refresh(&op).unwrap();
        assert_eq!(
            m2.matrix().to_dense(),
            PoissonMatrix::new(&op).unwrap().matrix().to_dense()
        );
    }
}

#[test]
fn warm_start_reduces_iterations() {
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::Multigrid] {
        let g = grid([64, 1, 64]);
        let b = boundaries(&g, true, false);
        let op = jump_operator(&g, &b);
        let params = SolveParams {
            rel_tolerance: 1e-9,
            preconditioner: kind,
            ..SolveParams::default()
        };
        let mut solver = PcgSolver::new(op, params);
        let rhs = CellField::from_fn(&g, |x| (3.0 * x.x).sin() * x.z);
        let mut p = CellField::zeros(&g);
        let cold = solver.solve(&rhs, &mut p).unwrap();
        // The next step's right-hand side differs a little: start from the last pressure.
        let rhs2 = CellField::from_fn(&g, |x| (3.0 * x.x).sin() * x.z * 1.001);
        let warm = solver.solve(&rhs2, &mut p).unwrap();
        let mut p0 = CellField::zeros(&g);
        let cold2 = solver.solve(&rhs2, &mut p0).unwrap();
        assert!(
            warm.initial_residual < 0.01 * cold2.initial_residual,
            "{warm:?} {cold2:?}"
        );
        assert!(
            warm.iterations < cold2.iterations,
            "{kind:?}: warm {warm:?} cold {cold:?}"
        );
    }
}

#[test]
fn forced_non_convergence_returns_the_residual_history() {
    let g = grid([32, 1, 32]);
    let b = boundaries(&g, true, false);
    let op = PoissonOperator::new(&g, &b).unwrap();
    let params = SolveParams {
        rel_tolerance: 1e-12,
        max_iters: 3,
        preconditioner: PreconditionerKind::Jacobi,
        ..SolveParams::default()
    };
    let mut solver = PcgSolver::new(op, params);
    let rhs = CellField::from_fn(&g, |x| (5.0 * x.x).sin() + x.z);
    let mut p = CellField::zeros(&g);
    let before = p.clone();
    match solver.solve(&rhs, &mut p) {
        Err(SolveError::NoConvergence {
            iterations,
            residual,
            history,
        }) => {
            assert_eq!(iterations, 3);
            assert!(residual > 1e-12);
            assert_eq!(
                history.len(),
                4,
                "r0 and one residual per iteration: {history:?}"
            );
            assert!((history[0] - 1.0).abs() < 1e-12, "cold start: r0 = b");
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
    assert_eq!(p, before, "a failed solve leaves the pressure as it was");
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn operator_and_multigrid_are_bitwise_independent_of_thread_count() {
    for n in [[64, 1, 48], [16, 12, 20]] {
        let g = grid(n);
        let b = boundaries(&g, true, false);
        let op = jump_operator(&g, &b);
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let x: Vec<f64> = (0..op.len()).map(|_| rng.random_range(-1.0..1.0)).collect();
        let run = |threads: usize| {
            in_pool(threads, || {
                let mut y = vec![0.0; op.len()];
                op.apply_to(&x, &mut y);
                let mg = sluice_vof::Multigrid::new(&op, 2);
                let mut z = vec![0.0; op.len()];
                mg.apply(&x, &mut z);
                let params = SolveParams::default();
                let mut solver = PcgSolver::new(op.clone(), params);
                let mut s = x.clone();
                solver.solve_system(&y, &mut s).unwrap();
                (y, z, s)
            })
        };
        let one = run(1);
        let two = run(2);
        assert!(
            one.0
                .iter()
                .zip(&two.0)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(
            one.1
                .iter()
                .zip(&two.1)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert!(
            one.2
                .iter()
                .zip(&two.2)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
    }
}

/// The solve does not depend on the units of the right-hand side: b scaled by a power of
/// two, down to 2^-900 (where its squares underflow and CG's residual norm and dot
/// products would meet subnormals or zeros), gives the solution scaled by the same
/// power, bit for bit, in the same number of iterations.
#[test]
fn the_solve_is_exact_under_binary_units_of_the_right_hand_side() {
    let g = grid([48, 1, 40]);
    let b = boundaries(&g, true, false);
    let op = jump_operator(&g, &b);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let rhs: Vec<f64> = (0..op.len()).map(|_| rng.random_range(-1.0..1.0)).collect();
    let warm: Vec<f64> = (0..op.len()).map(|_| rng.random_range(-0.1..0.1)).collect();
    // `abs` > 0: an absolute tolerance of 1e-4 (in the units of b, scaled with it)
    // governs instead of the relative 1e-8.
    let solve = |scale: f64, abs: f64| {
        let params = SolveParams {
            abs_tolerance: abs * scale,
            ..SolveParams::default()
        };
        let mut solver = PcgSolver::new(op.clone(), params);
        let y: Vec<f64> = rhs.iter().map(|v| v * scale).collect();
        let mut x: Vec<f64> = warm.iter().map(|v| v * scale).collect();
        let info = solver
            .solve_system(&y, &mut x)
            .unwrap_or_else(|e| panic!("scale {scale:e}: {e}"));
        (x, info)
    };
    let relative = solve(1.0, 0.0).1.iterations;
    for abs in [0.0, 1e-4] {
        let (x1, i1) = solve(1.0, abs);
        assert!(abs == 0.0 || i1.iterations < relative, "{i1:?}");
        for e in [-900, -300, -40, 40, 300, 900] {
            let s = 2f64.powi(e);
            let (xs, is) = solve(s, abs);
            assert_eq!(is.iterations, i1.iterations, "2^{e}: {is:?} vs {i1:?}");
            assert!(
                xs.iter()
                    .zip(&x1)
                    .all(|(a, b)| a.to_bits() == (b * s).to_bits()),
                "2^{e}, abs {abs}: the solution is not the unit solution scaled"
            );
        }
    }
}

#[test]
fn multigrid_semi_coarsens_a_thin_column() {
    // The spout bed's 30 × 3 × 150 cubes of 5 mm: the 3 cells across reach one cell
    // after two levels and are kept there while x and z coarsen on to a small
    // coarsest level.
    let column = Grid::from_extent([0.0; 3], [0.15, 0.015, 0.75], [30, 3, 150]).unwrap();
    let op = PoissonOperator::new(&column, &boundaries(&column, true, false)).unwrap();
    let mg = sluice_vof::Multigrid::new(&op, 2);
    let levels = mg.level_cells();
    assert_eq!(levels[2][1], 1, "{levels:?}");
    assert!(levels.len() >= 5, "{levels:?}");
    assert!(levels.last().unwrap().iter().product::<usize>() <= 64);
    // Multigrid's convergence does not depend on the grid's shape or size: a thin
    // column of 13,500 cells needs at most twice the iterations of a cube of 13,824
    // (stopping the hierarchy at the first axis under 4 cells gave 8× the cube's).
    let cube = Grid::from_extent([0.0; 3], [0.12; 3], [24, 24, 24]).unwrap();
    let thin = iterations_on(&column, PreconditionerKind::Multigrid);
    let full = iterations_on(&cube, PreconditionerKind::Multigrid);
    eprintln!("column {thin}, cube {full}");
    assert!(thin <= 2 * full, "column {thin}, cube {full}");
}

#[test]
fn multigrid_coarsens_only_active_axes() {
    let g = grid([64, 1, 32]);
    let op = PoissonOperator::new(&g, &boundaries(&g, false, false)).unwrap();
    let mg = sluice_vof::Multigrid::new(&op, 1);
    let levels = mg.level_cells();
    assert!(levels.iter().all(|n| n[1] == 1));
    assert_eq!(levels[1], [32, 1, 16]);
    let g = grid([16, 16, 16]);
    let op = PoissonOperator::new(&g, &boundaries(&g, false, false)).unwrap();
    let mg = sluice_vof::Multigrid::new(&op, 1);
    assert_eq!(mg.level_cells(), vec![[16, 16, 16], [8, 8, 8], [4, 4, 4]]);
}

#[test]
fn multigrid_coarsens_odd_counts_and_stays_symmetric() {
    // The dam break's 160 × 50 and 80 × 25 grids, and an odd 3-D box.
    let g = grid([80, 1, 25]);
    let op = PoissonOperator::new(&g, &boundaries(&g, true, false)).unwrap();
    let mg = sluice_vof::Multigrid::new(&op, 2);
    assert_eq!(
        mg.level_cells(),
        vec![[80, 1, 25], [40, 1, 13], [20, 1, 7], [10, 1, 4]]
    );
    for n in [[80, 1, 25], [15, 9, 13]] {
        let g = grid(n);
        for outlet in [true, false] {
            let b = boundaries(&g, outlet, false);
            let op = jump_operator(&g, &b);
            let mg = sluice_vof::Multigrid::new(&op, 2);
            assert!(mg.level_count() >= 2, "{n:?}: {:?}", mg.level_cells());
            // ⟨B r₁, r₂⟩ = ⟨r₁, B r₂⟩: CG needs a symmetric preconditioner; round-off
            // of the sweeps sets the tolerance.
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut r1: Vec<f64> = (0..op.len()).map(|_| rng.random_range(-1.0..1.0)).collect();
            let mut r2: Vec<f64> = (0..op.len()).map(|_| rng.random_range(-1.0..1.0)).collect();
            if !outlet {
                // A closed box: right-hand sides in the range of A (zero mean).
                for r in [&mut r1, &mut r2] {
                    let m = r.iter().sum::<f64>() / r.len() as f64;
                    r.iter_mut().for_each(|v| *v -= m);
                }
            }
            let (mut z1, mut z2) = (vec![0.0; op.len()], vec![0.0; op.len()]);
            mg.apply(&r1, &mut z1);
            mg.apply(&r2, &mut z2);
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let (a, b2) = (dot(&z1, &r2), dot(&r1, &z2));
            assert!(
                (a - b2).abs() <= 1e-10 * dot(&z1, &r1).abs(),
                "{n:?} outlet={outlet}: {a} vs {b2}"
            );
            assert!(dot(&z1, &r1) > 0.0);
        }
    }
    // Odd grids converge about as fast as even ones.
    let odd = iterations([161, 1, 51], PreconditionerKind::Multigrid);
    let even = iterations([160, 1, 48], PreconditionerKind::Multigrid);
    eprintln!("mg 161 × 51 {odd}, 160 × 48 {even}");
    assert!(odd <= 2 * even, "odd {odd} vs even {even} iterations");
}

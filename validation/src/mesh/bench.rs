//! Benchmarks of sluice-mesh kernels: cell-steps per second of the variable-coefficient
//! Laplacian (the pressure operator's cost per CG iteration), of a pressure ghost fill,
//! and spheres per second of the exact void-fraction overlap on the spout–fluid bed's
//! grid (5 mm cells, 2.5 mm beads).

use crate::bench::{BenchCase, BenchResult, Figure, time_per_call};
use rand::{Rng, SeedableRng};
use sluice_mesh::{
    Boundaries, CellField, Grid, SolidVolume, StaggeredVector, Vec3, fill_ghosts, laplacian,
    pressure_bc,
};

/// The mesh benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "mesh/laplacian",
            description: "∇·(β∇φ) with face coefficients, 2-D and 3-D grids",
            run: laplacian_bench,
        },
        BenchCase {
            name: "mesh/overlap",
            description: "exact sphere–cell solid volume of a bed of 2.5 mm beads on 5 mm cells",
            run: overlap_bench,
        },
    ]
}

fn grids(quick: bool) -> Vec<(String, [usize; 3])> {
    let mut g = vec![
        ("2d-128²".to_string(), [128, 1, 128]),
        ("2d-256²".to_string(), [256, 1, 256]),
        ("3d-32³".to_string(), [32, 32, 32]),
    ];
    if !quick {
        g.push(("2d-512²".into(), [512, 1, 512]));
        g.push(("3d-64³".into(), [64, 64, 64]));
        g.push(("3d-96³".into(), [96, 96, 96]));
    }
    g
}

fn laplacian_bench(quick: bool) -> BenchResult {
    let mut rows = Vec::new();
    for (label, cells) in grids(quick) {
        let grid =
            Grid::new([0.0; 3], cells, [1.0 / cells[0] as f64; 3]).map_err(|e| e.to_string())?;
        let mut phi = CellField::from_fn(&grid, |x| (3.0 * x.x).sin() * (2.0 * x.z).cos() + x.y);
        let beta = StaggeredVector::from_fn(&grid, |x| Vec3::repeat(1.0 + x.x));
        let walls = Boundaries::walls(&grid);
        fill_ghosts(&mut phi, &walls, 0.0, pressure_bc).map_err(|e| e.to_string())?;
        let mut out = CellField::zeros(&grid);
        let n = grid.cell_count() as f64;
        let t = time_per_call(0.3, 10, || {
            laplacian(&phi, &beta, &mut out).expect("same grid");
        });
        rows.push(Figure {
            name: format!("laplacian {label}"),
            size: n,
            value: n / t,
            unit: "cell-steps/s",
        });
        let t = time_per_call(0.3, 10, || {
            fill_ghosts(&mut phi, &walls, 0.0, pressure_bc).expect("same grid");
        });
        rows.push(Figure {
            name: format!("ghost-fill {label}"),
            size: n,
            value: n / t,
            unit: "cell-steps/s",
        });
    }
    Ok(rows)
}

fn overlap_bench(quick: bool) -> BenchResult {
    // The spout–fluid bed box, 0.15 × 0.015 × 0.75 m at 5 mm, beads of 2.5 mm placed at
    // random in the lower 0.15 m (overlaps between beads do not matter to this kernel).
    let grid = Grid::from_extent([0.0; 3], [0.15, 0.015, 0.75], [30, 3, 150])
        .map_err(|e| e.to_string())?;
    let counts: &[usize] = if quick {
        &[24_500]
    } else {
        &[6_125, 24_500, 98_000]
    };
    let mut rows = Vec::new();
    for &n in counts {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let centres: Vec<Vec3> = (0..n)
            .map(|_| {
                Vec3::new(
                    rng.random_range(0.00125..0.14875),
                    rng.random_range(0.00125..0.01375),
                    rng.random_range(0.00125..0.15),
                )
            })
            .collect();
        let radii = vec![0.00125; n];
        let mut solid = CellField::zeros(&grid);
        let mut sv = SolidVolume::new();
        let t = time_per_call(0.3, 5, || {
            sv.compute(&centres, &radii, &mut solid)
                .expect("valid spheres");
        });
        rows.push(Figure {
            name: format!("solid-volume {n} beads"),
            size: n as f64,
            value: n as f64 / t,
            unit: "particle-steps/s",
        });
    }
    Ok(rows)
}

//! Parallel paths compute bitwise what one thread computes.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Boundaries, CellField, Grid, SolidVolume, StaggeredVector, Vec3, fill_ghosts, laplacian,
    par_interpolate, pressure_bc,
};

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn operators_reductions_interpolation_and_overlaps_do_not_depend_on_thread_count() {
    let grid = Grid::new([0.0; 3], [17, 9, 23], [0.1, 0.12, 0.09]).unwrap();
    let run = || {
        let mut phi = CellField::from_fn(&grid, |p| (3.0 * p.x).sin() * (2.0 * p.z).cos() + p.y);
        fill_ghosts(&mut phi, &Boundaries::walls(&grid), 0.0, pressure_bc).unwrap();
        let beta = StaggeredVector::from_fn(&grid, |p| Vec3::repeat(1.0 + p.x * p.z));
        let mut lap = CellField::zeros(&grid);
        laplacian(&phi, &beta, &mut lap).unwrap();
        let sum = lap.par_sum(|_, v| v * v);
        let sum_cells = sluice_mesh::par::par_sum_cells(&grid, |[i, j, k]| {
            lap.get(i as isize, j as isize, k as isize)
        });
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let pts: Vec<Vec3> = (0..3000)
            .map(|_| Vec3::from_fn(|a, _| rng.random::<f64>() * grid.size()[a]))
            .collect();
        let mut vals = vec![0.0; pts.len()];
        par_interpolate(&phi, &pts, &mut vals).unwrap();
        let radii: Vec<f64> = (0..3000).map(|_| rng.random_range(0.01..0.2)).collect();
        let mut solid = CellField::zeros(&grid);
        SolidVolume::new()
            .compute(&pts, &radii, &mut solid)
            .unwrap();
        (lap, sum, sum_cells, vals, solid)
    };
    let one = in_pool(1, run);
    let two = in_pool(2, run);
    let four = in_pool(4, run);
    for other in [&two, &four] {
        assert_eq!(one.0.data(), other.0.data());
        assert_eq!(one.1.to_bits(), other.1.to_bits());
        assert_eq!(one.2.to_bits(), other.2.to_bits());
        assert_eq!(one.3, other.3);
        assert_eq!(one.4.data(), other.4.data());
    }
    assert!(one.4.interior_sum() > 0.0);
}

/// `par_max` is the serial maximum, on any number of threads.
#[test]
fn parallel_maximum_is_the_serial_maximum() {
    let grid = Grid::new([0.0; 3], [13, 5, 19], [0.1, 0.1, 0.1]).unwrap();
    let f = CellField::from_fn(&grid, |p| (7.0 * p.x).sin() * (3.0 * p.z + p.y).cos());
    let mut serial = f64::NEG_INFINITY;
    f.for_each_interior(|[i, _, k], v| serial = serial.max(v * (1.0 + i as f64 * k as f64)));
    for threads in [1, 2, 4] {
        let m = in_pool(threads, || {
            f.par_max(|[i, _, k], v| v * (1.0 + i as f64 * k as f64))
        });
        assert_eq!(m.to_bits(), serial.to_bits(), "{threads} threads");
    }
}

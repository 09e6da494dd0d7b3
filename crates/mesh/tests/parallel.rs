//! Parallel paths compute bitwise what one thread computes.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::par::min_slabs;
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
    let grid = Grid::new([0.0; 3], [17, 9, 103], [0.1, 0.12, 0.09]).unwrap();
    // Large enough to split into several tasks of at least `SERIAL_SAMPLES` each.
    assert!(grid.cells()[2] >= 4 * min_slabs(17 * 9));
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
    let grid = Grid::new([0.0; 3], [13, 5, 160], [0.1, 0.1, 0.1]).unwrap();
    assert!(grid.cells()[2] >= 4 * min_slabs(13 * 5));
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

/// The row access kernels are built on: `par_rows_mut` hands out every interior row
/// once (a row handed out twice would hold twice its value), in x order, on any number
/// of threads (here on an x-face field, whose rows have n + 1 samples); `line` and
/// `line_shifted` read the same samples as `get`, ghosts included; `par_max_rows` is the
/// serial maximum.
#[test]
fn rows_and_lines_address_the_samples_of_get() {
    use sluice_mesh::{Axis, Field, XFace};
    let grid = Grid::new([0.0; 3], [7, 4, 300], [0.1, 0.2, 0.3]).unwrap();
    assert!(grid.cells()[2] >= 4 * min_slabs(8 * 4));
    let f = CellField::from_fn(&grid, |p| p.x + 10.0 * p.y + 100.0 * p.z);
    let mut g = f.clone();
    fill_ghosts(&mut g, &Boundaries::walls(&grid), 0.0, pressure_bc).unwrap();
    for (j, k) in [(0, 0), (3, 5), (1, 2)] {
        let n = 7;
        let line = g.line(-2, j, k, n + 4);
        for (i, v) in line.iter().enumerate() {
            assert_eq!(*v, g.get(i as isize - 2, j, k));
        }
        for axis in Axis::ALL {
            for by in [-2, -1, 1, 2] {
                let l = g.line_shifted(axis, by, j, k, n);
                for (i, v) in l.iter().enumerate() {
                    let mut c = [i as isize, j, k];
                    c[axis.index()] += by;
                    assert_eq!(*v, g.get(c[0], c[1], c[2]), "{axis:?} by {by}");
                }
            }
        }
    }
    for threads in [1, 2, 4] {
        let mut u: Field<XFace> = Field::zeros(&grid);
        in_pool(threads, || {
            u.par_rows_mut(|j, k, row| {
                assert_eq!(row.len(), 8);
                for (i, v) in row.iter_mut().enumerate() {
                    *v += 1.0 + i as f64 + 10.0 * j as f64 + 100.0 * k as f64;
                }
            })
        });
        u.for_each_interior(|[i, j, k], v| {
            assert_eq!(v, 1.0 + i as f64 + 10.0 * j as f64 + 100.0 * k as f64);
        });
        let rows_max = in_pool(threads, || {
            f.par_max_rows(|j, k, row| {
                row.iter()
                    .enumerate()
                    .map(|(i, v)| v * (1.0 + (i as f64 - 3.0) * (j - k) as f64))
                    .fold(f64::NEG_INFINITY, f64::max)
            })
        });
        let serial = f.par_max(|[i, j, k], v| v * (1.0 + (i as f64 - 3.0) * (j - k) as f64));
        assert_eq!(rows_max.to_bits(), serial.to_bits(), "{threads} threads");
    }
}

/// A field of fewer than `SERIAL_SAMPLES` interior samples is one task: every row runs on
/// the calling worker, so a small grid pays no rayon cost per kernel (it ran slower on
/// two threads than on one).
#[test]
fn small_fields_run_on_the_calling_thread() {
    use sluice_mesh::par::SERIAL_SAMPLES;
    use std::sync::Mutex;
    let grid = Grid::new([0.0; 3], [40, 1, 40], [0.1, 0.1, 0.1]).unwrap();
    assert!(grid.cell_count() < SERIAL_SAMPLES);
    let mut f = CellField::zeros(&grid);
    let seen = Mutex::new(Vec::new());
    let caller = in_pool(2, || {
        f.par_rows_mut(|_, _, row| {
            row.fill(1.0);
            seen.lock().unwrap().push(rayon::current_thread_index());
        });
        rayon::current_thread_index()
    });
    let seen = seen.into_inner().unwrap();
    assert_eq!(seen.len(), 40);
    assert!(seen.iter().all(|&t| t == caller), "{seen:?} on {caller:?}");
    assert_eq!(f.interior_sum(), 1600.0);
}

/// `find_interior` returns the first matching interior sample in the order of
/// `for_each_interior` (ghosts never match), and `None` when none matches.
#[test]
fn find_interior_is_the_first_match_of_the_serial_scan() {
    let grid = Grid::new([0.0; 3], [7, 4, 6], [0.1, 0.2, 0.3]).unwrap();
    let mut f = CellField::from_fn(&grid, |p| p.x + 10.0 * p.y + 100.0 * p.z);
    fill_ghosts(&mut f, &Boundaries::walls(&grid), 0.0, pressure_bc).unwrap();
    assert_eq!(f.find_interior(|v| v < -1e9), None);
    for (c, v) in [([3, 2, 4], -1.0), ([5, 1, 4], -2.0), ([6, 3, 0], f64::NAN)] {
        f.set(c[0], c[1], c[2], v);
    }
    // A ghost below the threshold is not interior.
    f.set(-1, 0, 0, -5.0);
    // Negative or NaN.
    let bad = |v: f64| v < 0.0 || v.is_nan();
    let mut first = None;
    f.for_each_interior(|ijk, v| {
        if first.is_none() && bad(v) {
            first = Some(ijk);
        }
    });
    let found = f.find_interior(bad).unwrap();
    assert_eq!(Some(found.0), first);
    assert_eq!(found.0, [6, 3, 0]);
    assert!(found.1.is_nan());
    assert_eq!(f.find_interior(|v| v < 0.0), Some(([5, 1, 4], -2.0)));
}

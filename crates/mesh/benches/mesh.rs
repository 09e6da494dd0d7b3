//! Kernel benchmarks of sluice-mesh: Laplacian apply, ghost fill, trilinear interpolation
//! of many points, overlap volumes of many spheres.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Boundaries, CellField, Grid, SolidVolume, StaggeredVector, Vec3, fill_ghosts, laplacian,
    par_interpolate, pressure_bc,
};

fn kernels(c: &mut Criterion) {
    // The paper's bubbling-bed grid at 5 mm: 60 × 3 × 120 cells, and a 64³ 3-D grid.
    for (name, cells) in [("bed-60x3x120", [60, 3, 120]), ("cube-64", [64, 64, 64])] {
        let grid = Grid::new([0.0; 3], cells, [0.005; 3]).unwrap();
        let b = Boundaries::walls(&grid);
        let mut phi = CellField::from_fn(&grid, |p| (300.0 * p.x).sin() * p.z);
        let beta = StaggeredVector::filled(&grid, 1.0e-3);
        let mut out = CellField::zeros(&grid);
        let mut g = c.benchmark_group(format!("mesh/{name}"));
        g.throughput(Throughput::Elements(grid.cell_count() as u64));
        g.bench_function("laplacian", |bch| {
            bch.iter(|| laplacian(&phi, &beta, &mut out).unwrap())
        });
        g.bench_function("ghost-fill", |bch| {
            bch.iter(|| fill_ghosts(&mut phi, &b, 0.0, pressure_bc).unwrap())
        });
        g.finish();
    }
    let grid = Grid::new([0.0; 3], [60, 3, 120], [0.005; 3]).unwrap();
    let size = grid.size();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let n = 50_000;
    let pts: Vec<Vec3> = (0..n)
        .map(|_| Vec3::from_fn(|a, _| size[a] * rng.random::<f64>()))
        .collect();
    let radii = vec![0.00125; n]; // 2.5 mm glass beads in 5 mm cells
    let phi = CellField::from_fn(&grid, |p| p.x + p.z);
    let mut vals = vec![0.0; n];
    let mut solid = CellField::zeros(&grid);
    let mut work = SolidVolume::new();
    let mut g = c.benchmark_group("mesh/particles-50k");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("interpolate", |bch| {
        bch.iter(|| par_interpolate(&phi, &pts, &mut vals).unwrap())
    });
    g.bench_function("solid-volume", |bch| {
        bch.iter(|| work.compute(&pts, &radii, &mut solid).unwrap())
    });
    g.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);

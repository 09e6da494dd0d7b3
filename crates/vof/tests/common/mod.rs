//! Set-ups shared by the interface tests: water and air, a disc of liquid and a
//! discretely divergence-free face flux, on a 2-D grid in the x–z plane with square cells.
// Each test binary uses a subset of these.
#![allow(dead_code)]

use sluice_mesh::{Axis, CellField, Grid, StaggeredVector, Vec3};
use sluice_vof::{Fluid, Mixture};

/// Water (1000 kg/m³, 1 mPa s) and air (1 kg/m³, 18 µPa s): density ratio 1000.
pub const WATER_AIR: Mixture = Mixture {
    liquid: Fluid {
        density: 1000.0,
        viscosity: 1e-3,
    },
    gas: Fluid {
        density: 1.0,
        viscosity: 1.8e-5,
    },
};

/// The cell-averaged indicator of the disc of radius `r` about `centre` (x, z), by 8 × 8
/// sub-samples a cell.
pub fn disc(g: &Grid, centre: [f64; 2], r: f64) -> CellField {
    let h = g.h(Axis::X);
    CellField::from_fn(g, |x: Vec3| {
        let mut inside = 0;
        for a in 0..8 {
            for b in 0..8 {
                let px = x.x + (a as f64 + 0.5) / 8.0 * h - 0.5 * h;
                let pz = x.z + (b as f64 + 0.5) / 8.0 * h - 0.5 * h;
                if (px - centre[0]).powi(2) + (pz - centre[1]).powi(2) < r * r {
                    inside += 1;
                }
            }
        }
        inside as f64 / 64.0
    })
}

/// Discretely divergence-free face flux from a stream function at the cell corners:
/// `φ_x = ∂ψ/∂z`, `φ_z = −∂ψ/∂x` (the x–z plane, the grid's origin at 0).
pub fn stream_flux(g: &Grid, psi: impl Fn(f64, f64) -> f64 + Sync) -> StaggeredVector {
    let h = g.h(Axis::X);
    let mut f = StaggeredVector::zeros(g);
    f.x.par_set_interior(|[i, _, k]| {
        let x = i as f64 * h;
        (psi(x, (k + 1) as f64 * h) - psi(x, k as f64 * h)) / h
    });
    f.z.par_set_interior(|[i, _, k]| {
        let z = k as f64 * h;
        -(psi((i + 1) as f64 * h, z) - psi(i as f64 * h, z)) / h
    });
    f
}

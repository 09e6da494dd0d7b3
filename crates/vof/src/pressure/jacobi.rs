//! Jacobi (diagonal) preconditioner: `z_c = r_c / A_cc`.
//!
//! The cheap option: no set-up beyond the diagonal, perfectly parallel, but the CG
//! iteration count grows like the grid size `N` along an axis (the condition number of
//! the Laplacian grows like `N²`).

use rayon::prelude::*;

/// Inverse diagonal of the pressure operator.
#[derive(Clone, Debug, Default)]
pub struct Jacobi {
    inv_diag: Vec<f64>,
}

impl Jacobi {
    /// A preconditioner for the diagonal `diag` (entries ≤ 0 give 0: a cell with no
    /// faces has no equation).
    pub fn new(diag: &[f64]) -> Jacobi {
        let mut j = Jacobi {
            inv_diag: vec![0.0; diag.len()],
        };
        j.refresh(diag);
        j
    }

    /// Refreshes the inverse diagonal in place.
    pub fn refresh(&mut self, diag: &[f64]) {
        self.inv_diag.resize(diag.len(), 0.0);
        for (inv, &d) in self.inv_diag.iter_mut().zip(diag) {
            *inv = if d > 0.0 { 1.0 / d } else { 0.0 };
        }
    }

    /// `z = D⁻¹ r`.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        z.par_chunks_mut(16384)
            .zip(r.par_chunks(16384))
            .zip(self.inv_diag.par_chunks(16384))
            .for_each(|((z, r), d)| {
                for ((z, r), d) in z.iter_mut().zip(r).zip(d) {
                    *z = r * d;
                }
            });
    }
}

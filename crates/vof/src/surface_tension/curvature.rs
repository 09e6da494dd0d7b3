//! CSF curvature, equation (8) of Li & Li (2017): `κ = −∇·(∇γ̃/|∇γ̃|)` from a smoothed
//! liquid fraction `γ̃` (Brackbill, Kothe & Zemach 1992, J. Comput. Phys. 100:335).
//!
//! Smoothing: `passes` sweeps of the separable 1-2-1 (binomial) filter
//! `γ̃_c ← (γ̃_{c−e_a} + 2γ̃_c + γ̃_{c+e_a})/4` along each active axis in turn, i.e. the
//! 3×3 (3×3×3) kernel `[1 2 1]⊗[1 2 1](⊗[1 2 1])/16 (/64)` per pass, ghosts refilled
//! with the liquid-fraction rule before every sweep. This is the compact kernel of
//! Williams, Kothe & Puckett (1998, "Accuracy and convergence of continuum surface
//! tension models") at two cells' support per pass; the VOF field itself is not changed.
//!
//! Discretisation (Rudman 1998; Francois et al. 2006, J. Comput. Phys. 213:141):
//!
//! * on each face, the gradient of `γ̃`: the normal component from the two cells,
//!   `(γ̃_c − γ̃_{c−e_a})/h_a`, the tangential ones as the mean of the two cells' central
//!   differences `(γ̃_{c+e_b} − γ̃_{c−e_b})/(2h_b)`;
//! * the face-normal component of the unit normal `n_a = (∇γ̃)_a/|∇γ̃|` (0 where
//!   `|∇γ̃| ≤ 10⁻⁸/h`, far from the interface);
//! * `κ_c = −Σ_a (n_{a,c+e_a} − n_{a,c})/h_a`, the divergence of the face normals.
//!
//! With γ = 1 in the liquid, `κ > 0` for a drop: `1/R` for a circle, `2/R` for a sphere.
//! The scheme is consistent but, with a kernel of fixed width in cells, converges slowly
//! (first order at best, Williams et al. 1998; Cummins, Francois & Kothe 2005): see
//! `tests/surface_tension.rs` for the measured errors.

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceLocation, Field, Grid, MeshError, StaggeredVector, divergence,
    fill_ghosts, liquid_fraction_bc,
};

/// Work fields of the CSF curvature and its result.
#[derive(Debug, Clone)]
pub struct CsfCurvature {
    smoothed: CellField,
    scratch: CellField,
    normal: StaggeredVector,
    kappa: CellField,
}

impl CsfCurvature {
    /// Work fields for `grid`.
    pub fn new(grid: &Grid) -> CsfCurvature {
        CsfCurvature {
            smoothed: CellField::zeros(grid),
            scratch: CellField::zeros(grid),
            normal: StaggeredVector::zeros(grid),
            kappa: CellField::zeros(grid),
        }
    }

    /// The curvature `κ` (m⁻¹) of the liquid fraction `gamma` (interior samples read;
    /// its ghosts are not) with `passes` smoothing passes, at time `time` for the ghost
    /// rule of `boundaries`. The result's ghosts are not filled.
    pub fn compute(
        &mut self,
        gamma: &CellField,
        boundaries: &Boundaries,
        time: f64,
        passes: usize,
    ) -> Result<&CellField, MeshError> {
        self.smoothed.copy_from(gamma)?;
        let grid = gamma.grid().clone();
        for _ in 0..passes {
            for axis in Axis::ALL {
                if !grid.is_active(axis) {
                    continue;
                }
                fill_ghosts(&mut self.smoothed, boundaries, time, liquid_fraction_bc)?;
                let s = &self.smoothed;
                let a = axis.index();
                self.scratch.par_set_interior(|ijk| {
                    let (mut lo, mut hi) = (ijk, ijk);
                    lo[a] -= 1;
                    hi[a] += 1;
                    0.25 * (at(s, lo) + 2.0 * at(s, ijk) + at(s, hi))
                });
                std::mem::swap(&mut self.smoothed, &mut self.scratch);
            }
        }
        fill_ghosts(&mut self.smoothed, boundaries, time, liquid_fraction_bc)?;
        face_normal_axis(&self.smoothed, &mut self.normal.x);
        face_normal_axis(&self.smoothed, &mut self.normal.y);
        face_normal_axis(&self.smoothed, &mut self.normal.z);
        divergence(&self.normal, &mut self.kappa)?;
        self.kappa.par_for_each_interior_mut(|_, k| *k = -*k);
        Ok(&self.kappa)
    }

    /// The curvature of the last [`CsfCurvature::compute`] (m⁻¹).
    pub fn curvature(&self) -> &CellField {
        &self.kappa
    }

    /// The smoothed liquid fraction `γ̃` of the last computation (ghosts filled).
    pub fn smoothed(&self) -> &CellField {
        &self.smoothed
    }
}

#[inline]
fn at(f: &CellField, [i, j, k]: [isize; 3]) -> f64 {
    f.get(i, j, k)
}

/// The face-normal component of `∇γ̃/|∇γ̃|` on the faces normal to `L::AXIS`.
fn face_normal_axis<L: FaceLocation>(s: &CellField, out: &mut Field<L>) {
    let grid = s.grid().clone();
    let axis = L::AXIS;
    if !grid.is_active(axis) {
        out.par_set_interior(|_| 0.0);
        return;
    }
    let a = axis.index();
    let h = grid.spacing();
    let others: Vec<usize> = axis
        .others()
        .into_iter()
        .filter(|b| grid.is_active(*b))
        .map(|b| b.index())
        .collect();
    let floor = 1e-8 / h[a];
    out.par_set_interior(|ijk| {
        let mut lo = ijk;
        lo[a] -= 1;
        let ga = (at(s, ijk) - at(s, lo)) / h[a];
        let mut norm2 = ga * ga;
        for &b in &others {
            let shift = |p: [isize; 3], d: isize| {
                let mut q = p;
                q[b] += d;
                at(s, q)
            };
            let gb = (shift(ijk, 1) - shift(ijk, -1) + shift(lo, 1) - shift(lo, -1)) / (4.0 * h[b]);
            norm2 += gb * gb;
        }
        let norm = norm2.sqrt();
        if norm > floor { ga / norm } else { 0.0 }
    });
}

//! Finite-volume operators on the staggered grid, named after the locations they map.
//!
//! With `e_a` the unit index step and `h_a` the spacing along axis `a`, and faces `f`
//! the low faces of cells `f`:
//!
//! * [`face_gradient`]: `(∂φ/∂x_a)_f = (φ_f − φ_{f−1}) / h_a` on the faces of each active
//!   axis (cell → face);
//! * [`divergence`]: `(∇·u)_c = Σ_a (u_{a,c+e_a} − u_{a,c}) / h_a` (face → cell);
//! * [`laplacian`]: `(∇·(β∇φ))_c = Σ_a [β_{c+e_a}(φ_{c+e_a} − φ_c) − β_c(φ_c − φ_{c−e_a})] / h_a²`
//!   with `β` on faces (the pressure operator with `β = ε/ρ`);
//! * [`cell_to_face`] (arithmetic mean), [`cell_to_face_harmonic`] (harmonic mean, for
//!   coefficients that jump), [`face_to_cell`] (mean of the two faces of a cell).
//!
//! All are second-order accurate on smooth fields and exact for linear `φ` (the Laplacian
//! with constant `β` is exact for quadratics). Flat axes contribute nothing: a flat
//! axis' gradient component is zero and its fluxes are left out of the divergence.
//! Operators read ghosts (fill them first with [`crate::fill_ghosts`]) and write only
//! the interior of their output, in parallel over z-slabs; they never allocate.

use crate::field::{
    Cell, CellField, CellVectorField, FaceLocation, Field, Location, StaggeredVector,
};
use crate::{Axis, MeshError, Real};

fn same_grid<A: Location, B: Location>(a: &Field<A>, b: &Field<B>) -> Result<(), MeshError> {
    a.check_same_grid(b.grid())
}

/// Index step of one sample along `axis` in storage of `f`.
#[inline]
fn step<L: Location>(f: &Field<L>, axis: Axis) -> usize {
    f.strides()[axis.index()]
}

/// Face gradient along `L::AXIS` of the cell field `phi` on every interior face
/// (boundary faces included, using `phi`'s ghosts). Zero on a flat axis.
pub fn face_gradient_axis<L: FaceLocation>(
    phi: &CellField,
    out: &mut Field<L>,
) -> Result<(), MeshError> {
    same_grid(phi, out)?;
    let axis = L::AXIS;
    if !phi.grid().is_active(axis) {
        out.par_set_interior(|_| 0.0);
        return Ok(());
    }
    let inv_h = 1.0 / phi.grid().h(axis);
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let (lo, hi) = (phi.line_shifted(axis, -1, j, k, n), phi.line(0, j, k, n));
        for (i, v) in o.iter_mut().enumerate() {
            *v = (hi[i] - lo[i]) * inv_h;
        }
    });
    Ok(())
}

/// Face gradient `∇φ` of a cell field on the faces of all three axes.
pub fn face_gradient(phi: &CellField, out: &mut StaggeredVector) -> Result<(), MeshError> {
    face_gradient_axis(phi, &mut out.x)?;
    face_gradient_axis(phi, &mut out.y)?;
    face_gradient_axis(phi, &mut out.z)
}

/// The low and high faces of the cells of row `(j, k)` along `L::AXIS` (`n` cells), or
/// `None` on a flat axis.
#[inline]
fn cell_faces<L: FaceLocation>(
    u: &Field<L>,
    active: bool,
    j: isize,
    k: isize,
    n: usize,
) -> Option<[&[Real]; 2]> {
    active.then(|| [u.line(0, j, k, n), u.line_shifted(L::AXIS, 1, j, k, n)])
}

/// `(u_{c+e} − u_c)/h` at cell `i` of a row from [`cell_faces`], zero on a flat axis.
#[inline(always)]
fn face_difference(faces: &Option<[&[Real]; 2]>, inv_h: Real, i: usize) -> Real {
    faces.map_or(0.0, |[lo, hi]| (hi[i] - lo[i]) * inv_h)
}

/// Divergence of face-normal components `u` (per unit volume: `Σ_a Δ_a u_a / h_a`).
pub fn divergence(u: &StaggeredVector, out: &mut CellField) -> Result<(), MeshError> {
    same_grid(&u.x, out)?;
    same_grid(&u.y, out)?;
    same_grid(&u.z, out)?;
    let g = out.grid().clone();
    let act = Axis::ALL.map(|a| g.is_active(a));
    let inv = g.spacing().map(|h| 1.0 / h);
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let fx = cell_faces(&u.x, act[0], j, k, n);
        let fy = cell_faces(&u.y, act[1], j, k, n);
        let fz = cell_faces(&u.z, act[2], j, k, n);
        for (i, v) in o.iter_mut().enumerate() {
            *v = face_difference(&fx, inv[0], i)
                + face_difference(&fy, inv[1], i)
                + face_difference(&fz, inv[2], i);
        }
    });
    Ok(())
}

/// The flux difference `[β_{c+e}(φ_{c+e} − φ_c) − β_c(φ_c − φ_{c−e})]/h²` along
/// `L::AXIS` at the cells of row `(j, k)`, added to `out`; nothing on a flat axis.
#[inline]
fn add_flux_difference<L: FaceLocation>(
    phi: &CellField,
    beta: &Field<L>,
    active: bool,
    inv_h2: Real,
    (j, k): (isize, isize),
    out: &mut [Real],
) {
    if !active {
        return;
    }
    let n = out.len();
    let a = L::AXIS;
    let (pm, p0, pp) = (
        phi.line_shifted(a, -1, j, k, n),
        phi.line(0, j, k, n),
        phi.line_shifted(a, 1, j, k, n),
    );
    let (bl, bh) = (beta.line(0, j, k, n), beta.line_shifted(a, 1, j, k, n));
    for (i, v) in out.iter_mut().enumerate() {
        *v += (bh[i] * (pp[i] - p0[i]) - bl[i] * (p0[i] - pm[i])) * inv_h2;
    }
}

/// Variable-coefficient Laplacian `∇·(β∇φ)` with `β` on faces (symmetric in the two
/// cells of a face, as the pressure matrix needs).
pub fn laplacian(
    phi: &CellField,
    beta: &StaggeredVector,
    out: &mut CellField,
) -> Result<(), MeshError> {
    same_grid(phi, out)?;
    same_grid(&beta.x, out)?;
    same_grid(&beta.y, out)?;
    same_grid(&beta.z, out)?;
    let g = out.grid().clone();
    let act = Axis::ALL.map(|a| g.is_active(a));
    let inv2 = g.spacing().map(|h| 1.0 / (h * h));
    out.par_rows_mut(|j, k, o| {
        o.fill(0.0);
        add_flux_difference(phi, &beta.x, act[0], inv2[0], (j, k), o);
        add_flux_difference(phi, &beta.y, act[1], inv2[1], (j, k), o);
        add_flux_difference(phi, &beta.z, act[2], inv2[2], (j, k), o);
    });
    Ok(())
}

/// Constant-coefficient Laplacian `β ∇²φ`.
pub fn laplacian_const(phi: &CellField, beta: Real, out: &mut CellField) -> Result<(), MeshError> {
    same_grid(phi, out)?;
    let g = out.grid().clone();
    // A flat axis gets step 0 and weight 0: its term vanishes without a branch.
    let terms: [(usize, Real); 3] = Axis::ALL.map(|a| {
        if g.is_active(a) {
            (step(phi, a), beta / (g.h(a) * g.h(a)))
        } else {
            (0, 0.0)
        }
    });
    let p = phi.data();
    out.par_set_interior(|[i, j, k]| {
        let c = phi.index(i, j, k);
        let mut s = 0.0;
        for &(st, w) in &terms {
            s += (p[c + st] - 2.0 * p[c] + p[c - st]) * w;
        }
        s
    });
    Ok(())
}

/// Interpolates the cell field `phi` to the faces along `L::AXIS` with `mean(φ_{f−1},
/// φ_f)`; on a flat axis both faces take the cell value.
fn cell_to_face_with<L: FaceLocation>(
    phi: &CellField,
    out: &mut Field<L>,
    mean: impl Fn(Real, Real) -> Real + Sync,
) -> Result<(), MeshError> {
    same_grid(phi, out)?;
    let p = phi.data();
    if !phi.grid().is_active(L::AXIS) {
        let a = L::AXIS.index();
        out.par_set_interior(|mut ijk| {
            ijk[a] = 0;
            p[phi.index(ijk[0], ijk[1], ijk[2])]
        });
        return Ok(());
    }
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let (lo, hi) = (phi.line_shifted(L::AXIS, -1, j, k, n), phi.line(0, j, k, n));
        for (i, v) in o.iter_mut().enumerate() {
            *v = mean(lo[i], hi[i]);
        }
    });
    Ok(())
}

/// Arithmetic cell → face interpolation along `L::AXIS`: `(φ_{f−1} + φ_f)/2`.
pub fn cell_to_face_axis<L: FaceLocation>(
    phi: &CellField,
    out: &mut Field<L>,
) -> Result<(), MeshError> {
    cell_to_face_with(phi, out, |a, b| 0.5 * (a + b))
}

/// Arithmetic cell → face interpolation on the faces of all three axes.
pub fn cell_to_face(phi: &CellField, out: &mut StaggeredVector) -> Result<(), MeshError> {
    cell_to_face_axis(phi, &mut out.x)?;
    cell_to_face_axis(phi, &mut out.y)?;
    cell_to_face_axis(phi, &mut out.z)
}

/// Harmonic cell → face interpolation `2φ_{f−1}φ_f/(φ_{f−1} + φ_f)` (0 where the sum
/// is 0) on the faces of all three axes: the series conductance of two half cells.
pub fn cell_to_face_harmonic(phi: &CellField, out: &mut StaggeredVector) -> Result<(), MeshError> {
    let hm = |a: Real, b: Real| {
        if a + b != 0.0 {
            2.0 * a * b / (a + b)
        } else {
            0.0
        }
    };
    cell_to_face_with(phi, &mut out.x, hm)?;
    cell_to_face_with(phi, &mut out.y, hm)?;
    cell_to_face_with(phi, &mut out.z, hm)
}

/// Face → cell interpolation along `L::AXIS`: `(u_c + u_{c+e})/2`.
pub fn face_to_cell_axis<L: FaceLocation>(
    u: &Field<L>,
    out: &mut Field<Cell>,
) -> Result<(), MeshError> {
    same_grid(u, out)?;
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let (lo, hi) = (u.line(0, j, k, n), u.line_shifted(L::AXIS, 1, j, k, n));
        for (i, v) in o.iter_mut().enumerate() {
            *v = 0.5 * (lo[i] + hi[i]);
        }
    });
    Ok(())
}

/// Face → cell interpolation of every component of a staggered vector.
pub fn face_to_cell(u: &StaggeredVector, out: &mut CellVectorField) -> Result<(), MeshError> {
    face_to_cell_axis(&u.x, &mut out.x)?;
    face_to_cell_axis(&u.y, &mut out.y)?;
    face_to_cell_axis(&u.z, &mut out.z)
}

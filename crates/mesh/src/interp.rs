//! Trilinear interpolation of located fields at arbitrary points.
//!
//! Along each active axis the point falls between two sample points of the field's
//! location (cell centres or faces) and takes the linear weights of its position between
//! them; the three axes multiply (trilinear, second-order, exact for fields linear in
//! each coordinate). Between a wall and the first cell centre the lower sample is a
//! ghost, so fill ghosts first: a Dirichlet ghost `2v − φ₀` makes the interpolant pass
//! through `v` at the wall. Points outside the domain box are clamped onto it (a
//! particle slightly outside gets the boundary value, never a read out of bounds).
//! Along a flat axis a cell-centred field is constant; a face field normal to a flat
//! axis is interpolated between its two faces.

use rayon::prelude::*;

use crate::field::{CellVectorField, Field, Location, StaggeredVector};
use crate::{Axis, MeshError, Real, Vec3};

/// The two sample indices and the weight of the upper one along `axis` for coordinate
/// `x`.
#[inline]
fn axis_taps<L: Location>(field: &Field<L>, axis: Axis, x: Real) -> (isize, isize, Real) {
    let grid = field.grid();
    let a = axis.index();
    let (o, h, n) = (grid.origin()[a], grid.spacing()[a], grid.cells()[a]);
    let staggered = L::STAGGERED == Some(axis);
    if n == 1 && !staggered {
        return (0, 0, 0.0);
    }
    // Position in sample units, clamped to the domain (NaN goes to the low end).
    let mut s = ((x - o) / h).max(0.0).min(n as Real);
    if s.is_nan() {
        s = 0.0;
    }
    if !staggered {
        s -= 0.5;
    }
    let last = field.dims()[a] as isize + field.ghosts()[a] as isize - 1;
    let i0 = (s.floor() as isize).clamp(-(field.ghosts()[a] as isize), last - 1);
    (i0, i0 + 1, s - i0 as Real)
}

/// The value of `field` at point `p` (m) by trilinear interpolation; see module docs.
#[inline]
pub fn interpolate<L: Location>(field: &Field<L>, p: Vec3) -> Real {
    let (i0, i1, wx) = axis_taps(field, Axis::X, p.x);
    let (j0, j1, wy) = axis_taps(field, Axis::Y, p.y);
    let (k0, k1, wz) = axis_taps(field, Axis::Z, p.z);
    let line = |j: isize, k: isize| {
        let a = field.get(i0, j, k);
        a + wx * (field.get(i1, j, k) - a)
    };
    let plane = |k: isize| {
        let a = line(j0, k);
        a + wy * (line(j1, k) - a)
    };
    let a = plane(k0);
    a + wz * (plane(k1) - a)
}

/// The vector of a staggered (MAC) field at `p`, each component interpolated from its
/// own faces.
#[inline]
pub fn interpolate_velocity(u: &StaggeredVector, p: Vec3) -> Vec3 {
    Vec3::new(
        interpolate(&u.x, p),
        interpolate(&u.y, p),
        interpolate(&u.z, p),
    )
}

/// The vector of a cell-centred vector field at `p`.
#[inline]
pub fn interpolate_cell_vector(v: &CellVectorField, p: Vec3) -> Vec3 {
    Vec3::new(
        interpolate(&v.x, p),
        interpolate(&v.y, p),
        interpolate(&v.z, p),
    )
}

/// Interpolates `field` at every point, in parallel; `out[n]` receives the value at
/// `points[n]`. Errors when the lengths differ.
pub fn par_interpolate<L: Location>(
    field: &Field<L>,
    points: &[Vec3],
    out: &mut [Real],
) -> Result<(), MeshError> {
    check_len(points.len(), out.len())?;
    out.par_iter_mut()
        .zip(points.par_iter())
        .for_each(|(o, &p)| *o = interpolate(field, p));
    Ok(())
}

/// Interpolates a staggered vector at every point, in parallel.
pub fn par_interpolate_velocity(
    u: &StaggeredVector,
    points: &[Vec3],
    out: &mut [Vec3],
) -> Result<(), MeshError> {
    check_len(points.len(), out.len())?;
    out.par_iter_mut()
        .zip(points.par_iter())
        .for_each(|(o, &p)| *o = interpolate_velocity(u, p));
    Ok(())
}

fn check_len(points: usize, out: usize) -> Result<(), MeshError> {
    if points == out {
        Ok(())
    } else {
        Err(MeshError::Mismatch(format!(
            "{points} points but an output buffer of {out}"
        )))
    }
}

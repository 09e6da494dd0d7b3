//! Whole-field operations on the staggered face fields of the coupler.

use sluice_mesh::StaggeredVector;

use crate::CouplingError;

/// `out = a` on every face (ghosts included).
pub(super) fn copy_faces(
    out: &mut StaggeredVector,
    a: &StaggeredVector,
) -> Result<(), CouplingError> {
    out.x.copy_from(&a.x)?;
    out.y.copy_from(&a.y)?;
    out.z.copy_from(&a.z)?;
    Ok(())
}

/// `out += s · a` on every face.
pub(super) fn add_scaled(out: &mut StaggeredVector, a: &StaggeredVector, s: f64) {
    out.x
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.x.get(i, j, k));
    out.y
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.y.get(i, j, k));
    out.z
        .par_for_each_interior_mut(|[i, j, k], v| *v += s * a.z.get(i, j, k));
}

/// `out = Δt (S − K u)` on every face: the impulse density the fluid step gave.
pub(super) fn combine(
    out: &mut StaggeredVector,
    source: &StaggeredVector,
    implicit: &StaggeredVector,
    u: &StaggeredVector,
    dt: f64,
) {
    out.x.par_set_interior(|[i, j, k]| {
        dt * (source.x.get(i, j, k) - implicit.x.get(i, j, k) * u.x.get(i, j, k))
    });
    out.y.par_set_interior(|[i, j, k]| {
        dt * (source.y.get(i, j, k) - implicit.y.get(i, j, k) * u.y.get(i, j, k))
    });
    out.z.par_set_interior(|[i, j, k]| {
        dt * (source.z.get(i, j, k) - implicit.z.get(i, j, k) * u.z.get(i, j, k))
    });
}

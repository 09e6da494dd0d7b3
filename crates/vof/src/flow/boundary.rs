//! The flow's velocity boundary conditions beyond the mesh's rules: superficial inlet
//! speeds through a void fraction, and the ghost fill of the face velocity with moving
//! walls and the outlets' backflow.

use sluice_mesh::{Axis, Boundaries, FaceVelocity, Side, StaggeredVector, fill_ghosts_at};

use crate::FlowError;
use crate::outlet::Outlets;

/// Makes the prescribed speed of every velocity-inlet face a superficial one: the face
/// velocity becomes `speed / ε_face`, the interstitial speed, so that the volume flux
/// `ε u A` through the face is `speed × A`, the gas flow a fluidised bed is run at,
/// whether or not particles lie on the inlet. Without particles (ε = 1) nothing changes.
pub(super) fn superficial_inlets(u: &mut StaggeredVector, eps: &StaggeredVector, b: &Boundaries) {
    for side in Side::ALL {
        match side.axis() {
            Axis::X => superficial_side(&mut u.x, &eps.x, b, side),
            Axis::Y => superficial_side(&mut u.y, &eps.y, b, side),
            Axis::Z => superficial_side(&mut u.z, &eps.z, b, side),
        }
    }
}

/// [`superficial_inlets`] on the boundary faces of `side`, for the velocity component
/// `u` normal to it and its face void fraction `eps`.
fn superficial_side<L: sluice_mesh::Location>(
    u: &mut sluice_mesh::Field<L>,
    eps: &sluice_mesh::Field<L>,
    b: &Boundaries,
    side: sluice_mesh::Side,
) {
    let axis = side.axis();
    let n = u.grid().cells();
    if !u.grid().is_active(axis) {
        return;
    }
    let [ta, tb] = axis.others();
    let face = if side.is_max() { n[axis.index()] } else { 0 } as isize;
    for t1 in 0..n[tb.index()] {
        for t0 in 0..n[ta.index()] {
            if !matches!(
                b.kind_at(side, [t0, t1]),
                sluice_mesh::PatchKind::VelocityInlet { .. }
            ) {
                continue;
            }
            let mut ijk = [0isize; 3];
            ijk[axis.index()] = face;
            ijk[ta.index()] = t0 as isize;
            ijk[tb.index()] = t1 as isize;
            let [i, j, k] = ijk;
            *u.get_mut(i, j, k) /= eps.get(i, j, k);
        }
    }
}

/// Fills the ghosts of every component of the face velocity `u` at time `t`: the mesh's
/// velocity rule, the walls' tangential speeds `wall` and the outlets' backflow
/// ([`Outlets::velocity_rule`]).
pub(super) fn fill_face_ghosts(
    u: &mut FaceVelocity,
    boundaries: &Boundaries,
    outlets: &Outlets,
    wall: [[f64; 3]; 6],
    t: f64,
) -> Result<(), FlowError> {
    fill_ghosts_at(
        &mut u.x,
        boundaries,
        t,
        outlets.velocity_rule(Axis::X, wall),
    )?;
    fill_ghosts_at(
        &mut u.y,
        boundaries,
        t,
        outlets.velocity_rule(Axis::Y, wall),
    )?;
    fill_ghosts_at(
        &mut u.z,
        boundaries,
        t,
        outlets.velocity_rule(Axis::Z, wall),
    )?;
    Ok(())
}

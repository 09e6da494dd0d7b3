//! The checks of a flow step: non-finite values, the void fraction's volume source in a
//! sealed domain, and the steady-state residual.

use sluice_mesh::{Boundaries, CellField, Field, Grid, Location, PatchKind, Side};

use super::FlowModel;
use crate::FlowError;

/// The largest change of the void fraction's volume over a step, relative to the
/// particles' volume `Σ (1 − ε) V`, that a domain sealed by walls and periodic sides
/// accepts. The mixture is incompressible, so in a sealed domain `Σ ∂ε/∂t V` is zero
/// but for the caps of particles pressed into a wall by their DEM contacts, which lie
/// outside the grid: their change is a few 1e-7 of the particles' volume per step in a
/// suspension of 1 mm beads against the walls (overlaps of ~1e-3 d). 1e-5 passes that
/// and stops a void fraction that loses volume or a source from outside, which removing
/// the mean of the pressure equation's right-hand side would hide.
pub const MAX_VOLUME_SOURCE: f64 = 1e-5;

/// A field name and its first non-finite sample, if any.
pub(super) type Check = (&'static str, Option<([isize; 3], f64)>);

pub(super) fn first_non_finite<L: Location>(f: &Field<L>) -> Option<([isize; 3], f64)> {
    // One serial pass, no allocation (the mesh's parallel sum collects slab sums).
    f.find_interior(|v| !v.is_finite())
}

pub(super) fn max_diff<L: Location>(a: &Field<L>, b: &Field<L>) -> f64 {
    let mut m: f64 = 0.0;
    a.for_each_interior(|[i, j, k], v| m = m.max((v - b.get(i, j, k)).abs()));
    m
}

pub(super) fn report<const N: usize>(checks: [Check; N], step: u64) -> Result<(), FlowError> {
    for (field, found) in checks {
        if let Some((sample, value)) = found {
            return Err(FlowError::NonFinite {
                field,
                sample,
                step,
                value,
            });
        }
    }
    Ok(())
}

/// Refuses a step whose void fraction changes its volume, from `eps[0]` to `eps[1]`,
/// in a domain sealed by walls and periodic sides beyond [`MAX_VOLUME_SOURCE`] of the
/// particles' volume ([`FlowError::VolumeSource`], at step `step`).
pub(super) fn volume_source(
    b: &Boundaries,
    grid: &Grid,
    eps: &[CellField; 2],
    step: u64,
) -> Result<(), FlowError> {
    let sealed = Side::ALL
        .iter()
        .map(|&s| b.default_kind(s))
        .chain(b.patches().iter().map(|p| &p.kind))
        .all(|k| {
            matches!(
                k,
                PatchKind::NoSlipWall | PatchKind::FreeSlipWall | PatchKind::Periodic
            )
        });
    if !sealed {
        return Ok(());
    }
    let v = grid.cell_volume();
    let (mut change, mut solid) = (0.0, 0.0);
    eps[1].for_each_interior(|[i, j, k], e1| {
        change += (e1 - eps[0].get(i, j, k)) * v;
        solid += (1.0 - e1) * v;
    });
    let relative = if solid > 0.0 {
        change.abs() / solid
    } else {
        0.0
    };
    if relative > MAX_VOLUME_SOURCE || (solid == 0.0 && change != 0.0) {
        return Err(FlowError::VolumeSource {
            step,
            change,
            solid,
            relative,
        });
    }
    Ok(())
}

impl FlowModel {
    /// The predictor is checked before the solve, so a bad force or coefficient is
    /// reported where it entered rather than as a failed solve.
    pub(super) fn check_finite_star(&self) -> Result<(), FlowError> {
        let checks: [Check; 3] = [
            ("predicted velocity.x", first_non_finite(&self.star.x)),
            ("predicted velocity.y", first_non_finite(&self.star.y)),
            ("predicted velocity.z", first_non_finite(&self.star.z)),
        ];
        report(checks, self.steps)
    }

    pub(super) fn check_finite(&self) -> Result<(), FlowError> {
        let checks: [Check; 4] = [
            ("velocity.x", first_non_finite(&self.velocity.x)),
            ("velocity.y", first_non_finite(&self.velocity.y)),
            ("velocity.z", first_non_finite(&self.velocity.z)),
            ("pressure", first_non_finite(&self.pressure)),
        ];
        report(checks, self.steps)
    }
}

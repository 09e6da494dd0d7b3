//! Boundary conditions: one ghost-fill routine for every field, every side.
//!
//! [`fill_ghosts`] takes a field of any location, the [`Boundaries`], a time `t` and a
//! *rule* mapping the [`PatchKind`] of each boundary face to a [`Bc`]. The 1-D stencil is
//! written once and applied along each active axis in turn (x, then y, then z); each pass
//! covers the ghost layers already filled by the previous passes, so edge and corner
//! ghosts get values (a mirror of mirrors) and a field that is linear and consistent with
//! the conditions stays linear in its ghosts.
//!
//! Two cases, picked from the field's location relative to the side:
//!
//! * **centred** (a cell field, or a face field of another axis): the boundary lies half a
//!   cell beyond the first sample. Ghost `m` (1 = nearest) mirrors interior sample `m`:
//!   Dirichlet `v`: `φ_ghost = 2v − φ_mirror`; Neumann `g` (outward normal gradient):
//!   `φ_ghost = φ_mirror + g·d` with `d = (2m − 1)h` the distance between the two.
//! * **normal** (a face field on the faces of the side's axis): the boundary face is a
//!   sample. Dirichlet sets it to `v` and ghosts to `2v − φ_mirror` (odd reflection);
//!   Neumann sets it to `φ_1 + g·h` and ghosts to `φ_m + 2m·g·h` (even reflection about
//!   the boundary face).
//!
//! Periodic axes copy from the other end; for a normal face field face `n` is set equal
//! to face `0`, which is the unknown of the pair.
//!
//! Along an edge where a normal face field's boundary face meets another side (e.g. the
//! x-ghosts of the bottom faces of `w`), the later pass wins: the z pass sets those faces
//! to the bottom's condition, so `w = 0` on a bottom wall holds under the x ghosts too.
//!
//! The patch of a ghost line is that of the boundary face nearest to it: tangential
//! indices beyond the side are clamped to it, and a tangential face index `f` takes the
//! patch of cell `min(f, n − 1)`.
//!
//! The standard rules of sluice are [`pressure_bc`], [`liquid_fraction_bc`],
//! [`normal_velocity_bc`], [`tangential_velocity_bc`] and, for a velocity component
//! field, [`velocity_bc`]. The liquid-fraction rule is zero-gradient at a pressure
//! outlet: reversing flow there must take `backflow_liquid_fraction` in the VOF
//! solver's face fluxes, which know the flux direction; a ghost fill does not.

use crate::field::{FaceVelocity, Field, Location};
use crate::{Axis, Boundaries, MeshError, PatchKind, Real, Side};

/// A boundary condition at one boundary face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bc {
    /// The value at the boundary face.
    Dirichlet(Real),
    /// The gradient along the outward normal at the boundary face (units of the field
    /// per m).
    Neumann(Real),
    /// Linear extrapolation from the interior. For a normal face field the boundary
    /// face value is kept (a solver unknown, e.g. an outlet flux computed by the
    /// projection) and ghosts continue its slope.
    Extrapolate,
}

/// Pressure: zero gradient at walls and inlets, Dirichlet `pressure` at an outlet (on
/// an outlet's inflow faces a flow solver lowers it to the total-pressure value, with
/// [`fill_ghosts_at`]; see [`PatchKind::PressureOutlet`]).
pub fn pressure_bc(kind: &PatchKind, _side: Side, _t: Real) -> Bc {
    match kind {
        PatchKind::PressureOutlet { pressure, .. } => Bc::Dirichlet(*pressure),
        _ => Bc::Neumann(0.0),
    }
}

/// Zero normal gradient on every side (periodic sides copy): the rule of a cell
/// property continued to the boundary unchanged, such as a density, a viscosity, a void
/// fraction or a curvature.
pub fn zero_gradient_bc(_kind: &PatchKind, _side: Side, _t: Real) -> Bc {
    Bc::Neumann(0.0)
}

/// Liquid fraction γ: zero gradient at walls and outlets, Dirichlet `liquid_fraction` at
/// an inlet. Backflow at an outlet is the VOF solver's job (module docs).
pub fn liquid_fraction_bc(kind: &PatchKind, _side: Side, _t: Real) -> Bc {
    match kind {
        PatchKind::VelocityInlet {
            liquid_fraction, ..
        } => Bc::Dirichlet(*liquid_fraction),
        _ => Bc::Neumann(0.0),
    }
}

/// Velocity component normal to the side: 0 at walls, the inward speed at an inlet
/// (`speed(t)` along the inward normal, i.e. `−speed·outward_sign`); at a pressure
/// outlet the boundary face is a solver unknown (the projection sets the outflow, and any
/// backflow, from the outlet pressure), so [`Bc::Extrapolate`] keeps it and continues its
/// slope into the ghosts.
pub fn normal_velocity_bc(kind: &PatchKind, side: Side, t: Real) -> Bc {
    match kind {
        PatchKind::NoSlipWall | PatchKind::FreeSlipWall => Bc::Dirichlet(0.0),
        PatchKind::VelocityInlet { speed, .. } => {
            Bc::Dirichlet(-side.outward_sign() * speed.eval(t))
        }
        PatchKind::PressureOutlet { .. } => Bc::Extrapolate,
        PatchKind::Periodic => Bc::Neumann(0.0),
    }
}

/// Velocity component tangential to the side: 0 at no-slip walls and inlets, zero
/// gradient (no stress) at free-slip walls and outlets. A flow solver that knows the
/// direction of the flux sets it to 0 on an outlet's inflow faces instead (with
/// [`fill_ghosts_at`]; see [`PatchKind::PressureOutlet`]).
pub fn tangential_velocity_bc(kind: &PatchKind, _side: Side, _t: Real) -> Bc {
    match kind {
        PatchKind::NoSlipWall | PatchKind::VelocityInlet { .. } => Bc::Dirichlet(0.0),
        PatchKind::FreeSlipWall | PatchKind::PressureOutlet { .. } | PatchKind::Periodic => {
            Bc::Neumann(0.0)
        }
    }
}

/// The rule for the velocity component along `component`: [`normal_velocity_bc`] on the
/// sides normal to it, [`tangential_velocity_bc`] on the others.
pub fn velocity_bc(component: Axis) -> impl Fn(&PatchKind, Side, Real) -> Bc + Copy {
    move |kind, side, t| {
        if side.axis() == component {
            normal_velocity_bc(kind, side, t)
        } else {
            tangential_velocity_bc(kind, side, t)
        }
    }
}

/// Fills the ghost layers of every component of a MAC velocity with [`velocity_bc`].
pub fn fill_velocity_ghosts(
    u: &mut FaceVelocity,
    boundaries: &Boundaries,
    t: Real,
) -> Result<(), MeshError> {
    fill_ghosts(&mut u.x, boundaries, t, velocity_bc(Axis::X))?;
    fill_ghosts(&mut u.y, boundaries, t, velocity_bc(Axis::Y))?;
    fill_ghosts(&mut u.z, boundaries, t, velocity_bc(Axis::Z))
}

/// Fills every ghost sample of `field` (and, for a face field normal to a side, the
/// boundary face) from `boundaries` at time `t`, with `rule` giving the condition for
/// the patch kind at each boundary face. See the module docs for the stencils.
///
/// Errors when the boundaries were built for a grid of other cell counts.
pub fn fill_ghosts<L: Location>(
    field: &mut Field<L>,
    boundaries: &Boundaries,
    t: Real,
    rule: impl Fn(&PatchKind, Side, Real) -> Bc,
) -> Result<(), MeshError> {
    fill_ghosts_at(field, boundaries, t, |kind, side, _, t| rule(kind, side, t))
}

/// As [`fill_ghosts`], with a `rule` that also receives the position of each ghost
/// line: the field's sample indices `[s_a, s_b]` of the line along the side's two
/// tangential axes (in the order of [`Axis::others`]), which lie in the field's extended
/// range (negative or beyond the last sample on the edge and corner ghost lines). A
/// condition that differs from face to face of one patch is written so: the static
/// pressure of a pressure outlet where fluid flows back in, `p₀ − ½ρu_n²`, or its
/// tangential velocity, zero on inflow faces only.
///
/// Errors when the boundaries were built for a grid of other cell counts.
pub fn fill_ghosts_at<L: Location>(
    field: &mut Field<L>,
    boundaries: &Boundaries,
    t: Real,
    rule: impl Fn(&PatchKind, Side, [isize; 2], Real) -> Bc,
) -> Result<(), MeshError> {
    if !boundaries.fits(field.grid()) {
        return Err(MeshError::Mismatch(format!(
            "boundaries do not fit the {:?} grid of the {} field",
            field.grid().cells(),
            L::NAME
        )));
    }
    let mut done = [false; 3];
    for axis in Axis::ALL {
        if field.ghosts()[axis.index()] > 0 {
            fill_axis(field, boundaries, t, &rule, axis, done);
        }
        done[axis.index()] = true;
    }
    Ok(())
}

/// One pass along `axis`: every line along it whose tangential indices are interior,
/// or extended for the axes in `done`.
fn fill_axis<L: Location>(
    field: &mut Field<L>,
    boundaries: &Boundaries,
    t: Real,
    rule: &impl Fn(&PatchKind, Side, [isize; 2], Real) -> Bc,
    axis: Axis,
    done: [bool; 3],
) {
    let a = axis.index();
    let [ub, vb] = axis.others();
    let range = |b: Axis| {
        if done[b.index()] {
            field.extended(b)
        } else {
            field.interior(b)
        }
    };
    let (ru, rv) = (range(ub), range(vb));
    let normal = L::STAGGERED == Some(axis);
    let n = field.dims()[a] as isize;
    let stride = field.strides()[a] as isize;
    let h = field.grid().h(axis);
    let cells = field.grid().cells();
    let periodic = boundaries.is_periodic_axis(axis);
    // Patch lookup index of a tangential sample: clamp to the side's cells.
    let tangential = |b: Axis, s: isize| s.clamp(0, cells[b.index()] as isize - 1) as usize;
    for v in rv {
        for u in ru.clone() {
            let mut ijk = [0isize; 3];
            ijk[ub.index()] = u;
            ijk[vb.index()] = v;
            let base = field.index(ijk[0], ijk[1], ijk[2]) as isize;
            let data = field.data_mut();
            if periodic {
                periodic_line(data, base, stride, n, normal);
                continue;
            }
            let tu = [tangential(ub, u), tangential(vb, v)];
            for max in [false, true] {
                let side = Side::new(axis, max);
                let bc = rule(boundaries.kind_at(side, tu), side, [u, v], t);
                // Sample m of the line from the boundary inwards: low side 0, 1, …;
                // high side n−1, n−2, …
                let (first, dir) = if max {
                    (base + (n - 1) * stride, -stride)
                } else {
                    (base, stride)
                };
                boundary_line(data, first, dir, normal, bc, h);
            }
        }
    }
}

/// The 1-D stencil at one end of a line. `first` is the storage index of the sample
/// nearest the boundary (the boundary face itself for a normal field), `dir` the index
/// step inwards; ghosts lie at `first − m·dir`.
#[inline]
fn boundary_line(data: &mut [Real], first: isize, dir: isize, normal: bool, bc: Bc, h: Real) {
    let at = |m: isize| (first + m * dir) as usize;
    let ghosts = crate::field::GHOST as isize;
    if normal {
        match bc {
            Bc::Dirichlet(v) => data[at(0)] = v,
            Bc::Neumann(g) => data[at(0)] = data[at(1)] + g * h,
            Bc::Extrapolate => {}
        }
        let b = data[at(0)];
        let slope_out = b - data[at(1)];
        for m in 1..=ghosts {
            data[at(-m)] = match bc {
                Bc::Dirichlet(v) => 2.0 * v - data[at(m)],
                Bc::Neumann(g) => data[at(m)] + 2.0 * m as Real * g * h,
                Bc::Extrapolate => b + m as Real * slope_out,
            };
        }
    } else {
        let slope_out = data[at(0)] - data[at(1)];
        for m in 0..ghosts {
            data[at(-1 - m)] = match bc {
                Bc::Dirichlet(v) => 2.0 * v - data[at(m)],
                Bc::Neumann(g) => data[at(m)] + g * (2 * m + 1) as Real * h,
                Bc::Extrapolate => data[at(0)] + (m + 1) as Real * slope_out,
            };
        }
    }
}

/// Periodic copy along one line of `n` interior samples (for a normal face field, `n`
/// faces of which the last duplicates the first).
#[inline]
fn periodic_line(data: &mut [Real], base: isize, stride: isize, n: isize, normal: bool) {
    let at = |s: isize| (base + s * stride) as usize;
    let ghosts = crate::field::GHOST as isize;
    let period = if normal {
        let p = n - 1;
        data[at(p)] = data[at(0)];
        p
    } else {
        n
    };
    for m in 1..=ghosts {
        data[at(-m)] = data[at(period - m)];
        data[at(n - 1 + m)] = data[at(n - 1 + m - period)];
    }
}

//! Pressure outlets that stay stable under backflow: the total-pressure condition.
//!
//! A [`PatchKind::PressureOutlet`] holds the static pressure `p₀` of the fluid outside.
//! Where the fluid leaves (`u_n > 0`, `u_n` the velocity along the outward normal) the
//! face keeps `p = p₀` and the tangential velocity has zero normal gradient. Where fluid
//! flows back in (`u_n < 0`) it is drawn from rest at `p₀` outside, and Bernoulli's
//! equation along the inflowing streamline gives the face its static pressure
//!
//! `p_b = p₀ − ½ ρ_b u_n²`,
//!
//! `ρ_b` the density of the fluid that enters (the outlet's `backflow_liquid_fraction`
//! in a two-phase flow, the face density in one fluid), and the inflow carries no
//! tangential velocity: `u_t = 0` on inflow faces. These are OpenFOAM's `totalPressure`
//! (`p₀` the total pressure) and `pressureInletOutletVelocity` conditions. Without them
//! an inflow costs the interior no kinetic energy and nothing limits it: a splash that
//! reaches an open top drew gas in at 50 m/s. With them the inflow's dynamic pressure
//! opposes the suction that drives it.
//!
//! The condition is explicit: `u_n` is the normal velocity of the last projection
//! (`u^n` for the step to `n + 1`), the divergence-free flux that the interface
//! transport of the same step carries through the face, so a face that takes the
//! backflow γ is the face that takes the total pressure. The correction's response of
//! a face velocity to its boundary pressure is at most `|∂u_n/∂p_b| = 2Δt/(ρ_f h)` (the
//! ghost `2p_b − p_c` lies a cell from the cell centre, `ρ_f` the face density), and
//! `|∂p_b/∂u_n| = ρ_b |u_n|`, so the lag's loop gain is at most
//! `2(ρ_b/ρ_f)|u_n|Δt/h`: twice the face's Courant number where the backflow is no
//! denser than the fluid at the face (gas drawn in, or one fluid), below one at the
//! advective limit's Courant numbers (≤ 0.5), so the lagged value settles on the
//! implicit one without overshoot. A liquid backflow into a gas-filled face multiplies
//! the gain by ρ_l/ρ_g.

use sluice_mesh::{
    Axis, Bc, Boundaries, FaceVelocity, Grid, PatchKind, Real, Side, StaggeredVector, pressure_bc,
    velocity_bc,
};

use crate::Mixture;

/// The per-face state of the pressure-outlet faces: the outward normal velocity of the
/// last projection and the static pressure of the step.
#[derive(Clone, Debug)]
pub(crate) struct Outlets {
    /// Per side, face-indexed (`t_a + n_a t_b` over the side's tangential cell indices):
    /// the outward normal velocity `u_n` of the pressure-outlet faces (0 elsewhere);
    /// empty on a side without one.
    outward: [Vec<Real>; 6],
    /// Per side, face-indexed as `outward`: the static pressure (Pa) of the outlet faces.
    pressure: [Vec<Real>; 6],
    /// Per side, the tangential cell counts.
    dims: [[usize; 2]; 6],
}

/// The normal velocity component of `u` along `axis` at sample `ijk`.
fn normal_component(u: &StaggeredVector, axis: Axis, [i, j, k]: [isize; 3]) -> Real {
    match axis {
        Axis::X => u.x.get(i, j, k),
        Axis::Y => u.y.get(i, j, k),
        Axis::Z => u.z.get(i, j, k),
    }
}

/// Whether `kind` is a pressure outlet.
fn is_outlet(kind: &PatchKind) -> bool {
    matches!(kind, PatchKind::PressureOutlet { .. })
}

impl Outlets {
    /// The outlet faces of `boundaries` on `grid`, all at rest at their patch pressure.
    pub fn new(grid: &Grid, boundaries: &Boundaries) -> Outlets {
        let mut dims = [[0usize; 2]; 6];
        let mut outward: [Vec<Real>; 6] = Default::default();
        let mut pressure: [Vec<Real>; 6] = Default::default();
        for side in Side::ALL {
            let [a, b] = side.axis().others();
            let d = [grid.n(a), grid.n(b)];
            dims[side as usize] = d;
            if boundaries.is_periodic(side) || !grid.is_active(side.axis()) {
                continue;
            }
            let any = (0..d[1])
                .any(|t1| (0..d[0]).any(|t0| is_outlet(boundaries.kind_at(side, [t0, t1]))));
            if any {
                outward[side as usize] = vec![0.0; d[0] * d[1]];
                pressure[side as usize] = (0..d[0] * d[1])
                    .map(|f| {
                        match pressure_bc(boundaries.kind_at(side, [f % d[0], f / d[0]]), side, 0.0)
                        {
                            Bc::Dirichlet(p) => p,
                            _ => 0.0,
                        }
                    })
                    .collect();
            }
        }
        Outlets {
            outward,
            pressure,
            dims,
        }
    }

    /// Whether the boundaries have any pressure-outlet face.
    pub fn any(&self) -> bool {
        self.outward.iter().any(|v| !v.is_empty())
    }

    /// The boundary-face sample of `side` at tangential cell indices `t`.
    fn face_sample(grid: &Grid, side: Side, t: [usize; 2]) -> [isize; 3] {
        let axis = side.axis();
        let [a, b] = axis.others();
        let mut ijk = [0isize; 3];
        ijk[axis.index()] = if side.is_max() {
            grid.n(axis) as isize
        } else {
            0
        };
        ijk[a.index()] = t[0] as isize;
        ijk[b.index()] = t[1] as isize;
        ijk
    }

    /// Every face of the sides that hold an outlet face: the side, the face's linear
    /// index `t0 + n0 t1` and its tangential cell indices `[t0, t1]`, in that order.
    fn faces(&self) -> impl Iterator<Item = (Side, usize, [usize; 2])> + use<> {
        let dims = self.dims;
        let held: [bool; 6] = std::array::from_fn(|s| !self.outward[s].is_empty());
        Side::ALL
            .into_iter()
            .filter(move |side| held[*side as usize])
            .flat_map(move |side| {
                let d = dims[side as usize];
                (0..d[0] * d[1]).map(move |f| (side, f, [f % d[0], f / d[0]]))
            })
    }

    /// Reads the outward normal velocity of every outlet face from `u` (the velocity of
    /// the last projection).
    pub fn read_velocity(&mut self, boundaries: &Boundaries, u: &FaceVelocity) {
        let grid = u.grid();
        for (side, f, t) in self.faces() {
            self.outward[side as usize][f] = if is_outlet(boundaries.kind_at(side, t)) {
                let ijk = Outlets::face_sample(grid, side, t);
                side.outward_sign() * normal_component(u, side.axis(), ijk)
            } else {
                0.0
            };
        }
    }

    /// Sets the static pressure of every outlet face: `p₀` where the fluid leaves,
    /// `p₀ − ½ρ_b u_n²` where it flows back in, `ρ_b` the density of the patch's
    /// backflow fluid from `mixture`, or the boundary face's density `rho_face` for one
    /// fluid (`mixture` `None`).
    pub fn set_pressure(
        &mut self,
        boundaries: &Boundaries,
        rho_face: &StaggeredVector,
        mixture: Option<&Mixture>,
    ) {
        let grid = rho_face.grid();
        for (side, f, t) in self.faces() {
            let PatchKind::PressureOutlet {
                pressure,
                backflow_liquid_fraction,
            } = boundaries.kind_at(side, t)
            else {
                continue;
            };
            let s = side as usize;
            let un = self.outward[s][f];
            self.pressure[s][f] = if un < 0.0 {
                let rho = match mixture {
                    Some(m) => m.density(*backflow_liquid_fraction),
                    None => {
                        let ijk = Outlets::face_sample(grid, side, t);
                        normal_component(rho_face, side.axis(), ijk)
                    }
                };
                pressure - 0.5 * rho * un * un
            } else {
                *pressure
            };
        }
    }

    /// The static pressure of the outlet face of `side` at tangential cell indices `t`
    /// (Pa).
    pub fn pressure_at(&self, side: Side, t: [usize; 2]) -> Real {
        let s = side as usize;
        self.pressure[s][t[0] + self.dims[s][0] * t[1]]
    }

    /// The pressure rule of the ghost fill: the face's static pressure at an outlet,
    /// [`pressure_bc`] elsewhere.
    pub fn pressure_rule(&self) -> impl Fn(&PatchKind, Side, [isize; 2], Real) -> Bc + '_ {
        move |kind, side, line, t| {
            if is_outlet(kind) {
                let d = self.dims[side as usize];
                let clamp = |s: isize, n: usize| s.clamp(0, n as isize - 1) as usize;
                Bc::Dirichlet(self.pressure_at(side, [clamp(line[0], d[0]), clamp(line[1], d[1])]))
            } else {
                pressure_bc(kind, side, t)
            }
        }
    }

    /// Whether the tangential velocity component along `component` at the ghost line
    /// `line` of outlet side `side` sits on inflow: the mean outward velocity of the two
    /// boundary faces beside the sample (the cells `f − 1` and `f` along `component` of
    /// the sample's face index `f`, clamped to the side) is negative.
    fn tangential_inflow(&self, component: Axis, side: Side, line: [isize; 2]) -> bool {
        let s = side as usize;
        let d = self.dims[s];
        let [a, _] = side.axis().others();
        let along = usize::from(a != component);
        let clamp = |v: isize, n: usize| v.clamp(0, n as isize - 1) as usize;
        let mut t = [clamp(line[0], d[0]), clamp(line[1], d[1])];
        let hi = self.outward[s][t[0] + d[0] * t[1]];
        t[along] = clamp(line[along] - 1, d[along]);
        let lo = self.outward[s][t[0] + d[0] * t[1]];
        hi + lo < 0.0
    }

    /// The ghost rule of velocity component `component`: [`velocity_bc`], the no-slip
    /// walls' tangential speeds `wall` (per side, [`Side::ALL`] order) and, at a pressure
    /// outlet, a tangential velocity of zero on inflow faces and of zero normal gradient
    /// on outflow faces.
    pub fn velocity_rule(
        &self,
        component: Axis,
        wall: [[Real; 3]; 6],
    ) -> impl Fn(&PatchKind, Side, [isize; 2], Real) -> Bc + '_ {
        move |kind, side, line, t| match kind {
            PatchKind::NoSlipWall if side.axis() != component => {
                Bc::Dirichlet(wall[side as usize][component.index()])
            }
            PatchKind::PressureOutlet { .. }
                if side.axis() != component && self.tangential_inflow(component, side, line) =>
            {
                Bc::Dirichlet(0.0)
            }
            _ => velocity_bc(component)(kind, side, t),
        }
    }
}

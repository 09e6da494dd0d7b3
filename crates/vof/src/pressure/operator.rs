//! The pressure operator `A = −∇·(β∇·)` of the projection, built from face coefficients
//! and the boundary patches, as a matrix-free faer [`LinOp`].
//!
//! `β` is a face field (for the projection `β = ε_f/ρ_f`, m³ kg⁻¹); one value per face
//! makes `A` symmetric. The boundary kind of each boundary face is read through the
//! mesh's [`pressure_bc`] rule, the same rule the ghost fill of `p` uses: a Dirichlet
//! pressure (pressure outlet) adds `2β/h²` to the diagonal and `2βp_b/h²` to
//! [`PoissonOperator::dirichlet_rhs`], `p_b` the patch's pressure or, face by face, a
//! value set by [`PoissonOperator::set_boundary_pressure`]; a Neumann face (walls,
//! inlets) adds nothing; periodic axes couple the two ends. See [`super::stencil`] for the weights.

use faer::dyn_stack::{MemStack, StackReq};
use faer::matrix_free::LinOp;
use faer::{MatMut, MatRef, Par};
use sluice_mesh::{
    Axis, Bc, Boundaries, FaceLocation, Field, Grid, MeshError, Side, StaggeredVector, pressure_bc,
};

use super::stencil::{Conductance, Stencil};

/// The symmetric positive (semi-)definite pressure operator on the interior cells of a
/// grid, vectors in the grid's cell order (x fastest).
#[derive(Clone, Debug)]
pub struct PoissonOperator {
    pub(crate) grid: Grid,
    pub(crate) conductance: Conductance,
    pub(crate) stencil: Stencil,
    dirichlet_rhs: Vec<f64>,
    /// The Dirichlet boundary faces in the order [`PoissonOperator::refresh`] meets them.
    dirichlet_faces: Vec<DirichletFace>,
}

/// A boundary face with a Dirichlet pressure: its cell, `β_f`, `1/h²`, side and
/// tangential cell indices.
#[derive(Clone, Copy, Debug)]
struct DirichletFace {
    cell: usize,
    beta: f64,
    inv_h2: f64,
    side: Side,
    t: [usize; 2],
}

impl DirichletFace {
    /// The face's right-hand side term `2β p_b/h²`.
    #[inline]
    fn rhs(&self, pb: f64) -> f64 {
        2.0 * self.beta * pb * self.inv_h2
    }
}

impl PoissonOperator {
    /// An operator for `grid` and `boundaries` with unit coefficients at time 0.
    pub fn new(grid: &Grid, boundaries: &Boundaries) -> Result<PoissonOperator, MeshError> {
        let beta = StaggeredVector::filled(grid, 1.0);
        let n = grid.cells();
        let active = Axis::ALL.map(|a| grid.is_active(a));
        let periodic = Axis::ALL.map(|a| boundaries.is_periodic_axis(a));
        let conductance = Conductance {
            n,
            h: grid.spacing(),
            active,
            periodic,
            beta: [0, 1, 2].map(|a| {
                if active[a] {
                    let d = Conductance::face_dims(n, a);
                    vec![0.0; d[0] * d[1] * d[2]]
                } else {
                    Vec::new()
                }
            }),
        };
        let mut op = PoissonOperator {
            grid: grid.clone(),
            conductance,
            stencil: Stencil::new(n, active, periodic),
            dirichlet_rhs: vec![0.0; grid.cell_count()],
            dirichlet_faces: Vec::new(),
        };
        op.refresh(&beta, boundaries, 0.0)?;
        Ok(op)
    }

    /// Refreshes the coefficients from the face field `beta` and the boundary kinds at
    /// time `t`. Allocates nothing.
    pub fn refresh(
        &mut self,
        beta: &StaggeredVector,
        boundaries: &Boundaries,
        t: f64,
    ) -> Result<(), MeshError> {
        beta.x.check_same_grid(&self.grid)?;
        if !boundaries.fits(&self.grid) {
            return Err(MeshError::Mismatch(format!(
                "boundaries do not fit the {:?} grid of the pressure operator",
                self.grid.cells()
            )));
        }
        self.dirichlet_faces.clear();
        self.copy_axis(&beta.x, boundaries, t);
        self.copy_axis(&beta.y, boundaries, t);
        self.copy_axis(&beta.z, boundaries, t);
        self.stencil.refresh(&self.conductance);
        self.set_boundary_pressure(|side, tangential| {
            match pressure_bc(boundaries.kind_at(side, tangential), side, t) {
                Bc::Dirichlet(pb) => pb,
                _ => 0.0,
            }
        });
        Ok(())
    }

    /// Sets the pressure `p_b` (Pa) of every Dirichlet boundary face, `pressure(side,
    /// [t_a, t_b])` at the face's tangential cell indices, keeping the coefficients:
    /// [`PoissonOperator::dirichlet_rhs`] becomes `Σ 2β_f p_b/h²` over each cell's
    /// Dirichlet faces. [`PoissonOperator::refresh`] sets the patches' own pressures; a
    /// pressure outlet under backflow takes its total-pressure value `p₀ − ½ρu_n²` so,
    /// face by face. Allocates nothing.
    pub fn set_boundary_pressure(&mut self, pressure: impl Fn(Side, [usize; 2]) -> f64) {
        self.dirichlet_rhs.fill(0.0);
        for face in &self.dirichlet_faces {
            self.dirichlet_rhs[face.cell] += face.rhs(pressure(face.side, face.t));
        }
    }

    fn copy_axis<L: FaceLocation>(&mut self, beta: &Field<L>, boundaries: &Boundaries, t: f64) {
        let axis = L::AXIS;
        let a = axis.index();
        if !self.grid.is_active(axis) {
            return;
        }
        let n = self.grid.cells();
        let periodic = boundaries.is_periodic_axis(axis);
        let [ub, vb] = axis.others();
        let inv_h2 = 1.0 / (self.grid.h(axis) * self.grid.h(axis));
        let out = &mut self.conductance.beta[a];
        let d = Conductance::face_dims(n, a);
        // Interior rows copied whole; the boundary faces (index 0 and n along the axis,
        // unless periodic) then take their patch's rule.
        for k in 0..d[2] {
            for j in 0..d[1] {
                let f = Conductance::face(n, a, [0, j, k]);
                out[f..f + d[0]].copy_from_slice(beta.line(0, j as isize, k as isize, d[0]));
            }
        }
        if periodic {
            return;
        }
        let (ui, vi) = (ub.index(), vb.index());
        let planes = (0..n[ui]).flat_map(|u| (0..n[vi]).map(move |v| (u, v)));
        for (s, (u, v)) in [0, n[a]]
            .into_iter()
            .flat_map(|s| planes.clone().map(move |t| (s, t)))
        {
            let mut ijk = [0; 3];
            (ijk[a], ijk[ui], ijk[vi]) = (s, u, v);
            let value = beta.get(ijk[0] as isize, ijk[1] as isize, ijk[2] as isize);
            let f = Conductance::face(n, a, ijk);
            let side = Side::new(axis, s == n[a]);
            let kind = boundaries.kind_at(side, [ijk[ub.index()], ijk[vb.index()]]);
            match pressure_bc(kind, side, t) {
                Bc::Dirichlet(_) => {
                    out[f] = value;
                    let mut cell = ijk;
                    if s == n[a] {
                        cell[a] -= 1;
                    }
                    self.dirichlet_faces.push(DirichletFace {
                        cell: self.grid.linear(cell),
                        beta: value,
                        inv_h2,
                        side,
                        t: [ijk[ub.index()], ijk[vb.index()]],
                    });
                }
                _ => out[f] = 0.0,
            }
        }
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Number of unknowns (interior cells).
    pub fn len(&self) -> usize {
        self.stencil.len()
    }

    /// Whether the operator has no unknowns (never for a valid grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether no boundary face carries a Dirichlet pressure: `A` is then singular, its
    /// null space the constants, and the solver projects the right-hand side onto the
    /// range (subtracts its mean) and returns the pressure with zero mean.
    pub fn is_closed(&self) -> bool {
        self.stencil.closed
    }

    /// The right-hand side contribution `2βp_b/h²` of the Dirichlet boundary faces, per
    /// cell (Pa m³ kg⁻¹ m⁻² = s⁻²).
    pub fn dirichlet_rhs(&self) -> &[f64] {
        &self.dirichlet_rhs
    }

    /// The diagonal of `A`.
    pub fn diagonal(&self) -> &[f64] {
        &self.stencil.diag
    }

    /// `y = A x` in parallel over z-slabs.
    pub fn apply_to(&self, x: &[f64], y: &mut [f64]) {
        self.stencil.apply(x, y);
    }

    /// The non-zero pattern `(row, col)` of `A`: the diagonal then, per cell, its
    /// neighbours across interior and periodic faces, in cell order.
    pub fn pattern(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        self.for_each_entry(|r, c, _| out.push((r, c)));
        out
    }

    /// Calls `f(row, col, value)` for every structural entry of `A`, in the order of
    /// [`PoissonOperator::pattern`].
    pub fn for_each_entry(&self, f: impl FnMut(usize, usize, f64)) {
        self.stencil.for_each_entry(f);
    }
}

/// Column slice of a single-column faer matrix.
pub(crate) fn column(m: MatRef<'_, f64>) -> &[f64] {
    m.col(0)
        .try_as_col_major()
        .expect("faer vectors are contiguous")
        .as_slice()
}

/// Mutable column slice of a single-column faer matrix.
pub(crate) fn column_mut(m: MatMut<'_, f64>) -> &mut [f64] {
    m.col_mut(0)
        .try_as_col_major_mut()
        .expect("faer vectors are contiguous")
        .as_slice_mut()
}

impl LinOp<f64> for PoissonOperator {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.len()
    }
    fn ncols(&self) -> usize {
        self.len()
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _stack: &mut MemStack) {
        assert_eq!(
            rhs.ncols(),
            1,
            "the pressure operator applies to one column"
        );
        self.stencil.apply(column(rhs), column_mut(out));
    }
    fn conj_apply(
        &self,
        out: MatMut<'_, f64>,
        rhs: MatRef<'_, f64>,
        par: Par,
        stack: &mut MemStack,
    ) {
        self.apply(out, rhs, par, stack);
    }
}

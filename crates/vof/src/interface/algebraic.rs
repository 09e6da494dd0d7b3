//! The algebraic interface scheme of Li & Li (2017), equations (1)–(2), in OpenFOAM's
//! form (Weller 2008; interFoam's `alphaEqn`): on each face the high-order liquid flux
//!
//! `F^H = φ γ_f + φ_r γ_{u}(1 − γ_{d})`,   `φ_r = min(C_γ |φ|, max|φ|) n_f·e_a`,
//!
//! with `γ_f` the van Leer (TVD) reconstruction of γ along `φ`, `n_f = ∇γ_f/(|∇γ_f| + δ_N)`
//! the interface normal interpolated to the face (cell gradients by central differences,
//! arithmetic mean; `δ_N = 10⁻⁸/h̄` as in OpenFOAM), and `γ_u`, `γ_d` the values upwind
//! and downwind of the compression flux `φ_r` — the face form of `∇·(ε u_c γ(1 − γ))`
//! (ε sits in `φ = ε_f u`, so `|φ| = ε_f |u|`). The low-order flux `F^L = φ γ_upwind` is
//! bounded for a step within [`AlgebraicScheme::max_dt`]; the antidiffusive part
//! `F^H − F^L` is limited by [`super::limiter`] (Zalesak 1979, iterated as MULES does).
//! The update is in flux form, `ε^{n+1}γ^{n+1} = ε^nγ^n − Δt ∇·F`, so `Σ εγV` changes
//! only by the boundary fluxes (to round-off). Boundary faces carry the upwind
//! low-order flux only, with the inflow γ of [`super::boundary_liquid_fraction`].
//!
//! Boundedness is to round-off when the flux is discretely consistent,
//! `ε^{n+1} − ε^n = −Δt ∇·φ` (the tests: 0 ≤ γ ≤ 1 exactly over 300 steps). A flux from
//! a projection solved to a tolerance carries a divergence residual `δ`; since the
//! update is kept exactly conservative, γ may then leave [0, 1] by about `Δt δ`
//! (≈ 10⁻¹² with the default tolerance 10⁻⁸) — the same trade as MULES without its
//! `divU` source.

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceLocation, Field, Grid, Side, StaggeredVector, fill_ghosts,
    liquid_fraction_bc, zero_gradient_bc,
};

use super::limiter::Limiter;
use super::{
    InterfaceScheme, TransportInfo, TransportInput, boundary_inflow, boundary_liquid_fraction,
    check_finite, check_inputs,
};
use crate::FlowError;
use crate::momentum::{AdvectionScheme, View, shift};
use crate::timestep::DtLimit;

/// Parameters of [`AlgebraicScheme`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlgebraicParams {
    /// Compression coefficient `C_γ` of equation (2) (0: no compression; OpenFOAM's
    /// `cAlpha`, usually 1).
    pub c_gamma: f64,
    /// Courant number of the bounded low-order step: `Δt Σ_out φ A / (ε V) ≤ courant`
    /// (≤ 1 keeps the upwind step bounded; 0.5 leaves room for the limiter).
    pub courant: f64,
    /// Passes of the iterated flux limiter (MULES `nLimiterIter`, default 3).
    pub limiter_iterations: usize,
}

impl Default for AlgebraicParams {
    fn default() -> Self {
        AlgebraicParams {
            c_gamma: 1.0,
            courant: 0.5,
            limiter_iterations: 3,
        }
    }
}

/// The paper's algebraic VOF scheme with a MULES/FCT limiter.
#[derive(Debug)]
pub struct AlgebraicScheme {
    grid: Grid,
    params: AlgebraicParams,
    grad: [CellField; 3],
    normal: StaggeredVector,
    low: StaggeredVector,
    anti: StaggeredVector,
    limiter: Limiter,
}

impl AlgebraicScheme {
    /// A scheme for `grid`; errors on a negative or non-finite `C_γ`, a Courant number
    /// outside (0, 1] or no limiter pass.
    pub fn new(grid: &Grid, params: AlgebraicParams) -> Result<AlgebraicScheme, FlowError> {
        if !(params.c_gamma.is_finite() && params.c_gamma >= 0.0) {
            return Err(FlowError::InvalidInput(format!(
                "compression coefficient C_γ = {}; expected a finite C_γ ≥ 0",
                params.c_gamma
            )));
        }
        if !(params.courant > 0.0 && params.courant <= 1.0) {
            return Err(FlowError::InvalidInput(format!(
                "interface Courant number {}; expected 0 < C ≤ 1",
                params.courant
            )));
        }
        if params.limiter_iterations == 0 {
            return Err(FlowError::InvalidInput(
                "limiter_iterations = 0; expected at least one pass".into(),
            ));
        }
        Ok(AlgebraicScheme {
            grid: grid.clone(),
            params,
            grad: std::array::from_fn(|_| CellField::zeros(grid)),
            normal: StaggeredVector::zeros(grid),
            low: StaggeredVector::zeros(grid),
            anti: StaggeredVector::zeros(grid),
            limiter: Limiter::new(grid),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &AlgebraicParams {
        &self.params
    }

    /// Cell gradients of γ (central differences) with ghosts, then the face normals.
    fn normals(
        &mut self,
        gamma: &CellField,
        boundaries: &Boundaries,
        t: f64,
    ) -> Result<(), FlowError> {
        let h = self.grid.spacing();
        for axis in Axis::ALL {
            let a = axis.index();
            let active = self.grid.is_active(axis);
            self.grad[a].par_rows_mut(|j, k, o| {
                if !active {
                    o.fill(0.0);
                    return;
                }
                let n = o.len();
                let (lo, hi) = (
                    gamma.line_shifted(axis, -1, j, k, n),
                    gamma.line_shifted(axis, 1, j, k, n),
                );
                for (i, v) in o.iter_mut().enumerate() {
                    *v = (hi[i] - lo[i]) / (2.0 * h[a]);
                }
            });
            // Zero-gradient ghosts (periodic sides copy): only the periodic face 0 reads
            // them for a flux.
            fill_ghosts(&mut self.grad[a], boundaries, t, zero_gradient_bc)?;
        }
        let (mut sum, mut count) = (0.0, 0.0);
        for axis in Axis::ALL {
            if self.grid.is_active(axis) {
                sum += h[axis.index()];
                count += 1.0;
            }
        }
        let hbar = if count > 0.0 { sum / count } else { 1.0 };
        let delta = 1e-8 / hbar;
        let grads = [&self.grad[0], &self.grad[1], &self.grad[2]];
        normal_axis(&grads, delta, &mut self.normal.x);
        normal_axis(&grads, delta, &mut self.normal.y);
        normal_axis(&grads, delta, &mut self.normal.z);
        Ok(())
    }
}

fn normal_axis<L: FaceLocation>(grads: &[&CellField; 3], delta: f64, out: &mut Field<L>) {
    let axis = L::AXIS;
    let a = axis.index();
    if !out.grid().is_active(axis) {
        out.par_rows_mut(|_, _, o| o.fill(0.0));
        return;
    }
    out.par_rows_mut(|j, k, o| {
        let n = o.len();
        let l = grads.map(|g| (g.line_shifted(axis, -1, j, k, n), g.line(0, j, k, n)));
        for (i, v) in o.iter_mut().enumerate() {
            let gf = l.map(|(lo, hi)| 0.5 * (lo[i] + hi[i]));
            let norm = (gf[0] * gf[0] + gf[1] * gf[1] + gf[2] * gf[2]).sqrt();
            *v = gf[a] / (norm + delta);
        }
    });
}

/// Inputs of the face flux of one axis.
struct FluxInputs<'a> {
    gamma: &'a CellField,
    boundaries: &'a Boundaries,
    c_gamma: f64,
    phi_max: f64,
}

/// Low-order flux `φ γ_upwind` and antidiffusive flux `F^H − F^L` on the faces of one
/// axis; boundary faces (not periodic) get the upwind flux with the inflow γ and no
/// antidiffusion.
fn fluxes_axis<L: FaceLocation>(
    input: &FluxInputs<'_>,
    phi: &Field<L>,
    normal: &Field<L>,
    low: &mut Field<L>,
    anti: &mut Field<L>,
) {
    let axis = L::AXIS;
    let a = axis.index();
    let grid = phi.grid().clone();
    if !grid.is_active(axis) {
        low.par_set_interior(|_| 0.0);
        anti.par_set_interior(|_| 0.0);
        return;
    }
    let n = grid.n(axis) as isize;
    let periodic = input.boundaries.is_periodic_axis(axis);
    let [ub, vb] = axis.others();
    let g = input.gamma;
    // The flux of a boundary face (not periodic): upwind with the inflow γ.
    let boundary = |f: [isize; 3]| -> f64 {
        let s = f[a];
        let side = Side::new(axis, s == n);
        let t = [f[ub.index()] as usize, f[vb.index()] as usize];
        let kind = input.boundaries.kind_at(side, t);
        let inside = if s == n { shift(f, a, -1) } else { f };
        let p = phi.get(f[0], f[1], f[2]);
        // Outflow: outward flux (sign of the side).
        let outflow = p * side.outward_sign() >= 0.0;
        let gi = g.get(inside[0], inside[1], inside[2]);
        let gb = if outflow {
            gi
        } else {
            boundary_liquid_fraction(kind, gi)
        };
        p * gb
    };
    // The boundary faces of row (j, k) (those with index 0 or n along the axis), as a
    // range of the row's samples.
    let boundary_faces = |j: isize, k: isize, len: usize| -> [std::ops::Range<usize>; 2] {
        if periodic {
            return [0..0, 0..0];
        }
        match a {
            0 => [0..1, len - 1..len],
            _ => {
                let s = if a == 1 { j } else { k };
                if s == 0 || s == n {
                    [0..len, 0..0]
                } else {
                    [0..0, 0..0]
                }
            }
        }
    };
    low.par_rows_mut(|j, k, o| {
        let len = o.len();
        let p = phi.line(0, j, k, len);
        let (up, down) = (g.line_shifted(axis, -1, j, k, len), g.line(0, j, k, len));
        for (i, v) in o.iter_mut().enumerate() {
            *v = if p[i] >= 0.0 {
                p[i] * up[i]
            } else {
                p[i] * down[i]
            };
        }
        for i in boundary_faces(j, k, len).into_iter().flatten() {
            o[i] = boundary([i as isize, j, k]);
        }
    });
    let vl = AdvectionScheme::VanLeer;
    anti.par_rows_mut(|j, k, o| {
        let len = o.len();
        let p = phi.line(0, j, k, len);
        let nl = normal.line(0, j, k, len);
        let q = [-2, -1, 0, 1].map(|m| g.line_shifted(axis, m, j, k, len));
        for (i, v) in o.iter_mut().enumerate() {
            let p = p[i];
            let q = q.map(|l| l[i]);
            let (gf, gup) = if p >= 0.0 {
                (vl.reconstruct(q[0], q[1], q[2]), q[1])
            } else {
                (vl.reconstruct(q[3], q[2], q[1]), q[2])
            };
            let pr = (input.c_gamma * p.abs()).min(input.phi_max) * nl[i];
            let (cu, cd) = if pr >= 0.0 {
                (q[1], q[2])
            } else {
                (q[2], q[1])
            };
            let compression = pr * cu * (1.0 - cd);
            *v = p * (gf - gup) + compression;
        }
        for i in boundary_faces(j, k, len).into_iter().flatten() {
            o[i] = 0.0;
        }
    });
}

/// The interface tolerance of the algebraic scheme
/// ([`InterfaceScheme::interface_tolerance`]): its γ falls off over a few cells, and
/// the tails beyond 1 % are not interface. The height-function columns then run from
/// γ ≥ 0.99 to γ ≤ 0.01 and ignore the rest of the tail (height error ≲ 0.01 h). With
/// 1e-6 every tail cell was an interface cell: their heights failed, the fitted
/// fallback read the tails' PLIC fragments, and Hysing's case 1 rose 34 % too fast at
/// h = 1/80 (2.3 % low circularity without the fit). With 1e-2: u_max −0.26 %,
/// circularity +0.35 %, z_c(3) +0.04 % at 1/80 and ≤ 0.11 % at 1/160 (validation
/// case `interface/rising-bubble`).
pub const SMEARED_INTERFACE_TOLERANCE: f64 = 1e-2;

impl InterfaceScheme for AlgebraicScheme {
    fn name(&self) -> &'static str {
        "algebraic"
    }

    fn interface_tolerance(&self) -> f64 {
        SMEARED_INTERFACE_TOLERANCE
    }

    fn advance(
        &mut self,
        gamma: &mut CellField,
        input: &TransportInput<'_>,
        dt: f64,
        liquid_flux: &mut StaggeredVector,
    ) -> Result<TransportInfo, FlowError> {
        // A non-finite γ is reported where it is, before transport would spread it.
        check_inputs(&self.grid, gamma, input, dt, liquid_flux)?;
        fill_ghosts(gamma, input.boundaries, input.time, liquid_fraction_bc)?;
        self.normals(gamma, input.boundaries, input.time)?;
        let phi = input.flux;
        let phi_max = phi
            .x
            .interior_max_abs()
            .max(phi.y.interior_max_abs())
            .max(phi.z.interior_max_abs());
        let fi = FluxInputs {
            gamma,
            boundaries: input.boundaries,
            c_gamma: self.params.c_gamma,
            phi_max,
        };
        fluxes_axis(
            &fi,
            &phi.x,
            &self.normal.x,
            &mut self.low.x,
            &mut self.anti.x,
        );
        fluxes_axis(
            &fi,
            &phi.y,
            &self.normal.y,
            &mut self.low.y,
            &mut self.anti.y,
        );
        fluxes_axis(
            &fi,
            &phi.z,
            &self.normal.z,
            &mut self.low.z,
            &mut self.anti.z,
        );
        let boundary_inflow = boundary_inflow(&self.low, input.boundaries, dt);
        self.limiter.run(
            gamma,
            input,
            dt,
            self.params.limiter_iterations,
            &self.low,
            &mut self.anti,
            liquid_flux,
        )?;
        let (min, max) = check_finite(gamma, input.step)?;
        fill_ghosts(gamma, input.boundaries, input.time + dt, liquid_fraction_bc)?;
        let eps = input.void_fraction.map(|v| v.new);
        Ok(TransportInfo {
            min,
            max,
            liquid_volume: super::liquid_volume(gamma, eps),
            boundary_inflow,
        })
    }

    fn max_dt(&self, flux: &StaggeredVector, eps: Option<&CellField>) -> DtLimit {
        let h = self.grid.spacing();
        let views = [View::new(&flux.x), View::new(&flux.y), View::new(&flux.z)];
        let active = Axis::ALL.map(|a| self.grid.is_active(a));
        let mut rate: f64 = 0.0;
        for [i, j, k] in self.grid.cell_indices() {
            let c = [i as isize, j as isize, k as isize];
            let e = eps.map_or(1.0, |f| f.get(c[0], c[1], c[2]));
            let mut out = 0.0;
            for a in 0..3 {
                if !active[a] {
                    continue;
                }
                let lo = views[a].at(c);
                let hi = views[a].at(shift(c, a, 1));
                out += ((-lo).max(0.0) + hi.max(0.0)) / h[a];
            }
            rate = rate.max(out / e);
        }
        DtLimit {
            name: "interface",
            dt: if rate > 0.0 {
                self.params.courant / rate
            } else {
                f64::INFINITY
            },
        }
    }
}

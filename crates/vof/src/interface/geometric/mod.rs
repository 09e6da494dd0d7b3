//! The geometric interface scheme: PLIC reconstruction with conservative
//! direction-split advection.
//!
//! * Reconstruction: in each mixed cell the interface is the plane `m·ξ = α` of the
//!   cell's unit cube ([`plane`]), with the normal `m` from the 3 × 3 (× 3) block of γ
//!   ([`normal`]: mixed Youngs–centred by default, Youngs, centred columns, or ELVIRA
//!   on a 2-D grid) and the constant `α` from the exact volume relation of Scardovelli
//!   & Zaleski (2000, J. Comput. Phys. 164:228).
//! * Advection: one sweep per active axis (Weymouth & Yue 2010, J. Comput. Phys.
//!   229:2853), the order rotated every step (x z, z x in 2-D; x y z, y z x, z x y in
//!   3-D). Each face flux is the PLIC liquid volume of the donor slab the fluid came
//!   from; WY's dilatation term with the indicator `c = [γⁿ > ½]` keeps every sweep
//!   bounded for a face Courant number `|φ|Δt/(ε h) ≤ ½` ([`GeometricScheme::max_dt`]).
//!
//! With particles (ε < 1) the scheme advances the liquid volume per cell volume
//! `m = εγ` with the fluid-volume flux `φ = ε_f u`: a face's fluid volume `|φ|Δt` comes
//! from a slab of width `|φ|Δt/(ε_d h)` of its donor (the solid taken as spread evenly
//! over the cell), and the fluid fraction runs through the sweeps linearly from `εⁿ`
//! to `ε^{end} = εⁿ − Δt ∇·φ`, the value the flux itself implies. The WY dilatation of
//! each sweep is built on that ε (`c[Δt ∂φ_a/∂x_a + Δε_a]`, see the sweep module),
//! and its sum over the sweeps vanishes cell by cell, so `m^{n+1} = mⁿ − Δt ∇·F`
//! exactly: `Σ εγV` changes only by the boundary fluxes, to round-off. The new
//! `γ^{n+1} = m^{n+1}/ε^{n+1}` divides by the `ε^{n+1}` of the input: with a
//! discretely consistent flux (`ε^{n+1} − εⁿ = −Δt ∇·φ`) it equals `ε^{end}` and γ is
//! bounded to round-off; a flux with a divergence residual `δ` moves γ off [0, 1] by
//! about `Δt δ/ε` — the same trade as [`super::AlgebraicScheme`]. With `ε = 1` and a
//! solenoidal flux this is WY's scheme as published.
//!
//! PLIC has no notion of a mixture: a γ strictly between 0 and 1 that flows in through
//! a boundary is reconstructed into a sharp front inside (the volume is kept).
//!
//! Validation (`cargo xtask validate --case 'interface/*'`): Zalesak's slotted disc and
//! the single vortex of Rider & Kothe / LeVeque against isoAdvector's figures.

mod advect;
pub mod normal;
pub mod plane;

pub use normal::NormalMethod;

use sluice_mesh::{
    Axis, CellField, FaceLocation, Field, Grid, StaggeredVector, divergence, fill_ghosts,
    liquid_fraction_bc, zero_gradient_bc,
};

use super::{
    InterfaceScheme, TransportInfo, TransportInput, boundary_inflow, check_finite, check_inputs,
};
use crate::FlowError;
use crate::momentum::{View, shift};
use crate::timestep::DtLimit;

/// Parameters of [`GeometricScheme`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometricParams {
    /// How the PLIC normal is estimated ([`NormalMethod::Elvira`] and
    /// [`NormalMethod::Lvira`] need a 2-D grid).
    pub normal: NormalMethod,
    /// Face Courant number of a sweep, `Δt |φ|/(ε h) ≤ courant`; WY's bound on
    /// boundedness is ½, so `0 < courant ≤ 0.5`.
    pub courant: f64,
}

impl Default for GeometricParams {
    fn default() -> Self {
        GeometricParams {
            normal: NormalMethod::Mixed,
            courant: 0.5,
        }
    }
}

/// PLIC reconstruction with Weymouth & Yue's conservative split advection.
#[derive(Debug)]
pub struct GeometricScheme {
    grid: Grid,
    params: GeometricParams,
    mass: CellField,
    indicator: CellField,
    eps_start: CellField,
    eps_end: CellField,
    eps_a: CellField,
    eps_b: CellField,
    div: CellField,
}

impl GeometricScheme {
    /// A scheme for `grid`; errors on a Courant number outside (0, ½] and on ELVIRA on
    /// a grid without exactly two active axes.
    pub fn new(grid: &Grid, params: GeometricParams) -> Result<GeometricScheme, FlowError> {
        if !(params.courant > 0.0 && params.courant <= 0.5) {
            return Err(FlowError::InvalidInput(format!(
                "geometric interface Courant number {}; expected 0 < C ≤ 0.5",
                params.courant
            )));
        }
        if matches!(params.normal, NormalMethod::Elvira | NormalMethod::Lvira)
            && grid.dimension() != 2
        {
            return Err(FlowError::InvalidInput(format!(
                "{:?} normals need a 2-D grid; this one has {} active axes",
                params.normal,
                grid.dimension()
            )));
        }
        let zeros = || CellField::zeros(grid);
        Ok(GeometricScheme {
            grid: grid.clone(),
            params,
            mass: zeros(),
            indicator: zeros(),
            eps_start: zeros(),
            eps_end: zeros(),
            eps_a: zeros(),
            eps_b: zeros(),
            div: zeros(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &GeometricParams {
        &self.params
    }

    /// The sweep order of step `s`: the active axes rotated by `s` (the flow's step
    /// count, so a run restarted from a checkpoint keeps the rotation).
    fn order(&self, s: u64) -> Vec<Axis> {
        let mut axes: Vec<Axis> = Axis::ALL
            .into_iter()
            .filter(|a| self.grid.is_active(*a))
            .collect();
        if !axes.is_empty() {
            let r = (s % axes.len() as u64) as usize;
            axes.rotate_left(r);
        }
        axes
    }

    fn sweep<L: FaceLocation>(
        &mut self,
        gamma: &CellField,
        phi: &Field<L>,
        input: &TransportInput<'_>,
        dt: f64,
        flux: &mut Field<L>,
    ) {
        let sweep = advect::Sweep {
            gamma: View::new(gamma),
            eps: View::new(&self.eps_a),
            boundaries: input.boundaries,
            method: self.params.normal,
            dt,
            active: Axis::ALL.map(|a| self.grid.is_active(a)),
        };
        sweep.fluxes(phi, flux);
        advect::update(
            &mut self.mass,
            flux,
            phi,
            &self.indicator,
            &self.eps_a,
            &self.eps_b,
            dt,
        );
    }
}

/// The interface tolerance of the geometric scheme
/// ([`InterfaceScheme::interface_tolerance`]). Away from the interface its γ is 0 or 1
/// to round-off, so the height functions may treat every fraction above 1e-10 as
/// interface. With the algebraic scheme's 1e-6, cells of the 3-D static drop whose γ
/// crossed 1e-6 switched their curvature and force on and off, and the currents stayed
/// at 1e-6 √(σ/ρD) instead of decaying (32³, La = 12 000; they fall below 1e-9 with
/// 1e-10).
pub const SHARP_INTERFACE_TOLERANCE: f64 = 1e-10;

impl InterfaceScheme for GeometricScheme {
    fn name(&self) -> &'static str {
        "geometric"
    }

    fn interface_tolerance(&self) -> f64 {
        SHARP_INTERFACE_TOLERANCE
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
        let phi = input.flux;
        let e_old = input.void_fraction.map(|v| v.old);
        let e_new = input.void_fraction.map(|v| v.new);
        let eps = |f: Option<&CellField>, [i, j, k]: [isize; 3]| f.map_or(1.0, |e| e.get(i, j, k));
        divergence(phi, &mut self.div)?;
        self.eps_start.par_set_interior(|c| eps(e_old, c));
        {
            let (e0, d) = (&self.eps_start, &self.div);
            self.eps_end
                .par_set_interior(|[i, j, k]| e0.get(i, j, k) - dt * d.get(i, j, k));
        }
        {
            let g = &*gamma;
            self.indicator.par_set_interior(
                |[i, j, k]| {
                    if g.get(i, j, k) > 0.5 { 1.0 } else { 0.0 }
                },
            );
            let e0 = &self.eps_start;
            self.mass
                .par_set_interior(|[i, j, k]| e0.get(i, j, k) * g.get(i, j, k));
        }
        self.eps_a.copy_from(&self.eps_start)?;
        let order = self.order(input.step);
        let sweeps = order.len();
        for (s, axis) in order.into_iter().enumerate() {
            // ε at the end of this sweep: linear in the sweep count, ε^end at the last.
            {
                let (e0, e1) = (&self.eps_start, &self.eps_end);
                let frac = (s + 1) as f64 / sweeps as f64;
                let last = s + 1 == sweeps;
                self.eps_b.par_set_interior(|[i, j, k]| {
                    let (a, b) = (e0.get(i, j, k), e1.get(i, j, k));
                    if last { b } else { a + frac * (b - a) }
                });
            }
            fill_ghosts(gamma, input.boundaries, input.time, liquid_fraction_bc)?;
            fill_ghosts(
                &mut self.eps_a,
                input.boundaries,
                input.time,
                zero_gradient_bc,
            )?;
            match axis {
                Axis::X => self.sweep(gamma, &phi.x, input, dt, &mut liquid_flux.x),
                Axis::Y => self.sweep(gamma, &phi.y, input, dt, &mut liquid_flux.y),
                Axis::Z => self.sweep(gamma, &phi.z, input, dt, &mut liquid_flux.z),
            }
            let last = s + 1 == sweeps;
            let (m, eb) = (&self.mass, &self.eps_b);
            gamma.par_set_interior(|c| {
                let [i, j, k] = c;
                let e = if last { eps(e_new, c) } else { eb.get(i, j, k) };
                m.get(i, j, k) / e
            });
            std::mem::swap(&mut self.eps_a, &mut self.eps_b);
        }
        for axis in Axis::ALL {
            if !self.grid.is_active(axis) {
                match axis {
                    Axis::X => liquid_flux.x.fill(0.0),
                    Axis::Y => liquid_flux.y.fill(0.0),
                    Axis::Z => liquid_flux.z.fill(0.0),
                }
            }
        }
        let (min, max) = check_finite(gamma, input.step)?;
        fill_ghosts(gamma, input.boundaries, input.time + dt, liquid_fraction_bc)?;
        Ok(TransportInfo {
            min,
            max,
            liquid_volume: super::liquid_volume(gamma, e_new),
            boundary_inflow: boundary_inflow(liquid_flux, input.boundaries, dt),
        })
    }

    /// `Δt = C / max_{cells, active a} (max(|φ_lo|, |φ_hi|)/(ε h_a))`: no face moves
    /// more than `C` of its donor's fluid volume per sweep.
    fn max_dt(&self, flux: &StaggeredVector, eps: Option<&CellField>) -> DtLimit {
        let h = self.grid.spacing();
        let views = [View::new(&flux.x), View::new(&flux.y), View::new(&flux.z)];
        let active = Axis::ALL.map(|a| self.grid.is_active(a));
        let mut rate: f64 = 0.0;
        for [i, j, k] in self.grid.cell_indices() {
            let c = [i as isize, j as isize, k as isize];
            let e = eps.map_or(1.0, |f| f.get(c[0], c[1], c[2]));
            for a in 0..3 {
                if active[a] {
                    let face = views[a].at(c).abs().max(views[a].at(shift(c, a, 1)).abs());
                    rate = rate.max(face / (e * h[a]));
                }
            }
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

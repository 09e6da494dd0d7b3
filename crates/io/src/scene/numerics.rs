//! Numerical choices: interface scheme, curvature, time step, pressure solver, DEM
//! time step, gravity.

use serde::{Deserialize, Serialize};

use super::check::Checker;

/// VOF interface transport scheme.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InterfaceScheme {
    /// The paper's algebraic compression, equations (1)–(2), with compression
    /// coefficient C_γ (≥ 0, usually 1).
    Algebraic {
        /// Compression coefficient C_γ.
        c_gamma: f64,
    },
    /// PLIC reconstruction with conservative split advection (Weymouth & Yue 2010).
    Geometric,
}

/// Interface curvature estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Curvature {
    /// Continuum surface force, κ = −∇·(∇γ/|∇γ|), equation (8).
    Csf,
    /// Height functions (Popinet 2009).
    HeightFunction,
}

/// Preconditioner of the pressure conjugate-gradient solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Preconditioner {
    /// Diagonal scaling: cheap.
    Jacobi,
    /// Geometric multigrid V-cycle: scalable.
    Multigrid,
    /// Incomplete Cholesky.
    IncompleteCholesky,
}

/// The pressure solver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PressureSolver {
    /// Preconditioner. Default `Multigrid`.
    pub preconditioner: Preconditioner,
    /// Relative residual tolerance. Default 1e-8.
    pub tolerance: f64,
    /// Iteration limit. Default 1000.
    pub max_iterations: usize,
}

impl Default for PressureSolver {
    fn default() -> Self {
        PressureSolver {
            preconditioner: Preconditioner::Multigrid,
            tolerance: 1e-8,
            max_iterations: 1000,
        }
    }
}

/// The DEM time step.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum DemStep {
    /// Chosen from the Hertz contact and Rayleigh times of the stiffest, smallest
    /// particle; the DEM sub-cycles inside each fluid step. The default.
    #[default]
    Auto,
    /// This DEM step (s); the DEM sub-cycles when it is below the fluid step.
    Fixed(f64),
}

/// Numerical choices. Every field has a default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Numerics {
    /// Interface scheme. Default `Algebraic(c_gamma: 1.0)`.
    pub interface: InterfaceScheme,
    /// Curvature. Default `Csf`.
    pub curvature: Curvature,
    /// Advective Courant number limit (0 < CFL ≤ 1 for stability). Default 0.5.
    pub cfl: f64,
    /// Largest fluid time step (s). Default 1e-3.
    pub max_dt: f64,
    /// First fluid time step (s). Default 1e-5.
    pub initial_dt: f64,
    /// Pressure solver.
    pub pressure: PressureSolver,
    /// DEM time step. Default `Auto`.
    pub dem_dt: DemStep,
    /// Gravity (m/s²). Default `(0.0, 0.0, -9.81)`.
    pub gravity: [f64; 3],
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            interface: InterfaceScheme::Algebraic { c_gamma: 1.0 },
            curvature: Curvature::Csf,
            cfl: 0.5,
            max_dt: 1e-3,
            initial_dt: 1e-5,
            pressure: PressureSolver::default(),
            dem_dt: DemStep::Auto,
            gravity: [0.0, 0.0, -9.81],
        }
    }
}

impl Numerics {
    pub(crate) fn check(&self, c: &mut Checker) {
        if let InterfaceScheme::Algebraic { c_gamma } = self.interface {
            c.at("interface", |c| {
                c.non_negative("c_gamma", c_gamma, "compression coefficient")
            });
        }
        if !(self.cfl > 0.0 && self.cfl <= 1.0) {
            c.error(
                "cfl",
                format!(
                    "{} is not allowed; expected a Courant number in (0, 1]",
                    self.cfl
                ),
            );
        }
        c.positive("max_dt", self.max_dt, "time step in s");
        c.positive("initial_dt", self.initial_dt, "time step in s");
        if self.initial_dt > self.max_dt && self.max_dt > 0.0 {
            c.error(
                "initial_dt",
                format!(
                    "{} s is above max_dt = {} s; expected initial_dt ≤ max_dt",
                    self.initial_dt, self.max_dt
                ),
            );
        }
        c.at("pressure", |c| {
            let t = self.pressure.tolerance;
            if !(t > 0.0 && t < 1.0) {
                c.error(
                    "tolerance",
                    format!("{t} is not allowed; expected a relative tolerance in (0, 1)"),
                );
            }
            if self.pressure.max_iterations == 0 {
                c.error("max_iterations", "0; expected at least 1 iteration");
            }
        });
        if let DemStep::Fixed(dt) = self.dem_dt {
            c.positive("dem_dt", dt, "DEM time step in s");
        }
        c.at("gravity", |c| {
            for (a, g) in self.gravity.iter().enumerate() {
                c.index(a, |c| c.finite("", *g, "acceleration in m/s²"));
            }
        });
    }
}

//! Verification and validation cases of sluice-vof's incompressible flow solver: plane
//! Poiseuille flow (observed order), the lid-driven cavity against Ghia, Ghia & Shin
//! (1982), the iteration counts and times of the pressure preconditioners; and the
//! two-phase cases: hydrostatic water under air at a density ratio of 1000, and the
//! dam break of Martin & Moyce (1952).

pub mod bench;
mod cavity;
mod dam_break;
mod hydrostatic;
pub mod interfoam;
mod poiseuille;
mod pressure_solver;

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{Axis, Boundaries, CellField, FaceVelocity, Grid, PatchKind, Side, Vec3};
use sluice_vof::{
    AlgebraicParams, CurvatureMethod, FlowModel, FlowParams, Fluid, Forcing, GeometricParams,
    Mixture, NormalMethod, PcgSolver, PoissonOperator, PreconditionerKind, PressureSolver,
    SolveParams, SurfaceTension, TimeStepControl, TwoPhaseModel,
};

use crate::reference::Table;
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use cavity::cavity;
use dam_break::dam_break;
pub(crate) use dam_break::{
    DAM_A, Scheme, WATER_AIR_SIGMA, best_shift, dam_break_setup, floor_front, front_speed,
    martin_moyce_front, martin_moyce_height, mean_deviation, run_dam_break, run_dam_break_at,
};
use hydrostatic::hydrostatic;
use poiseuille::poiseuille;
use pressure_solver::pressure_solver;

/// The fluid cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "fluid/poiseuille",
            description: "plane channel flow periodic in x driven by a body force, walls at z: observed order of the L2 velocity error",
            quick: true,
            run: poiseuille,
        },
        Case {
            name: "fluid/cavity",
            description: "lid-driven cavity at Re 100 (and 1000) to steady state against the centre-line velocities of Ghia, Ghia & Shin (1982)",
            quick: true,
            run: cavity,
        },
        Case {
            name: "fluid/pressure-solver",
            description: "CG iterations and time with Jacobi and multigrid preconditioners from 64² to 512² and 32³ to 96³",
            quick: true,
            run: pressure_solver,
        },
        Case {
            name: "fluid/hydrostatic",
            description: "water under air at rest (density ratio 1000), closed box and pressure outlet on top, 1000 steps: largest speed and hydrostatic pressure",
            quick: true,
            run: hydrostatic,
        },
        Case {
            name: "fluid/dam-break-2d",
            description: "Martin & Moyce (1952) dam break, n² = 2, water under air with surface tension: surge front and residual height at three resolutions, raw and with the customary T + 0.175 shift",
            quick: true,
            run: dam_break,
        },
    ]
}

const WATER: Fluid = Fluid {
    density: 1000.0,
    viscosity: 1e-3,
};

/// Linear interpolation in sorted samples.
pub(crate) fn interp(samples: &[(f64, f64)], x: f64) -> f64 {
    for w in samples.windows(2) {
        if x >= w[0].0 && x <= w[1].0 {
            let s = (x - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    samples.last().map_or(0.0, |p| p.1)
}

//! Verification of sluice-coupling: the void fraction's conservation and continuity,
//! a bead's settling speed, momentum exchange in a closed periodic box, and the pressure
//! gradient through a fixed bed against Ergun.

pub mod bench;
pub mod dpmfoam;
mod ergun;
pub mod fluidization;
mod free_surface_crossing;
mod hydrostatic_bed;
mod momentum;
pub mod settling;
pub mod stability;
mod terminal;
mod void_fraction;
pub mod wet;

use crate::reference::Table;
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use ergun::ergun;
pub(crate) use ergun::ergun_gradient;
use free_surface_crossing::free_surface_crossing;
use hydrostatic_bed::{hydrostatic_bed, water_tank};
use momentum::momentum;
use sluice_coupling::drag::{
    DragInput, DragLaw, DuPlessisMasliyah, DuPlessisMasliyahWenYu, GidaspowErgunWenYu,
    SchillerNaumann, terminal_velocity,
};
use sluice_coupling::void_fraction::{ParticleExchange, VoidFractionMethod};
use sluice_coupling::{
    Coupler, CouplingParams, Direction, FluidView, Forces, UnresolvedCoupler, step_flow,
    step_two_phase, total_momentum,
};
use sluice_dem::state_io::read_bed;
use sluice_dem::{ContactLaw, Material, MaterialTable, ParticleSpec, Vec3, World, WorldParams};
use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side, TimeFunction};
use sluice_vof::{FlowModel, FlowParams, Fluid, SolveParams};
use terminal::terminal;
use void_fraction::void_fraction;

/// `validation/single_particle_terminal_velocity_and_umf.csv` (COMPUTED: Schiller–Naumann
/// terminal velocities and Wen–Yu U_mf of the beads of the paper's cases).
const TERMINAL: &str = include_str!("../../single_particle_terminal_velocity_and_umf.csv");

/// The terminal-velocity table (`validation/single_particle_terminal_velocity_and_umf.csv`):
/// one row per bead and fluid, columns `case, d_m, rho_p, rho_f, mu_f, Ar, u_t_m_s, Re_t,
/// Umf_WenYu_m_s, Re_mf_WenYu`.
pub(crate) fn terminal_table() -> Result<Table, String> {
    Table::parse("single_particle_terminal_velocity_and_umf.csv", TERMINAL)
}

/// The coupling cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "coupling/void-fraction",
            description: "centroid, exact-overlap and smoothed void fractions: volume conservation with the floor on random beds, and ε(t) of a bead crossing a face",
            quick: true,
            run: void_fraction,
        },
        Case {
            name: "coupling/terminal-velocity",
            description: "glass beads held in a uniform up-flow of water or air, two-way: slip speed against Schiller–Naumann, cells 2-5 bead sizes",
            quick: true,
            run: terminal,
        },
        Case {
            name: "coupling/momentum-conservation",
            description: "beads moving through a periodic gravity-free box of liquid, two-way: total momentum of fluid, beads and the pending exchange",
            quick: true,
            run: momentum,
        },
        Case {
            name: "coupling/hydrostatic-bed",
            description: "a settled bed under water and air at rest, two-way, both interface schemes: bead and fluid speeds, hydrostatic pressure",
            quick: true,
            run: hydrostatic_bed,
        },
        Case {
            name: "coupling/free-surface-crossing",
            description: "a 2 mm glass bead dropped from air into water, two-way, both interface schemes: it slows at the surface; liquid volume and γ bounds",
            quick: true,
            run: free_surface_crossing,
        },
        Case {
            name: "coupling/ergun",
            description: "air through a fixed bed of 2.5 mm beads (ε ≈ 0.4): pressure gradient against Ergun (1952)",
            // Full mode only: 7 % under Ergun on 5 mm cells (2 beads a cell), outside the
            // 5 % window (the open question of this case).
            quick: false,
            run: ergun,
        },
    ]
}

pub(crate) fn e(x: impl std::fmt::Display) -> String {
    x.to_string()
}

/// A seeded uniform draw in [0, 1) (splitmix64).
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// A DEM world of one glass-like material (density `rho`, softened to E = 1e7 Pa: the
/// cases have no lasting contacts).
pub(crate) fn world(rho: f64, gravity: Vec3) -> Result<World, String> {
    bead_world(
        Material {
            youngs_modulus: 1e7,
            density: rho,
            ..Material::glass()
        },
        gravity,
    )
}

/// A DEM world of the one material `m` under `gravity`.
pub(crate) fn bead_world(m: Material, gravity: Vec3) -> Result<World, String> {
    let law = ContactLaw::hertz_mindlin();
    let materials = MaterialTable::new(vec![m], law.damping).map_err(e)?;
    World::new(
        materials,
        law,
        WorldParams {
            gravity,
            ..WorldParams::default()
        },
    )
    .map_err(e)
}

/// The boundaries of an up-flow column: `walls` on the sides, a velocity inlet of
/// `speed` and liquid fraction `gamma` at z-min, a pressure outlet at 0 Pa at z-max whose
/// backflow carries the same `gamma`.
pub(crate) fn up_flow_column(
    g: &Grid,
    walls: PatchKind,
    speed: TimeFunction,
    gamma: f64,
) -> Result<Boundaries, String> {
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| walls.clone());
    sides[Side::ZMin as usize] = PatchKind::VelocityInlet {
        speed,
        liquid_fraction: gamma,
    };
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: gamma,
    };
    Boundaries::new(g, sides, Vec::new()).map_err(e)
}

pub(crate) fn params(drag: Box<dyn DragLaw>) -> CouplingParams {
    CouplingParams {
        drag,
        void_fraction: VoidFractionMethod::ExactOverlap,
        min_void_fraction: 0.3,
        forces: Forces::default(),
        direction: Direction::TwoWay,
        wet_collisions: None,
        drag_treatment: sluice_coupling::DragTreatment::SemiImplicit,
    }
}

//! `cases/collision-in-water`: the paper's case 3 (Li & Li 2017, after Zhang, Fan, Zhu,
//! Pfeffer & Qi 1999, Powder Technol. 106:98): two 2 mm glass beads in a 0.1 m box of
//! water filled to 0.085 m under air, in the mid-plane y = 0.05 m. Bead A rests on the
//! floor at (x, z) = (5, 1) mm; bead B is released at rest at (4, 9) mm and falls onto A
//! off-centre, the line of centres 30° from the vertical at contact (horizontal offset
//! 1 mm over a centre distance of 2 mm). Fully coupled two-way (drag, −V_p∇p, added
//! mass), the gas–liquid interface transported by the algebraic scheme.
//!
//! The free surface stays flat 76 mm above the beads, so surface tension (which the
//! scene sets, σ = 0.0728 N/m) is left out: a flat interface carries no capillary force.
//!
//! No digitised trajectories of Zhang et al.'s experiment are public, so the figures are
//! checked against what is known exactly or by correlation:
//! - B's speed just before contact against the single-bead equation of motion with the
//!   same drag law and added mass, integrated over the same fall,
//!   (m + C_a ρ V) dv/dt = V (ρ_p − ρ) g − c(ε, v) v, at ε = 1 (checked, the window
//!   spanning the law at the ε of a cell holding both beads), and against the terminal
//!   velocities of Schiller–Naumann and of the law itself at ε → 1 (information: a
//!   6 mm fall is too short to reach them);
//! - the effective restitution, the pair's normal relative speed after over before the
//!   contact, against e_dry exp(−35/St) of Legendre, Zenit, Daniel & Guiraud (2006,
//!   Chem. Eng. Sci. 61:3543) at the pair's impact Stokes number St = m* U/(6π μ R*²)
//!   (Yang & Hunt 2006, Phys. Fluids 18:121506), with the DEM's wet-collision model on
//!   and off: information, since A is backed by the floor and the two-body correlation
//!   does not describe that three-body collision; checked instead against the same
//!   collision in the DEM alone from the coupled state before the contact (the
//!   pure-particle limit: the fluid's share of the collision is small);
//! - the particle count (exact) and the liquid volume Σ εγV (to 10⁻⁶).
//!
//! Quick mode softens the glass to E = 10⁸ Pa (the paper's is 6·10¹⁰ Pa): a Hertz
//! contact's duration goes as E^(−2/5), 13 times longer (about 0.13 ms instead of 10 µs
//! at the impact speed here), still 400 times shorter than the bead's drag relaxation
//! time (≈ 0.05 s), so drag and gravity change the speeds by < 0.1 % during the contact;
//! the restitution of the Hertz–Tsuji dashpot depends on its damping coefficient alone,
//! not on the stiffness (Tsuji et al. 1992), and a Hertz collision of three bodies is
//! self-similar in time as E changes, the floor's contact and B's keeping their ratio of
//! durations, so the rebound figures keep their values. The full mode runs both (the
//! effective restitution 0.696 at 6e10 Pa and 0.698 at 1e8 Pa, the apex 12 µm lower
//! softened) and the paper's grid against cells of 2.5 mm.

use crate::coupling::{bead_world, e, params};
mod figures;
mod reference;
mod run;

use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use figures::{apex_z, approach, conservation, rebound, thin, trajectory_charts};
use reference::{LAWS, bead_mass_volume, in_water, law_box, pair_stokes, single_bead_fall};
use run::{Collision, Run, Sample, Setup, replay, run};
use sluice_coupling::drag::{
    Beetstra, DiFelice, DragInput, DragLaw, DuPlessisMasliyah, GidaspowErgunWenYu, SchillerNaumann,
    terminal_velocity,
};
use sluice_coupling::{Coupler, CouplingParams, FluidView, UnresolvedCoupler, step_two_phase};
use sluice_dem::{Material, ParticleSpec, Vec3, Wall, WetCollisions};
use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side};
use sluice_vof::{AlgebraicParams, FlowParams, Fluid, Mixture, TwoPhaseModel};
use std::f64::consts::PI;

/// The collision case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "cases/collision-in-water",
        description: "Li & Li (2017) case 3 (Zhang et al. 1999): a 2 mm glass bead falling onto another resting on the floor in water, two-way: speed at contact against the single-bead equation of motion, rebound against Legendre et al. (2006), five drag laws",
        quick: true,
        run: collision,
    }]
}

/// Box side (m), water depth (m), bead diameter (m), the beads' plane y (m).
const BOX: f64 = 0.1;
const WATER: f64 = 0.085;
const D: f64 = 2e-3;
const PLANE: f64 = 0.05;
/// Bead A's and bead B's initial centres (x, z) (m): Li & Li (2017), case 3.
const A0: [f64; 2] = [5e-3, 1e-3];
const B0: [f64; 2] = [4e-3, 9e-3];
/// Gravity (m/s²), Table 1 of the paper.
const G: f64 = 9.81;
/// Water and air (kg/m³, Pa s).
const WATER_FLUID: Fluid = Fluid {
    density: 998.2,
    viscosity: 1e-3,
};
const AIR: Fluid = Fluid {
    density: 1.2,
    viscosity: 1.85e-5,
};
/// The added-mass coefficient of a sphere (the coupling's default, eq. (15)).
const ADDED_MASS: f64 = 0.5;

/// The fluid step (s) while the beads' surfaces are more than half a diameter apart
/// (the scene's `max_dt`), and within it: near the contact the step is short so that the
/// speeds read before and after it are within 2·10⁻⁵ s of it, over which the buoyant
/// weight changes the speed by 10⁻⁴ m/s (0.07 % of the impact speed).
const DT_FAR: f64 = 1e-4;
const DT_NEAR: f64 = 2e-5;

/// β of Legendre et al.'s (2006) e/e_dry = exp(−β/St), fitted to the sphere–wall data
/// of Joseph et al. (2001) and Gondret et al. (2002); every St here is far above the
/// critical St_c ≈ 10 below which there is no rebound.
const LEGENDRE_BETA: f64 = 35.0;

/// Young's modulus of the glass (Pa): the paper's, and the softened glass of quick mode.
const E_PAPER: f64 = 6e10;
const E_SOFT: f64 = 1e8;

fn collision(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let (youngs, end) = match mode {
        Mode::Quick => (E_SOFT, 0.075),
        Mode::Full => (E_PAPER, 0.1),
    };
    let stiffness = if mode == Mode::Quick {
        "softened E = 1e8 Pa"
    } else {
        "E = 6e10 Pa"
    };
    let setup = |label: &str, law: usize, wet: bool, cell: f64, youngs: f64| Setup {
        label: label.to_string(),
        law,
        wet,
        cell,
        youngs,
        end,
    };
    let mut sets = vec![setup(
        &format!("{}, wet on, 5 mm, {stiffness}", LAWS[0].0),
        0,
        true,
        5e-3,
        youngs,
    )];
    sets.push(setup(
        &format!("{}, wet off, 5 mm, {stiffness}", LAWS[0].0),
        0,
        false,
        5e-3,
        youngs,
    ));
    for (k, (name, _)) in LAWS.iter().enumerate().skip(1) {
        sets.push(setup(
            &format!("{name}, wet on, 5 mm, {stiffness}"),
            k,
            true,
            5e-3,
            youngs,
        ));
    }
    if mode == Mode::Full {
        sets.push(setup(
            &format!("{}, wet on, 2.5 mm, {stiffness}", LAWS[0].0),
            0,
            true,
            2.5e-3,
            youngs,
        ));
        sets.push(setup(
            &format!("{}, wet on, 5 mm, softened E = 1e8 Pa", LAWS[0].0),
            0,
            true,
            5e-3,
            E_SOFT,
        ));
    }
    let mut drag_series = Vec::new();
    let mut main_rebound = None;
    for (index, set) in sets.iter().enumerate() {
        let r = run(set)?;
        let c = Collision::find(&r.samples)?;
        let law = law_box(set.law);
        let label = &set.label;
        conservation(&mut out, label, &r);
        let fall = approach(&mut out, set, law.as_ref(), &c);
        let e_eff = c.rebound / c.approach;
        let pure = match (&r.before_contact, c.after_index) {
            (Some(w), Some(k)) => {
                Some(replay(w, r.ids, &r.samples, c.before_index, k)? / c.approach)
            }
            _ => None,
        };
        rebound(&mut out, set, &c, e_eff, pure);
        if index == 0 {
            drag_series.push(Series {
                label: format!("single-bead equation, {}, ε = 1", law.name()),
                points: fall,
                line: false,
            });
            main_rebound = Some((c.t_contact, e_eff, apex_z(&c)));
            trajectory_charts(&mut out, &r.samples);
        } else if set.law == 0 && set.wet {
            // The grid and stiffness companions of the paper's run.
            if let Some((t0, e0, z0)) = main_rebound {
                out.metrics.push(Metric::info(
                    format!("{label}: rebound apex z minus the first run's"),
                    apex_z(&c) - z0,
                    "m",
                    "the same case at another grid or stiffness",
                ));
                out.metrics.push(Metric::info(
                    format!("{label}: contact time minus the first run's"),
                    c.t_contact - t0,
                    "s",
                    "the same case at another grid or stiffness",
                ));
                out.metrics.push(Metric::info(
                    format!("{label}: effective restitution minus the first run's"),
                    e_eff - e0,
                    "1",
                    "the same case at another grid or stiffness",
                ));
            }
        }
        let series: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.b.z * 1e3)).collect();
        drag_series.push(Series {
            label: label.clone(),
            points: thin(&series),
            line: true,
        });
    }
    out.charts.push(Chart {
        name: "drag-laws".into(),
        title: "bead B's height against time, by drag law".into(),
        x_label: "t [s]".into(),
        y_label: "z of bead B [mm]".into(),
        log: false,
        series: drag_series,
    });
    Ok(out)
}

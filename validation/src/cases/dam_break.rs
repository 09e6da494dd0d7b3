//! `cases/dam-break-3phase`: the gas–liquid–solid dam break of Sun & Sakai (2015, Chem.
//! Eng. Sci. 134:531), case 4 of Li & Li (2017, Particuology): a tank 0.2 × 0.1 × 0.3 m
//! whose reservoir, a = 0.05 m long at the x = 0 wall, holds water 2a = 0.1 m high and a
//! settled bed of 3,883 glass beads of 2.7 mm (`examples/beds/dam_E6e10.csv.gz`, settled
//! at the paper's E = 6·10¹⁰ Pa); the gate opens at t = 0. The geometry is that of the
//! CFDEMcoupling-PFM tutorial (`validation/sun_sakai2015_dam_break_setup_cfdem_pfm.csv`),
//! mirrored so that the reservoir sits at x = 0.
//!
//! No digitised curve of Sun & Sakai's experiment is public, so the water front
//! Z = x/a against T = t√(2g/a) and the residual height H = h/(2a) against τ = t√(g/a)
//! are charted, as information, with the same tank without beads (same grid and scheme)
//! and with Martin & Moyce (1952, n² = 2, the reservoir's aspect ratio). What is checked
//! against a number: the liquid volume Σ εγV (to 10⁻⁶) and the particle count (exact);
//! and, as a regression against this code's own stored full run
//! (`validation/sluice_dam_break_3phase_full.csv`), the front with beads.

use crate::coupling::{bead_world, e, params};
use crate::fluid::{
    best_shift, dam_break_setup, floor_front, interp, martin_moyce_front, martin_moyce_height,
    mean_deviation,
};
use crate::reference::Table;
mod bed;
mod figures;
mod run;

use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use bed::{bed_world, compaction, dam_bed};
use figures::{arrival, charts, on_stored_grid, regression, store};
use run::{TankRun, run_tank};
use sluice_coupling::drag::DuPlessisMasliyah;
use sluice_coupling::{Coupler, FluidView, UnresolvedCoupler, step_two_phase};
use sluice_dem::state_io::{BedParticle, read_bed};
use sluice_dem::world::INITIAL_OVERLAP_TOLERANCE;
use sluice_dem::{Material, ParticleSpec, SubCycling, TimeStepPolicy, Vec3, Wall, World};
use sluice_mesh::{CellField, Grid};
use sluice_vof::{AlgebraicParams, Forcing, TimeStepControl, TwoPhaseModel};
use std::time::Instant;

/// The three-phase dam break.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "cases/dam-break-3phase",
        description: "Sun & Sakai (2015) / Li & Li (2017) case 4: water and 3,883 glass beads released from a 5 cm reservoir, two-way: water front and height against the bead-free tank and Martin & Moyce, particle front, snapshots; liquid volume and particle count conserved",
        quick: true,
        run: dam_break_3phase,
    }]
}

/// The tank (m) and the reservoir's length a = the column's width in Martin & Moyce's
/// units (m); the water is 2a high (n² = 2).
const TANK: [f64; 3] = [0.2, 0.1, 0.3];
const A: f64 = 0.05;
/// The bed: count and diameter of Li & Li (2017) and of the CFDEM tutorial.
const BED_COUNT: usize = 3883;
const BED_D: f64 = 2.7e-3;
/// Gravity (m/s²) and water's density (kg/m³), those of `fluid::dam_break_setup`.
const G: f64 = 9.81;
const RHO_W: f64 = 998.2;
/// The largest fluid step (s): that of the bead-free `fluid/dam-break-2d`.
const MAX_DT: f64 = 1e-3;
/// The Young's modulus of the paper's glass (Pa).
const E_PAPER: f64 = 6e10;
/// The softened glass of the quick and full runs (Pa). The DEM step scales as E^−0.4
/// (Hertz contact time), so 1e8 steps 600^0.4 ≈ 13 times longer than 6e10. The bed
/// settled at 6e10 compacts little when softened: gated under its buoyant weight, its
/// mean height drops by 0.15 % of d and its top by 0.65 % of d in 20 ms (the figures
/// `bed at E = 1e8 Pa`).
const E_SOFT: f64 = 1e8;
/// Snapshot times (s), the paper's figure 4(b).
const SNAPSHOTS: [f64; 4] = [0.1, 0.2, 0.3, 0.4];
/// The T up to which fronts are compared: before the front nears the far wall (Z = 4).
const T_FRONT_MAX: f64 = 3.0;
/// The τ up to which heights are compared: before the reflected surge returns.
const TAU_HEIGHT_MAX: f64 = 3.0;

fn dam_break_3phase(mode: Mode) -> Result<Outcome, String> {
    let bed = dam_bed()?;
    let mut out = Outcome::default();
    // Quick: 10 mm cells (a/5, 3.7 bead diameters), 0.3 s; full: the paper's 5 mm (a/10,
    // 1.85 d: exact overlap stays within the stability chart's d < Δx), 0.5 s, and the
    // 10 mm grid again for the spread between grids.
    let (grids, t_end): (&[f64], f64) = match mode {
        Mode::Quick => (&[0.01], 0.3),
        Mode::Full => (&[0.01, 0.005], 0.5),
    };
    // Compaction of the stiffly settled bed when softened (and at the paper's E).
    for youngs in [E_SOFT, E_PAPER] {
        if youngs == E_PAPER && mode == Mode::Quick {
            continue;
        }
        let t = 0.02;
        let (mean, top, speed) = compaction(&bed, youngs, t)?;
        let tag = format!("bed at E = {youngs:.0e} Pa");
        out.metrics.push(Metric::info(
            format!("{tag}: mean height drop over {t} s gated, in d"),
            mean / BED_D,
            "1",
            "the bed settled at 6e10 stepped under its buoyant weight g(1 − ρ_w/ρ_p) behind the gate",
        ));
        out.metrics.push(Metric::info(
            format!("{tag}: top drop over {t} s gated, in d"),
            top / BED_D,
            "1",
            "the highest bead's top",
        ));
        out.metrics.push(Metric::info(
            format!("{tag}: largest bead speed after {t} s gated"),
            speed,
            "m/s",
            "the bed's residual motion",
        ));
    }
    let front_ref = martin_moyce_front()?;
    let height_ref = martin_moyce_height()?;
    let src_front = "Martin & Moyce (1952) Table 2, n² = 2, T ≤ 3 (information: no digitised Sun & Sakai front is public)";
    let mut runs = Vec::new();
    for &cell in grids {
        let free = run_tank(&bed, cell, t_end.min(0.25), None)?;
        let beads = run_tank(&bed, cell, t_end, Some(E_SOFT))?;
        eprintln!(
            "    {} mm: beads {:.1} s ({} steps, {} DEM steps of {:.2e} s), free {:.1} s",
            cell * 1e3,
            beads.seconds,
            beads.steps,
            beads.dem_steps,
            beads.dem_dt,
            free.seconds
        );
        runs.push((free, beads));
    }
    for (free, beads) in &runs {
        let tag = format!("{} mm", beads.cell * 1e3);
        for (what, r) in [("beads", beads), ("no beads", free)] {
            out.metrics.push(
                Metric::new(
                    Kind::Conservation,
                    format!("{tag}, {what}: liquid volume drift"),
                    r.drift,
                    "1",
                    "Σ εγV conserved by the transport with the beads' ε (closed walls, gas-only outlet): the window of fluid/dam-break-2d",
                )
                .reference(0.0)
                .upper(1e-6),
            );
            out.metrics.push(Metric::info(
                format!("{tag}, {what}: mean |Z − Martin & Moyce|"),
                mean_deviation(&r.front, &front_ref, 0.0, T_FRONT_MAX),
                "1",
                src_front,
            ));
            out.metrics.push(Metric::info(
                format!("{tag}, {what}: best T shift against Martin & Moyce"),
                best_shift(&r.front, &front_ref).0,
                "1",
                "the T shift in [0, 0.5] minimising the mean |ΔZ| for T ≤ 3 (the gate's opening)",
            ));
            out.metrics.push(Metric::info(
                format!("{tag}, {what}: mean |H − Martin & Moyce|"),
                mean_deviation(&r.height, &height_ref, 0.0, TAU_HEIGHT_MAX),
                "1",
                "Martin & Moyce (1952) Table 6, n² = 2, τ ≤ 3",
            ));
            out.metrics.push(Metric::info(
                format!("{tag}, {what}: T at which the front reaches Z = 3"),
                arrival(&r.front, 3.0),
                "1",
                "Martin & Moyce (1952): 2.51",
            ));
            out.metrics.push(Metric::info(
                format!("{tag}, {what}: wall time"),
                r.seconds,
                "s",
                format!(
                    "{} fluid steps to {} s, 2-core machine",
                    r.steps,
                    r.height.last().map_or(0.0, |p| p.0) / (G / A).sqrt()
                ),
            ));
        }
        let (lo, hi, inside) = beads.count;
        for (name, v) in [
            ("fewest beads", lo),
            ("most beads", hi),
            ("fewest beads inside the tank", inside),
        ] {
            out.metrics.push(
                Metric::new(
                    Kind::Conservation,
                    format!("{tag}: {name} over the run"),
                    v as f64,
                    "1",
                    "3,883 beads: none created, lost or escaped (closed DEM walls)",
                )
                .reference(BED_COUNT as f64)
                .lower(BED_COUNT as f64)
                .upper(BED_COUNT as f64),
            );
        }
        if let Some((t, id, x)) = beads.escape {
            out.metrics.push(
                Metric::new(
                    Kind::Conservation,
                    format!("{tag}: time the run stopped at"),
                    t,
                    "s",
                    format!(
                        "bead {id} left the tank at ({:.5}, {:.5}, {:.3e}) m: it passed through a DEM wall",
                        x.x, x.y, x.z
                    ),
                )
                .reference(t_end)
                .lower(t_end),
            );
        }
        let effect: f64 = on_stored_grid(&free.front)
            .iter()
            .zip(on_stored_grid(&beads.front))
            .map(|(f, b)| f.1 - b.1)
            .sum::<f64>()
            / 31.0;
        out.metrics.push(Metric::info(
            format!("{tag}: beads' effect, mean Z(no beads) − Z(beads), T ≤ 3"),
            effect,
            "1",
            "positive: the bed holds the front back",
        ));
        out.metrics.push(Metric::info(
            format!("{tag}: DEM step"),
            beads.dem_dt,
            "s",
            format!("E = {E_SOFT:.0e} Pa, {} DEM steps", beads.dem_steps),
        ));
        for t in [0.2, 0.3, 0.4].into_iter().filter(|&t| t <= t_end) {
            out.metrics.push(Metric::info(
                format!("{tag}: particle front at t = {t} s"),
                interp(&beads.particle_front, t),
                "m",
                "largest bead centre x; Li & Li (2017): the beads reach the far wall (x = 0.2 m) at ~0.2 s",
            ));
        }
    }
    let stiff = if mode == Mode::Full {
        Some(stiff_run(&bed, &runs[0].1, &mut out.metrics)?)
    } else {
        None
    };
    out.metrics.extend(regression(&runs)?);
    if mode == Mode::Full {
        store(&runs)?;
    }
    out.charts
        .extend(charts(&runs, stiff.as_ref(), &front_ref, &height_ref));
    Ok(out)
}

/// The bed at the paper's E = 6e10 Pa on the 10 mm grid to t = 0.15 s (T = 3, the
/// front's window), against the softened run `soft` on the same grid: what softening
/// does to the front and the beads.
fn stiff_run(
    bed: &[BedParticle],
    soft: &TankRun,
    metrics: &mut Vec<Metric>,
) -> Result<TankRun, String> {
    let t_end = T_FRONT_MAX / (2.0 * G / A).sqrt();
    let stiff = run_tank(bed, soft.cell, t_end, Some(E_PAPER))?;
    let tag = format!("{} mm, E = {E_PAPER:.0e} Pa", soft.cell * 1e3);
    metrics.push(Metric::info(
        format!("{tag}: mean |Z − Z(E = {E_SOFT:.0e} Pa)|, T ≤ 3"),
        mean_deviation(&soft.front, &on_stored_grid(&stiff.front), 0.0, T_FRONT_MAX),
        "1",
        "what softening the glass does to the water front",
    ));
    metrics.push(Metric::info(
        format!("{tag}: particle front at t = {t_end:.4} s"),
        interp(&stiff.particle_front, t_end),
        "m",
        format!(
            "against {:.4} m at E = {E_SOFT:.0e} Pa",
            interp(&soft.particle_front, t_end)
        ),
    ));
    metrics.push(Metric::info(
        format!("{tag}: wall time"),
        stiff.seconds,
        "s",
        format!(
            "{} fluid steps, {} DEM steps of {:.2e} s, 2-core machine",
            stiff.steps, stiff.dem_steps, stiff.dem_dt
        ),
    ));
    metrics.push(
        Metric::new(
            Kind::Conservation,
            format!("{tag}: liquid volume drift"),
            stiff.drift,
            "1",
            "Σ εγV conserved, as at the softened stiffness",
        )
        .reference(0.0)
        .upper(1e-6),
    );
    Ok(stiff)
}

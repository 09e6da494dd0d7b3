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

use crate::cases::coupling::{bead_world, e, params};
use crate::cases::fluid::{
    MM_HEIGHT, best_shift, dam_break_setup, floor_front, interp, martin_moyce_front,
    mean_deviation, table,
};
use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::DuPlessisMasliyah;
use sluice_coupling::{Coupler, FluidView, UnresolvedCoupler, step_two_phase};
use sluice_dem::state_io::{BedParticle, read_bed};
use sluice_dem::world::INITIAL_OVERLAP_TOLERANCE;
use sluice_dem::{Material, ParticleSpec, SubCycling, TimeStepPolicy, Vec3, Wall, World};
use sluice_mesh::{CellField, Grid};
use sluice_vof::{AlgebraicParams, Forcing, TimeStepControl, TwoPhaseModel};
use std::time::Instant;

/// This code's own full run, stored: the regression reference of the quick run.
const STORED: &str = include_str!("../../../validation/sluice_dam_break_3phase_full.csv");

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

/// The settled bed, checked against the scene it belongs to: 3,883 beads of 2.7 mm, all
/// inside the reservoir [0, a] × [0, 0.1] × [0, 2a]. A bed that does not match is
/// refused, never used.
fn dam_bed() -> Result<Vec<BedParticle>, String> {
    let path = crate::workspace::root().join("examples/beds/dam_E6e10.csv.gz");
    let bed = read_bed(&path).map_err(|err| format!("{}: {err}", path.display()))?;
    let name = path.display();
    if bed.len() != BED_COUNT {
        return Err(format!("{name}: {} beads; expected {BED_COUNT}", bed.len()));
    }
    for b in &bed {
        let r = 0.5 * b.diameter;
        let p = b.position;
        // A settled bed presses into its walls by its contact law's overlap: allowed up
        // to the DEM's initial-overlap tolerance.
        let tol = INITIAL_OVERLAP_TOLERANCE * r;
        if (b.diameter - BED_D).abs() > 1e-9
            || p.x - r < -tol
            || p.x + r > A + tol
            || p.y - r < -tol
            || p.y + r > TANK[1] + tol
            || p.z - r < -tol
            || p.z + r > 2.0 * A
        {
            return Err(format!(
                "{name}: bead {} (d = {} m at {:?}) is not a 2.7 mm bead inside the reservoir",
                b.id, b.diameter, p
            ));
        }
    }
    Ok(bed)
}

/// The beads as a DEM world of the paper's glass at Young's modulus `youngs` (Pa), under
/// gravity `g` (m/s², along −z), walls of the same glass on the tank's floor and four
/// sides (the top is the fluid's outlet, open as in the `sluice` program), plus `gate`
/// (a wall at x = a) if asked. The time-step policy's impact speed is the free fall
/// across the tank, √(2 g 0.3) = 2.4 m/s, as the `sluice` program sets it.
fn bed_world(bed: &[BedParticle], youngs: f64, g: f64, gate: bool) -> Result<World, String> {
    let glass = Material {
        youngs_modulus: youngs,
        ..Material::glass()
    };
    let mut w = bead_world(glass, Vec3::new(0.0, 0.0, -g))?;
    w.set_time_step_policy(TimeStepPolicy {
        max_impact_speed: (2.0 * G * TANK[2]).sqrt(),
        ..TimeStepPolicy::default()
    })
    .map_err(e)?;
    let hi = Vec3::new(TANK[0], TANK[1], TANK[2]);
    let mut planes = vec![(Vec3::zeros(), Vec3::z())];
    for axis in 0..2 {
        let mut n = Vec3::zeros();
        n[axis] = 1.0;
        planes.push((Vec3::zeros(), n));
        planes.push((hi, -n));
    }
    if gate {
        planes.push((Vec3::new(A, 0.0, 0.0), -Vec3::x()));
    }
    for (p, n) in planes {
        w.add_wall(Wall::plane(p, n, 0).map_err(e)?).map_err(e)?;
    }
    for b in bed {
        w.add_particle(ParticleSpec::at_rest(b.position, 0.5 * b.diameter, 0))
            .map_err(e)?;
    }
    Ok(w)
}

/// How far the bed settled at E = 6e10 compacts at Young's modulus `youngs`: the bed,
/// gated in its reservoir under its buoyant weight in water at rest, g (1 − ρ_w/ρ_p)
/// (model A at rest: ∇p = ρ_w g), is stepped for `t` seconds. Returns the drop of the
/// beads' mean height and of the highest bead's top (m) and the largest bead speed at
/// the end (m/s). Hertz overlaps under a load F grow as E^(−2/3), so 6e10 → 1e8 makes
/// them 70 times larger.
fn compaction(bed: &[BedParticle], youngs: f64, t: f64) -> Result<(f64, f64, f64), String> {
    let buoyant = G * (1.0 - RHO_W / Material::glass().density);
    let mut w = bed_world(bed, youngs, buoyant, true)?;
    let mean = |w: &World| {
        let p = w.particles().positions();
        p.iter().map(|x| x.z).sum::<f64>() / p.len() as f64
    };
    let top = |w: &World| {
        let p = w.particles();
        p.positions()
            .iter()
            .zip(p.radii())
            .map(|(x, r)| x.z + r)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (m0, t0) = (mean(&w), top(&w));
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).map_err(e)?;
    w.run((t / dt).ceil() as usize).map_err(e)?;
    let speed = w
        .particles()
        .velocities()
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    Ok((m0 - mean(&w), t0 - top(&w), speed))
}

/// One snapshot: the beads' (x, z) and the points of the free surface γ = ½ in the
/// tank's mid-plane y = 0.05 m (m).
struct Snapshot {
    time: f64,
    beads: Vec<(f64, f64)>,
    surface: Vec<(f64, f64)>,
}

/// One run of the tank.
struct TankRun {
    /// Cell size (m).
    cell: f64,
    /// Front Z = x/a against T = t√(2g/a).
    front: Vec<(f64, f64)>,
    /// Residual height H = h/(2a) at the x = 0 wall against τ = t√(g/a).
    height: Vec<(f64, f64)>,
    /// The largest bead centre x (m) against t (s); empty without beads.
    particle_front: Vec<(f64, f64)>,
    /// The largest |Σ εγV − V₀|/V₀ over the run.
    drift: f64,
    /// The fewest and most beads the world held over the run, and the fewest inside the
    /// tank.
    count: (usize, usize, usize),
    /// Fluid steps, DEM steps and the mean DEM step (s).
    steps: u64,
    dem_steps: u64,
    dem_dt: f64,
    /// Wall time (s).
    seconds: f64,
    snapshots: Vec<Snapshot>,
    /// The time, id and centre of the first bead whose centre left the tank, which
    /// stopped the run.
    escape: Option<(f64, u64, Vec3)>,
}

/// The γ = ½ crossings between neighbouring cells of the mid-plane (the mean of the two
/// rows of cells either side of y = 0.05 m), linearly interpolated.
fn surface_points(gamma: &CellField, n: [usize; 3], h: f64) -> Vec<(f64, f64)> {
    let j = (n[1] / 2) as isize;
    let gm = |i: usize, k: usize| {
        0.5 * (gamma.get(i as isize, j - 1, k as isize) + gamma.get(i as isize, j, k as isize))
    };
    let mut out = Vec::new();
    for k in 0..n[2] {
        for i in 0..n[0] {
            let g0 = gm(i, k);
            let c = ((i as f64 + 0.5) * h, (k as f64 + 0.5) * h);
            for (di, dk) in [(1, 0), (0, 1)] {
                if i + di >= n[0] || k + dk >= n[2] {
                    continue;
                }
                let g1 = gm(i + di, k + dk);
                if (g0 - 0.5) * (g1 - 0.5) < 0.0 {
                    let s = (g0 - 0.5) / (g0 - g1) * h;
                    out.push((c.0 + s * di as f64, c.1 + s * dk as f64));
                }
            }
        }
    }
    out
}

/// The tank on cells of `cell` metres to `t_end`, with the bed at Young's modulus
/// `youngs` (Pa) or without beads (`None`): the algebraic (MULES) interface scheme and
/// the surface tension, walls and outlet of `fluid::dam_break_setup`, two-way coupling
/// with the paper's Du Plessis–Masliyah drag, pressure gradient and added mass
/// (`coupling::params`: exact-overlap void fraction, ε ≥ 0.3).
fn run_tank(
    bed: &[BedParticle],
    cell: f64,
    t_end: f64,
    youngs: Option<f64>,
) -> Result<TankRun, String> {
    let n = TANK.map(|l| (l / cell).round() as usize);
    let g = Grid::from_extent([0.0; 3], TANK, n).map_err(e)?;
    let h = cell;
    let gamma0 = CellField::from_fn(&g, |x| if x.x < A && x.z < 2.0 * A { 1.0 } else { 0.0 });
    let (b, mixture, fp, surface) = dam_break_setup(&g)?;
    let mut vof = TwoPhaseModel::algebraic(&g, b, mixture, fp, AlgebraicParams::default(), &gamma0)
        .map_err(e)?;
    vof.set_surface_tension(surface).map_err(e)?;
    let mut coupled = match youngs {
        Some(y) => {
            let world = bed_world(bed, y, G, false)?;
            let view = FluidView {
                flow: vof.flow(),
                liquid_fraction: Some(vof.liquid_fraction()),
            };
            let mut c =
                UnresolvedCoupler::new(params(Box::new(DuPlessisMasliyah)), view).map_err(e)?;
            c.to_fluid(&world, view, MAX_DT).map_err(e)?;
            vof.set_void_fraction(c.void_fraction().ok_or("two-way coupling without ε")?)
                .map_err(e)?;
            Some((c, world))
        }
        None => None,
    };
    let v0 = vof.liquid_volume();
    let (t_front, t_height) = ((2.0 * G / A).sqrt(), (G / A).sqrt());
    let column = |m: &TwoPhaseModel| {
        let gm = m.liquid_fraction();
        let mut sum = 0.0;
        for j in 0..n[1] {
            for k in 0..n[2] {
                sum += gm.get(0, j as isize, k as isize) * h;
            }
        }
        sum / n[1] as f64
    };
    let front_of = |m: &TwoPhaseModel| {
        let gm = m.liquid_fraction();
        floor_front(n[0], h, |i| {
            (0..n[1])
                .map(|j| gm.get(i as isize, j as isize, 0))
                .sum::<f64>()
                / n[1] as f64
        })
    };
    let mut run = TankRun {
        cell,
        front: vec![(0.0, front_of(&vof) / A)],
        height: vec![(0.0, column(&vof) / (2.0 * A))],
        particle_front: Vec::new(),
        drift: 0.0,
        count: (usize::MAX, 0, usize::MAX),
        steps: 0,
        dem_steps: 0,
        dem_dt: 0.0,
        seconds: 0.0,
        snapshots: Vec::new(),
        escape: None,
    };
    let mut control = TimeStepControl::new(MAX_DT, 1.2);
    let mut next_snapshot = 0;
    let start = Instant::now();
    let eps = 1e-9;
    while vof.time() < t_end - eps {
        let mut limits = vof.max_dt().all().to_vec();
        if let Some((c, _)) = &coupled {
            limits.push(c.max_dt());
        }
        let mut dt = control.next(&limits).min(t_end - vof.time());
        // Land on the snapshot times.
        if let Some(&ts) = SNAPSHOTS.get(next_snapshot)
            && ts < t_end + eps
        {
            dt = dt.min(ts - vof.time()).max(eps);
        }
        match &mut coupled {
            Some((c, world)) => {
                step_two_phase(c, &mut vof, world, dt)
                    .map_err(|err| format!("{} mm, t = {:.4} s: {err}", cell * 1e3, vof.time()))?;
            }
            None => {
                vof.step(dt, &Forcing::default())
                    .map_err(|err| format!("{} mm, t = {:.4} s: {err}", cell * 1e3, vof.time()))?;
            }
        }
        let t = vof.time();
        run.front.push((t * t_front, front_of(&vof) / A));
        run.height.push((t * t_height, column(&vof) / (2.0 * A)));
        run.drift = run.drift.max(((vof.liquid_volume() - v0) / v0).abs());
        if let Some((_, world)) = &coupled {
            let p = world.particles().positions();
            let inside = p
                .iter()
                .filter(|x| (0..3).all(|a| x[a] >= 0.0 && x[a] <= TANK[a]))
                .count();
            run.count = (
                run.count.0.min(p.len()),
                run.count.1.max(p.len()),
                run.count.2.min(inside),
            );
            let xmax = p.iter().map(|x| x.x).fold(f64::NEG_INFINITY, f64::max);
            run.particle_front.push((t, xmax));
            // A bead whose centre left the tank cannot enter the next void fraction: the
            // run stops there, keeping its figures, and the count figures fail.
            if let Some(k) = p
                .iter()
                .position(|x| (0..3).any(|a| x[a] < 0.0 || x[a] > TANK[a]))
            {
                run.escape = Some((t, world.particles().ids()[k], p[k]));
                break;
            }
        }
        if SNAPSHOTS
            .get(next_snapshot)
            .is_some_and(|&ts| (t - ts).abs() < 1e-7)
        {
            run.snapshots.push(Snapshot {
                time: SNAPSHOTS[next_snapshot],
                beads: coupled.as_ref().map_or_else(Vec::new, |(_, w)| {
                    w.particles()
                        .positions()
                        .iter()
                        .map(|x| (x.x, x.z))
                        .collect()
                }),
                surface: surface_points(vof.liquid_fraction(), n, h),
            });
            next_snapshot += 1;
        }
    }
    run.seconds = start.elapsed().as_secs_f64();
    run.steps = vof.flow().steps();
    if let Some((_, world)) = &coupled {
        run.dem_steps = world.steps();
        run.dem_dt = world.time() / world.steps().max(1) as f64;
    }
    Ok(run)
}

/// The points of `series` at the stored T grid (0, 0.1, …, 3).
fn on_stored_grid(series: &[(f64, f64)]) -> Vec<(f64, f64)> {
    (0..=30)
        .map(|k| {
            let t = 0.1 * k as f64;
            (t, interp(series, t))
        })
        .collect()
}

/// The first T at which the front reaches Z = `z`, interpolated (the last T if never).
fn arrival(front: &[(f64, f64)], z: f64) -> f64 {
    front
        .windows(2)
        .find(|w| w[0].1 < z && w[1].1 >= z)
        .map_or(front.last().map_or(0.0, |p| p.0), |w| {
            w[0].0 + (z - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0)
        })
}

/// The stored full run: for each grid (mm), the (T, Z) fronts with and without beads.
struct Stored {
    rows: Vec<[f64; 4]>,
}

impl Stored {
    fn parse() -> Result<Stored, String> {
        let mut rows = Vec::new();
        for l in STORED.lines().map(str::trim) {
            if l.is_empty() || l.starts_with('#') || l.starts_with(|c: char| c.is_alphabetic()) {
                continue;
            }
            let f: Vec<f64> = l
                .split(',')
                .map(|s| s.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|err| format!("sluice_dam_break_3phase_full.csv: {l}: {err}"))?;
            let row: [f64; 4] = f.try_into().map_err(|_| {
                format!("sluice_dam_break_3phase_full.csv: {l}: expected 4 columns")
            })?;
            rows.push(row);
        }
        Ok(Stored { rows })
    }

    /// The (T, Z) front of grid `mm`, with beads (column 2) or without (column 3).
    fn front(&self, mm: f64, beads: bool) -> Vec<(f64, f64)> {
        let c = if beads { 2 } else { 3 };
        self.rows
            .iter()
            .filter(|r| (r[0] - mm).abs() < 1e-9)
            .map(|r| (r[1], r[c]))
            .collect()
    }
}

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
    let height_ref = table(MM_HEIGHT, "residual height")?;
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

/// The regression figures: the front with beads against this code's stored full run.
///
/// The window comes from the spread across grids stored with the reference: the 10 mm
/// front differs from the 5 mm front by a mean |ΔZ| s (the quick run's grid error). The
/// 10 mm run must stay within 1.5 s of the stored 5 mm front, so a change of the code
/// that moves its answer by half its own grid error fails; the 5 mm run (full mode)
/// within 0.5 s, half the difference the grid makes. The arrival time at Z = 3 is held
/// to the same shares of its own 10-to-5 mm spread, but never tighter than 0.02 in T:
/// one fluid step (Δt ≤ 1 ms, T = t √(2g/a) = 19.8 t), the resolution of the arrival.
fn regression(runs: &[(TankRun, TankRun)]) -> Result<Vec<Metric>, String> {
    let stored = Stored::parse()?;
    let (fine, coarse) = (stored.front(5.0, true), stored.front(10.0, true));
    if fine.is_empty() || coarse.is_empty() {
        return Ok(vec![Metric::new(
            "stored full run",
            f64::NAN,
            "1",
            "validation/sluice_dam_break_3phase_full.csv holds no 5 mm and 10 mm fronts: run the full mode and store its table",
        )]);
    }
    let spread = mean_deviation(&coarse, &fine, 0.0, T_FRONT_MAX);
    let arrival_spread = (arrival(&coarse, 3.0) - arrival(&fine, 3.0)).abs();
    let mut out = Vec::new();
    let src = "REGRESSION against this code's stored full run (validation/sluice_dam_break_3phase_full.csv), not experimental data";
    for (_, beads) in runs {
        let mm = beads.cell * 1e3;
        let share = if (mm - 10.0).abs() < 1e-9 { 1.5 } else { 0.5 };
        let dev = mean_deviation(&beads.front, &fine, 0.0, T_FRONT_MAX);
        out.push(
            Metric::new(
                format!("{mm} mm, beads: mean |Z − stored 5 mm front|, T ≤ 3"),
                dev,
                "1",
                format!("{src}; window {share} × the stored 10-to-5 mm spread {spread:.4}"),
            )
            .reference(if share > 1.0 { spread } else { 0.0 })
            .upper(share * spread),
        );
        let t3 = arrival(&beads.front, 3.0);
        let t3_ref = arrival(&fine, 3.0);
        out.push(
            Metric::new(
                format!("{mm} mm, beads: T at Z = 3 against the stored 5 mm run"),
                t3,
                "1",
                format!(
                    "{src}; window ± {share} × the stored 10-to-5 mm spread {arrival_spread:.4}"
                ),
            )
            .reference(t3_ref)
            .lower(t3_ref - share * arrival_spread.max(0.02))
            .upper(t3_ref + share * arrival_spread.max(0.02)),
        );
    }
    Ok(out)
}

/// Writes the fronts of a full run on the stored T grid, the table that
/// `validation/sluice_dam_break_3phase_full.csv` holds, to
/// `validation/sluice_dam_break_3phase_full.csv` under the target directory.
fn store(runs: &[(TankRun, TankRun)]) -> Result<(), String> {
    let mut s = String::from("grid_mm,T,Z_beads,Z_no_beads\n");
    for (free, beads) in runs {
        for (b, f) in on_stored_grid(&beads.front)
            .iter()
            .zip(on_stored_grid(&free.front))
        {
            s.push_str(&format!(
                "{},{:.1},{:.5},{:.5}\n",
                beads.cell * 1e3,
                b.0,
                b.1,
                f.1
            ));
        }
    }
    let dir = crate::workspace::target_dir().join("validation");
    std::fs::create_dir_all(&dir).map_err(e)?;
    std::fs::write(dir.join("sluice_dam_break_3phase_full.csv"), s).map_err(e)
}

/// The charts: fronts, heights, particle front, snapshots.
fn charts(
    runs: &[(TankRun, TankRun)],
    stiff: Option<&TankRun>,
    front_ref: &[(f64, f64)],
    height_ref: &[(f64, f64)],
) -> Vec<Chart> {
    let mut front = Vec::new();
    let mut height = Vec::new();
    let mut pfront = Vec::new();
    for (free, beads) in runs {
        let mm = beads.cell * 1e3;
        for (what, r) in [("beads", beads), ("no beads", free)] {
            front.push(Series {
                label: format!("{mm} mm, {what}"),
                points: r.front.iter().copied().filter(|p| p.0 <= 4.0).collect(),
                line: true,
            });
            height.push(Series {
                label: format!("{mm} mm, {what}"),
                points: r.height.iter().copied().filter(|p| p.0 <= 4.0).collect(),
                line: true,
            });
        }
        pfront.push(Series {
            label: format!("{mm} mm, E = {E_SOFT:.0e} Pa"),
            points: beads.particle_front.clone(),
            line: true,
        });
    }
    if let Some(r) = stiff {
        front.push(Series {
            label: format!("{} mm, beads, E = {E_PAPER:.0e} Pa", r.cell * 1e3),
            points: r.front.clone(),
            line: true,
        });
        pfront.push(Series {
            label: format!("{} mm, E = {E_PAPER:.0e} Pa", r.cell * 1e3),
            points: r.particle_front.clone(),
            line: true,
        });
    }
    front.push(Series {
        label: "Martin & Moyce 1952 (no beads)".into(),
        points: front_ref.to_vec(),
        line: false,
    });
    height.push(Series {
        label: "Martin & Moyce 1952 (no beads)".into(),
        points: height_ref.iter().copied().filter(|p| p.0 <= 4.0).collect(),
        line: false,
    });
    let mut charts = vec![
        Chart {
            name: "front".into(),
            title: "three-phase dam break: water front".into(),
            x_label: "T = t √(2g/a)".into(),
            y_label: "Z = x/a".into(),
            log: false,
            series: front,
        },
        Chart {
            name: "height".into(),
            title: "three-phase dam break: water height at the back wall".into(),
            x_label: "τ = t √(g/a)".into(),
            y_label: "H = h/(2a)".into(),
            log: false,
            series: height,
        },
        Chart {
            name: "particle-front".into(),
            title: "three-phase dam break: largest bead x".into(),
            x_label: "t [s]".into(),
            y_label: "x [m]".into(),
            log: false,
            series: pfront,
        },
    ];
    if let Some((_, finest)) = runs.last() {
        for s in &finest.snapshots {
            charts.push(Chart {
                name: format!("snapshot-{:03.0}ms", s.time * 1e3),
                title: format!(
                    "t = {} s, {} mm: beads (x, z) and the free surface at y = 0.05 m",
                    s.time,
                    finest.cell * 1e3
                ),
                x_label: "x [m]".into(),
                y_label: "z [m]".into(),
                log: false,
                series: vec![
                    Series {
                        label: "beads".into(),
                        points: s.beads.clone(),
                        line: false,
                    },
                    Series {
                        label: "γ = ½".into(),
                        points: s.surface.clone(),
                        line: false,
                    },
                    // The tank's corners, so every snapshot has the same axes.
                    Series {
                        label: "tank".into(),
                        points: vec![(0.0, 0.0), (TANK[0], 0.0), (TANK[0], 0.2), (0.0, 0.2)],
                        line: false,
                    },
                ],
            });
        }
    }
    charts
}

//! Benchmarks of sluice-coupling: the coupling's own cost per fluid step (void fraction,
//! forces, exchange) against the DEM sub-steps of the same step, the whole coupled step
//! of the spout bed, and, when OpenFOAM's `DPMFoam` is installed, the same beads and
//! cells in DPMFoam beside sluice: coupled particle-steps per second per core.

use crate::bench::{BenchCase, BenchResult, Figure};
use crate::coupling::dpmfoam;
use crate::coupling::up_flow_column;
use crate::dem::bench::bed_world;
use sluice_coupling::drag::DuPlessisMasliyah;
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{Coupler, FluidView, UnresolvedCoupler};
use sluice_dem::{SubCycling, World};
use sluice_mesh::{Grid, PatchKind, TimeFunction};
use sluice_vof::{FlowModel, FlowParams, Fluid};
use std::time::Instant;

/// The coupling benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "coupling/spout-bed",
            description: "the settled 24,500-bead spout bed (E = 1e7 Pa) in air on 5 mm cells, two-way: the coupling's time per fluid step against the DEM sub-steps', simulated seconds per wall hour and coupled particle-steps per second per core",
            run: spout_bed,
        },
        BenchCase {
            name: "coupling/dpmfoam",
            description: "the same beads and cells in OpenFOAM v1912 DPMFoam (pairCollision Hertz + Tsuji, Ergun / Wen & Yu drag, same fluid step) beside sluice, 1 core, when installed: coupled particle-steps per CPU second and the ratio sluice / DPMFoam",
            run: dpmfoam_bench,
        },
    ]
}

/// The spout bed's box (m), from the origin.
pub(crate) const EXTENT: [f64; 3] = [0.15, 0.015, 0.75];
/// Its cells, 5 mm cubes.
pub(crate) const CELLS: [usize; 3] = [30, 3, 150];
/// Air speed through the inlet at z = 0 (m/s).
pub(crate) const INLET_SPEED: f64 = 1.5;
/// Air at 20 °C.
pub(crate) const AIR: Fluid = Fluid {
    density: 1.205,
    viscosity: 1.81e-5,
};
/// Gravity (m/s²).
pub(crate) const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
/// The fluid step (s).
pub(crate) const DT: f64 = 1e-4;
/// Untimed coupled steps before the timed ones.
const WARM_STEPS: usize = 2;

/// Timed fluid steps: the quick mode's and the full one's.
fn timed_steps(quick: bool) -> usize {
    if quick { 10 } else { 50 }
}

/// What the timed steps of sluice's coupled spout bed took.
struct SpoutRun {
    /// Beads.
    beads: usize,
    /// Timed fluid steps.
    steps: usize,
    /// DEM sub-steps of the timed steps, all together.
    dem_steps: usize,
    /// DEM sub-steps of the last step.
    last_substeps: usize,
    /// Wall seconds of the coupling's three parts, the fluid step and the DEM steps.
    coupling: f64,
    fluid: f64,
    dem: f64,
    /// CPU seconds of the calling thread over the timed steps, where Linux tells them.
    cpu: Option<f64>,
}

impl SpoutRun {
    /// Wall seconds of the whole coupled steps.
    fn total(&self) -> f64 {
        self.coupling + self.fluid + self.dem
    }

    /// Bead × DEM sub-steps of the timed steps.
    fn particle_steps(&self) -> f64 {
        (self.beads * self.dem_steps) as f64
    }
}

fn spout_bed(quick: bool) -> BenchResult {
    let mut world = bed_world(1e7, 200)?;
    let r = run_spout_bed(&mut world, timed_steps(quick))?;
    let n = r.beads as f64;
    let total = r.total();
    let figure = |name: &str, value: f64, unit: &'static str| Figure {
        name: name.into(),
        size: n,
        value,
        unit,
    };
    eprintln!(
        "    {} fluid steps of {DT:e} s, {} DEM sub-steps (last step {}): coupling {:.3} s, fluid {:.3} s, DEM {:.3} s",
        r.steps, r.dem_steps, r.last_substeps, r.coupling, r.fluid, r.dem
    );
    Ok(vec![
        figure(
            "coupling over DEM spout-bed",
            r.coupling / r.dem,
            "coupling time / DEM sub-steps' time",
        ),
        figure(
            "coupled step spout-bed",
            r.steps as f64 * DT / total * 3600.0,
            "simulated s per wall hour",
        ),
        figure(
            "coupled particle-steps per core spout-bed",
            r.particle_steps() / total / rayon::current_num_threads() as f64,
            "particle-steps/s per core",
        ),
        figure(
            "share coupling spout-bed",
            r.coupling / total,
            "share of the coupled step",
        ),
        figure(
            "share fluid spout-bed",
            r.fluid / total,
            "share of the coupled step",
        ),
        figure(
            "share DEM spout-bed",
            r.dem / total,
            "share of the coupled step",
        ),
    ])
}

/// sluice's coupled spout bed from `world`: the inlet, outlet and walls of the box,
/// the Du Plessis & Masliyah drag, exact-overlap void fraction, the pressure-gradient
/// force, two-way; `WARM_STEPS` untimed steps and `steps` timed ones of `DT`.
fn run_spout_bed(world: &mut World, steps: usize) -> Result<SpoutRun, String> {
    let g = Grid::from_extent([0.0; 3], EXTENT, CELLS).map_err(|x| x.to_string())?;
    let b = up_flow_column(
        &g,
        PatchKind::NoSlipWall,
        TimeFunction::Constant(INLET_SPEED),
        0.0,
    )?;
    let fp = FlowParams {
        gravity: GRAVITY,
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, AIR, fp).map_err(|x| x.to_string())?;
    let params = crate::coupling::fluidization::gas_params(
        Box::new(DuPlessisMasliyah),
        VoidFractionMethod::ExactOverlap,
    );
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(params, view).map_err(|x| x.to_string())?;
    let dt = DT;
    let mut r = SpoutRun {
        beads: world.particles().len(),
        steps,
        dem_steps: 0,
        last_substeps: 0,
        coupling: 0.0,
        fluid: 0.0,
        dem: 0.0,
        cpu: None,
    };
    let mut cpu0 = None;
    for s in 0..steps + WARM_STEPS {
        let timed = s >= WARM_STEPS;
        if s == WARM_STEPS {
            cpu0 = crate::bench::thread_cpu_seconds();
        }
        let t0 = Instant::now();
        let view = FluidView {
            flow: &flow,
            liquid_fraction: None,
        };
        coupler
            .to_fluid(world, view, dt)
            .map_err(|x| x.to_string())?;
        let t1 = Instant::now();
        flow.step(dt, &coupler.forcing())
            .map_err(|x| x.to_string())?;
        let t2 = Instant::now();
        let view = FluidView {
            flow: &flow,
            liquid_fraction: None,
        };
        coupler
            .to_particles(view, world, dt)
            .map_err(|x| x.to_string())?;
        let t3 = Instant::now();
        world
            .set_time_step(dt, SubCycling::Allow)
            .map_err(|x| x.to_string())?;
        world.step().map_err(|x| x.to_string())?;
        let t4 = Instant::now();
        coupler
            .after_particles(world, dt)
            .map_err(|x| x.to_string())?;
        let t5 = Instant::now();
        if timed {
            r.coupling += ((t1 - t0) + (t3 - t2) + (t5 - t4)).as_secs_f64();
            r.fluid += (t2 - t1).as_secs_f64();
            r.dem += (t4 - t3).as_secs_f64();
            r.last_substeps = world.last_substeps();
            r.dem_steps += r.last_substeps;
        }
    }
    r.cpu = cpu0
        .zip(crate::bench::thread_cpu_seconds())
        .map(|(a, b)| b - a);
    Ok(r)
}

/// DPMFoam and sluice on the same spout bed, one core each: DPMFoam from the beads where
/// sluice's bench starts them, then sluice's coupled steps from there. Coupled
/// particle-steps (beads × DEM sub-steps, each code at its own) per CPU second of the
/// whole coupled steps (DPMFoam's `ExecutionTime`; sluice's thread CPU time, its wall
/// time where Linux tells none: the machines are shared, and wall time would also count
/// other jobs' turns on the core), and their ratio. Skipped with a message when DPMFoam
/// is absent, and in the 2-thread pass (DPMFoam runs serially here).
fn dpmfoam_bench(quick: bool) -> BenchResult {
    let Some(exe) = dpmfoam::find() else {
        eprintln!(
            "    skip: no `DPMFoam` binary (install the Debian package openfoam, or set DPMFOAM)"
        );
        return Ok(Vec::new());
    };
    if rayon::current_num_threads() != 1 {
        eprintln!("    DPMFoam runs serially: measured in the 1-thread pass only");
        return Ok(Vec::new());
    }
    let mut world = bed_world(1e7, 200)?;
    // DPMFoam takes about 2 CPU s a step here: at most 20 timed steps keep its run
    // under a minute.
    let steps = timed_steps(quick).min(20);
    let foam = dpmfoam::run(
        &exe,
        &dpmfoam::SpoutBed {
            world: &world,
            extent: EXTENT,
            cells: CELLS,
            density: AIR.density,
            viscosity: AIR.viscosity,
            inlet_speed: INLET_SPEED,
            gravity: GRAVITY,
            dt: DT,
            warm_steps: WARM_STEPS,
            steps,
        },
    )?;
    let ours = run_spout_bed(&mut world, steps)?;
    let ours_seconds = ours.cpu.unwrap_or_else(|| ours.total());
    let foam_speed = foam.particle_steps / foam.seconds;
    let ours_speed = ours.particle_steps() / ours_seconds;
    eprintln!(
        "    {steps} fluid steps of {DT:e} s: DPMFoam {} parcels, move-collide sub-cycles {:?}, {:.2} CPU s; sluice {} beads, {} DEM sub-steps, {:.2} CPU s ({:.2} s wall)",
        foam.parcels,
        foam.subcycles,
        foam.seconds,
        ours.beads,
        ours.dem_steps,
        ours_seconds,
        ours.total()
    );
    let size = ours.beads as f64;
    let fig = |name: &str, value: f64, unit: &'static str| Figure {
        name: name.into(),
        size,
        value,
        unit,
    };
    Ok(vec![
        fig(
            "dpmfoam coupled spout-bed",
            foam_speed,
            "particle-steps/s per core",
        ),
        fig(
            "sluice coupled spout-bed (same beads)",
            ours_speed,
            "particle-steps/s per core",
        ),
        fig(
            "sluice/dpmfoam coupled particle-steps per core",
            ours_speed / foam_speed,
            "ratio",
        ),
        fig(
            "dpmfoam/sluice CPU time of the same fluid steps",
            foam.seconds / ours_seconds,
            "ratio",
        ),
        fig(
            "dpmfoam/sluice DEM steps per fluid step",
            foam.subcycles.iter().sum::<usize>() as f64 / ours.dem_steps as f64,
            "ratio",
        ),
    ])
}

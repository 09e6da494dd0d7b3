//! The gas–liquid–solid dam break of Sun & Sakai (2015, Chem. Eng. Sci. 134:531), case 4
//! of Li & Li (2017, Particuology): water 0.1 m high and 3,883 settled glass beads of
//! 2.7 mm in a 0.05 m reservoir at the end of a 0.2 × 0.1 × 0.3 m tank, released at t = 0.
//!
//! ```text
//! cargo run --release --example dam_break_particles            # 10 mm cells, E = 1e8 Pa, 0.3 s
//! cargo run --release --example dam_break_particles -- --paper # 5 mm, E = 6e10 Pa, 0.5 s
//! ```
//!
//! The set-up is read from `examples/dam-break-particles.ron` (the paper's: 5 mm cells,
//! E = 6·10¹⁰ Pa); by default the grid is coarsened to 10 mm and the glass softened to
//! 1·10⁸ Pa, which lets the DEM step about 5 times longer (the Hertz contact time goes
//! as E^−0.4) and runs in a few minutes on two cores; `--paper` keeps the scene as it is
//! (about half an hour on two cores). The program wires the crates itself — the scene
//! (`sluice::io`), the VOF model (`sluice::vof`), the DEM world (`sluice::dem`) and the
//! unresolved coupling (`sluice::coupling`) stepped by `step_two_phase` — and writes
//! `fronts.csv` in the scene's output directory: the water front Z = x/a and the water
//! height H = h/(2a) at the back wall against T = t√(2g/a) and τ = t√(g/a) (Martin &
//! Moyce's units, a = 0.05 m the reservoir's length), the largest bead x and the liquid
//! volume's drift.

use sluice::coupling::drag::DuPlessisMasliyah;
use sluice::coupling::void_fraction::VoidFractionMethod;
use sluice::coupling::{
    Coupler, CouplingParams, Direction, DragTreatment, FluidView, Forces, UnresolvedCoupler,
    step_two_phase,
};
use sluice::dem::{
    ContactLaw, MaterialTable, ParticleSpec, TimeStepPolicy, Vec3, Wall, World, WorldParams,
};
use sluice::io::scene::{Curvature, ParticleSet, read_packed_bed};
use sluice::mesh::{PatchKind, Side};
use sluice::vof::{
    AlgebraicParams, CurvatureMethod, FlowParams, Fluid, Mixture, SurfaceTension, TimeStepControl,
    TwoPhaseModel,
};
use std::error::Error;
use std::fmt::Write as _;

/// The reservoir's length a (m): the water column is 2a high.
const A: f64 = 0.05;
/// The default (quick) set-up: cells (m), Young's modulus (Pa), end time (s).
const QUICK: (f64, f64, f64) = (0.01, 1e8, 0.3);
/// Rows of `fronts.csv` every this many seconds.
const EVERY: f64 = 0.005;

fn main() -> Result<(), Box<dyn Error>> {
    let paper = std::env::args().skip(1).any(|a| a == "--paper");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/dam-break-particles.ron"
    );
    let mut scene = sluice::io::load_scene(path)?;
    if !paper {
        let (cell, youngs, end) = QUICK;
        scene.domain.cells = scene.domain.size.map(|l| (l / cell).round() as usize);
        scene.materials[0].youngs_modulus = youngs;
        scene.end_time = end;
    }
    let grid = scene.grid()?;
    let n = scene.domain.cells;
    let h = grid.spacing()[0];
    let fluid = |f: &Option<sluice::io::scene::Fluid>| {
        f.as_ref().map(|f| Fluid {
            density: f.density,
            viscosity: f.viscosity,
        })
    };
    let mixture = Mixture {
        liquid: fluid(&scene.fluids.liquid).ok_or("the scene has no liquid")?,
        gas: fluid(&scene.fluids.gas).ok_or("the scene has no gas")?,
    };
    let params = FlowParams {
        gravity: scene.numerics.gravity,
        cfl: scene.numerics.cfl,
        ..FlowParams::default()
    };
    let gamma = sluice::initial_liquid_fraction(&grid, &scene.liquid_regions);
    let mut vof = TwoPhaseModel::algebraic(
        &grid,
        scene.boundaries(&grid)?,
        mixture,
        params,
        AlgebraicParams::default(),
        &gamma,
    )?;
    let csf = SurfaceTension::csf(scene.fluids.surface_tension);
    vof.set_surface_tension(match scene.numerics.curvature {
        Curvature::Csf => csf,
        Curvature::HeightFunction => SurfaceTension {
            curvature: CurvatureMethod::HeightFunction,
            ..csf
        },
    })?;

    let mut world = bead_world(&scene)?;
    let view = FluidView {
        flow: vof.flow(),
        liquid_fraction: Some(vof.liquid_fraction()),
    };
    // The paper's coupling: Du Plessis–Masliyah drag, pressure gradient (model A) and
    // added mass (C_a = ½), two-way, with the void fraction by exact sphere–cell overlap.
    let mut coupler = UnresolvedCoupler::new(
        CouplingParams {
            drag: Box::new(DuPlessisMasliyah),
            void_fraction: VoidFractionMethod::ExactOverlap,
            min_void_fraction: scene.coupling.min_void_fraction,
            forces: Forces::default(),
            direction: Direction::TwoWay,
            wet_collisions: None,
            drag_treatment: DragTreatment::SemiImplicit,
        },
        view,
    )?;
    coupler.to_fluid(&world, view, scene.numerics.max_dt)?;
    vof.set_void_fraction(coupler.void_fraction().ok_or("two-way coupling keeps ε")?)?;
    let v0 = vof.liquid_volume();

    let g = scene.numerics.gravity[2].abs();
    let mut csv = String::from("t_s,T,Z,tau,H,particle_front_x_m,liquid_volume_drift\n");
    let mut row = |vof: &TwoPhaseModel, world: &World| {
        let gm = vof.liquid_fraction();
        // The y-mean γ of a cell column: the tank's width is resolved, the front is not
        // quite straight across it.
        let mean = |i: usize, k: usize| {
            (0..n[1])
                .map(|j| gm.get(i as isize, j as isize, k as isize))
                .sum::<f64>()
                / n[1] as f64
        };
        // Front: the far face of the last floor cell that is more than half water.
        let front = (0..n[0])
            .filter(|&i| mean(i, 0) > 0.5)
            .map(|i| (i + 1) as f64 * h)
            .fold(0.0, f64::max);
        let height: f64 = (0..n[2]).map(|k| mean(0, k) * h).sum();
        let beads = world.particles().positions();
        let x_max = beads.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
        let t = vof.time();
        let _ = writeln!(
            csv,
            "{t:.4},{:.4},{:.4},{:.4},{:.4},{x_max:.5},{:.3e}",
            t * (2.0 * g / A).sqrt(),
            front / A,
            t * (g / A).sqrt(),
            height / (2.0 * A),
            (vof.liquid_volume() - v0) / v0
        );
    };
    row(&vof, &world);

    let start = std::time::Instant::now();
    let mut control = TimeStepControl::new(scene.numerics.max_dt, 1.2);
    let mut next_row = EVERY;
    while vof.time() < scene.end_time - 1e-9 {
        let mut limits = vof.max_dt().all().to_vec();
        limits.push(coupler.max_dt());
        let dt = control.next(&limits).min(next_row - vof.time());
        step_two_phase(&mut coupler, &mut vof, &mut world, dt)?;
        if vof.time() >= next_row - 1e-9 {
            row(&vof, &world);
            next_row += EVERY;
            eprint!("\rt = {:.3} s of {} s", vof.time(), scene.end_time);
        }
    }
    let out = scene.resolve_path(&scene.output.directory);
    std::fs::create_dir_all(&out)?;
    let file = out.canonicalize()?.join("fronts.csv");
    std::fs::write(&file, csv)?;
    eprintln!(
        "\n{} fluid steps, {} DEM steps, {:.0} s: {}",
        vof.flow().steps(),
        world.steps(),
        start.elapsed().as_secs_f64(),
        file.display()
    );
    Ok(())
}

/// The scene's beads as a DEM world: Hertz–Mindlin contacts, the scene's first material
/// for the beads and for a plane wall on every side of the tank that is a wall for the
/// fluid (the top is the outlet), the packed bed of its first particle set, and the
/// largest impact speed of the Hertz contact-time bound set to the free fall across the
/// tank's height, as the `sluice` program does.
fn bead_world(scene: &sluice::io::Scene) -> Result<World, Box<dyn Error>> {
    let glass = sluice::material(&scene.materials[0]);
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![glass], law.damping)?;
    let gravity = Vec3::from(scene.numerics.gravity);
    let params = WorldParams {
        gravity,
        time_step: TimeStepPolicy {
            max_impact_speed: (2.0 * gravity.norm() * scene.domain.size[2]).sqrt(),
            ..TimeStepPolicy::default()
        },
        ..WorldParams::default()
    };
    let mut world = World::new(table, law, params)?;
    let grid = scene.grid()?;
    let boundaries = scene.boundaries(&grid)?;
    let (lo, hi) = (Vec3::from(grid.origin()), Vec3::from(grid.max_corner()));
    for side in Side::ALL {
        if matches!(boundaries.default_kind(side), PatchKind::NoSlipWall) {
            let axis = side.axis().index();
            let mut normal = Vec3::zeros();
            normal[axis] = if side.is_max() { -1.0 } else { 1.0 };
            let point = if side.is_max() { hi } else { lo };
            world.add_wall(Wall::plane(point, normal, 0)?)?;
        }
    }
    let Some(ParticleSet::Packed {
        file,
        expected_count,
        ..
    }) = scene.particles.first()
    else {
        return Err("the scene's first particle set is not a packed bed".into());
    };
    let bed = read_packed_bed(scene.resolve_path(file))?;
    if let Some(count) = expected_count
        && bed.len() != *count
    {
        return Err(format!("{file}: {} beads; the scene expects {count}", bed.len()).into());
    }
    for p in bed {
        world.add_particle(ParticleSpec::at_rest(
            Vec3::from(p.position),
            0.5 * p.diameter,
            0,
        ))?;
    }
    Ok(world)
}

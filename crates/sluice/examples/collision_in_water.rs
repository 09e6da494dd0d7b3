//! Two 2 mm glass beads colliding in water, case 3 of Li & Li (2017, Particuology) after
//! Zhang, Fan, Zhu, Pfeffer & Qi (1999, Powder Technol. 106:98): a 0.1 m box of water
//! filled to 0.085 m under air; bead A rests on the floor at (x, z) = (5, 1) mm, bead B
//! is released at rest at (4, 9) mm and falls onto it off-centre, both in the plane
//! y = 0.05 m.
//!
//! ```text
//! cargo run --release --example collision_in_water            # E = 1e8 Pa, 0.1 s simulated
//! cargo run --release --example collision_in_water -- --paper # E = 6e10 Pa, as the scene
//! ```
//!
//! The set-up is read from `examples/oblique-collision.ron` (the paper's 5 mm grid and
//! glass of E = 6·10¹⁰ Pa); by default the glass is softened to 1·10⁸ Pa, which makes a
//! Hertz contact 13 times longer (its duration goes as E^(−2/5)), still some 0.1 ms
//! against the bead's drag relaxation time of 0.05 s, and leaves the dashpot's
//! restitution, which depends on the damping coefficient alone, as it is. Either runs in
//! 20–40 s on two cores (two beads cost the DEM little even at 450,000 steps). The program
//! wires the crates itself — the scene (`sluice::io`), the VOF model (`sluice::vof`),
//! the DEM world (`sluice::dem`) and the unresolved coupling (`sluice::coupling`,
//! the scene's drag law, −V_p∇p and added mass C_a = ½, Li & Li 2017 eq. (9)–(15))
//! stepped by `step_two_phase` — and writes `trajectories.csv` in the scene's output
//! directory: both bead centres (x, z) and B's velocity every fluid step, the surface gap
//! between them and the liquid volume's drift. `cargo xtask validate --case
//! 'cases/collision-in-water'` checks the same case's figures.

use sluice::coupling::void_fraction::VoidFractionMethod;
use sluice::coupling::{
    Coupler, CouplingParams, Direction, DragTreatment, FluidView, Forces, UnresolvedCoupler,
    step_two_phase,
};
use sluice::dem::{
    ContactLaw, MaterialTable, ParticleSpec, Vec3, Wall, WetCollisions, World, WorldParams,
};
use sluice::io::scene::{InterfaceScheme, ParticleSet};
use sluice::vof::{
    AlgebraicParams, FlowParams, Fluid, GeometricParams, Mixture, SurfaceTension, TwoPhaseModel,
};
use std::error::Error;
use std::fmt::Write as _;

/// Young's modulus of the softened glass of the default run (Pa).
const SOFT: f64 = 1e8;

fn main() -> Result<(), Box<dyn Error>> {
    let paper = std::env::args().skip(1).any(|a| a == "--paper");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/oblique-collision.ron"
    );
    let mut scene = sluice::io::load_scene(path)?;
    if let Some((key, message)) = scene.check().into_iter().next() {
        return Err(format!("{path}: {key}: {message}").into());
    }
    unbuilt(&scene).map_err(|e| format!("{path}: {e}"))?;
    if !paper {
        scene.materials[0].youngs_modulus = SOFT;
    }

    // The fluid: water under air, the scene's interface scheme and surface tension.
    let grid = scene.grid()?;
    let phase = |f: &Option<sluice::io::scene::Fluid>, name: &str| {
        f.as_ref()
            .map(|f| Fluid {
                density: f.density,
                viscosity: f.viscosity,
            })
            .ok_or(format!("the scene has no {name}"))
    };
    let mixture = Mixture {
        liquid: phase(&scene.fluids.liquid, "liquid")?,
        gas: phase(&scene.fluids.gas, "gas")?,
    };
    let params = FlowParams {
        gravity: scene.numerics.gravity,
        cfl: scene.numerics.cfl,
        ..FlowParams::default()
    };
    let gamma = sluice::initial_liquid_fraction(&grid, &scene.liquid_regions);
    let boundaries = scene.boundaries(&grid)?;
    let mut vof = match scene.numerics.interface {
        InterfaceScheme::Algebraic { c_gamma } => {
            let interface = AlgebraicParams {
                c_gamma,
                ..AlgebraicParams::default()
            };
            TwoPhaseModel::algebraic(&grid, boundaries, mixture, params, interface, &gamma)?
        }
        InterfaceScheme::Geometric => {
            let interface = GeometricParams::default();
            TwoPhaseModel::geometric(&grid, boundaries, mixture, params, interface, &gamma)?
        }
    };
    vof.set_surface_tension(SurfaceTension::csf(scene.fluids.surface_tension))?;

    // The beads: the scene's glass, Hertz–Mindlin contacts, a glass wall on each face of
    // the box, the two listed beads (A first).
    let glass = sluice::material(&scene.materials[0]);
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![glass], law.damping)?;
    let world_params = WorldParams {
        gravity: Vec3::from(scene.numerics.gravity),
        ..WorldParams::default()
    };
    let mut world = World::new(table, law, world_params)?;
    let (lo, hi) = (Vec3::from(grid.origin()), Vec3::from(grid.max_corner()));
    for wall in Wall::box_inside(lo, hi, 0)? {
        world.add_wall(wall)?;
    }
    let Some(ParticleSet::List { particles, .. }) = scene.particles.first() else {
        return Err("the scene's first particle set is not the list of the two beads".into());
    };
    if particles.len() != 2 {
        return Err(format!("the scene lists {} beads; expected 2", particles.len()).into());
    }
    let mut ids = Vec::new();
    for p in particles {
        let spec = ParticleSpec {
            velocity: Vec3::from(p.velocity),
            ..ParticleSpec::at_rest(Vec3::from(p.position), 0.5 * p.diameter, 0)
        };
        ids.push(world.add_particle(spec)?);
    }

    // The coupling of the scene's drag law, with the paper's forces (−V_p∇p, model A,
    // and the added mass) and, if the scene asks, the wet restitution of Legendre et
    // al. (2006).
    let view = FluidView {
        flow: vof.flow(),
        liquid_fraction: Some(vof.liquid_fraction()),
    };
    let mut coupler = UnresolvedCoupler::new(
        CouplingParams {
            drag: sluice::drag_law(scene.coupling.drag),
            void_fraction: VoidFractionMethod::ExactOverlap,
            min_void_fraction: scene.coupling.min_void_fraction,
            forces: Forces::default(),
            direction: Direction::TwoWay,
            wet_collisions: scene
                .coupling
                .wet_collisions
                .then(WetCollisions::legendre_2006),
            drag_treatment: DragTreatment::SemiImplicit,
        },
        view,
    )?;
    coupler.to_fluid(&world, view, scene.numerics.max_dt)?;
    vof.set_void_fraction(coupler.void_fraction().ok_or("two-way coupling keeps ε")?)?;
    let v0 = vof.liquid_volume();

    let mut csv =
        String::from("t_s,xa_m,za_m,xb_m,zb_m,vxb_m_s,vzb_m_s,gap_m,liquid_volume_drift\n");
    let mut first_contact = None;
    let start = std::time::Instant::now();
    while vof.time() < scene.end_time - 1e-12 {
        let dt = scene
            .numerics
            .max_dt
            .min(vof.max_dt().min())
            .min(coupler.max_dt().dt)
            .min(scene.end_time - vof.time());
        step_two_phase(&mut coupler, &mut vof, &mut world, dt)?;
        // The DEM re-sorts its storage as the beads move: they are found by id.
        let p = world.particles();
        let [ia, ib] = [ids[0], ids[1]].map(|id| p.index_of(id));
        let (Some(ia), Some(ib)) = (ia, ib) else {
            return Err(format!("t = {} s: a bead left the box", vof.time()).into());
        };
        let (a, b, vb) = (p.positions()[ia], p.positions()[ib], p.velocities()[ib]);
        let gap = (b - a).norm() - p.radii()[ia] - p.radii()[ib];
        let t = vof.time();
        if gap <= 0.0 && first_contact.is_none() {
            first_contact = Some((t, b));
        }
        let drift = (vof.liquid_volume() - v0) / v0;
        let _ = writeln!(
            csv,
            "{t:.6},{:.7},{:.7},{:.7},{:.7},{:.5},{:.5},{gap:.4e},{drift:.3e}",
            a.x, a.z, b.x, b.z, vb.x, vb.z
        );
    }
    let out = scene.resolve_path(&scene.output.directory);
    std::fs::create_dir_all(&out)?;
    let file = out.join("trajectories.csv");
    std::fs::write(&file, csv)?;
    match first_contact {
        Some((t, b)) => eprintln!(
            "first contact at t = {t:.4} s, B at (x, z) = ({:.3}, {:.3}) mm",
            b.x * 1e3,
            b.z * 1e3
        ),
        None => eprintln!("the beads did not touch by t = {} s", scene.end_time),
    }
    eprintln!(
        "{} fluid steps, {} DEM steps, {:.0} s: {}",
        vof.flow().steps(),
        world.steps(),
        start.elapsed().as_secs_f64(),
        file.display()
    );
    Ok(())
}

/// Refuses, naming the key, a scene choice this program does not build: it wires the
/// paper's coupling (exact-overlap void fraction, two-way, model A, −V_p∇p and the
/// added mass on, no capillary force), CSF surface tension and the DEM's own stable
/// step; the `sluice` program builds the others.
fn unbuilt(scene: &sluice::io::Scene) -> Result<(), String> {
    use sluice::io::scene::VoidFractionMethod as V;
    use sluice::io::scene::{Curvature, DemStep, Direction, Formulation, Switch};
    let c = &scene.coupling;
    let n = &scene.numerics;
    let refused = [
        (
            "coupling.void_fraction",
            !matches!(c.void_fraction, V::ExactOverlap),
            format!("{:?}", c.void_fraction),
            "ExactOverlap",
        ),
        (
            "coupling.direction",
            c.direction != Direction::TwoWay,
            format!("{:?}", c.direction),
            "TwoWay",
        ),
        (
            "coupling.formulation",
            c.formulation != Formulation::A,
            format!("{:?}", c.formulation),
            "A",
        ),
        (
            "coupling.added_mass",
            c.added_mass == Switch::Off,
            format!("{:?}", c.added_mass),
            "Auto or On",
        ),
        (
            "coupling.pressure_gradient",
            c.pressure_gradient == Switch::Off,
            format!("{:?}", c.pressure_gradient),
            "Auto or On",
        ),
        (
            "coupling.capillary",
            c.capillary.is_some(),
            format!("{:?}", c.capillary),
            "none",
        ),
        (
            "numerics.curvature",
            n.curvature != Curvature::Csf,
            format!("{:?}", n.curvature),
            "Csf",
        ),
        (
            "numerics.dem_dt",
            n.dem_dt != DemStep::Auto,
            format!("{:?}", n.dem_dt),
            "Auto",
        ),
    ];
    match refused.into_iter().find(|r| r.1) {
        Some((key, _, value, expected)) => Err(format!(
            "{key} = {value}: this example builds only {expected}; run the scene with `sluice run`"
        )),
        None => Ok(()),
    }
}

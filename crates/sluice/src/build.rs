//! Building the components of a run from a scene: today the DEM world (materials,
//! walls from the domain's sides, particles from the scene's sets).

use crate::RunError;
use crate::dem_messages::{SetStarts, auto_step_problem, describe, wall_sides};
use sluice_dem::insert::{Placed, Region, SizeDistribution, Target, insert_random};
use sluice_dem::{
    ContactLaw, Material, MaterialTable, ParticleSpec, SubCycling, TimeStepPolicy, Vec3, Wall,
    World, WorldParams,
};
use sluice_io::Scene;
use sluice_io::scene::{Amount, AxisName, DemStep, Diameter, ParticleSet, read_packed_bed};
use sluice_mesh::{PatchKind, Side};

/// Draws per particle that random insertion may spend before it gives up.
const INSERT_ATTEMPTS_PER_PARTICLE: usize = 2_000;

/// The DEM material of a scene material: the same properties, one to one.
pub fn material(m: &sluice_io::scene::Material) -> Material {
    Material {
        youngs_modulus: m.youngs_modulus,
        poisson_ratio: m.poisson_ratio,
        density: m.density,
        restitution: m.restitution,
        sliding_friction: m.sliding_friction,
        rolling_friction: m.rolling_friction,
    }
}

/// The DEM world of a scene: Hertz–Mindlin contacts (with rolling resistance where a
/// material has rolling friction), the scene's materials, a plane wall on every side
/// of the domain that is a wall for the fluid (its material is the first material of
/// the scene: scenes do not yet name wall materials), and the particles of every set.
///
/// For a world of one's own, [`material`] and [`drag_law`] turn the scene's materials and
/// drag law into the crates' types.
pub fn dem_world(scene: &Scene) -> Result<World, RunError> {
    dem_world_and_sets(scene, "scene").map(|(w, _)| w)
}

/// [`dem_world`] with the first particle id of each set, for messages in the scene's
/// terms.
pub(crate) fn dem_world_and_sets(
    scene: &Scene,
    origin: &str,
) -> Result<(World, SetStarts), RunError> {
    // Rolling resistance (constant directional torque, Ai et al. 2011) when a material
    // asks for it; without it the contact kernel skips the rolling terms.
    let rolling = if scene.materials.iter().any(|m| m.rolling_friction > 0.0) {
        sluice_dem::RollingModel::ConstantTorque
    } else {
        sluice_dem::RollingModel::None
    };
    let law = ContactLaw {
        rolling,
        ..ContactLaw::hertz_mindlin()
    };
    let materials: Vec<Material> = scene.materials.iter().map(material).collect();
    let table =
        MaterialTable::new(materials, law.damping).map_err(|e| RunError::dem("materials", e))?;
    let grid = scene.grid()?;
    let boundaries = scene.boundaries(&grid)?;
    let policy = TimeStepPolicy {
        max_impact_speed: impact_speed(scene, &grid, &boundaries),
        ..TimeStepPolicy::default()
    };
    let params = WorldParams {
        gravity: Vec3::from(scene.numerics.gravity),
        time_step: policy,
        ..WorldParams::default()
    };
    let mut world = World::new(table, law, params).map_err(|e| RunError::dem("numerics", e))?;

    let lo = Vec3::from(grid.origin());
    let hi = Vec3::from(grid.max_corner());
    for side in Side::ALL {
        let kind = boundaries.default_kind(side);
        match kind {
            PatchKind::NoSlipWall | PatchKind::FreeSlipWall => {
                let a = side.axis().index();
                let mut point = lo;
                let mut normal = Vec3::zeros();
                if side.is_max() {
                    point[a] = hi[a];
                    normal[a] = -1.0;
                } else {
                    normal[a] = 1.0;
                }
                let wall =
                    Wall::plane(point, normal, 0).map_err(|e| RunError::dem("boundaries", e))?;
                world
                    .add_wall(wall)
                    .map_err(|e| RunError::dem("boundaries", e))?;
            }
            PatchKind::Periodic => {
                return Err(RunError::Unsupported(format!(
                    "boundaries: side {} is periodic; periodic DEM boundaries are not implemented yet",
                    side.name()
                )));
            }
            // Open sides: particles may leave through them, which stops the run.
            PatchKind::VelocityInlet { .. } | PatchKind::PressureOutlet { .. } => {}
        }
    }

    let mut placed_so_far: Vec<Placed> = Vec::new();
    let mut starts = SetStarts::default();
    for (n, set) in scene.particles.iter().enumerate() {
        let key = format!("particles[{n}]");
        let material = scene
            .materials
            .iter()
            .position(|m| m.name == set.material())
            .ok_or_else(|| {
                let names: Vec<String> = scene
                    .materials
                    .iter()
                    .map(|m| format!("'{}'", m.name))
                    .collect();
                RunError::scene_key(
                    origin,
                    &format!("{key}.material"),
                    format!(
                        "unknown material '{}'; expected one of the names in materials: {}",
                        set.material(),
                        if names.is_empty() {
                            "(none)".to_string()
                        } else {
                            names.join(", ")
                        }
                    ),
                )
            })?;
        let specs: Vec<ParticleSpec> = match set {
            ParticleSet::Insert {
                amount,
                diameter,
                region,
                velocity,
                seed,
                ..
            } => {
                let sizes = match diameter {
                    Diameter::Fixed(d) => SizeDistribution::Constant(*d),
                    Diameter::Uniform { min, max } => SizeDistribution::Uniform {
                        min: *min,
                        max: *max,
                    },
                    Diameter::Normal { mean, std, clip } => {
                        let (min, max) = clip.unwrap_or((0.01 * mean, mean + 10.0 * std));
                        SizeDistribution::Normal {
                            mean: *mean,
                            std_dev: *std,
                            min,
                            max,
                        }
                    }
                    Diameter::Table(t) => SizeDistribution::Table(t.clone()),
                };
                let region = match region {
                    sluice_io::scene::Region::Box { min, max } => Region::Box {
                        min: Vec3::from(*min),
                        max: Vec3::from(*max),
                    },
                    sluice_io::scene::Region::Cylinder {
                        base,
                        axis,
                        radius,
                        length,
                    } => {
                        if *axis != AxisName::Z {
                            return Err(RunError::Unsupported(format!(
                                "{key}.region.axis: insertion cylinders must be vertical (Z) for now; got {axis:?}"
                            )));
                        }
                        Region::Cylinder {
                            base: Vec3::from(*base),
                            radius: *radius,
                            height: *length,
                        }
                    }
                };
                let (target, count_hint) = match amount {
                    Amount::Count(c) => (Target::Count(*c), *c),
                    Amount::VolumeFraction(f) => (Target::VolumeFraction(*f), set.count_estimate()),
                };
                let placed = insert_random(
                    &region,
                    &sizes,
                    target,
                    &placed_so_far,
                    *seed,
                    INSERT_ATTEMPTS_PER_PARTICLE * count_hint.max(1),
                )
                .map_err(|e| RunError::dem(&key, e))?;
                placed_so_far.extend_from_slice(&placed);
                placed
                    .into_iter()
                    .map(|(c, r)| ParticleSpec {
                        velocity: Vec3::from(*velocity),
                        ..ParticleSpec::at_rest(c, r, material)
                    })
                    .collect()
            }
            ParticleSet::Packed { file, velocity, .. } => {
                let path = scene.resolve_path(file);
                let bed = read_packed_bed(&path).map_err(|e| {
                    RunError::scene_key(
                        origin,
                        &format!("{key}.file"),
                        format!("{}: {e}", path.display()),
                    )
                })?;
                bed.into_iter()
                    .map(|p| ParticleSpec {
                        velocity: Vec3::from(*velocity),
                        ..ParticleSpec::at_rest(Vec3::from(p.position), 0.5 * p.diameter, material)
                    })
                    .collect()
            }
            ParticleSet::List { particles, .. } => particles
                .iter()
                .map(|p| ParticleSpec {
                    velocity: Vec3::from(p.velocity),
                    ..ParticleSpec::at_rest(Vec3::from(p.position), 0.5 * p.diameter, material)
                })
                .collect(),
        };
        starts.0.push(world.particles().len() as u64);
        for s in specs {
            world.add_particle(s).map_err(|e| {
                RunError::scene_key(origin, &key, describe(&e, &wall_sides(scene), &starts))
            })?;
        }
    }

    let limits = world.step_limits();
    match scene.numerics.dem_dt {
        DemStep::Auto => world
            .set_time_step(limits.stable, SubCycling::Refuse)
            .map_err(|e| {
                let (key, message) = auto_step_problem(scene, &world, &e);
                RunError::scene_key(origin, &key, message)
            })?,
        DemStep::Fixed(dt) => world
            .set_time_step(dt, SubCycling::Refuse)
            .map_err(|e| RunError::dem("numerics.dem_dt", e))?,
    };
    Ok((world, starts))
}

/// The largest impact speed a scene can produce (m/s), for the DEM's Hertz contact-time
/// bound (a contact at a higher speed than the bound is shorter than the step assumes):
/// the largest of the policy's default (1 m/s), the free fall across the domain
/// √(2|g|L), every inlet's largest speed (a jet drives beads into each other at its
/// speed) and every listed or inserted particle's initial speed.
pub fn impact_speed(
    scene: &Scene,
    grid: &sluice_mesh::Grid,
    boundaries: &sluice_mesh::Boundaries,
) -> f64 {
    let default = TimeStepPolicy::default().max_impact_speed;
    let g = scene.numerics.gravity;
    let g = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    let size = grid.max_corner();
    let lo = grid.origin();
    let span = (0..3).map(|a| size[a] - lo[a]).fold(0.0, f64::max);
    let fall = (2.0 * g * span).sqrt();
    let inlets = fastest_inlet(boundaries);
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let particles = scene
        .particles
        .iter()
        .map(|set| match set {
            ParticleSet::Insert { velocity, .. } | ParticleSet::Packed { velocity, .. } => {
                norm(velocity)
            }
            ParticleSet::List { particles, .. } => particles
                .iter()
                .map(|p| norm(&p.velocity))
                .fold(0.0, f64::max),
        })
        .fold(0.0, f64::max);
    default.max(fall).max(inlets).max(particles)
}

/// The largest speed of any velocity inlet at any time (m/s), 0 without inlets.
pub fn fastest_inlet(boundaries: &sluice_mesh::Boundaries) -> f64 {
    Side::ALL
        .iter()
        .map(|&s| boundaries.default_kind(s))
        .chain(boundaries.patches().iter().map(|p| &p.kind))
        .filter_map(|k| match k {
            PatchKind::VelocityInlet { speed, .. } => Some(speed.max_abs()),
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// The fluid formulation of a scene: the coupling's choice when it has particles and a
/// fluid (the same equation either way without particles).
pub fn formulation(scene: &Scene) -> sluice_vof::Formulation {
    match scene.coupling.formulation {
        sluice_io::scene::Formulation::A => sluice_vof::Formulation::A,
        sluice_io::scene::Formulation::B => sluice_vof::Formulation::B,
    }
}

/// The drag law a scene names.
pub fn drag_law(law: sluice_io::scene::DragLaw) -> Box<dyn sluice_coupling::drag::DragLaw> {
    use sluice_coupling::drag as d;
    use sluice_io::scene::DragLaw as S;
    match law {
        S::DuPlessisMasliyah => Box::new(d::DuPlessisMasliyah),
        S::SchillerNaumann => Box::new(d::SchillerNaumann),
        S::WenYu => Box::new(d::WenYu),
        S::GidaspowErgunWenYu => Box::new(d::GidaspowErgunWenYu),
        S::DiFelice => Box::new(d::DiFelice),
        S::Beetstra => Box::new(d::Beetstra),
        S::DuPlessisMasliyahWenYu => Box::new(d::DuPlessisMasliyahWenYu),
    }
}

/// The coupler of a scene with a fluid and particles: the unresolved CFD–DEM coupling
/// with the scene's drag law, void-fraction kernel and the forces
/// [`crate::coupling_forces`] switches on. Errors name the `coupling` key, or the
/// particle that starts outside the fluid domain.
pub fn coupler(
    scene: &Scene,
    origin: &str,
    fluid: &crate::FluidPart,
    world: &World,
) -> Result<Box<dyn sluice_coupling::Coupler>, RunError> {
    use sluice_coupling::void_fraction::VoidFractionMethod as K;
    use sluice_coupling::{CouplingParams, Direction, FluidView, Forces, UnresolvedCoupler};
    use sluice_io::scene::VoidFractionMethod as V;
    let grid = fluid.grid();
    let (lo, hi) = (grid.origin(), grid.max_corner());
    let p = world.particles();
    if let Some(n) = p
        .positions()
        .iter()
        .position(|x| (0..3).any(|a| x[a] < lo[a] || x[a] > hi[a]))
    {
        let x = p.positions()[n];
        return Err(RunError::scene_key(
            origin,
            "particles",
            format!(
                "particle {} starts at ({:.6}, {:.6}, {:.6}) m, outside the fluid domain {lo:?}..{hi:?} m; expected particles inside domain",
                p.ids()[n],
                x.x,
                x.y,
                x.z
            ),
        ));
    }
    let c = &scene.coupling;
    let on = |name: &str| {
        crate::coupling_forces(scene)
            .iter()
            .any(|f| f.name == name && f.on)
    };
    let params = CouplingParams {
        drag: drag_law(c.drag),
        void_fraction: match c.void_fraction {
            V::ExactOverlap => K::ExactOverlap,
            V::Centroid => K::Centroid,
            V::Smoothed { bandwidth } => K::Smoothed { bandwidth },
        },
        min_void_fraction: c.min_void_fraction,
        forces: Forces {
            pressure_gradient: on("pressure gradient") || on("buoyancy"),
            added_mass: on("added mass").then_some(0.5),
            capillary: c.capillary,
            lift: on("lift"),
        },
        direction: match c.direction {
            sluice_io::scene::Direction::TwoWay => Direction::TwoWay,
            sluice_io::scene::Direction::OneWay => Direction::OneWay,
        },
        wet_collisions: on("wet collisions").then(sluice_dem::WetCollisions::legendre_2006),
        drag_treatment: match c.drag_treatment {
            sluice_io::scene::DragTreatment::SemiImplicit => {
                sluice_coupling::DragTreatment::SemiImplicit
            }
            sluice_io::scene::DragTreatment::Explicit => sluice_coupling::DragTreatment::Explicit,
        },
    };
    let model = fluid.model();
    let view = FluidView {
        flow: model.flow(),
        liquid_fraction: model.two_phase().map(|m| m.liquid_fraction()),
    };
    let coupler = UnresolvedCoupler::new(params, view)
        .and_then(|c| c.with_floor_tolerance(scene.coupling.max_floor_moved_fraction))
        .map_err(|e| RunError::scene_key(origin, "coupling", e.to_string()))?;
    Ok(Box::new(coupler))
}

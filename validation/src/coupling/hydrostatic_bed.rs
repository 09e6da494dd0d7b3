//! A settled bed under water and air at rest, two-way, with both interface schemes: bead
//! and fluid speeds and the hydrostatic pressure.

use super::*;

/// The beads of the bed cases: 2 mm glass-like spheres of density `rho_p`, softened to
/// E = 1e7 Pa, e = 0.5, μ = 0.3, in a box of walls `w` × `w` × `height`.
pub(super) fn bed_world(rho_p: f64, gravity: f64, w: f64, height: f64) -> Result<World, String> {
    let m = Material {
        youngs_modulus: 1e7,
        density: rho_p,
        restitution: 0.5,
        sliding_friction: 0.3,
        ..Material::glass()
    };
    let mut world = bead_world(m, Vec3::new(0.0, 0.0, gravity))?;
    for wall in
        sluice_dem::Wall::box_inside(Vec3::zeros(), Vec3::new(w, w, height), 0).map_err(e)?
    {
        world.add_wall(wall).map_err(e)?;
    }
    Ok(world)
}

/// A bed of `n` beads of [`bed_world`] (walls `w` × `w` × `height`) poured and settled
/// dry under full gravity with the buoyancy `ρ_w V_p g` of water at rest held on each bead
/// as an external force: at rest it carries exactly the forces the coupled run gives it
/// (model A's `−V_p∇p` with `∇p = ρ_w g`), and the world keeps its contacts' tangential
/// springs. A bed rebuilt from its positions alone loses them and slumps when the coupled
/// run starts, and the slump sets the water sloshing. Returns the settled world and the
/// settling report.
pub(super) fn submerged_bed(
    n: usize,
    w: f64,
    height: f64,
    rho_p: f64,
    rho_w: f64,
) -> Result<(World, sluice_dem::insert::SettleReport), String> {
    use sluice_dem::SubCycling;
    use sluice_dem::insert::{Region, SizeDistribution, Target, insert_random, settle};
    let mut dry = bed_world(rho_p, -9.81, w, height)?;
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::new(w, w, height - 2e-3),
    };
    let placed = insert_random(
        &region,
        &SizeDistribution::Constant(2e-3),
        Target::Count(n),
        &[],
        5,
        1_000_000,
    )
    .map_err(e)?;
    sluice_dem::insert::add_placed(&mut dry, &placed, 0).map_err(e)?;
    let buoyancy: Vec<Vec3> = dry
        .particles()
        .radii()
        .iter()
        .map(|r| {
            Vec3::new(
                0.0,
                0.0,
                rho_w * 9.81 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
            )
        })
        .collect();
    dry.external_forces_mut().copy_from_slice(&buoyancy);
    let dt = dry.step_limits().stable;
    dry.set_time_step(dt, SubCycling::Refuse).map_err(e)?;
    // Settled when the kinetic energy per bead is that of 1e-6 m/s.
    let mass = rho_p * std::f64::consts::PI / 6.0 * 8e-9;
    let report = settle(&mut dry, 0.5 * mass * 1e-12, 1000, 600_000).map_err(e)?;
    Ok((dry, report))
}

/// Water below `surface` (m) under air in a tank of no-slip walls open at the top, with
/// the geometric or the algebraic interface, gravity −z and the pressure solve's
/// relative tolerance `tolerance`.
pub(super) fn water_tank(
    g: &Grid,
    geometric: bool,
    surface: f64,
    tolerance: f64,
) -> Result<sluice_vof::TwoPhaseModel, String> {
    use sluice_vof::{AlgebraicParams, GeometricParams, Mixture, TwoPhaseModel};
    let mixture = Mixture {
        liquid: Fluid {
            density: 998.2,
            viscosity: 1e-3,
        },
        gas: Fluid {
            density: 1.2,
            viscosity: 1.85e-5,
        },
    };
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(g, sides, Vec::new()).map_err(e)?;
    let fp = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        pressure: SolveParams {
            rel_tolerance: tolerance,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let gamma = CellField::from_fn(g, |x| if x.z < surface { 1.0 } else { 0.0 });
    if geometric {
        TwoPhaseModel::geometric(g, b, mixture, fp, GeometricParams::default(), &gamma)
    } else {
        TwoPhaseModel::algebraic(g, b, mixture, fp, AlgebraicParams::default(), &gamma)
    }
    .map_err(e)
}

pub(super) fn hydrostatic_bed(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let (rho_p, rho_w) = (2500.0, 998.2);
    let w = 0.016;
    let h = 4e-3;
    let (nz, water) = (12, 0.032);
    let (bed, settling) = submerged_bed(600, w, nz as f64 * h, rho_p, rho_w)?;
    let mass = rho_p * std::f64::consts::PI / 6.0 * 8e-9;
    out.metrics.push(Metric::info(
        "bed settling: speed of its mean kinetic energy per bead",
        (2.0 * settling.kinetic_energy_per_particle / mass).sqrt(),
        "m/s",
        format!(
            "dry, under gravity and the water's buoyancy, {} DEM steps{}",
            settling.steps,
            if settling.settled {
                ""
            } else {
                " (stopped at the step limit)"
            }
        ),
    ));
    let top = bed
        .particles()
        .positions()
        .iter()
        .zip(bed.particles().radii())
        .map(|(c, r)| c.z + r)
        .fold(0.0, f64::max);
    let g = Grid::from_extent([0.0; 3], [w, w, nz as f64 * h], [4, 4, nz]).map_err(e)?;
    let end: f64 = if mode == Mode::Quick { 0.3 } else { 2.0 };
    let dt = 1e-3;
    for geometric in [false, true] {
        let scheme = if geometric { "geometric" } else { "algebraic" };
        // The free surface on a cell face, 3.2 cm up, over the 1.6 cm bed.
        let mut vof = water_tank(&g, geometric, water, 1e-10)?;
        let mut beads = bed.clone();
        let view = FluidView {
            flow: vof.flow(),
            liquid_fraction: Some(vof.liquid_fraction()),
        };
        let mut coupler =
            UnresolvedCoupler::new(params(Box::new(DuPlessisMasliyah)), view).map_err(e)?;
        let steps = (end / dt).round() as usize;
        for _ in 0..steps {
            step_two_phase(&mut coupler, &mut vof, &mut beads, dt).map_err(e)?;
        }
        let bead_speed = beads
            .particles()
            .velocities()
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        let fluid_speed = vof
            .flow()
            .velocity()
            .z
            .interior_max_abs()
            .max(vof.flow().velocity().x.interior_max_abs())
            .max(vof.flow().velocity().y.interior_max_abs());
        // Hydrostatic: the pressure of each cell centre in the water against
        // ρ_w g (H − z) + ρ_a g (top − H), over the bed and the water above it.
        let p = vof.flow().pressure();
        let mut worst: f64 = 0.0;
        for k in 0..(water / h) as isize {
            let z = (k as f64 + 0.5) * h;
            let expected = rho_w * 9.81 * (water - z) + 1.2 * 9.81 * (nz as f64 * h - water);
            for j in 0..4 {
                for i in 0..4 {
                    worst = worst.max((p.get(i, j, k) / expected - 1.0).abs());
                }
            }
        }
        out.metrics.push(
            Metric::new(
                Kind::Reference,
                format!("{scheme}: largest bead speed at t = {end} s"),
                bead_speed,
                "m/s",
                "at rest: a tenth of dem/packing's bound for a dry settled bed (1e-3 m/s), the water's drag damping the bed further",
            )
            .upper(1e-4),
        );
        // What still moves is the bed's creep (beads at 1e-5 m/s): solid moving at v
        // displaces fluid at up to (1 − ε)/ε v ≈ 1.5 v in a bed of ε ≈ 0.4 (continuity,
        // ∂ε/∂t + ∇·(εu) = 0), so the fluid is at rest when it moves no faster than twice
        // the fastest bead (or 1e-6 m/s, for a bed that has stopped creeping).
        out.metrics.push(
            Metric::new(
                Kind::Conservation,
                format!("{scheme}: largest fluid speed over twice the largest bead speed (at least 1e-6 m/s)"),
                fluid_speed / (2.0 * bead_speed).max(1e-6),
                "1",
                "continuity: moving solid displaces the fluid at up to (1 − ε)/ε ≈ 1.5 times its speed",
            )
            .upper(1.0),
        );
        out.metrics.push(Metric::info(
            format!("{scheme}: largest fluid speed at t = {end} s"),
            fluid_speed,
            "m/s",
            "at rest; 1e-6 m/s for a bed that has stopped creeping",
        ));
        out.metrics.push(
            Metric::new(
                Kind::Reference,
                format!("{scheme}: pressure against hydrostatic"),
                worst,
                "1",
                "ρ g (H − z): model A keeps ∇p = ρg through the bed (the paper's eq. (3) as written gives ρg/ε)",
            )
            .upper(5e-3),
        );
        out.metrics.push(Metric::info(
            format!("{scheme}: bed top"),
            top,
            "m",
            "600 beads of 2 mm settled under gravity and the water's buoyancy",
        ));
    }
    Ok(out)
}

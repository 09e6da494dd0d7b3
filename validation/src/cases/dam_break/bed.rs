//! The bed of the three-phase dam break: the stored LIGGGHTS packing behind the gate, its
//! DEM world and its compaction under gravity.

use super::*;

/// The settled bed, checked against the scene it belongs to: 3,883 beads of 2.7 mm, all
/// inside the reservoir [0, a] × [0, 0.1] × [0, 2a]. A bed that does not match is
/// refused, never used.
pub(super) fn dam_bed() -> Result<Vec<BedParticle>, String> {
    let path = crate::paths::root().join("examples/beds/dam_E6e10.csv.gz");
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
pub(super) fn bed_world(
    bed: &[BedParticle],
    youngs: f64,
    g: f64,
    gate: bool,
) -> Result<World, String> {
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
pub(super) fn compaction(
    bed: &[BedParticle],
    youngs: f64,
    t: f64,
) -> Result<(f64, f64, f64), String> {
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

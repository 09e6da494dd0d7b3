//! The DEM's errors in the scene's terms: a wall by the side of the domain it stands on
//! (`boundaries.z_min`, the DEM's walls are the domain's wall sides in the order of
//! [`sluice_mesh::Side::ALL`]), a particle by the particle set it came from
//! (`particles[1]`), initial overlaps with what in the scene moves them apart, and a
//! stable step that is not positive by the material that made it.

use sluice_dem::{DemError, World};
use sluice_io::Scene;
use sluice_mesh::{PatchKind, Side};

/// The scene key of `side`: `boundaries.x_min` … `boundaries.z_max`.
pub(crate) fn side_key(side: Side) -> &'static str {
    match side {
        Side::XMin => "boundaries.x_min",
        Side::XMax => "boundaries.x_max",
        Side::YMin => "boundaries.y_min",
        Side::YMax => "boundaries.y_max",
        Side::ZMin => "boundaries.z_min",
        Side::ZMax => "boundaries.z_max",
    }
}

/// The sides of the domain that are DEM walls, in the order the walls are added.
pub(crate) fn wall_sides(scene: &Scene) -> Vec<Side> {
    Side::ALL
        .into_iter()
        .filter(|&s| {
            matches!(
                scene.boundaries.side_kind(s).to_patch_kind(),
                PatchKind::NoSlipWall | PatchKind::FreeSlipWall
            )
        })
        .collect()
}

/// Where the particles of each set start: `starts[n]` is the first id of
/// `particles[n]` (ids are given in the order particles are added).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct SetStarts(pub(crate) Vec<u64>);

impl SetStarts {
    /// `particles[n]` for the particle `id`.
    fn key(&self, id: u64) -> String {
        let n = self.0.iter().rposition(|&s| s <= id).unwrap_or(0);
        format!("particles[{n}]")
    }
}

/// `e` in the scene's terms (module docs); `walls` are [`wall_sides`].
pub(crate) fn describe(e: &DemError, walls: &[Side], sets: &SetStarts) -> String {
    match e {
        DemError::OutsideWall {
            id,
            x,
            y,
            z,
            wall,
            distance,
        } => {
            let side = walls
                .get(*wall)
                .map_or("a wall side of the domain", |&s| side_key(s));
            format!(
                "particle {id} of {} at ({x:.6}, {y:.6}, {z:.6}) m lies {distance:.3e} m outside the domain through {side} (a wall); its centre must lie inside the domain",
                sets.key(*id)
            )
        }
        DemError::InitialOverlap { count, first } => {
            let pairs: Vec<String> = first
                .iter()
                .map(|(a, b, rel)| {
                    format!("{a} and {b} of {} by {:.0} %", sets.key(*a), 100.0 * rel)
                })
                .collect();
            format!(
                "{count} particle pairs overlap by more than 5 % of the smaller radius at the start (first: {}); move them apart in the scene (the positions of a List set, the packed bed's file) or place them with Insert, which never overlaps",
                pairs.join("; ")
            )
        }
        e => e.to_string(),
    }
}

/// Why an automatic DEM step (`numerics.dem_dt: Auto`) is not a positive step, naming
/// the material whose Rayleigh time `π R √(ρ/G) / (0.1631 ν + 0.8766)` over its smallest
/// particle is the shortest (`G = E / 2(1 + ν)`): an extreme Young's modulus, density
/// or size.
pub(crate) fn auto_step_problem(scene: &Scene, world: &World, e: &DemError) -> (String, String) {
    let p = world.particles();
    let mut r_min = vec![f64::INFINITY; scene.materials.len()];
    for (r, m) in p.radii().iter().zip(p.materials()) {
        if let Some(slot) = r_min.get_mut(m) {
            *slot = slot.min(*r);
        }
    }
    let worst = scene
        .materials
        .iter()
        .zip(&r_min)
        .enumerate()
        .filter(|(_, (_, r))| r.is_finite())
        .map(|(n, (m, &r))| {
            let t = sluice_dem::timestep::rayleigh_time(
                r,
                m.density,
                m.youngs_modulus,
                m.poisson_ratio,
            );
            (n, m, r, t)
        })
        .min_by(|a, b| a.3.total_cmp(&b.3).then(std::cmp::Ordering::Greater));
    match worst {
        Some((n, m, r, t)) => (
            format!("materials[{n}]"),
            format!(
                "'{}' (youngs_modulus = {:e} Pa, density = {:e} kg/m3, poisson_ratio = {}) with particles of {:e} m diameter gives a Rayleigh time of {t:e} s, so no positive DEM step (numerics.dem_dt is Auto; the DEM said: {e}); expected a Young's modulus, density and particle size whose Rayleigh time is a positive number of seconds",
                m.name,
                m.youngs_modulus,
                m.density,
                m.poisson_ratio,
                2.0 * r
            ),
        ),
        None => ("numerics.dem_dt".into(), e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_are_named_by_their_side_and_particles_by_their_set() {
        let sets = SetStarts(vec![0, 10]);
        let walls = [Side::XMin, Side::XMax, Side::ZMin];
        let e = DemError::OutsideWall {
            id: 12,
            x: 0.0,
            y: 0.0,
            z: -1e-3,
            wall: 2,
            distance: 1e-3,
        };
        let m = describe(&e, &walls, &sets);
        assert!(
            m.contains("particle 12 of particles[1]")
                && m.contains("boundaries.z_min")
                && !m.contains("wall 2"),
            "{m}"
        );
        let e = DemError::InitialOverlap {
            count: 1,
            first: vec![(3, 4, 0.25)],
        };
        let m = describe(&e, &walls, &sets);
        assert!(
            m.contains("3 and 4 of particles[0] by 25 %") && !m.contains("OverlapPolicy"),
            "{m}"
        );
    }
}

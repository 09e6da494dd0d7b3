//! Helpers shared by the integration tests.
#![allow(dead_code)]

use sluice_dem::*;

/// Rows of a refdata CSV (comment lines `#` and the header skipped), as strings.
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect()
}

/// A world without gravity.
pub fn world(materials: Vec<Material>, law: ContactLaw) -> World {
    let table = MaterialTable::new(materials, law.damping).unwrap();
    let params = WorldParams {
        gravity: Vec3::zeros(),
        ..Default::default()
    };
    World::new(table, law, params).unwrap()
}

/// Frictionless Hertz + Tsuji law.
pub fn hertz_frictionless() -> ContactLaw {
    ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::None,
        RollingModel::None,
    )
    .unwrap()
}

/// A material with the given E, ν, ρ, e, μ.
pub fn mat(e: f64, nu: f64, rho: f64, rest: f64, mu: f64) -> Material {
    Material {
        youngs_modulus: e,
        poisson_ratio: nu,
        density: rho,
        restitution: rest,
        sliding_friction: mu,
        rolling_friction: 0.0,
    }
}

/// A head-on impact at relative speed `v` along z, 10⁻⁷ m apart: a sphere of radius `r`
/// (material 0) falling on the plane z = 0 (material 1) with `wall`, else two such
/// spheres meeting at z = 0.
pub fn place_head_on(w: &mut World, r: f64, v: f64, wall: bool) {
    let gap = 1e-7;
    if wall {
        w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1).unwrap())
            .unwrap();
        let spec = ParticleSpec {
            velocity: Vec3::new(0.0, 0.0, -v),
            ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, r + gap), r, 0)
        };
        w.add_particle(spec).unwrap();
    } else {
        for s in [-1.0, 1.0] {
            let spec = ParticleSpec {
                velocity: Vec3::new(0.0, 0.0, -s * 0.5 * v),
                ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, s * (r + 0.5 * gap)), r, 0)
            };
            w.add_particle(spec).unwrap();
        }
    }
}

/// The overlap (m) and the separation speed (m/s, positive apart) of the impact of
/// [`place_head_on`].
pub fn head_on_state(w: &World, r: f64, wall: bool) -> (f64, f64) {
    let p = w.particles().positions();
    let v = w.particles().velocities();
    if wall {
        (r - p[0].z, v[0].z)
    } else {
        (2.0 * r - (p[1] - p[0]).norm(), v[1].z - v[0].z)
    }
}

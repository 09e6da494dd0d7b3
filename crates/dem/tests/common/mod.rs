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

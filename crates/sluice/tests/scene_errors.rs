//! Errors that name the scene key: a scene built or edited in code (which the file
//! checks of `load_scene` never saw) with an unknown material, a probe outside the
//! domain, or a material so stiff and light that no positive DEM step exists is refused
//! by `Simulation::new` as a scene error (`RunError::Scene`, exit code 2) whose message
//! names the key, the value and what was expected.

use sluice::io::Scene;
use sluice::{RunError, Simulation};

fn scene(text: &str) -> Scene {
    sluice::io::parse_scene(text, "t.ron").unwrap()
}

/// The error of building `s`, which must be a scene error.
fn refused(s: Scene) -> String {
    let dir = std::env::temp_dir().join(format!("sluice-scene-errors-{}", std::process::id()));
    let mut s = s;
    s.output.directory = dir.display().to_string();
    let err = Simulation::new(s, "t.ron").err().expect("refused");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        matches!(err, RunError::Scene(_)) && err.is_input(),
        "not a scene error: {err:?}"
    );
    err.to_string()
}

const BEADS: &str = r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)),
    materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],
    particles: [Insert(material: "soft", amount: Count(5), diameter: Fixed(0.003),
                       region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
    end_time: 0.01)"#;

#[test]
fn an_unknown_material_names_the_set_and_the_materials() {
    let mut s = scene(BEADS);
    s.materials[0].name = "hard".into();
    let m = refused(s);
    assert!(
        m.contains("t.ron:particles[0].material: unknown material 'soft'")
            && m.contains("expected one of the names in materials: 'hard'"),
        "{m}"
    );
}

#[test]
fn a_probe_outside_the_domain_names_its_key() {
    let mut s = scene(
        r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3)),
            output: (probes: [(name: "mid", point: (0.01, 0.01, 0.01))]),
            end_time: 0.01)"#,
    );
    s.output.probes[0].point = [1.0, 0.01, 0.01];
    let m = refused(s);
    assert!(
        m.contains(
            "output.probes[0].point: probe 'mid' at [1.0, 0.01, 0.01] m is outside the domain"
        ) && m.contains("expected a point inside it"),
        "{m}"
    );
}

#[test]
fn a_material_without_a_positive_dem_step_is_named() {
    // E = 1e300 Pa and ρ = 1e-300 kg/m³: the Rayleigh time π R √(ρ/G)/(0.1631ν + 0.8766)
    // of √(1e-600) underflows to 0 s, so no step is stable; the scene never set
    // numerics.dem_dt, so the message must name the material, not that key.
    let mut s = scene(BEADS);
    s.materials[0].youngs_modulus = 1e300;
    s.materials[0].density = 1e-300;
    let m = refused(s);
    assert!(
        m.contains("materials[0]: 'soft' (youngs_modulus = 1e300 Pa, density = 1e-300 kg/m3")
            && m.contains("Rayleigh time of 0e0 s")
            && !m.contains("t.ron:numerics.dem_dt"),
        "{m}"
    );
}

//! `Simulation`: a DEM-only scene runs to its end time and leaves ParaView and CSV
//! output; a scene it cannot run yet is refused with the reason.

use sluice::io::output::read_csv;
use sluice::{RunError, Simulation};

use std::path::PathBuf;

fn scene_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-run-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(dir: &std::path::Path, text: &str) -> sluice::io::Scene {
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

const SOFT: &str = r#"materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],"#;

#[test]
fn a_dem_scene_settles_and_writes_its_series() {
    let dir = scene_dir("settle");
    let scene = load(
        &dir,
        &format!(
            r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)), {SOFT}
               particles: [Insert(material: "soft", amount: Count(40), diameter: Fixed(0.003),
                                  region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
               output: (directory: "out", interval: 0.05),
               end_time: 0.4)"#
        ),
    );
    let mut sim = Simulation::new(scene, "scene.ron").unwrap();
    let mut calls = 0;
    sim.run(|_| calls += 1).unwrap();
    assert_eq!(calls, 8, "one progress call per output interval");
    let t = sim.dem().time();
    assert!((t - 0.4).abs() <= sim.dem().time_step(), "ended at {t}");
    // Output: t = 0 and eight intervals, in the pvd and the CSV.
    let pvd = std::fs::read_to_string(dir.join("out/particles.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 9, "{pvd}");
    let (header, rows) = read_csv(dir.join("out/diagnostics.csv")).unwrap();
    assert_eq!(header[0], "t [s]");
    assert_eq!(rows.len(), 9);
    // Dropped from rest, the beads gain kinetic energy, then lose it in damped contacts:
    // the potential energy falls (they fell), and by 0.4 s they are nearly at rest.
    let ke: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    let pe: Vec<f64> = rows.iter().map(|r| r[3]).collect();
    assert_eq!(ke[0], 0.0);
    let peak = ke.iter().cloned().fold(0.0, f64::max);
    assert!(ke[8] < 0.05 * peak, "KE {ke:?}");
    assert!(pe[8] < pe[0], "PE {pe:?}");
    assert!(rows[8][5] > 0.0, "resting beads touch");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_fluid_scene_is_refused_until_the_flow_solver_lands() {
    let dir = scene_dir("fluid");
    let scene = load(
        &dir,
        "(domain: (size: (0.1, 0.01, 0.1), cells: (10, 1, 10)), fluids: (liquid: (density: 1000.0, viscosity: 1e-3)), end_time: 1.0)",
    );
    let err = Simulation::new(scene, "scene.ron").err().expect("refused");
    assert!(matches!(err, RunError::Unsupported(_)), "{err}");
    assert!(err.to_string().contains("flow solver"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_too_large_fixed_dem_step_is_refused_with_both_numbers() {
    let dir = scene_dir("dt");
    let scene = load(
        &dir,
        r#"(domain: (size: (0.02, 0.02, 0.02), cells: (2, 2, 2)),
            materials: [(name: "glass", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
            particles: [List(material: "glass", particles: [(position: (0.01, 0.01, 0.01), diameter: 0.0025)])],
            numerics: (dem_dt: Fixed(1e-5)),
            end_time: 0.01)"#,
    );
    let err = Simulation::new(scene, "scene.ron")
        .err()
        .expect("refused")
        .to_string();
    // The paper's 1e-5 s step cannot resolve a 2.5 mm glass bead's contacts.
    assert!(err.starts_with("numerics.dem_dt: "), "{err}");
    assert!(
        err.contains("requested time step 1.0000e-5 s exceeds the stable step"),
        "{err}"
    );
    assert!(
        err.contains("Rayleigh time 1.38") && err.contains("Hertz contact time 8.0"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

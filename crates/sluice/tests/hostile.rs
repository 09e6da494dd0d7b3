//! Checkpoints with a valid checksum but a state no run can step from — a velocity that
//! is not a number, an infinite pressure, a step counter at u64::MAX, a particle moving
//! at NaN m/s — are refused when the run restarts, naming the record and the entry,
//! instead of failing hundreds of steps later.

use std::path::{Path, PathBuf};

use sluice::io::Scene;
use sluice::io::checkpoint::Checkpoint;
use sluice::{Simulation, flow_checkpoint_path};

fn scene_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(dir: &Path, text: &str) -> Scene {
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

/// Runs `scene` to its end (it writes a checkpoint there), applies `edit` to the
/// checkpoint, writes it back with a fresh checksum and returns the restart's error.
fn restart_after(scene: Scene, edit: impl FnOnce(&mut Checkpoint)) -> String {
    let dir = PathBuf::from(&scene.output.directory);
    Simulation::new(scene.clone(), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let path = flow_checkpoint_path(&scene.resolve_path(&dir.display().to_string()));
    let mut c = Checkpoint::read(&path).unwrap();
    edit(&mut c);
    c.write(&path).unwrap();
    match Simulation::restart(scene, "scene.ron") {
        Ok(_) => panic!("the altered checkpoint was accepted"),
        Err(e) => e.to_string(),
    }
}

const FLUID: &str = r#"(domain: (size: (0.04, 0.005, 0.04), cells: (8, 1, 8)),
    fluids: (liquid: (density: 998.2, viscosity: 1.0e-3),
             gas: (density: 1.2, viscosity: 1.85e-5)),
    liquid_regions: [Below(height: 0.02)],
    output: (directory: "out", interval: 0.01, checkpoint_interval: 0.01,
             fields: [LiquidFraction]),
    end_time: 0.01)"#;

#[test]
fn fluid_checkpoints_with_non_finite_fields_or_a_spent_step_counter_are_refused() {
    let dir = scene_dir("fluid");
    let scene = load(&dir, FLUID);
    let set = |name: &'static str, k: usize, v: f64| {
        move |c: &mut Checkpoint| {
            let mut a = c.reals(name).unwrap().to_vec();
            a[k] = v;
            c.set_array(name, a);
        }
    };
    let e = restart_after(scene.clone(), set("velocity.x", 5, f64::NAN));
    assert!(
        e.contains("'velocity.x'[5] is NaN; expected a finite value"),
        "{e}"
    );
    let e = restart_after(scene.clone(), set("pressure", 7, f64::INFINITY));
    assert!(
        e.contains("'pressure'[7] is inf; expected a finite value"),
        "{e}"
    );
    let e = restart_after(scene.clone(), |c| c.set_integer("steps", u64::MAX));
    assert!(
        e.contains("'steps' is 18446744073709551615 steps, past 2^53"),
        "{e}"
    );
    let e = restart_after(scene.clone(), |c| c.set_real("time", -1.0));
    assert!(e.contains("'time' is -1 s; expected a time ≥ 0"), "{e}");
    // The checkpoint as written restarts.
    let dir2 = scene_dir("fluid-ok");
    let ok = load(&dir2, FLUID);
    Simulation::new(ok.clone(), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    assert!(Simulation::restart(ok, "scene.ron").is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&dir2).unwrap();
}

#[test]
fn particle_checkpoints_with_a_nan_velocity_or_a_spent_counter_are_refused() {
    let dir = scene_dir("dem");
    let scene = load(
        &dir,
        r#"(domain: (size: (0.02, 0.02, 0.02), cells: (2, 2, 2)),
            materials: [(name: "glass", youngs_modulus: 6e6, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
            particles: [List(material: "glass", particles: [
                (position: (0.01, 0.01, 0.01), diameter: 0.0025),
                (position: (0.005, 0.01, 0.01), diameter: 0.0025),
            ])],
            output: (directory: "out", interval: 0.005, checkpoint_interval: 0.005),
            end_time: 0.005)"#,
    );
    let e = restart_after(scene.clone(), |c| {
        let mut v = c.reals("particles.velocity").unwrap().to_vec();
        v[4] = f64::NAN;
        c.set_array("particles.velocity", v);
    });
    assert!(
        e.contains("'particles.velocity'[4] is NaN; expected a finite value"),
        "{e}"
    );
    let e = restart_after(scene.clone(), |c| {
        let mut v = c.reals("particles.radius").unwrap().to_vec();
        v[1] = 0.0;
        c.set_array("particles.radius", v);
    });
    assert!(
        e.contains("'particles.radius'[1] is 0 m; expected a positive radius"),
        "{e}"
    );
    let e = restart_after(scene, |c| {
        let mut v = c.integers("particles.counters").unwrap().to_vec();
        v[0] = u64::MAX;
        c.set_integers("particles.counters", v);
    });
    assert!(
        e.contains("'particles.counters[0]' is 18446744073709551615 steps"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

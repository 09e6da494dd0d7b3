//! `sluice check`: a scene is valid when its plan is made (every key checked, packed
//! beds read) and its run can be built — the same set-up `sluice run` does, into a
//! scratch directory that is removed — so that a scene `check` accepts runs.

use std::path::{Path, PathBuf};

use sluice::{Limits, Plan, RunError, Simulation};

/// A scratch output directory for the build of `scene_path`, unique to this process.
fn scratch(n: usize) -> PathBuf {
    std::env::temp_dir().join(format!("sluice-check-{}-{n}", std::process::id()))
}

/// Checks the scene at `path` (the `n`-th of the command) within `limits`: its plan,
/// or why it cannot run.
pub fn check(path: &Path, n: usize, limits: &Limits) -> Result<Plan, RunError> {
    let mut plan = sluice::check_within(path, limits)?;
    let mut scene = sluice::io::load_scene(path)?;
    let dir = scratch(n);
    scene.output.directory = dir.display().to_string();
    let origin = path.display().to_string();
    let built = Simulation::within(scene, &origin, None, limits);
    let _ = std::fs::remove_dir_all(&dir);
    // A DEM-only run's step is the DEM's, known once its world is built.
    let sim = built?;
    if sim.model().is_none()
        && let Some(w) = sluice::step_watch::absurd_step_warning(
            sim.scene(),
            0.0,
            sim.dem().map(|d| d.time_step()),
        )
    {
        plan.warnings.push(w);
    }
    Ok(plan)
}

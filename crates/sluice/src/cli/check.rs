//! `sluice check`: a scene is valid when its plan is made (every key checked, packed
//! beds read) and its run can be built — the same set-up `sluice run` does, into a
//! scratch directory that is removed — so that a scene `check` accepts runs.

use std::path::{Path, PathBuf};

use sluice::{Plan, RunError, Simulation};

/// A scratch output directory for the build of `scene_path`, unique to this process.
fn scratch(n: usize) -> PathBuf {
    std::env::temp_dir().join(format!("sluice-check-{}-{n}", std::process::id()))
}

/// Checks the scene at `path` (the `n`-th of the command): its plan, or why it
/// cannot run.
pub fn check(path: &Path, n: usize) -> Result<Plan, RunError> {
    let plan = sluice::check(path)?;
    let mut scene = sluice::io::load_scene(path)?;
    let dir = scratch(n);
    scene.output.directory = dir.display().to_string();
    let origin = path.display().to_string();
    let built = Simulation::new(scene, &origin).map(|_| ());
    let _ = std::fs::remove_dir_all(&dir);
    built.map(|()| plan)
}

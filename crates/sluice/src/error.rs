//! Why a run could not start or had to stop: each error names the scene key, or the
//! time, step and place (particle, cell, field) where the run went bad, and the time of
//! the last good output and checkpoint.

use crate::PlanError;
use sluice_dem::DemError;
use sluice_io::checkpoint::CheckpointError;
use sluice_io::output::OutputError;
use std::path::PathBuf;

/// Why a run could not start or had to stop.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene is invalid, or a file it names cannot be read.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The scene is invalid (grid or boundaries).
    #[error(transparent)]
    Scene(#[from] sluice_io::SceneError),
    /// The scene asks for something sluice cannot model yet.
    #[error("not supported yet: {0}")]
    Unsupported(String),
    /// The DEM refused the set-up or stopped (the message names the particle and step).
    #[error("{key}: {source}")]
    Dem {
        /// The scene key the problem belongs to (or the stage of the run).
        key: String,
        /// What the DEM said.
        source: DemError,
    },
    /// The DEM stopped during the run (the message names the particle and its set, or
    /// the side of the domain).
    #[error(
        "DEM stopped at t = {time:.6} s after {step} DEM steps: {detail}; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    DemStopped {
        /// What the DEM said, in the scene's terms (sets and sides, not the DEM's API).
        detail: String,
        /// DEM time (s).
        time: f64,
        /// DEM steps done.
        step: u64,
        /// Time of the last output written (s; NaN before the first).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
        /// What the DEM said.
        source: Box<DemError>,
    },
    /// Output could not be set up (the output directory, a series to open).
    #[error("output: {0}")]
    Output(#[from] OutputError),
    /// Writing the output of the run failed (a full disk, a refused permission, a short
    /// write): the message names the file; the files written before are whole.
    #[error(
        "writing the output at t = {time:.6} s failed: {source}; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    OutputFailed {
        /// Simulated time of the output (s).
        time: f64,
        /// Time of the last output written whole (s; NaN before the first).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
        /// What failed, with the file.
        source: OutputError,
    },
    /// Writing a checkpoint failed: the previous checkpoint, if any, is left whole.
    #[error(
        "writing the checkpoint {} at t = {time:.6} s failed: {source}{}",
        path.display(),
        last_checkpoint.map_or_else(
            || "; no earlier checkpoint".to_string(),
            |t| format!("; the checkpoint of t = {t:.6} s is intact (`sluice run --restart` continues from it)")
        )
    )]
    CheckpointFailed {
        /// The checkpoint file.
        path: PathBuf,
        /// Simulated time of the checkpoint (s).
        time: f64,
        /// Time of the last checkpoint written whole (s).
        last_checkpoint: Option<f64>,
        /// What failed, with the file.
        source: OutputError,
    },
    /// The flow solver refused the set-up or a step failed (the message names the
    /// field and cell, or the pressure residual).
    #[error(
        "flow stopped at t = {time:.6} s after {step} steps: {source}; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    Flow {
        /// Time (s).
        time: f64,
        /// Steps done.
        step: u64,
        /// Time of the last output written (s; NaN before the first).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
        /// What the solver said.
        source: sluice_vof::FlowError,
    },
    /// The flow went unstable: a face speed far above any the scene can make
    /// ([`crate::speed_bound`]).
    #[error(
        "flow went unstable at t = {time:.6} s after {step} steps: the largest speed {speed:.3e} m/s is above {factor} times the fastest the scene can make ({physical:.3} m/s: free fall over the domain, the fastest inlet and the capillary speed of a cell), with a step of {dt:.3e} s; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    Unstable {
        /// Time (s).
        time: f64,
        /// Steps done.
        step: u64,
        /// The largest face speed after the step (m/s).
        speed: f64,
        /// The scene's largest physical speed (m/s).
        physical: f64,
        /// The factor of `physical` the run may reach.
        factor: f64,
        /// The step that made it (s).
        dt: f64,
        /// Time of the last output written (s; NaN before the first).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
    },
    /// A checkpoint could not be written, read or used.
    #[error("checkpoint {}: {source}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What went wrong.
        source: sluice_io::checkpoint::CheckpointError,
    },
    /// A restart found no checkpoint to continue from.
    #[error(
        "no checkpoint at {} to restart from (a run writes one when its scene sets output.checkpoint_interval); run without --restart to start from t = 0",
        path.display()
    )]
    NoCheckpoint {
        /// Where the checkpoint was looked for.
        path: PathBuf,
    },
    /// A restart under a scene that differs from the checkpoint's in keys a restart may
    /// not change ([`crate::RESTART_MAY_CHANGE`]).
    #[error(
        "checkpoint {} was written for another scene: {} changed; a restart may change only {} (restore the keys, or run without --restart to start anew)",
        path.display(),
        keys.join(", "),
        crate::RESTART_MAY_CHANGE.join(", ")
    )]
    SceneChanged {
        /// The checkpoint file.
        path: PathBuf,
        /// The scene keys that differ.
        keys: Vec<String>,
    },
    /// A restart whose end time lies before the checkpoint's time.
    #[error(
        "end_time {end_time} s is before the checkpoint's time {checkpoint_time} s ({}): a restart cannot go back; set end_time (or --until) above {checkpoint_time} s to go on",
        path.display()
    )]
    EndBeforeCheckpoint {
        /// The scene's end time (s).
        end_time: f64,
        /// The checkpoint's time (s).
        checkpoint_time: f64,
        /// The checkpoint file.
        path: PathBuf,
    },
    /// The coupling refused the set-up or a step failed (the message names the particle
    /// or cell).
    #[error(
        "coupling stopped at t = {time:.6} s after {step} steps: {source}; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    Coupling {
        /// Time (s).
        time: f64,
        /// Fluid steps done.
        step: u64,
        /// Time of the last output written (s; NaN before the first).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
        /// What the coupling said.
        source: Box<sluice_coupling::CouplingError>,
    },
    /// A particle left the domain through an open side.
    #[error(
        "particle {id} left the domain at t = {time:.6} s (step {step}) at ({x:.6}, {y:.6}, {z:.6}) m; the last good output is at t = {last_output:.6} s{}",
        checkpoint_note(*.last_checkpoint)
    )]
    Escaped {
        /// Particle id.
        id: u64,
        /// Time (s).
        time: f64,
        /// DEM step.
        step: u64,
        /// Position (m).
        x: f64,
        /// Position (m).
        y: f64,
        /// Position (m).
        z: f64,
        /// Time of the last output written (s).
        last_output: f64,
        /// Time of the last checkpoint (s), if the run writes them.
        last_checkpoint: Option<f64>,
    },
}

/// `"; the last checkpoint is at t = … s (sluice run --restart continues from it)"`, or
/// nothing without checkpoints.
fn checkpoint_note(t: Option<f64>) -> String {
    t.map_or_else(String::new, |t| {
        format!(
            "; the last checkpoint is at t = {t:.6} s (`sluice run --restart` continues from it)"
        )
    })
}

impl RunError {
    /// Whether the error lies in what the run was given (the scene, a file it names, the
    /// checkpoint to restart from: absent, torn or of another scene) rather than in the
    /// run itself or the disk: the `sluice` command
    /// exits 2 for these and 1 for a run that failed.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            RunError::Plan(_)
                | RunError::Scene(_)
                | RunError::Unsupported(_)
                | RunError::Dem { .. }
                | RunError::Checkpoint {
                    source: CheckpointError::Corrupt { .. } | CheckpointError::Record(_),
                    ..
                }
                | RunError::NoCheckpoint { .. }
                | RunError::SceneChanged { .. }
                | RunError::EndBeforeCheckpoint { .. }
        )
    }

    /// The scene error of `key` in the scene `origin`: `message` says what is wrong and
    /// what was expected.
    pub(crate) fn scene_key(origin: &str, key: &str, message: String) -> RunError {
        RunError::Scene(sluice_io::SceneError::Invalid {
            origin: origin.to_string(),
            problems: vec![sluice_io::scene::Problem {
                path: key.to_string(),
                line: 0,
                column: 0,
                message,
            }],
        })
    }

    pub(crate) fn dem(key: &str, source: DemError) -> RunError {
        RunError::Dem {
            key: key.to_string(),
            source,
        }
    }

    /// The DEM's failure during the run of `world` (`detail`: what it said in the
    /// scene's terms), with the last good output and checkpoint.
    pub(crate) fn dem_stopped(
        world: &sluice_dem::World,
        detail: String,
        last_output: f64,
        last_checkpoint: Option<f64>,
        source: DemError,
    ) -> RunError {
        RunError::DemStopped {
            source: Box::new(source),
            detail,
            time: world.time(),
            step: world.steps(),
            last_output,
            last_checkpoint,
        }
    }
}

//! The time loop. Models advance one step; only the [`Simulation`] loops over time,
//! schedules output and stops, with a message saying where and why, when a run goes
//! bad (a non-finite value, a particle leaving the domain). Output already written stays
//! intact: every VTK file and the `.pvd` index are replaced atomically and the CSV is
//! appended row by row.
//!
//! [`Simulation`] runs DEM-only scenes (particles under gravity in a box);
//! [`crate::FlowSimulation`] runs fluid scenes without particles (one fluid, or a gas
//! and a liquid). A scene that
//! couples particles to a fluid is planned by [`crate::Plan`] and refused with
//! [`RunError::Unsupported`] until the coupled loop lands.

use crate::{FluidModel, Plan, PlanError};
use sluice_dem::{DemError, World};
use sluice_io::Scene;
use sluice_io::output::{CsvSeries, OutputError, ParticleData, VtkSeries};
use std::path::PathBuf;
use std::time::Instant;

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
    /// Writing output failed.
    #[error("output: {0}")]
    Output(#[from] OutputError),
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
    /// A checkpoint could not be written, read or used.
    #[error("checkpoint {}: {source}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What went wrong.
        source: sluice_io::checkpoint::CheckpointError,
    },
    /// A particle left the domain through an open side.
    #[error(
        "particle {id} left the domain at t = {time:.6} s (step {step}) at ({x:.6}, {y:.6}, {z:.6}) m; the last good output is at t = {last_output:.6} s"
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
    pub(crate) fn dem(key: &str, source: DemError) -> RunError {
        RunError::Dem {
            key: key.to_string(),
            source,
        }
    }
}

/// Columns of the diagnostics CSV, with units.
pub const DIAGNOSTICS: [(&str, &str); 7] = [
    ("t", "s"),
    ("steps", "1"),
    ("kinetic_energy", "J"),
    ("gravitational_energy", "J"),
    ("elastic_energy", "J"),
    ("contacts", "1"),
    ("max_speed", "m/s"),
];

/// One line of progress, reported at each output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// End time (s).
    pub end_time: f64,
    /// DEM steps so far.
    pub steps: u64,
    /// Kinetic energy per particle (J).
    pub kinetic_energy_per_particle: f64,
    /// Largest particle speed (m/s).
    pub max_speed: f64,
    /// Wall-clock time so far (s).
    pub wall_s: f64,
}

/// A run of one scene.
pub struct Simulation {
    scene: Scene,
    plan: Plan,
    dem: World,
    output_dir: PathBuf,
    particles_out: Option<VtkSeries>,
    diagnostics: CsvSeries,
    last_output: f64,
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Simulation {
    /// Builds the run of `scene` (from the file `origin`, for messages). Output goes to
    /// the scene's output directory, relative to the scene file; an earlier run's
    /// series there is replaced.
    pub fn new(scene: Scene, origin: &str) -> Result<Simulation, RunError> {
        let plan = Plan::new(&scene, origin)?;
        if plan.fluid != FluidModel::None {
            return Err(RunError::Unsupported(format!(
                "{origin} models a fluid ({}): run it with `FlowSimulation` (the `sluice run` command picks it); `Simulation` runs DEM-only scenes",
                plan.solvers().join(" → ")
            )));
        }
        if plan.dem.is_none() {
            return Err(RunError::Unsupported(format!(
                "{origin} has neither a fluid nor particles: nothing to simulate"
            )));
        }
        if scene.output.checkpoint_interval.is_some() {
            return Err(RunError::Unsupported(format!(
                "{origin}: output.checkpoint_interval: checkpoints of DEM-only runs are not available in this release (fluid runs write them); remove the key"
            )));
        }
        let dem = crate::build::dem_world(&scene)?;
        let output_dir = scene.resolve_path(&scene.output.directory);
        std::fs::create_dir_all(&output_dir).map_err(|e| OutputError::Io {
            path: output_dir.clone(),
            source: e,
        })?;
        let particles_out = if scene.output.particles {
            Some(VtkSeries::new(
                &output_dir,
                "particles",
                scene.output.compress,
                f64::NEG_INFINITY,
            )?)
        } else {
            None
        };
        let csv = output_dir.join("diagnostics.csv");
        if csv.exists() {
            std::fs::remove_file(&csv).map_err(|e| OutputError::Io {
                path: csv.clone(),
                source: e,
            })?;
        }
        let diagnostics = CsvSeries::open(&csv, &DIAGNOSTICS)?;
        let grid = scene.grid()?;
        Ok(Simulation {
            lo: grid.origin(),
            hi: grid.max_corner(),
            scene,
            plan,
            dem,
            output_dir,
            particles_out,
            diagnostics,
            last_output: f64::NAN,
        })
    }

    /// What the run models.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The DEM world.
    pub fn dem(&self) -> &World {
        &self.dem
    }

    /// Where output goes.
    pub fn output_dir(&self) -> &std::path::Path {
        &self.output_dir
    }

    /// Runs to the scene's end time, writing output at each interval (and at t = 0 and
    /// the end), calling `progress` after each output.
    pub fn run(&mut self, mut progress: impl FnMut(&Progress)) -> Result<(), RunError> {
        let start = Instant::now();
        let end = self.scene.end_time;
        let interval = self.scene.output.interval;
        let dt = self.dem.time_step();
        self.write_output()?;
        let mut k = 1u64;
        loop {
            let target = (k as f64 * interval).min(end);
            // Step until the DEM time reaches the output time to within half a step.
            while self.dem.time() < target - 0.5 * dt {
                self.dem.step().map_err(|e| RunError::dem("run", e))?;
            }
            self.check_inside()?;
            let max_speed = self.write_output()?;
            progress(&Progress {
                time: self.dem.time(),
                end_time: end,
                steps: self.dem.steps(),
                kinetic_energy_per_particle: self.dem.kinetic_energy_per_particle(),
                max_speed,
                wall_s: start.elapsed().as_secs_f64(),
            });
            if target >= end {
                return Ok(());
            }
            k += 1;
        }
    }

    fn check_inside(&self) -> Result<(), RunError> {
        let p = self.dem.particles();
        for (n, x) in p.positions().iter().enumerate() {
            if (0..3).any(|a| x[a] < self.lo[a] || x[a] > self.hi[a]) {
                return Err(RunError::Escaped {
                    id: p.ids()[n],
                    time: self.dem.time(),
                    step: self.dem.steps(),
                    x: x.x,
                    y: x.y,
                    z: x.z,
                    last_output: self.last_output,
                });
            }
        }
        Ok(())
    }

    /// Writes the particles and a diagnostics row; returns the largest speed (m/s).
    fn write_output(&mut self) -> Result<f64, RunError> {
        let t = self.dem.time();
        let p = self.dem.particles();
        if let Some(series) = &mut self.particles_out {
            let arr =
                |v: &[sluice_dem::Vec3]| v.iter().map(|x| [x.x, x.y, x.z]).collect::<Vec<_>>();
            let forces: Vec<[f64; 3]> = p
                .contact_forces()
                .iter()
                .zip(p.external_forces())
                .map(|(c, e)| [c.x + e.x, c.y + e.y, c.z + e.z])
                .collect();
            series.write_particles(
                t,
                &ParticleData {
                    ids: p.ids(),
                    positions: &arr(p.positions()),
                    radii: p.radii(),
                    velocities: &arr(p.velocities()),
                    angular_velocities: &arr(p.angular_velocities()),
                    forces: &forces,
                },
            )?;
        }
        let max_speed = p.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
        self.diagnostics.append(&[
            t,
            self.dem.steps() as f64,
            self.dem.kinetic_energy(),
            self.dem.gravitational_energy(),
            self.dem.elastic_energy(),
            self.dem.contact_count() as f64,
            max_speed,
        ])?;
        self.last_output = t;
        Ok(max_speed)
    }
}

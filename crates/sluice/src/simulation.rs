//! The time loop, the only one. Models advance one step; the [`Simulation`] composes
//! the components a scene needs — a fluid ([`FluidPart`]), particles ([`ParticlePart`])
//! and the coupling between them ([`sluice_coupling::Coupler`]) — loops over time,
//! schedules output and checkpoints ([`crate::flow_checkpoint_path`], for every kind of
//! run), and stops, with a message saying where and why, when a run goes bad (a
//! non-finite value, a failed pressure solve, a particle leaving the domain). Output
//! already written stays intact: every VTK file and the `.pvd` index are replaced
//! atomically and the CSV is appended row by row.
//!
//! A step of a scene with a fluid takes the step its limits allow (advective, viscous,
//! interface, capillary and the coupling's own), shortened to meet output times, in the
//! order of ARCHITECTURE.md: particles → fluid ([`Coupler::to_fluid`]), the fluid step,
//! fluid → particles ([`Coupler::to_particles`]), the DEM sub-steps at their own stable
//! step, and the reaction the fluid still owes ([`Coupler::after_particles`]). A
//! DEM-only scene steps the DEM at its own step.
//!
//! [`Simulation::run_with`] takes a [`RunControl`]: a callback after every step (for
//! progress on the wall clock) and a stop flag, on which the run checkpoints the step it
//! finished and returns [`RunEnd::Stopped`]; the library itself prints nothing.

use crate::checkpoint::coupling::{read_coupler, set_coupler};
use crate::checkpoint::scene::{VERSION, forbidden_changes, read_scene, set_scene};
use crate::checkpoint::{Restore, RunKind, RunMeta, read_run, set_run};
use crate::fluid_part::{FLOW_DIAGNOSTICS, FluidPart, binding_limit};
use crate::fluid_solver::StepSummary;
use crate::particle_part::{PARTICLE_DIAGNOSTICS, ParticlePart};
use crate::run_control::{RunControl, RunEnd, Timings};
use crate::step_watch::StepWatch;
use crate::{FluidModel, FluidSolver, Limits, Plan, RunError};
use sluice_coupling::{Coupler, FluidView, NoCoupling};
use sluice_dem::{SubCycling, World};
use sluice_io::Scene;
use sluice_io::checkpoint::{Checkpoint, CheckpointError};
use sluice_io::output::{CsvSeries, OutputError, WriteHook, write_atomic_hooked};
use sluice_vof::TimeStepControl;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Columns of the diagnostics CSV of a DEM-only run, with units.
pub const DIAGNOSTICS: [(&str, &str); 7] = [
    ("t", "s"),
    ("steps", "1"),
    PARTICLE_DIAGNOSTICS[0],
    PARTICLE_DIAGNOSTICS[1],
    PARTICLE_DIAGNOSTICS[2],
    PARTICLE_DIAGNOSTICS[3],
    PARTICLE_DIAGNOSTICS[4],
];

/// The columns a coupled run adds after [`FLOW_DIAGNOSTICS`]: the DEM's sub-steps and
/// energies, the particles' largest speed, and the void fraction's smallest value and
/// the solid volume its floor ε_min moved to neighbouring cells.
pub const COUPLED_DIAGNOSTICS: [(&str, &str); 8] = [
    ("dem_steps", "1"),
    PARTICLE_DIAGNOSTICS[0],
    PARTICLE_DIAGNOSTICS[1],
    PARTICLE_DIAGNOSTICS[2],
    PARTICLE_DIAGNOSTICS[3],
    ("particle_max_speed", "m/s"),
    ("min_void_fraction", "1"),
    ("floor_moved_volume", "m3"),
];

/// The particles' part of a line of progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleProgress {
    /// DEM (sub-)steps so far.
    pub dem_steps: u64,
    /// Kinetic energy per particle (J).
    pub kinetic_energy_per_particle: f64,
    /// Largest particle speed (m/s).
    pub max_speed: f64,
}

/// One line of progress, reported at each output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// End time (s).
    pub end_time: f64,
    /// Steps so far: the fluid's, or the DEM's in a DEM-only run.
    pub steps: u64,
    /// The last step not shortened to meet an output time (s).
    pub dt: f64,
    /// What set it: a limit's name (`"advective"`, `"viscous"`, `"interface"`,
    /// `"capillary"`, `"coupling"`), `"max_dt"`, `"growth"` (at most ×1.2 a step) or
    /// `"DEM"` (a DEM-only run's own step).
    pub limit: &'static str,
    /// Largest speed (m/s): the fluid's, or the particles' in a DEM-only run.
    pub max_speed: f64,
    /// Relative change of the liquid volume since the start (`None` without a gas and
    /// a liquid).
    pub volume_drift: Option<f64>,
    /// The particles, if the run has them.
    pub particles: Option<ParticleProgress>,
    /// Wall-clock time so far (s).
    pub wall_s: f64,
}

/// A run of one scene (module docs).
pub struct Simulation {
    scene: Scene,
    plan: Plan,
    output_dir: PathBuf,
    fluid: Option<FluidPart>,
    particles: Option<ParticlePart>,
    coupler: Box<dyn Coupler>,
    diagnostics: CsvSeries,
    control: TimeStepControl,
    last_output: f64,
    /// The last fluid step taken (s); the scene's initial step before the first.
    last_dt: f64,
    /// The fluid's and the coupling's step limits of the current step (a kept buffer).
    limits: Vec<sluice_vof::DtLimit>,
    /// Simulated time between checkpoints (s), from `output.checkpoint_interval`.
    checkpoint_every: Option<f64>,
    /// Time of the last checkpoint written or restarted from (s).
    last_checkpoint: Option<f64>,
    /// The run records of the checkpoint restarted from, until the loop takes them.
    resumed: Option<RunMeta>,
    /// The last step not shortened to meet an output time, and what set it.
    last_free: (f64, &'static str),
    /// Where the wall time went.
    timings: Timings,
    /// The scene's largest physical fluid speed (m/s; 0 without a fluid): a run whose
    /// speed passes [`crate::speed_bound::UNSTABLE_FACTOR`] times it stops.
    physical_speed: f64,
    /// What every output and checkpoint write passes through.
    hook: WriteHook,
    /// The warnings given so far.
    watch: StepWatch,
}

/// A CSV series `name` in `output_dir`: opened anew (an earlier run's file removed), or
/// for a restart reopened with the rows after `keep_until` dropped.
pub(crate) fn fresh_csv(
    output_dir: &Path,
    name: &str,
    columns: &[(&str, &str)],
    restart: bool,
    keep_until: f64,
) -> Result<CsvSeries, RunError> {
    let path = output_dir.join(name);
    if restart {
        return Ok(CsvSeries::reopen(&path, columns, keep_until)?);
    }
    if path.exists() {
        std::fs::remove_file(&path).map_err(|e| OutputError::Io {
            path: path.clone(),
            source: e,
        })?;
    }
    Ok(CsvSeries::open(&path, columns)?)
}

impl Simulation {
    /// Builds the run of `scene` (from the file `origin`, for messages). Output goes to
    /// the scene's output directory, relative to the scene file; an earlier run's series
    /// there is replaced.
    pub fn new(scene: Scene, origin: &str) -> Result<Simulation, RunError> {
        Simulation::build(scene, origin, None, &Limits::default())
    }

    /// [`Simulation::new`] (`restart_from` `None`), [`Simulation::restart`] or
    /// [`Simulation::restart_from`] (`Some` checkpoint file) within `limits`: a scene
    /// whose memory estimate or output file count passes them is refused before
    /// anything the size of its grid or particle set is allocated.
    pub fn within(
        scene: Scene,
        origin: &str,
        restart_from: Option<&Path>,
        limits: &Limits,
    ) -> Result<Simulation, RunError> {
        Simulation::build(scene, origin, restart_from.map(Path::to_path_buf), limits)
    }

    /// Builds the run of `scene` continued from the checkpoint in its output directory
    /// ([`crate::flow_checkpoint_path`], written by an earlier run with
    /// `output.checkpoint_interval`): the fluid, the DEM world (contact history, fluid
    /// terms and clock included) and the coupling's state, the step counts and the
    /// time-step controller are restored, so the run goes on bit for bit as if it had
    /// not stopped; output and diagnostics rows written after the checkpoint's time are
    /// dropped and written again. The scene may change the end time and the output
    /// settings, not the kind of run, the grid, the interface scheme or the particle set
    /// (an error names the mismatch); any other scene key that differs from the scene
    /// the checkpoint records is refused with its name ([`crate::RESTART_MAY_CHANGE`]),
    /// as are a checkpoint of another program version and an end time before the
    /// checkpoint's. Every kind of run writes checkpoints: particles, one fluid or two,
    /// and both coupled.
    pub fn restart(scene: Scene, origin: &str) -> Result<Simulation, RunError> {
        let output_dir = scene.resolve_path(&scene.output.directory);
        Simulation::build(
            scene,
            origin,
            Some(crate::flow_checkpoint_path(&output_dir)),
            &Limits::default(),
        )
    }

    /// [`Simulation::restart`] from the checkpoint file `checkpoint` instead of the one
    /// in the output directory (later checkpoints are written to the output directory).
    pub fn restart_from(
        scene: Scene,
        origin: &str,
        checkpoint: &Path,
    ) -> Result<Simulation, RunError> {
        Simulation::build(
            scene,
            origin,
            Some(checkpoint.to_path_buf()),
            &Limits::default(),
        )
    }

    fn build(
        scene: Scene,
        origin: &str,
        restart_from: Option<PathBuf>,
        limits: &Limits,
    ) -> Result<Simulation, RunError> {
        let restart = restart_from.is_some();
        let plan = Plan::within(&scene, origin, limits)?;
        let has_fluid = plan.fluid != FluidModel::None;
        if !has_fluid && plan.dem.is_none() {
            return Err(RunError::scene_key(
                origin,
                "fluids",
                "neither a fluid nor particles: nothing to simulate; expected a liquid or a gas in fluids, or particles".into(),
            ));
        }
        let output_dir = scene.resolve_path(&scene.output.directory);
        std::fs::create_dir_all(&output_dir).map_err(|e| OutputError::Io {
            path: output_dir.clone(),
            source: e,
        })?;
        crate::leftovers::remove_leftovers(&output_dir);
        let kind = RunKind::of(has_fluid, plan.dem.is_some());
        let path = restart_from.unwrap_or_else(|| crate::flow_checkpoint_path(&output_dir));
        let loaded = if restart {
            let failed = |source| RunError::Checkpoint {
                path: path.clone(),
                source,
            };
            if !path.is_file() {
                return Err(RunError::NoCheckpoint { path });
            }
            let c = Checkpoint::read(&path).map_err(failed)?;
            let meta = read_run(&c, kind).map_err(failed)?;
            let record = read_scene(&c).map_err(failed)?;
            if let Some(r) = &record
                && r.version != VERSION
            {
                return Err(failed(CheckpointError::Record(format!(
                    "written by sluice {}; this is sluice {VERSION}, whose restart is bit for bit only from its own checkpoints (run without --restart to start anew)",
                    r.version
                ))));
            }
            // Checked before any part restores itself (and trims its series to the
            // checkpoint's time), so that a refused restart leaves every file as it was.
            if let Some(r) = &record {
                let keys = forbidden_changes(&r.json, &scene);
                if !keys.is_empty() {
                    return Err(RunError::SceneChanged { path, keys });
                }
            }
            // The run's time at the checkpoint: the fluid's, or a DEM-only run's clock.
            let time = if kind.has_fluid() {
                c.real("time")
            } else {
                crate::checkpoint::particles::saved_time(&c)
            }
            .map_err(failed)?;
            if scene.end_time < meta.output_time * (1.0 - 1e-12)
                || (kind.has_fluid() && scene.end_time < time * (1.0 - 1e-12))
            {
                return Err(RunError::EndBeforeCheckpoint {
                    end_time: scene.end_time,
                    checkpoint_time: time,
                    path: path.clone(),
                });
            }
            Some((c, meta, time))
        } else {
            None
        };
        let restore = loaded.as_ref().map(|(c, _, time)| Restore {
            checkpoint: c,
            path: &path,
            keep_until: *time,
        });
        let mut fluid = if has_fluid {
            Some(FluidPart::build(
                &scene,
                origin,
                &output_dir,
                restore,
                crate::build::formulation(&scene),
            )?)
        } else {
            None
        };
        let particles = match plan.dem {
            Some(_) => Some(ParticlePart::build(&scene, origin, &output_dir, restore)?),
            None => None,
        };
        let coupler: Box<dyn Coupler> = match (&mut fluid, &particles) {
            (Some(f), Some(p)) => {
                let mut c = crate::build::coupler(&scene, origin, f, p.world())?;
                match restore {
                    // The void fraction of the particles as they start, for the liquid
                    // volume and the output at t = 0 (the first step rebuilds it from
                    // the same positions).
                    None => {
                        c.to_fluid(p.world(), fluid_view(f.model()), scene.numerics.initial_dt)
                            .map_err(|e| coupling_failed(f, f64::NAN, None, e))?;
                        if let Some(eps) = c.void_fraction() {
                            f.set_initial_void_fraction(eps)?;
                        }
                    }
                    // The coupler's state of the checkpoint, and its ε in the fluid model
                    // (the next step's interface limit reads it).
                    Some(r) => {
                        let state =
                            read_coupler(r.checkpoint, f.grid()).map_err(|e| r.failed(e))?;
                        c.restore(&state).map_err(|e| r.refused(e))?;
                        if let Some(eps) = c.void_fraction() {
                            f.restore_void_fraction(eps).map_err(|e| r.refused(e))?;
                        }
                    }
                }
                c
            }
            _ => Box::new(NoCoupling),
        };
        let keep_until = restore.map_or(f64::NEG_INFINITY, |r| r.keep_until);
        let columns: Vec<(&str, &str)> = match (&fluid, &particles) {
            (Some(_), None) => FLOW_DIAGNOSTICS.to_vec(),
            (None, _) => DIAGNOSTICS.to_vec(),
            (Some(_), Some(_)) => FLOW_DIAGNOSTICS
                .iter()
                .chain(COUPLED_DIAGNOSTICS.iter())
                .copied()
                .collect(),
        };
        let diagnostics = fresh_csv(
            &output_dir,
            "diagnostics.csv",
            &columns,
            restart,
            keep_until,
        )?;
        let restored = restore.map(|r| r.keep_until);
        let resumed = loaded.as_ref().map(|(_, meta, _)| *meta);
        let physical_speed = fluid.as_ref().map_or(0.0, |f| {
            crate::speed_bound::physical_speed(&scene, f.model().flow().boundaries())
        });
        let dem_dt = particles.as_ref().map(|p| p.world().time_step());
        crate::step_watch::warn_of_step_count(&scene, physical_speed, dem_dt);
        Ok(Simulation {
            physical_speed,
            control: TimeStepControl::new(scene.numerics.max_dt, 1.2),
            last_dt: scene.numerics.initial_dt,
            limits: Vec::new(),
            checkpoint_every: scene.output.checkpoint_interval,
            last_output: restored.unwrap_or(f64::NAN),
            last_checkpoint: restored,
            resumed,
            last_free: (f64::NAN, "initial"),
            timings: Timings::new(),
            scene,
            plan,
            output_dir,
            fluid,
            particles,
            coupler,
            diagnostics,
            hook: WriteHook::none(),
            watch: StepWatch::default(),
        })
    }

    /// Every later write of the run's output — field and particle files, their `.pvd`
    /// collections, the diagnostics and probe series, the checkpoints — is admitted first
    /// by `hook` ([`sluice_io::output::OutputHook`]), which may fail it as a full disk
    /// would. A failed write stops the run with [`RunError::OutputFailed`] (or
    /// [`RunError::CheckpointFailed`]) naming the file; files written before stay whole.
    pub fn set_output_hook(&mut self, hook: WriteHook) {
        if let Some(f) = &mut self.fluid {
            f.set_hook(&hook);
        }
        if let Some(p) = &mut self.particles {
            p.set_hook(&hook);
        }
        self.diagnostics.set_hook(hook.clone());
        self.hook = hook;
    }

    /// What the run models.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The fluid solver (`None` in a DEM-only run).
    pub fn model(&self) -> Option<&FluidSolver> {
        self.fluid.as_ref().map(FluidPart::model)
    }

    /// The DEM world (`None` without particles).
    pub fn dem(&self) -> Option<&World> {
        self.particles.as_ref().map(ParticlePart::world)
    }

    /// The coupling between fluid and particles ([`NoCoupling`] unless the run has both).
    pub fn coupler(&self) -> &dyn Coupler {
        self.coupler.as_ref()
    }

    /// Where output goes.
    pub fn output_dir(&self) -> &Path {
        &self.output_dir
    }

    /// Time of the last checkpoint written or restarted from (s).
    pub fn last_checkpoint(&self) -> Option<f64> {
        self.last_checkpoint
    }

    /// Simulated time (s): the fluid's, or the DEM's in a DEM-only run.
    pub fn time(&self) -> f64 {
        match (&self.fluid, &self.particles) {
            (Some(f), _) => f.model().time(),
            (None, Some(p)) => p.world().time(),
            (None, None) => 0.0,
        }
    }

    /// The scene being run.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The last step not shortened to meet an output time (s) and what set it: a
    /// limit's name as in [`Progress::limit`] (`"initial"` before the first step).
    pub fn last_step(&self) -> (f64, &'static str) {
        self.last_free
    }

    /// Relative change of the liquid volume since the start (`None` without a gas and a
    /// liquid).
    pub fn volume_drift(&self) -> Option<f64> {
        self.fluid.as_ref().and_then(FluidPart::volume_drift)
    }

    /// Steps so far: the fluid's, or the DEM's in a DEM-only run.
    pub fn steps(&self) -> u64 {
        match (&self.fluid, &self.particles) {
            (Some(f), _) => f.model().flow().steps(),
            (None, Some(p)) => p.world().steps(),
            (None, None) => 0,
        }
    }

    /// Where this process's wall time went, and the range of its steps.
    pub fn timings(&self) -> &Timings {
        &self.timings
    }

    /// Runs to the scene's end time, writing output at each interval (and at t = 0 and
    /// the end), calling `progress` after each output.
    pub fn run(&mut self, mut progress: impl FnMut(&Progress)) -> Result<(), RunError> {
        self.run_with(RunControl::new().on_output(&mut progress))
            .map(|_| ())
    }

    /// Runs to the scene's end time as [`Simulation::run`] does, steered by `control`:
    /// its step callback after every step, its output callback after every output, and
    /// when its stop flag is set, a checkpoint of the step just finished (whatever
    /// `output.checkpoint_interval` says) and [`RunEnd::Stopped`]. Output stays at the
    /// last output time; [`Simulation::restart`] continues from the checkpoint bit for
    /// bit and writes the next output.
    pub fn run_with(&mut self, mut control: RunControl<'_>) -> Result<RunEnd, RunError> {
        let start = Instant::now();
        let end = self.scene.end_time;
        let interval = self.scene.output.interval;
        let mut last = None;
        let mut first;
        let mut k;
        // The output time the loop starts from.
        let start_output;
        if let Some(meta) = self.resumed.take() {
            // Continuing a checkpoint, written at or after an output time: that output
            // exists.
            self.control = TimeStepControl::new(self.scene.numerics.max_dt, 1.2)
                .with_previous(meta.previous_dt);
            first = false;
            start_output = meta.output_time;
            k = (start_output / interval * (1.0 + 1e-12)).floor() as u64 + 1;
            if start_output >= end * (1.0 - 1e-12) {
                return Ok(RunEnd::Done);
            }
        } else {
            start_output = 0.0;
            self.timed_output(None)?;
            // The first step is the scene's initial step; later ones follow the limits.
            self.control = TimeStepControl::new(self.scene.numerics.max_dt.min(self.last_dt), 1.2);
            first = true;
            k = 1;
        }
        // Checkpoints follow the output times (a DEM-only run's clock stops within half a
        // DEM step of them).
        let after = |t: f64, every: f64| (t / every * (1.0 + 1e-12)).floor() * every + every;
        let mut next_checkpoint = self.checkpoint_every.map(|e| after(start_output, e));
        loop {
            let target = (k as f64 * interval).min(end);
            if self.fluid.is_some() {
                while self.time() < target * (1.0 - 1e-12) {
                    let mut limits = std::mem::take(&mut self.limits);
                    self.fluid
                        .as_mut()
                        .expect("fluid")
                        .model_mut()
                        .limits(&mut limits);
                    limits.push(self.coupler.max_dt());
                    let max_dt = self.control.max_dt;
                    let mut dt = self.control.next(&limits);
                    if first {
                        self.control.max_dt = self.scene.numerics.max_dt;
                        first = false;
                    }
                    if target - self.time() < dt {
                        dt = target - self.time();
                    } else {
                        let limit = binding_limit(&limits, dt, max_dt);
                        self.last_free = (dt, limit);
                        self.timings.free_step(dt);
                        self.watch.free_step(self.time(), dt, limit);
                    }
                    self.limits = limits;
                    last = Some(self.advance(dt)?);
                    self.last_dt = dt;
                    self.timings.steps += 1;
                    control.step(self);
                    // A step that reached the output time stops after its output.
                    if control.stopping() && self.time() < target * (1.0 - 1e-12) {
                        return self.stop();
                    }
                }
            } else if self.particles.is_some() {
                // Step until the DEM time reaches the output time to within half a step.
                let dt = self.dem().expect("particles").time_step();
                self.last_free = (dt, "DEM");
                self.timings.free_step(dt);
                while self.time() < target - 0.5 * dt {
                    let t0 = Instant::now();
                    let (last_output, last_checkpoint) = (self.last_output, self.last_checkpoint);
                    self.particles
                        .as_mut()
                        .expect("particles")
                        .step(last_output, last_checkpoint)?;
                    self.timings.dem += t0.elapsed();
                    self.timings.steps += 1;
                    control.step(self);
                    if control.stopping() && self.time() < target - 0.5 * dt {
                        return self.stop();
                    }
                }
            }
            if let Some(p) = &self.particles {
                p.check_inside(self.last_output, self.last_checkpoint)?;
            }
            let max_speed = self.timed_output(last)?;
            // Asked to stop in the step that reached this output: the checkpoint of it.
            let stopping = control.stopping() && target < end;
            let due = next_checkpoint.is_some_and(|n| target >= n * (1.0 - 1e-12) || target >= end);
            if due || stopping {
                self.write_checkpoint(target)?;
            }
            if due {
                next_checkpoint = self.checkpoint_every.map(|e| after(target, e));
            }
            control.output(&self.progress(max_speed, start.elapsed()));
            if target >= end {
                return Ok(RunEnd::Done);
            }
            if stopping {
                return Ok(RunEnd::Stopped {
                    time: self.time(),
                    checkpoint: crate::flow_checkpoint_path(&self.output_dir),
                });
            }
            k += 1;
        }
    }

    /// Ends a run asked to stop: a checkpoint of the step just taken, after the last
    /// output (whose time the restart continues from).
    fn stop(&mut self) -> Result<RunEnd, RunError> {
        if let Some(p) = &self.particles {
            p.check_inside(self.last_output, self.last_checkpoint)?;
        }
        self.write_checkpoint(self.last_output)?;
        Ok(RunEnd::Stopped {
            time: self.time(),
            checkpoint: crate::flow_checkpoint_path(&self.output_dir),
        })
    }

    /// [`Simulation::write_output`], its wall time added to the output's.
    fn timed_output(&mut self, info: Option<StepSummary>) -> Result<f64, RunError> {
        let t0 = Instant::now();
        let speed = self.write_output(info);
        self.timings.output += t0.elapsed();
        speed.map_err(|e| match e {
            RunError::Output(source) => RunError::OutputFailed {
                time: self.time(),
                last_output: self.last_output,
                last_checkpoint: self.last_checkpoint,
                source,
            },
            e => e,
        })
    }

    /// The progress of the run after an output, `wall` into it.
    fn progress(&self, max_speed: f64, wall: Duration) -> Progress {
        Progress {
            time: self.time(),
            end_time: self.scene.end_time,
            steps: self.steps(),
            dt: self.last_free.0,
            limit: self.last_free.1,
            max_speed,
            volume_drift: self.volume_drift(),
            particles: self.particles.as_ref().map(|p| {
                let w = p.world();
                ParticleProgress {
                    dem_steps: w.steps(),
                    kinetic_energy_per_particle: w.kinetic_energy_per_particle(),
                    max_speed: w
                        .particles()
                        .velocities()
                        .iter()
                        .map(|v| v.norm())
                        .fold(0.0, f64::max),
                }
            }),
            wall_s: wall.as_secs_f64(),
        }
    }

    /// One step of `dt` seconds of a run with a fluid, in the order of the module docs.
    fn advance(&mut self, dt: f64) -> Result<StepSummary, RunError> {
        let fluid = self.fluid.as_mut().expect("a run with a fluid");
        let times = &mut self.timings;
        let mut clock = Instant::now();
        // The wall time since the last lap, added to `into`.
        let mut lap = |into: &mut Duration| {
            let now = Instant::now();
            *into += now - clock;
            clock = now;
        };
        if let Some(p) = &self.particles {
            let view = fluid_view(fluid.model());
            self.coupler
                .to_fluid(p.world(), view, dt)
                .map_err(|e| coupling_failed(fluid, self.last_output, self.last_checkpoint, e))?;
            lap(&mut times.coupling);
        }
        let step = fluid.model_mut().step(dt, &self.coupler.forcing());
        lap(&mut times.fluid);
        let summary = match step {
            Ok(s) if s.max_speed > crate::speed_bound::UNSTABLE_FACTOR * self.physical_speed => {
                return Err(RunError::Unstable {
                    time: fluid.model().time(),
                    step: fluid.model().flow().steps(),
                    speed: s.max_speed,
                    physical: self.physical_speed,
                    factor: crate::speed_bound::UNSTABLE_FACTOR,
                    dt,
                    last_output: self.last_output,
                    last_checkpoint: self.last_checkpoint,
                });
            }
            Ok(s) => {
                times.pressure += Duration::from_secs_f64(s.pressure_seconds);
                let max = self.scene.numerics.pressure.max_iterations;
                self.watch
                    .pressure(fluid.model().time(), s.pressure_iterations, max);
                s
            }
            Err(e) => {
                fluid.write_residuals(&e);
                return Err(RunError::Flow {
                    time: fluid.model().time(),
                    step: fluid.model().flow().steps(),
                    last_output: self.last_output,
                    last_checkpoint: self.last_checkpoint,
                    source: e,
                });
            }
        };
        if let Some(p) = &mut self.particles {
            let fail = |e| coupling_failed(fluid, self.last_output, self.last_checkpoint, e);
            self.coupler
                .to_particles(fluid_view(fluid.model()), p.world_mut(), dt)
                .map_err(fail)?;
            lap(&mut times.coupling);
            let (last_output, last_checkpoint) = (self.last_output, self.last_checkpoint);
            let world = p.world_mut();
            let stepped = world
                .set_time_step(dt, SubCycling::Allow)
                .and_then(|_| world.step());
            lap(&mut times.dem);
            if let Err(e) = stepped {
                return Err(p.stopped(last_output, last_checkpoint, e));
            }
            self.coupler
                .after_particles(p.world_mut(), dt)
                .map_err(fail)?;
            lap(&mut times.coupling);
        }
        Ok(summary)
    }

    /// Writes the checkpoint of the run at the output time `output_time` (s): the run's
    /// records, the fluid's, the particles' and the coupling's, in one file replaced
    /// atomically (the previous one stays until the new one is complete).
    fn write_checkpoint(&mut self, output_time: f64) -> Result<(), RunError> {
        let kind = RunKind::of(self.fluid.is_some(), self.particles.is_some());
        let mut c = Checkpoint::new();
        set_run(
            &mut c,
            RunMeta {
                kind,
                output_time,
                previous_dt: self.control.previous(),
            },
        );
        set_scene(&mut c, &self.scene);
        if let Some(f) = &self.fluid {
            f.checkpoint_into(&mut c);
        }
        if let Some(p) = &self.particles {
            p.checkpoint_into(&mut c);
        }
        if kind == RunKind::Coupled {
            set_coupler(&mut c, &self.coupler.state());
        }
        let path = crate::flow_checkpoint_path(&self.output_dir);
        let t0 = Instant::now();
        let dir = self.output_dir.join("checkpoint");
        let bytes = c.encode();
        std::fs::create_dir_all(&dir)
            .map_err(|source| OutputError::Io { path: dir, source })
            .and_then(|()| {
                write_atomic_hooked(&path, &self.hook, |w| {
                    w.write_all(&bytes).map_err(|source| OutputError::Io {
                        path: path.clone(),
                        source,
                    })
                })
            })
            .map_err(|source| RunError::CheckpointFailed {
                time: self.time(),
                path,
                last_checkpoint: self.last_checkpoint,
                source,
            })?;
        self.timings.output += t0.elapsed();
        self.last_checkpoint = Some(self.time());
        Ok(())
    }

    /// Writes every component's output and a diagnostics row; returns the largest speed
    /// (m/s) of [`Progress::max_speed`].
    fn write_output(&mut self, info: Option<StepSummary>) -> Result<f64, RunError> {
        let t = self.time();
        let mut row = vec![t];
        let mut max_speed = 0.0;
        let eps = self.coupler.void_fraction();
        if let Some(f) = &mut self.fluid {
            let steps = f.model().flow().steps() as f64;
            let (values, speed) =
                f.write_output(&self.scene.output.fields, eps, info, self.last_dt)?;
            row.push(steps);
            row.extend(values);
            max_speed = speed;
        }
        if let Some(p) = &mut self.particles {
            let (values, speed) = p.write_output(t)?;
            if self.fluid.is_some() {
                row.push(p.world().steps() as f64);
                row.extend(&values[..4]);
                row.push(speed);
                let vf = eps.map_or(1.0, |e| -e.par_max(|_, v| -v));
                row.push(vf);
                row.push(self.coupler.floor_moved_volume());
            } else {
                row.push(p.world().steps() as f64);
                row.extend(values);
                max_speed = speed;
            }
        }
        self.diagnostics.append(&row)?;
        self.last_output = t;
        Ok(max_speed)
    }
}

/// What the coupler reads of `model`.
fn fluid_view(model: &FluidSolver) -> FluidView<'_> {
    FluidView {
        flow: model.flow(),
        liquid_fraction: model.two_phase().map(|m| m.liquid_fraction()),
    }
}

/// The error of a failed coupling step.
fn coupling_failed(
    fluid: &FluidPart,
    last_output: f64,
    last_checkpoint: Option<f64>,
    source: sluice_coupling::CouplingError,
) -> RunError {
    RunError::Coupling {
        time: fluid.model().time(),
        step: fluid.model().flow().steps(),
        last_output,
        last_checkpoint,
        source: Box::new(source),
    }
}

//! What a caller steers a run with from outside the loop ([`RunControl`]: a stop flag
//! and a callback after every step), how the run ended ([`RunEnd`]), and where its wall
//! time went ([`Timings`]).

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crate::{Progress, Simulation};

/// Steering of [`Simulation::run_with`]: a flag that asks the run to stop (set from a
/// signal handler, another thread or the step callback), a callback after every step
/// (a fluid step, or a DEM step of a DEM-only run) that may read the simulation, and
/// one after every output.
#[derive(Default)]
pub struct RunControl<'a> {
    stop: Option<&'a AtomicBool>,
    on_step: Option<&'a mut dyn FnMut(&Simulation)>,
    on_output: Option<&'a mut dyn FnMut(&Progress)>,
}

impl<'a> RunControl<'a> {
    /// A run to its end time with no callbacks.
    pub fn new() -> RunControl<'a> {
        RunControl::default()
    }

    /// Stops the run after the step during which `flag` became true: the run writes a
    /// checkpoint of that step's state and returns [`RunEnd::Stopped`].
    pub fn stop_when(mut self, flag: &'a AtomicBool) -> RunControl<'a> {
        self.stop = Some(flag);
        self
    }

    /// Calls `f` after every step. It is called often (a DEM-only run steps at its
    /// microsecond stable step), so it should be cheap and throttle itself on the wall
    /// clock.
    pub fn on_step(mut self, f: &'a mut dyn FnMut(&Simulation)) -> RunControl<'a> {
        self.on_step = Some(f);
        self
    }

    /// Calls `f` after each output (and at t = 0 and the end), as [`Simulation::run`]
    /// calls its closure.
    pub fn on_output(mut self, f: &'a mut dyn FnMut(&Progress)) -> RunControl<'a> {
        self.on_output = Some(f);
        self
    }

    /// Whether the run was asked to stop.
    pub(crate) fn stopping(&self) -> bool {
        self.stop.is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// Reports a step.
    pub(crate) fn step(&mut self, sim: &Simulation) {
        if let Some(f) = self.on_step.as_mut() {
            f(sim);
        }
    }

    /// Reports an output.
    pub(crate) fn output(&mut self, p: &Progress) {
        if let Some(f) = self.on_output.as_mut() {
            f(p);
        }
    }
}

/// How [`Simulation::run_with`] ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEnd {
    /// The run reached its end time.
    Done,
    /// The stop flag was set: the run finished its step and wrote a checkpoint of it,
    /// from which [`Simulation::restart`] continues bit for bit; output stays at the last
    /// output time and the restarted run writes the next one.
    Stopped {
        /// Simulated time of the checkpoint (s).
        time: f64,
        /// The checkpoint file.
        checkpoint: PathBuf,
    },
}

/// Where a run's wall time went, component by component, with the range of the steps
/// it took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// The fluid steps: interface transport, momentum and the pressure projection
    /// ([`Timings::pressure`] included).
    pub fluid: Duration,
    /// Of [`Timings::fluid`], the pressure solves (the conjugate-gradient iterations,
    /// as the solver times them).
    pub pressure: Duration,
    /// The DEM steps (sub-cycled inside each fluid step in a coupled run).
    pub dem: Duration,
    /// The coupling: void fraction and drag coefficients, the gather to the particles
    /// and the reaction ([`sluice_coupling::Coupler`]).
    pub coupling: Duration,
    /// Writing VTK, CSV and checkpoint files.
    pub output: Duration,
    /// Steps taken by this process: the fluid's, or the DEM's in a DEM-only run.
    pub steps: u64,
    /// Smallest step not shortened to meet an output time (s; `+∞` before the first).
    pub dt_min: f64,
    /// Largest step (s; 0 before the first).
    pub dt_max: f64,
}

impl Timings {
    /// No time spent, no steps.
    pub(crate) fn new() -> Timings {
        Timings {
            dt_min: f64::INFINITY,
            ..Timings::default()
        }
    }

    /// Records a step of `dt` seconds that was not shortened to meet an output time.
    pub(crate) fn free_step(&mut self, dt: f64) {
        self.dt_min = self.dt_min.min(dt);
        self.dt_max = self.dt_max.max(dt);
    }
}

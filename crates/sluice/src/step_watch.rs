//! Warnings a run gives through `tracing` while it goes on: a time-step limit that cut
//! the step tenfold from one step to the next (a component's stability bound that
//! suddenly binds: a fast particle, a thin interface cell, an inlet starting), and a
//! pressure solve that needed at least half the iterations `numerics.pressure.
//! max_iterations` allows (the next harder step may not converge); and before a run,
//! an end time no run reaches at any stable step. The library only
//! emits the events; the `sluice` program's subscriber decides which are shown.

/// A fall of the free step by this factor or more from one step to the next is warned
/// of: the controller lets the step grow by at most 1.2 a step, so a tenfold fall is a
/// limit that changed by an order of magnitude within one step, not a drift.
pub const DT_FALL_FACTOR: f64 = 10.0;

/// A pressure solve that took this fraction of the allowed iterations or more is
/// warned of.
pub const PRESSURE_ITERATION_SHARE: f64 = 0.5;

/// A run estimated to take more steps than this is warned of before it starts: at the
/// 10⁴ steps a second of a small grid or bed on a workstation, 10⁹ steps are more than
/// a day of wall time.
pub const ABSURD_STEPS: f64 = 1e9;

/// The steps a run of `scene` takes to its end time at a stable step: the DEM's own
/// step `dem_dt` without a fluid; with one, the smallest of `numerics.max_dt` and the
/// advective step `cfl · Δx_min / u` at the scene's fastest physical speed `speed`
/// (free fall over the domain, the fastest inlet: [`crate::speed_bound`]).
pub fn step_count_estimate(scene: &sluice_io::Scene, speed: f64, dem_dt: Option<f64>) -> f64 {
    let dt = if scene.has_fluid() {
        let cells = scene.domain.cells;
        let h = (0..3)
            .filter(|&a| cells[a] > 1)
            .map(|a| scene.domain.size[a] / cells[a] as f64)
            .fold(f64::INFINITY, f64::min);
        let advective = if speed > 0.0 {
            scene.numerics.cfl * h / speed
        } else {
            f64::INFINITY
        };
        scene.numerics.max_dt.min(advective)
    } else {
        dem_dt.unwrap_or(f64::INFINITY)
    };
    scene.end_time / dt
}

/// The warning, naming `end_time`, when [`step_count_estimate`] passes
/// [`ABSURD_STEPS`].
pub fn absurd_step_warning(
    scene: &sluice_io::Scene,
    speed: f64,
    dem_dt: Option<f64>,
) -> Option<String> {
    let steps = step_count_estimate(scene, speed, dem_dt);
    (steps > ABSURD_STEPS).then(|| {
        format!(
            "end_time: {} s is about {steps:.1e} steps at a stable step of {:.3e} s, more than {ABSURD_STEPS:e} (days of wall time); expected a shorter end_time",
            crate::limits::number(scene.end_time),
            scene.end_time / steps
        )
    })
}

/// Emits [`absurd_step_warning`] through `tracing`.
pub(crate) fn warn_of_step_count(scene: &sluice_io::Scene, speed: f64, dem_dt: Option<f64>) {
    if let Some(w) = absurd_step_warning(scene, speed, dem_dt) {
        tracing::warn!("{w}");
    }
}

/// What the run has warned of so far, so that each warning is given when it first
/// arises and again only when it gets worse.
#[derive(Clone, Debug, Default)]
pub(crate) struct StepWatch {
    /// The last step not shortened to meet an output time (s).
    last_free: Option<f64>,
    /// The most pressure iterations warned of.
    warned_iterations: usize,
}

impl StepWatch {
    /// A free step of `dt` seconds set by the limit `limit` at time `time` (s).
    pub(crate) fn free_step(&mut self, time: f64, dt: f64, limit: &str) {
        if let Some(last) = self.last_free
            && dt * DT_FALL_FACTOR <= last
        {
            tracing::warn!(
                "t = {time:.6} s: the {limit} limit cut the time step {:.0}-fold in one step, from {last:.3e} s to {dt:.3e} s",
                last / dt
            );
        }
        self.last_free = Some(dt);
    }

    /// A pressure solve of `iterations` out of at most `max_iterations`, at `time` (s).
    pub(crate) fn pressure(&mut self, time: f64, iterations: usize, max_iterations: usize) {
        let share = iterations as f64 / max_iterations.max(1) as f64;
        if share >= PRESSURE_ITERATION_SHARE && iterations > self.warned_iterations {
            tracing::warn!(
                "t = {time:.6} s: the pressure solve needed {iterations} of the {max_iterations} iterations numerics.pressure.max_iterations allows ({:.0} %); a harder step may not converge (raise max_iterations, or use the Multigrid preconditioner)",
                100.0 * share
            );
            self.warned_iterations = iterations;
        }
    }
}

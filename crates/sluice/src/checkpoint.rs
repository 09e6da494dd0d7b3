//! Checkpoints of a run, one [`sluice_io::checkpoint::Checkpoint`] at
//! `OUTPUT/checkpoint/flow.ckpt` for every kind of run, from which a run restarted with
//! [`crate::Simulation::restart`] continues bit for bit:
//!
//! - the run: the format, its kind (a fluid, particles, or both coupled), the output
//!   time it was written at and the time-step controller's last step;
//! - the fluid (a run with one): [`sluice_vof::FlowState`] (γ, u, p, time, steps), the
//!   interface scheme and grid it was written for, the initial liquid volume, and for a
//!   two-phase coupled run the potential of the transport flux's fit, the warm start of
//!   its next solve ([`sluice_vof::TwoPhaseModel::flux_fit_potential`]);
//! - the particles (a run with them, [`particles`]): the DEM world's
//!   [`sluice_dem::world::WorldState`];
//! - the coupling (a run with both, [`coupling`]): the coupler's
//!   [`sluice_coupling::CouplerState`] — ε of the last step, the momentum still owed to
//!   the fluid, the last fluid velocity, the last step's report;
//! - the scene and the program version ([`scene`]), so that a restart under a changed
//!   scene names the keys that differ.
//!
//! A restart refuses, with the record and the reason, a checkpoint of another format,
//! another kind of run, another grid or interface scheme, or another particle set, and
//! one whose checksum holds but whose state no run can step from: a field or particle
//! entry that is not finite (named by record and index), a negative time, a void
//! fraction outside (0, 1], a radius that is not positive, or a step counter past
//! [`MAX_STEPS`], which would wrap.
//! Files of format 1 (fluid runs without particles, written before particles had
//! checkpoints) are read as fluid runs.

pub(crate) mod coupling;
pub(crate) mod info;
pub(crate) mod particles;
pub(crate) mod scene;

use std::path::{Path, PathBuf};

use sluice_io::checkpoint::{Checkpoint, CheckpointError};
use sluice_mesh::{CellField, FaceVelocity, Grid};
use sluice_vof::FlowState;

/// The checkpoint file of a run whose output goes to `output_dir` (every kind of run).
pub fn flow_checkpoint_path(output_dir: &Path) -> PathBuf {
    output_dir.join("checkpoint").join("flow.ckpt")
}

/// Format version of the run records (raised when they change meaning): 1 held a fluid
/// run without particles; 2 adds the run's kind and output time, the particles and the
/// coupling.
const FORMAT: u64 = 2;

/// What a run is made of, as its checkpoint records it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RunKind {
    /// A fluid (one or two) without particles.
    Fluid,
    /// Particles without a fluid.
    Particles,
    /// Particles and a fluid, coupled.
    Coupled,
}

/// The kinds by their code in the checkpoint, with their names for messages.
const KINDS: [(RunKind, &str); 3] = [
    (RunKind::Fluid, "a fluid run without particles"),
    (RunKind::Particles, "a DEM run without a fluid"),
    (RunKind::Coupled, "a run with particles and a fluid"),
];

impl RunKind {
    /// The kind of a run with (or without) a fluid and particles.
    pub(crate) fn of(fluid: bool, particles: bool) -> RunKind {
        match (fluid, particles) {
            (true, false) => RunKind::Fluid,
            (false, _) => RunKind::Particles,
            (true, true) => RunKind::Coupled,
        }
    }

    fn code(self) -> u64 {
        KINDS.iter().position(|k| k.0 == self).unwrap_or(0) as u64
    }

    fn name(self) -> &'static str {
        KINDS.iter().find(|k| k.0 == self).map_or("?", |k| k.1)
    }

    /// Whether the run has a fluid.
    pub(crate) fn has_fluid(self) -> bool {
        self != RunKind::Particles
    }
}

/// What a checkpoint holds of the run itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RunMeta {
    /// What the run is made of.
    pub kind: RunKind,
    /// The output time the checkpoint was written at (s): the last output of the run
    /// (a DEM-only run's clock stops within half a DEM step of it).
    pub output_time: f64,
    /// The controller's last step (s), the base of its growth bound.
    pub previous_dt: Option<f64>,
}

/// Sets the run records of `meta` in `c`.
pub(crate) fn set_run(c: &mut Checkpoint, meta: RunMeta) {
    c.set_integer("format", FORMAT);
    c.set_integer("run.kind", meta.kind.code());
    c.set_real("run.output_time", meta.output_time);
    c.set_real("control.previous_dt", meta.previous_dt.unwrap_or(f64::NAN));
}

/// The run records of `c`, checked against the scene's `kind` of run; errors name the
/// format or the mismatch.
pub(crate) fn read_run(c: &Checkpoint, kind: RunKind) -> Result<RunMeta, CheckpointError> {
    let bad = |m: String| Err(CheckpointError::Record(m));
    let format = c.integer("format")?;
    let (written, output_time) = match format {
        1 => (RunKind::Fluid, c.real("time")?),
        FORMAT => {
            let code = c.integer("run.kind")?;
            let Some(&(k, _)) = KINDS.get(code as usize) else {
                return bad(format!("run.kind {code} is not a kind of run"));
            };
            (k, c.real("run.output_time")?)
        }
        _ => {
            return bad(format!(
                "format {format}; this sluice reads checkpoints of format 1 and {FORMAT}"
            ));
        }
    };
    if written != kind {
        return bad(format!(
            "written by {}; the scene is {} (fluids, particles)",
            written.name(),
            kind.name()
        ));
    }
    if !(output_time.is_finite() && output_time >= 0.0) {
        return bad(format!(
            "the output time is {output_time} s; expected a finite time ≥ 0"
        ));
    }
    // NaN records a run that has taken no step yet; any other value is a step.
    let previous = c.real("control.previous_dt")?;
    if !(previous.is_nan() || previous.is_finite() && previous > 0.0) {
        return bad(format!(
            "'control.previous_dt' is {previous} s; expected a positive finite step (or NaN before the first)"
        ));
    }
    Ok(RunMeta {
        kind,
        output_time,
        previous_dt: previous.is_finite().then_some(previous),
    })
}

/// What a checkpoint holds of the fluid beyond the model state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FlowMeta {
    /// The interface scheme's name (`"algebraic"`, `"geometric"`, or
    /// [`crate::SINGLE_PHASE`] for one fluid), checked on restart.
    pub scheme: &'static str,
    /// The liquid volume at t = 0 (m³), for the drift report.
    pub volume0: f64,
}

/// The models a checkpoint records by their index: the two interface schemes and one
/// fluid without an interface.
const SCHEMES: [&str; 3] = ["algebraic", "geometric", crate::SINGLE_PHASE];

fn scheme_code(name: &str) -> u64 {
    SCHEMES
        .iter()
        .position(|&s| s == name)
        .map_or(99, |p| p as u64)
}

/// The name of the flux fit's potential ψ of a two-phase coupled run.
pub(crate) const FLUX_FIT_POTENTIAL: &str = "fluid.flux_fit_potential";

/// Sets the fluid records of `state` and `meta` in `c`.
pub(crate) fn set_flow(c: &mut Checkpoint, state: &FlowState, meta: FlowMeta) {
    c.set_integer("interface", scheme_code(meta.scheme));
    let cells = state.liquid_fraction.grid().cells();
    for (axis, n) in ["x", "y", "z"].iter().zip(cells) {
        c.set_integer(&format!("cells.{axis}"), n as u64);
    }
    c.set_real("time", state.time);
    c.set_integer("steps", state.steps);
    c.set_real("liquid_volume0", meta.volume0);
    c.set_field("liquid_fraction", &state.liquid_fraction);
    c.set_field("velocity.x", &state.velocity.x);
    c.set_field("velocity.y", &state.velocity.y);
    c.set_field("velocity.z", &state.velocity.z);
    c.set_field("pressure", &state.pressure);
}

/// The fluid state and meta data of checkpoint `c` for a run on `grid` with the
/// interface scheme `scheme`; errors name the record or the mismatch.
pub(crate) fn read_flow(
    c: &Checkpoint,
    grid: &Grid,
    scheme: &'static str,
) -> Result<(FlowState, FlowMeta), CheckpointError> {
    let bad = |m: String| Err(CheckpointError::Record(m));
    let cells = ["x", "y", "z"]
        .map(|a| c.integer(&format!("cells.{a}")).map(|n| n as usize))
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    if cells != grid.cells() {
        return bad(format!(
            "written for a grid of {cells:?} cells; the scene has {:?}",
            grid.cells()
        ));
    }
    let code = c.integer("interface")?;
    if code != scheme_code(scheme) {
        let written = SCHEMES.get(code as usize).copied().unwrap_or("an unknown");
        return bad(format!(
            "written by the {written} model; the scene asks for the {scheme} model (fluids, numerics.interface)"
        ));
    }
    let mut liquid_fraction = CellField::zeros(grid);
    c.finite_field_into("liquid_fraction", &mut liquid_fraction)?;
    let mut velocity = FaceVelocity::zeros(grid);
    c.finite_field_into("velocity.x", &mut velocity.x)?;
    c.finite_field_into("velocity.y", &mut velocity.y)?;
    c.finite_field_into("velocity.z", &mut velocity.z)?;
    let mut pressure = CellField::zeros(grid);
    c.finite_field_into("pressure", &mut pressure)?;
    let time = c.finite_real("time")?;
    if time < 0.0 {
        return bad(format!("'time' is {time} s; expected a time ≥ 0"));
    }
    let state = FlowState {
        time,
        steps: step_count("steps", c.integer("steps")?)?,
        liquid_fraction,
        velocity,
        pressure,
    };
    let volume0 = c.finite_real("liquid_volume0")?;
    if volume0 < 0.0 {
        return bad(format!(
            "'liquid_volume0' is {volume0} m³; expected a volume ≥ 0"
        ));
    }
    let meta = FlowMeta { scheme, volume0 };
    Ok((state, meta))
}

/// The largest step count a checkpoint may hold: 2⁵³, the last integer an f64 holds
/// exactly, since the diagnostics series write the count as a real (and a run of a
/// step a nanosecond would take 104 days to reach it). A count past it is a torn or
/// forged record, and one at `u64::MAX` would wrap on the next step.
pub(crate) const MAX_STEPS: u64 = 1 << 53;

/// `steps`, the step counter read from the record `name`, if it is at most
/// [`MAX_STEPS`].
pub(crate) fn step_count(name: &str, steps: u64) -> Result<u64, CheckpointError> {
    if steps > MAX_STEPS {
        return Err(CheckpointError::Record(format!(
            "'{name}' is {steps} steps, past 2^53 = {MAX_STEPS}; expected the step count of a run"
        )));
    }
    Ok(steps)
}

/// The checkpoint a run restarts from, handed to each part to restore itself.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Restore<'a> {
    /// The checkpoint.
    pub checkpoint: &'a Checkpoint,
    /// Its file, for messages.
    pub path: &'a Path,
    /// The run's time at the checkpoint (s): output written after it is dropped, to be
    /// written again.
    pub keep_until: f64,
}

impl Restore<'_> {
    /// The error of a checkpoint that cannot be used, with its path.
    pub(crate) fn failed(&self, source: CheckpointError) -> crate::RunError {
        crate::RunError::Checkpoint {
            path: self.path.to_path_buf(),
            source,
        }
    }

    /// The error of a well-formed checkpoint whose state a model refuses (γ outside
    /// [0, 1], a non-finite velocity): the checkpoint is at fault, not the scene.
    pub(crate) fn refused(&self, what: impl std::fmt::Display) -> crate::RunError {
        self.failed(CheckpointError::Record(format!(
            "the state it holds is refused: {what}"
        )))
    }
}

//! Checkpoints of a fluid run: the state of [`sluice_vof::FlowState`] (γ, u, p,
//! time, steps) with the time-step controller's last step and the initial liquid volume,
//! in a [`sluice_io::checkpoint::Checkpoint`] at `OUTPUT/checkpoint/flow.ckpt`. A run
//! restarted from it continues bit for bit.

use std::path::{Path, PathBuf};

use sluice_io::checkpoint::{Checkpoint, CheckpointError};
use sluice_mesh::{CellField, FaceVelocity, Grid};
use sluice_vof::FlowState;

/// The checkpoint file of a run whose output goes to `output_dir`.
pub fn flow_checkpoint_path(output_dir: &Path) -> PathBuf {
    output_dir.join("checkpoint").join("flow.ckpt")
}

/// Format version of the flow records (bumped when they change meaning).
const FORMAT: u64 = 1;

/// What a flow checkpoint holds beyond the model state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RunMeta {
    /// The interface scheme's name (`"algebraic"`, `"geometric"`, or
    /// [`crate::SINGLE_PHASE`] for one fluid), checked on restart.
    pub scheme: &'static str,
    /// The controller's last step (s), the base of its growth bound.
    pub previous_dt: Option<f64>,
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

/// The checkpoint of `state` and `meta`.
pub(crate) fn flow_checkpoint(state: &FlowState, meta: RunMeta) -> Checkpoint {
    let mut c = Checkpoint::new();
    c.set_integer("format", FORMAT);
    c.set_integer("interface", scheme_code(meta.scheme));
    let cells = state.liquid_fraction.grid().cells();
    for (axis, n) in ["x", "y", "z"].iter().zip(cells) {
        c.set_integer(&format!("cells.{axis}"), n as u64);
    }
    c.set_real("time", state.time);
    c.set_integer("steps", state.steps);
    c.set_real("control.previous_dt", meta.previous_dt.unwrap_or(f64::NAN));
    c.set_real("liquid_volume0", meta.volume0);
    c.set_field("liquid_fraction", &state.liquid_fraction);
    c.set_field("velocity.x", &state.velocity.x);
    c.set_field("velocity.y", &state.velocity.y);
    c.set_field("velocity.z", &state.velocity.z);
    c.set_field("pressure", &state.pressure);
    c
}

/// The state and meta data of checkpoint `c` for a run on `grid` with the interface
/// scheme `scheme`; errors name the record or the mismatch.
pub(crate) fn read_flow_checkpoint(
    c: &Checkpoint,
    grid: &Grid,
    scheme: &'static str,
) -> Result<(FlowState, RunMeta), CheckpointError> {
    let bad = |m: String| Err(CheckpointError::Record(m));
    let format = c.integer("format")?;
    if format != FORMAT {
        return bad(format!(
            "format {format}; this sluice reads flow checkpoints of format {FORMAT}"
        ));
    }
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
    c.field_into("liquid_fraction", &mut liquid_fraction)?;
    let mut velocity = FaceVelocity::zeros(grid);
    c.field_into("velocity.x", &mut velocity.x)?;
    c.field_into("velocity.y", &mut velocity.y)?;
    c.field_into("velocity.z", &mut velocity.z)?;
    let mut pressure = CellField::zeros(grid);
    c.field_into("pressure", &mut pressure)?;
    let previous = c.real("control.previous_dt")?;
    let state = FlowState {
        time: c.real("time")?,
        steps: c.integer("steps")?,
        liquid_fraction,
        velocity,
        pressure,
    };
    let meta = RunMeta {
        scheme,
        previous_dt: previous.is_finite().then_some(previous),
        volume0: c.real("liquid_volume0")?,
    };
    Ok((state, meta))
}

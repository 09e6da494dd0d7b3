//! The coupling's records of a checkpoint: the coupler's [`CouplerState`] under
//! `coupling.` — the void fraction ε of the last step (the next step's ε^n), the impulse
//! density still owed to the fluid and the last fluid velocity (face fields, three
//! components each), and the last step's report.

use sluice_coupling::void_fraction::VoidFractionInfo;
use sluice_coupling::{CouplerState, CouplingInfo};
use sluice_io::checkpoint::{Checkpoint, CheckpointError};
use sluice_mesh::{CellField, Grid, StaggeredVector};

/// The name of the void-fraction record.
const VOID_FRACTION: &str = "coupling.void_fraction";
/// The name of the report record.
const INFO: &str = "coupling.info";
/// The entries of the report record.
const INFO_LEN: usize = 9;

fn set_faces(c: &mut Checkpoint, name: &str, v: &StaggeredVector) {
    c.set_field(&format!("{name}.x"), &v.x);
    c.set_field(&format!("{name}.y"), &v.y);
    c.set_field(&format!("{name}.z"), &v.z);
}

/// The face field `name` of `c` on `grid`, if `c` has it.
fn faces(
    c: &Checkpoint,
    name: &str,
    grid: &Grid,
) -> Result<Option<StaggeredVector>, CheckpointError> {
    if !c.has(&format!("{name}.x")) {
        return Ok(None);
    }
    let mut v = StaggeredVector::zeros(grid);
    c.finite_field_into(&format!("{name}.x"), &mut v.x)?;
    c.finite_field_into(&format!("{name}.y"), &mut v.y)?;
    c.finite_field_into(&format!("{name}.z"), &mut v.z)?;
    Ok(Some(v))
}

/// Sets the coupling records of `state` in `c`.
pub(crate) fn set_coupler(c: &mut Checkpoint, state: &CouplerState) {
    if let Some(eps) = &state.void_fraction {
        c.set_field(VOID_FRACTION, eps);
    }
    if let Some(owed) = &state.owed {
        set_faces(c, "coupling.owed", owed);
    }
    if let Some(u) = &state.previous_velocity {
        set_faces(c, "coupling.previous_velocity", u);
    }
    let i = &state.info;
    let vf = &i.void_fraction;
    c.set_array(
        INFO,
        vec![
            vf.solid_volume,
            vf.moved_volume,
            vf.cells_at_floor as f64,
            vf.smallest_void_fraction,
            vf.floor_sweeps as f64,
            i.max_drag_rate,
            i.drag_on_fluid[0],
            i.drag_on_fluid[1],
            i.drag_on_fluid[2],
        ],
    );
}

/// The coupler state of the coupling records of `c`, on `grid`; errors name the
/// record, and the entry of a face field that is not finite or of a void fraction
/// outside (0, 1].
pub(crate) fn read_coupler(c: &Checkpoint, grid: &Grid) -> Result<CouplerState, CheckpointError> {
    let void_fraction = if c.has(VOID_FRACTION) {
        let mut eps = CellField::filled(grid, 1.0);
        c.finite_field_into(VOID_FRACTION, &mut eps)?;
        let mut outside = None;
        eps.for_each_interior(|i, e| {
            if outside.is_none() && !(e > 0.0 && e <= 1.0) {
                outside = Some((i, e));
            }
        });
        if let Some((i, e)) = outside {
            return Err(CheckpointError::Record(format!(
                "'{VOID_FRACTION}' is {e} in cell {i:?}; expected a void fraction in (0, 1]"
            )));
        }
        Some(eps)
    } else {
        None
    };
    let i = c.array(INFO, INFO_LEN)?;
    Ok(CouplerState {
        void_fraction,
        owed: faces(c, "coupling.owed", grid)?,
        previous_velocity: faces(c, "coupling.previous_velocity", grid)?,
        info: CouplingInfo {
            void_fraction: VoidFractionInfo {
                solid_volume: i[0],
                moved_volume: i[1],
                cells_at_floor: i[2] as usize,
                smallest_void_fraction: i[3],
                floor_sweeps: i[4] as usize,
            },
            max_drag_rate: i[5],
            drag_on_fluid: [i[6], i[7], i[8]],
        },
    })
}

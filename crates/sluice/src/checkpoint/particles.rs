//! The particles' records of a checkpoint: the arrays of the DEM world's
//! [`WorldState`] (its ids, kinematics, forces, fluid terms, contact lists with their
//! springs, walls and clock; see [`sluice_dem::world`]) under `particles.`, each as it
//! is, so that the restored world steps on bit for bit.

use sluice_dem::World;
use sluice_dem::world::WorldState;
use sluice_io::checkpoint::{Checkpoint, CheckpointError};

/// The prefix of the particle records.
const PREFIX: &str = "particles.";

/// Sets the particle records of `state` in `c`.
pub(crate) fn set_world(c: &mut Checkpoint, state: &WorldState) {
    for (name, v) in state.reals() {
        c.set_array(&format!("{PREFIX}{name}"), v.to_vec());
    }
    for (name, v) in state.integers() {
        c.set_integers(&format!("{PREFIX}{name}"), v.to_vec());
    }
}

/// The DEM clock (s) of the particle records of `c`: a DEM-only run's time.
pub(crate) fn saved_time(c: &Checkpoint) -> Result<f64, CheckpointError> {
    Ok(c.array(&format!("{PREFIX}clock"), 2)?[0])
}

/// Restores `world`, built from the scene, from the particle records of `c`; errors
/// name the record or what differs between the checkpoint's particles and the scene's
/// (their count, an id's radius or material, the walls), leaving `world` unchanged.
pub(crate) fn restore_world(c: &Checkpoint, world: &mut World) -> Result<(), CheckpointError> {
    let mut state = WorldState::new();
    for (name, v) in c.arrays_under(PREFIX) {
        state.set_reals(name, v.to_vec());
    }
    for (name, v) in c.integer_arrays_under(PREFIX) {
        state.set_integers(name, v.to_vec());
    }
    let n = world.particles().len();
    match state.particle_count() {
        None => Err(CheckpointError::Record(format!(
            "no record '{PREFIX}id': not a checkpoint of a run with particles"
        ))),
        Some(m) if m != n => Err(CheckpointError::Record(format!(
            "written for {m} particles; the scene has {n} (particles)"
        ))),
        Some(_) => world.restore_state(&state).map_err(|e| {
            CheckpointError::Record(format!("the particles do not fit the scene's: {e}"))
        }),
    }
}

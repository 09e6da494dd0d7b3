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
    check_state(c)?;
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

/// The particle records a restored world steps from, each of which must be finite: the
/// clock, the radii, the kinematics and the forces of the last step (a record the run
/// has not written, such as the fluid terms of a dry run, is skipped).
const FINITE: [&str; 17] = [
    "clock",
    "radius",
    "position",
    "velocity",
    "angular_velocity",
    "force",
    "torque",
    "external_force",
    "external_torque",
    "drag",
    "added_mass",
    "fluid_velocity",
    "fluid_impulse",
    "contacts.spring",
    "walls.history",
    "wall.displacement",
    "wall.velocity",
];

/// Refuses particle records the world could not step from, naming the record and the
/// entry: a non-finite entry of [`FINITE`], a radius that is not positive, a clock
/// before 0 or with a negative step, a step counter past
/// [`super::MAX_STEPS`].
fn check_state(c: &Checkpoint) -> Result<(), CheckpointError> {
    let bad = |m: String| Err(CheckpointError::Record(m));
    for name in FINITE {
        let name = format!("{PREFIX}{name}");
        if c.has(&name) {
            c.finite_array(&name, c.reals(&name)?.len())?;
        }
    }
    let radius = format!("{PREFIX}radius");
    if c.has(&radius)
        && let v = c.reals(&radius)?
        && let Some(k) = v.iter().position(|&r| r <= 0.0)
    {
        return bad(format!(
            "'{radius}'[{k}] is {} m; expected a positive radius",
            v[k]
        ));
    }
    let clock = format!("{PREFIX}clock");
    if c.has(&clock) {
        let t = c.array(&clock, 2)?;
        if t[0] < 0.0 || t[1] < 0.0 {
            return bad(format!(
                "'{clock}' is (time {} s, step {} s); expected a time and a step ≥ 0",
                t[0], t[1]
            ));
        }
    }
    let counters = format!("{PREFIX}counters");
    if c.has(&counters)
        && let Some(&steps) = c.integers(&counters)?.first()
    {
        super::step_count(&format!("{counters}[0]"), steps)?;
    }
    Ok(())
}

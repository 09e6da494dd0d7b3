//! World settings: gravity, skins, re-sorting, the initial-overlap and time-step
//! policies.

use crate::{DemError, TimeStepPolicy, Vec3};

/// What to do with particles overlapping at the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OverlapPolicy {
    /// Overlaps above 5 % of the smaller radius are an error listing the first pairs.
    Error,
    /// Push overlapping pairs apart (and out of walls) for at most `iterations` sweeps.
    Relax {
        /// Maximum number of relaxation sweeps.
        iterations: usize,
    },
}

/// The fraction of the smaller radius an initial overlap may reach.
pub const INITIAL_OVERLAP_TOLERANCE: f64 = 0.05;

/// World settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldParams {
    /// Gravity (m/s²), default (0, 0, −9.81).
    pub gravity: Vec3,
    /// Verlet skin as a fraction of the largest diameter (default 0.2).
    pub skin_fraction: f64,
    /// Skin of the contact list, the pairs the force pass walks, as a fraction of the
    /// Verlet skin, in (0, 1] (default 0.05; 1 walks the whole Verlet list). Results do
    /// not depend on it; a thinner skin walks fewer pairs but rebuilds the contact list
    /// (from the Verlet list, without a grid) more often.
    pub contact_skin_fraction: f64,
    /// Re-sort the particle storage by cell every this many list builds (0 = never;
    /// default 10).
    pub resort_interval: u64,
    /// Initial-overlap policy (default [`OverlapPolicy::Error`]).
    pub overlap_policy: OverlapPolicy,
    /// Time-step policy (default [`TimeStepPolicy::default`]: 0.2 of the Rayleigh time,
    /// 1/25 of the Hertz contact time at impacts of `max_impact_speed` = 1 m/s; raise
    /// that speed for faster impacts, see [`crate::World::set_time_step`]).
    pub time_step: TimeStepPolicy,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            skin_fraction: 0.2,
            contact_skin_fraction: 0.05,
            resort_interval: 10,
            overlap_policy: OverlapPolicy::Error,
            time_step: TimeStepPolicy::default(),
        }
    }
}

/// Checks that every field of a time-step policy is finite and positive.
pub(crate) fn check_policy(tp: &TimeStepPolicy) -> Result<(), DemError> {
    for (name, v) in [
        ("rayleigh_fraction", tp.rayleigh_fraction),
        ("contact_fraction", tp.contact_fraction),
        ("max_impact_speed", tp.max_impact_speed),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(DemError::InvalidParameter {
                name,
                value: v,
                reason: "must be finite and > 0",
            });
        }
    }
    Ok(())
}

//! Errors of sluice-dem. Every fallible operation returns [`DemError`]; nothing panics on
//! user input.

/// Everything that can go wrong when building or running a DEM world.
#[derive(Debug, thiserror::Error)]
pub enum DemError {
    /// A model keyword that is not in the keyword table.
    #[error("unknown {kind} model `{keyword}`; expected one of: {expected}")]
    UnknownKeyword {
        /// Which sub-model (normal, damping, tangential, rolling).
        kind: &'static str,
        /// The keyword given.
        keyword: String,
        /// The keywords accepted.
        expected: &'static str,
    },
    /// A combination of sub-models that is not implemented.
    #[error("unsupported combination: {0}")]
    Unsupported(String),
    /// A saved state ([`crate::world::WorldState`]) that does not fit the world it is
    /// restored into (another particle set, other walls) or is not a world's state.
    #[error("saved DEM state: {0}")]
    StateMismatch(String),
    /// A parameter outside its valid range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A material index that is not in the table.
    #[error("unknown material index {0}")]
    UnknownMaterial(usize),
    /// A particle id that is not (or no longer) in the world.
    #[error("unknown particle id {0}")]
    UnknownId(u64),
    /// The requested step exceeds the stable step and sub-cycling was not requested.
    #[error(
        "requested time step {requested:.4e} s exceeds the stable step {stable:.4e} s \
         (Rayleigh time {rayleigh:.4e} s, Hertz contact time {hertz:.4e} s at {speed} m/s); \
         lower the step, soften E, or request sub-cycling"
    )]
    TimeStepTooLarge {
        /// The step asked for (s).
        requested: f64,
        /// The stable step (s).
        stable: f64,
        /// Rayleigh time of the smallest particle (s).
        rayleigh: f64,
        /// Hertz contact time at the largest expected impact speed (s).
        hertz: f64,
        /// That impact speed (m/s).
        speed: f64,
    },
    /// Particles overlap at the start by more than the allowed fraction of a radius.
    #[error(
        "{count} particle pairs overlap by more than 5% of the smaller radius at the start; \
         first (id, id, overlap/radius): {first:?}; use OverlapPolicy::Relax to push them apart"
    )]
    InitialOverlap {
        /// Number of offending pairs.
        count: usize,
        /// The first few pairs: ids and overlap relative to the smaller radius.
        first: Vec<(u64, u64, f64)>,
    },
    /// A particle whose centre lies outside a containing wall: refused when the particle
    /// or the wall is added, and at the start of a run (after `particles_mut`).
    #[error(
        "particle {id} at ({x:.6}, {y:.6}, {z:.6}) m lies {distance:.3e} m outside wall {wall} \
         (its centre must be on the side the wall's normal points to)"
    )]
    OutsideWall {
        /// Particle id.
        id: u64,
        /// Position x (m).
        x: f64,
        /// Position y (m).
        y: f64,
        /// Position z (m).
        z: f64,
        /// Index of the wall.
        wall: usize,
        /// How far the centre lies outside the wall (m), [`crate::Wall::distance_outside`].
        distance: f64,
    },
    /// A non-finite position, velocity or angular velocity.
    #[error("non-finite {field} of particle {id} at step {step}")]
    NonFinite {
        /// Particle id.
        id: u64,
        /// `position`, `velocity`, `angular velocity`, `radius`…
        field: &'static str,
        /// Step counter when it was detected.
        step: u64,
    },
    /// A malformed STL file.
    #[error("STL {source_name}: {reason}")]
    Stl {
        /// File name or label.
        source_name: String,
        /// What is wrong.
        reason: String,
    },
    /// A malformed particle-state (CSV) file.
    #[error("{source_name}:{line}: {reason}")]
    Parse {
        /// File name or label.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// An I/O failure.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Random insertion could not place all the particles asked for.
    #[error("insertion placed {placed} of {requested} particles in {attempts} attempts")]
    InsertionFailed {
        /// Particles placed.
        placed: usize,
        /// Particles asked for.
        requested: usize,
        /// Attempts made.
        attempts: usize,
    },
}

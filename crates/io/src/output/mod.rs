//! Output for ParaView and plots: XML VTK files for cell fields (`.vti`) and particles
//! (`.vtp`), `.pvd` collections, and CSV time series.
//!
//! Every file is written to a temporary name in its directory and renamed over the
//! target ([`write_atomic`]), so a crash never leaves a half-written file and an
//! existing file is never truncated in place. CSV series are the exception by design:
//! they are appended to (rows already written are never rewritten), and a row that fails
//! to write is cut off again, so the file keeps its complete rows.
//!
//! Every writer takes a [`WriteHook`] (none by default) that admits each write first: a
//! test makes a chosen write fail as a full disk or a refused permission would.

mod atomic;
mod csv;
mod error;
mod fields;
mod hook;
mod particles;
mod pvd;
mod series;

pub use atomic::{write_atomic, write_atomic_hooked};
pub use csv::{CsvSeries, read_csv};
pub use error::OutputError;
pub use fields::{FieldData, write_fields_vti, write_fields_vti_hooked};
pub use hook::{OutputHook, WriteHook};
pub use particles::{ParticleData, write_particles_vtp, write_particles_vtp_hooked};
pub use pvd::PvdCollection;
pub use series::VtkSeries;

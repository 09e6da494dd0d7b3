//! Output for ParaView and plots: XML VTK files for cell fields (`.vti`) and particles
//! (`.vtp`), `.pvd` collections, and CSV time series.
//!
//! Every file is written to a temporary name in its directory and renamed over the
//! target ([`write_atomic`]), so a crash never leaves a half-written file and an
//! existing file is never truncated in place. CSV series are the exception by design:
//! they are appended to (rows already written are never rewritten).

mod atomic;
mod csv;
mod error;
mod fields;
mod particles;
mod pvd;
mod series;

pub use atomic::write_atomic;
pub use csv::{CsvSeries, read_csv};
pub use error::OutputError;
pub use fields::{FieldData, write_fields_vti};
pub use particles::{ParticleData, write_particles_vtp};
pub use pvd::PvdCollection;
pub use series::VtkSeries;

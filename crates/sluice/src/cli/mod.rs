//! The parts of the `sluice` program: its arguments, the subcommands, progress,
//! signals and the end-of-run summary.

pub mod args;
pub mod check;
pub mod progress;
pub mod run;
pub mod signals;
pub mod summary;

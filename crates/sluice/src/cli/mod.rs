//! The parts of the `sluice` program: its arguments, the subcommands, progress,
//! signals, the log subscriber and the end-of-run summary (a table and `summary.png`).

pub mod args;
pub mod check;
pub mod logging;
pub mod progress;
pub mod run;
pub mod signals;
pub mod summary;
pub mod summary_png;

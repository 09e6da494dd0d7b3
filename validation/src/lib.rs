//! The verification and validation cases of sluice and its benchmarks, as a library:
//! `cargo xtask validate` runs [`all_cases`] and `cargo xtask bench` runs
//! [`bench::all_benches`], and xtask writes their reports and draws their charts.
//!
//! A case is a function that runs a computation and returns [`Metric`]s. Each metric
//! carries its pass window, so the report says at a glance what was compared with what.
//! The cases are grouped by the crate they exercise (modules `mesh`, `dem`, `fluid`,
//! `interface`, `coupling`) and the cases of Li & Li (2017) (`cases`); each group keeps
//! its benchmarks in its own `bench` module.

pub mod bench;
mod case;
mod cases;
mod coupling;
mod dem;
mod fluid;
mod foam;
mod interface;
mod mesh;
mod metric;
pub mod paths;
mod reference;

pub use case::{Case, Mode, Outcome};
pub use metric::{Kind, Metric};
pub use sluice_plot::{Chart, Series};

/// Every registered case, grouped by crate.
pub fn all_cases() -> Vec<Case> {
    let mut all = Vec::new();
    all.extend(mesh::cases());
    all.extend(dem::cases());
    all.extend(fluid::cases());
    all.extend(interface::cases());
    all.extend(interface::drop::cases());
    all.extend(interface::bubble::cases());
    all.extend(coupling::cases());
    all.extend(coupling::fluidization::cases());
    all.extend(coupling::settling::cases());
    all.extend(coupling::stability::cases());
    all.extend(coupling::wet::cases());
    all.extend(cases::dam_break::cases());
    all.extend(cases::collision::cases());
    all.extend(cases::spout::cases());
    all
}

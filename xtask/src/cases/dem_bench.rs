//! Benchmarks of sluice-dem.

use crate::bench::BenchCase;

/// The DEM benchmarks.
pub fn benches() -> Vec<BenchCase> {
    Vec::new()
}

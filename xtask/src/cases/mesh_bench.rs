//! Benchmarks of sluice-mesh kernels.

use crate::bench::BenchCase;

/// The mesh benchmarks.
pub fn benches() -> Vec<BenchCase> {
    Vec::new()
}

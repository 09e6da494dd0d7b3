//! The benchmarks' types and timing helpers: each group registers its [`BenchCase`]s
//! (in its own `bench` module), and `cargo xtask bench` runs them with 1 and 2 threads
//! against a baseline measured in the same run.

use std::time::Instant;

/// One raw figure of a benchmark run, before thread speed-ups and baselines.
#[derive(Clone, Debug)]
pub struct Figure {
    /// What was run, e.g. `laplacian 2d-256²`.
    pub name: String,
    /// Problem size (cells, particles).
    pub size: f64,
    /// Work items per second.
    pub value: f64,
    /// Unit of `value`.
    pub unit: &'static str,
}

/// What a benchmark returns.
pub type BenchResult = Result<Vec<Figure>, String>;

/// A registered benchmark.
pub struct BenchCase {
    /// `group/name`, e.g. `mesh/laplacian`.
    pub name: &'static str,
    /// What it measures.
    pub description: &'static str,
    /// Runs the case (inside a local rayon pool of the thread count being measured).
    pub run: fn(quick: bool) -> BenchResult,
}

/// Every registered benchmark.
pub fn all_benches() -> Vec<BenchCase> {
    let mut b = Vec::new();
    b.extend(crate::mesh::bench::benches());
    b.extend(crate::dem::bench::benches());
    b.extend(crate::fluid::bench::benches());
    b.extend(crate::interface::bench::benches());
    b.extend(crate::coupling::bench::benches());
    b
}

/// Times `f` until at least `min_s` seconds and `min_reps` repetitions have passed,
/// and returns the median seconds per call over batches.
pub fn time_per_call(min_s: f64, min_reps: usize, mut f: impl FnMut()) -> f64 {
    f(); // warm up caches and lazy allocation
    let mut samples = Vec::new();
    let start = Instant::now();
    let mut reps = 0usize;
    while reps < min_reps || start.elapsed().as_secs_f64() < min_s {
        let t = Instant::now();
        f();
        samples.push(t.elapsed().as_secs_f64());
        reps += 1;
        if reps > 100_000 {
            break;
        }
    }
    samples.sort_by(|a, b| a.total_cmp(b));
    samples[samples.len() / 2]
}

/// CPU time of the calling thread (s), from Linux's `/proc/thread-self/schedstat` (its
/// first field is the time on the CPU in ns); `None` where that file does not exist.
/// Used to compare with other programs' CPU times on a shared machine, where wall time
/// also counts the time other jobs held the core.
pub fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

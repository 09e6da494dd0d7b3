//! The runner of `cargo xtask bench`: throughput figures of the hot kernels and whole steps, each
//! with 1 and 2 threads, with ratios against a baseline measured in the same run (the
//! machines are shared and noisy: compare ratios, not seconds).

use serde::Serialize;
use sluice_plot::{Chart, Series};
use sluice_validation::bench::time_per_call;

/// One throughput figure.
#[derive(Clone, Debug, Serialize)]
pub struct Throughput {
    /// What was run, e.g. `laplacian-apply 256x256`.
    pub name: String,
    /// Rayon threads used.
    pub threads: usize,
    /// Work items per second.
    pub value: f64,
    /// Unit, e.g. `cell-steps/s` or `particle-steps/s`.
    pub unit: String,
    /// Size of the problem (cells, particles) for cost-growth charts.
    pub size: f64,
    /// `value` divided by the same kernel's 1-thread value (1 for 1 thread).
    pub speedup: f64,
    /// `value` against the run's memory-bandwidth baseline, in items per streamed
    /// `f64` triad element: a machine-independent figure of merit.
    pub per_baseline: f64,
}

/// Runs `f` in a local rayon pool of `threads` threads.
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("rayon pool of {threads} threads: {e}"))?;
    Ok(pool.install(f))
}

/// The baseline: a STREAM-like triad `a = b + s·c` over 2²² doubles on one thread,
/// in triad elements per second.
pub fn baseline_triad() -> f64 {
    let n = 1 << 22;
    let b = vec![1.0f64; n];
    let c = vec![2.0f64; n];
    let mut a = vec![0.0f64; n];
    let s = std::hint::black_box(0.5);
    let t = time_per_call(0.5, 5, || {
        for ((a, b), c) in a.iter_mut().zip(&b).zip(&c) {
            *a = b + s * c;
        }
        std::hint::black_box(&mut a);
    });
    n as f64 / t
}

/// Charts of the benchmark figures: throughput against problem size, one series per
/// benchmark and thread count; figures whose unit ends in "against wall time" (an
/// error at the wall time of its run) are charted error against time.
pub fn bench_charts(figures: &[Throughput]) -> Vec<Chart> {
    let mut by_unit: std::collections::BTreeMap<String, Vec<&Throughput>> = Default::default();
    for f in figures {
        by_unit.entry(f.unit.clone()).or_default().push(f);
    }
    by_unit
        .into_iter()
        .map(|(unit, figs)| {
            // Accuracy-against-cost figures carry their run's wall time as the size, and
            // are grouped by method (the first word of the figure after the benchmark's
            // name), not by benchmark.
            let against_time = unit.ends_with("against wall time");
            let mut series: std::collections::BTreeMap<String, Vec<(f64, f64)>> =
                Default::default();
            for f in figs {
                let name = if against_time {
                    f.name.split_once(": ").map_or(f.name.as_str(), |p| p.1)
                } else {
                    f.name.as_str()
                };
                let kernel = name.split(' ').next().unwrap_or(name).to_string();
                series
                    .entry(format!("{kernel} ({} thr)", f.threads))
                    .or_default()
                    .push((f.size, f.value));
            }
            let mut stem = String::new();
            for c in unit.chars() {
                if c.is_ascii_alphanumeric() {
                    stem.push(c);
                } else if !stem.ends_with('_') {
                    stem.push('_');
                }
            }
            let stem = stem.trim_end_matches('_').to_string();
            Chart {
                name: if against_time {
                    format!("accuracy-{stem}")
                } else {
                    format!("throughput-{stem}")
                },
                title: if against_time {
                    unit.clone()
                } else {
                    format!("throughput ({unit})")
                },
                x_label: if against_time {
                    "wall time [s]".into()
                } else {
                    "problem size [items]".into()
                },
                y_label: unit.clone(),
                log: true,
                series: series
                    .into_iter()
                    .map(|(label, mut points)| {
                        points.sort_by(|a, b| a.0.total_cmp(&b.0));
                        Series {
                            label,
                            points,
                            line: true,
                        }
                    })
                    .collect(),
            }
        })
        .collect()
}

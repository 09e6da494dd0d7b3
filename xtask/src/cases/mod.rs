//! The cases and benchmarks, one module per crate.

pub mod case_collision;
pub mod case_dam_break;
pub mod case_spout;
pub mod coupling;
pub mod coupling_bench;
pub mod coupling_fluidization;
pub mod coupling_settling;
pub mod coupling_stability;
pub mod coupling_wet;
pub mod dem;
pub mod dem_bench;
pub mod dpmfoam;
pub mod fluid;
pub mod fluid_bench;
pub mod foam;
pub mod interface;
pub mod interface_bench;
pub mod interface_bubble;
pub mod interface_drop;
pub mod interfoam;
pub mod mesh;
pub mod mesh_bench;

use crate::bench::Throughput;
use crate::registry::{Chart, Series};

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

//! The cases and benchmarks, one module per crate.

pub mod dem;
pub mod dem_bench;
pub mod fluid;
pub mod fluid_bench;
pub mod interface;
pub mod interface_drop;
pub mod interfoam;
pub mod mesh;
pub mod mesh_bench;

use crate::bench::Throughput;
use crate::registry::{Chart, Series};

/// Charts of the benchmark figures: throughput against problem size, one series per
/// benchmark and thread count.
pub fn bench_charts(figures: &[Throughput]) -> Vec<Chart> {
    let mut by_unit: std::collections::BTreeMap<String, Vec<&Throughput>> = Default::default();
    for f in figures {
        by_unit.entry(f.unit.clone()).or_default().push(f);
    }
    by_unit
        .into_iter()
        .map(|(unit, figs)| {
            let mut series: std::collections::BTreeMap<String, Vec<(f64, f64)>> =
                Default::default();
            for f in figs {
                let kernel = f.name.split(' ').next().unwrap_or(&f.name).to_string();
                series
                    .entry(format!("{kernel} ({} thr)", f.threads))
                    .or_default()
                    .push((f.size, f.value));
            }
            Chart {
                name: format!("throughput-{}", unit.replace(['/', ' '], "_")),
                title: format!("throughput ({unit})"),
                x_label: "problem size [items]".into(),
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

//! `summary.png`: the run's diagnostics against time in its output directory — the
//! liquid volume, the kinetic energy, the largest fluid and particle speeds, the step
//! and every probe — each series divided by its largest magnitude (given in the legend)
//! so that quantities of any unit share one chart and their histories can be compared.

use std::path::{Path, PathBuf};

use sluice::io::output::read_csv;
use sluice_plot::{Chart, Series, draw};

/// The diagnostics columns drawn, by name (those a run does not write are skipped).
const DRAWN: [&str; 6] = [
    "liquid_volume",
    "kinetic_energy",
    "max_speed",
    "particle_max_speed",
    "dt",
    "min_void_fraction",
];

/// `name [unit]` of a CSV header cell.
fn split_header(cell: &str) -> (&str, &str) {
    match cell.split_once(" [") {
        Some((n, u)) => (n, u.trim_end_matches(']')),
        None => (cell, ""),
    }
}

/// The series of the columns of `path` that `keep` accepts, each against the first
/// column (the time) and divided by its largest magnitude; all-zero columns are left
/// out.
fn series_of(path: &Path, keep: impl Fn(&str) -> bool) -> Result<Vec<Series>, String> {
    let (header, rows) = read_csv(path).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for (c, cell) in header.iter().enumerate().skip(1) {
        let (name, unit) = split_header(cell);
        if !keep(name) {
            continue;
        }
        let scale = rows
            .iter()
            .filter_map(|r| r.get(c))
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if scale == 0.0 || !scale.is_finite() {
            continue;
        }
        let unit = if unit == "1" {
            String::new()
        } else {
            format!(" {unit}")
        };
        out.push(Series {
            label: format!("{name} / {scale:.3e}{unit}"),
            points: rows
                .iter()
                .filter_map(|r| Some((r[0], r.get(c)? / scale)))
                .collect(),
            line: true,
        });
    }
    Ok(out)
}

/// Draws `summary.png` into `output_dir` from its `diagnostics.csv` (and `probes.csv`
/// when there is one); returns the file written.
pub fn write_summary_png(output_dir: &Path) -> Result<PathBuf, String> {
    let mut series = series_of(&output_dir.join("diagnostics.csv"), |n| DRAWN.contains(&n))?;
    let probes = output_dir.join("probes.csv");
    if probes.is_file() {
        series.extend(series_of(&probes, |_| true)?);
    }
    let chart = Chart {
        name: "summary".into(),
        title: "run diagnostics, each over its largest magnitude".into(),
        x_label: "t [s]".into(),
        y_label: "value / largest magnitude [1]".into(),
        log: false,
        series,
    };
    let path = output_dir.join("summary.png");
    draw(&chart, &path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

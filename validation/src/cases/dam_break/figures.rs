//! The three-phase dam break's figures: the fronts against the stored full run, the
//! regression figures, the stored CSV and the charts.

use super::*;

/// This code's own full run, stored: the regression reference of the quick run.
pub(super) const STORED: &str = include_str!("../../../sluice_dam_break_3phase_full.csv");

/// The points of `series` at the stored T grid (0, 0.1, …, 3).
pub(super) fn on_stored_grid(series: &[(f64, f64)]) -> Vec<(f64, f64)> {
    (0..=30)
        .map(|k| {
            let t = 0.1 * k as f64;
            (t, interp(series, t))
        })
        .collect()
}

/// The first T at which the front reaches Z = `z`, interpolated (the last T if never).
pub(super) fn arrival(front: &[(f64, f64)], z: f64) -> f64 {
    front
        .windows(2)
        .find(|w| w[0].1 < z && w[1].1 >= z)
        .map_or(front.last().map_or(0.0, |p| p.0), |w| {
            w[0].0 + (z - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0)
        })
}

/// The stored full run: for each grid (mm), the (T, Z) fronts with and without beads.
pub(super) struct Stored {
    pub(super) rows: Vec<[f64; 4]>,
}

impl Stored {
    pub(super) fn parse() -> Result<Stored, String> {
        let rows = Table::parse("sluice_dam_break_3phase_full.csv", STORED)?
            .numbers()?
            .into_iter()
            .map(|r| [r[0], r[1], r[2], r[3]])
            .collect();
        Ok(Stored { rows })
    }

    /// The (T, Z) front of grid `mm`, with beads (column 2) or without (column 3).
    pub(super) fn front(&self, mm: f64, beads: bool) -> Vec<(f64, f64)> {
        let c = if beads { 2 } else { 3 };
        self.rows
            .iter()
            .filter(|r| (r[0] - mm).abs() < 1e-9)
            .map(|r| (r[1], r[c]))
            .collect()
    }
}

/// The regression figures: the front with beads against this code's stored full run.
///
/// The window comes from the spread across grids stored with the reference: the 10 mm
/// front differs from the 5 mm front by a mean |ΔZ| s (the quick run's grid error). The
/// 10 mm run must stay within 1.5 s of the stored 5 mm front, so a change of the code
/// that moves its answer by half its own grid error fails; the 5 mm run (full mode)
/// within 0.5 s, half the difference the grid makes. The arrival time at Z = 3 is held
/// to the same shares of its own 10-to-5 mm spread, but never tighter than 0.02 in T:
/// one fluid step (Δt ≤ 1 ms, T = t √(2g/a) = 19.8 t), the resolution of the arrival.
pub(super) fn regression(runs: &[(TankRun, TankRun)]) -> Result<Vec<Metric>, String> {
    let stored = Stored::parse()?;
    let (fine, coarse) = (stored.front(5.0, true), stored.front(10.0, true));
    if fine.is_empty() || coarse.is_empty() {
        return Ok(vec![Metric::new(
            Kind::Regression,
            "stored full run",
            f64::NAN,
            "1",
            "validation/sluice_dam_break_3phase_full.csv holds no 5 mm and 10 mm fronts: run the full mode and store its table",
        )]);
    }
    let spread = mean_deviation(&coarse, &fine, 0.0, T_FRONT_MAX);
    let arrival_spread = (arrival(&coarse, 3.0) - arrival(&fine, 3.0)).abs();
    let mut out = Vec::new();
    let src = "REGRESSION against this code's stored full run (validation/sluice_dam_break_3phase_full.csv), not experimental data";
    for (_, beads) in runs {
        let mm = beads.cell * 1e3;
        let share = if (mm - 10.0).abs() < 1e-9 { 1.5 } else { 0.5 };
        let dev = mean_deviation(&beads.front, &fine, 0.0, T_FRONT_MAX);
        out.push(
            Metric::new(
                Kind::Regression,
                format!("{mm} mm, beads: mean |Z − stored 5 mm front|, T ≤ 3"),
                dev,
                "1",
                format!("{src}; window {share} × the stored 10-to-5 mm spread {spread:.4}"),
            )
            .reference(if share > 1.0 { spread } else { 0.0 })
            .upper(share * spread),
        );
        let t3 = arrival(&beads.front, 3.0);
        let t3_ref = arrival(&fine, 3.0);
        out.push(
            Metric::new(
                Kind::Regression,
                format!("{mm} mm, beads: T at Z = 3 against the stored 5 mm run"),
                t3,
                "1",
                format!(
                    "{src}; window ± {share} × the stored 10-to-5 mm spread {arrival_spread:.4}"
                ),
            )
            .reference(t3_ref)
            .lower(t3_ref - share * arrival_spread.max(0.02))
            .upper(t3_ref + share * arrival_spread.max(0.02)),
        );
    }
    Ok(out)
}

/// Writes the fronts of a full run on the stored T grid, the table that
/// `validation/sluice_dam_break_3phase_full.csv` holds, to
/// `validation/sluice_dam_break_3phase_full.csv` under the target directory.
pub(super) fn store(runs: &[(TankRun, TankRun)]) -> Result<(), String> {
    let mut s = String::from("grid_mm,T,Z_beads,Z_no_beads\n");
    for (free, beads) in runs {
        for (b, f) in on_stored_grid(&beads.front)
            .iter()
            .zip(on_stored_grid(&free.front))
        {
            s.push_str(&format!(
                "{},{:.1},{:.5},{:.5}\n",
                beads.cell * 1e3,
                b.0,
                b.1,
                f.1
            ));
        }
    }
    let dir = crate::paths::target_dir().join("validation");
    std::fs::create_dir_all(&dir).map_err(e)?;
    std::fs::write(dir.join("sluice_dam_break_3phase_full.csv"), s).map_err(e)
}

/// The charts: fronts, heights, particle front, snapshots.
pub(super) fn charts(
    runs: &[(TankRun, TankRun)],
    stiff: Option<&TankRun>,
    front_ref: &[(f64, f64)],
    height_ref: &[(f64, f64)],
) -> Vec<Chart> {
    let mut front = Vec::new();
    let mut height = Vec::new();
    let mut pfront = Vec::new();
    for (free, beads) in runs {
        let mm = beads.cell * 1e3;
        for (what, r) in [("beads", beads), ("no beads", free)] {
            front.push(Series {
                label: format!("{mm} mm, {what}"),
                points: r.front.iter().copied().filter(|p| p.0 <= 4.0).collect(),
                line: true,
            });
            height.push(Series {
                label: format!("{mm} mm, {what}"),
                points: r.height.iter().copied().filter(|p| p.0 <= 4.0).collect(),
                line: true,
            });
        }
        pfront.push(Series {
            label: format!("{mm} mm, E = {E_SOFT:.0e} Pa"),
            points: beads.particle_front.clone(),
            line: true,
        });
    }
    if let Some(r) = stiff {
        front.push(Series {
            label: format!("{} mm, beads, E = {E_PAPER:.0e} Pa", r.cell * 1e3),
            points: r.front.clone(),
            line: true,
        });
        pfront.push(Series {
            label: format!("{} mm, E = {E_PAPER:.0e} Pa", r.cell * 1e3),
            points: r.particle_front.clone(),
            line: true,
        });
    }
    front.push(Series {
        label: "Martin & Moyce 1952 (no beads)".into(),
        points: front_ref.to_vec(),
        line: false,
    });
    height.push(Series {
        label: "Martin & Moyce 1952 (no beads)".into(),
        points: height_ref.iter().copied().filter(|p| p.0 <= 4.0).collect(),
        line: false,
    });
    let mut charts = vec![
        Chart {
            name: "front".into(),
            title: "three-phase dam break: water front".into(),
            x_label: "T = t √(2g/a)".into(),
            y_label: "Z = x/a".into(),
            log: false,
            series: front,
        },
        Chart {
            name: "height".into(),
            title: "three-phase dam break: water height at the back wall".into(),
            x_label: "τ = t √(g/a)".into(),
            y_label: "H = h/(2a)".into(),
            log: false,
            series: height,
        },
        Chart {
            name: "particle-front".into(),
            title: "three-phase dam break: largest bead x".into(),
            x_label: "t [s]".into(),
            y_label: "x [m]".into(),
            log: false,
            series: pfront,
        },
    ];
    if let Some((_, finest)) = runs.last() {
        for s in &finest.snapshots {
            charts.push(Chart {
                name: format!("snapshot-{:03.0}ms", s.time * 1e3),
                title: format!(
                    "t = {} s, {} mm: beads (x, z) and the free surface at y = 0.05 m",
                    s.time,
                    finest.cell * 1e3
                ),
                x_label: "x [m]".into(),
                y_label: "z [m]".into(),
                log: false,
                series: vec![
                    Series {
                        label: "beads".into(),
                        points: s.beads.clone(),
                        line: false,
                    },
                    Series {
                        label: "γ = ½".into(),
                        points: s.surface.clone(),
                        line: false,
                    },
                    // The tank's corners, so every snapshot has the same axes.
                    Series {
                        label: "tank".into(),
                        points: vec![(0.0, 0.0), (TANK[0], 0.0), (TANK[0], 0.2), (0.0, 0.2)],
                        line: false,
                    },
                ],
            });
        }
    }
    charts
}

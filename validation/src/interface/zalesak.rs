//! Zalesak's slotted disc in solid-body rotation: the shape error after one turn and
//! the conservation and bounds of γ, with both interface schemes.

use super::*;

/// Zalesak's disc: radius 0.15 at (0.5, 0.75), a slot 0.05 wide from the bottom of the
/// disc up to z = 0.85.
pub(super) fn slotted_disc(g: &Grid) -> CellField {
    let (c, r, half_w, top) = ([0.5, 0.75], 0.15, 0.025, 0.85_f64);
    fractions(g, |x| {
        let d = r * r - (x - c[0]).powi(2);
        if d <= 0.0 {
            return Vec::new();
        }
        let (lo, hi) = (c[1] - d.sqrt(), c[1] + d.sqrt());
        if (x - c[0]).abs() < half_w {
            vec![(top.max(lo), hi)]
        } else {
            vec![(lo, hi)]
        }
    })
}

pub(super) fn zalesak(mode: Mode) -> Result<Outcome, String> {
    let sizes: &[usize] = match mode {
        Mode::Quick => &[50, 100],
        Mode::Full => &[50, 100, 200],
    };
    // Solid-body rotation about (0.5, 0.5), Ω = 1: one revolution in 2π.
    let psi = |x: f64, z: f64| -0.5 * ((x - 0.5).powi(2) + (z - 0.5).powi(2));
    let t_end = 2.0 * PI;
    let mut metrics = Vec::new();
    let mut series: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    for &n in sizes {
        let g = grid(n)?;
        let b = open_box(&g)?;
        let base = stream_flux(&g, psi);
        let gamma0 = slotted_disc(&g);
        let area = gamma0.interior_sum() * g.cell_volume() / g.h(Axis::Y);
        let mut ss = schemes(&g)?;
        let dt = step_limit(&base, 0.5, &[ss[0].as_ref(), ss[1].as_ref()]);
        let mut e1 = [0.0; 2];
        for (s, scheme) in ss.iter_mut().enumerate() {
            let name = scheme.name();
            let r = run(
                scheme.as_mut(),
                &gamma0,
                &b,
                &base,
                |_| 1.0,
                t_end,
                dt,
                Stepping::Uniform,
            )?;
            let tag = format!("{name}-{n}");
            metrics.push(Metric::info(
                format!("{tag}-E1"),
                r.e1,
                "1",
                "E1 = Σ|γ − γ₀|h² after one revolution (γ₀ the initial fractions)",
            ));
            metrics.push(Metric::info(
                format!("{tag}-E1-relative"),
                r.e1 / area,
                "1",
                "E1 / disc area",
            ));
            metrics.extend(run_metrics(&tag, &r));
            series[s].push((n as f64, r.e1));
            e1[s] = r.e1;
        }
        metrics.push(
            Metric::new(
                Kind::Regression,
                format!("geometric-over-algebraic-E1-{n}"),
                e1[0] / e1[1],
                "1",
                "E1 ratio: the geometric scheme keeps the slot's corners, so at most the algebraic error",
            )
            .upper(1.0),
        );
    }
    let orders = |pts: &[(f64, f64)]| -> Vec<f64> {
        pts.windows(2)
            .map(|w| (w[0].1 / w[1].1).ln() / (w[1].0 / w[0].0).ln())
            .collect()
    };
    for (s, name) in ["geometric", "algebraic"].iter().enumerate() {
        for (w, o) in series[s].windows(2).zip(orders(&series[s])) {
            metrics.push(Metric::info(
                format!("{name}-order-{}-{}", w[0].0, w[1].0),
                o,
                "1",
                "log(E1 coarse / E1 fine) / log(N fine / N coarse)",
            ));
        }
    }
    let chart = Chart {
        name: "zalesak-e1".into(),
        title: "Zalesak slotted disc, one revolution: E1".into(),
        x_label: "cells across the domain N".into(),
        y_label: "E1 = Σ|γ − γ₀| h²".into(),
        log: true,
        series: scheme_series(&series),
    };
    Ok(Outcome {
        metrics,
        charts: vec![chart],
    })
}

//! The drop's robustness: its slide off the grid-symmetric position in the closed box,
//! and the stability sweep over Laplace numbers with CSF and height-function curvature.

use super::*;

/// The whole drop in the closed no-slip box for the full run: the figures of its slide
/// off the grid-symmetric position, which the mirrors of Basilisk's set-up prevent.
pub(super) fn closed_box_drift(n: usize, t_end: f64, label: &str) -> Result<Vec<Metric>, String> {
    let r = run_ok(
        n,
        false,
        Placement::Centre,
        CurvatureMethod::HeightFunction,
        t_end,
    )?;
    let what = format!(
        "{label}, {}, height functions",
        Placement::Centre.describe()
    );
    Ok(vec![
        Metric::info(
            "hf-closed-box-spurious-velocity-min-over-run",
            r.min_speed.0,
            "√(σ/ρD)",
            format!(
                "{what}: the smallest of the per-step largest |u|, at t = {:.2} √(ρD³/σ)",
                r.min_speed.1
            ),
        ),
        Metric::info(
            "hf-closed-box-spurious-velocity",
            r.max_speed_end,
            "√(σ/ρD)",
            format!(
                "{what}: largest |u| at the end. Nothing pins this drop; its grid-symmetric position is an unstable equilibrium of the discrete force (the growth rate scales as 1/μ, 0.36 per capillary time at La = 12 000, 0.13 at La = 1 200), so after the decay it slides and the currents rise again"
            ),
        ),
        Metric::info(
            "hf-closed-box-centroid-shift",
            r.centroid_shift,
            "cells",
            format!("{what}: how far the centroid moved over the run"),
        ),
    ])
}

/// The stability sweep: the 2-D drop at La = 12 000, 1.2e5, 1.2e6 with CSF and HF for
/// 5 capillary times `√(ρD³/σ)`: bounded (the largest speed at the end) or failed (the
/// program's error, or a speed above [`BLOW_UP`]).
pub(super) fn stability_sweep() -> Result<(Vec<Metric>, Chart), String> {
    let t_end = 5.0 * D.powf(1.5);
    let mut metrics = Vec::new();
    let mut series = Vec::new();
    for (tag, method) in [
        ("csf", CurvatureMethod::default()),
        ("hf", CurvatureMethod::HeightFunction),
    ] {
        let mut points = Vec::new();
        for la in [12_000.0, 1.2e5, 1.2e6] {
            let r = run(32, false, Placement::Corner, method, t_end, la)?;
            let verdict = match &r.failure {
                Some(f) => format!("FAILED at t = {:.3} after {} steps: {f}", r.time, r.steps),
                None => format!(
                    "bounded to t = {:.3} ({} steps), largest |u| over the run {:.3e}",
                    r.time, r.steps, r.max_speed
                ),
            };
            metrics.push(Metric::info(
                format!("stability-{tag}-la-{la:e}"),
                if r.failure.is_some() { -1.0 } else { r.max_speed_end },
                "√(σ/ρD)",
                format!("La = {la:e}, {tag}, 32², 5 capillary times: {verdict} (value: largest |u| at the end, −1 = failed)"),
            ));
            points.push((la, r.max_speed.max(1e-16)));
        }
        series.push(Series {
            label: tag.to_uppercase(),
            points,
            line: true,
        });
    }
    // The 3-D drop at D/h = 12.8 for 10 capillary times.
    let r = run(
        16,
        true,
        Placement::Corner,
        CurvatureMethod::HeightFunction,
        10.0 * D.powf(1.5),
        LAPLACE,
    )?;
    metrics.push(Metric::info(
        "stability-3d-hf-16-la-1.2e4",
        if r.failure.is_some() { -1.0 } else { r.max_speed_end },
        "√(σ/ρD)",
        format!(
            "3-D, 16³ (D/h = 12.8), height functions, La = 12 000, 10 capillary times: {}; smallest largest-|u| {:.2e} at t = {:.2} √(ρD³/σ), Laplace jump error at the end {:.3} (value: largest |u| at the end, −1 = failed)",
            r.failure.as_deref().unwrap_or("ran to the end"),
            r.min_speed.0,
            r.min_speed.1,
            r.jump_end
        ),
    ));
    Ok((
        metrics,
        Chart {
            name: "static-drop-stability".into(),
            title: "Static drop, 32², 5 capillary times: largest |u| over the run vs La".into(),
            x_label: "La".into(),
            y_label: "max |u| √(ρD/σ)".into(),
            log: true,
            series,
        },
    ))
}

//! The rising bubble's figures: the circularity, centroid and rise velocity against the
//! MooNMD reference curves of Hysing et al. (2009), with their windows, and the checks
//! of a stable run.

use super::*;

/// Linear interpolation of `f` over samples sorted by time.
pub(super) fn at_time(samples: &[(f64, f64)], t: f64) -> f64 {
    for w in samples.windows(2) {
        if t >= w[0].0 && t <= w[1].0 {
            let s = (t - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    samples.last().map_or(f64::NAN, |p| p.1)
}

/// (t, value) of the largest (or smallest, with `sign = −1`) value.
pub(super) fn extremum(series: &[(f64, f64)], sign: f64) -> (f64, f64) {
    series
        .iter()
        .copied()
        .filter(|p| p.1.is_finite())
        .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
        .unwrap_or((f64::NAN, f64::NAN))
}

/// Every `k`-th point, so a chart series holds at most about `max` points.
pub(super) fn thin(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let k = points.len().div_ceil(max.max(1)).max(1);
    points.iter().step_by(k).copied().collect()
}

/// The reference curves (t, value): circularity, centroid, rise velocity.
pub(super) struct Reference {
    pub(super) circularity: Vec<(f64, f64)>,
    pub(super) centroid: Vec<(f64, f64)>,
    pub(super) rise_velocity: Vec<(f64, f64)>,
}

pub(super) fn reference() -> Result<Reference, String> {
    let r = Table::parse("hysing2009_case1_MooNMD_L4_timeseries.csv", REFERENCE)?.numbers()?;
    Ok(Reference {
        circularity: r.iter().map(|r| (r[0], r[1])).collect(),
        centroid: r.iter().map(|r| (r[0], r[2])).collect(),
        rise_velocity: r.iter().map(|r| (r[0], r[3])).collect(),
    })
}

/// Relative windows at h = 1/80, the project's targets.
pub(super) const WINDOW_VELOCITY: f64 = 0.01;

pub(super) const WINDOW_CENTROID: f64 = 0.005;

pub(super) const WINDOW_CIRCULARITY: f64 = 0.01;

/// The quick mode's regression windows at h = 1/40 (see [`quick_windows`]).
pub(super) const QUICK_VELOCITY: f64 = 0.03;

pub(super) const QUICK_CENTROID: f64 = 0.01;

pub(super) const QUICK_CIRCULARITY: f64 = 0.02;

/// Relative windows of a run: the project's targets at h = 1/80 (both modes; quick mode does not
/// run 1/80); in quick mode, looser regression guards at 1/40, where the benchmark
/// itself sets no target. At 10 cells per radius the contour perimeter alone is 0.4 %
/// long on the initial disc (`…-circularity-t0` = 0.996) and the algebraic run measures
/// u_max 1.1 % low, z_c(3) 0.6 % low and the circularity minimum over t ≤ 2 0.9 % low
/// (dev machine, this commit); the guards (3 %, 1 %, 2 %) are two to three times the
/// 1/80 targets, so they catch a regression, not certify the benchmark. No windows at
/// 1/40 in full mode nor at 1/160: those figures are reported against the reference.
pub(super) fn quick_windows(mode: Mode, n: usize) -> Option<[f64; 3]> {
    match (mode, n) {
        (_, 80) => Some([WINDOW_VELOCITY, WINDOW_CENTROID, WINDOW_CIRCULARITY]),
        (Mode::Quick, 40) => Some([QUICK_VELOCITY, QUICK_CENTROID, QUICK_CIRCULARITY]),
        _ => None,
    }
}

pub(super) fn windowed(m: Metric, reference: f64, window: Option<f64>) -> Metric {
    let m = m.reference(reference);
    match window {
        Some(w) => m.lower(reference * (1.0 - w)).upper(reference * (1.0 + w)),
        None => m,
    }
}

/// The benchmark figures of a case-1 run.
pub(super) fn case1_metrics(
    r: &BubbleRun,
    refs: &Reference,
    mode: Mode,
    t_end: f64,
) -> Vec<Metric> {
    let tag = format!(
        "{}-{}-h1/{}",
        r.scheme.name(),
        curvature_name(r.curvature),
        r.n
    );
    let mut out = Vec::new();
    let windows = quick_windows(mode, r.n);
    let run_note = format!(
        "h = 1/{}, {} scheme, {} curvature, t ≤ {t_end}",
        r.n,
        r.scheme.name(),
        curvature_label(r.curvature)
    );
    out.push(
        Metric::new(
            Kind::Regression,
            format!("{tag}-completed"),
            if r.failure.is_none() { 1.0 } else { 0.0 },
            "1",
            r.failure
                .clone()
                .unwrap_or_else(|| format!("reached t = {t_end} in {} steps", r.steps)),
        )
        .lower(1.0),
    );
    if r.failure.is_some() {
        return out;
    }
    let u: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.rise_velocity)).collect();
    let z: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.centroid)).collect();
    let c: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.circularity)).collect();
    let ref_within = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
        v.iter().copied().filter(|p| p.0 <= t_end + 1e-3).collect()
    };
    let (ref_u, ref_c) = (
        ref_within(&refs.rise_velocity),
        ref_within(&refs.circularity),
    );
    let (tu, umax) = extremum(&u, 1.0);
    let (tu_ref, umax_ref) = extremum(&ref_u, 1.0);
    out.push(windowed(
        Metric::new(
            Kind::Reference,
            format!("{tag}-max-rise-velocity"),
            umax,
            "1",
            format!(
                "max u_c, u_c = Σw(1−γ)/Σ(1−γ); {run_note}; reference {SOURCE}{}",
                window_note(windows.map(|w| w[0]))
            ),
        ),
        umax_ref,
        windows.map(|w| w[0]),
    ));
    out.push(
        Metric::info(
            format!("{tag}-max-rise-velocity-time"),
            tu,
            "1",
            format!("time of max u_c; {SOURCE}"),
        )
        .reference(tu_ref),
    );
    let dev_u = ref_u
        .iter()
        .map(|&(t, v)| (at_time(&u, t) - v).abs())
        .fold(0.0, f64::max);
    out.push(Metric::info(
        format!("{tag}-rise-velocity-max-deviation"),
        dev_u / umax_ref,
        "1",
        format!("max over the reference times t ≤ {t_end} of |u_c − u_c,ref| / max u_c,ref"),
    ));
    // The circularity minimum lies at t ≈ 1.9: only a run to t ≥ 2.2 resolves it.
    if t_end >= 2.2 {
        let (tc, cmin) = extremum(&c, -1.0);
        let (tc_ref, cmin_ref) = extremum(&ref_c, -1.0);
        // The minimum over the run is the benchmark's figure (windowed at 1/80). In
        // quick mode the window is on the minimum over t ≤ 2 instead (the reference's
        // minimum is at t = 1.90): at h = 1/40 the algebraic scheme follows the
        // reference circularity to within 0.5 % up to t ≈ 1.8 (0.893 against 0.901 at
        // t = 2), then the under-resolved trailing corners wrinkle and the contour
        // perimeter grows, so the run's minimum moves to t = 3 (0.834) — a resolution
        // failure reported in full, not a figure a CI guard can hold.
        let early: Vec<(f64, f64)> = c.iter().copied().filter(|p| p.0 <= 2.0).collect();
        let (te, cearly) = extremum(&early, -1.0);
        let (run_window, early_window) = match mode {
            Mode::Quick => (None, windows.map(|w| w[2])),
            Mode::Full => (windows.map(|w| w[2]), None),
        };
        out.push(windowed(
            Metric::new(
                Kind::Reference,
                format!("{tag}-min-circularity"),
                cmin,
                "1",
                format!(
                    "min over the run of 2√(πA)/P, P the γ = ½ contour length (marching squares); {run_note}; reference {SOURCE}{}",
                    window_note(run_window)
                ),
            ),
            cmin_ref,
            run_window,
        ));
        out.push(windowed(
            Metric::new(
                Kind::Reference,
                format!("{tag}-min-circularity-t-le-2"),
                cearly,
                "1",
                format!(
                    "min over t ≤ 2 of the circularity (at t = {te:.3}; the reference's minimum is at t = {tc_ref:.3}){}",
                    match early_window {
                        Some(_) => window_note(early_window),
                        None => String::new(),
                    }
                ),
            ),
            cmin_ref,
            early_window,
        ));
        out.push(
            Metric::info(
                format!("{tag}-min-circularity-time"),
                tc,
                "1",
                format!("time of min circularity; {SOURCE}"),
            )
            .reference(tc_ref),
        );
        if r.scheme == Scheme::Geometric {
            let cp: Vec<(f64, f64)> = r
                .samples
                .iter()
                .map(|s| (s.t, s.circularity_plic))
                .collect();
            let (tp, cpmin) = extremum(&cp, -1.0);
            out.push(
                Metric::info(
                    format!("{tag}-min-circularity-plic"),
                    cpmin,
                    "1",
                    format!(
                        "min 2√(πA)/P, P the sum of the PLIC segment lengths (ELVIRA), at t = {tp:.3}; second estimate of the perimeter"
                    ),
                )
                .reference(cmin_ref),
            );
        }
    }
    out.push(Metric::info(
        format!("{tag}-circularity-t0"),
        r.samples[0].circularity,
        "1",
        "circularity of the initial disc (exact 1): the bias of the contour perimeter at this h",
    ));
    let z_end = at_time(&z, t_end);
    let z_ref = at_time(&refs.centroid, t_end);
    out.push(windowed(
        Metric::new(
            Kind::Reference,
            format!("{tag}-centroid-at-t{t_end}"),
            z_end,
            "1",
            format!(
                "z_c = Σz(1−γ)/Σ(1−γ) at t = {t_end}; {run_note}; reference {SOURCE}{}",
                window_note(windows.map(|w| w[1]))
            ),
        ),
        z_ref,
        windows.map(|w| w[1]),
    ));
    out.push(Metric::info(
        format!("{tag}-bubble-area-drift"),
        r.area_drift,
        "1",
        "|A(end) − A(0)|/A(0), A = Σ(1−γ)h² (closed box: both schemes conservative)",
    ));
    out.push(Metric::info(
        format!("{tag}-wall-time"),
        r.seconds,
        "s",
        format!("{} steps, {} × {} cells", r.steps, r.n, 2 * r.n),
    ));
    out
}

pub(super) fn window_note(w: Option<f64>) -> String {
    match w {
        Some(w) => format!("; window ±{:.1} % of the reference", 100.0 * w),
        None => "; no window at this h (the project's target windows are at h = 1/80)".to_string(),
    }
}

/// Case 2 at h = 1/40: does the run reach t = 3, and if not, what stopped it.
pub(super) fn stability_metrics(r: &BubbleRun) -> Vec<Metric> {
    let tag = format!(
        "case2-{}-{}-h1/{}",
        r.scheme.name(),
        curvature_name(r.curvature),
        r.n
    );
    let reached = r.samples.last().map_or(0.0, |s| s.t);
    let text = match &r.failure {
        None => format!(
            "Hysing case 2 (ρ₁/ρ₂ = 1000, μ₁/μ₂ = 100, σ = 1.96), {}: completed t = 3 in {} steps, {:.1} s",
            curvature_label(r.curvature),
            r.steps,
            r.seconds
        ),
        Some(e) => format!(
            "Hysing case 2 (ρ₁/ρ₂ = 1000, μ₁/μ₂ = 100, σ = 1.96), {}: {e} ({} steps, {:.1} s)",
            curvature_label(r.curvature),
            r.steps,
            r.seconds
        ),
    };
    let u: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.rise_velocity)).collect();
    let c: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.circularity)).collect();
    let (tu, umax) = extremum(&u, 1.0);
    vec![
        Metric::info(
            format!("{tag}-completed"),
            if r.failure.is_none() { 1.0 } else { 0.0 },
            "1",
            text,
        ),
        Metric::info(
            format!("{tag}-time-reached"),
            reached,
            "1",
            "last time reached",
        ),
        Metric::info(
            format!("{tag}-max-rise-velocity"),
            umax,
            "1",
            format!(
                "max u_c over the run, at t = {tu:.3} (Hysing's codes: 0.25 at t ≈ 0.73 for case 2, paper Table IX; no reference file)"
            ),
        ),
        Metric::info(
            format!("{tag}-circularity-end"),
            c.last().map_or(f64::NAN, |p| p.1),
            "1",
            "circularity at the last time reached (contour perimeter; breakup of the skirts lowers it)",
        ),
    ]
}

//! The static drop of Basilisk's spurious-currents test (Popinet 2009, J. Comput. Phys.
//! 228:5838; `src/test/spurious.c`): a drop of diameter D = 0.8 in the unit square,
//! ρ = 1 in both phases, σ = 1, La = σρD/μ² = 12 000, no gravity. The drop should stay
//! at rest with `p_in − p_out = σ/R`; the residual ("spurious") velocity measures the
//! imbalance of the discrete surface force and the pressure gradient.
//!
//! Two placements ([`Placement`]). Basilisk's own: the drop centred on the corner of the
//! box, every side a free-slip wall (Basilisk's default symmetry), so that a quarter
//! (2-D) or an eighth (3-D) of the drop is simulated and its mirror images pin it in
//! place. And the whole drop centred in a closed box with no-slip walls. Other
//! differences: the full Navier–Stokes step with advection and PLIC transport (Basilisk:
//! Stokes flow), a uniform grid. Three curvatures: the exact `1/R` (balanced force
//! alone: Francois et al. 2006, J. Comput. Phys. 213:141, § 4.1 — machine zero), CSF,
//! equation (8) of Li & Li (2017), with 4 passes of 1-2-1 smoothing, and height
//! functions (Popinet 2009), for which the project's target is ≤ 1e-8 at the end of the
//! run.
//!
//! Quick mode runs the centred drop for 10 capillary times `√(ρD³/σ)` (its currents
//! decay faster in the small closed box). Full mode runs Basilisk's set-up for
//! Basilisk's `t = D²/μ` (≈ 110 capillary times): with height functions the currents
//! fall to ≈ 1e-12 by 55 capillary times and stay there. The centred drop is run as
//! long for comparison: its currents reach ≈ 1e-12 too, then the drop slides off its
//! grid-symmetric position (an unstable equilibrium of the discrete force that nothing
//! pins in a closed box, growth rate ∝ 1/μ) and they rise to 1e-4–1e-3. In 3-D, a 16³
//! drop (D/h = 12.8) for 1 capillary time in quick mode; in full mode Basilisk's set-up
//! at 32³ (D/h = 25.6) for 30 capillary times (height functions; CSF for 10), and a
//! stability sweep over La = 1.2e4 … 1.2e6 for CSF and HF (bounded, or the error the
//! program gives) and the 16³ drop for 10 capillary times, whose mode-2 oscillation
//! grows (≈ ×4 a period) at that resolution whatever the step, the wall distance or the
//! placement.

use std::time::Instant;

use sluice_mesh::{Axis, Boundaries, CellField, Grid, PatchKind};
use sluice_vof::{
    CurvatureMethod, FlowParams, Fluid, Forcing, GeometricParams, Mixture, SolveParams,
    SurfaceTension, TwoPhaseModel,
};

mod stability;

use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use stability::{closed_box_drift, stability_sweep};

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "interface/static-drop",
        description: "Basilisk's static drop, La = 12 000, D/h = 25.6 (2-D) and a 3-D drop: spurious velocity in √(σ/ρD) for exact curvature (balanced force), height functions and CSF, Laplace jump vs σκ; full mode: stability at La up to 1.2e6",
        quick: true,
        run: static_drop,
    }]
}

pub(crate) const D: f64 = 0.8;
pub(crate) const LAPLACE: f64 = 12_000.0;

/// Basilisk's reference log: level 5 (D/h = 25.6), La = 12 000, HF + balanced force.
const BASILISK_LEVEL5: f64 = 4.17099e-14;

/// Exact cell fractions of the disc (2-D, x–z) or sphere (3-D) by a `q`-point (`q × q`)
/// midpoint rule in x (x–y) of the exact z-length (error ≲ 1e-6 per cell in 2-D).
fn drop_fractions(g: &Grid, c: f64, r: f64, q: usize) -> CellField {
    let h = g.h(Axis::X);
    let three_d = g.is_active(Axis::Y);
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, j, k]| {
        let (x0, y0, z0) = (i as f64 * h, j as f64 * h, k as f64 * h);
        let qy = if three_d { q } else { 1 };
        let mut sum = 0.0;
        for s in 0..q {
            for t in 0..qy {
                let x = x0 + (s as f64 + 0.5) / q as f64 * h;
                let y = if three_d {
                    y0 + (t as f64 + 0.5) / q as f64 * h
                } else {
                    c
                };
                let w2 = r * r - (x - c).powi(2) - (y - c).powi(2);
                if w2 > 0.0 {
                    let w = w2.sqrt();
                    sum += ((c + w).min(z0 + h) - (c - w).max(z0)).max(0.0);
                }
            }
        }
        sum / ((q * qy) as f64 * h)
    });
    f
}

pub(crate) struct DropRun {
    pub max_speed_end: f64,
    max_speed: f64,
    /// The smallest of the per-step largest speeds (√(σ/ρD)) and its time (√(ρD³/σ)).
    min_speed: (f64, f64),
    /// How far the drop's centroid moved over the run, in cells.
    centroid_shift: f64,
    jump_first: f64,
    jump_end: f64,
    steps: usize,
    time: f64,
    pub seconds: f64,
    /// (t, largest |u|) per step, in √(ρD³/σ) and √(σ/ρD).
    history: Vec<(f64, f64)>,
    /// The error that stopped the run, or the speed bound it crossed.
    pub failure: Option<String>,
}

/// A speed above this (√(σ/ρD)) counts as a blown-up run in the stability sweep.
const BLOW_UP: f64 = 10.0;

/// Where the drop sits in the unit box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Placement {
    /// Basilisk's `spurious.c`: the centre at the box's corner (the origin), a quarter
    /// (2-D) or an eighth (3-D) of the drop in the box, every side a free-slip wall, so
    /// the sides through the centre are mirror planes. The mirrors pin the drop: it
    /// cannot translate, as in Basilisk's run.
    Corner,
    /// The whole drop at the centre of a closed box with no-slip walls. Nothing pins it,
    /// and the grid-symmetric position is an unstable equilibrium of the discrete force:
    /// after the currents have decayed, the drop slides off it.
    Centre,
}

impl Placement {
    /// The drop's centre (the same on every axis).
    fn centre(self) -> f64 {
        match self {
            Placement::Corner => 0.0,
            Placement::Centre => 0.5,
        }
    }

    /// The box's boundaries.
    fn boundaries(self, g: &Grid) -> Result<Boundaries, String> {
        match self {
            Placement::Corner => Boundaries::new(
                g,
                std::array::from_fn(|_| PatchKind::FreeSlipWall),
                Vec::new(),
            )
            .map_err(|e| e.to_string()),
            Placement::Centre => Ok(Boundaries::walls(g)),
        }
    }

    /// Its name in the metrics' descriptions.
    fn describe(self) -> &'static str {
        match self {
            Placement::Corner => {
                "drop centred on the box's corner with mirror (free-slip) sides, as Basilisk's spurious.c"
            }
            Placement::Centre => "whole drop centred in a closed box with no-slip walls",
        }
    }
}

/// The drop on `n` cells per side (3-D with `three_d`) placed by `placement`, at Laplace
/// number `laplace`, run to `t_end`; a step error or a speed above [`BLOW_UP`] ends the
/// run with `failure` set.
pub(crate) fn run(
    n: usize,
    three_d: bool,
    placement: Placement,
    curvature: CurvatureMethod,
    t_end: f64,
    laplace: f64,
) -> Result<DropRun, String> {
    let started = Instant::now();
    let err = |e: sluice_vof::FlowError| e.to_string();
    let mu = (D / laplace).sqrt();
    let fluid = Fluid {
        density: 1.0,
        viscosity: mu,
    };
    let mix = Mixture {
        liquid: fluid,
        gas: fluid,
    };
    let (ny, ly) = if three_d {
        (n, 1.0)
    } else {
        (1, 1.0 / n as f64)
    };
    let g = Grid::from_extent([0.0; 3], [1.0, ly, 1.0], [n, ny, n]).map_err(|e| e.to_string())?;
    let r = 0.5 * D;
    let c = placement.centre();
    let gamma = drop_fractions(&g, c, r, if three_d { 32 } else { 256 });
    let params = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m = TwoPhaseModel::geometric(
        &g,
        placement.boundaries(&g)?,
        mix,
        params,
        GeometricParams::default(),
        &gamma,
    )
    .map_err(err)?;
    m.set_surface_tension(SurfaceTension {
        coefficient: 1.0,
        curvature,
        ..SurfaceTension::default()
    })
    .map_err(err)?;
    let h = g.h(Axis::X);
    let jump = |m: &TwoPhaseModel| {
        let p = m.flow().pressure();
        let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0.0, 0.0, 0.0);
        p.for_each_interior(|[i, j, k], v| {
            let x = g.cell_centre([i as usize, j as usize, k as usize]);
            let dy = if three_d { x.y - c } else { 0.0 };
            let d = ((x.x - c).powi(2) + dy * dy + (x.z - c).powi(2)).sqrt();
            if d < 0.5 * r {
                pin += v;
                nin += 1.0;
            } else if d > r + 4.0 * h {
                pout += v;
                nout += 1.0;
            }
        });
        // σκ with κ = 1/R (2-D) or 2/R (3-D).
        let kappa = if three_d { 2.0 / r } else { 1.0 / r };
        (pin / nin - pout / nout) / kappa - 1.0
    };
    let centroid = |m: &TwoPhaseModel| {
        let (mut s, mut v) = ([0.0; 3], 0.0);
        m.liquid_fraction().for_each_interior(|[i, j, k], f| {
            let x = g.cell_centre([i as usize, j as usize, k as usize]);
            for (a, c) in [x.x, x.y, x.z].into_iter().enumerate() {
                s[a] += f * c;
            }
            v += f;
        });
        s.map(|c| c / v)
    };
    let centroid_start = centroid(&m);
    let scale = (1.0 / D).sqrt();
    let t_cap = D.powf(1.5);
    let (mut steps, mut max_speed, mut speed, mut jump_first) = (0, 0.0_f64, 0.0, f64::NAN);
    let mut history = Vec::new();
    let mut failure = None;
    while m.time() < t_end * (1.0 - 1e-12) {
        let dt = m.max_dt().min().min(t_end - m.time());
        match m.step(dt, &Forcing::default()) {
            Ok(info) => speed = info.flow.max_speed,
            Err(e) => {
                failure = Some(err(e));
                break;
            }
        }
        max_speed = max_speed.max(speed);
        steps += 1;
        history.push((m.time() / t_cap, speed / scale));
        if steps == 1 {
            jump_first = jump(&m);
        }
        if speed.is_nan() || speed / scale > BLOW_UP {
            failure = Some(format!(
                "largest speed {:.3e} √(σ/ρD) > {BLOW_UP} at step {steps}, t = {:.3}",
                speed / scale,
                m.time()
            ));
            break;
        }
    }
    let min_speed = history
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or((f64::NAN, f64::NAN), |(t, u)| (u, t));
    let centroid_end = centroid(&m);
    let centroid_shift = (0..3)
        .map(|a| (centroid_end[a] - centroid_start[a]).powi(2))
        .sum::<f64>()
        .sqrt()
        / h;
    Ok(DropRun {
        max_speed_end: speed / scale,
        max_speed: max_speed / scale,
        min_speed,
        centroid_shift,
        jump_first,
        jump_end: jump(&m),
        steps,
        time: m.time(),
        seconds: started.elapsed().as_secs_f64(),
        history,
        failure,
    })
}

/// A run that must complete: its failure becomes the case's error.
fn run_ok(
    n: usize,
    three_d: bool,
    placement: Placement,
    curvature: CurvatureMethod,
    t_end: f64,
) -> Result<DropRun, String> {
    let r = run(n, three_d, placement, curvature, t_end, LAPLACE)?;
    match &r.failure {
        Some(f) => Err(format!("static drop ({curvature:?}): {f}")),
        None => Ok(r),
    }
}

fn static_drop(mode: Mode) -> Result<Outcome, String> {
    let n = 32;
    let t_visc = D * D / (D / LAPLACE).sqrt();
    let t_cap = D.powf(1.5);
    // Quick: the whole drop in a closed box for 10 capillary times √(ρD³/σ) (≈ 9 % of
    // Basilisk's run, ≈ 3 300 steps), by when its height-function currents have decayed
    // below the goal and before it starts to slide; full: Basilisk's set-up, the drop
    // centred on the corner between mirror planes, for Basilisk's whole run
    // t = D²/μ ≈ 110 capillary times (≈ 36 000 steps).
    let (t_end, placement) = match mode {
        Mode::Quick => (QUICK_CAPILLARY_TIMES * t_cap, Placement::Centre),
        Mode::Full => (t_visc, Placement::Corner),
    };
    let mut metrics = Vec::new();
    let run_label = format!("t = {t_end:.3} (D²/μ = {t_visc:.1}), {n}² cells, D/h = 25.6");
    let label = format!("{run_label}, {}", placement.describe());
    let exact = run_ok(
        n,
        false,
        placement,
        CurvatureMethod::Prescribed(1.0 / (0.5 * D)),
        t_end,
    )?;
    metrics.push(
        Metric::new(
            Kind::Reference,
            "exact-curvature-spurious-velocity",
            exact.max_speed_end,
            "√(σ/ρD)",
            format!("largest |u| at the end, {label}, κ = 1/R exact: balanced force reaches the solver tolerance (Francois et al. 2006 § 4.1); the project's target ≤ 1e-8 (Basilisk HF, level 5: {BASILISK_LEVEL5:e}, validation/basilisk_spurious_currents_static_drop.csv)"),
        )
        .reference(BASILISK_LEVEL5)
        .upper(1e-8),
    );
    metrics.push(
        Metric::new(
            Kind::Reference,
            "exact-curvature-laplace-jump-error",
            exact.jump_end.abs(),
            "1",
            "|Δp R/σ − 1| at the end, Δp = mean p (r < R/2) − mean p (r > R + 4h)",
        )
        .reference(0.0)
        .upper(1e-8),
    );
    let hf = run_ok(n, false, placement, CurvatureMethod::HeightFunction, t_end)?;
    let hf_note = match mode {
        Mode::Quick => format!(
            "quick mode stops at {QUICK_CAPILLARY_TIMES} capillary times, after the decay and before the closed-box drop starts to slide (full mode: hf-closed-box-*)"
        ),
        Mode::Full => "full run to t = D²/μ in Basilisk's set-up: the currents fall to ≈ 1e-12 by t ≈ 55 √(ρD³/σ) and stay there".into(),
    };
    metrics.push(
        Metric::new(
            Kind::Reference,
            "hf-spurious-velocity",
            hf.max_speed_end,
            "√(σ/ρD)",
            format!("largest |u| at the end, {label}, height functions (Popinet 2009) + balanced force; the project's target ≤ 1e-8, which Basilisk's height functions meet (level 5: {BASILISK_LEVEL5:e}); {hf_note}"),
        )
        .reference(BASILISK_LEVEL5)
        .upper(1e-8),
    );
    metrics.push(Metric::info(
        "hf-spurious-velocity-min-over-run",
        hf.min_speed.0,
        "√(σ/ρD)",
        format!(
            "smallest of the per-step largest |u| (HF), reached at t = {:.2} √(ρD³/σ)",
            hf.min_speed.1
        ),
    ));
    metrics.push(Metric::info(
        "hf-spurious-velocity-max-over-run",
        hf.max_speed,
        "√(σ/ρD)",
        "largest |u| over all steps (HF)",
    ));
    metrics.push(Metric::info(
        "hf-centroid-shift",
        hf.centroid_shift,
        "cells",
        "distance the drop's centroid moved over the run (HF); the exact-κ drop cannot move",
    ));
    metrics.push(
        Metric::new(
            Kind::Reference,
            "hf-laplace-jump-error",
            hf.jump_end.abs(),
            "1",
            "|Δp R/σ − 1| at the end, height functions; the project's target 1 %",
        )
        .reference(0.0)
        .upper(0.01),
    );
    if mode == Mode::Full {
        metrics.extend(closed_box_drift(n, t_end, &run_label)?);
    }
    let csf = run_ok(n, false, placement, CurvatureMethod::default(), t_end)?;
    // Regression guards: measured 0.094 after 10 capillary times, 0.156 at D²/μ.
    let csf_window = match mode {
        Mode::Quick => 0.15,
        Mode::Full => 0.25,
    };
    metrics.push(
        Metric::new(
            Kind::Reference,
            "csf-spurious-velocity",
            csf.max_speed_end,
            "√(σ/ρD)",
            format!("largest |u| at the end, {label}, CSF (4 × 1-2-1) + balanced force. CSF-type curvatures are reported at ~1e-3–1e-2 in the literature (Francois et al. 2006; Popinet 2009); this smoothed CSF is above that (0.094 after 10 capillary times, 0.156 at D²/μ), window {csf_window} is a regression guard"),
        )
        .upper(csf_window),
    );
    metrics.push(Metric::info(
        "csf-spurious-velocity-max-over-run",
        csf.max_speed,
        "√(σ/ρD)",
        "largest |u| over all steps (CSF)",
    ));
    // CSF's static balance depends on the room around the drop: 0.11 % in the closed
    // unit box, whose walls stand 0.1 from the drop, but 1.42 % both in Basilisk's
    // set-up and for the whole drop in a closed 2 × 2 box at the same h.
    let (csf_jump_window, csf_jump_note) = match mode {
        Mode::Quick => (0.01, "the project's target 1 %"),
        Mode::Full => (
            0.02,
            "1.42 % in Basilisk's set-up, as for the whole drop in a closed 2 × 2 box at the same h (0.11 % in the unit box, whose walls stand 0.1 from the drop); guard 2 %",
        ),
    };
    metrics.push(
        Metric::new(
            Kind::Reference,
            "csf-laplace-jump-error-first-step",
            csf.jump_first.abs(),
            "1",
            format!("|Δp R/σ − 1| after the first step (the static balance of force and pressure), CSF; {csf_jump_note}"),
        )
        .reference(0.0)
        .upper(csf_jump_window),
    );
    metrics.push(
        Metric::new(
            Kind::Reference,
            "csf-laplace-jump-error-end",
            csf.jump_end.abs(),
            "1",
            "|Δp R/σ − 1| at the end, CSF: the drop oscillates under the spurious currents (La = 12 000 is weakly damped); guard 3 %",
        )
        .reference(0.0)
        .upper(0.03),
    );
    // 3-D: 16³ (D/h = 12.8) for 1 capillary time in quick mode; 32³ (D/h = 25.6) for 10
    // in full mode, where the 16³ drop's 10-capillary-time run joins the stability
    // figures.
    let (n3, t3, t3_csf) = match mode {
        Mode::Quick => (16, t_cap, t_cap),
        Mode::Full => (
            32,
            FULL_3D_CAPILLARY_TIMES * t_cap,
            QUICK_CAPILLARY_TIMES * t_cap,
        ),
    };
    let label3_at = |t: f64| {
        format!(
            "t = {t:.3} ({:.0} √(ρD³/σ)), {n3}³ cells, D/h = {:.1}, {}",
            t / t_cap,
            D * n3 as f64,
            placement.describe()
        )
    };
    let label3 = label3_at(t3);
    let hf3 = run_ok(n3, true, placement, CurvatureMethod::HeightFunction, t3)?;
    let csf3 = run_ok(n3, true, placement, CurvatureMethod::default(), t3_csf)?;
    let (hf3_kind, hf3_window, hf3_note) = match mode {
        Mode::Quick => (
            Kind::Regression,
            HF3_QUICK_WINDOW,
            format!(
                "quick: regression window {HF3_QUICK_WINDOW:e}; the target 1e-8 applies to the full run"
            ),
        ),
        Mode::Full => (
            Kind::Reference,
            1e-8,
            "the project's target ≤ 1e-8, which Basilisk's height functions meet (level 5: 4.2e-14)"
                .to_string(),
        ),
    };
    metrics.push(
        Metric::new(
            hf3_kind,
            "3d-hf-spurious-velocity",
            hf3.max_speed_end,
            "√(σ/ρD)",
            format!(
                "largest |u| at the end, {label3}, height functions + balanced force; {hf3_note}"
            ),
        )
        .upper(hf3_window),
    );
    metrics.push(Metric::info(
        "3d-hf-spurious-velocity-min-over-run",
        hf3.min_speed.0,
        "√(σ/ρD)",
        format!(
            "smallest of the per-step largest |u| (3-D HF), at t = {:.2} √(ρD³/σ)",
            hf3.min_speed.1
        ),
    ));
    let jump3_window = match mode {
        Mode::Quick => HF3_JUMP_QUICK_WINDOW,
        Mode::Full => 0.01,
    };
    metrics.push(
        Metric::new(
            hf3_kind,
            "3d-hf-laplace-jump-error",
            hf3.jump_end.abs(),
            "1",
            format!("|Δp R/(2σ) − 1| at the end, 3-D, height functions; the project's target is 1 % (full mode, D/h = 25.6); quick mode at D/h = 12.8 keeps a regression window {HF3_JUMP_QUICK_WINDOW}"),
        )
        .reference(0.0)
        .upper(jump3_window),
    );
    metrics.push(Metric::info(
        "3d-csf-spurious-velocity",
        csf3.max_speed_end,
        "√(σ/ρD)",
        format!(
            "largest |u| at the end, {}, CSF (4 × 1-2-1)",
            label3_at(t3_csf)
        ),
    ));
    metrics.push(Metric::info(
        "3d-csf-laplace-jump-error",
        csf3.jump_end.abs(),
        "1",
        "|Δp R/(2σ) − 1| at the end, 3-D, CSF",
    ));
    for (tag, r) in [
        ("exact", &exact),
        ("hf", &hf),
        ("csf", &csf),
        ("3d-hf", &hf3),
        ("3d-csf", &csf3),
    ] {
        metrics.push(Metric::info(
            format!("{tag}-wall-time"),
            r.seconds,
            "s",
            format!(
                "{} steps to t = {:.3}, capillary limit binding",
                r.steps, r.time
            ),
        ));
    }
    let thin = |h: &[(f64, f64)]| {
        let step = (h.len() / 400).max(1);
        h.iter()
            .step_by(step)
            .map(|&(t, u)| (t, u.max(1e-16)))
            .collect::<Vec<_>>()
    };
    let mut charts = vec![Chart {
        name: "static-drop-spurious-velocity".into(),
        title: "Static drop, La = 12 000, D/h = 25.6: largest |u| √(ρD/σ)".into(),
        x_label: "t √(σ/ρD³)".into(),
        y_label: "max |u| √(ρD/σ)".into(),
        log: true,
        series: vec![
            Series {
                label: "CSF".into(),
                points: thin(&csf.history),
                line: true,
            },
            Series {
                label: "height functions".into(),
                points: thin(&hf.history),
                line: true,
            },
            Series {
                label: "exact κ".into(),
                points: thin(&exact.history),
                line: true,
            },
        ],
    }];
    if mode == Mode::Full {
        let (table, chart) = stability_sweep()?;
        metrics.extend(table);
        charts.push(chart);
    }
    Ok(Outcome { metrics, charts })
}

/// How long the full-mode 3-D height-function run lasts, in capillary times: its
/// currents decay at about 0.33 per capillary time and pass 1e-8 at about 21 (32³,
/// Basilisk's set-up; 1.1e-9 at 30).
const FULL_3D_CAPILLARY_TIMES: f64 = 30.0;
/// How long the quick run lasts, in capillary times `√(ρD³/σ)`.
pub(crate) const QUICK_CAPILLARY_TIMES: f64 = 10.0;
/// Regression window of the quick 3-D HF run (16³, D/h = 12.8, 1 capillary time:
/// measured 2.6e-4; before the columns were bounded, 7e-2).
const HF3_QUICK_WINDOW: f64 = 1e-3;
/// Regression window of the quick 3-D HF Laplace jump (16³: measured 0.91 %; before the columns were bounded, 4.5 %).
const HF3_JUMP_QUICK_WINDOW: f64 = 0.02;

//! The static drop of Basilisk's spurious-currents test (Popinet 2009, J. Comput. Phys.
//! 228:5838; `src/test/spurious.c`): a drop of diameter D = 0.8 in the unit square,
//! ρ = 1 in both phases, σ = 1, La = σρD/μ² = 12 000, no gravity. The drop should stay
//! at rest with `p_in − p_out = σ/R`; the residual ("spurious") velocity measures the
//! imbalance of the discrete surface force and the pressure gradient.
//!
//! Differences from Basilisk's set-up: no-slip walls (Basilisk: symmetry), the full
//! Navier–Stokes step with advection and PLIC transport (Basilisk: Stokes flow), a
//! uniform grid. Two curvatures: the exact `1/R` (balanced force alone: Francois et al.
//! 2006, J. Comput. Phys. 213:141, § 4.1 — machine zero) and CSF, equation (8) of Li & Li
//! (2017), with 4 passes of 1-2-1 smoothing. Height functions are not implemented yet,
//! so the goal of ≤ 1e-8 for HF + balanced force is reported against the
//! exact-curvature run only.

use std::time::Instant;

use sluice_mesh::{Axis, Boundaries, CellField, Grid};
use sluice_vof::{
    CurvatureMethod, FlowParams, Fluid, Forcing, GeometricParams, Mixture, SolveParams,
    SurfaceTension, TwoPhaseModel,
};

use crate::registry::{Case, Metric, Mode, Outcome};

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "interface/static-drop",
        description: "Basilisk's static drop, La = 12 000, D/h = 25.6 (2-D): spurious velocity in √(σ/ρD) for exact curvature (balanced force) and CSF, Laplace jump vs σ/R",
        quick: true,
        run: static_drop,
    }]
}

const D: f64 = 0.8;
const LAPLACE: f64 = 12_000.0;

/// Basilisk's reference log: level 5 (D/h = 25.6), La = 12 000, HF + balanced force.
const BASILISK_LEVEL5: f64 = 4.17099e-14;

/// Exact cell fractions of the disc by a 256-point midpoint rule in x of the exact
/// z-length (error ≲ 1e-6 per cell, below what the figures resolve).
fn disc(g: &Grid, c: [f64; 2], r: f64) -> CellField {
    let h = g.h(Axis::X);
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, _, k]| {
        let (x0, z0) = (i as f64 * h, k as f64 * h);
        let q = 256;
        let mut sum = 0.0;
        for s in 0..q {
            let x = x0 + (s as f64 + 0.5) / q as f64 * h;
            let w2 = r * r - (x - c[0]).powi(2);
            if w2 > 0.0 {
                let w = w2.sqrt();
                sum += ((c[1] + w).min(z0 + h) - (c[1] - w).max(z0)).max(0.0);
            }
        }
        sum / (q as f64 * h)
    });
    f
}

struct DropRun {
    max_speed_end: f64,
    max_speed: f64,
    jump_first: f64,
    jump_end: f64,
    steps: usize,
    time: f64,
    seconds: f64,
}

fn run(n: usize, curvature: CurvatureMethod, t_end: f64) -> Result<DropRun, String> {
    let started = Instant::now();
    let err = |e: sluice_vof::FlowError| e.to_string();
    let mu = (D / LAPLACE).sqrt();
    let fluid = Fluid {
        density: 1.0,
        viscosity: mu,
    };
    let mix = Mixture {
        liquid: fluid,
        gas: fluid,
    };
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n])
        .map_err(|e| e.to_string())?;
    let r = 0.5 * D;
    let gamma = disc(&g, [0.5, 0.5], r);
    let params = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m = TwoPhaseModel::geometric(
        &g,
        Boundaries::walls(&g),
        mix,
        params,
        GeometricParams::default(),
        &gamma,
    )
    .map_err(err)?;
    m.set_surface_tension(SurfaceTension {
        coefficient: 1.0,
        curvature,
    })
    .map_err(err)?;
    let h = g.h(Axis::X);
    let jump = |m: &TwoPhaseModel| {
        let p = m.flow().pressure();
        let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0.0, 0.0, 0.0);
        p.for_each_interior(|[i, j, k], v| {
            let x = g.cell_centre([i as usize, j as usize, k as usize]);
            let d = ((x.x - 0.5).powi(2) + (x.z - 0.5).powi(2)).sqrt();
            if d < 0.5 * r {
                pin += v;
                nin += 1.0;
            } else if d > r + 4.0 * h {
                pout += v;
                nout += 1.0;
            }
        });
        (pin / nin - pout / nout) * r - 1.0
    };
    let (mut steps, mut max_speed, mut speed, mut jump_first) = (0, 0.0_f64, 0.0, f64::NAN);
    while m.time() < t_end * (1.0 - 1e-12) {
        let dt = m.max_dt().min().min(t_end - m.time());
        let info = m.step(dt, &Forcing::default()).map_err(err)?;
        speed = info.flow.max_speed;
        max_speed = max_speed.max(speed);
        steps += 1;
        if steps == 1 {
            jump_first = jump(&m);
        }
    }
    let scale = (1.0 / D).sqrt();
    Ok(DropRun {
        max_speed_end: speed / scale,
        max_speed: max_speed / scale,
        jump_first,
        jump_end: jump(&m),
        steps,
        time: m.time(),
        seconds: started.elapsed().as_secs_f64(),
    })
}

fn static_drop(mode: Mode) -> Result<Outcome, String> {
    let n = 32;
    let t_visc = D * D / (D / LAPLACE).sqrt();
    // Quick: 1 % of Basilisk's run t = D²/μ (≈ 1 capillary time √(ρD³/σ) = 0.72,
    // ≈ 360 steps); full: Basilisk's whole run (≈ 36 000 steps).
    let t_end = match mode {
        Mode::Quick => 0.01 * t_visc,
        Mode::Full => t_visc,
    };
    let mut metrics = Vec::new();
    let label = format!(
        "t = {:.3} (D²/μ = {t_visc:.1}), {n}² cells, D/h = 25.6",
        t_end
    );
    let exact = run(n, CurvatureMethod::Prescribed(1.0 / (0.5 * D)), t_end)?;
    metrics.push(
        Metric::new(
            "exact-curvature-spurious-velocity",
            exact.max_speed_end,
            "√(σ/ρD)",
            format!("largest |u| at the end, {label}, κ = 1/R exact: balanced force reaches the solver tolerance (Francois et al. 2006 § 4.1); goal ≤ 1e-8 (Basilisk HF, level 5: {BASILISK_LEVEL5:e}, refdata/basilisk_spurious_currents_static_drop.csv)"),
        )
        .reference(BASILISK_LEVEL5)
        .upper(1e-8),
    );
    metrics.push(
        Metric::new(
            "exact-curvature-laplace-jump-error",
            exact.jump_end.abs(),
            "1",
            "|Δp R/σ − 1| at the end, Δp = mean p (r < R/2) − mean p (r > R + 4h)",
        )
        .reference(0.0)
        .upper(1e-8),
    );
    let csf = run(n, CurvatureMethod::default(), t_end)?;
    metrics.push(
        Metric::new(
            "csf-spurious-velocity",
            csf.max_speed_end,
            "√(σ/ρD)",
            format!("largest |u| at the end, {label}, CSF (4 × 1-2-1) + balanced force. CSF-type curvatures are reported at ~1e-3–1e-2 in the literature (Francois et al. 2006; Popinet 2009); this smoothed CSF is above that (≈ 4.6e-2), window 0.1 is a regression guard"),
        )
        .upper(0.1),
    );
    metrics.push(Metric::info(
        "csf-spurious-velocity-max-over-run",
        csf.max_speed,
        "√(σ/ρD)",
        "largest |u| over all steps (CSF)",
    ));
    metrics.push(
        Metric::new(
            "csf-laplace-jump-error-first-step",
            csf.jump_first.abs(),
            "1",
            "|Δp R/σ − 1| after the first step (the static balance of force and pressure), CSF; the issue's 1 %",
        )
        .reference(0.0)
        .upper(0.01),
    );
    metrics.push(
        Metric::new(
            "csf-laplace-jump-error-end",
            csf.jump_end.abs(),
            "1",
            "|Δp R/σ − 1| at the end, CSF: the drop oscillates under the spurious currents (La = 12 000 is weakly damped); guard 3 %",
        )
        .reference(0.0)
        .upper(0.03),
    );
    for (tag, r) in [("exact", &exact), ("csf", &csf)] {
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
    Ok(Outcome {
        metrics,
        charts: Vec::new(),
    })
}

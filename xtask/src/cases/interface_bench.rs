//! `cargo xtask bench interface`: accuracy against cost for each interface scheme and
//! curvature method across resolutions, so a user can pick the cheapest method that
//! meets an accuracy. Each figure is an error (the value) at the wall time its run took
//! (the chart's x axis): the single-vortex shape error E1 of the algebraic and geometric
//! schemes (`interface/single-vortex`'s set-up), and the static drop's spurious velocity
//! with CSF and height-function curvature (`interface/static-drop`'s set-up, La = 12,000,
//! to 1 % of D²/μ).

use sluice_vof::CurvatureMethod;

use super::interface::single_vortex_runs;
use super::interface_drop::{D, LAPLACE};
use crate::bench::{BenchCase, BenchResult, Figure};

/// The unit of the figures whose x axis is the wall time (see
/// [`crate::cases::bench_charts`]).
pub const VORTEX_UNIT: &str = "single-vortex E1 against wall time";
/// The unit of the static-drop figures.
pub const DROP_UNIT: &str = "static-drop spurious velocity [√(σ/ρD)] against wall time";

/// The interface benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "interface/vortex",
            description: "single vortex T = 8 at 32², 64² (full: 128²), algebraic and geometric: E1 against wall time",
            run: vortex,
        },
        BenchCase {
            name: "interface/static-drop",
            description: "static drop La = 12,000 at 16², 32² (full: 64²), CSF and height functions: spurious velocity against wall time",
            run: static_drop,
        },
    ]
}

fn vortex(quick: bool) -> BenchResult {
    let sizes: &[usize] = if quick { &[32, 64] } else { &[32, 64, 128] };
    let mut rows = Vec::new();
    for &n in sizes {
        for (name, r) in single_vortex_runs(n)? {
            eprintln!("    {name} {n}²: E1 {:.3e} in {:.2} s", r.e1, r.seconds);
            rows.push(Figure {
                name: format!("vortex-{name} {n}x{n}"),
                size: r.seconds,
                value: r.e1,
                unit: VORTEX_UNIT,
            });
        }
    }
    Ok(rows)
}

fn static_drop(quick: bool) -> BenchResult {
    let sizes: &[usize] = if quick { &[16, 32] } else { &[16, 32, 64] };
    // 1 % of the viscous time D²/μ, in the drop's time unit as the validation case.
    let t_end = 0.01 * D * D / (D / LAPLACE).sqrt();
    let mut rows = Vec::new();
    for &n in sizes {
        for (label, curvature) in [
            (
                "csf",
                CurvatureMethod::Csf {
                    smoothing_passes: 4,
                },
            ),
            ("height-function", CurvatureMethod::HeightFunction),
        ] {
            let r = super::interface_drop::run(n, false, curvature, t_end, LAPLACE)?;
            if let Some(f) = &r.failure {
                return Err(format!("static drop {label} {n}²: {f}"));
            }
            eprintln!(
                "    {label} {n}²: spurious velocity {:.3e} in {:.2} s",
                r.max_speed_end, r.seconds
            );
            rows.push(Figure {
                name: format!("drop-{label} {n}x{n}"),
                size: r.seconds,
                value: r.max_speed_end,
                unit: DROP_UNIT,
            });
        }
    }
    Ok(rows)
}

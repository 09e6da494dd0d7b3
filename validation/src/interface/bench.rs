//! `cargo xtask bench interface`: accuracy against cost for each interface scheme and
//! curvature method across resolutions, so a user can pick the cheapest method that
//! meets an accuracy. Each figure is an error (the value) at the wall time its run took
//! (the chart's x axis): the single-vortex shape error E1 of the algebraic scheme and
//! the geometric one with ELVIRA and LVIRA normals (`interface/single-vortex`'s set-up,
//! on the reference's adaptive steps), and the static drop's spurious velocity
//! with CSF and height-function curvature (`interface/static-drop`'s set-up, La = 12,000,
//! to 10 capillary times), and the rising bubble's largest relative deviation from the
//! reference for the four scheme and curvature pairs (`interface/rising-bubble`'s case 1
//! to t = 3). A run that stops is reported on stderr and left out of the chart.

use sluice_vof::CurvatureMethod;

use crate::bench::{BenchCase, BenchResult, Figure};
use crate::interface::drop::{D, LAPLACE, Placement, QUICK_CAPILLARY_TIMES};
use crate::interface::single_vortex_runs;

/// The unit of the figures whose x axis is the wall time (the benchmark charts of
/// `cargo xtask bench` draw figures whose unit ends in "against wall time" against it).
pub const VORTEX_UNIT: &str = "single-vortex E1 against wall time";
/// The unit of the static-drop figures.
pub const DROP_UNIT: &str = "static-drop spurious velocity [√(σ/ρD)] against wall time";

/// The unit of the rising-bubble figures.
pub const BUBBLE_UNIT: &str =
    "rising-bubble largest relative deviation (u_max, c_min, z_c(3)) against wall time";

/// The interface benchmarks.
pub fn benches() -> Vec<BenchCase> {
    vec![
        BenchCase {
            name: "interface/vortex",
            description: "single vortex T = 8 at 32², 64² (full: 128²), algebraic and geometric (ELVIRA, LVIRA): E1 against wall time",
            run: vortex,
        },
        BenchCase {
            name: "interface/static-drop",
            description: "static drop La = 12,000 at 16², 32² (full: 64²), CSF and height functions: spurious velocity against wall time",
            run: static_drop,
        },
        BenchCase {
            name: "interface/rising-bubble",
            description: "Hysing case 1 to t = 3 at h = 1/40 (full: 1/40, 1/80), algebraic and geometric with CSF and height functions: largest relative deviation from MooNMD against wall time",
            run: rising_bubble,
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
    // As long as the quick validation case, in capillary times √(ρD³/σ).
    let t_end = QUICK_CAPILLARY_TIMES * D.powf(1.5);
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
            let r = crate::interface::drop::run(
                n,
                false,
                Placement::Centre,
                curvature,
                t_end,
                LAPLACE,
            )?;
            if let Some(f) = &r.failure {
                eprintln!("    {label} {n}²: stopped ({f}); not charted");
                continue;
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

fn rising_bubble(quick: bool) -> BenchResult {
    let sizes: &[usize] = if quick { &[40] } else { &[40, 80] };
    let mut rows = Vec::new();
    for &n in sizes {
        for r in crate::interface::bubble::bench_runs(n)? {
            match r.deviation {
                Ok(e) => {
                    eprintln!(
                        "    {} h = 1/{n}: deviation {:.3e} in {:.1} s",
                        r.label, e, r.seconds
                    );
                    rows.push(Figure {
                        name: format!("bubble-{} 1/{n}", r.label),
                        size: r.seconds,
                        value: e,
                        unit: BUBBLE_UNIT,
                    });
                }
                Err(f) => eprintln!("    {} h = 1/{n}: stopped ({f}); not charted", r.label),
            }
        }
    }
    Ok(rows)
}

//! The 2-D rising bubble of Hysing et al. (2009), "Quantitative benchmark computations
//! of two-dimensional bubble dynamics", Int. J. Numer. Meth. Fluids 60:1259–1288,
//! doi 10.1002/fld.1934, test case 1 (Re = 35, Eo = 10, ρ₁/ρ₂ = μ₁/μ₂ = 10), against the
//! MooNMD reference (group 3, level 4: an ALE moving-mesh FEM whose interface is a
//! fitted polyline, the finest of the paper's three codes).
//!
//! Set-up (`validation/hysing2009_parameters.csv`): the domain 1 × 2 in the x–z plane (y
//! flat, one cell), a bubble of radius 0.25 centred at (0.5, 0.5), ρ₁ = 1000, μ₁ = 10
//! outside (sluice's "liquid", γ = 1), ρ₂ = 100, μ₂ = 1 inside (the "gas", γ = 0), g =
//! 0.98, σ = 24.5; no-slip walls at the bottom and top, free-slip side walls; t ∈ [0, 3].
//! The bubble starts at rest; γ₀ is the exact cell fraction of the disc (a 64-point
//! midpoint rule in x of the exact chord, error ≲ 10⁻⁵ per cell).
//!
//! The benchmark quantities, with Hysing's definitions (eqs. (3)–(5) of the paper) over
//! the bubble Ω₂ weighted by the gas fraction 1 − γ:
//!
//! - centroid `z_c = Σ z (1 − γ) V / Σ (1 − γ) V`,
//! - rise velocity `u_c = Σ w (1 − γ) V / Σ (1 − γ) V`, `w` the mean of the two z-faces
//!   of the cell (the cell-centre vertical velocity),
//! - circularity `c = P_a / P_b = 2√(π A) / P_b`, `A = Σ (1 − γ) h²` the bubble area and
//!   `P_b` its perimeter.
//!
//! The perimeter estimate: the length of the γ = ½ contour of the cell-centre fractions,
//! by marching squares on the dual grid (linear interpolation on the dual edges; a
//! saddle is split by the mean of its four corners). The same estimate serves both
//! schemes: Σ|∇γ|h² would depend on the width of the algebraic scheme's profile and a
//! PLIC reconstruction of a smeared profile counts its parallel segments twice. Its bias
//! is measured on the initial disc (`…-circularity-t0`, exact value 1). For the geometric
//! scheme the length of its own PLIC segments (ELVIRA normals, Scardovelli–Zaleski
//! plane constant) is reported beside it (`…-min-circularity-plic`, information).
//!
//! Runs: quick mode h = 1/40, the algebraic scheme (compression C_γ = 1 + MULES) with
//! CSF curvature (4 passes of 1-2-1 smoothing), to t = 3 (a few seconds). Full mode h =
//! 1/40, 1/80, 1/160, each with the algebraic and the geometric scheme (PLIC, ELVIRA,
//! Weymouth–Yue) and each with CSF and height-function curvature
//! ([`CurvatureMethod::HeightFunction`]). The project's target windows (u_max ±1 %, z_c(3) ±0.5 %,
//! min circularity ±1 %) apply at h = 1/80 to every combination; a combination that
//! misses fails the full case.
//!
//! Measured at h = 1/80 (release, 2 shared cores, u_max / min circularity / z_c(3)
//! against 0.2417 / 0.9013 / 1.0818): algebraic + CSF 0.2405 / 0.9021 / 1.0778,
//! geometric + CSF 0.2411 / 0.8992 / 1.0791, geometric + HF 0.2417 / 0.8987 / 1.0809,
//! algebraic + HF 0.2410 / 0.9044 / 1.0821, all inside the windows. Algebraic + HF
//! needs the scheme's interface tolerance of 1e-2
//! (`sluice_vof::interface::SMEARED_INTERFACE_TOLERANCE`): with 1e-6 the height
//! functions read MULES's tails and it missed the circularity (−2.6 %) and centroid
//! (−1.1 %) windows.
//! At 1/40 the algebraic + CSF run wrinkles its trailing corners after t ≈ 1.9, so its
//! circularity falls to 0.834 at t = 3 instead of recovering to 0.92.
//!
//! Time steps: [`TimeStepControl`] over every limit of the model (advective at CFL 0.3,
//! explicit viscous, interface, capillary), growth 1.2; the capillary and viscous limits
//! bind at these resolutions.
//!
//! The stability part (full mode) runs Hysing's case 2 parameters (ρ₁/ρ₂ = 1000, μ₁/μ₂ =
//! 100, Eo = 125) at h = 1/40 with each scheme and curvature to t = 3 and reports whether it
//! completes and, if it stops, the [`sluice_vof::FlowError`] in the metric's source.

use std::f64::consts::PI;
use std::time::Instant;

use sluice_mesh::{Axis, Boundaries, CellField, Grid, PatchKind, Side};
use sluice_vof::interface::geometric::normal::{Block, normal};
use sluice_vof::interface::geometric::plane::plane_alpha;
use sluice_vof::{
    CurvatureMethod, FlowParams, Fluid, Forcing, Mixture, NormalMethod, SurfaceTension,
    TimeStepControl, TwoPhaseModel,
};

mod figures;
mod shape;

use crate::fluid::Scheme;
use crate::reference::Table;
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use figures::{at_time, case1_metrics, extremum, reference, stability_metrics, thin};
use shape::{Sample, outside_disc, sample};

/// Hysing's parameters of cases 1 and 2 (the file's header names the sources).
const PARAMETERS: &str = include_str!("../../hysing2009_parameters.csv");
/// Case 1 reference: t, circularity, y_c, v_c of MooNMD level 4 (FEATFLOW c1g3l4.txt).
const REFERENCE: &str = include_str!("../../hysing2009_case1_MooNMD_L4_timeseries.csv");
/// Case 1 reference bubble outline at t = 3 (FEATFLOW c1g3l4s.txt).
const REFERENCE_SHAPE: &str = include_str!("../../hysing2009_case1_MooNMD_L4_shape_t3.csv");

const SOURCE: &str = "Hysing et al. (2009) IJNMF 60:1259, case 1, MooNMD level 4 (validation/hysing2009_case1_MooNMD_L4_timeseries.csv)";

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "interface/rising-bubble",
        description: "Hysing et al. (2009) rising bubble, case 1 at h = 1/40 (quick: algebraic only), 1/80, 1/160, both schemes, CSF and height-function curvature: max rise velocity, min circularity, centroid at t = 3 against MooNMD L4; case 2 (ρ ratio 1000) stability at 1/40",
        quick: true,
        run: rising_bubble,
    }]
}

/// Physical parameters of one of Hysing's cases.
#[derive(Clone, Copy, Debug)]
struct Setup {
    case: u32,
    mixture: Mixture,
    gravity: f64,
    sigma: f64,
}

fn setup(case: u32) -> Result<Setup, String> {
    let table = Table::parse("hysing2009_parameters.csv", PARAMETERS)?.numbers()?;
    let r = table.iter().find(|r| r[0] == case as f64).ok_or(format!(
        "no Hysing case {case} in hysing2009_parameters.csv"
    ))?;
    Ok(Setup {
        case,
        mixture: Mixture {
            liquid: Fluid {
                density: r[1],
                viscosity: r[3],
            },
            gas: Fluid {
                density: r[2],
                viscosity: r[4],
            },
        },
        gravity: r[5],
        sigma: r[6],
    })
}

/// What a run did.
struct BubbleRun {
    scheme: Scheme,
    curvature: CurvatureMethod,
    /// Cells per unit length (h = 1/n).
    n: usize,
    samples: Vec<Sample>,
    /// The γ = ½ contour points at the end.
    shape: Vec<(f64, f64)>,
    /// |A(end) − A(0)| / A(0), A the bubble area Σ(1 − γ)h².
    area_drift: f64,
    steps: u64,
    seconds: f64,
    /// The error that stopped the run, with the time it was reached.
    failure: Option<String>,
}

/// Hysing's bubble at h = 1/`n` with `scheme` and surface tension with `curvature`, to
/// `t_end`.
fn run(
    setup: &Setup,
    n: usize,
    scheme: Scheme,
    curvature: CurvatureMethod,
    t_end: f64,
) -> Result<BubbleRun, String> {
    let h = 1.0 / n as f64;
    let cells = [n, 2 * n];
    let g = Grid::from_extent([0.0; 3], [1.0, h, 2.0], [cells[0], 1, cells[1]])
        .map_err(|e| e.to_string())?;
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::FreeSlipWall;
    d[Side::XMax as usize] = PatchKind::FreeSlipWall;
    let b = Boundaries::new(&g, d, Vec::new()).map_err(|e| e.to_string())?;
    let gamma = outside_disc(&g, [0.5, 0.5], 0.25);
    let params = FlowParams {
        gravity: [0.0, 0.0, -setup.gravity],
        cfl: 0.3,
        ..FlowParams::default()
    };
    let mut m = scheme.model(&g, b, setup.mixture, params, &gamma)?;
    m.set_surface_tension(SurfaceTension {
        coefficient: setup.sigma,
        curvature,
        ..SurfaceTension::default()
    })
    .map_err(|e| e.to_string())?;
    let plic = scheme == Scheme::Geometric;
    let (first, _) = sample(&m, cells, h, plic);
    let area0 = gamma.par_sum(|_, v| 1.0 - v);
    let mut samples = vec![first];
    let mut control = TimeStepControl::new(0.01, 1.2);
    let start = Instant::now();
    let mut failure = None;
    while m.time() < t_end * (1.0 - 1e-12) {
        let dt = control.next(&m.max_dt().all()).min(t_end - m.time());
        if let Err(e) = m.step(dt, &Forcing::default()) {
            failure = Some(format!("stopped at t = {:.4}: {e}", m.time()));
            break;
        }
        samples.push(sample(&m, cells, h, plic).0);
    }
    let seconds = start.elapsed().as_secs_f64();
    let (_, shape) = sample(&m, cells, h, false);
    let area = m.liquid_fraction().par_sum(|_, v| 1.0 - v);
    Ok(BubbleRun {
        scheme,
        curvature,
        n,
        samples,
        shape,
        area_drift: ((area - area0) / area0).abs(),
        steps: m.flow().steps(),
        seconds,
        failure,
    })
}

/// CSF with the default 4 passes of 1-2-1 smoothing.
const CSF: CurvatureMethod = CurvatureMethod::Csf {
    smoothing_passes: 4,
};

/// The scheme and curvature pairs of the full mode.
const COMBINATIONS: [(Scheme, CurvatureMethod); 4] = [
    (Scheme::Algebraic, CSF),
    (Scheme::Geometric, CSF),
    (Scheme::Algebraic, CurvatureMethod::HeightFunction),
    (Scheme::Geometric, CurvatureMethod::HeightFunction),
];

/// Short name of a curvature in metric names.
fn curvature_name(c: CurvatureMethod) -> &'static str {
    match c {
        CurvatureMethod::Csf { .. } => "csf",
        CurvatureMethod::HeightFunction => "hf",
        CurvatureMethod::Prescribed(_) => "prescribed",
    }
}

/// A curvature in words.
fn curvature_label(c: CurvatureMethod) -> String {
    match c {
        CurvatureMethod::Csf { smoothing_passes } => {
            format!("CSF ({smoothing_passes} × 1-2-1 smoothing)")
        }
        CurvatureMethod::HeightFunction => "height-function".into(),
        CurvatureMethod::Prescribed(k) => format!("prescribed κ = {k}"),
    }
}

/// A case-1 run of `cargo xtask bench interface`: the largest relative deviation from
/// MooNMD level 4 of the maximum rise velocity, the minimum circularity and the centroid
/// height at t = 3 (or the error that stopped the run), and the wall time.
pub(crate) struct BenchRun {
    /// `scheme+curvature`, e.g. `geometric+hf`.
    pub label: String,
    pub deviation: Result<f64, String>,
    pub seconds: f64,
}

/// The four scheme and curvature pairs of case 1 at h = 1/`n` to t = 3.
pub(crate) fn bench_runs(n: usize) -> Result<Vec<BenchRun>, String> {
    let case1 = setup(1)?;
    let refs = reference()?;
    let t_end = 3.0;
    let (_, u_ref) = extremum(&refs.rise_velocity, 1.0);
    let (_, c_ref) = extremum(&refs.circularity, -1.0);
    let z_ref = at_time(&refs.centroid, t_end);
    let mut out = Vec::new();
    for (scheme, curvature) in COMBINATIONS {
        let r = run(&case1, n, scheme, curvature, t_end)?;
        let series = |f: fn(&Sample) -> f64| -> Vec<(f64, f64)> {
            r.samples.iter().map(|s| (s.t, f(s))).collect()
        };
        let deviation = match &r.failure {
            Some(f) => Err(f.clone()),
            None => Ok({
                let (_, u) = extremum(&series(|s| s.rise_velocity), 1.0);
                let (_, c) = extremum(&series(|s| s.circularity), -1.0);
                let z = at_time(&series(|s| s.centroid), t_end);
                [(u, u_ref), (c, c_ref), (z, z_ref)]
                    .into_iter()
                    .map(|(v, r)| ((v - r) / r).abs())
                    .fold(0.0, f64::max)
            }),
        };
        out.push(BenchRun {
            label: format!("{}+{}", scheme.name(), curvature_name(curvature)),
            deviation,
            seconds: r.seconds,
        });
    }
    Ok(out)
}

fn rising_bubble(mode: Mode) -> Result<Outcome, String> {
    let case1 = setup(1)?;
    let refs = reference()?;
    let plan: Vec<(usize, Scheme, CurvatureMethod)> = match mode {
        Mode::Quick => vec![(40, Scheme::Algebraic, CSF)],
        Mode::Full => [40, 80, 160]
            .into_iter()
            .flat_map(|n| {
                COMBINATIONS
                    .into_iter()
                    .map(move |(scheme, curvature)| (n, scheme, curvature))
            })
            .collect(),
    };
    let t_end = 3.0;
    // Case 2 first (short runs), its figures after case 1's.
    let mut stability_figures = Vec::new();
    let mut stability = Vec::new();
    if mode == Mode::Full {
        let case2 = setup(2)?;
        for (scheme, curvature) in COMBINATIONS {
            let r = run(&case2, 40, scheme, curvature, 3.0)?;
            eprintln!(
                "    rising-bubble case {} h = 1/40 {} {}: {} steps, {:.1} s{}",
                case2.case,
                scheme.name(),
                curvature_name(curvature),
                r.steps,
                r.seconds,
                r.failure
                    .as_deref()
                    .map_or(String::new(), |f| format!(", {f}"))
            );
            stability_figures.extend(stability_metrics(&r));
            stability.push(r);
        }
    }
    let mut metrics = Vec::new();
    let mut runs = Vec::new();
    for (n, scheme, curvature) in plan {
        let r = run(&case1, n, scheme, curvature, t_end)?;
        eprintln!(
            "    rising-bubble h = 1/{n} {} {}: {} steps, {:.1} s{}",
            scheme.name(),
            curvature_name(curvature),
            r.steps,
            r.seconds,
            r.failure
                .as_deref()
                .map_or(String::new(), |f| format!(", {f}"))
        );
        let figures = case1_metrics(&r, &refs, mode, t_end);
        for f in &figures {
            eprintln!(
                "      {} = {:.5} (reference {:?}, pass {})",
                f.name, f.value, f.reference, f.pass
            );
        }
        metrics.extend(figures);
        runs.push(r);
    }
    metrics.extend(stability_figures);
    let mut charts = Vec::new();
    let quantity =
        |name: &str, title: &str, y: &str, get: fn(&Sample) -> f64, reference: &[(f64, f64)]| {
            let mut series: Vec<Series> = runs
                .iter()
                .map(|r| Series {
                    label: format!(
                        "{} {} h = 1/{}",
                        r.scheme.name(),
                        curvature_name(r.curvature),
                        r.n
                    ),
                    points: thin(
                        &r.samples.iter().map(|s| (s.t, get(s))).collect::<Vec<_>>(),
                        600,
                    ),
                    line: true,
                })
                .collect();
            series.push(Series {
                label: "Hysing et al. 2009, MooNMD L4".into(),
                points: thin(
                    &reference
                        .iter()
                        .copied()
                        .filter(|p| p.0 <= t_end + 1e-3)
                        .collect::<Vec<_>>(),
                    150,
                ),
                line: false,
            });
            Chart {
                name: name.into(),
                title: title.into(),
                x_label: "t".into(),
                y_label: y.into(),
                log: false,
                series,
            }
        };
    charts.push(quantity(
        "rising-bubble-rise-velocity",
        "rising bubble (Hysing case 1): rise velocity",
        "u_c",
        |s| s.rise_velocity,
        &refs.rise_velocity,
    ));
    charts.push(quantity(
        "rising-bubble-centroid",
        "rising bubble (Hysing case 1): centroid height",
        "z_c",
        |s| s.centroid,
        &refs.centroid,
    ));
    charts.push(quantity(
        "rising-bubble-circularity",
        "rising bubble (Hysing case 1): circularity",
        "2√(πA)/P",
        |s| s.circularity,
        &refs.circularity,
    ));
    if t_end >= 3.0 {
        let shape_ref =
            Table::parse("hysing2009_case1_MooNMD_L4_shape_t3.csv", REFERENCE_SHAPE)?.points()?;
        let mut series: Vec<Series> = runs
            .iter()
            .filter(|r| r.failure.is_none())
            .map(|r| Series {
                label: format!(
                    "{} {} h = 1/{}",
                    r.scheme.name(),
                    curvature_name(r.curvature),
                    r.n
                ),
                points: r.shape.clone(),
                line: false,
            })
            .collect();
        series.push(Series {
            label: "Hysing et al. 2009, MooNMD L4".into(),
            points: thin(&shape_ref, 300),
            line: false,
        });
        charts.push(Chart {
            name: "rising-bubble-shape-t3".into(),
            title: "rising bubble (Hysing case 1): γ = ½ contour at t = 3".into(),
            x_label: "x".into(),
            y_label: "z".into(),
            log: false,
            series,
        });
    }
    if !stability.is_empty() {
        charts.push(Chart {
            name: "rising-bubble-case2-rise-velocity".into(),
            title: "rising bubble, Hysing case 2 parameters (ρ ratio 1000), h = 1/40".into(),
            x_label: "t".into(),
            y_label: "u_c".into(),
            log: false,
            series: stability
                .iter()
                .map(|r| Series {
                    label: format!("{} {}", r.scheme.name(), curvature_name(r.curvature)),
                    points: thin(
                        &r.samples
                            .iter()
                            .map(|s| (s.t, s.rise_velocity))
                            .collect::<Vec<_>>(),
                        600,
                    ),
                    line: true,
                })
                .collect(),
        });
    }
    Ok(Outcome { metrics, charts })
}

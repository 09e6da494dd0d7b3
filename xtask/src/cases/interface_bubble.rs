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
//! ([`CurvatureMethod::HeightFunction`]). The windows (u_max ±1 %, z_c(3) ±0.5 %,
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
    AlgebraicParams, CurvatureMethod, FlowParams, Fluid, Forcing, GeometricParams, Mixture,
    NormalMethod, SurfaceTension, TimeStepControl, TwoPhaseModel,
};

use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};

/// Hysing's parameters of cases 1 and 2 (the file's header names the sources).
const PARAMETERS: &str = include_str!("../../../validation/hysing2009_parameters.csv");
/// Case 1 reference: t, circularity, y_c, v_c of MooNMD level 4 (FEATFLOW c1g3l4.txt).
const REFERENCE: &str =
    include_str!("../../../validation/hysing2009_case1_MooNMD_L4_timeseries.csv");
/// Case 1 reference bubble outline at t = 3 (FEATFLOW c1g3l4s.txt).
const REFERENCE_SHAPE: &str =
    include_str!("../../../validation/hysing2009_case1_MooNMD_L4_shape_t3.csv");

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

/// Rows of numbers of a reference CSV: `#` lines and the header (a line starting
/// with a letter) skipped; every row must have `cols` fields.
fn rows(text: &str, name: &str, cols: usize) -> Result<Vec<Vec<f64>>, String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with(|c: char| c.is_alphabetic()) {
            continue;
        }
        let f: Result<Vec<f64>, String> = l
            .split(',')
            .map(|s| {
                s.trim()
                    .parse::<f64>()
                    .map_err(|e| format!("{name}: {s}: {e}"))
            })
            .collect();
        let f = f?;
        if f.len() != cols {
            return Err(format!("{name}: expected {cols} fields in {l}"));
        }
        out.push(f);
    }
    Ok(out)
}

fn setup(case: u32) -> Result<Setup, String> {
    let table = rows(PARAMETERS, "hysing2009_parameters.csv", 11)?;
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

/// One sample of the benchmark quantities.
#[derive(Clone, Copy, Debug)]
struct Sample {
    t: f64,
    centroid: f64,
    rise_velocity: f64,
    circularity: f64,
    /// Circularity from the geometric scheme's PLIC segments (NaN for the algebraic).
    circularity_plic: f64,
}

/// Which interface scheme a run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scheme {
    /// Compression C_γ = 1 with MULES.
    Algebraic,
    /// PLIC with ELVIRA normals, Weymouth–Yue split advection.
    Geometric,
}

impl Scheme {
    fn name(self) -> &'static str {
        match self {
            Scheme::Algebraic => "algebraic",
            Scheme::Geometric => "geometric",
        }
    }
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

/// Cell fractions of the liquid outside the disc of radius `r` at `c` (x–z).
fn outside_disc(g: &Grid, c: [f64; 2], r: f64) -> CellField {
    let h = g.h(Axis::X);
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, _, k]| {
        let (x0, z0) = (i as f64 * h, k as f64 * h);
        let q = 64;
        let mut sum = 0.0;
        for s in 0..q {
            let x = x0 + (s as f64 + 0.5) / q as f64 * h;
            let w2 = r * r - (x - c[0]).powi(2);
            if w2 > 0.0 {
                let w = w2.sqrt();
                sum += ((c[1] + w).min(z0 + h) - (c[1] - w).max(z0)).max(0.0);
            }
        }
        1.0 - sum / (q as f64 * h)
    });
    f
}

/// Length of the γ = ½ contour of the cell-centre values (marching squares on the
/// dual grid), and the crossing points.
fn contour(gamma: &CellField, n: [usize; 2], h: f64) -> (f64, Vec<(f64, f64)>) {
    let mut length = 0.0;
    let mut points = Vec::new();
    for i in 0..n[0] - 1 {
        for k in 0..n[1] - 1 {
            // Corners counter-clockwise from the lower left: (i, k), (i+1, k),
            // (i+1, k+1), (i, k+1).
            let c = [(0, 0), (1, 0), (1, 1), (0, 1)];
            let v: [f64; 4] =
                c.map(|(di, dk)| gamma.get((i + di) as isize, 0, (k + dk) as isize) - 0.5);
            let inside = v.map(|x| x > 0.0);
            if inside.iter().all(|&s| s) || inside.iter().all(|&s| !s) {
                continue;
            }
            // Edge e joins corners e and e + 1.
            let mut cross: [Option<(f64, f64)>; 4] = [None; 4];
            for (a, slot) in cross.iter_mut().enumerate() {
                let b = (a + 1) % 4;
                if inside[a] != inside[b] {
                    let s = v[a] / (v[a] - v[b]);
                    let (xa, za) = (c[a].0 as f64, c[a].1 as f64);
                    let (xb, zb) = (c[b].0 as f64, c[b].1 as f64);
                    let x = (i as f64 + 0.5 + xa + s * (xb - xa)) * h;
                    let z = (k as f64 + 0.5 + za + s * (zb - za)) * h;
                    *slot = Some((x, z));
                    points.push((x, z));
                }
            }
            let dist = |p: Option<(f64, f64)>, q: Option<(f64, f64)>| match (p, q) {
                (Some(p), Some(q)) => ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt(),
                _ => 0.0,
            };
            let found: Vec<usize> = (0..4).filter(|&e| cross[e].is_some()).collect();
            if found.len() == 2 {
                length += dist(cross[found[0]], cross[found[1]]);
            } else {
                // A saddle: corners 0 and 2 on one side. If the centre is on their side
                // they are joined, and the segments cut off corners 1 (edges 0, 1) and 3
                // (edges 2, 3); else corners 0 (edges 3, 0) and 2 (edges 1, 2).
                let centre = v.iter().sum::<f64>() > 0.0;
                if centre == inside[0] {
                    length += dist(cross[0], cross[1]) + dist(cross[2], cross[3]);
                } else {
                    length += dist(cross[3], cross[0]) + dist(cross[1], cross[2]);
                }
            }
        }
    }
    (length, points)
}

/// Total length of the PLIC segments (ELVIRA normals) of the cells with
/// `tol < γ < 1 − tol`.
fn plic_length(gamma: &CellField, n: [usize; 2], h: f64) -> f64 {
    let tol = 1e-8;
    let active = [true, false, true];
    let mut length = 0.0;
    for i in 0..n[0] as isize {
        for k in 0..n[1] as isize {
            let f = gamma.get(i, 0, k);
            if !(f > tol && f < 1.0 - tol) {
                continue;
            }
            let block = Block::gather(active, |o| gamma.get(i + o[0], 0, k + o[2]));
            let m = normal(&block, NormalMethod::Elvira);
            let Some(alpha) = plane_alpha(m, f) else {
                continue;
            };
            length += h * segment_in_unit_square([m[0], m[2]], alpha);
        }
    }
    length
}

/// Length of the part of the line `m₀ξ + m₁ζ = α` inside the unit square.
fn segment_in_unit_square(m: [f64; 2], alpha: f64) -> f64 {
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(4);
    let eps = 1e-12;
    for side in [0.0, 1.0] {
        if m[1].abs() > eps {
            let z = (alpha - m[0] * side) / m[1];
            if (-eps..=1.0 + eps).contains(&z) {
                pts.push((side, z.clamp(0.0, 1.0)));
            }
        }
        if m[0].abs() > eps {
            let x = (alpha - m[1] * side) / m[0];
            if (-eps..=1.0 + eps).contains(&x) {
                pts.push((x.clamp(0.0, 1.0), side));
            }
        }
    }
    let mut best: f64 = 0.0;
    for a in &pts {
        for b in &pts {
            best = best.max(((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt());
        }
    }
    best
}

/// The benchmark quantities of the current state.
fn sample(m: &TwoPhaseModel, n: [usize; 2], h: f64, plic: bool) -> (Sample, Vec<(f64, f64)>) {
    let gamma = m.liquid_fraction();
    let w = &m.flow().velocity().z;
    let (mut area, mut zc, mut uc) = (0.0, 0.0, 0.0);
    for i in 0..n[0] as isize {
        for k in 0..n[1] as isize {
            let b = 1.0 - gamma.get(i, 0, k);
            if b <= 0.0 {
                continue;
            }
            let z = (k as f64 + 0.5) * h;
            area += b;
            zc += b * z;
            uc += b * 0.5 * (w.get(i, 0, k) + w.get(i, 0, k + 1));
        }
    }
    let (perimeter, shape) = contour(gamma, n, h);
    let equivalent = 2.0 * (PI * area * h * h).sqrt();
    let circularity_plic = if plic {
        equivalent / plic_length(gamma, n, h)
    } else {
        f64::NAN
    };
    (
        Sample {
            t: m.time(),
            centroid: zc / area,
            rise_velocity: uc / area,
            circularity: equivalent / perimeter,
            circularity_plic,
        },
        shape,
    )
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
    let mut m = match scheme {
        Scheme::Algebraic => TwoPhaseModel::algebraic(
            &g,
            b,
            setup.mixture,
            params,
            AlgebraicParams::default(),
            &gamma,
        ),
        Scheme::Geometric => TwoPhaseModel::geometric(
            &g,
            b,
            setup.mixture,
            params,
            GeometricParams {
                normal: NormalMethod::Elvira,
                ..GeometricParams::default()
            },
            &gamma,
        ),
    }
    .map_err(|e| e.to_string())?;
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

/// Linear interpolation of `f` over samples sorted by time.
fn at_time(samples: &[(f64, f64)], t: f64) -> f64 {
    for w in samples.windows(2) {
        if t >= w[0].0 && t <= w[1].0 {
            let s = (t - w[0].0) / (w[1].0 - w[0].0);
            return w[0].1 + s * (w[1].1 - w[0].1);
        }
    }
    samples.last().map_or(f64::NAN, |p| p.1)
}

/// (t, value) of the largest (or smallest, with `sign = −1`) value.
fn extremum(series: &[(f64, f64)], sign: f64) -> (f64, f64) {
    series
        .iter()
        .copied()
        .filter(|p| p.1.is_finite())
        .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
        .unwrap_or((f64::NAN, f64::NAN))
}

/// Every `k`-th point, so a chart series holds at most about `max` points.
fn thin(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let k = points.len().div_ceil(max.max(1)).max(1);
    points.iter().step_by(k).copied().collect()
}

/// The reference curves (t, value): circularity, centroid, rise velocity.
struct Reference {
    circularity: Vec<(f64, f64)>,
    centroid: Vec<(f64, f64)>,
    rise_velocity: Vec<(f64, f64)>,
}

fn reference() -> Result<Reference, String> {
    let r = rows(REFERENCE, "hysing2009_case1_MooNMD_L4_timeseries.csv", 4)?;
    Ok(Reference {
        circularity: r.iter().map(|r| (r[0], r[1])).collect(),
        centroid: r.iter().map(|r| (r[0], r[2])).collect(),
        rise_velocity: r.iter().map(|r| (r[0], r[3])).collect(),
    })
}

/// Relative windows at h = 1/80, the targets.
const WINDOW_VELOCITY: f64 = 0.01;
const WINDOW_CENTROID: f64 = 0.005;
const WINDOW_CIRCULARITY: f64 = 0.01;

/// The quick mode's regression windows at h = 1/40 (see [`quick_windows`]).
const QUICK_VELOCITY: f64 = 0.03;
const QUICK_CENTROID: f64 = 0.01;
const QUICK_CIRCULARITY: f64 = 0.02;

/// Relative windows of a run: the at h = 1/80 (both modes; quick mode does not
/// run 1/80); in quick mode, looser regression guards at 1/40, where the benchmark
/// itself sets no target. At 10 cells per radius the contour perimeter alone is 0.4 %
/// long on the initial disc (`…-circularity-t0` = 0.996) and the algebraic run measures
/// u_max 1.1 % low, z_c(3) 0.6 % low and the circularity minimum over t ≤ 2 0.9 % low
/// (dev machine, this commit); the guards (3 %, 1 %, 2 %) are two to three times the
/// 1/80 targets, so they catch a regression, not certify the benchmark. No windows at
/// 1/40 in full mode nor at 1/160: those figures are reported against the reference.
fn quick_windows(mode: Mode, n: usize) -> Option<[f64; 3]> {
    match (mode, n) {
        (_, 80) => Some([WINDOW_VELOCITY, WINDOW_CENTROID, WINDOW_CIRCULARITY]),
        (Mode::Quick, 40) => Some([QUICK_VELOCITY, QUICK_CENTROID, QUICK_CIRCULARITY]),
        _ => None,
    }
}

fn windowed(m: Metric, reference: f64, window: Option<f64>) -> Metric {
    let m = m.reference(reference);
    match window {
        Some(w) => m.lower(reference * (1.0 - w)).upper(reference * (1.0 + w)),
        None => m,
    }
}

/// The benchmark figures of a case-1 run.
fn case1_metrics(r: &BubbleRun, refs: &Reference, mode: Mode, t_end: f64) -> Vec<Metric> {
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

fn window_note(w: Option<f64>) -> String {
    match w {
        Some(w) => format!("; window ±{:.1} % of the reference", 100.0 * w),
        None => "; no window at this h (the issue's windows are at h = 1/80)".to_string(),
    }
}

/// Case 2 at h = 1/40: does the run reach t = 3, and if not, what stopped it.
fn stability_metrics(r: &BubbleRun) -> Vec<Metric> {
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
        let shape_ref: Vec<(f64, f64)> = rows(REFERENCE_SHAPE, "shape_t3", 2)?
            .into_iter()
            .map(|r| (r[0], r[1]))
            .collect();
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

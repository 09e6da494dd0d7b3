//! Verification of the interface schemes in prescribed, discretely divergence-free
//! flows: Zalesak's slotted disc (one revolution of solid-body rotation) and the
//! Rider–Kothe / LeVeque single vortex (T = 8), for the geometric scheme (PLIC +
//! Weymouth–Yue split advection) and the algebraic one (compression + MULES) side by
//! side. Face fluxes come from a stream function at the cell corners, so `∇·φ = 0`
//! holds to round-off and both schemes' bounds and conservation can be checked exactly.

pub mod bench;
pub mod bubble;
pub mod drop;
mod single_vortex;
mod zalesak;

use std::f64::consts::PI;
use std::time::Instant;

use sluice_mesh::{Axis, Boundaries, CellField, Grid, PatchKind, Side, StaggeredVector};
use sluice_vof::interface::liquid_volume;
use sluice_vof::{
    AlgebraicParams, AlgebraicScheme, GeometricParams, GeometricScheme, InterfaceScheme,
    NormalMethod, TransportInput,
};

use crate::reference::Table;
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use single_vortex::single_vortex;
pub(crate) use single_vortex::single_vortex_runs;
use zalesak::zalesak;

/// The interface cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "interface/zalesak",
            description: "Zalesak's slotted disc, one revolution of solid-body rotation at 50, 100 (and 200) cells across: L1 shape and volume errors of the geometric and algebraic schemes",
            quick: true,
            run: zalesak,
        },
        Case {
            name: "interface/single-vortex",
            description: "Rider–Kothe/LeVeque single vortex, T = 8, at 32², 64² (and 128²): L1 shape error against isoAdvector (isoAlpha, plicRDF), observed order, both schemes",
            quick: true,
            run: single_vortex,
        },
    ]
}

/// The normal of the geometric scheme in these 2-D cases, named in every metric's
/// source. ELVIRA is the 2-D option; the mixed Youngs–centred normal (the 3-D default)
/// does not reach the isoAdvector figures in 2-D: single vortex at 64², T = 8, Courant
/// 0.5, measured E1 = 1.5·10⁻² (mixed), 1.2·10⁻² (Youngs), 1.7·10⁻² (centred
/// columns), 0.83–1.07·10⁻² (ELVIRA; the spread is the sensitivity of the filament's
/// break-up to the initial fractions and the step).
const NORMAL_2D: NormalMethod = NormalMethod::Elvira;

/// A unit square in x–z with `n × n` cells (y flat).
pub(crate) fn grid(n: usize) -> Result<Grid, String> {
    Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).map_err(|e| e.to_string())
}

/// Face flux from a stream function at the cell corners, `φ_x = Δ_z ψ/h`,
/// `φ_z = −Δ_x ψ/h`: the discrete divergence telescopes to zero in every cell.
pub(crate) fn stream_flux(g: &Grid, psi: impl Fn(f64, f64) -> f64 + Sync) -> StaggeredVector {
    let h = g.h(Axis::X);
    let mut f = StaggeredVector::zeros(g);
    f.x.par_set_interior(|[i, _, k]| {
        let x = i as f64 * h;
        (psi(x, (k + 1) as f64 * h) - psi(x, k as f64 * h)) / h
    });
    f.z.par_set_interior(|[i, _, k]| {
        let z = k as f64 * h;
        -(psi((i + 1) as f64 * h, z) - psi(i as f64 * h, z)) / h
    });
    f
}

/// Cell fractions of the region `{(x, z): lo(x) < z < hi(x)}` unioned over the
/// `intervals(x)` (z-intervals at abscissa x), by a 64-point midpoint rule in x of the
/// exact z-length in the cell: error ≲ 10⁻⁴ per interface cell (the chord ends of a
/// circle have square-root tangencies), well below the errors measured.
fn fractions(g: &Grid, intervals: impl Fn(f64) -> Vec<(f64, f64)> + Sync) -> CellField {
    let h = g.h(Axis::X);
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, _, k]| {
        let (x0, z0) = (i as f64 * h, k as f64 * h);
        let q = 64;
        let mut sum = 0.0;
        for s in 0..q {
            let x = x0 + (s as f64 + 0.5) / q as f64 * h;
            for (lo, hi) in intervals(x) {
                sum += (hi.min(z0 + h) - lo.max(z0)).max(0.0);
            }
        }
        sum / (q as f64 * h)
    });
    f
}

pub(crate) fn disc(g: &Grid, c: [f64; 2], r: f64) -> CellField {
    fractions(g, |x| {
        let d = r * r - (x - c[0]).powi(2);
        if d > 0.0 {
            vec![(c[1] - d.sqrt(), c[1] + d.sqrt())]
        } else {
            Vec::new()
        }
    })
}

/// What a run reports.
pub(crate) struct RunResult {
    /// E1 = Σ|γ − γ_exact| h² (the exact final state is the initial one).
    pub e1: f64,
    /// |V_end − V_0 − inflow|/V_0, the inflow the scheme reported through the sides.
    volume_error: f64,
    /// The liquid volume that left through the sides, relative to V_0.
    outflow: f64,
    /// max(−min γ, max γ − 1, 0) over all steps.
    overshoot: f64,
    steps: usize,
    pub seconds: f64,
}

/// How a run steps through time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Stepping {
    /// Steps of equal length, at most the Courant-limited step of the base flux.
    Uniform,
    /// OpenFOAM's `adjustTimeStep` with `maxAlphaCo`, as TwoPhaseFlow's reference runs:
    /// each step as long as the Courant limit allows for the largest |scale| over the
    /// step, at most 1.2 × the previous one and at most `max_dt` (s), the last one
    /// cut to end at `t_end`. With a time-varying flux it takes fewer steps.
    Adaptive { max_dt: f64 },
}

/// The next adaptive step from `t` (s): `dt_max / max |scale|` over the step (a fixed
/// point of three passes), within `growth × previous`, `max_dt` and the end.
fn adaptive_step(
    scale: &impl Fn(f64) -> f64,
    t: f64,
    t_end: f64,
    dt_max: f64,
    max_dt: f64,
    previous: Option<f64>,
) -> f64 {
    let cap = previous.map_or(max_dt, |p| (1.2 * p).min(max_dt));
    let mut dt = cap;
    for _ in 0..3 {
        let s = [t, t + 0.5 * dt, t + dt]
            .map(|x| scale(x).abs())
            .into_iter()
            .fold(0.0, f64::max);
        dt = if s > 0.0 { (dt_max / s).min(cap) } else { cap };
    }
    dt.min(t_end - t)
}

/// Advances `gamma0` with `scheme` to `t_end` with the face flux `base × scale(t)`
/// (the scale at mid-step), each step at most `dt_max` at scale 1.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run(
    scheme: &mut dyn InterfaceScheme,
    gamma0: &CellField,
    boundaries: &Boundaries,
    base: &StaggeredVector,
    scale: impl Fn(f64) -> f64,
    t_end: f64,
    dt_max: f64,
    stepping: Stepping,
) -> Result<RunResult, String> {
    let g = gamma0.grid().clone();
    let uniform_steps = (t_end / dt_max).ceil() as usize;
    let uniform_dt = t_end / uniform_steps as f64;
    let mut gamma = gamma0.clone();
    let mut flux = base.clone();
    let mut lflux = StaggeredVector::zeros(&g);
    let v0 = liquid_volume(&gamma, None);
    let mut overshoot: f64 = 0.0;
    let mut inflow = 0.0;
    let start = Instant::now();
    let (mut t, mut step, mut previous) = (0.0, 0usize, None);
    while t < t_end * (1.0 - 1e-12) {
        let dt = match stepping {
            Stepping::Uniform => uniform_dt,
            Stepping::Adaptive { max_dt } => {
                adaptive_step(&scale, t, t_end, dt_max, max_dt, previous)
            }
        };
        previous = Some(dt);
        let s = scale(t + 0.5 * dt);
        flux.x.par_set_interior(|[i, j, k]| s * base.x.get(i, j, k));
        flux.z.par_set_interior(|[i, j, k]| s * base.z.get(i, j, k));
        let input = TransportInput {
            flux: &flux,
            void_fraction: None,
            boundaries,
            time: t,
            step: step as u64,
        };
        let info = scheme
            .advance(&mut gamma, &input, dt, &mut lflux)
            .map_err(|e| e.to_string())?;
        overshoot = overshoot.max(-info.min).max(info.max - 1.0);
        inflow += info.boundary_inflow;
        t = match stepping {
            Stepping::Uniform => (step + 1) as f64 * uniform_dt,
            Stepping::Adaptive { .. } => t + dt,
        };
        step += 1;
    }
    let steps = step;
    let seconds = start.elapsed().as_secs_f64();
    let h2 = g.cell_volume() / g.h(Axis::Y);
    let e1 = gamma.par_sum(|[i, j, k], v| (v - gamma0.get(i, j, k)).abs()) * h2;
    let v1 = liquid_volume(&gamma, None);
    Ok(RunResult {
        e1,
        volume_error: ((v1 - v0 - inflow) / v0).abs(),
        outflow: -inflow / v0,
        overshoot: overshoot.max(0.0),
        steps,
        seconds,
    })
}

/// The largest step with OpenFOAM's Courant number `½ Σ_f |φ_f| A_f Δt / V ≤ co` (the
/// refdata's `maxAlphaCo`), and within both schemes' own limits.
pub(crate) fn step_limit(base: &StaggeredVector, co: f64, schemes: &[&dyn InterfaceScheme]) -> f64 {
    let g = base.grid();
    let h = g.h(Axis::X);
    let mut rate: f64 = 0.0;
    for [i, j, k] in g.cell_indices() {
        let (i, j, k) = (i as isize, j as isize, k as isize);
        let s = base.x.get(i, j, k).abs()
            + base.x.get(i + 1, j, k).abs()
            + base.z.get(i, j, k).abs()
            + base.z.get(i, j, k + 1).abs();
        rate = rate.max(0.5 * s / h);
    }
    let mut dt = co / rate;
    for s in schemes {
        dt = dt.min(s.max_dt(base, None).dt);
    }
    dt
}

pub(crate) fn schemes(g: &Grid) -> Result<[Box<dyn InterfaceScheme>; 2], String> {
    let geo = GeometricScheme::new(
        g,
        GeometricParams {
            normal: NORMAL_2D,
            ..GeometricParams::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let alg = AlgebraicScheme::new(g, AlgebraicParams::default()).map_err(|e| e.to_string())?;
    Ok([Box::new(geo), Box::new(alg)])
}

/// Open boundaries (pressure outlets, backflow gas) for the rotation, which crosses
/// the box sides; the liquid never reaches them.
fn open_box(g: &Grid) -> Result<Boundaries, String> {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    });
    d[Side::YMin as usize] = PatchKind::NoSlipWall;
    d[Side::YMax as usize] = PatchKind::NoSlipWall;
    Boundaries::new(g, d, Vec::new()).map_err(|e| e.to_string())
}

/// The figures every transport run reports: its liquid volume error, the volume lost
/// through open sides, the bounds of γ, and its wall time.
fn run_metrics(tag: &str, r: &RunResult) -> Vec<Metric> {
    vec![
        Metric::new(
            Kind::Conservation,
            format!("{tag}-volume-error"),
            r.volume_error,
            "1",
            "|ΣγV(T) − ΣγV(0) − inflow|/ΣγV(0), inflow the schemes' reported boundary flux; both are conservative in flux form",
        )
        .reference(0.0)
        .upper(1e-12),
        Metric::info(
            format!("{tag}-volume-lost-through-sides"),
            r.outflow,
            "1",
            "liquid volume that left through the open sides / ΣγV(0) (0 for the closed box)",
        ),
        Metric::new(
            Kind::Conservation,
            format!("{tag}-bound-violation"),
            r.overshoot,
            "1",
            "max(−min γ, max γ − 1) over all steps, ∇·φ = 0 to round-off",
        )
        .reference(0.0)
        .upper(1e-12),
        Metric::info(
            format!("{tag}-wall-time"),
            r.seconds,
            "s",
            format!("{} steps, wall time", r.steps),
        ),
    ]
}

/// The chart series of the two schemes' E1 against N, in [`schemes`] order.
fn scheme_series(series: &[Vec<(f64, f64)>; 2]) -> Vec<Series> {
    vec![
        Series {
            label: format!("geometric (PLIC, {NORMAL_2D:?}, WY split)"),
            points: series[0].clone(),
            line: true,
        },
        Series {
            label: "algebraic (compression + MULES)".into(),
            points: series[1].clone(),
            line: true,
        },
    ]
}

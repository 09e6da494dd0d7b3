//! Where the coupling methods fail: a glass bead held by an up-flow of water at its
//! terminal speed (Galilean-equivalent to settling in a column at rest), at bead-to-cell
//! ratios d_p/Δx from 0.2 to 2, for each void-fraction kernel (centroid, exact overlap,
//! smoothed over 3 d_p) and each drag treatment (semi-implicit, explicit), at the step
//! the fluid alone would take (its Courant and viscous limits, not the coupling's).
//! Each run is classed as unstable, inaccurate or good, and charted.
//!
//! The explicit drag is forward Euler on `m_eff dv/dt = F(u − v)`: around the terminal
//! state it multiplies a deviation by `1 − Δt/τ_p` a step, `τ_p = m_eff/(dF/ds)` at the
//! terminal slip, so it diverges once `Δt > 2τ_p`. With the Courant step `C Δx/u_t`,
//! `Δt/τ_p ≈ C g d_p/((d_p/Δx) u_t²)` up to the density and Reynolds factors: a 2 mm
//! bead (u_t = 0.27 m/s) stays below the bound at every d_p/Δx ≥ 0.2, a 0.2 mm bead
//! (u_t = 2.3 cm/s) breaks it on cells larger than about 2 d_p. The explicit reaction
//! on the fluid is forward Euler as well, `ρε du/dt = −K(u − v)`, unstable for
//! `Δt K/(ρε) > 2`: the centroid kernel, which puts a bead's whole drag into one cell,
//! breaks it on cells near the bead's size even where `Δt < 2τ_p`.

use crate::coupling::up_flow_column;
use crate::coupling::{e, params, terminal_table, world};
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::{
    DragInput, DragLaw, DuPlessisMasliyahWenYu, SchillerNaumann, terminal_velocity,
};
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    Coupler, CouplingParams, DragTreatment, FluidView, UnresolvedCoupler, step_flow,
};
use sluice_dem::{ParticleSpec, Vec3};
use sluice_mesh::{FaceVelocity, Grid, PatchKind, TimeFunction};
use sluice_vof::{FlowModel, FlowParams, Fluid};

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "coupling/stability",
        description: "2 mm and 0.2 mm glass beads hovering in water at d_p/Δx = 0.2-2, centroid / exact-overlap / smoothed ε × semi-implicit / explicit drag at the fluid's own step: stable, accurate or not",
        quick: true,
        run: stability,
    }]
}

const G: f64 = 9.81;

/// How far the settling speed may be from Schiller–Naumann for a run to count as good:
/// twice the ±5 % within which Schiller–Naumann itself follows the standard drag curve
/// (Clift, Grace & Weber 1978, table 5.2), so a run outside it carries a coupling error
/// larger than the drag law's own.
const ACCURATE: f64 = 0.10;

/// A slip past this many terminal speeds is a divergence: released at zero slip, a
/// stable bead approaches u_t monotonically (backward Euler) or overshoots it by less
/// than the starting deviation u_t (forward Euler at Δt < 2τ_p), so its slip stays
/// below 2 u_t.
const RUNAWAY: f64 = 3.0;

/// The fewest fluid steps of a run: enough for an unstable step's amplification
/// (> 1 a step) to grow a deviation of 1 % of u_t past the runaway bound 3 u_t within
/// them at |1 − Δt/τ_p| ≥ 1.2 (1.2⁴⁰ ≈ 1,500), i.e. from Δt ≥ 2.2 τ_p.
const MIN_STEPS: usize = 40;

/// A glass bead in water.
struct Bead {
    name: &'static str,
    d: f64,
    rho_p: f64,
    fluid: Fluid,
    /// Schiller–Naumann terminal speed (m/s).
    u_t: f64,
}

/// The 2 mm glass bead of row `glass_2.0mm_water` of the terminal-velocity table.
fn large() -> Result<Bead, String> {
    let table = terminal_table()?;
    let row = table.row("glass_2.0mm_water")?;
    let v: Vec<f64> = (1..7)
        .map(|i| table.number(row, i))
        .collect::<Result<_, _>>()?;
    Ok(Bead {
        name: "2 mm",
        d: v[0],
        rho_p: v[1],
        fluid: Fluid {
            density: v[2],
            viscosity: v[3],
        },
        u_t: v[5],
    })
}

/// A 0.2 mm bead of the same glass in the same water, its Schiller–Naumann terminal
/// speed solved as the table's (0.75 C_d ρ u²/d = (ρ_p − ρ) g).
fn small() -> Result<Bead, String> {
    let big = large()?;
    let mut b = Bead {
        name: "0.2 mm",
        d: 2e-4,
        u_t: 0.0,
        ..big
    };
    let input = DragInput {
        slip: 0.0,
        ..b.input()
    };
    b.u_t = terminal_velocity(&SchillerNaumann, b.rho_p, G, input);
    Ok(b)
}

impl Bead {
    /// The drag force at slip `s` of a lone bead (ε = 1, where the blend of Du Plessis–
    /// Masliyah and Wen–Yu is Schiller–Naumann).
    fn drag(&self, s: f64) -> f64 {
        SchillerNaumann.coefficient(&DragInput {
            slip: s,
            ..self.input()
        }) * s
    }

    /// The drag input of a lone bead at its terminal slip.
    fn input(&self) -> DragInput {
        DragInput {
            void_fraction: 1.0,
            density: self.fluid.density,
            viscosity: self.fluid.viscosity,
            diameter: self.d,
            slip: self.u_t,
        }
    }

    /// The relaxation time `m_eff/(dF/ds)` at the terminal slip, `m_eff = m + ½ρV_p`:
    /// the time scale of a deviation from the terminal state, so the explicit step's
    /// stability bound is `Δt < 2τ_p`.
    fn tau(&self) -> f64 {
        let vp = std::f64::consts::PI / 6.0 * self.d.powi(3);
        let m_eff = (self.rho_p + 0.5 * self.fluid.density) * vp;
        let h = 1e-4 * self.u_t;
        m_eff / ((self.drag(self.u_t + h) - self.drag(self.u_t - h)) / (2.0 * h))
    }
}

/// The class of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Status {
    Good,
    Inaccurate,
    Unstable,
}

impl Status {
    fn code(self) -> f64 {
        match self {
            Status::Good => 0.0,
            Status::Inaccurate => 1.0,
            Status::Unstable => 2.0,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Status::Good => "good (within 10 %)",
            Status::Inaccurate => "inaccurate (off by > 10 %, or ε at its floor)",
            Status::Unstable => "unstable (non-finite, or slip > 3 u_t)",
        }
    }
}

/// What one run measured.
struct Run {
    status: Status,
    /// Settling speed / Schiller–Naumann − 1 (non-finite for an unstable run).
    error: f64,
    /// The smallest fluid step of the run over τ_p.
    dt_over_tau: f64,
    /// ε of the bead's cell at the end (or when it stopped).
    eps: f64,
    /// Whether the floor ε_min moved solid out of a cell at some step.
    floored: bool,
    /// The largest Δt K/(ρε) of the run: the fluid step over the fluid's own drag
    /// relaxation time, whose explicit treatment is stable below 2.
    fluid_stiffness: f64,
}

/// One method × treatment row of the chart.
struct Row {
    label: String,
    method: Kernel,
    treatment: DragTreatment,
}

/// A void-fraction kernel for beads of the given diameter.
type Kernel = fn(f64) -> VoidFractionMethod;

/// The kernels, each named.
const KERNELS: [(&str, Kernel); 4] = [
    ("centroid", |_| VoidFractionMethod::Centroid),
    ("exact overlap", |_| VoidFractionMethod::ExactOverlap),
    ("smoothed 3d", |d| VoidFractionMethod::Smoothed {
        bandwidth: 3.0 * d,
    }),
    ("smoothed 1d", |d| VoidFractionMethod::Smoothed {
        bandwidth: d,
    }),
];

/// Every kernel semi-implicit, and the first three explicit (the narrow smoothing
/// kernel is a question of the void fraction, not of the drag's time step).
fn rows() -> Vec<Row> {
    let semi = KERNELS.iter().map(|k| (k, DragTreatment::SemiImplicit));
    let explicit = KERNELS[..3].iter().map(|k| (k, DragTreatment::Explicit));
    semi.chain(explicit)
        .map(|(&(name, method), treatment)| Row {
            label: format!(
                "{name}, {}",
                match treatment {
                    DragTreatment::SemiImplicit => "semi-implicit",
                    DragTreatment::Explicit => "explicit",
                }
            ),
            method,
            treatment,
        })
        .collect()
}

/// The bead held at mid-height of a column of cells `h` (at least 10 d_p and 5 cells
/// wide, three times as tall; free-slip sides) by an inflow at its terminal speed,
/// released moving with the stream (zero slip, as a bead released from rest in a
/// column at rest), for `duration` seconds and at least [`MIN_STEPS`] steps at the
/// fluid's own step: its slip u_in − v_p against Schiller–Naumann's u_t.
fn hover(b: &Bead, row: &Row, h: f64, duration: f64) -> Result<Run, String> {
    let nx = ((10.0 * b.d / h).ceil() as usize).max(5);
    let nz = 3 * nx;
    let w = nx as f64 * h;
    let grid = Grid::from_extent([0.0; 3], [w, w, nz as f64 * h], [nx, nx, nz]).map_err(e)?;
    let boundaries = up_flow_column(
        &grid,
        PatchKind::FreeSlipWall,
        TimeFunction::Constant(b.u_t),
        1.0,
    )?;
    let fp = FlowParams {
        gravity: [0.0, 0.0, -G],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&grid, boundaries, b.fluid, fp).map_err(e)?;
    flow.set_velocity(&FaceVelocity::from_fn(&grid, |_| {
        Vec3::new(0.0, 0.0, b.u_t)
    }))
    .map_err(e)?;
    let mut beads = world(b.rho_p, Vec3::new(0.0, 0.0, -G))?;
    let height = nz as f64 * h;
    let start = Vec3::new(0.5 * w + 0.1 * h, 0.5 * w - 0.1 * h, 0.5 * height);
    let mut released = ParticleSpec::at_rest(start, 0.5 * b.d, 0);
    released.velocity = Vec3::new(0.0, 0.0, b.u_t);
    beads.add_particle(released).map_err(e)?;
    let p = CouplingParams {
        void_fraction: (row.method)(b.d),
        drag_treatment: row.treatment,
        ..params(Box::new(DuPlessisMasliyahWenYu))
    };
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(p, view).map_err(e)?;
    let tau = b.tau();
    let (mut t, mut dt_min, mut floored) = (0.0, f64::INFINITY, false);
    let mut late = Vec::new();
    let mut eps = 1.0;
    let mut unstable = false;
    let mut steps = 0;
    let mut fluid_stiffness: f64 = 0.0;
    while t < duration || steps < MIN_STEPS {
        let dt = flow.max_dt().min();
        dt_min = dt_min.min(dt);
        steps += 1;
        if step_flow(&mut coupler, &mut flow, &mut beads, dt).is_err() {
            unstable = true;
            break;
        }
        t += dt;
        floored |= coupler.floor_moved_volume() > 0.0;
        fluid_stiffness = fluid_stiffness.max(dt * coupler.info().max_drag_rate);
        let x = beads.particles().positions()[0];
        let slip = b.u_t - beads.particles().velocities()[0].z;
        if !(slip.is_finite() && slip.abs() < RUNAWAY * b.u_t) {
            unstable = true;
            break;
        }
        if !(h..height - h).contains(&x.z) {
            // Out of the column's body: the last slips stand for the run.
            break;
        }
        let cell = |c: f64, n: usize| ((c / h).floor() as usize).min(n - 1) as isize;
        if let Some(field) = coupler.void_fraction() {
            eps = field.get(cell(x.x, nx), cell(x.y, nx), cell(x.z, nz));
        }
        late.push((t, slip));
    }
    // The settling speed: the mean slip over the last quarter of the time reached.
    let end = late.last().map_or(0.0, |l| l.0);
    let tail: Vec<f64> = late
        .iter()
        .filter(|(s, _)| *s >= 0.75 * end)
        .map(|l| l.1)
        .collect();
    let error = if unstable || tail.is_empty() {
        f64::INFINITY
    } else {
        tail.iter().sum::<f64>() / tail.len() as f64 / b.u_t - 1.0
    };
    let status = if unstable {
        Status::Unstable
    } else if error.abs() > ACCURATE || floored {
        Status::Inaccurate
    } else {
        Status::Good
    };
    Ok(Run {
        status,
        error,
        dt_over_tau: dt_min / tau,
        eps,
        floored,
        fluid_stiffness,
    })
}

fn stability(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let beads = [large()?, small()?];
    let ratios: &[f64] = match mode {
        Mode::Quick => &[0.2, 0.5, 1.0],
        Mode::Full => &[0.2, 0.5, 1.0, 1.5, 2.0],
    };
    let mut by_status: [Vec<(f64, f64)>; 3] = Default::default();
    let mut errors = Vec::new();
    let mut runs = Vec::new();
    let rows = rows();
    for (n, b) in beads.iter().enumerate() {
        let tau = b.tau();
        out.metrics.push(Metric::info(
            format!("{}: terminal speed u_t", b.name),
            b.u_t,
            "m/s",
            "Schiller–Naumann (validation/single_particle_terminal_velocity_and_umf.csv; the 0.2 mm bead solved the same way)",
        ));
        out.metrics.push(Metric::info(
            format!("{}: relaxation time τ_p at the terminal slip", b.name),
            tau,
            "s",
            "(m + ½ρV_p)/(dF/ds), Schiller–Naumann at u_t",
        ));
        // 15 relaxation times: a stable run's deviation from the terminal state decays
        // by e^−15, and the flow the bead drags along in its cells (a cell is crossed in
        // Δx/u_t ≤ 5 d_p/u_t < 2τ_p) settles before the last quarter measured.
        let duration = 15.0 * tau;
        for (k, row) in rows.iter().enumerate() {
            let y = (n * rows.len() + k) as f64;
            out.metrics.push(Metric::info(
                format!("chart row {y}"),
                y,
                "row",
                format!("{} {}", b.name, row.label),
            ));
            let mut line = Vec::new();
            for &r in ratios {
                let run = hover(b, row, b.d / r, duration)?;
                let name = format!("{} {}, d/Δx = {r}", b.name, row.label);
                out.metrics.push(Metric::info(
                    format!("{name}: status"),
                    run.status.code(),
                    "0 good, 1 inaccurate, 2 unstable",
                    "unstable: non-finite or slip > 3 u_t; inaccurate: > 10 % from Schiller–Naumann or ε at its floor",
                ));
                if run.error.is_finite() {
                    out.metrics.push(Metric::info(
                        format!("{name}: settling speed error"),
                        run.error,
                        "1",
                        "mean slip of the last quarter / Schiller–Naumann u_t − 1",
                    ));
                    line.push((r, 100.0 * run.error));
                }
                out.metrics.push(Metric::info(
                    format!("{name}: Δt/τ_p"),
                    run.dt_over_tau,
                    "1",
                    "the smallest fluid step of the run (Courant and viscous limits) over τ_p",
                ));
                out.metrics.push(Metric::info(
                    format!("{name}: Δt K/(ρε)"),
                    run.fluid_stiffness,
                    "1",
                    "the largest fluid step over the fluid's drag relaxation time ρε/K in the bead's cells (the explicit reaction's own bound is 2)",
                ));
                out.metrics.push(Metric::info(
                    format!("{name}: ε of the bead's cell"),
                    run.eps,
                    "1",
                    if run.floored {
                        "at the end; the floor ε_min = 0.3 moved solid at some step"
                    } else {
                        "at the end; the floor never acted"
                    },
                ));
                let slot = match run.status {
                    Status::Good => 0,
                    Status::Inaccurate => 1,
                    Status::Unstable => 2,
                };
                by_status[slot].push((r, y));
                runs.push((row, run));
            }
            errors.push(Series {
                label: format!("{} {}", b.name, row.label),
                points: line,
                line: true,
            });
        }
    }
    // Semi-implicit drag with the smoothed kernel: stable (the implicit kicks contract
    // at any step) and, with the bead's share spread over a kernel of 3 d_p, its own
    // cell's ε stays near 1 at every d_p/Δx, so each run must settle within 10 %.
    let worst = runs
        .iter()
        .filter(|(row, _)| {
            row.treatment == DragTreatment::SemiImplicit
                && (row.method)(1.0) == VoidFractionMethod::Smoothed { bandwidth: 3.0 }
        })
        .map(|(_, run)| run.error.abs())
        .fold(0.0, f64::max);
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "smoothed 3d, semi-implicit: worst settling speed error over beads and d/Δx",
            worst,
            "1",
            "Schiller–Naumann u_t; ∞ if a run diverged",
        )
        .reference(0.0)
        .upper(ACCURATE),
    );
    // Forward Euler's amplification |1 − Δt/τ_p| > 1 past Δt = 2τ_p: every explicit
    // run there must diverge; backward Euler's 1/(1 + Δt/τ_p) < 1: every semi-implicit
    // run there with a kernel that keeps ε off its floor must not.
    let share = |treatment: DragTreatment, want: fn(&Run) -> bool| {
        let past: Vec<&Run> = runs
            .iter()
            .filter(|(row, run)| row.treatment == treatment && run.dt_over_tau > 2.0)
            .filter(|(row, _)| {
                treatment == DragTreatment::Explicit
                    || (row.method)(1.0) != VoidFractionMethod::Centroid
            })
            .map(|(_, run)| run)
            .collect();
        if past.is_empty() {
            f64::NAN
        } else {
            past.iter().filter(|r| want(r)).count() as f64 / past.len() as f64
        }
    };
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "explicit at Δt > 2τ_p: share of runs that diverged",
            share(DragTreatment::Explicit, |r| r.status == Status::Unstable),
            "1",
            "forward Euler on m_eff dv/dt = F: amplification 1 − Δt/τ_p, unstable past Δt = 2τ_p",
        )
        .reference(1.0)
        .lower(1.0),
    );
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            "semi-implicit (overlap, smoothed) at Δt > 2τ_p: share of runs that stayed stable",
            share(DragTreatment::SemiImplicit, |r| {
                r.status != Status::Unstable
            }),
            "1",
            "backward Euler in the DEM's half kicks: amplification 1/(1 + h/2τ_p) < 1 at any step",
        )
        .reference(1.0)
        .lower(1.0),
    );
    out.charts.push(Chart {
        name: "stability-map".into(),
        title: "hovering beads, fluid's own step: C centroid, O overlap, S3/S1 smoothed 3/1 d"
            .into(),
        x_label: "d_p/Δx".into(),
        // The key of the rows is in the "chart row" metrics.
        y_label: format!(
            "row: 0-{a} 2 mm, {b}-{c} 0.2 mm; C, O, S3, S1 semi-implicit, C, O, S3 explicit",
            a = rows.len() - 1,
            b = rows.len(),
            c = 2 * rows.len() - 1
        ),
        log: false,
        series: [Status::Good, Status::Inaccurate, Status::Unstable]
            .into_iter()
            .zip(by_status)
            .map(|(s, points)| Series {
                label: s.label().into(),
                points,
                line: false,
            })
            .collect(),
    });
    out.charts.push(Chart {
        name: "speed-error".into(),
        title: "settling speed error of the runs that stayed stable".into(),
        x_label: "d_p/Δx".into(),
        y_label: "settling speed / Schiller–Naumann − 1 [%]".into(),
        log: false,
        series: errors,
    });
    Ok(out)
}

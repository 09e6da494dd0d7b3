//! Li & Li (2017) case 2 after Link et al. (2005): the spout–fluid bed. 24,500 glass beads
//! of 2.5 mm settled in a box 0.15 × 0.015 × 0.75 m, air at 1.5 m/s through the whole
//! bottom and a 30 m/s jet through a 0.01 × 0.015 m spout in its middle, two-way coupled
//! (Du Plessis & Masliyah drag, model A, exact-overlap ε) on the paper's 5 mm cells.
//!
//! The bed is the bench's (`coupling/spout-bed`): the paper's glass softened to
//! E = 1e7 Pa, which lengthens the stable DEM step eight-fold; a bed carried by the gas
//! has few lasting contacts whose stiffness matters. The fluid step is the flow's and the
//! coupling's own limit, at most 1e-4 s (the paper steps at 1e-5 s); the air is the
//! bench's (ρ = 1.205 kg/m³, μ = 1.81e-5 Pa s, against the paper's 1.2 and 1.85e-5).
//!
//! Figures: the pressure drop across the bed against its weight per area (the momentum
//! balance of a bed carried by the gas), its dominant frequency, the time-averaged gas
//! speed and particle flux across the bed at three heights, the bed height, the net
//! particle flux through those planes (zero in a stationary bed) and the bead count.

use crate::cases::coupling::{e, up_flow_column};
use crate::cases::coupling_bench::{AIR, CELLS, DT, EXTENT, GRAVITY, INLET_SPEED};
use crate::cases::coupling_fluidization::gas_params;
use crate::cases::dem_bench::bed_world;
use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::DuPlessisMasliyah;
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{Coupler, FluidView, UnresolvedCoupler, step_flow};
use sluice_dem::World;
use sluice_mesh::{Axis, Boundaries, CellField, Grid, Patch, PatchKind, Side, TimeFunction};
use sluice_vof::{FlowModel, FlowParams};
use std::collections::HashMap;
use std::time::Instant;

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "cases/spout-fluid",
        description: "Li & Li (2017) case 2 / Link et al. (2005): 24,500 glass beads (E = 1e7 Pa) in a 0.15 × 0.015 × 0.75 m spout–fluid bed, 1.5 m/s background and a 30 m/s jet, two-way: pressure drop against the bed weight, its frequency, gas speed and particle flux profiles, bed height, flux balance, bead count",
        quick: true,
        run: spout_fluid,
    }]
}

/// The jet's speed through the spout (m/s), Li & Li (2017) Table 1.
const JET_SPEED: f64 = 30.0;
/// The spout's cells along x: 0.07–0.08 m, the 0.01 m wide slot in the middle of the
/// bottom (Table 1), across the whole 0.015 m depth.
const SPOUT_CELLS: [usize; 2] = [14, 16];
/// Horizontal planes of the profiles and of the flux balance (m).
const PLANES: [f64; 3] = [0.05, 0.1, 0.2];
/// The Δp series is averaged over bins of this length (s): 250 Hz of bandwidth, ten
/// times the spouting frequencies of such beds.
const BIN: f64 = 2e-3;
/// Bed-height samples are taken every so many seconds.
const HEIGHT_EVERY: f64 = 5e-3;
/// Young's modulus of the softened glass (Pa), the bench's.
const SOFT_E: f64 = 1e7;

/// How long a run lasts and when its averages start (s).
struct Span {
    /// End of the run.
    end: f64,
    /// Start of the averages.
    from: f64,
}

/// What a run records.
struct Record {
    /// Δp less the air column (Pa), binned: (bin centre, mean).
    dp: Vec<(f64, f64)>,
    /// The beads' weight less their buoyancy per area (Pa).
    weight: f64,
    /// Per plane and cell column along x: the time integral of the gas's vertical
    /// speed averaged over y (m).
    gas: Vec<Vec<f64>>,
    /// Per plane and cell column: the bead mass that crossed upwards / downwards (kg).
    up: Vec<Vec<f64>>,
    down: Vec<Vec<f64>>,
    /// Seconds averaged.
    averaged: f64,
    /// Samples of the bed height: (time, the 99th percentile of the beads' centres).
    height: Vec<(f64, f64)>,
    /// Beads at the start and at the end.
    beads_start: usize,
    beads_end: usize,
    /// The beads' vertical momentum at the start and end of the averages (kg m/s).
    momentum: [f64; 2],
    /// Time integrals over the averages (N s): the pressure force Δp·A, the fluid's
    /// force on the beads, and the gas's momentum flux in at the inlet less out at the
    /// row where Δp is read.
    pressure_impulse: f64,
    bead_impulse: f64,
    flux_impulse: f64,
    /// Per plane, samples of the bead mass under it over the averages (kg).
    below: Vec<Vec<f64>>,
    /// The beads at the end: x, z and speed.
    snapshot: Vec<(f64, f64, f64)>,
    /// Fluid steps, DEM steps, wall seconds.
    steps: usize,
    dem_steps: u64,
    seconds: f64,
}

/// The bed's boundaries: no-slip walls, the background inlet at z = 0 with the spout
/// patch in its middle, the pressure outlet at the top.
fn boundaries(g: &Grid) -> Result<Boundaries, String> {
    let base = up_flow_column(
        g,
        PatchKind::NoSlipWall,
        TimeFunction::Constant(INLET_SPEED),
        0.0,
    )?;
    let spout = Patch {
        name: "spout".into(),
        side: Side::ZMin,
        lo: [SPOUT_CELLS[0], 0],
        hi: [SPOUT_CELLS[1], g.n(Axis::Y)],
        kind: PatchKind::VelocityInlet {
            speed: TimeFunction::Constant(JET_SPEED),
            liquid_fraction: 0.0,
        },
    };
    let sides = Side::ALL.map(|s| base.default_kind(s).clone());
    Boundaries::new(g, sides, vec![spout]).map_err(e)
}

/// The mean of `f` over the cells of row `k`.
fn row_mean(f: &CellField, nx: usize, ny: usize, k: isize) -> f64 {
    let mut s = 0.0;
    for j in 0..ny as isize {
        for i in 0..nx as isize {
            s += f.get(i, j, k);
        }
    }
    s / (nx * ny) as f64
}

/// The pressure on the inlet face (Pa): the bottom row's mean plus the normal
/// pressure-gradient force the inlet face carries for the bottom half cell's beads, over
/// the bed's cross-section (`UnresolvedCoupler::wall_pressure_force`; Zhou et al. 2010).
fn inlet_pressure(coupler: &mut UnresolvedCoupler, flow: &FlowModel) -> Result<f64, String> {
    let view = FluidView {
        flow,
        liquid_fraction: None,
    };
    let share = coupler.wall_pressure_force(view).map_err(e)?[2] / (EXTENT[0] * EXTENT[1]);
    Ok(row_mean(flow.pressure(), CELLS[0], CELLS[1], 0) + share)
}

/// The 99th percentile of the beads' centre heights (m).
fn bed_top(world: &World) -> f64 {
    let mut z: Vec<f64> = world.particles().positions().iter().map(|p| p.z).collect();
    let n = ((0.99 * z.len() as f64) as usize).min(z.len().saturating_sub(1));
    z.select_nth_unstable_by(n, f64::total_cmp);
    z[n]
}

/// The bead mass under the height `z` (kg).
fn mass_below(world: &World, z: f64) -> f64 {
    let p = world.particles();
    p.positions()
        .iter()
        .zip(p.masses())
        .filter(|(x, _)| x.z < z)
        .map(|(_, m)| m)
        .sum()
}

/// The gas's vertical momentum flux (N) in through the inlet face less out through the
/// z face `k_out`: ρ Σ U²/ε A_f at the inlet (U the superficial inlet speed of the face,
/// ε the bottom cell's: the interstitial speed U/ε carries ρεu² per area) less
/// ρ Σ ε w² A_f at `k_out`, with w the face's (interstitial) speed.
fn momentum_flux(flow: &FlowModel, eps: &CellField, k_out: usize) -> f64 {
    let [nx, ny, _] = CELLS;
    let face = EXTENT[0] / nx as f64 * EXTENT[1] / ny as f64;
    let w = &flow.velocity().z;
    let mut sum = 0.0;
    for j in 0..ny as isize {
        for i in 0..nx as isize {
            let spout = (SPOUT_CELLS[0] as isize..SPOUT_CELLS[1] as isize).contains(&i);
            let u = if spout { JET_SPEED } else { INLET_SPEED };
            let k = k_out as isize;
            let e_out = 0.5 * (eps.get(i, j, k - 1) + eps.get(i, j, k));
            sum += u * u / eps.get(i, j, 0) - e_out * w.get(i, j, k).powi(2);
        }
    }
    AIR.density * face * sum
}

/// The beads' vertical momentum (kg m/s).
fn momentum_z(world: &World) -> f64 {
    let p = world.particles();
    p.masses()
        .iter()
        .zip(p.velocities())
        .map(|(m, v)| m * v.z)
        .sum()
}

/// Runs the bed over `span` and records its figures.
fn run(span: &Span) -> Result<Record, String> {
    let start = Instant::now();
    let mut world = bed_world(SOFT_E, 200)?;
    let g = Grid::from_extent([0.0; 3], EXTENT, CELLS).map_err(e)?;
    let [nx, ny, nz] = CELLS;
    let h = EXTENT[2] / nz as f64;
    let fp = FlowParams {
        gravity: GRAVITY,
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, boundaries(&g)?, AIR, fp).map_err(e)?;
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(
        gas_params(
            Box::new(DuPlessisMasliyah),
            VoidFractionMethod::ExactOverlap,
        ),
        view,
    )
    .map_err(e)?;
    let area = EXTENT[0] * EXTENT[1];
    // The beads' weight less their buoyancy: m g (1 − ρ_f/ρ_p), the bench's glass.
    let mass: f64 = world.particles().masses().iter().sum();
    let rho_p = sluice_dem::Material::glass().density;
    let gz = -GRAVITY[2];
    // Δp from the inlet face to the third row under the outlet, less the air column's
    // weight, as in `coupling/fluidization`.
    let k_high = nz as isize - 3;
    let air_column = AIR.density * gz * (k_high as f64 + 0.5) * h;
    let planes: Vec<usize> = PLANES.iter().map(|z| (z / h).round() as usize).collect();
    let mut rec = Record {
        dp: Vec::new(),
        weight: mass * (1.0 - AIR.density / rho_p) * gz / area,
        gas: vec![vec![0.0; nx]; PLANES.len()],
        up: vec![vec![0.0; nx]; PLANES.len()],
        down: vec![vec![0.0; nx]; PLANES.len()],
        averaged: 0.0,
        height: Vec::new(),
        beads_start: world.particles().len(),
        beads_end: 0,
        momentum: [0.0; 2],
        pressure_impulse: 0.0,
        bead_impulse: 0.0,
        flux_impulse: 0.0,
        below: vec![Vec::new(); PLANES.len()],
        snapshot: Vec::new(),
        steps: 0,
        dem_steps: 0,
        seconds: 0.0,
    };
    let mut last_z: HashMap<u64, f64> = world
        .particles()
        .ids()
        .iter()
        .zip(world.particles().positions())
        .map(|(&id, p)| (id, p.z))
        .collect();
    let (mut bin_dp, mut bin_t) = (0.0, 0.0);
    let mut next_height = 0.0;
    let mut started = false;
    let tiny = 1e-12;
    while flow.time() < span.end - tiny {
        let limit = [DT, span.end - flow.time(), coupler.max_dt().dt];
        let dt = limit.into_iter().fold(flow.max_dt().min(), f64::min);
        step_flow(&mut coupler, &mut flow, &mut world, dt).map_err(e)?;
        rec.steps += 1;
        let t = flow.time();
        let dp = inlet_pressure(&mut coupler, &flow)?
            - row_mean(flow.pressure(), nx, ny, k_high)
            - air_column;
        bin_dp += dt * dp;
        bin_t += dt;
        if bin_t >= BIN - tiny {
            rec.dp.push((t - 0.5 * bin_t, bin_dp / bin_t));
            (bin_dp, bin_t) = (0.0, 0.0);
        }
        if t >= next_height - tiny {
            rec.height.push((t, bed_top(&world)));
            if t > span.from + tiny {
                for (n, z) in PLANES.iter().enumerate() {
                    rec.below[n].push(mass_below(&world, *z));
                }
            }
            if rec.height.len() % 10 == 1 {
                eprintln!(
                    "    t = {t:.3} s, Δp/(W/A) = {:.3}, {} fluid steps, {:.0} s wall",
                    dp / rec.weight,
                    rec.steps,
                    start.elapsed().as_secs_f64()
                );
            }
            next_height += HEIGHT_EVERY;
        }
        let averaging = t > span.from + tiny;
        if averaging && !started {
            started = true;
            rec.momentum[0] = momentum_z(&world);
        }
        if averaging {
            // The fluid's impulse on the beads over the step: the implicit drag's,
            // summed over the DEM sub-steps, and the held force's (−V_p∇p).
            let drag: f64 = world.particles().fluid_impulse().iter().map(|j| j.z).sum();
            let held: f64 = world.external_forces_mut().iter().map(|f| f.z).sum();
            rec.bead_impulse += drag + dt * held;
            rec.pressure_impulse += dt * dp * area;
            let eps = coupler
                .void_fraction()
                .ok_or("the two-way coupler has no ε")?;
            rec.flux_impulse += dt * momentum_flux(&flow, eps, k_high as usize);
        }
        let parts = world.particles();
        for ((id, x), m) in parts
            .ids()
            .iter()
            .zip(parts.positions())
            .zip(parts.masses())
        {
            let z0 = last_z.insert(*id, x.z).unwrap_or(x.z);
            if !averaging {
                continue;
            }
            let i = ((x.x / EXTENT[0] * nx as f64) as usize).min(nx - 1);
            for (n, &k) in planes.iter().enumerate() {
                let zp = k as f64 * h;
                if z0 < zp && x.z >= zp {
                    rec.up[n][i] += m;
                } else if z0 >= zp && x.z < zp {
                    rec.down[n][i] += m;
                }
            }
        }
        if averaging {
            rec.averaged += dt;
            let w = &flow.velocity().z;
            for (n, &k) in planes.iter().enumerate() {
                for (i, acc) in rec.gas[n].iter_mut().enumerate() {
                    let s: f64 = (0..ny as isize)
                        .map(|j| w.get(i as isize, j, k as isize))
                        .sum();
                    *acc += dt * s / ny as f64;
                }
            }
        }
    }
    rec.momentum[1] = momentum_z(&world);
    let parts = world.particles();
    rec.beads_end = parts.len();
    rec.snapshot = parts
        .positions()
        .iter()
        .zip(parts.velocities())
        .map(|(x, v)| (x.x, x.z, v.norm()))
        .collect();
    rec.dem_steps = world.steps();
    rec.seconds = start.elapsed().as_secs_f64();
    Ok(rec)
}

/// The mean and the standard error of the mean of `x`, from the spread of means over
/// `blocks` consecutive blocks (the samples are correlated over a bubble's passage).
fn block_mean(x: &[f64], blocks: usize) -> (f64, f64) {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n.max(1) as f64;
    let size = n / blocks.max(1);
    if size == 0 || blocks < 2 {
        return (mean, f64::NAN);
    }
    let means: Vec<f64> = (0..blocks)
        .map(|b| x[b * size..(b + 1) * size].iter().sum::<f64>() / size as f64)
        .collect();
    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (blocks - 1) as f64;
    (mean, (var / blocks as f64).sqrt())
}

/// The frequency (Hz) of the largest peak of the periodogram of `x` (sampled every
/// `BIN` s, mean removed) between 1/T and 50 Hz, in steps of 1/(4T).
fn dominant_frequency(x: &[f64]) -> f64 {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n.max(1) as f64;
    let t = n as f64 * BIN;
    let mut best = (f64::NAN, 0.0);
    let mut f = 1.0 / t;
    while f <= 50.0 {
        let w = 2.0 * std::f64::consts::PI * f * BIN;
        let (mut c, mut s) = (0.0, 0.0);
        for (m, v) in x.iter().enumerate() {
            c += (v - mean) * (w * m as f64).cos();
            s += (v - mean) * (w * m as f64).sin();
        }
        let power = c * c + s * s;
        if power > best.1 {
            best = (f, power);
        }
        f += 0.25 / t;
    }
    best.0
}

fn spout_fluid(mode: Mode) -> Result<Outcome, String> {
    // Switched on at once over the settled bed, the jet and the background lift the
    // packing as a plug (Δp reaches 8 W/A in the first milliseconds, the fixed bed's
    // Ergun drop) and a cavity opens under it; the plug is at 0.45–0.6 m at 0.25 s and
    // falls back over the next few tenths of a second. The quick run averages over
    // 0.06–0.12 s, the lift, where only the gas–bead momentum exchange is steady; the
    // full one from 0.6 s, after the plug has fallen back into periodic spouting.
    let span = match mode {
        Mode::Quick => Span {
            end: 0.12,
            from: 0.06,
        },
        Mode::Full => Span {
            end: 1.5,
            from: 0.6,
        },
    };
    let r = run(&span)?;
    let mut out = Outcome::default();
    let expected = 24_500;
    out.metrics.push(
        Metric::new(
            "beads at the end less the settled bed's 24,500",
            r.beads_end as f64 - expected as f64,
            "1",
            "the DEM box is closed and nothing is inserted or removed: the count is conserved exactly",
        )
        .reference(0.0)
        .lower(0.0)
        .upper(0.0),
    );
    if r.beads_start != expected {
        return Err(format!(
            "the settled bed has {} beads; expected {expected}",
            r.beads_start
        ));
    }
    let window: Vec<f64> =
        r.dp.iter()
            .filter(|p| p.0 > span.from)
            .map(|p| p.1)
            .collect();
    let (mean_dp, se_dp) = block_mean(&window, 5);
    let weight_force = r.weight * EXTENT[0] * EXTENT[1];
    let accel = (r.momentum[1] - r.momentum[0]) / r.averaged / weight_force;
    let flux = r.flux_impulse / r.averaged / weight_force;
    out.metrics.push(
        Metric::new(
            "gas momentum over the averages: Δp·A + net momentum influx − fluid force on the beads, over W",
            (r.pressure_impulse + r.flux_impulse - r.bead_impulse) / r.averaged / weight_force,
            "1",
            "Newton's third law between gas and beads over the column from the inlet face to the row Δp is read at: the gas's momentum there is ρQL, fixed by continuity, so what the pressure and the momentum flux give the gas it hands to the beads; 2 % covers the gas's shear on the no-slip walls (~0.1 %), the air column's weight over the beads' volume (0.05 %) and the spout's inflow taken at the bottom cell's ε (the jet's flux is 3 % of W)",
        )
        .reference(0.0)
        .lower(-0.02)
        .upper(0.02),
    );
    // The beads' momentum balance: Δp·A + the gas's net momentum influx = W + dP/dt
    // − the walls' share. The walls (no-slip for the gas, μ = 0.09 for the beads) hold a
    // bed 6 beads deep between its 15 mm faces only by friction while it is carried:
    // 3 % allows for that share.
    out.metrics.push(
        Metric::new(
            format!(
                "beads' momentum over t > {} s: (Δp·A + net gas momentum influx − dP/dt − W) / W",
                span.from
            ),
            mean_dp / r.weight + flux - accel - 1.0,
            "1",
            "momentum balance of the beads carried by the gas (1.5 m/s background > U_mf = 1.26 m/s, Wen & Yu 1966), their momentum change dP/dt over the window included; 3 % is the share of the weight the walls' friction (μ = 0.09) may carry in a bed 6 beads deep",
        )
        .reference(0.0)
        .lower(-0.03)
        .upper(0.03),
    );
    let balance = Metric::new(
        format!(
            "mean Δp·A + net gas momentum influx over t > {} s against the bed weight ({:.1} Pa · A)",
            span.from, r.weight
        ),
        mean_dp / r.weight + flux - 1.0,
        "1",
        "in periodic spouting the beads' momentum change averages out: Δp·A + (ρU²A)_in − (ρU²A)_out = W; 3 % covers the walls' friction (μ = 0.09) and the residual momentum change (reported)",
    )
    .reference(0.0);
    out.metrics.push(match mode {
        Mode::Full => balance.lower(-0.03).upper(0.03),
        // The start-up plug is still falling back at the quick run's end: no steady
        // balance yet (the check above includes its momentum change).
        Mode::Quick => balance,
    });
    // Figures of the balance above, W = the bed weight, all dimensionless.
    let parts = [
        (
            "mean Δp alone against the bed weight per area",
            mean_dp / r.weight - 1.0,
            "without the jet's momentum influx",
        ),
        (
            "net gas momentum influx over W",
            flux,
            "ρΣU²/ε A_f in at the inlet less ρΣεw²A_f out at the top row",
        ),
        (
            "standard error of the mean Δp (5 blocks) over the weight per area",
            se_dp / r.weight,
            "the spouting bed's fluctuation, averaged over the window",
        ),
        (
            "the beads' vertical momentum change over the window per time, over W",
            accel,
            "the part of the weight the gas does not carry while the bed accelerates",
        ),
    ];
    for (name, value, source) in parts {
        out.metrics.push(Metric::info(name, value, "1", source));
    }
    out.metrics.push(Metric::info(
        "dominant frequency of Δp",
        dominant_frequency(&window),
        "Hz",
        "periodogram peak of the binned Δp over the averaging window; Link et al. (2005) report regular Δp fluctuations in spout–fluidisation but no digitised spectrum is public: information",
    ));
    let heights: Vec<f64> = r
        .height
        .iter()
        .filter(|p| p.0 > span.from)
        .map(|p| p.1)
        .collect();
    out.metrics.push(Metric::info(
        "bed height (99th percentile of the bead centres), time-averaged",
        heights.iter().sum::<f64>() / heights.len().max(1) as f64,
        "m",
        "Li & Li (2017) Fig. 2 shows it close to Link et al.'s image; no figure is published: information",
    ));
    let mut gas_series = Vec::new();
    let mut flux_series = Vec::new();
    let dx = EXTENT[0] / CELLS[0] as f64;
    let cell_area = dx * EXTENT[1];
    for (n, z) in PLANES.iter().enumerate() {
        let x = |i: usize| (i as f64 + 0.5) * dx;
        gas_series.push(Series {
            label: format!("z = {z} m (no public Link et al. data)"),
            points: r.gas[n]
                .iter()
                .enumerate()
                .map(|(i, s)| (x(i), s / r.averaged))
                .collect(),
            line: true,
        });
        flux_series.push(Series {
            label: format!("z = {z} m (no public Link et al. data)"),
            points: (0..CELLS[0])
                .map(|i| (x(i), (r.up[n][i] - r.down[n][i]) / (cell_area * r.averaged)))
                .collect(),
            line: true,
        });
        let up: f64 = r.up[n].iter().sum();
        let down: f64 = r.down[n].iter().sum();
        // The net mass through the plane is the change of the mass under it over the
        // window; a bed that spouts steadily changes it only by its fluctuation σ, so
        // the net flux's standard error is √2 σ / T.
        let below = &r.below[n];
        let mean_below = below.iter().sum::<f64>() / below.len().max(1) as f64;
        let sigma = (below.iter().map(|m| (m - mean_below).powi(2)).sum::<f64>()
            / below.len().saturating_sub(1).max(1) as f64)
            .sqrt();
        let bound = 0.02_f64.max(2.0 * std::f64::consts::SQRT_2 * sigma / up);
        let metric = Metric::new(
            format!("net bead mass flux through z = {z} m over the up-flux"),
            (up - down) / up,
            "1",
            format!(
                "mass conservation in a stationary bed: what crosses up comes down; the window is 2 % or twice the standard error √2σ/T of the mass under the plane (σ = {:.2e} kg), whichever is larger",
                sigma
            ),
        )
        .reference(0.0);
        out.metrics.push(match mode {
            Mode::Full => metric.lower(-bound).upper(bound),
            // The start-up slug is still falling back: the bed is not stationary yet.
            Mode::Quick => metric,
        });
        out.metrics.push(Metric::info(
            format!("up-flux of beads through z = {z} m"),
            up / (EXTENT[0] * EXTENT[1] * r.averaged),
            "kg/(m² s)",
            "the circulation the balance is measured against",
        ));
    }
    out.metrics.push(Metric::info(
        "simulated seconds per wall hour",
        span.end / r.seconds * 3600.0,
        "s/h",
        "the whole run, bed set-up included",
    ));
    out.metrics
        .push(Metric::info("wall time", r.seconds, "s", "the whole run"));
    out.metrics.push(Metric::info(
        "fluid steps, mean step",
        r.steps as f64,
        "1",
        format!(
            "mean step {:.2e} s, {} DEM steps in all",
            span.end / r.steps as f64,
            r.dem_steps
        ),
    ));
    out.charts.push(Chart {
        name: "pressure-drop".into(),
        title: "spout–fluid bed: pressure drop across the bed".into(),
        x_label: "t [s]".into(),
        y_label: "Δp / (W/A)".into(),
        log: false,
        series: vec![
            Series {
                label: "Δp (2 ms bins)".into(),
                points: r.dp.iter().map(|&(t, p)| (t, p / r.weight)).collect(),
                line: true,
            },
            Series {
                label: "bed weight per area".into(),
                points: vec![(0.0, 1.0), (span.end, 1.0)],
                line: true,
            },
        ],
    });
    // No digitised Link et al. (2005) profile is public: the profiles are information.
    let profile = |name: &str, title: &str, y_label: &str, series| Chart {
        name: name.into(),
        title: format!("{title}, t > {} s", span.from),
        x_label: "x [m]".into(),
        y_label: y_label.into(),
        log: false,
        series,
    };
    out.charts.push(profile(
        "gas-velocity",
        "mean vertical gas speed (interstitial)",
        "w [m/s]",
        gas_series,
    ));
    out.charts.push(profile(
        "particle-flux",
        "mean vertical bead mass flux",
        "flux [kg/(m² s)]",
        flux_series,
    ));
    let class = |lo: f64, hi: f64, label: &str| Series {
        label: label.into(),
        points: r
            .snapshot
            .iter()
            .filter(|b| b.2 >= lo && b.2 < hi)
            .map(|b| (b.0, b.1))
            .collect(),
        line: false,
    };
    out.charts.push(Chart {
        name: "snapshot".into(),
        title: format!("beads at t = {} s (x–z), by speed", span.end),
        x_label: "x [m]".into(),
        y_label: "z [m]".into(),
        log: false,
        series: vec![
            class(0.0, 0.1, "|v| < 0.1 m/s"),
            class(0.1, 1.0, "0.1–1 m/s"),
            class(1.0, f64::INFINITY, "|v| ≥ 1 m/s"),
        ],
    });
    Ok(out)
}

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

use crate::coupling::bench::{AIR, CELLS, DT, EXTENT, GRAVITY, INLET_SPEED};
use crate::coupling::fluidization::gas_params;
use crate::coupling::{e, up_flow_column};
use crate::dem::bench::bed_world;
mod run;

use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use run::{Span, run};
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
            Kind::Conservation,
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
            Kind::Conservation,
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
            Kind::Conservation,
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
        Kind::Conservation,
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
            Kind::Conservation,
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

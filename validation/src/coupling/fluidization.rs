//! Fluidisation of a bed of 2.5 mm glass beads by air whose inlet speed is ramped from
//! rest to 2 m/s: the bed's pressure-drop curve, the minimum fluidisation speed read from
//! it against Wen & Yu (1966), and the fluidised bed's pressure drop against its weight.
//!
//! The bed is poured in a column of the spout bed's depth (the paper's case 2 beads),
//! fully coupled: the DEM moves the beads at its own sub-step, the fluid steps at its own,
//! and the drag is Gidaspow's Ergun / Wen–Yu law, so that Wen–Yu's U_mf is the law's own
//! prediction at the bed's packing.

use crate::coupling::up_flow_column;
use crate::coupling::{e, ergun_gradient};
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::{DragLaw, DuPlessisMasliyah, GidaspowErgunWenYu};
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    Coupler, CouplingParams, Direction, FluidView, Forces, UnresolvedCoupler, step_flow,
};
use sluice_dem::{ContactLaw, Material, MaterialTable, SubCycling, Vec3, Wall, World, WorldParams};
use sluice_mesh::{CellField, Grid, PatchKind, TimeFunction};
use sluice_vof::{FlowModel, FlowParams, Fluid};

/// Air at 20 °C, as in `validation/umf_ergun_glass_2p5mm_air.csv`.
const AIR: Fluid = Fluid {
    density: 1.205,
    viscosity: 1.81e-5,
};

/// The beads' density (kg/m³), the spout bed's glass.
const RHO_P: f64 = 2526.0;

/// Wen & Yu (1966)'s minimum fluidisation speed of these beads in air (m/s), from
/// `validation/single_particle_terminal_velocity_and_umf.csv`.
const UMF_WEN_YU: f64 = 1.2596;

/// The cell size (m): two bead diameters, the paper's 5 mm.
const CELL: f64 = 5e-3;

/// The case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "coupling/fluidization",
        description: "2.5 mm glass beads in air, the inlet ramped from 0 to 2 m/s: the pressure-drop curve, U_mf against Wen–Yu (1966) and the fluidised pressure drop against the bed's weight",
        quick: true,
        run: fluidization,
    }]
}

/// Depth of the column across y (m): the spout bed's 15 mm, six beads.
const DEPTH: f64 = 0.015;

/// The column of one run.
struct Column {
    /// Width across x (m).
    width: f64,
    /// Height of the poured packing (m).
    bed_top: f64,
    /// Height of the domain above the inlet (m).
    height: f64,
    /// Duration of the ramp from 0 to the top speed (s).
    ramp: f64,
    /// Time held at the top speed after the ramp (s).
    hold: f64,
}

/// The top inlet speed (m/s): 1.6 U_mf, well fluidised, a sixth of the beads' terminal
/// speed (12.5 m/s), so that no bead is carried out.
const TOP_SPEED: f64 = 2.0;

/// The bed's pressure-drop curve: (superficial speed, Δp less the air column) points, each
/// a mean over `BIN` seconds of fluid steps.
struct Curve {
    points: Vec<(f64, f64)>,
    /// The fluid's force on the beads over their weight, against the speed, per bin.
    carried: Vec<(f64, f64)>,
    /// The weight of the beads less their buoyancy, per area of the column (Pa).
    weight: f64,
    /// Mean ε of the packing's inner rows at the start.
    eps: f64,
    /// Height of the packing (m), from its solid volume and ε.
    bed_height: f64,
    /// Beads in the bed.
    beads: usize,
    /// The beads' weight (N).
    gross: f64,
    /// The column's cross-section (m²).
    area: f64,
}

/// Averaging interval of the curve (s): a few slug periods of a 2 cm column would smear
/// U over 0.1 m/s; 0.02 s spans 0.016 m/s of the ramp at most.
const BIN: f64 = 0.02;

/// The beads' diameter (m), the paper's.
const D: f64 = 2.5e-3;

/// A DEM world of the beads (the paper's glass softened to E = 1e7 Pa: the stable step
/// grows 8-fold, and a bed carried by the gas has no lasting contacts whose stiffness
/// matters) in a box of frictionless walls, so that the walls carry none of the weight,
/// poured from a random loose fill and settled: as many beads as fill `bed_top` at the
/// solid fraction 0.6 of a poured bed of glass.
fn poured_bed(column: &Column) -> Result<World, String> {
    use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random, settle};
    let law = ContactLaw::hertz_mindlin();
    let glass = Material {
        youngs_modulus: 1e7,
        density: RHO_P,
        ..Material::glass()
    };
    let wall = Material {
        youngs_modulus: f64::INFINITY,
        sliding_friction: 0.0,
        rolling_friction: 0.0,
        ..glass
    };
    let table = MaterialTable::new(vec![glass, wall], law.damping).map_err(e)?;
    let mut world = World::new(
        table,
        law,
        WorldParams {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            ..WorldParams::default()
        },
    )
    .map_err(e)?;
    let top = Vec3::new(column.width, DEPTH, column.height);
    for w in Wall::box_inside(Vec3::zeros(), top, 1).map_err(e)? {
        world.add_wall(w).map_err(e)?;
    }
    let volume = std::f64::consts::PI / 6.0 * D.powi(3);
    let n = (0.6 * column.width * DEPTH * column.bed_top / volume).round() as usize;
    // A loose fill at a solid fraction of 0.3, which random insertion reaches.
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::new(column.width, DEPTH, 2.0 * column.bed_top),
    };
    let placed = insert_random(
        &region,
        &SizeDistribution::Constant(D),
        Target::Count(n),
        &[],
        7,
        10_000_000,
    )
    .map_err(e)?;
    add_placed(&mut world, &placed, 0).map_err(e)?;
    let dt = world.step_limits().stable;
    world.set_time_step(dt, SubCycling::Refuse).map_err(e)?;
    // Settled when the kinetic energy per bead is that of 1 mm/s: the ramp's first
    // tenth of a second at a few cm/s leaves the packing as it is.
    let mass = RHO_P * volume;
    settle(&mut world, 0.5 * mass * 1e-6, 200, 100_000).map_err(e)?;
    Ok(world)
}

/// Two-way coupling of glass beads in a gas with `drag` and `void_fraction`: the
/// pressure-gradient force on (it carries the beads' buoyancy in formulation A), no added
/// mass (ρ_f/ρ_p = 5e-4, as the program decides), no capillary force, ε_min = 0.3.
pub(crate) fn gas_params(
    drag: Box<dyn DragLaw>,
    void_fraction: VoidFractionMethod,
) -> CouplingParams {
    CouplingParams {
        drag,
        void_fraction,
        min_void_fraction: 0.3,
        forces: Forces {
            pressure_gradient: true,
            added_mass: None,
            capillary: None,
            lift: false,
        },
        direction: Direction::TwoWay,
        wet_collisions: None,
        drag_treatment: sluice_coupling::DragTreatment::SemiImplicit,
    }
}

/// Runs the column with `drag` and returns its pressure-drop curve.
fn run_column(column: &Column, drag: Box<dyn DragLaw>) -> Result<Curve, String> {
    let mut world = poured_bed(column)?;
    let d = D;
    let nx = (column.width / CELL).round() as usize;
    let nz = (column.height / CELL).round() as usize;
    let g = Grid::from_extent(
        [0.0, 0.0, 0.0],
        [column.width, DEPTH, column.height],
        [nx, 3, nz],
    )
    .map_err(e)?;
    let b = up_flow_column(
        &g,
        PatchKind::FreeSlipWall,
        TimeFunction::Table(vec![(0.0, 0.0), (column.ramp, TOP_SPEED)]),
        0.0,
    )?;
    let gravity = -9.81;
    let fp = FlowParams {
        gravity: [0.0, 0.0, gravity],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, AIR, fp).map_err(e)?;
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(
        // Beads of half a cell: the exact overlap. A smoothing kernel over 3 d (a Gaussian
        // of σ = 5.3 mm) would spread a bed 13 beads deep into the freeboard and loosen
        // its inner rows.
        gas_params(drag, VoidFractionMethod::ExactOverlap),
        view,
    )
    .map_err(e)?;
    // The bed rests on the inlet, a uniform distributor (its speed is superficial). The
    // pressure on the inlet face is the bottom row's plus the pressure-gradient force the
    // inlet face carries for the bottom half cell's beads, over the area
    // (`UnresolvedCoupler::wall_pressure_force`); the drop from there to a row near the
    // outlet, less the air column's weight, is the bed's.
    let k_high = nz as isize - 3;
    let z_of = |k: isize| (k as f64 + 0.5) * CELL;
    let air_column = AIR.density * -gravity * z_of(k_high);
    let row = |f: &CellField, k: isize| {
        let mut s = 0.0;
        for j in 0..3 {
            for i in 0..nx as isize {
                s += f.get(i, j, k);
            }
        }
        s / (3 * nx) as f64
    };
    let area = column.width * DEPTH;
    let beads = world.particles().len();
    let solid: f64 = world
        .particles()
        .radii()
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let weight = solid * (RHO_P - AIR.density) * -gravity / area;
    let end = column.ramp + column.hold;
    let gross = solid * RHO_P * -gravity;
    let mut points = Vec::new();
    let mut carried = Vec::new();
    let (mut sum_u, mut sum_dp, mut sum_f, mut dt_sum) = (0.0, 0.0, 0.0, 0.0);
    let mut eps = f64::NAN;
    let inlet = TimeFunction::Table(vec![(0.0, 0.0), (column.ramp, TOP_SPEED)]);
    while flow.time() < end - 1e-12 {
        let dt = flow
            .max_dt()
            .min()
            .min(coupler.max_dt().dt)
            .min(5e-4)
            .min(end - flow.time());
        let t_mid = flow.time() + 0.5 * dt;
        step_flow(&mut coupler, &mut flow, &mut world, dt).map_err(e)?;
        if eps.is_nan() {
            // The packing's inner rows: a bead's width above the inlet to a kernel's
            // width under the top.
            let f = coupler.void_fraction().expect("two-way");
            let rows: Vec<isize> = (0..nz as isize)
                .filter(|&k| z_of(k) > 2.0 * d && z_of(k) < column.bed_top - 4.0 * d)
                .collect();
            eps = rows.iter().map(|&k| row(f, k)).sum::<f64>() / rows.len() as f64;
        }
        // The fluid's impulse on the beads over the step: the implicit drag's, summed over
        // the DEM sub-steps, and the held force's (the pressure gradient's).
        let drag: f64 = world.particles().fluid_impulse().iter().map(|j| j.z).sum();
        let held: f64 = world.external_forces_mut().iter().map(|f| f.z).sum();
        sum_f += drag + dt * held;
        let p = flow.pressure();
        let inlet_share = coupler
            .wall_pressure_force(FluidView {
                flow: &flow,
                liquid_fraction: None,
            })
            .map_err(e)?[2]
            / area;
        sum_dp += dt * (row(p, 0) + inlet_share - row(p, k_high) - air_column);
        sum_u += dt * inlet.eval(t_mid);
        dt_sum += dt;
        if dt_sum >= BIN - 1e-12 {
            points.push((sum_u / dt_sum, sum_dp / dt_sum));
            carried.push((sum_u / dt_sum, sum_f / dt_sum / gross));
            (sum_u, sum_dp, sum_f, dt_sum) = (0.0, 0.0, 0.0, 0.0);
        }
    }
    Ok(Curve {
        points,
        carried,
        weight,
        eps,
        bed_height: solid / (area * (1.0 - eps)),
        beads,
        gross,
        area,
    })
}

/// The minimum fluidisation speed read from the curve as experiments read it: the
/// fixed-bed branch (Δp below 80 % of the fluidised plateau) fitted by Ergun's form
/// Δp = aU + bU², intersected with the plateau `level`.
fn read_umf(points: &[(f64, f64)], level: f64) -> Result<f64, String> {
    // Least squares of Δp/U = a + bU over the fixed branch.
    let fixed: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|&(u, dp)| u > 0.05 && dp < 0.8 * level)
        .collect();
    if fixed.len() < 3 {
        return Err(format!(
            "the fixed-bed branch has {} points below 80 % of the plateau",
            fixed.len()
        ));
    }
    let n = fixed.len() as f64;
    let (sx, sy) = fixed
        .iter()
        .fold((0.0, 0.0), |(a, b), &(u, dp)| (a + u, b + dp / u));
    let (mx, my) = (sx / n, sy / n);
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for &(u, dp) in &fixed {
        sxx += (u - mx) * (u - mx);
        sxy += (u - mx) * (dp / u - my);
    }
    let b = sxy / sxx;
    let a = my - b * mx;
    let u = speed_at(a, b, level);
    if !(u.is_finite() && u > 0.0) {
        return Err(format!(
            "the fixed-bed fit Δp = {a:.4}U + {b:.4}U² does not reach the plateau {level:.1} Pa"
        ));
    }
    Ok(u)
}

/// The speed U > 0 at which a drop of Ergun's form a U + b U² reaches `level`: the
/// positive root of b U² + a U − level = 0.
fn speed_at(a: f64, b: f64, level: f64) -> f64 {
    if b.abs() < 1e-300 {
        level / a
    } else {
        (-a + (a * a + 4.0 * b * level).sqrt()) / (2.0 * b)
    }
}

/// The plateau: the mean Δp over the points at U ≥ 1.3 U_mf (Wen–Yu), well past the
/// transition's overshoot, and the standard error of that mean over its bins.
fn plateau(points: &[(f64, f64)]) -> Result<(f64, f64), String> {
    let high: Vec<f64> = points
        .iter()
        .filter(|p| p.0 >= 1.3 * UMF_WEN_YU)
        .map(|p| p.1)
        .collect();
    if high.len() < 5 {
        return Err(format!("{} bins above 1.3 U_mf", high.len()));
    }
    let n = high.len() as f64;
    let mean = high.iter().sum::<f64>() / n;
    let var = high.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Ok((mean, (var / n).sqrt()))
}

/// `metric` with the window ±`half` about 0 in the full mode; reported in the quick mode,
/// whose 4 cm column (8 cells across, 1.5 cm deep) channels at the walls and slugs at
/// 1.4 U_mf, so that neither the fixed branch nor the fluidised plateau is a wide bed's.
fn windowed(mode: Mode, metric: Metric, half: f64) -> Metric {
    match mode {
        Mode::Quick => metric,
        Mode::Full => metric.reference(0.0).lower(-half).upper(half),
    }
}

fn fluidization(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let column = match mode {
        // 1,300 beads, 3 cm of packing in a column 4 cm wide (H/D < 1).
        Mode::Quick => Column {
            width: 0.04,
            bed_top: 0.03,
            height: 0.15,
            ramp: 1.2,
            hold: 0.4,
        },
        // 5,500 beads, 5 cm of packing in a column 10 cm wide, 20 cells across.
        Mode::Full => Column {
            width: 0.1,
            bed_top: 0.05,
            height: 0.25,
            ramp: 2.5,
            hold: 0.5,
        },
    };
    let laws: Vec<(&str, Box<dyn DragLaw>)> = match mode {
        Mode::Quick => vec![("GidaspowErgunWenYu", Box::new(GidaspowErgunWenYu))],
        Mode::Full => vec![
            ("GidaspowErgunWenYu", Box::new(GidaspowErgunWenYu)),
            ("DuPlessisMasliyah", Box::new(DuPlessisMasliyah)),
        ],
    };
    let mut series = Vec::new();
    let mut weight_line = Vec::new();
    for (label, drag) in laws {
        let curve = run_column(&column, drag)?;
        let (level, stderr) = plateau(&curve.points)?;
        let umf = read_umf(&curve.points, level)?;
        let checked = label == "GidaspowErgunWenYu";
        if checked {
            // Ergun's U_mf at the bed's own ε: where its gradient, a U + b U² (its
            // coefficients read from the gradient at 1 and 2 m/s), carries the weight.
            let target = (1.0 - curve.eps) * (RHO_P - AIR.density) * 9.81;
            let ergun = |u| ergun_gradient(u, curve.eps, D, AIR.density, AIR.viscosity);
            let b = 0.5 * (ergun(2.0) - 2.0 * ergun(1.0));
            let umf_ergun = speed_at(ergun(1.0) - b, b, target);
            out.metrics.push(Metric::info(
                format!("beads in the bed, packing ε = {:.3}", curve.eps),
                curve.beads as f64,
                "1",
                "poured and settled in the column",
            ));
            out.metrics.push(windowed(
                mode,
                Metric::new(
                    Kind::Reference,
                    "U_mf read from the curve against Wen–Yu (1.26 m/s)",
                    umf / UMF_WEN_YU - 1.0,
                    "1",
                    "Wen & Yu is Ergun at ε_mf ≈ 0.41; poured random beds span ε_mf 0.38–0.44, which moves Ergun's U_mf over 1.12–1.44 m/s (−11..+15 %, validation/umf_ergun_glass_2p5mm_air.csv)",
                ),
                0.15,
            ));
            out.metrics.push(Metric::info(
                format!("U_mf against Ergun at the packing's ε ({umf_ergun:.3} m/s)"),
                umf / umf_ergun - 1.0,
                "1",
                "the fixed branch of the run against Ergun (1952) at the bed's own ε",
            ));
            // The fluid's force on the beads equals Δp·A here too: the part of the weight
            // the plateau misses rests on the floor, the bed's bottom layer, whose beads
            // see the looser packing against a flat wall.
            out.metrics.push(windowed(
                mode,
                Metric::new(
                    Kind::Conservation,
                    "fluidised Δp (U ≥ 1.3 U_mf) against the weight per area",
                    level / curve.weight - 1.0,
                    "1",
                    "momentum balance of a bed carried by the gas alone (frictionless, free-slip walls); 3 % is the momentum change of rising bubbles over the averaging window",
                ),
                0.03,
            ));
            // Newton's third law across the formulation: on the fixed branch the beads
            // are at rest, so the fluid's force on them is the pressure drop's, less the
            // gas's own acceleration over the ramp, ρ_f L (dU/dt)/ε < 0.6 Pa, under 1 %
            // of Δp above 0.5 m/s.
            let worst = curve
                .points
                .iter()
                .zip(&curve.carried)
                .filter(|(p, _)| p.0 >= 0.5 && p.1 < 0.8 * level)
                .map(|(p, c)| (c.1 * curve.gross / (p.1 * curve.area) - 1.0).abs())
                .fold(0.0, f64::max);
            out.metrics.push(
                Metric::new(
                    Kind::Conservation,
                    "fixed bed, U ≥ 0.5 m/s: fluid force on the beads against Δp·A, worst bin",
                    worst,
                    "1",
                    "momentum conservation between gas and beads; the gas's acceleration over the ramp is under 1 % of Δp",
                )
                .reference(0.0)
                .upper(0.01),
            );
            out.metrics.push(Metric::info(
                "standard error of the plateau's mean over its bins",
                stderr / curve.weight,
                "1",
                "the slugging bed's fluctuation, averaged",
            ));
            let h = curve.bed_height;
            series.push(Series {
                label: format!("Ergun (1952), ε = {:.3}", curve.eps),
                points: (1..=40)
                    .map(|i| 0.05 * i as f64)
                    .map(|u| {
                        let dp = ergun_gradient(u, curve.eps, D, AIR.density, AIR.viscosity);
                        (u, (dp * h / curve.weight).min(1.0))
                    })
                    .collect(),
                line: true,
            });
            weight_line = vec![(0.0, 1.0), (TOP_SPEED, 1.0)];
        } else {
            out.metrics.push(Metric::info(
                format!("{label}: U_mf against Wen–Yu"),
                umf / UMF_WEN_YU - 1.0,
                "1",
                "the paper's law: more drag than Ergun's in a packed bed, so an earlier U_mf",
            ));
            out.metrics.push(Metric::info(
                format!("{label}: fluidised Δp against the weight per area"),
                level / curve.weight - 1.0,
                "1",
                "the momentum balance holds for any drag law",
            ));
        }
        let high: Vec<f64> = curve
            .carried
            .iter()
            .filter(|p| p.0 >= 1.3 * UMF_WEN_YU)
            .map(|p| p.1)
            .collect();
        out.metrics.push(Metric::info(
            format!("{label}: fluid force on the fluidised beads over their weight"),
            high.iter().sum::<f64>() / high.len().max(1) as f64 - 1.0,
            "1",
            "what the walls and the floor do not carry",
        ));
        series.push(Series {
            label: format!("{label}: fluid force on the beads / their weight"),
            points: curve.carried.clone(),
            line: false,
        });
        series.push(Series {
            label: label.to_string(),
            points: curve
                .points
                .iter()
                .map(|&(u, dp)| (u, dp / curve.weight))
                .collect(),
            line: false,
        });
    }
    series.push(Series {
        label: "bed weight per area".into(),
        points: weight_line,
        line: true,
    });
    out.charts.push(Chart {
        name: "pressure-drop".into(),
        title: "pressure drop of a bed of 2.5 mm glass beads in air, inlet ramped 0 → 2 m/s".into(),
        x_label: "superficial speed U [m/s]".into(),
        y_label: "Δp / (W/A)".into(),
        log: false,
        series,
    });
    Ok(out)
}

//! Hindered settling of a homogeneous suspension of glass beads in water, two-way: the
//! settling speed against Richardson & Zaki (1954) with the exponent of Garside &
//! Al-Dibouni (1977).
//!
//! A closed box of free-slip fluid walls and frictionless DEM walls is a mirror-periodic
//! suspension (a free-slip wall and a specular wall are both mirror planes), and in a
//! closed box the net volume flux through every horizontal plane is zero: the frame of
//! Richardson–Zaki's u = u_t ε^n, u the particles' settling speed in the zero-flux frame.

use crate::coupling::{bead_world, e, params, terminal_table, uniform};
use crate::{Case, Chart, Kind, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::{
    Beetstra, DiFelice, DragInput, DragLaw, DuPlessisMasliyah, DuPlessisMasliyahWenYu,
    GidaspowErgunWenYu, SchillerNaumann, WenYu, terminal_velocity,
};
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{Coupler, CouplingParams, FluidView, UnresolvedCoupler, step_flow};
use sluice_dem::{Material, ParticleSpec, Vec3, Wall};
use sluice_mesh::{Boundaries, Grid, PatchKind};
use sluice_vof::{FlowModel, FlowParams, Fluid};
use std::f64::consts::PI;

/// The hindered-settling case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "coupling/hindered-settling",
        description: "a homogeneous suspension of 1 mm glass beads (solid fraction 0.05-0.4) settling in water in a closed box, two-way: settling speed against Richardson–Zaki with Garside & Al-Dibouni's n, Di Felice and Beetstra drag",
        quick: true,
        run: hindered_settling,
    }]
}

/// The bead and the liquid: a row of `validation/single_particle_terminal_velocity_and_umf.csv`.
struct Bead {
    d: f64,
    rho_p: f64,
    fluid: Fluid,
    /// Schiller–Naumann terminal speed (m/s).
    u_t: f64,
    /// Its Reynolds number ρ u_t d/μ.
    re_t: f64,
}

impl Bead {
    fn from_table(case: &str) -> Result<Bead, String> {
        let table = terminal_table()?;
        let row = table.row(case)?;
        let num = |i: usize| table.number(row, i);
        Ok(Bead {
            d: num(1)?,
            rho_p: num(2)?,
            fluid: Fluid {
                density: num(3)?,
                viscosity: num(4)?,
            },
            u_t: num(6)?,
            re_t: num(7)?,
        })
    }

    fn volume(&self) -> f64 {
        PI / 6.0 * self.d.powi(3)
    }

    fn drag_input(&self, void_fraction: f64) -> DragInput {
        DragInput {
            void_fraction,
            density: self.fluid.density,
            viscosity: self.fluid.viscosity,
            diameter: self.d,
            slip: 0.0,
        }
    }

    /// The settling speed of a homogeneous suspension at void fraction `eps` by `law`, in
    /// the zero-volume-flux frame. With ∇p carrying the mixture's weight (formulation A),
    /// a bead's drag balances ε V_p (ρ_p − ρ) g, so the slip u_s solves
    /// c(ε, u_s) u_s = ε V_p (ρ_p − ρ) g; zero net flux, ε u_f + (1 − ε) v_p = 0, makes
    /// the beads' speed ε u_s.
    fn homogeneous_speed(&self, law: &dyn DragLaw, eps: f64) -> f64 {
        eps * terminal_velocity(law, self.rho_p, G * eps, self.drag_input(eps))
    }

    /// The relaxation time (m + m_a)/c of a lone bead at its terminal speed (s).
    fn relaxation_time(&self) -> f64 {
        let c = SchillerNaumann.coefficient(&DragInput {
            slip: self.u_t,
            ..self.drag_input(1.0)
        });
        (self.rho_p + 0.5 * self.fluid.density) * self.volume() / c
    }
}

/// Gravity (m/s²), that of the terminal-velocity table.
const G: f64 = 9.81;

/// Garside & Al-Dibouni (1977): the Richardson–Zaki exponent n at the terminal Reynolds
/// number, from (5.1 − n)/(n − 2.7) = 0.1 Re_t^0.9.
fn rz_exponent(re_t: f64) -> f64 {
    let a = 0.1 * re_t.powf(0.9);
    (5.1 + 2.7 * a) / (1.0 + a)
}

/// A random suspension at solid fraction `phi` in a box of `cells` cubic cells of side
/// h = m a, a = d (π/(6φ))^⅓ the spacing of a simple-cubic lattice at φ and m the
/// half-integer that brings h nearest 2.5 d within [2 d, 3 d], so that the box holds a
/// whole number of lattice sites at exactly φ. The beads start on the lattice, each
/// moved by a seeded jitter of up to (a − d)/2 per axis (inside its own cube of side a,
/// so none overlap), and are then shuffled ([`shuffle`]): a lattice left in place
/// crosses the cell faces in step, every bead at once, and with exact overlap the
/// gathered forces, which depend on a bead's place in its cell, then beat at the period
/// a/v (±20 % of the zone's mean speed at φ = 0.3, where the jitter is a tenth of a).
struct Suspension {
    h: f64,
    cells: [usize; 3],
    centres: Vec<Vec3>,
}

impl Suspension {
    fn new(bead: &Bead, phi: f64, cells: [usize; 3], seed: u64) -> Result<Suspension, String> {
        let d = bead.d;
        let a = d * (PI / (6.0 * phi)).cbrt();
        let m = (2..=8)
            .map(|k| 0.5 * k as f64)
            .filter(|m| (2.0 * d..=3.0 * d).contains(&(m * a)))
            .min_by(|x, y| (x * a - 2.5 * d).abs().total_cmp(&(y * a - 2.5 * d).abs()))
            .ok_or_else(|| {
                format!("solid fraction {phi}: no lattice spacing fits cells of 2-3 d")
            })?;
        let sites = cells.map(|n| n as f64 * m);
        if sites.iter().any(|s| s.fract() != 0.0) {
            return Err(format!(
                "cells {cells:?} hold {m} lattice sites each: need a whole number along each axis"
            ));
        }
        let n = sites.map(|s| s as usize);
        let jitter = 0.5 * (a - d);
        let mut state = seed;
        let mut centres = Vec::with_capacity(n[0] * n[1] * n[2]);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let mut c = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * a;
                    for x in 0..3 {
                        c[x] += jitter * (2.0 * uniform(&mut state) - 1.0);
                    }
                    centres.push(c);
                }
            }
        }
        let h = m * a;
        let top = Vec3::new(cells[0] as f64, cells[1] as f64, cells[2] as f64) * h;
        Ok(Suspension {
            h,
            cells,
            centres: shuffle(bead, &centres, top, &mut state)?,
        })
    }

    fn extent(&self) -> Vec3 {
        Vec3::new(
            self.cells[0] as f64,
            self.cells[1] as f64,
            self.cells[2] as f64,
        ) * self.h
    }
}

/// The frictionless glass of the beads and walls, restitution `restitution`, softened to
/// E = 1e7 Pa. Softening leaves the settling speed alone: it is set by drag against the
/// buoyant weight, and contacts in the suspension are rare, brief impacts at the slip
/// speeds (≤ 0.15 m/s): a Hertz contact lasts 1.6e-4 s, two hundredths of a bead's
/// relaxation time (0.03 s), and overlaps 0.6 % of d; the sediment at the bottom, 2 cm
/// deep, presses its lowest beads 0.14 % of d. It lets the DEM step at 4e-6 s instead of
/// 1e-7 s at the E = 6e10 Pa of glass.
fn bead_material(bead: &Bead, restitution: f64) -> Material {
    Material {
        youngs_modulus: 1e7,
        density: bead.rho_p,
        restitution,
        sliding_friction: 0.0,
        ..Material::glass()
    }
}

/// A world of `material` in the box [0, `top`] of walls of the same material, under
/// `gravity` (m/s² along z), holding `centres` at rest.
fn boxed_world(
    bead: &Bead,
    material: Material,
    gravity: f64,
    top: Vec3,
    centres: &[Vec3],
) -> Result<sluice_dem::World, String> {
    let mut world = bead_world(material, Vec3::new(0.0, 0.0, gravity))?;
    for wall in Wall::box_inside(Vec3::zeros(), top, 0).map_err(e)? {
        world.add_wall(wall).map_err(e)?;
    }
    for c in centres {
        world
            .add_particle(ParticleSpec::at_rest(*c, 0.5 * bead.d, 0))
            .map_err(e)?;
    }
    Ok(world)
}

/// Shuffles `centres` into a random arrangement: a dry, gravity-free, elastic (e = 1)
/// gas of the beads in the box [0, `top`], started at 0.1 m/s rms in random directions,
/// run for 0.05 s (5 mm of flight, twice the lattice spacing at φ = 0.05; at φ = 0.4 some
/// 50 collisions a bead at Enskog's rate 24 φ g₀ √(T/π)/d). The peak overlap of an
/// impact at 0.1 m/s is 0.5 % of d at E = 1e7 Pa, released harmlessly at the start.
fn shuffle(bead: &Bead, centres: &[Vec3], top: Vec3, state: &mut u64) -> Result<Vec<Vec3>, String> {
    use sluice_dem::SubCycling;
    let mut gas = boxed_world(bead, bead_material(bead, 1.0), 0.0, top, centres)?;
    // Components uniform in ±√3 · 0.1 m/s: rms speed 0.1 m/s.
    let scale = 3f64.sqrt() * 0.1;
    for v in gas.particles_mut().velocities_mut() {
        *v = Vec3::new(
            2.0 * uniform(state) - 1.0,
            2.0 * uniform(state) - 1.0,
            2.0 * uniform(state) - 1.0,
        ) * scale;
    }
    let dt = gas.step_limits().stable;
    gas.set_time_step(dt, SubCycling::Refuse).map_err(e)?;
    for _ in 0..(0.05 / dt).ceil() as usize {
        gas.step().map_err(e)?;
    }
    Ok(gas.particles().positions().to_vec())
}

/// What one settling run measured.
struct Run {
    /// Mean settling speed (−v_z) of the beads in the measuring zone over the window (m/s).
    speed: f64,
    /// The zone's solid fraction over the window against the initial one.
    zone_fraction: f64,
    /// The zone's mean speed in the last third of the window against the first third.
    drift: f64,
    /// (t, zone speed / u_t) every few steps, for the chart.
    series: Vec<(f64, f64)>,
}

/// Settles the suspension `s` of `bead` under `law`, two-way, with the void fraction of
/// `kernel`, from rest to the window's end, and measures the beads between heights
/// `zone` over times `window`.
fn settle(
    law: Box<dyn DragLaw>,
    kernel: VoidFractionMethod,
    bead: &Bead,
    s: &Suspension,
    zone: (f64, f64),
    window: (f64, f64),
) -> Result<Run, String> {
    let top = s.extent();
    let g = Grid::from_extent([0.0; 3], [top.x, top.y, top.z], s.cells).map_err(e)?;
    let sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
    let b = Boundaries::new(&g, sides, Vec::new()).map_err(e)?;
    let fp = FlowParams {
        gravity: [0.0, 0.0, -G],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, bead.fluid, fp).map_err(e)?;
    // Softened glass (E = 1e7 Pa), frictionless so that its walls reflect like the
    // fluid's free-slip mirrors; e = 0.5, about the rebound of a wet collision at the
    // beads' Stokes number ρ_p v d/(9μ) ≈ 30 (Joseph et al. 2001, J. Fluid Mech. 433).
    let mut beads = boxed_world(bead, bead_material(bead, 0.5), -G, top, &s.centres)?;
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(
        CouplingParams {
            void_fraction: kernel,
            ..params(law)
        },
        view,
    )
    .map_err(e)?;
    // The fluid step: a twentieth of a lone bead's relaxation time, within the fluid's
    // limits and the coupling's drag relaxation time ρε/K.
    let dt_max = bead.relaxation_time() / 20.0;
    let zone_volume = top.x * top.y * (zone.1 - zone.0);
    let (mut t, mut step) = (0.0, 0usize);
    let mut samples: Vec<(f64, f64, f64)> = Vec::new();
    let mut series = Vec::new();
    while t < window.1 {
        let dt = dt_max
            .min(flow.max_dt().min())
            .min(coupler.max_dt().dt)
            .min(window.1 - t + 1e-12);
        step_flow(&mut coupler, &mut flow, &mut beads, dt).map_err(e)?;
        t += dt;
        step += 1;
        let p = beads.particles();
        let (mut count, mut sum) = (0usize, 0.0);
        for (x, v) in p.positions().iter().zip(p.velocities()) {
            if (zone.0..zone.1).contains(&x.z) {
                count += 1;
                sum -= v.z;
            }
        }
        if count == 0 {
            return Err(format!(
                "no bead left in the measuring zone at t = {t:.3} s"
            ));
        }
        let speed = sum / count as f64;
        if t >= window.0 {
            samples.push((t, speed, count as f64 * bead.volume() / zone_volume));
        }
        if step % 5 == 0 {
            series.push((t, speed / bead.u_t));
        }
    }
    if samples.len() < 6 {
        return Err(format!(
            "only {} samples in the window {window:?} s",
            samples.len()
        ));
    }
    let mean = |part: &[(f64, f64, f64)], f: fn(&(f64, f64, f64)) -> f64| {
        part.iter().map(f).sum::<f64>() / part.len() as f64
    };
    let third = samples.len() / 3;
    let phi = s.centres.len() as f64 * bead.volume() / (top.x * top.y * top.z);
    Ok(Run {
        speed: mean(&samples, |s| s.1),
        zone_fraction: mean(&samples, |s| s.2) / phi,
        drift: mean(&samples[samples.len() - third..], |s| s.1) / mean(&samples[..third], |s| s.1)
            - 1.0,
        series,
    })
}

/// The laws simulated and gated, and those only reported by their homogeneous speed.
fn gated_laws() -> [Box<dyn DragLaw>; 2] {
    [Box::new(DiFelice), Box::new(Beetstra)]
}

fn other_laws() -> [Box<dyn DragLaw>; 5] {
    [
        Box::new(SchillerNaumann),
        Box::new(WenYu),
        Box::new(GidaspowErgunWenYu),
        Box::new(DuPlessisMasliyah),
        Box::new(DuPlessisMasliyahWenYu),
    ]
}

const RZ_SOURCE: &str = "Richardson & Zaki (1954) u = u_t ε^n, n of Garside & Al-Dibouni (1977) at Re_t; u_t Schiller–Naumann (validation/single_particle_terminal_velocity_and_umf.csv, glass_1.0mm_water)";

fn hindered_settling(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    // 1 mm glass in water: Re_t = 146, inside every law's range, and the smallest bead
    // of the table, so the cells of 2-3 d hold the most beads for a given box.
    let bead = Bead::from_table("glass_1.0mm_water")?;
    let n = rz_exponent(bead.re_t);
    let (fractions, cells): (&[f64], [usize; 3]) = match mode {
        Mode::Quick => (&[0.1, 0.3], [4, 4, 20]),
        Mode::Full => (&[0.05, 0.1, 0.2, 0.3, 0.4], [6, 6, 24]),
    };
    let tau = bead.relaxation_time();
    out.metrics.push(Metric::info(
        "Richardson–Zaki exponent n",
        n,
        "1",
        "Garside & Al-Dibouni (1977) at Re_t = 145.5",
    ));
    out.metrics.push(Metric::info(
        "lone bead's relaxation time",
        tau,
        "s",
        "(m + m_a)/c at the Schiller–Naumann terminal speed",
    ));
    // The transient from rest: 4 relaxation times leave e⁻⁴ = 2 % of the initial
    // deficit for a linear drag (less for the drag laws, whose force grows faster than
    // the slip); then 3 relaxation times of plateau.
    let window = (4.0 * tau, 7.0 * tau);
    // The drag laws are closures of the mean force at the mean ε of many beads; the
    // smoothed kernel of bandwidth 3 d averages ε over about 30 beads at
    // φ = 0.1 (π^{3/2} b³ φ/V_p), where exact overlap on cells of 2-3 d holds 1-16
    // beads a cell (φ = 0.05-0.4), whose fluctuations the two-way flow resolves and
    // amplifies: clusters fall faster.
    let smoothed = VoidFractionMethod::Smoothed {
        bandwidth: 3.0 * bead.d,
    };
    let names = gated_laws().map(|l| l.name());
    let mut speeds: Vec<Vec<(f64, f64)>> = vec![Vec::new(); names.len()];
    let mut history = Vec::new();
    for (k, &phi) in fractions.iter().enumerate() {
        let eps = 1.0 - phi;
        let s = Suspension::new(&bead, phi, cells, 11 + k as u64)?;
        let height = s.extent().z;
        let rz = bead.u_t * eps.powf(n);
        // The zone: above the sediment, which rises at v φ/(φ_s − φ) (Kynch 1952,
        // φ_s ≈ 0.6 a loose random packing), and below the clear-liquid front, which
        // falls at v, both at the Richardson–Zaki speed at the window's end, with two
        // cells of margin for the fronts' width.
        let sediment = rz * window.1 * phi / (0.6 - phi);
        let zone = (sediment + 2.0 * s.h, height - rz * window.1 - 2.0 * s.h);
        if zone.1 - zone.0 < 2.0 * s.h {
            return Err(format!(
                "φ = {phi}: a column of {height} m leaves no measuring zone by t = {} s",
                window.1
            ));
        }
        for (li, law) in gated_laws().into_iter().enumerate() {
            let name = law.name();
            let own = terminal_velocity(law.as_ref(), bead.rho_p, G, bead.drag_input(1.0));
            let homogeneous = bead.homogeneous_speed(law.as_ref(), eps);
            let run = settle(law, smoothed, &bead, &s, zone, window)?;
            let label = format!("φ = {phi}, {name}");
            // 10 %: Richardson–Zaki with a fitted n is a correlation of batch-settling
            // and fluidisation data, which scatter about it by up to that much (Garside &
            // Al-Dibouni 1977; Di Felice 1994). It is a hindrance law, u = u_t ε^n, with
            // u_t the lone bead's speed: Di Felice's law carries Schiller–Naumann's lone
            // bead and is checked on the absolute speed. Beetstra's lone-bead limit is an
            // extrapolation of its fit, 11 % under Schiller–Naumann (Re_t = 146), so it
            // is checked on its hindrance, the speed over its own lone-bead speed, and
            // its absolute speed (13–15 % under, reproduced by the runs to 0.6 %) is
            // reported.
            let absolute = Metric::new(
                Kind::Reference,
                format!("{label}: settling speed against Richardson–Zaki"),
                run.speed / rz - 1.0,
                "1",
                RZ_SOURCE,
            );
            let hindrance = Metric::new(
                Kind::Reference,
                format!("{label}: speed over the law's own u_t against ε^n"),
                run.speed / own / eps.powf(n) - 1.0,
                "1",
                format!(
                    "the law's lone-bead speed {own:.4} m/s (Schiller–Naumann {:.4}): its hindrance alone",
                    bead.u_t
                ),
            );
            let gate = |m: Metric| m.reference(0.0).lower(-0.10).upper(0.10);
            if name == "Beetstra" {
                out.metrics.push(absolute);
                out.metrics.push(gate(hindrance));
            } else {
                out.metrics.push(gate(absolute));
                out.metrics.push(hindrance);
            }
            out.metrics.push(Metric::info(
                format!("{label}: settling speed"),
                run.speed,
                "m/s",
                format!(
                    "Richardson–Zaki {rz:.4} m/s; {} beads, cells {:.2} d",
                    s.centres.len(),
                    s.h / bead.d
                ),
            ));
            out.metrics.push(
                Metric::new(
                    Kind::Reference,
                    format!("{label}: against the law's homogeneous speed"),
                    run.speed / homogeneous - 1.0,
                    "1",
                    format!(
                        "its force balance c(ε, u_s) u_s = ε V_p (ρ_p − ρ) g: {homogeneous:.4} m/s"
                    ),
                )
                .reference(0.0)
                // 3 %: the model's exact limit for a uniform ε, less the second-order bias
                // of the kernel-scale ε fluctuations (½ (d² ln v/dε²) σ_ε² ≈ 0.1 % for
                // σ_ε ≈ 0.015) and the sampling error of the zone's mean (≈ 0.6 %: a
                // few hundred beads over three relaxation times), with a margin of 3.
                .lower(-0.03)
                .upper(0.03),
            );
            out.metrics.push(Metric::info(
                format!("{label}: zone solid fraction over the initial"),
                run.zone_fraction,
                "1",
                format!(
                    "1 while no front reaches the zone z ∈ [{:.1}, {:.1}] mm",
                    zone.0 * 1e3,
                    zone.1 * 1e3
                ),
            ));
            out.metrics.push(Metric::info(
                format!("{label}: speed drift over the window"),
                run.drift,
                "1",
                format!(
                    "last third against the first of t ∈ [{:.3}, {:.3}] s",
                    window.0, window.1
                ),
            ));
            speeds[li].push((eps, run.speed / bead.u_t));
            history.push(Series {
                label,
                points: run.series,
                line: true,
            });
        }
        if mode == Mode::Full && [0.1, 0.3].contains(&phi) {
            // The program's default kernel, exact overlap on the same cells, reported.
            let law = Box::new(DiFelice);
            let homogeneous = bead.homogeneous_speed(&DiFelice, eps);
            let kernel = VoidFractionMethod::ExactOverlap;
            let run = settle(law, kernel, &bead, &s, zone, window)?;
            let label = format!("φ = {phi}, DiFelice, exact overlap");
            out.metrics.push(Metric::info(
                format!("{label}: settling speed against Richardson–Zaki"),
                run.speed / rz - 1.0,
                "1",
                RZ_SOURCE,
            ));
            out.metrics.push(Metric::info(
                format!("{label}: against the law's homogeneous speed"),
                run.speed / homogeneous - 1.0,
                "1",
                "cell-scale ε fluctuations resolved: clusters settle faster",
            ));
            out.metrics.push(Metric::info(
                format!("{label}: speed drift over the window"),
                run.drift,
                "1",
                "last third against the first",
            ));
        }
    }
    // Every law's homogeneous speed against Richardson–Zaki, reported.
    let mut lines = Vec::new();
    for law in gated_laws().into_iter().chain(other_laws()) {
        let name = law.name();
        for &phi in fractions {
            let eps = 1.0 - phi;
            out.metrics.push(Metric::info(
                format!("φ = {phi}, {name}: homogeneous speed against Richardson–Zaki"),
                bead.homogeneous_speed(law.as_ref(), eps) / (bead.u_t * eps.powf(n)) - 1.0,
                "1",
                "the law's force balance in a uniform suspension, no simulation",
            ));
        }
        if matches!(name, "DiFelice" | "Beetstra") {
            let points = (0..=30)
                .map(|i| {
                    let eps = 0.55 + 0.45 * i as f64 / 30.0;
                    (eps, bead.homogeneous_speed(law.as_ref(), eps) / bead.u_t)
                })
                .collect();
            lines.push(Series {
                label: format!("{name}, homogeneous"),
                points,
                line: true,
            });
        }
    }
    let mut series: Vec<Series> = names
        .into_iter()
        .zip(speeds)
        .map(|(label, points)| Series {
            label: format!("{label}, simulated"),
            points,
            line: false,
        })
        .collect();
    series.extend(lines);
    series.push(Series {
        label: format!("Richardson–Zaki, n = {n:.2}"),
        points: (0..=30)
            .map(|i| {
                let eps = 0.55 + 0.45 * i as f64 / 30.0;
                (eps, eps.powf(n))
            })
            .collect(),
        line: true,
    });
    out.charts.push(Chart {
        name: "settling-speed".into(),
        title: "hindered settling of 1 mm glass beads in water".into(),
        x_label: "void fraction ε".into(),
        y_label: "settling speed / u_t".into(),
        log: false,
        series,
    });
    out.charts.push(Chart {
        name: "transient".into(),
        title: "mean speed of the beads in the measuring zone".into(),
        x_label: "t [s]".into(),
        y_label: "−v_z / u_t".into(),
        log: false,
        series: history,
    });
    Ok(out)
}

//! `cases/collision-in-water`: the paper's case 3 (Li & Li 2017, after Zhang, Fan, Zhu,
//! Pfeffer & Qi 1999, Powder Technol. 106:98): two 2 mm glass beads in a 0.1 m box of
//! water filled to 0.085 m under air, in the mid-plane y = 0.05 m. Bead A rests on the
//! floor at (x, z) = (5, 1) mm; bead B is released at rest at (4, 9) mm and falls onto A
//! off-centre, the line of centres 30° from the vertical at contact (horizontal offset
//! 1 mm over a centre distance of 2 mm). Fully coupled two-way (drag, −V_p∇p, added
//! mass), the gas–liquid interface transported by the algebraic scheme.
//!
//! The free surface stays flat 76 mm above the beads, so surface tension (which the
//! scene sets, σ = 0.0728 N/m) is left out: a flat interface carries no capillary force.
//!
//! No digitised trajectories of Zhang et al.'s experiment are public, so the figures are
//! checked against what is known exactly or by correlation:
//! - B's speed just before contact against the single-bead equation of motion with the
//!   same drag law and added mass, integrated over the same fall,
//!   (m + C_a ρ V) dv/dt = V (ρ_p − ρ) g − c(ε, v) v, at ε = 1 (checked, the window
//!   spanning the law at the ε of a cell holding both beads), and against the terminal
//!   velocities of Schiller–Naumann and of the law itself at ε → 1 (information: a
//!   6 mm fall is too short to reach them);
//! - the effective restitution, the pair's normal relative speed after over before the
//!   contact, against e_dry exp(−35/St) of Legendre, Zenit, Daniel & Guiraud (2006,
//!   Chem. Eng. Sci. 61:3543) at the pair's impact Stokes number St = m* U/(6π μ R*²)
//!   (Yang & Hunt 2006, Phys. Fluids 18:121506), with the DEM's wet-collision model on
//!   and off: information, since A is backed by the floor and the two-body correlation
//!   does not describe that three-body collision; checked instead against the same
//!   collision in the DEM alone from the coupled state before the contact (the
//!   pure-particle limit: the fluid's share of the collision is small);
//! - the particle count (exact) and the liquid volume Σ εγV (to 10⁻⁶).
//!
//! Quick mode softens the glass to E = 10⁸ Pa (the paper's is 6·10¹⁰ Pa): a Hertz
//! contact's duration goes as E^(−2/5), 13 times longer (about 0.13 ms instead of 10 µs
//! at the impact speed here), still 400 times shorter than the bead's drag relaxation
//! time (≈ 0.05 s), so drag and gravity change the speeds by < 0.1 % during the contact;
//! the restitution of the Hertz–Tsuji dashpot depends on its damping coefficient alone,
//! not on the stiffness (Tsuji et al. 1992), and a Hertz collision of three bodies is
//! self-similar in time as E changes, the floor's contact and B's keeping their ratio of
//! durations, so the rebound figures keep their values. The full mode runs both (the
//! effective restitution 0.696 at 6e10 Pa and 0.698 at 1e8 Pa, the apex 12 µm lower
//! softened) and the paper's grid against cells of 2.5 mm.

use crate::cases::coupling::{bead_world, e, params};
use crate::registry::{Case, Chart, Metric, Mode, Outcome, Series};
use sluice_coupling::drag::{
    Beetstra, DiFelice, DragInput, DragLaw, DuPlessisMasliyah, GidaspowErgunWenYu, SchillerNaumann,
    terminal_velocity,
};
use sluice_coupling::{Coupler, CouplingParams, FluidView, UnresolvedCoupler, step_two_phase};
use sluice_dem::{Material, ParticleSpec, Vec3, Wall, WetCollisions};
use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side};
use sluice_vof::{AlgebraicParams, FlowParams, Fluid, Mixture, TwoPhaseModel};
use std::f64::consts::PI;

/// The collision case.
pub fn cases() -> Vec<Case> {
    vec![Case {
        name: "cases/collision-in-water",
        description: "Li & Li (2017) case 3 (Zhang et al. 1999): a 2 mm glass bead falling onto another resting on the floor in water, two-way: speed at contact against the single-bead equation of motion, rebound against Legendre et al. (2006), five drag laws",
        quick: true,
        run: collision,
    }]
}

/// Box side (m), water depth (m), bead diameter (m), the beads' plane y (m).
const BOX: f64 = 0.1;
const WATER: f64 = 0.085;
const D: f64 = 2e-3;
const PLANE: f64 = 0.05;
/// Bead A's and bead B's initial centres (x, z) (m): Li & Li (2017), case 3.
const A0: [f64; 2] = [5e-3, 1e-3];
const B0: [f64; 2] = [4e-3, 9e-3];
/// Gravity (m/s²), Table 1 of the paper.
const G: f64 = 9.81;
/// Water and air (kg/m³, Pa s).
const WATER_FLUID: Fluid = Fluid {
    density: 998.2,
    viscosity: 1e-3,
};
const AIR: Fluid = Fluid {
    density: 1.2,
    viscosity: 1.85e-5,
};
/// The added-mass coefficient of a sphere (the coupling's default, eq. (15)).
const ADDED_MASS: f64 = 0.5;

/// The fluid step (s) while the beads' surfaces are more than half a diameter apart
/// (the scene's `max_dt`), and within it: near the contact the step is short so that the
/// speeds read before and after it are within 2·10⁻⁵ s of it, over which the buoyant
/// weight changes the speed by 10⁻⁴ m/s (0.07 % of the impact speed).
const DT_FAR: f64 = 1e-4;
const DT_NEAR: f64 = 2e-5;

/// β of Legendre et al.'s (2006) e/e_dry = exp(−β/St), fitted to the sphere–wall data
/// of Joseph et al. (2001) and Gondret et al. (2002); every St here is far above the
/// critical St_c ≈ 10 below which there is no rebound.
const LEGENDRE_BETA: f64 = 35.0;

/// Young's modulus of the glass (Pa): the paper's, and the softened glass of quick mode.
const E_PAPER: f64 = 6e10;
const E_SOFT: f64 = 1e8;

/// One run's set-up.
struct Setup {
    /// The run's name in the metrics.
    label: String,
    /// The index of the drag law in [`LAWS`].
    law: usize,
    /// The wet-collision model on.
    wet: bool,
    /// Cell size (m).
    cell: f64,
    /// The glass's Young's modulus (Pa).
    youngs: f64,
    /// End time (s).
    end: f64,
}

/// The centres and velocities of both beads at one time.
#[derive(Clone, Copy)]
struct Sample {
    t: f64,
    a: Vec3,
    b: Vec3,
    va: Vec3,
    vb: Vec3,
}

impl Sample {
    /// Beads A and B of `world`, of ids `ids`, at time `t` (the DEM re-sorts its storage
    /// as particles move, so they are found by id).
    fn of(t: f64, world: &sluice_dem::World, ids: [u64; 2]) -> Result<Sample, String> {
        let p = world.particles();
        let [a, b] = ids.map(|id| p.index_of(id));
        let (Some(a), Some(b)) = (a, b) else {
            return Err(format!("t = {t} s: a bead left the DEM world"));
        };
        Ok(Sample {
            t,
            a: p.positions()[a],
            b: p.positions()[b],
            va: p.velocities()[a],
            vb: p.velocities()[b],
        })
    }
    /// The unit normal from A to B.
    fn normal(&self) -> Vec3 {
        (self.b - self.a).normalize()
    }
    /// The surface gap |b − a| − d (m); negative in contact.
    fn gap(&self) -> f64 {
        (self.b - self.a).norm() - D
    }
    /// The normal relative speed (v_B − v_A)·n (m/s): negative approaching.
    fn normal_speed(&self) -> f64 {
        (self.vb - self.va).dot(&self.normal())
    }
}

/// Whether sample `k` of a run is at or past the first contact of B on A: from the
/// second sample on (B starts at rest), its gap is closed or its normal speed no longer
/// approaches (a contact shorter than a fluid step leaves the beads apart but
/// separating).
fn touched(k: usize, s: &Sample) -> bool {
    k >= 2 && (s.gap() <= 0.0 || s.normal_speed() >= 0.0)
}

/// What one run measured.
struct Run {
    samples: Vec<Sample>,
    /// The ids of A and B.
    ids: [u64; 2],
    /// The DEM world at the last sample before the contact, with the fluid terms the
    /// coupler left in it, for [`replay`].
    before_contact: Option<sluice_dem::World>,
    liquid_drift: f64,
    count_change: usize,
}

/// The tank of the paper: no-slip walls, open at the top (pressure outlet at 0 Pa whose
/// backflow is air), water below 0.085 m, cells of `cell`.
fn tank(cell: f64) -> Result<TwoPhaseModel, String> {
    let n = (BOX / cell).round() as usize;
    let g = Grid::from_extent([0.0; 3], [BOX; 3], [n; 3]).map_err(e)?;
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(&g, sides, Vec::new()).map_err(e)?;
    let fp = FlowParams {
        gravity: [0.0, 0.0, -G],
        ..FlowParams::default()
    };
    // 0.085 m is a cell face on the 5 and 2.5 mm grids: γ is exactly 0 or 1.
    let gamma = CellField::from_fn(&g, |x| if x.z < WATER { 1.0 } else { 0.0 });
    let mixture = Mixture {
        liquid: WATER_FLUID,
        gas: AIR,
    };
    TwoPhaseModel::algebraic(&g, b, mixture, fp, AlgebraicParams::default(), &gamma).map_err(e)
}

/// Runs one set-up: every fluid step's sample of both beads.
fn run(set: &Setup) -> Result<Run, String> {
    let mut vof = tank(set.cell)?;
    let glass = Material {
        youngs_modulus: set.youngs,
        ..Material::glass()
    };
    let mut beads = bead_world(glass, Vec3::new(0.0, 0.0, -G))?;
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::repeat(BOX), 0).map_err(e)? {
        beads.add_wall(wall).map_err(e)?;
    }
    let mut ids = [0; 2];
    for (id, [x, z]) in ids.iter_mut().zip([A0, B0]) {
        *id = beads
            .add_particle(ParticleSpec::at_rest(Vec3::new(x, PLANE, z), 0.5 * D, 0))
            .map_err(e)?;
    }
    let count = beads.particles().len();
    let view = FluidView {
        flow: vof.flow(),
        liquid_fraction: Some(vof.liquid_fraction()),
    };
    let cp = CouplingParams {
        wet_collisions: set.wet.then(WetCollisions::legendre_2006),
        ..params(law_box(set.law))
    };
    let mut coupler = UnresolvedCoupler::new(cp, view).map_err(e)?;
    // The void fraction of the initial beads, for the liquid volume Σ εγV.
    coupler.to_fluid(&beads, view, DT_FAR).map_err(e)?;
    let eps = coupler
        .void_fraction()
        .ok_or("a two-way coupler has a void fraction")?;
    vof.set_void_fraction(eps).map_err(e)?;
    let v0 = vof.liquid_volume();
    let sample = |t: f64, w: &sluice_dem::World| Sample::of(t, w, ids);
    let mut samples = vec![sample(0.0, &beads)?];
    let mut t = 0.0;
    let mut before_contact = None;
    // When the beads parted after the contact (s).
    let mut parted: Option<f64> = None;
    while t < set.end {
        let last = samples[samples.len() - 1];
        // Short steps from half a diameter before the contact to 0.5 ms after the
        // beads part, over which the rebound's normal speed is read.
        let near = last.gap() < 0.5 * D && parted.is_none_or(|tp| t - tp < 5e-4);
        let dt = if near { DT_NEAR } else { DT_FAR }.min(vof.max_dt().min());
        let previous = before_contact.is_none().then(|| beads.clone());
        step_two_phase(&mut coupler, &mut vof, &mut beads, dt).map_err(e)?;
        t += dt;
        let now = sample(t, &beads)?;
        if before_contact.is_none() && touched(samples.len(), &now) {
            before_contact = previous;
        }
        if before_contact.is_some()
            && parted.is_none()
            && now.gap() > 0.0
            && now.normal_speed() > 0.0
        {
            parted = Some(t);
        }
        samples.push(now);
    }
    Ok(Run {
        samples,
        ids,
        before_contact,
        liquid_drift: ((vof.liquid_volume() - v0) / v0).abs(),
        count_change: count.abs_diff(beads.particles().len()),
    })
}

/// The collision read from a run's samples.
struct Collision {
    /// The last sample before the contact, and its index.
    before: Sample,
    before_index: usize,
    /// The index of the first sample with the beads apart and separating.
    after_index: Option<usize>,
    /// The time of first contact (s), the gap closed at the normal speed of `before`.
    t_contact: f64,
    /// B's centre at first contact (m).
    b_contact: Vec3,
    /// The normal approach speed −(v_B − v_A)·n before the contact (m/s).
    approach: f64,
    /// The normal separation speed at the first sample with the beads apart and
    /// separating (m/s; zero if they never part).
    rebound: f64,
    /// The sample at the apex of B's rebound (its first with v_z ≤ 0 after rising),
    /// `None` if B does not rise.
    apex: Option<Sample>,
}

impl Collision {
    /// The first contact of B on A ([`touched`]), the rebound and its apex.
    fn find(samples: &[Sample]) -> Result<Collision, String> {
        let c = (0..samples.len())
            .find(|&k| touched(k, &samples[k]))
            .ok_or("bead B did not reach bead A")?;
        let before = samples[c - 1];
        let approach = -before.normal_speed();
        let lead = before.gap() / approach;
        let after = samples[c..]
            .iter()
            .position(|s| s.gap() > 0.0 && s.normal_speed() > 0.0)
            .map(|k| c + k);
        let rebound = after.map_or(0.0, |k| samples[k].normal_speed());
        let apex = after.and_then(|k| {
            let rise = samples[k..].iter().position(|s| s.vb.z > 0.0)? + k;
            samples[rise..].iter().find(|s| s.vb.z <= 0.0).copied()
        });
        Ok(Collision {
            before,
            before_index: c - 1,
            after_index: after,
            t_contact: before.t + lead,
            b_contact: before.b + before.vb * lead,
            approach,
            rebound,
            apex,
        })
    }
}

/// The pure-particle limit of the collision: the DEM world of the last sample before the
/// contact stepped alone, through the same steps as the coupled run, to the sample where
/// the beads parted, its fluid terms (drag coefficient, fluid velocity, added mass,
/// −V∇p) held at their values before the contact; the normal relative speed there
/// (m/s).
fn replay(
    world: &sluice_dem::World,
    ids: [u64; 2],
    samples: &[Sample],
    from: usize,
    to: usize,
) -> Result<f64, String> {
    let mut w = world.clone();
    for k in from + 1..=to {
        w.set_time_step(
            samples[k].t - samples[k - 1].t,
            sluice_dem::SubCycling::Allow,
        )
        .map_err(e)?;
        w.step().map_err(e)?;
    }
    Ok(Sample::of(samples[to].t, &w, ids)?.normal_speed())
}

/// The mass (kg) and volume (m³) of one bead of `glass`.
fn bead_mass_volume(glass: &Material) -> (f64, f64) {
    let v = PI / 6.0 * D.powi(3);
    (glass.density * v, v)
}

/// The drag input of a bead in water at void fraction `void_fraction` and slip `slip`.
fn in_water(void_fraction: f64, slip: f64) -> DragInput {
    DragInput {
        void_fraction,
        density: WATER_FLUID.density,
        viscosity: WATER_FLUID.viscosity,
        diameter: D,
        slip,
    }
}

/// The single-bead equation of motion from rest in still water,
/// (m + C_a ρ V) dv/dt = V (ρ_p − ρ) g − c(ε, v) v with the drag coefficient c of `law`
/// at the void fraction `eps` (1: a lone bead in unbounded liquid), integrated by RK4 at
/// 10⁻⁵ s (the relaxation time is 0.05 s): (time, distance, speed) every step until
/// `distance`, the last point interpolated onto it.
fn single_bead_fall(law: &dyn DragLaw, eps: f64, distance: f64) -> Vec<(f64, f64, f64)> {
    let (m, v) = bead_mass_volume(&Material::glass());
    let inertia = m + ADDED_MASS * WATER_FLUID.density * v;
    let weight = v * (Material::glass().density - WATER_FLUID.density) * G;
    let accel = |u: f64| (weight - law.coefficient(&in_water(eps, u)) * u) / inertia;
    let h = 1e-5;
    let (mut t, mut s, mut u) = (0.0, 0.0, 0.0);
    let mut path = vec![(t, s, u)];
    while s < distance && t < 1.0 {
        let k1 = (u, accel(u));
        let k2 = (u + 0.5 * h * k1.1, accel(u + 0.5 * h * k1.1));
        let k3 = (u + 0.5 * h * k2.1, accel(u + 0.5 * h * k2.1));
        let k4 = (u + h * k3.1, accel(u + h * k3.1));
        let (s1, u1) = (
            s + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
            u + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
        );
        if s1 >= distance {
            let f = (distance - s) / (s1 - s);
            path.push((t + f * h, distance, u + f * (u1 - u)));
            break;
        }
        (t, s, u) = (t + h, s1, u1);
        path.push((t, s, u));
    }
    path
}

/// The pair's impact Stokes number m* U/(6π μ R*²) (Yang & Hunt 2006) at the normal
/// approach speed `u`: two equal beads of mass m + ½ρV (with their added masses, as
/// Legendre et al. define St) make m* = (m + ½ρV)/2 and R* = R/2; against a wall it is
/// (ρ_p + ½ρ) U d/(9μ), and for the pair twice that.
fn pair_stokes(glass: &Material, u: f64) -> f64 {
    let (m, v) = bead_mass_volume(glass);
    let m_star = 0.5 * (m + ADDED_MASS * WATER_FLUID.density * v);
    let r_star = 0.25 * D;
    m_star * u / (6.0 * PI * WATER_FLUID.viscosity * r_star * r_star)
}

/// A constructor of a drag law.
type NewLaw = fn() -> Box<dyn DragLaw>;

/// The drag laws of the comparison, the paper's first.
const LAWS: [(&str, NewLaw); 5] = [
    ("Du Plessis–Masliyah", || Box::new(DuPlessisMasliyah)),
    ("Schiller–Naumann", || Box::new(SchillerNaumann)),
    ("Di Felice", || Box::new(DiFelice)),
    ("Gidaspow", || Box::new(GidaspowErgunWenYu)),
    ("Beetstra", || Box::new(Beetstra)),
];

/// A new drag law of index `k` of [`LAWS`].
fn law_box(k: usize) -> Box<dyn DragLaw> {
    (LAWS[k].1)()
}

fn collision(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let (youngs, end) = match mode {
        Mode::Quick => (E_SOFT, 0.075),
        Mode::Full => (E_PAPER, 0.1),
    };
    let stiffness = if mode == Mode::Quick {
        "softened E = 1e8 Pa"
    } else {
        "E = 6e10 Pa"
    };
    let setup = |label: &str, law: usize, wet: bool, cell: f64, youngs: f64| Setup {
        label: label.to_string(),
        law,
        wet,
        cell,
        youngs,
        end,
    };
    let mut sets = vec![setup(
        &format!("{}, wet on, 5 mm, {stiffness}", LAWS[0].0),
        0,
        true,
        5e-3,
        youngs,
    )];
    sets.push(setup(
        &format!("{}, wet off, 5 mm, {stiffness}", LAWS[0].0),
        0,
        false,
        5e-3,
        youngs,
    ));
    for (k, (name, _)) in LAWS.iter().enumerate().skip(1) {
        sets.push(setup(
            &format!("{name}, wet on, 5 mm, {stiffness}"),
            k,
            true,
            5e-3,
            youngs,
        ));
    }
    if mode == Mode::Full {
        sets.push(setup(
            &format!("{}, wet on, 2.5 mm, {stiffness}", LAWS[0].0),
            0,
            true,
            2.5e-3,
            youngs,
        ));
        sets.push(setup(
            &format!("{}, wet on, 5 mm, softened E = 1e8 Pa", LAWS[0].0),
            0,
            true,
            5e-3,
            E_SOFT,
        ));
    }
    let mut drag_series = Vec::new();
    let mut main_rebound = None;
    for (index, set) in sets.iter().enumerate() {
        let r = run(set)?;
        let c = Collision::find(&r.samples)?;
        let law = law_box(set.law);
        let label = &set.label;
        conservation(&mut out, label, &r);
        let fall = approach(&mut out, set, law.as_ref(), &c);
        let e_eff = c.rebound / c.approach;
        let pure = match (&r.before_contact, c.after_index) {
            (Some(w), Some(k)) => {
                Some(replay(w, r.ids, &r.samples, c.before_index, k)? / c.approach)
            }
            _ => None,
        };
        rebound(&mut out, set, &c, e_eff, pure);
        if index == 0 {
            drag_series.push(Series {
                label: format!("single-bead equation, {}, ε = 1", law.name()),
                points: fall,
                line: false,
            });
            main_rebound = Some((c.t_contact, e_eff, apex_z(&c)));
            trajectory_charts(&mut out, &r.samples);
        } else if set.law == 0 && set.wet {
            // The grid and stiffness companions of the paper's run.
            if let Some((t0, e0, z0)) = main_rebound {
                out.metrics.push(Metric::info(
                    format!("{label}: rebound apex z minus the first run's"),
                    apex_z(&c) - z0,
                    "m",
                    "the same case at another grid or stiffness",
                ));
                out.metrics.push(Metric::info(
                    format!("{label}: contact time minus the first run's"),
                    c.t_contact - t0,
                    "s",
                    "the same case at another grid or stiffness",
                ));
                out.metrics.push(Metric::info(
                    format!("{label}: effective restitution minus the first run's"),
                    e_eff - e0,
                    "1",
                    "the same case at another grid or stiffness",
                ));
            }
        }
        let series: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.t, s.b.z * 1e3)).collect();
        drag_series.push(Series {
            label: label.clone(),
            points: thin(&series),
            line: true,
        });
    }
    out.charts.push(Chart {
        name: "drag-laws".into(),
        title: "bead B's height against time, by drag law".into(),
        x_label: "t [s]".into(),
        y_label: "z of bead B [mm]".into(),
        log: false,
        series: drag_series,
    });
    Ok(out)
}

/// B's height at its rebound's apex, or at the contact if it does not rise (m).
fn apex_z(c: &Collision) -> f64 {
    c.apex.map_or(c.b_contact.z, |s| s.b.z)
}

/// At most about 400 points of a series, for the charts.
fn thin(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let every = (points.len() / 400).max(1);
    points.iter().step_by(every).copied().collect()
}

/// The particle count and the liquid volume.
fn conservation(out: &mut Outcome, label: &str, r: &Run) {
    out.metrics.push(
        Metric::new(
            format!("{label}: particle count change"),
            r.count_change as f64,
            "1",
            "no bead is inserted or removed: the count is exact",
        )
        .upper(0.0),
    );
    out.metrics.push(
        Metric::new(
            format!("{label}: liquid volume drift"),
            r.liquid_drift,
            "1",
            "Σ εγV with the beads' displacement, conserved by the transport: the window of the dam break without particles (fluid/dam-break-2d, 1e-6)",
        )
        .upper(1e-6),
    );
}

/// B's speed before the contact against the single-bead equation of motion and the
/// terminal velocities; returns about 30 points (t, z of B in mm) of the equation's
/// fall, for the chart.
fn approach(out: &mut Outcome, set: &Setup, law: &dyn DragLaw, c: &Collision) -> Vec<(f64, f64)> {
    let label = &set.label;
    let rho_p = Material::glass().density;
    let speed = c.before.vb.norm();
    let fall = (c.before.b - Vec3::new(B0[0], PLANE, B0[1])).norm();
    let ode = single_bead_fall(law, 1.0, fall);
    let predicted = ode.last().map_or(0.0, |p| p.2);
    // The void fraction of a cell holding both beads, the least B's cell reaches.
    let (_, vp) = bead_mass_volume(&Material::glass());
    let crowded =
        (1.0 - 2.0 * vp / set.cell.powi(3)).max(params(law_box(set.law)).min_void_fraction);
    let slowest = single_bead_fall(law, crowded, fall)
        .last()
        .map_or(0.0, |p| p.2);
    out.metrics.push(Metric::info(
        format!("{label}: B's fall before contact"),
        fall,
        "m",
        "from its release to the last fluid step before the contact",
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's speed before contact"),
        speed,
        "m/s",
        "|v_B| at the last fluid step before the contact",
    ));
    // The window: the coupled bead sees its law at its cell's ε, between 1 and that of a
    // cell holding both beads (ε = 1 − 2V_p/h³, 0.93 on 5 mm cells), so the lower bound
    // is the same equation at that ε over the one at ε = 1, less 2 %; the upper bound is
    // 1 + 2 %. The 2 % is the two-way coupling's own departure from a lone bead: the
    // reaction drags the cell's water along and lowers the slip (0.25 % of the speed at
    // the terminal state, crates/coupling/tests/coupled.rs), the flow B sets up in A's
    // cell, and the sampling of the speed 2·10⁻⁵ s before the contact (0.07 %).
    let lower = slowest / predicted - 0.02;
    out.metrics.push(
        Metric::new(
            format!("{label}: B's speed before contact over the single-bead equation's"),
            speed / predicted,
            "1",
            format!(
                "(m + ½ρV) dv/dt = V(ρ_p − ρ)g − c(ε, v) v with {} over the same fall: {predicted:.4} m/s at ε = 1, {slowest:.4} m/s at ε = {crowded:.3} (both beads in one cell); window [that ratio − 2 %, 1 + 2 %] for the cell's ε and the two-way self-induced slip",
                law.name()
            ),
        )
        .reference(1.0)
        .lower(lower)
        .upper(1.02),
    );
    let sn = terminal_velocity(&SchillerNaumann, rho_p, G, in_water(1.0, 0.0));
    let own = terminal_velocity(law, rho_p, G, in_water(1.0, 0.0));
    out.metrics.push(
        Metric::info(
            format!("{label}: B's speed before contact over the Schiller–Naumann terminal velocity"),
            speed / sn,
            "1",
            format!("information: a 6 mm fall does not reach u_t = {sn:.4} m/s, c(u_t) u_t = V(ρ_p − ρ)g with Schiller–Naumann at ρ_p = 2526 kg/m³, μ = 1e-3 Pa s (validation/single_particle_terminal_velocity_and_umf.csv has 0.2677 m/s at 2500 kg/m³, 1.002e-3 Pa s)"),
        )
        .reference(1.0),
    );
    out.metrics.push(
        Metric::info(
            format!(
                "{label}: B's speed before contact over {}'s own terminal velocity at ε → 1",
                law.name()
            ),
            speed / own,
            "1",
            format!("information: u_t = {own:.4} m/s, c(u_t) u_t = V(ρ_p − ρ)g at ε = 1"),
        )
        .reference(1.0),
    );
    ode.iter()
        .step_by((ode.len() / 30).max(1))
        .map(|&(t, s, _)| (t, (B0[1] - s) * 1e3))
        .collect()
}

/// The contact and the rebound: when and where, the effective restitution against
/// Legendre et al. (2006).
fn rebound(out: &mut Outcome, set: &Setup, c: &Collision, e_eff: f64, pure: Option<f64>) {
    let label = &set.label;
    let glass = Material {
        youngs_modulus: set.youngs,
        ..Material::glass()
    };
    let place = "the gap closed at the last fluid step's normal speed";
    out.metrics.push(Metric::info(
        format!("{label}: time of first contact"),
        c.t_contact,
        "s",
        place,
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's x at first contact"),
        c.b_contact.x,
        "m",
        place,
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's z at first contact"),
        c.b_contact.z,
        "m",
        place,
    ));
    let (apex_t, apex_x, apex_z) = c
        .apex
        .map_or((c.t_contact, c.b_contact.x, c.b_contact.z), |s| {
            (s.t, s.b.x, s.b.z)
        });
    let apex_source = if c.apex.is_some() {
        "B's first fluid step with v_z ≤ 0 after it rose"
    } else {
        "B does not rise: the contact point"
    };
    for (what, v, unit) in [
        ("time", apex_t, "s"),
        ("x", apex_x, "m"),
        ("z", apex_z, "m"),
    ] {
        out.metrics.push(Metric::info(
            format!("{label}: rebound apex {what}"),
            v,
            unit,
            apex_source,
        ));
    }
    let st = pair_stokes(&glass, c.approach);
    out.metrics.push(Metric::info(
        format!("{label}: impact Stokes number"),
        st,
        "1",
        format!(
            "m* U/(6π μ R*²), m* and R* of the pair with added masses (Yang & Hunt 2006), U = {:.4} m/s",
            c.approach
        ),
    ));
    let e_dry = glass.restitution;
    let expected = e_dry * (-LEGENDRE_BETA / st).exp();
    let wet = if set.wet { "on" } else { "off" };
    // Information, not a check: Legendre et al.'s correlation is for a free sphere
    // meeting a wall or another free sphere. Here A rests on the floor, and the floor
    // pushes A back into B while the two are still in contact (the A–floor contact
    // starts as A is driven down along the line of centres, 30° off the vertical, and
    // lasts as long as B's), so the three-body collision rebounds below the two-body
    // restitution whatever the liquid; the wet model also damps A's contact with the
    // floor (its own, lower Stokes number), which changes that interplay.
    out.metrics.push(
        Metric::info(
            format!("{label}: effective restitution"),
            e_eff,
            "1",
            format!(
                "information (wet-collision model {wet}): rebound over approach normal relative speed; the two-body e_dry exp(−35/St) = {expected:.3} (Legendre et al. 2006, validation/wet_restitution_legendre_correlation.csv) does not hold for a bead backed by the floor"
            ),
        )
        .reference(expected),
    );
    let Some(pure) = pure else {
        out.metrics.push(Metric::info(
            format!("{label}: the beads did not part"),
            0.0,
            "1",
            "no rebound to compare with the DEM alone",
        ));
        return;
    };
    // ±1 %: the fluid's share of the collision. Over the ≈ 0.3 ms from the last step
    // before the contact to the parting (two overlapping Hertz contacts at E = 1e8 Pa,
    // 13 times shorter at 6e10), drag changes a bead's speed by Δt/τ ≈ 0.6 % of its
    // slip (relaxation time τ ≈ 0.05 s) and the buoyant weight by g' Δt ≈ 1.5·10⁻³ m/s,
    // both held in the pure-particle run at their values before the contact, of which
    // only their change over the contact (a fraction of them) differs.
    out.metrics.push(
        Metric::new(
            format!("{label}: effective restitution over the DEM alone's"),
            e_eff / pure,
            "1",
            format!(
                "the same collision in the DEM alone from the state before the contact, fluid terms held (pure-particle limit): e = {pure:.4}"
            ),
        )
        .reference(1.0)
        .lower(0.99)
        .upper(1.01),
    );
}

/// x and z of both beads against time, and z against x (the paper's figure 3(b)).
fn trajectory_charts(out: &mut Outcome, samples: &[Sample]) {
    // (chart, title, x label, y label, the point of a bead's centre c at time t in mm).
    type Axes = fn(f64, Vec3) -> (f64, f64);
    let charts: [(&str, &str, &str, &str, Axes); 3] = [
        (
            "trajectory-x",
            "bead centres: x against time",
            "t [s]",
            "x [mm]",
            |t, c| (t, c.x * 1e3),
        ),
        (
            "trajectory-z",
            "bead centres: z against time",
            "t [s]",
            "z [mm]",
            |t, c| (t, c.z * 1e3),
        ),
        (
            "trajectory-xz",
            "bead centres in the plane y = 0.05 m (Li & Li 2017, figure 3(b))",
            "x [mm]",
            "z [mm]",
            |_, c| (c.x * 1e3, c.z * 1e3),
        ),
    ];
    for (name, title, x_label, y_label, axes) in charts {
        let bead = |label: &str, centre: fn(&Sample) -> Vec3| Series {
            label: label.into(),
            points: thin(
                &samples
                    .iter()
                    .map(|s| axes(s.t, centre(s)))
                    .collect::<Vec<_>>(),
            ),
            line: true,
        };
        out.charts.push(Chart {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log: false,
            series: vec![
                bead("bead A (resting)", |s| s.a),
                bead("bead B (released)", |s| s.b),
            ],
        });
    }
}

//! The collision runs: the set-up of a bead falling through water onto a plane, the
//! coupled stepping, its samples and the collision they record.

use super::*;

/// One run's set-up.
pub(super) struct Setup {
    /// The run's name in the metrics.
    pub(super) label: String,
    /// The index of the drag law in [`LAWS`].
    pub(super) law: usize,
    /// The wet-collision model on.
    pub(super) wet: bool,
    /// Cell size (m).
    pub(super) cell: f64,
    /// The glass's Young's modulus (Pa).
    pub(super) youngs: f64,
    /// End time (s).
    pub(super) end: f64,
}

/// The centres and velocities of both beads at one time.
#[derive(Clone, Copy)]
pub(super) struct Sample {
    pub(super) t: f64,
    pub(super) a: Vec3,
    pub(super) b: Vec3,
    pub(super) va: Vec3,
    pub(super) vb: Vec3,
}

impl Sample {
    /// Beads A and B of `world`, of ids `ids`, at time `t` (the DEM re-sorts its storage
    /// as particles move, so they are found by id).
    pub(super) fn of(t: f64, world: &sluice_dem::World, ids: [u64; 2]) -> Result<Sample, String> {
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
    pub(super) fn normal(&self) -> Vec3 {
        (self.b - self.a).normalize()
    }
    /// The surface gap |b − a| − d (m); negative in contact.
    pub(super) fn gap(&self) -> f64 {
        (self.b - self.a).norm() - D
    }
    /// The normal relative speed (v_B − v_A)·n (m/s): negative approaching.
    pub(super) fn normal_speed(&self) -> f64 {
        (self.vb - self.va).dot(&self.normal())
    }
}

/// Whether sample `k` of a run is at or past the first contact of B on A: from the
/// second sample on (B starts at rest), its gap is closed or its normal speed no longer
/// approaches (a contact shorter than a fluid step leaves the beads apart but
/// separating).
pub(super) fn touched(k: usize, s: &Sample) -> bool {
    k >= 2 && (s.gap() <= 0.0 || s.normal_speed() >= 0.0)
}

/// What one run measured.
pub(super) struct Run {
    pub(super) samples: Vec<Sample>,
    /// The ids of A and B.
    pub(super) ids: [u64; 2],
    /// The DEM world at the last sample before the contact, with the fluid terms the
    /// coupler left in it, for [`replay`].
    pub(super) before_contact: Option<sluice_dem::World>,
    pub(super) liquid_drift: f64,
    pub(super) count_change: usize,
}

/// The tank of the paper: no-slip walls, open at the top (pressure outlet at 0 Pa whose
/// backflow is air), water below 0.085 m, cells of `cell`.
pub(super) fn tank(cell: f64) -> Result<TwoPhaseModel, String> {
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
pub(super) fn run(set: &Setup) -> Result<Run, String> {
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
pub(super) struct Collision {
    /// The last sample before the contact, and its index.
    pub(super) before: Sample,
    pub(super) before_index: usize,
    /// The index of the first sample with the beads apart and separating.
    pub(super) after_index: Option<usize>,
    /// The time of first contact (s), the gap closed at the normal speed of `before`.
    pub(super) t_contact: f64,
    /// B's centre at first contact (m).
    pub(super) b_contact: Vec3,
    /// The normal approach speed −(v_B − v_A)·n before the contact (m/s).
    pub(super) approach: f64,
    /// The normal separation speed at the first sample with the beads apart and
    /// separating (m/s; zero if they never part).
    pub(super) rebound: f64,
    /// The sample at the apex of B's rebound (its first with v_z ≤ 0 after rising),
    /// `None` if B does not rise.
    pub(super) apex: Option<Sample>,
}

impl Collision {
    /// The first contact of B on A ([`touched`]), the rebound and its apex.
    pub(super) fn find(samples: &[Sample]) -> Result<Collision, String> {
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
pub(super) fn replay(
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

//! One run of the three-phase dam break: the tank, the coupled stepping and what it
//! records (fronts, residual heights, snapshots of the surface and the beads).

use super::*;

/// One snapshot: the beads' (x, z) and the points of the free surface γ = ½ in the
/// tank's mid-plane y = 0.05 m (m).
pub(super) struct Snapshot {
    pub(super) time: f64,
    pub(super) beads: Vec<(f64, f64)>,
    pub(super) surface: Vec<(f64, f64)>,
}

/// One run of the tank.
pub(super) struct TankRun {
    /// Cell size (m).
    pub(super) cell: f64,
    /// Front Z = x/a against T = t√(2g/a).
    pub(super) front: Vec<(f64, f64)>,
    /// Residual height H = h/(2a) at the x = 0 wall against τ = t√(g/a).
    pub(super) height: Vec<(f64, f64)>,
    /// The largest bead centre x (m) against t (s); empty without beads.
    pub(super) particle_front: Vec<(f64, f64)>,
    /// The largest |Σ εγV − V₀|/V₀ over the run.
    pub(super) drift: f64,
    /// The fewest and most beads the world held over the run, and the fewest inside the
    /// tank.
    pub(super) count: (usize, usize, usize),
    /// Fluid steps, DEM steps and the mean DEM step (s).
    pub(super) steps: u64,
    pub(super) dem_steps: u64,
    pub(super) dem_dt: f64,
    /// Wall time (s).
    pub(super) seconds: f64,
    pub(super) snapshots: Vec<Snapshot>,
    /// The time, id and centre of the first bead whose centre left the tank, which
    /// stopped the run.
    pub(super) escape: Option<(f64, u64, Vec3)>,
}

/// The γ = ½ crossings between neighbouring cells of the mid-plane (the mean of the two
/// rows of cells either side of y = 0.05 m), linearly interpolated.
pub(super) fn surface_points(gamma: &CellField, n: [usize; 3], h: f64) -> Vec<(f64, f64)> {
    let j = (n[1] / 2) as isize;
    let gm = |i: usize, k: usize| {
        0.5 * (gamma.get(i as isize, j - 1, k as isize) + gamma.get(i as isize, j, k as isize))
    };
    let mut out = Vec::new();
    for k in 0..n[2] {
        for i in 0..n[0] {
            let g0 = gm(i, k);
            let c = ((i as f64 + 0.5) * h, (k as f64 + 0.5) * h);
            for (di, dk) in [(1, 0), (0, 1)] {
                if i + di >= n[0] || k + dk >= n[2] {
                    continue;
                }
                let g1 = gm(i + di, k + dk);
                if (g0 - 0.5) * (g1 - 0.5) < 0.0 {
                    let s = (g0 - 0.5) / (g0 - g1) * h;
                    out.push((c.0 + s * di as f64, c.1 + s * dk as f64));
                }
            }
        }
    }
    out
}

/// The tank on cells of `cell` metres to `t_end`, with the bed at Young's modulus
/// `youngs` (Pa) or without beads (`None`): the algebraic (MULES) interface scheme and
/// the surface tension, walls and outlet of `fluid::dam_break_setup`, two-way coupling
/// with the paper's Du Plessis–Masliyah drag, pressure gradient and added mass
/// (`coupling::params`: exact-overlap void fraction, ε ≥ 0.3).
pub(super) fn run_tank(
    bed: &[BedParticle],
    cell: f64,
    t_end: f64,
    youngs: Option<f64>,
) -> Result<TankRun, String> {
    let n = TANK.map(|l| (l / cell).round() as usize);
    let g = Grid::from_extent([0.0; 3], TANK, n).map_err(e)?;
    let h = cell;
    let gamma0 = CellField::from_fn(&g, |x| if x.x < A && x.z < 2.0 * A { 1.0 } else { 0.0 });
    let (b, mixture, fp, surface) = dam_break_setup(&g)?;
    let mut vof = TwoPhaseModel::algebraic(&g, b, mixture, fp, AlgebraicParams::default(), &gamma0)
        .map_err(e)?;
    vof.set_surface_tension(surface).map_err(e)?;
    let mut coupled = match youngs {
        Some(y) => {
            let world = bed_world(bed, y, G, false)?;
            let view = FluidView {
                flow: vof.flow(),
                liquid_fraction: Some(vof.liquid_fraction()),
            };
            let mut c =
                UnresolvedCoupler::new(params(Box::new(DuPlessisMasliyah)), view).map_err(e)?;
            c.to_fluid(&world, view, MAX_DT).map_err(e)?;
            vof.set_void_fraction(c.void_fraction().ok_or("two-way coupling without ε")?)
                .map_err(e)?;
            Some((c, world))
        }
        None => None,
    };
    let v0 = vof.liquid_volume();
    let (t_front, t_height) = ((2.0 * G / A).sqrt(), (G / A).sqrt());
    let column = |m: &TwoPhaseModel| {
        let gm = m.liquid_fraction();
        let mut sum = 0.0;
        for j in 0..n[1] {
            for k in 0..n[2] {
                sum += gm.get(0, j as isize, k as isize) * h;
            }
        }
        sum / n[1] as f64
    };
    let front_of = |m: &TwoPhaseModel| {
        let gm = m.liquid_fraction();
        floor_front(n[0], h, |i| {
            (0..n[1])
                .map(|j| gm.get(i as isize, j as isize, 0))
                .sum::<f64>()
                / n[1] as f64
        })
    };
    let mut run = TankRun {
        cell,
        front: vec![(0.0, front_of(&vof) / A)],
        height: vec![(0.0, column(&vof) / (2.0 * A))],
        particle_front: Vec::new(),
        drift: 0.0,
        count: (usize::MAX, 0, usize::MAX),
        steps: 0,
        dem_steps: 0,
        dem_dt: 0.0,
        seconds: 0.0,
        snapshots: Vec::new(),
        escape: None,
    };
    let mut control = TimeStepControl::new(MAX_DT, 1.2);
    let mut next_snapshot = 0;
    let start = Instant::now();
    let eps = 1e-9;
    while vof.time() < t_end - eps {
        let mut limits = vof.max_dt().all().to_vec();
        if let Some((c, _)) = &coupled {
            limits.push(c.max_dt());
        }
        let mut dt = control.next(&limits).min(t_end - vof.time());
        // Land on the snapshot times.
        if let Some(&ts) = SNAPSHOTS.get(next_snapshot)
            && ts < t_end + eps
        {
            dt = dt.min(ts - vof.time()).max(eps);
        }
        match &mut coupled {
            Some((c, world)) => {
                step_two_phase(c, &mut vof, world, dt)
                    .map_err(|err| format!("{} mm, t = {:.4} s: {err}", cell * 1e3, vof.time()))?;
            }
            None => {
                vof.step(dt, &Forcing::default())
                    .map_err(|err| format!("{} mm, t = {:.4} s: {err}", cell * 1e3, vof.time()))?;
            }
        }
        let t = vof.time();
        run.front.push((t * t_front, front_of(&vof) / A));
        run.height.push((t * t_height, column(&vof) / (2.0 * A)));
        run.drift = run.drift.max(((vof.liquid_volume() - v0) / v0).abs());
        if let Some((_, world)) = &coupled {
            let p = world.particles().positions();
            let inside = p
                .iter()
                .filter(|x| (0..3).all(|a| x[a] >= 0.0 && x[a] <= TANK[a]))
                .count();
            run.count = (
                run.count.0.min(p.len()),
                run.count.1.max(p.len()),
                run.count.2.min(inside),
            );
            let xmax = p.iter().map(|x| x.x).fold(f64::NEG_INFINITY, f64::max);
            run.particle_front.push((t, xmax));
            // A bead whose centre left the tank cannot enter the next void fraction: the
            // run stops there, keeping its figures, and the count figures fail.
            if let Some(k) = p
                .iter()
                .position(|x| (0..3).any(|a| x[a] < 0.0 || x[a] > TANK[a]))
            {
                run.escape = Some((t, world.particles().ids()[k], p[k]));
                break;
            }
        }
        if SNAPSHOTS
            .get(next_snapshot)
            .is_some_and(|&ts| (t - ts).abs() < 1e-7)
        {
            run.snapshots.push(Snapshot {
                time: SNAPSHOTS[next_snapshot],
                beads: coupled.as_ref().map_or_else(Vec::new, |(_, w)| {
                    w.particles()
                        .positions()
                        .iter()
                        .map(|x| (x.x, x.z))
                        .collect()
                }),
                surface: surface_points(vof.liquid_fraction(), n, h),
            });
            next_snapshot += 1;
        }
    }
    run.seconds = start.elapsed().as_secs_f64();
    run.steps = vof.flow().steps();
    if let Some((_, world)) = &coupled {
        run.dem_steps = world.steps();
        run.dem_dt = world.time() / world.steps().max(1) as f64;
    }
    Ok(run)
}

//! One run of the spouted bed: the boundaries with the jet, the coupled stepping and the
//! record of the inlet pressure, the bed's height and mass, and the momentum fluxes.

use super::*;

/// How long a run lasts and when its averages start (s).
pub(super) struct Span {
    /// End of the run.
    pub(super) end: f64,
    /// Start of the averages.
    pub(super) from: f64,
}

/// What a run records.
pub(super) struct Record {
    /// Δp less the air column (Pa), binned: (bin centre, mean).
    pub(super) dp: Vec<(f64, f64)>,
    /// The beads' weight less their buoyancy per area (Pa).
    pub(super) weight: f64,
    /// Per plane and cell column along x: the time integral of the gas's vertical
    /// speed averaged over y (m).
    pub(super) gas: Vec<Vec<f64>>,
    /// Per plane and cell column: the bead mass that crossed upwards / downwards (kg).
    pub(super) up: Vec<Vec<f64>>,
    pub(super) down: Vec<Vec<f64>>,
    /// Seconds averaged.
    pub(super) averaged: f64,
    /// Samples of the bed height: (time, the 99th percentile of the beads' centres).
    pub(super) height: Vec<(f64, f64)>,
    /// Beads at the start and at the end.
    pub(super) beads_start: usize,
    pub(super) beads_end: usize,
    /// The beads' vertical momentum at the start and end of the averages (kg m/s).
    pub(super) momentum: [f64; 2],
    /// Time integrals over the averages (N s): the pressure force Δp·A, the fluid's
    /// force on the beads, and the gas's momentum flux in at the inlet less out at the
    /// row where Δp is read.
    pub(super) pressure_impulse: f64,
    pub(super) bead_impulse: f64,
    pub(super) flux_impulse: f64,
    /// Per plane, samples of the bead mass under it over the averages (kg).
    pub(super) below: Vec<Vec<f64>>,
    /// The beads at the end: x, z and speed.
    pub(super) snapshot: Vec<(f64, f64, f64)>,
    /// Fluid steps, DEM steps, wall seconds.
    pub(super) steps: usize,
    pub(super) dem_steps: u64,
    pub(super) seconds: f64,
}

/// The bed's boundaries: no-slip walls, the background inlet at z = 0 with the spout
/// patch in its middle, the pressure outlet at the top.
pub(super) fn boundaries(g: &Grid) -> Result<Boundaries, String> {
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
pub(super) fn row_mean(f: &CellField, nx: usize, ny: usize, k: isize) -> f64 {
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
pub(super) fn inlet_pressure(
    coupler: &mut UnresolvedCoupler,
    flow: &FlowModel,
) -> Result<f64, String> {
    let view = FluidView {
        flow,
        liquid_fraction: None,
    };
    let share = coupler.wall_pressure_force(view).map_err(e)?[2] / (EXTENT[0] * EXTENT[1]);
    Ok(row_mean(flow.pressure(), CELLS[0], CELLS[1], 0) + share)
}

/// The 99th percentile of the beads' centre heights (m).
pub(super) fn bed_top(world: &World) -> f64 {
    let mut z: Vec<f64> = world.particles().positions().iter().map(|p| p.z).collect();
    let n = ((0.99 * z.len() as f64) as usize).min(z.len().saturating_sub(1));
    z.select_nth_unstable_by(n, f64::total_cmp);
    z[n]
}

/// The bead mass under the height `z` (kg).
pub(super) fn mass_below(world: &World, z: f64) -> f64 {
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
pub(super) fn momentum_flux(flow: &FlowModel, eps: &CellField, k_out: usize) -> f64 {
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
pub(super) fn momentum_z(world: &World) -> f64 {
    let p = world.particles();
    p.masses()
        .iter()
        .zip(p.velocities())
        .map(|(m, v)| m * v.z)
        .sum()
}

/// Runs the bed over `span` and records its figures.
pub(super) fn run(span: &Span) -> Result<Record, String> {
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

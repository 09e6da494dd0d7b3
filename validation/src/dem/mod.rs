//! Verification cases of sluice-dem: Hertz normal impact, oblique impact against
//! rigid-body Coulomb theory, energy conservation of an elastic gas, and the solid
//! fraction of a poured and settled bed.

pub mod bench;

use crate::{Case, Kind, Metric, Mode, Outcome};
use sluice_dem::timestep::{hertz_contact_time, hertz_max_overlap};
use sluice_dem::*;

/// The DEM cases.
pub fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "dem/normal-impact",
            description: "sphere-wall and sphere-sphere Hertz impacts: contact time, peak overlap, restitution",
            quick: true,
            run: normal_impact,
        },
        Case {
            name: "dem/oblique-impact",
            description: "oblique sphere-wall impact 35-80 deg vs rigid-body Coulomb theory; gross-sliding transition",
            quick: true,
            run: oblique_impact,
        },
        Case {
            name: "dem/energy",
            description: "elastic frictionless spheres in a box: total energy drift",
            quick: true,
            run: energy,
        },
        Case {
            name: "dem/packing",
            description: "10,000 (quick: 2,000) equal spheres poured and settled: interior solid fraction, bed at rest",
            quick: true,
            run: packing,
        },
    ]
}

fn e<T>(r: Result<T, DemError>) -> Result<T, String> {
    r.map_err(|e| e.to_string())
}

fn material(e_mod: f64, nu: f64, rho: f64, rest: f64, mu: f64) -> Material {
    Material {
        youngs_modulus: e_mod,
        poisson_ratio: nu,
        density: rho,
        restitution: rest,
        sliding_friction: mu,
        rolling_friction: 0.0,
    }
}

fn no_gravity(materials: Vec<Material>, law: ContactLaw) -> Result<World, String> {
    let table = e(MaterialTable::new(materials, law.damping))?;
    e(World::new(
        table,
        law,
        WorldParams {
            gravity: Vec3::zeros(),
            ..Default::default()
        },
    ))
}

/// Hertz normal contact with the Tsuji et al. (1992) dashpot, no tangential or rolling
/// resistance: the frictionless law of the impact and energy cases.
fn hertz_tsuji() -> Result<ContactLaw, String> {
    e(ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::None,
        RollingModel::None,
    ))
}

/// One head-on impact at relative speed `v`: (contact time, peak overlap, rebound ratio,
/// theory contact time, theory peak overlap).
fn impact(e_mod: f64, v: f64, rest: f64, wall: bool) -> Result<[f64; 5], String> {
    const R: f64 = 1.25e-3;
    const RHO: f64 = 2526.0;
    const NU: f64 = 0.23;
    let glass = material(e_mod, NU, RHO, rest, 0.0);
    let law = hertz_tsuji()?;
    let mut w = no_gravity(
        vec![
            glass,
            Material {
                youngs_modulus: f64::INFINITY,
                ..glass
            },
        ],
        law,
    )?;
    let m = RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (ms, rs, es) = if wall {
        e(w.add_wall(e(Wall::plane(Vec3::zeros(), Vec3::z(), 1))?))?;
        let s = ParticleSpec {
            velocity: Vec3::new(0.0, 0.0, -v),
            ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R + 1e-7), R, 0)
        };
        e(w.add_particle(s))?;
        (m, R, e_mod / (1.0 - NU * NU))
    } else {
        for s in [-1.0, 1.0] {
            let p = ParticleSpec {
                velocity: Vec3::new(0.0, 0.0, -s * 0.5 * v),
                ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, s * (R + 0.5e-7)), R, 0)
            };
            e(w.add_particle(p))?;
        }
        (0.5 * m, 0.5 * R, e_mod / (2.0 * (1.0 - NU * NU)))
    };
    let tc = hertz_contact_time(ms, rs, es, v);
    let h = tc / 1000.0;
    e(w.set_time_step(h, SubCycling::Refuse))?;
    let overlap = |w: &World| {
        let p = w.particles().positions();
        if wall {
            R - p[0].z
        } else {
            2.0 * R - (p[1] - p[0]).norm()
        }
    };
    let (mut t_in, mut t_out, mut peak) = (f64::NAN, f64::NAN, 0.0f64);
    let mut prev = overlap(&w);
    for _ in 0..20_000 {
        e(w.step())?;
        let d = overlap(&w);
        if prev <= 0.0 && d > 0.0 && t_in.is_nan() {
            t_in = w.time() - h + h * (-prev) / (d - prev);
        }
        if prev > 0.0 && d <= 0.0 && !t_in.is_nan() {
            t_out = w.time() - h + h * prev / (prev - d);
            break;
        }
        peak = peak.max(d);
        prev = d;
    }
    e(w.run(10))?;
    let vel = w.particles().velocities();
    let rebound = if wall { vel[0].z } else { vel[0].z - vel[1].z }.abs() / v;
    Ok([
        t_out - t_in,
        peak,
        rebound,
        tc,
        hertz_max_overlap(ms, rs, es, v),
    ])
}

fn normal_impact(_mode: Mode) -> Result<Outcome, String> {
    let src = "Hertz: t_c = 2.868 (m*^2/(R* E*^2 v))^(1/5), delta_max = (15 m* v^2/(16 E* sqrt R*))^(2/5)";
    let (mut tc_err, mut d_err) = (0.0f64, 0.0f64);
    for e_mod in [6e10, 1e7] {
        for v in [0.1, 1.0, 3.0] {
            for wall in [true, false] {
                let r = impact(e_mod, v, 1.0, wall)?;
                tc_err = tc_err.max((r[0] - r[3]).abs() / r[3]);
                d_err = d_err.max((r[1] - r[4]).abs() / r[4]);
            }
        }
    }
    let mut metrics = vec![
        Metric::new(
            Kind::Reference,
            "contact-time-rel-error-max",
            tc_err,
            "1",
            src,
        )
        .reference(0.0)
        .upper(0.01),
        Metric::new(
            Kind::Reference,
            "max-overlap-rel-error-max",
            d_err,
            "1",
            src,
        )
        .reference(0.0)
        .upper(0.01),
    ];
    for rest in [0.3, 0.6, 0.9, 0.97] {
        let mut worst = 0.0f64;
        for (e_mod, v) in [(6e10, 1.0), (1e7, 0.1), (1e7, 3.0)] {
            for wall in [true, false] {
                worst = worst.max((impact(e_mod, v, rest, wall)?[2] - rest).abs());
            }
        }
        metrics.push(
            Metric::new(
                Kind::Reference,
                format!("restitution-abs-error-e{rest}"),
                worst,
                "1",
                "Tsuji et al. 1992 dashpot, exact alpha(e)",
            )
            .reference(0.0)
            .upper(0.005),
        );
    }
    Ok(Outcome {
        metrics,
        charts: Vec::new(),
    })
}

/// (v_t'/v_t, ω (rad/s), rebound angle (deg)) of Chung & Ooi Test 4 at `theta` (deg).
fn oblique(theta: f64) -> Result<(f64, f64, f64), String> {
    const R: f64 = 2.5e-3;
    let alox = material(3.8e11, 0.23, 4000.0, 0.98, 0.092);
    let mut w = no_gravity(
        vec![
            alox,
            Material {
                youngs_modulus: f64::INFINITY,
                ..alox
            },
        ],
        ContactLaw::hertz_mindlin(),
    )?;
    e(w.add_wall(e(Wall::plane(Vec3::zeros(), Vec3::z(), 1))?))?;
    let th = theta.to_radians();
    let v_in = Vec3::new(3.9 * th.sin(), 0.0, -3.9 * th.cos());
    e(w.add_particle(ParticleSpec {
        velocity: v_in,
        ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R + 1e-7), R, 0)
    }))?;
    let m = 4000.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = hertz_contact_time(m, R, 3.8e11 / (1.0 - 0.23f64.powi(2)), 3.9 * th.cos());
    e(w.set_time_step(tc / 400.0, SubCycling::Refuse))?;
    let mut touched = false;
    for _ in 0..5000 {
        e(w.step())?;
        let z = w.particles().positions()[0].z;
        touched |= z < R;
        if touched && z > R + 1e-6 {
            break;
        }
    }
    let v = w.particles().velocities()[0];
    Ok((
        v.x / v_in.x,
        w.particles().angular_velocities()[0].y,
        (v.x / v.z).atan().to_degrees(),
    ))
}

fn oblique_impact(_mode: Mode) -> Result<Outcome, String> {
    let src = "rigid-body Coulomb theory, validation/oblique_impact_rigid_body_theory.csv (Chung & Ooi 2011 Test 4)";
    let (mu, en) = (0.092f64, 0.98f64);
    let (mut et, mut om, mut ang) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..=9 {
        let theta = 35.0 + 5.0 * k as f64;
        let th = theta.to_radians();
        let vn = 3.9 * th.cos();
        let et_ref = 1.0 - mu * (1.0 + en) / th.tan();
        let om_ref = 2.5 * mu * (1.0 + en) * vn / 2.5e-3;
        let ang_ref = (et_ref * 3.9 * th.sin() / (en * vn)).atan().to_degrees();
        let (a, b, c) = oblique(theta)?;
        et = et.max((a - et_ref).abs() / et_ref);
        om = om.max((b - om_ref).abs() / om_ref);
        ang = ang.max((c - ang_ref).abs() / ang_ref);
    }
    let theta_star = (3.5 * mu * (1.0 + en)).atan().to_degrees();
    let mut onset = f64::NAN;
    let mut theta: f64 = 34.0;
    while theta >= 26.0 {
        let (a, _, _) = oblique(theta)?;
        let sliding = 1.0 - mu * (1.0 + en) / theta.to_radians().tan();
        if (a - sliding).abs() / sliding > 1e-3 {
            break;
        }
        onset = theta;
        theta -= 0.25;
    }
    Ok(Outcome {
        metrics: vec![
            Metric::new(Kind::Reference, "tangential-restitution-rel-error-max", et, "1", src).reference(0.0).upper(0.02),
            Metric::new(Kind::Reference, "spin-rel-error-max", om, "1", src).reference(0.0).upper(0.02),
            Metric::new(Kind::Reference, "rebound-angle-rel-error-max", ang, "1", src).reference(0.0).upper(0.02),
            Metric::new(
                Kind::Reference,
                "gross-sliding-onset-angle",
                onset,
                "deg",
                "rigid theta* = atan(7/2 mu (1+e)); Mindlin compliance extends sliding below it (Maw et al. 1976)",
            )
            .reference(theta_star)
            .lower(0.85 * theta_star)
            .upper(theta_star),
        ],
        charts: Vec::new(),
    })
}

fn energy(mode: Mode) -> Result<Outcome, String> {
    use rand::{Rng, SeedableRng};
    use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random};
    let (n, steps, l) = match mode {
        Mode::Quick => (200, 5000, 0.02),
        Mode::Full => (1000, 100_000, 0.0342),
    };
    let law = hertz_tsuji()?;
    let mut w = no_gravity(vec![material(1e7, 0.3, 2500.0, 1.0, 0.0)], law)?;
    for wall in e(Wall::box_inside(Vec3::zeros(), Vec3::repeat(l), 0))? {
        e(w.add_wall(wall))?;
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::repeat(l),
    };
    let placed = e(insert_random(
        &region,
        &SizeDistribution::Constant(2e-3),
        Target::Count(n),
        &[],
        3,
        10_000_000,
    ))?;
    e(add_placed(&mut w, &placed, 0))?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        );
    }
    let dt = 0.5 * w.step_limits().stable;
    e(w.set_time_step(dt, SubCycling::Refuse))?;
    e(w.step())?;
    let e0 = w.kinetic_energy() + w.elastic_energy();
    let mut worst = 0.0f64;
    for k in 0..steps {
        e(w.step())?;
        if k % 50 == 0 {
            worst = worst.max((w.kinetic_energy() + w.elastic_energy() - e0).abs() / e0);
        }
    }
    Ok(Outcome {
        metrics: vec![
            Metric::new(
                Kind::Conservation,
                "energy-rel-drift-max",
                worst,
                "1",
                "velocity Verlet, elastic Hertz, e = 1, mu = 0",
            )
            .reference(0.0)
            .upper(1e-4),
            Metric::info("particles", n as f64, "1", "setup"),
            Metric::info("steps", steps as f64, "1", "setup"),
        ],
        charts: Vec::new(),
    })
}

/// Pours `n` beads of 2.5 mm into an `l` × `l` box from a random loose insertion and
/// settles the bed; returns (interior solid fraction, largest speed (m/s), steps,
/// settled, step (s), bed top (m), kinetic energy per particle at the end (J)).
///
/// Softened glass E = 1e7 Pa (ν = 0.23, ρ = 2526 kg/m³): at the paper's 6e10 Pa the stable
/// step is about 1e-7 s and a settling run takes 10⁷ steps; at 1e7 Pa it is 1e-5 s. The
/// packing of a poured bed is set by friction and restitution, not by E, while the
/// overlap under the bed's weight stays small (about 2e-3 d at the floor here).
/// Restitution 0.5 (to settle in reasonable time) and friction μ = 0.3 (glass with some
/// roughness; μ = 0 would pack towards 0.64, μ → ∞ towards 0.55).
fn pour_and_settle(n: usize, l: f64, seed: u64, max_steps: usize) -> Result<[f64; 7], String> {
    use rand::{Rng, SeedableRng};
    use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random, settle};
    const D: f64 = 2.5e-3;
    let law = ContactLaw::hertz_mindlin();
    let table = e(MaterialTable::new(
        vec![material(1e7, 0.23, 2526.0, 0.5, 0.3)],
        law.damping,
    ))?;
    let mut w = e(World::new(table, law, WorldParams::default()))?;
    // Random sequential addition at φ = 0.3, the loose "rain" the bed is poured from.
    let vol = n as f64 * std::f64::consts::PI / 6.0 * D.powi(3);
    let h_ins = vol / (0.3 * l * l);
    for wall in e(Wall::box_inside(
        Vec3::zeros(),
        Vec3::new(l, l, 1.2 * h_ins),
        0,
    ))? {
        e(w.add_wall(wall))?;
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::new(l, l, h_ins),
    };
    let placed = e(insert_random(
        &region,
        &SizeDistribution::Constant(D),
        Target::Count(n),
        &[],
        seed,
        100_000_000,
    ))?;
    e(add_placed(&mut w, &placed, 0))?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, 0.0) * 0.1;
    }
    let dt = w.step_limits().stable;
    e(w.set_time_step(dt, SubCycling::Refuse))?;
    // 3e-15 J a particle: an r.m.s. speed of 1.7e-5 m/s for a 2.5 mm glass bead. The
    // bed does not come fully to rest: after 400,000 steps (4 s) of the quick pour its
    // kinetic energy was 2.6e-15 J with one kernel, 2.3e-14 J and 3.3e-14 J with kernels
    // that differ from it by round-off only, and 1.7e-14 J with tangential damping
    // (c_t = 0.93 c_n, LIGGGHTS's default). The threshold therefore only ends the run
    // early when it can; the case gates on the project's bound on the largest speed
    // (1.2e-4 to 6.8e-4 m/s in those runs).
    let rep = e(settle(&mut w, 3e-15, 200, max_steps))?;
    let p = w.particles();
    let v_max = p.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    let top = p.positions().iter().map(|x| x.z).fold(0.0, f64::max);
    // The interior: 2 d from the side walls and the floor, and from the top bead's centre.
    let lo = Vec3::repeat(2.0 * D);
    let hi = Vec3::new(l - 2.0 * D, l - 2.0 * D, top - 2.0 * D);
    // φ = Σ V(sphere ∩ box) / V(box), each sphere's share exact (closed form, Strobl et
    // al. 2016), so the walls cut no bead by an approximation.
    let solid: f64 = p
        .positions()
        .iter()
        .zip(p.radii())
        .map(|(c, &r)| sluice_mesh::sphere_box_volume(*c, r, lo, hi))
        .sum();
    let phi = solid / (hi - lo).product();
    Ok([
        phi,
        v_max,
        rep.steps as f64,
        if rep.settled { 1.0 } else { 0.0 },
        dt,
        top,
        rep.kinetic_energy_per_particle,
    ])
}

fn packing(mode: Mode) -> Result<Outcome, String> {
    const D: f64 = 2.5e-3;
    let (n, l) = match mode {
        Mode::Quick => (2000, 10.0 * D),
        Mode::Full => (10_000, 20.0 * D),
    };
    // Quick: the energy of the 2,000-bead pour levels off near 4e-14 J by 150,000 steps
    // (largest speed 2.9e-4 m/s; 1.3e-4 at 250,000, 1.9e-4 at 400,000), so 200,000 steps
    // decide the at-rest test with a margin of about 5 and save a minute of CI.
    let max_steps = match mode {
        Mode::Quick => 200_000,
        Mode::Full => 400_000,
    };
    let t0 = std::time::Instant::now();
    let [phi, v_max, steps, settled, dt, top, ke] = pour_and_settle(n, l, 1, max_steps)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let src = "random packings of equal frictional spheres: 0.58 (loose) to 0.64 (close), Scott & Kilgour 1969; Silbert et al. 2002; Song, Wang & Makse 2008";
    Ok(Outcome {
        metrics: vec![
            Metric::new(Kind::Reference, "interior-solid-fraction", phi, "1", src)
                .lower(0.58)
                .upper(0.64),
            Metric::new(
                Kind::Reference,
                "max-speed-after-settling",
                v_max,
                "m/s",
                "at rest: every speed below 1e-3 m/s",
            )
            .upper(1e-3),
            // The settling run's own stopping rule, reported but not gated: the project's
            // at-rest criterion is the largest speed above, and whether the energy ends a
            // little above or below 3e-15 J depends on round-off (see pour_and_settle).
            Metric::info(
                "settled",
                settled,
                "1",
                "1 when the kinetic energy per particle fell below 3e-15 J within 400,000 steps (quick: 200,000)",
            ),
            Metric::info(
                "kinetic-energy-per-particle",
                ke,
                "J",
                "at the end of the settling run",
            ),
            Metric::info("particles", n as f64, "1", "setup"),
            Metric::info("steps", steps, "1", "E = 1e7 Pa, e = 0.5, mu = 0.3"),
            Metric::info("time-step", dt, "s", "stable step of the softened glass"),
            Metric::info(
                "bed-height",
                top / D,
                "d",
                "top bead centre over the diameter",
            ),
            Metric::info("wall-time", wall_s, "s", "pour and settle, this machine"),
        ],
        charts: Vec::new(),
    })
}

//! Verification cases of sluice-dem: Hertz normal impact, oblique impact against
//! rigid-body Coulomb theory, and energy conservation of an elastic gas.

use crate::registry::{Case, Metric, Mode, Outcome};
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

/// One head-on impact at relative speed `v`: (contact time, peak overlap, rebound ratio,
/// theory contact time, theory peak overlap).
fn impact(e_mod: f64, v: f64, rest: f64, wall: bool) -> Result<[f64; 5], String> {
    const R: f64 = 1.25e-3;
    const RHO: f64 = 2526.0;
    const NU: f64 = 0.23;
    let glass = material(e_mod, NU, RHO, rest, 0.0);
    let law = e(ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::None,
        RollingModel::None,
    ))?;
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
        Metric::new("contact-time-rel-error-max", tc_err, "1", src)
            .reference(0.0)
            .upper(0.01),
        Metric::new("max-overlap-rel-error-max", d_err, "1", src)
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
    let src = "rigid-body Coulomb theory, refdata/oblique_impact_rigid_body_theory.csv (Chung & Ooi 2011 Test 4)";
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
            Metric::new("tangential-restitution-rel-error-max", et, "1", src).reference(0.0).upper(0.02),
            Metric::new("spin-rel-error-max", om, "1", src).reference(0.0).upper(0.02),
            Metric::new("rebound-angle-rel-error-max", ang, "1", src).reference(0.0).upper(0.02),
            Metric::new(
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
    let law = e(ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::None,
        RollingModel::None,
    ))?;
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

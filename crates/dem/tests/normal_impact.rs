//! `dem/normal-impact`: sphere–wall and sphere–sphere Hertz impacts against theory
//! (Johnson 1985 §11.4; analytic values as in tests/data/hertz_impact_chung_ooi_tests_analytical.csv).

mod common;
use common::*;
use sluice_dem::timestep::{hertz_contact_time, hertz_max_overlap};
use sluice_dem::*;

const R: f64 = 1.25e-3;
const RHO: f64 = 2526.0;
const NU: f64 = 0.23;

struct Impact {
    contact_time: f64,
    max_overlap: f64,
    restitution: f64,
}

/// Runs one head-on impact at relative speed `v`; `wall` = sphere on a rigid plane, else two
/// equal spheres. Step t_c/1000 (the interpolated contact start/end then carry < 0.1 %
/// error). Returns the measured contact time, peak overlap and rebound ratio.
fn impact(e_mod: f64, v: f64, e: f64, wall: bool) -> (Impact, f64, f64) {
    let glass = mat(e_mod, NU, RHO, e, 0.0);
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..glass
    };
    let mut w = world(vec![glass, rigid], hertz_frictionless());
    let gap = 1e-7;
    let m = RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (m_star, r_star, e_star);
    if wall {
        w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1).unwrap())
            .unwrap();
        let spec = ParticleSpec {
            velocity: Vec3::new(0.0, 0.0, -v),
            ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R + gap), R, 0)
        };
        w.add_particle(spec).unwrap();
        (m_star, r_star, e_star) = (m, R, e_mod / (1.0 - NU * NU));
    } else {
        for s in [-1.0, 1.0] {
            let spec = ParticleSpec {
                velocity: Vec3::new(0.0, 0.0, -s * 0.5 * v),
                ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, s * (R + 0.5 * gap)), R, 0)
            };
            w.add_particle(spec).unwrap();
        }
        (m_star, r_star, e_star) = (0.5 * m, 0.5 * R, e_mod / (2.0 * (1.0 - NU * NU)));
    }
    let tc = hertz_contact_time(m_star, r_star, e_star, v);
    let dmax = hertz_max_overlap(m_star, r_star, e_star, v);
    let h = tc / 1000.0;
    w.set_time_step(h, SubCycling::Refuse).unwrap();
    let overlap = |w: &World| {
        let p = w.particles().positions();
        if wall {
            R - p[0].z
        } else {
            2.0 * R - (p[1] - p[0]).norm()
        }
    };
    let rel_speed = |w: &World| {
        let v = w.particles().velocities();
        if wall { v[0].z } else { v[0].z - v[1].z }
    };
    let (mut t_in, mut t_out, mut peak) = (None, None, 0.0f64);
    let mut prev = overlap(&w);
    for _ in 0..20_000 {
        w.step().unwrap();
        let d = overlap(&w);
        let t = w.time();
        if prev <= 0.0 && d > 0.0 && t_in.is_none() {
            t_in = Some(t - h + h * (-prev) / (d - prev));
        }
        if prev > 0.0 && d <= 0.0 && t_in.is_some() {
            t_out = Some(t - h + h * prev / (prev - d));
            break;
        }
        peak = peak.max(d);
        prev = d;
    }
    // Run a few more steps clear of the contact, then read the rebound.
    w.run(10).unwrap();
    let restitution = rel_speed(&w).abs() / v;
    let got = Impact {
        contact_time: t_out.unwrap() - t_in.unwrap(),
        max_overlap: peak,
        restitution,
    };
    (got, tc, dmax)
}

#[test]
fn elastic_contact_time_and_overlap_match_hertz_within_one_percent() {
    for e_mod in [6e10, 1e7] {
        for v in [0.1, 1.0, 3.0] {
            for wall in [true, false] {
                let (got, tc, dmax) = impact(e_mod, v, 1.0, wall);
                let et = (got.contact_time - tc).abs() / tc;
                let ed = (got.max_overlap - dmax).abs() / dmax;
                eprintln!(
                    "FIG normal E={e_mod} v={v} wall={wall} tc_err={et:.2e} dmax_err={ed:.2e}"
                );
                assert!(
                    et <= 0.01,
                    "E={e_mod} v={v} wall={wall}: t_c {:.4e} vs {tc:.4e} ({et:.2e})",
                    got.contact_time
                );
                assert!(
                    ed <= 0.01,
                    "E={e_mod} v={v} wall={wall}: δmax {:.4e} vs {dmax:.4e} ({ed:.2e})",
                    got.max_overlap
                );
                assert!(
                    (got.restitution - 1.0).abs() < 1e-3,
                    "elastic rebound {}",
                    got.restitution
                );
            }
        }
    }
}

#[test]
fn rebound_restitution_matches_prescribed_e() {
    // Tsuji damping with the exact α makes e independent of speed and stiffness.
    for e in [0.3, 0.6, 0.9, 0.97] {
        for (e_mod, v) in [(6e10, 1.0), (1e7, 0.1), (1e7, 3.0)] {
            for wall in [true, false] {
                let (got, _, _) = impact(e_mod, v, e, wall);
                eprintln!(
                    "FIG rest e={e} E={e_mod} v={v} wall={wall} got={:.5}",
                    got.restitution
                );
                assert!(
                    (got.restitution - e).abs() <= 0.005,
                    "e = {e}, E = {e_mod}, v = {v}, wall = {wall}: measured {}",
                    got.restitution
                );
            }
        }
    }
}

#[test]
fn chung_ooi_reference_values_reproduced_by_theory_functions() {
    // The analytic helpers reproduce the refdata table (4 significant digits).
    let rows = csv_rows(include_str!(
        "data/hertz_impact_chung_ooi_tests_analytical.csv"
    ));
    for r in rows {
        let f = |k: usize| r[k].parse::<f64>().unwrap();
        let (v, es, rs, ms) = (f(6), f(7), f(8), f(9));
        let dmax = hertz_max_overlap(ms, rs, es, v) * 1e6;
        let tc = hertz_contact_time(ms, rs, es, v) * 1e6;
        assert!(
            (dmax - f(10)).abs() / f(10) < 2e-4,
            "{}: δmax {dmax} vs {}",
            r[0],
            f(10)
        );
        assert!(
            (tc - f(12)).abs() / f(12) < 2e-4,
            "{}: t_c {tc} vs {}",
            r[0],
            f(12)
        );
    }
}

#[test]
fn unlike_beads_collide_with_their_pair_modulus() {
    // Two materials in one world, so the vector law reads the pair properties lane by
    // lane: a stiff and a soft bead of equal size and density meet head-on; the contact
    // time must be Hertz's with E* = 1/((1 − ν²)/E_1 + (1 − ν²)/E_2) within 1 %, where
    // the stiff pair's E* would shorten it 25-fold.
    let (e1, e2, v, gap) = (6e10, 1e7, 1.0, 1e-7);
    let mut w = world(
        vec![mat(e1, NU, RHO, 1.0, 0.0), mat(e2, NU, RHO, 1.0, 0.0)],
        ContactLaw::hertz_mindlin(),
    );
    for (s, material) in [(-1.0, 0), (1.0, 1)] {
        let spec = ParticleSpec {
            velocity: Vec3::new(0.0, 0.0, -s * 0.5 * v),
            ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, s * (R + 0.5 * gap)), R, material)
        };
        w.add_particle(spec).unwrap();
    }
    let m = RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let e_star = 1.0 / ((1.0 - NU * NU) / e1 + (1.0 - NU * NU) / e2);
    let tc = hertz_contact_time(0.5 * m, 0.5 * R, e_star, v);
    let h = (tc / 1000.0).min(w.step_limits().stable);
    w.set_time_step(h, SubCycling::Refuse).unwrap();
    let overlap = |w: &World| {
        let p = w.particles().positions();
        2.0 * R - (p[1] - p[0]).norm()
    };
    let (mut t_in, mut t_out) = (None, None);
    let mut prev = overlap(&w);
    for _ in 0..100_000 {
        w.step().unwrap();
        let (d, t) = (overlap(&w), w.time());
        if prev <= 0.0 && d > 0.0 && t_in.is_none() {
            t_in = Some(t - h + h * (-prev) / (d - prev));
        }
        if prev > 0.0 && d <= 0.0 && t_in.is_some() {
            t_out = Some(t - h + h * prev / (prev - d));
            break;
        }
        prev = d;
    }
    let got = t_out.unwrap() - t_in.unwrap();
    let err = (got - tc).abs() / tc;
    eprintln!("FIG unlike beads t_c {got:.4e} vs {tc:.4e} ({err:.2e})");
    assert!(err <= 0.01, "t_c {got:.4e} against Hertz {tc:.4e}");
}

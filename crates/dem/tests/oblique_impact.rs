//! `dem/oblique-impact`: a sphere on a rigid wall at incident angles 0–80° (Chung & Ooi 2011
//! Test 4: aluminium oxide, R = 2.5 mm, |v| = 3.9 m/s, μ = 0.092, e = 0.98) against
//! rigid-body Coulomb theory (tests/data/oblique_impact_rigid_body_theory.csv; Maw, Barber &
//! Fawcett 1976; Thornton, Cummins & Cleary 2013).

mod common;
use common::*;
use sluice_dem::timestep::hertz_contact_time;
use sluice_dem::*;

const R: f64 = 2.5e-3;
const V: f64 = 3.9;
const MU: f64 = 0.092;
const EN: f64 = 0.98;

/// (tangential restitution v_t'/v_t, spin ω (rad/s), rebound angle of the centre (deg)).
fn oblique(theta_deg: f64) -> (f64, f64, f64) {
    let alox = mat(3.8e11, 0.23, 4000.0, EN, MU);
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..alox
    };
    let mut w = world(vec![alox, rigid], ContactLaw::hertz_mindlin());
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1).unwrap())
        .unwrap();
    let th = theta_deg.to_radians();
    let v_in = Vec3::new(V * th.sin(), 0.0, -V * th.cos());
    let spec = ParticleSpec {
        velocity: v_in,
        ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R + 1e-7), R, 0)
    };
    w.add_particle(spec).unwrap();
    let m = 4000.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = hertz_contact_time(m, R, 3.8e11 / (1.0 - 0.23f64.powi(2)), V * th.cos());
    w.set_time_step(tc / 400.0, SubCycling::Refuse).unwrap();
    // Contact lasts ~400 steps; run until clearly separated.
    let mut touched = false;
    for _ in 0..5000 {
        w.step().unwrap();
        let z = w.particles().positions()[0].z;
        touched |= z < R;
        if touched && z > R + 1e-6 {
            break;
        }
    }
    let v = w.particles().velocities()[0];
    let om = w.particles().angular_velocities()[0];
    let e_t = if v_in.x != 0.0 {
        v.x / v_in.x
    } else {
        f64::NAN
    };
    (e_t, om.y, (v.x / v.z).atan().to_degrees())
}

#[test]
fn sliding_regime_matches_rigid_body_theory_within_two_percent() {
    let rows = csv_rows(include_str!("data/oblique_impact_rigid_body_theory.csv"));
    for r in rows.iter().filter(|r| r[1] == "sliding") {
        let theta: f64 = r[0].parse().unwrap();
        if theta > 80.0 {
            continue;
        }
        let (e_t, omega, angle) = oblique(theta);
        let (e_ref, om_ref, ang_ref): (f64, f64, f64) = (
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
            r[4].parse().unwrap(),
        );
        eprintln!(
            "FIG oblique θ={theta} e_t={e_t:.5}/{e_ref} ω={omega:.2}/{om_ref} angle={angle:.3}/{ang_ref}"
        );
        assert!(
            (e_t - e_ref).abs() / e_ref <= 0.02,
            "θ={theta}: e_t {e_t} vs {e_ref}"
        );
        assert!(
            (omega - om_ref).abs() / om_ref <= 0.02,
            "θ={theta}: ω {omega} vs {om_ref}"
        );
        assert!(
            (angle - ang_ref).abs() / ang_ref <= 0.02,
            "θ={theta}: rebound {angle} vs {ang_ref}"
        );
    }
}

#[test]
fn transition_to_gross_sliding_at_theory_angle() {
    // Rigid theory: for θ ≥ θ* = atan(7/2 μ (1 + e)) = 32.52° the sphere slides throughout
    // and v_t'/v_t = 1 − μ(1 + e)/tan θ; below θ* sliding stops. We scan a 0.25° grid and
    // take the first angle from which the simulated e_t follows the sliding formula within
    // 0.1 % (the sliding-branch agreement above is ≤ 1e-5). Measured: 29.0°. Tangential
    // elasticity (Mindlin) lets the contact keep sliding below the rigid θ* (Maw, Barber &
    // Fawcett 1976, Wear 38:101; Thornton et al. 2013, Fig. 6), so the window is one-sided:
    // [0.85 θ*, θ*]. A rigid-body 2 % match is not expected from a compliant model.
    let theta_star = (3.5 * MU * (1.0 + EN)).atan().to_degrees();
    let mut found = None;
    let mut theta: f64 = 34.0;
    while theta >= 26.0 {
        let (e_t, _, _) = oblique(theta);
        let sliding = 1.0 - MU * (1.0 + EN) / theta.to_radians().tan();
        eprintln!("FIG scan θ={theta} e_t={e_t:.5} sliding={sliding:.5}");
        if (e_t - sliding).abs() / sliding > 1e-3 {
            break;
        }
        found = Some(theta);
        theta -= 0.25;
    }
    let found = found.expect("sliding at 34°");
    eprintln!("FIG transition at {found} deg (theory {theta_star:.3})");
    assert!(
        found <= theta_star && found >= 0.85 * theta_star,
        "transition at {found}°, θ* = {theta_star:.2}°"
    );
}

#[test]
fn normal_incidence_gives_no_spin() {
    let (_, omega, angle) = oblique(0.0);
    assert!(omega.abs() < 1e-9 && angle.abs() < 1e-9);
}

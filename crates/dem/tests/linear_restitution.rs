//! `dem/linear-restitution`: sphere–wall impacts with the linear spring and the linear
//! dashpot rebound at the chosen restitution e (the ζ of the force clipped at zero; the
//! textbook ζ = −ln e/√(π² + ln² e) would give 0.397 for e = 0.3), for any speed and
//! stiffness, since the linear oscillator has no amplitude scale.

mod common;
use common::*;
use sluice_dem::contact::damping::{linear_restitution, linear_zeta, linear_zeta_noattr};
use sluice_dem::*;

const R: f64 = 1.25e-3;
const RHO: f64 = 2526.0;

/// Rebound ratio of a sphere dropped at speed `v` on a rigid plane with spring `k` (N/m)
/// and restitution `e`, at a step of a thousandth of the undamped contact time.
fn rebound(k: f64, v: f64, e: f64) -> f64 {
    let bead = mat(1e7, 0.23, RHO, e, 0.0);
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..bead
    };
    let law = ContactLaw::new(
        NormalModel::Linear { stiffness: k },
        DampingModel::LinearViscous,
        TangentialModel::None,
        RollingModel::None,
    )
    .unwrap();
    let mut w = world(vec![bead, rigid], law);
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1).unwrap())
        .unwrap();
    let spec = ParticleSpec {
        velocity: Vec3::new(0.0, 0.0, -v),
        ..ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R + 1e-7), R, 0)
    };
    w.add_particle(spec).unwrap();
    let m = RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let tc = std::f64::consts::PI * (m / k).sqrt();
    w.set_time_step(tc / 1000.0, SubCycling::Allow).unwrap();
    let mut touched = false;
    for _ in 0..20_000 {
        w.step().unwrap();
        let z = w.particles().positions()[0].z;
        touched |= z < R;
        if touched && z > R {
            break;
        }
    }
    assert!(touched, "the sphere never reached the wall");
    // A few steps clear of the wall, then read the rebound.
    w.run(10).unwrap();
    w.particles().velocities()[0].z / v
}

#[test]
fn linear_dashpot_rebound_restitution_matches_prescribed_e() {
    for e in [0.3, 0.6, 0.9] {
        for (k, v) in [(1e3, 0.1), (1e3, 1.0), (1e5, 1.0)] {
            let got = rebound(k, v, e);
            eprintln!("FIG linear-rest e={e} k={k} v={v} got={got:.5}");
            assert!(
                (got - e).abs() <= 0.005,
                "e = {e}, k = {k}, v = {v}: measured {got}"
            );
        }
    }
}

#[test]
fn clipped_zeta_gives_e_back_and_differs_from_the_unclipped_formula() {
    for e in [0.1, 0.3, 0.6, 0.9, 0.99] {
        let zeta = linear_zeta_noattr(e);
        assert!((linear_restitution(zeta) - e).abs() < 1e-9, "e = {e}");
        // Clipping ends the contact early, before the dashpot has taken its share, so
        // more damping is needed than the formula's.
        let formula = linear_zeta(e);
        assert!(zeta > formula, "e = {e}: ζ {zeta} vs {formula}");
    }
    // The unclipped formula, run with the clipped force, overshoots e (analytic solution
    // of the clipped oscillator: 0.39714 at e = 0.3).
    assert!((linear_restitution(linear_zeta(0.3)) - 0.39714).abs() < 1e-4);
    assert_eq!(linear_zeta_noattr(1.0), 0.0);
}

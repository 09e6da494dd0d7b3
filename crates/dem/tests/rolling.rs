//! Rolling resistance: a solid sphere rolling without slip on a plane under the
//! constant-torque model decelerates at a = (5/7) μ_r g.
//!
//! With v = ω R, friction F (backwards) and the rolling torque M = μ_r R F_n = μ_r R m g
//! (R* = R against a wall): m dv/dt = −F and I dω/dt = F R − M. Eliminating F with
//! dω/dt = (dv/dt)/R and I = (2/5) m R² gives (7/5) m dv/dt = −M/R, so
//! dv/dt = −(5/7) μ_r g.

mod common;
use common::*;
use sluice_dem::*;

#[test]
fn rolling_sphere_decelerates_at_five_sevenths_mu_r_g() {
    let (r, mu_r, g) = (1.25e-3, 0.1, 9.81);
    let bead = Material {
        rolling_friction: mu_r,
        ..mat(1e7, 0.23, 2526.0, 0.5, 0.5)
    };
    let wall = Material {
        youngs_modulus: f64::INFINITY,
        ..bead
    };
    let law = ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::Mindlin { damping_ratio: 0.0 },
        RollingModel::ConstantTorque,
    )
    .unwrap();
    let table = MaterialTable::new(vec![bead, wall], law.damping).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1).unwrap())
        .unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::new(0.0, 0.0, r), r, 0))
        .unwrap();
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    // Let it sink to its static overlap, then set it rolling along x at 0.1 m/s.
    w.run(3000).unwrap();
    let v0 = 0.1;
    w.particles_mut().velocities_mut()[0] = Vec3::new(v0, 0.0, 0.0);
    w.particles_mut().angular_velocities_mut()[0] = Vec3::new(0.0, v0 / r, 0.0);
    w.run(200).unwrap();
    let (t1, v1) = (w.time(), w.particles().velocities()[0].x);
    let steps = (0.05 / dt) as usize;
    w.run(steps).unwrap();
    let (t2, v2) = (w.time(), w.particles().velocities()[0].x);
    let a = (v1 - v2) / (t2 - t1);
    let want = 5.0 / 7.0 * mu_r * g;
    assert!(v2 > 0.0, "stopped early: {v2}");
    // Still rolling without slip.
    let om = w.particles().angular_velocities()[0].y;
    assert!((om * r - v2).abs() < 1e-3 * v0, "slip {} vs {v2}", om * r);
    assert!((a - want).abs() < 0.01 * want, "a = {a}, want {want}");
}

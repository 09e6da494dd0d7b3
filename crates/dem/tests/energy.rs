//! `dem/energy`: elastic frictionless spheres in a box conserve KE + Hertz elastic energy.

mod common;
use common::*;
use rand::{Rng, SeedableRng};
use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random};
use sluice_dem::*;

#[test]
fn elastic_frictionless_gas_conserves_energy() {
    // 200 spheres, e = 1, μ = 0, no gravity, 5000 steps at half the stable step. Velocity
    // Verlet is symplectic: the energy error oscillates with O(h²) during contacts and
    // does not drift. At half the stable step (about 50 steps a contact) that error is of
    // order (1/50)² = 4e-4 of the energy of the pairs in contact, a few of the 200
    // spheres at a time, so it stays below 1e-4 of the total; a first-order scheme would
    // gain or lose O(1/50) of each colliding pair's energy per collision, and the
    // hundreds of collisions of the run would carry it far past 1e-4.
    let law = ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::Tsuji,
        TangentialModel::None,
        RollingModel::None,
    )
    .unwrap();
    let table = MaterialTable::new(vec![mat(1e7, 0.3, 2500.0, 1.0, 0.0)], law.damping).unwrap();
    let mut w = World::new(
        table,
        law,
        WorldParams {
            gravity: Vec3::zeros(),
            ..Default::default()
        },
    )
    .unwrap();
    let l = 0.02;
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::repeat(l), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::repeat(l),
    };
    let placed = insert_random(
        &region,
        &SizeDistribution::Constant(2e-3),
        Target::Count(200),
        &[],
        3,
        100_000,
    )
    .unwrap();
    add_placed(&mut w, &placed, 0).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        );
    }
    let dt = 0.5 * w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    w.step().unwrap();
    let e0 = w.kinetic_energy() + w.elastic_energy();
    let mut worst: f64 = 0.0;
    let mut contacts = 0;
    for k in 0..5000 {
        w.step().unwrap();
        if k % 50 == 0 {
            let e = w.kinetic_energy() + w.elastic_energy();
            worst = worst.max((e - e0).abs() / e0);
            contacts += w.contact_count();
        }
    }
    eprintln!("FIG energy drift {worst:.3e} (dt {dt:.3e}, contacts sampled {contacts})");
    assert!(
        contacts > 20,
        "too few collisions ({contacts}) for the test to mean anything"
    );
    assert!(worst <= 1e-4, "relative energy drift {worst:e}");
}

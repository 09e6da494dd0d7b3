//! Regression tests, each named after what broke.

use sluice_dem::*;

/// `World::elastic_energy` indexed the wall lists before the first step had built them
/// (found by the `sluice run` diagnostics, which write the energies at t = 0).
#[test]
fn energies_before_the_first_step_do_not_panic() {
    let law = ContactLaw::hertz_mindlin();
    let materials = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
    let mut world = World::new(materials, law, WorldParams::default()).unwrap();
    for w in Wall::box_inside(Vec3::zeros(), Vec3::new(0.02, 0.02, 0.02), 0).unwrap() {
        world.add_wall(w).unwrap();
    }
    // Resting on the floor with an overlap of 1 µm (well under the 5 % start limit).
    let r = 1.25e-3;
    world
        .add_particle(ParticleSpec::at_rest(Vec3::new(0.01, 0.01, r - 1e-6), r, 0))
        .unwrap();
    let e0 = world.elastic_energy();
    assert!(e0.is_finite() && e0 >= 0.0, "{e0}");
    assert_eq!(world.contact_count(), 0);
    assert!(world.kinetic_energy() == 0.0);
    let dt = world.step_limits().stable;
    world.set_time_step(dt, SubCycling::Refuse).unwrap();
    world.step().unwrap();
    // Once listed, the floor contact stores Hertz energy 8/15 E* √R δ^{5/2} > 0.
    assert!(world.elastic_energy() > 0.0);
}

//! Wall contacts: how many particles touch each wall and the force they exert on it.

use sluice_dem::*;

/// A bead of 1.25 mm radius (E softened to 1e7 Pa so that the step is large, e = 0.3 so
/// that it settles quickly, no friction) released touching the floor of a box.
fn bead_on_floor() -> (World, f64) {
    let law = ContactLaw::hertz_mindlin();
    let bead = Material {
        youngs_modulus: 1e7,
        restitution: 0.3,
        sliding_friction: 0.0,
        ..Material::glass()
    };
    let table = MaterialTable::for_law(vec![bead], &law).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::new(0.01, 0.01, 0.01), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    let r = 1.25e-3;
    w.add_particle(ParticleSpec::at_rest(Vec3::new(0.005, 0.005, r), r, 0))
        .unwrap();
    (w, r)
}

#[test]
fn a_bead_resting_on_the_floor_presses_it_with_its_weight() {
    let (mut w, r) = bead_on_floor();
    assert!(
        w.wall_contacts().iter().all(|c| c.count == 0),
        "nothing listed before a step"
    );
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    // The Hertz contact of a resting bead oscillates at about the contact time (tens of
    // steps) and e = 0.3 removes 91 % of its energy a period: 20,000 steps (hundreds of
    // periods) leave it at rest to round-off.
    w.run(20_000).unwrap();
    let contacts = w.wall_contacts();
    assert_eq!(contacts.len(), 6);
    let floor = contacts[4];
    assert_eq!(floor.count, 1, "{contacts:?}");
    assert!(
        contacts
            .iter()
            .enumerate()
            .all(|(k, c)| k == 4 || *c == WallContacts::default()),
        "only the floor (the fifth wall, min z) is touched: {contacts:?}"
    );
    let p = w.particles();
    let weight = p.masses()[0] * 9.81;
    // At rest the contact force balances gravity; what is left of the oscillation is the
    // bead's acceleration, bounded by its speed over the step.
    let v = p.velocities()[0].norm();
    assert!(v < 1e-9, "settled: v = {v:e} m/s");
    let residual = p.masses()[0] * v / dt;
    let want = Vec3::new(0.0, 0.0, -weight);
    assert!(
        (floor.force - want).norm() <= residual + 1e-12 * weight,
        "floor load {:?} against m g = {weight:e} N (residual {residual:e} N)",
        floor.force
    );
    // And it is the Hertz force at the bead's overlap, F = (4/3) E* √R δ^{3/2}, with
    // 1/E* = 2(1 − ν²)/E for a floor of the bead's own material (the dashpot adds c_n v,
    // below 1e-12 of it at this speed; 1e-9 leaves room for the δ = R − z cancellation,
    // 1e-16 R/δ ≈ 1e-13).
    let delta = r - p.positions()[0].z;
    let e_star = 1e7 / (2.0 * (1.0 - 0.23f64 * 0.23));
    let hertz = 4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5);
    assert!(
        (floor.force.z + hertz).abs() <= 1e-9 * hertz,
        "load {:e} N against Hertz {hertz:e} N at δ = {delta:e} m",
        -floor.force.z
    );
    // The bead's contact force (walls included) is minus the load on the floor.
    assert!((p.contact_forces()[0] + floor.force).norm() <= 1e-9 * weight);
    assert_eq!(w.contact_count(), 0, "no particle pair touches");
}

//! `World::save_state` / `World::restore_state`: a world restored from a saved state
//! continues bit for bit as the world it was saved from (the result of the same
//! operations in the same order, so the tolerance is zero), through re-sorts of the
//! storage and list rebuilds after the restore, with contact springs, wall springs,
//! fluid terms and the wet-collision model carried; a state of another particle set is
//! refused with the reason.

use sluice_dem::*;

/// A soft bed of `n` spheres (sizes and places drawn with `seed`) dropped from the lowest 2 cm of a 2 cm box with Hertz–Mindlin contacts, at
/// the stable step; `fluid` gives every sphere a drag towards a slow upward stream.
fn bed(n: usize, fluid: bool, seed: u64) -> World {
    let law = ContactLaw::hertz_mindlin();
    let soft = Material {
        youngs_modulus: 1e7,
        poisson_ratio: 0.3,
        density: 2500.0,
        restitution: 0.5,
        sliding_friction: 0.3,
        rolling_friction: 0.0,
    };
    let table = MaterialTable::new(vec![soft], law.damping).unwrap();
    let params = WorldParams {
        resort_interval: 2,
        ..WorldParams::default()
    };
    let mut world = World::new(table, law, params).unwrap();
    for w in Wall::box_inside(Vec3::zeros(), Vec3::new(0.02, 0.02, 0.04), 0).unwrap() {
        world.add_wall(w).unwrap();
    }
    let region = insert::Region::Box {
        min: Vec3::new(0.0, 0.0, 0.0),
        max: Vec3::new(0.02, 0.02, 0.02),
    };
    let beads = insert::insert_random(
        &region,
        &insert::SizeDistribution::Uniform {
            min: 2.5e-3,
            max: 3.5e-3,
        },
        insert::Target::Count(n),
        &[],
        seed,
        100_000,
    )
    .unwrap();
    insert::add_placed(&mut world, &beads, 0).unwrap();
    if fluid {
        let terms = world.fluid_terms_mut();
        terms.drag.iter_mut().for_each(|c| *c = 2e-4);
        terms
            .fluid_velocity
            .iter_mut()
            .for_each(|u| *u = Vec3::new(0.0, 0.0, 0.01));
        terms.added_mass.iter_mut().for_each(|m| *m = 5e-6);
    }
    let dt = world.step_limits().stable;
    world.set_time_step(dt, SubCycling::Refuse).unwrap();
    world
}

/// Every bit of the state a step leaves, by storage index.
fn bits(w: &World) -> Vec<u64> {
    let p = w.particles();
    let mut v = vec![w.time().to_bits(), w.steps()];
    v.extend(p.ids());
    for a in [
        p.positions(),
        p.velocities(),
        p.angular_velocities(),
        p.contact_forces(),
        p.contact_torques(),
        p.fluid_impulse(),
    ] {
        v.extend(a.iter().flat_map(|x| [x.x, x.y, x.z]).map(f64::to_bits));
    }
    v.extend(
        w.neighbour_list()
            .histories()
            .iter()
            .flat_map(|x| [x.x, x.y, x.z])
            .map(f64::to_bits),
    );
    v
}

#[test]
fn a_restored_world_continues_bit_for_bit() {
    for fluid in [false, true] {
        let mut whole = bed(80, fluid, 7);
        whole.run(8_000).unwrap();
        let saved = whole.save_state();
        // The bed has settled into contact: the springs and the order carry history.
        assert!(
            whole.contact_count() > 20,
            "{} contacts",
            whole.contact_count()
        );
        let builds = whole.neighbour_list().builds();

        let mut restored = bed(80, fluid, 7);
        restored.restore_state(&saved).unwrap();
        assert_eq!(
            bits(&restored),
            bits(&whole),
            "just restored (fluid {fluid})"
        );
        whole.run(3000).unwrap();
        restored.run(3000).unwrap();
        assert!(
            whole.neighbour_list().builds() > builds + 1,
            "the lists were rebuilt and re-sorted after the save"
        );
        assert_eq!(
            bits(&restored),
            bits(&whole),
            "3000 steps on (fluid {fluid})"
        );
    }
}

#[test]
fn a_state_of_another_particle_set_is_refused() {
    let mut w = bed(40, false, 7);
    w.run(10).unwrap();
    let saved = w.save_state();
    let mut other = bed(39, false, 7);
    let msg = other.restore_state(&saved).unwrap_err().to_string();
    assert!(
        msg.contains("saved with 40 particles; this world has 39"),
        "{msg}"
    );
    let mut broken = saved.clone();
    broken.set_reals("position", vec![0.0; 5]);
    let msg = bed(40, false, 7)
        .restore_state(&broken)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("'position' has 5 entries; expected 120"),
        "{msg}"
    );
    // The same count drawn with another seed: other sizes, another particle set.
    let msg = bed(40, false, 8)
        .restore_state(&saved)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("was saved with radius"), "{msg}");
}

#[test]
fn a_world_restored_without_its_wet_model_takes_it_from_the_state() {
    // The saved world has the wet-collision model on, in water; the world restored is
    // built without it, as a coupling switches it on only at its first step.
    let wet = WetCollisions::legendre_2006();
    let mut whole = bed(80, true, 7);
    whole.set_wet_collisions(Some(wet)).unwrap();
    let f = whole.wet_fluid_mut();
    f.viscosity.iter_mut().for_each(|m| *m = 1e-3);
    f.density.iter_mut().for_each(|r| *r = 998.2);
    whole.run(8_000).unwrap();
    let saved = whole.save_state();
    let mut restored = bed(80, true, 7);
    restored.restore_state(&saved).unwrap();
    assert_eq!(restored.wet_collisions(), Some(&wet));
    // Switching the same model on again, as the coupling's next step does, changes
    // nothing.
    restored.set_wet_collisions(Some(wet)).unwrap();
    whole.run(3000).unwrap();
    restored.run(3000).unwrap();
    assert!(
        whole.contact_count() > 20,
        "{} contacts",
        whole.contact_count()
    );
    assert_eq!(bits(&restored), bits(&whole));
}

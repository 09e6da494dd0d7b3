//! Bad input gives typed errors, never a panic.

mod common;
use common::*;
use sluice_dem::*;

fn glass_world(policy: OverlapPolicy) -> World {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
    World::new(
        table,
        law,
        WorldParams {
            overlap_policy: policy,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn initial_overlap_above_five_percent_is_an_error_listing_the_pair() {
    let mut w = glass_world(OverlapPolicy::Error);
    let r = 1e-3;
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), r, 0))
        .unwrap();
    let b = w
        .add_particle(ParticleSpec::at_rest(
            Vec3::new(2.0 * r - 0.06 * r, 0.0, 0.0),
            r,
            0,
        ))
        .unwrap();
    // A pair at 4 % is accepted.
    w.add_particle(ParticleSpec::at_rest(
        Vec3::new(0.0, 0.0, 2.0 * r - 0.04 * r),
        r,
        0,
    ))
    .unwrap();
    w.set_time_step(1e-8, SubCycling::Refuse).unwrap();
    match w.step() {
        Err(DemError::InitialOverlap { count, first }) => {
            assert_eq!(count, 1);
            assert_eq!((first[0].0, first[0].1), (0, b));
            assert!((first[0].2 - 0.06).abs() < 1e-9);
        }
        other => panic!("expected InitialOverlap, got {other:?}"),
    }
}

#[test]
fn relax_policy_pushes_overlapping_pairs_apart() {
    let mut w = glass_world(OverlapPolicy::Relax { iterations: 100 });
    let r = 1e-3;
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), r, 0))
        .unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::new(1.5 * r, 0.0, 0.0), r, 0))
        .unwrap();
    w.set_time_step(1e-8, SubCycling::Refuse).unwrap();
    w.step().unwrap();
    let p = w.particles().positions();
    assert!((p[1] - p[0]).norm() > 2.0 * r * (1.0 - 0.05 * 0.5));
}

#[test]
fn particle_outside_a_wall_is_refused_when_added() {
    let mut w = glass_world(OverlapPolicy::Error);
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::repeat(0.01), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    // 0.02 − 0.01 = 0.01 m above the top plane (max z, the sixth wall).
    let spec = ParticleSpec::at_rest(Vec3::new(0.005, 0.005, 0.02), 1e-3, 0);
    match w.add_particle(spec) {
        Err(DemError::OutsideWall {
            id, wall, distance, ..
        }) => {
            assert_eq!(id, 0, "the id the particle would have had");
            assert_eq!(wall, 5, "the top plane (max z)");
            // 0.02 − 0.01 in floating point: exact to a unit in the last place.
            assert!((distance - 0.01).abs() < 1e-15, "distance {distance}");
        }
        other => panic!("expected OutsideWall, got {other:?}"),
    }
    assert!(w.particles().is_empty(), "the refused particle is not kept");
    // A wall that would leave an existing particle outside is refused the same way.
    let inside = ParticleSpec::at_rest(Vec3::new(0.005, 0.005, 0.005), 1e-3, 0);
    let id = w.add_particle(inside).unwrap();
    let ceiling = Wall::plane(Vec3::new(0.0, 0.0, 0.004), -Vec3::z(), 0).unwrap();
    match w.add_wall(ceiling) {
        Err(DemError::OutsideWall {
            id: got,
            wall,
            distance,
            ..
        }) => {
            assert_eq!(got, id);
            assert_eq!(wall, 6, "the index the wall would have had");
            assert!((distance - 0.001).abs() < 1e-15, "distance {distance}");
        }
        other => panic!("expected OutsideWall, got {other:?}"),
    }
    assert_eq!(w.walls().len(), 6, "the refused wall is not kept");
}

#[test]
fn a_cylinder_wall_reports_how_far_outside_a_centre_lies() {
    let cyl = Wall::cylinder_inside(Vec3::zeros(), Vec3::z(), 0.01, 0).unwrap();
    assert_eq!(cyl.distance_outside(&Vec3::new(0.005, 0.0, 1.0)), 0.0);
    // 0.013 − 0.01 from the axis, exact to rounding of the radial norm.
    let d = cyl.distance_outside(&Vec3::new(0.0, 0.013, -2.0));
    assert!((d - 0.003).abs() < 1e-15, "{d}");
}

#[test]
fn non_finite_values_stop_with_the_id_and_step() {
    let mut w = glass_world(OverlapPolicy::Error);
    assert!(matches!(
        w.add_particle(ParticleSpec::at_rest(
            Vec3::new(f64::NAN, 0.0, 0.0),
            1e-3,
            0
        )),
        Err(DemError::NonFinite {
            field: "position",
            ..
        })
    ));
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), 1e-3, 0))
        .unwrap();
    let id = w
        .add_particle(ParticleSpec::at_rest(Vec3::new(0.1, 0.0, 0.0), 1e-3, 0))
        .unwrap();
    w.set_time_step(1e-7, SubCycling::Refuse).unwrap();
    w.run(3).unwrap();
    // A coupling that hands over a NaN force.
    let i = w.particles().index_of(id).unwrap();
    w.external_forces_mut()[i] = Vec3::new(0.0, f64::INFINITY, 0.0);
    match w.step() {
        Err(DemError::NonFinite {
            id: got,
            field,
            step,
        }) => {
            assert_eq!((got, step), (id, 4));
            assert!(field == "velocity" || field == "position", "{field}");
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

#[test]
fn bad_parameters_and_keywords_are_errors() {
    assert!(matches!(
        ContactLaw::from_keywords("herz", "tsuji", "mindlin", "none", 0.0),
        Err(DemError::UnknownKeyword { kind: "normal", .. })
    ));
    assert!(matches!(
        ContactLaw::from_keywords("linear", "tsuji", "none", "none", 1e3),
        Err(DemError::Unsupported(_))
    ));
    assert!(
        ContactLaw::from_keywords("linear", "linear", "linear_history", "constant_torque", 1e3)
            .is_ok()
    );
    assert!(matches!(
        MaterialTable::new(vec![mat(1e7, 0.6, 1.0, 0.5, 0.0)], DampingModel::Tsuji),
        Err(DemError::InvalidParameter {
            name: "poisson_ratio",
            ..
        })
    ));
    assert!(matches!(
        MaterialTable::new(vec![mat(1e7, 0.3, 1.0, 0.0, 0.0)], DampingModel::Tsuji),
        Err(DemError::InvalidParameter {
            name: "restitution",
            ..
        })
    ));
    for (skin_fraction, contact_skin_fraction, name) in [
        (0.0, 0.1, "skin_fraction"),
        (0.2, 0.0, "contact_skin_fraction"),
        (0.2, 1.5, "contact_skin_fraction"),
        (0.2, f64::NAN, "contact_skin_fraction"),
    ] {
        let law = ContactLaw::hertz_mindlin();
        let table = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
        let params = WorldParams {
            skin_fraction,
            contact_skin_fraction,
            ..Default::default()
        };
        let err = World::new(table, law, params).unwrap_err();
        assert!(
            matches!(err, DemError::InvalidParameter { name: n, .. } if n == name),
            "{err}"
        );
    }
    let mut w = glass_world(OverlapPolicy::Error);
    assert!(matches!(
        w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), 1e-3, 3)),
        Err(DemError::UnknownMaterial(3))
    ));
    assert!(matches!(
        w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), -1.0, 0)),
        Err(DemError::NonFinite {
            field: "radius",
            ..
        })
    ));
    assert!(matches!(
        w.remove_particle(42),
        Err(DemError::UnknownId(42))
    ));
    assert!(w.step().is_err(), "no time step set");
    assert!(Wall::plane(Vec3::zeros(), Vec3::zeros(), 0).is_err());
    assert!(Wall::box_inside(Vec3::zeros(), Vec3::new(1.0, -1.0, 1.0), 0).is_err());
}

#[test]
fn removal_keeps_ids_stable() {
    let mut w = glass_world(OverlapPolicy::Error);
    let ids: Vec<u64> = (0..4)
        .map(|k| {
            w.add_particle(ParticleSpec::at_rest(
                Vec3::new(0.01 * k as f64, 0.0, 0.0),
                1e-3,
                0,
            ))
            .unwrap()
        })
        .collect();
    w.remove_particle(ids[1]).unwrap();
    assert_eq!(w.particles().len(), 3);
    assert!(w.particles().index_of(ids[1]).is_none());
    for &id in [ids[0], ids[2], ids[3]].iter() {
        let i = w.particles().index_of(id).unwrap();
        assert_eq!(w.particles().ids()[i], id);
        assert!((w.particles().positions()[i].x - 0.01 * id as f64).abs() < 1e-15);
    }
    let new = w
        .add_particle(ParticleSpec::at_rest(Vec3::new(0.0, 0.01, 0.0), 1e-3, 0))
        .unwrap();
    assert_eq!(new, 4, "ids are never reused");
}

//! Insertion (random, lattice), settling, and packed-state CSV (plain and gzip).

mod common;
use common::*;
use sluice_dem::insert::*;
use sluice_dem::state_io::{parse_bed, read_bed, write_bed};
use sluice_dem::*;
use std::io::Write;

fn no_overlap(p: &[Placed]) -> bool {
    (0..p.len()).all(|i| (i + 1..p.len()).all(|j| (p[i].0 - p[j].0).norm() >= p[i].1 + p[j].1))
}

#[test]
fn random_insertion_to_count_and_fraction_without_overlap() {
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::new(0.02, 0.01, 0.03),
    };
    let normal = SizeDistribution::Normal {
        mean: 1.5e-3,
        std_dev: 0.3e-3,
        min: 1e-3,
        max: 2e-3,
    };
    let a = insert_random(&region, &normal, Target::Count(300), &[], 1, 1_000_000).unwrap();
    assert_eq!(a.len(), 300);
    assert!(no_overlap(&a));
    assert!(
        a.iter()
            .all(|(c, r)| region.contains_sphere(c, *r) && *r >= 0.5e-3 && *r <= 1e-3)
    );
    let table = SizeDistribution::Table(vec![(1e-3, 1.0), (2e-3, 1.0)]);
    let b = insert_random(
        &region,
        &table,
        Target::VolumeFraction(0.2),
        &[],
        2,
        1_000_000,
    )
    .unwrap();
    let phi: f64 = b
        .iter()
        .map(|(_, r)| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum::<f64>()
        / region.volume();
    assert!((0.2..0.205).contains(&phi), "φ = {phi}");
    assert!(no_overlap(&b));
    // Reproducible from the seed.
    assert_eq!(
        b,
        insert_random(
            &region,
            &table,
            Target::VolumeFraction(0.2),
            &[],
            2,
            1_000_000
        )
        .unwrap()
    );
    // An impossible target fails cleanly.
    assert!(matches!(
        insert_random(
            &region,
            &SizeDistribution::Constant(5e-3),
            Target::Count(10_000),
            &[],
            3,
            10_000
        ),
        Err(DemError::InsertionFailed { .. })
    ));
}

#[test]
fn cylinder_insertion_and_lattice() {
    let cyl = Region::Cylinder {
        base: Vec3::zeros(),
        radius: 0.01,
        height: 0.02,
    };
    let s = insert_random(
        &cyl,
        &SizeDistribution::Uniform {
            min: 1e-3,
            max: 2e-3,
        },
        Target::Count(200),
        &[],
        4,
        1_000_000,
    )
    .unwrap();
    assert!(no_overlap(&s) && s.iter().all(|(c, r)| cyl.contains_sphere(c, *r)));
    let lat = insert_lattice(
        &Region::Box {
            min: Vec3::zeros(),
            max: Vec3::new(0.01, 0.01, 0.01),
        },
        1e-3,
        1e-3,
    )
    .unwrap();
    assert_eq!(lat.len(), 1000);
}

#[test]
fn settling_stops_below_the_threshold_and_bed_round_trips() {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![mat(1e7, 0.3, 2500.0, 0.5, 0.5)], law.damping).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    let (lo, hi) = (Vec3::zeros(), Vec3::new(0.01, 0.01, 0.03));
    for wall in Wall::box_inside(lo, hi, 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    let placed = insert_random(
        &Region::Box { min: lo, max: hi },
        &SizeDistribution::Constant(2e-3),
        Target::Count(60),
        &[],
        9,
        100_000,
    )
    .unwrap();
    add_placed(&mut w, &placed, 0).unwrap();
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    let rep = settle(&mut w, 1e-12, 100, 200_000).unwrap();
    assert!(rep.settled, "{rep:?}");
    assert!(rep.kinetic_energy_per_particle < 1e-12);
    let mut csv = Vec::new();
    write_bed(&w, &mut csv).unwrap();
    let back = parse_bed(&csv, "mem").unwrap();
    assert_eq!(back.len(), 60);
    let p = w.particles();
    for b in &back {
        let i = p.index_of(b.id).unwrap();
        assert!(
            (p.positions()[i] - b.position).norm() < 1e-12
                && (2.0 * p.radii()[i] - b.diameter).abs() < 1e-15
        );
    }
    // gzip.
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(&csv).unwrap();
    assert_eq!(parse_bed(&gz.finish().unwrap(), "mem.gz").unwrap(), back);
}

#[test]
fn malformed_bed_lines_are_errors_with_line_numbers() {
    let e = parse_bed(b"id,x,y,z,d\n1,0,0,0,0.001\n2,0,0,zz,0.001\n", "bed.csv").unwrap_err();
    assert!(matches!(e, DemError::Parse { line: 3, .. }), "{e}");
    assert!(matches!(
        parse_bed(b"1,0,0,0\n", "b").unwrap_err(),
        DemError::Parse { line: 1, .. }
    ));
    assert!(matches!(
        parse_bed(b"1,0,0,0,-1\n", "b").unwrap_err(),
        DemError::Parse { line: 1, .. }
    ));
}

#[test]
fn reference_bed_loads() {
    // The spout bed's settled packing in the repository's examples (24,500 beads of
    // 2.5 mm).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/beds/bed_E6e10.csv.gz"
    );
    let bed = read_bed(path).unwrap();
    assert_eq!(bed.len(), 24_500);
    assert!(bed.iter().all(|b| (b.diameter - 2.5e-3).abs() < 1e-9));
    let top = bed.iter().map(|b| b.position.z).fold(0.0, f64::max);
    assert!((top - 0.150).abs() < 0.003, "top {top}");
}

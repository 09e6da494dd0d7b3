//! Neighbour list against brute force (polydisperse, size ratio 3), thread-count
//! independence, and contact history across re-sorts.

mod common;
use common::*;
use rand::{Rng, SeedableRng};
use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random};
use sluice_dem::*;
use std::collections::BTreeSet;

const L: f64 = 0.015;

fn bed(seed: u64, resort_interval: u64, friction: f64) -> World {
    let params = WorldParams {
        resort_interval,
        ..Default::default()
    };
    bed_with(seed, friction, params)
}

fn bed_with(seed: u64, friction: f64, params: WorldParams) -> World {
    let law = ContactLaw::hertz_mindlin();
    let table =
        MaterialTable::new(vec![mat(1e7, 0.3, 2500.0, 0.8, friction)], law.damping).unwrap();
    let mut w = World::new(table, law, params).unwrap();
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::repeat(L), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::repeat(L),
    };
    let sizes = SizeDistribution::Uniform {
        min: 0.5e-3,
        max: 1.5e-3,
    };
    let placed = insert_random(
        &region,
        &sizes,
        Target::VolumeFraction(0.3),
        &[],
        seed,
        1_000_000,
    )
    .unwrap();
    add_placed(&mut w, &placed, 0).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        ) * 0.4;
    }
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    w
}

fn listed(w: &World) -> BTreeSet<(u64, u64)> {
    let ids = w.particles().ids();
    w.neighbour_list()
        .pairs()
        .map(|(i, j)| (ids[i].min(ids[j]), ids[i].max(ids[j])))
        .collect()
}

fn brute(w: &World) -> BTreeSet<(u64, u64)> {
    let p = w.particles();
    let skin = w.neighbour_list().skin();
    let mut s = BTreeSet::new();
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let cut = p.radii()[i] + p.radii()[j] + skin;
            if (p.positions()[i] - p.positions()[j]).norm() < cut {
                s.insert((p.ids()[i].min(p.ids()[j]), p.ids()[i].max(p.ids()[j])));
            }
        }
    }
    s
}

#[test]
fn neighbour_list_equals_brute_force_for_size_ratio_three() {
    let mut w = bed(7, 3, 0.3);
    let r = w.particles().radii();
    let ratio = r.iter().cloned().fold(0.0, f64::max) / r.iter().cloned().fold(1.0, f64::min);
    assert!(ratio > 2.8, "size ratio {ratio}");
    assert!(
        w.particles().len() > 1000,
        "{} particles",
        w.particles().len()
    );
    let mut checked = 0;
    let mut builds = 0;
    for _ in 0..1500 {
        w.step().unwrap();
        // Builds inside a step happen after the drift, so the list must equal brute force
        // at the positions seen now (the first build, before the first drift, is skipped).
        if w.neighbour_list().builds() != builds {
            builds = w.neighbour_list().builds();
            if builds >= 2 {
                let (l, b) = (listed(&w), brute(&w));
                let missing = b.difference(&l).count();
                let extra = l.difference(&b).count();
                assert!(
                    missing == 0 && extra == 0,
                    "build {builds}: {missing} missing, {extra} extra of {}",
                    b.len()
                );
                checked += 1;
            }
        }
    }
    // Between builds the list must still hold every pair that is touching.
    let p = w.particles();
    let l = listed(&w);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            if (p.positions()[i] - p.positions()[j]).norm() < p.radii()[i] + p.radii()[j] {
                assert!(l.contains(&(p.ids()[i].min(p.ids()[j]), p.ids()[i].max(p.ids()[j]))));
            }
        }
    }
    assert!(checked >= 3, "only {checked} rebuilds checked");
}

fn by_id(w: &World) -> Vec<(u64, [u64; 6])> {
    let p = w.particles();
    let mut v: Vec<(u64, [u64; 6])> = (0..p.len())
        .map(|i| {
            let (x, om) = (p.positions()[i], p.angular_velocities()[i]);
            (
                p.ids()[i],
                [x.x, x.y, x.z, om.x, om.y, om.z].map(f64::to_bits),
            )
        })
        .collect();
    v.sort_unstable();
    v
}

#[test]
fn one_and_two_threads_give_bitwise_identical_results() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = bed(11, 2, 0.3);
            w.run(1500).unwrap();
            assert!(w.contact_count() > 10);
            by_id(&w)
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn the_contact_skin_changes_no_bit() {
    // The force pass walks the contact list, whose pairs outside it are certainly apart,
    // so the forces, and the springs carried across the contact list's own rebuilds, must
    // not depend on its skin. Without re-sorting, the storage order, and with it every
    // summation order, is the same in both runs.
    let run = |contact_skin_fraction: f64| {
        let params = WorldParams {
            resort_interval: 0,
            contact_skin_fraction,
            ..Default::default()
        };
        let mut w = bed_with(5, 0.5, params);
        w.run(1500).unwrap();
        assert!(w.contact_count() > 10);
        let nl = w.neighbour_list();
        let v: Vec<u64> = w
            .particles()
            .velocities()
            .iter()
            .flat_map(|v| [v.x, v.y, v.z].map(f64::to_bits))
            .collect();
        (by_id(&w), v, nl.builds(), nl.contact_builds())
    };
    let (a, va, verlet_a, contact_a) = run(1.0);
    let (b, vb, verlet_b, contact_b) = run(0.05);
    // With the full skin the contact list is the Verlet list, built with it.
    assert_eq!(contact_a, verlet_a);
    assert!(
        contact_b > 3 * verlet_b,
        "{contact_b} contact-list builds for {verlet_b} Verlet builds"
    );
    assert!(a == b && va == vb, "the contact skin changed the result");
}

#[test]
fn resorting_keeps_ids_and_contact_history() {
    // Same physics with and without re-sorting the storage: only the summation order of
    // a particle's contacts differs, so trajectories agree to round-off, and they could
    // not if a tangential spring were lost or attached to the wrong pair at a re-sort.
    let mut a = bed(5, 1, 0.5);
    let mut b = bed(5, 0, 0.5);
    for _ in 0..1500 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert!(a.neighbour_list().builds() > 3);
    let (pa, pb) = (a.particles(), b.particles());
    assert_ne!(
        pa.ids(),
        pb.ids(),
        "re-sort should have permuted the storage"
    );
    let mut max_err: f64 = 0.0;
    for (k, &id) in pb.ids().iter().enumerate() {
        let i = pa.index_of(id).unwrap();
        max_err = max_err.max((pa.angular_velocities()[i] - pb.angular_velocities()[k]).norm());
    }
    let scale = pb
        .angular_velocities()
        .iter()
        .map(|w| w.norm())
        .fold(0.0, f64::max);
    assert!(
        max_err <= 1e-6 * scale,
        "spin differs by {max_err} (scale {scale})"
    );
}

#[test]
fn wide_flat_bed_with_far_partners_is_thread_independent() {
    // A wide, thin layer: a cell layer of the sorted storage holds far more than the
    // 1,024 rows of a force chunk, so many partners lie outside their owner's window and
    // go through the far-share path.
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let law = ContactLaw::hertz_mindlin();
            let table =
                MaterialTable::new(vec![mat(1e7, 0.3, 2500.0, 0.8, 0.3)], law.damping).unwrap();
            let mut w = World::new(table, law, WorldParams::default()).unwrap();
            let hi = Vec3::new(0.08, 0.08, 0.004);
            for wall in Wall::box_inside(Vec3::zeros(), hi, 0).unwrap() {
                w.add_wall(wall).unwrap();
            }
            let region = Region::Box {
                min: Vec3::zeros(),
                max: hi,
            };
            let placed = insert_random(
                &region,
                &SizeDistribution::Constant(1e-3),
                Target::Count(6000),
                &[],
                3,
                1_000_000,
            )
            .unwrap();
            add_placed(&mut w, &placed, 0).unwrap();
            assert_eq!(w.particles().len(), 6000);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            for v in w.particles_mut().velocities_mut() {
                *v = Vec3::new(
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                ) * 0.4;
            }
            let dt = w.step_limits().stable;
            w.set_time_step(dt, SubCycling::Refuse).unwrap();
            w.run(300).unwrap();
            assert!(w.contact_count() > 10);
            by_id(&w)
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn run_fuses_kicks_without_changing_a_bit() {
    // `run(n)` makes the closing kick of one step and the opening kick of the next in
    // one pass; the result must be that of n separate steps, bit for bit (velocities
    // too: they are synchronised again at the end of `run`).
    let mut a = bed(5, 2, 0.3);
    let mut b = bed(5, 2, 0.3);
    a.run(700).unwrap();
    for _ in 0..700 {
        b.step().unwrap();
    }
    assert!(a.contact_count() > 10);
    let bits = |w: &World| -> Vec<u64> {
        let p = w.particles();
        p.positions()
            .iter()
            .chain(p.velocities())
            .chain(p.angular_velocities())
            .flat_map(|v| [v.x, v.y, v.z])
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.time().to_bits(), b.time().to_bits());
}

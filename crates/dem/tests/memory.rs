//! Memory held per particle by the settled spout–fluid bed (24,500 beads of 2.5 mm in
//! 0.15 × 0.015 × 0.75 m, `examples/beds/bed_E6e10.csv.gz`): neighbour list, contact
//! history, wall lists and force buffers included.

use sluice_dem::*;

const BED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/beds/bed_E6e10.csv.gz"
);

#[test]
fn spout_bed_holds_at_most_360_bytes_per_particle() {
    let bed = state_io::read_bed(BED).unwrap();
    assert_eq!(bed.len(), 24_500);
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
    let params = WorldParams {
        overlap_policy: OverlapPolicy::Relax { iterations: 50 },
        ..Default::default()
    };
    let mut w = World::new(table, law, params).unwrap();
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::new(0.15, 0.015, 0.75), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    for b in &bed {
        w.add_particle(ParticleSpec::at_rest(b.position, 0.5 * b.diameter, 0))
            .unwrap();
    }
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    w.run(20).unwrap();
    let n = w.particles().len() as f64;
    let per = w.memory_bytes() as f64 / n;
    eprintln!(
        "{} pairs listed ({:.2}/particle), {} in the contact list, {} contacts, particles {:.0} B, list {:.0} B, total {per:.0} B/particle",
        w.neighbour_list().len(),
        w.neighbour_list().len() as f64 / n,
        w.neighbour_list().contact_list_len(),
        w.contact_count(),
        w.particles().memory_bytes() as f64 / n,
        w.neighbour_list().memory_bytes() as f64 / n,
    );
    // A lower bound that cannot be cheated: positions, velocities, spins, forces, torques,
    // external force and torque (7 × 24 B), radius, mass, inertia, id, plus a 4 B partner
    // index per listed pair and a 4 B partner index and 24 B of spring history per
    // contact-list entry.
    let floor = 7.0 * 24.0
        + 4.0 * 8.0
        + 4.0 * w.neighbour_list().len() as f64 / n
        + 28.0 * w.neighbour_list().contact_list_len() as f64 / n;
    assert!(per >= floor, "{per} < {floor}: memory_bytes misses arrays");
    // 775 B before the partner-share buffer held contacts only; 561 B after that; 316 B
    // measured once springs were stored per contact, the partner shares added directly
    // in a three-phase pass, the wall lists made one per-particle CSR and the reference
    // positions f32; 343 B with the contact list (a spring per entry, 1.3 entries a
    // contact, instead of a queue of the contacts' springs; see the crate README).
    assert!(per <= 360.0, "{per:.0} B/particle");
}

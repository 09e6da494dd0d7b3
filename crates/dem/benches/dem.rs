//! Particle-steps per second on the settled spout–fluid bed (24,500 glass beads of 2.5 mm
//! in 0.15 × 0.015 × 0.75 m), with 1 and 2 threads, at E = 6e10 Pa (its stable step) and
//! at a softened E = 1e7 Pa. Reads `examples/beds/bed_E6e10.csv.gz` of the workspace (the
//! bed the spout scene uses) and skips with a message if absent. Also prints bytes per particle.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sluice_dem::*;

const BED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/beds/bed_E6e10.csv.gz"
);

fn world(e_mod: f64) -> Option<World> {
    let bed = match state_io::read_bed(BED) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("skip: cannot read {BED}: {e}");
            return None;
        }
    };
    let law = ContactLaw::hertz_mindlin();
    let glass = Material {
        youngs_modulus: e_mod,
        ..Material::glass()
    };
    let table = MaterialTable::new(vec![glass], law.damping).ok()?;
    // The LIGGGHTS bed carries overlaps of its own contact law; relax them if needed.
    let params = WorldParams {
        overlap_policy: OverlapPolicy::Relax { iterations: 50 },
        ..Default::default()
    };
    let mut w = World::new(table, law, params).ok()?;
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::new(0.15, 0.015, 0.75), 0).ok()? {
        w.add_wall(wall).ok()?;
    }
    for b in &bed {
        w.add_particle(ParticleSpec::at_rest(b.position, 0.5 * b.diameter, 0))
            .ok()?;
    }
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).ok()?;
    w.run(20).ok()?;
    eprintln!(
        "E = {e_mod:e} Pa: dt = {dt:.3e} s, {} particles, {} listed pairs, {} contacts, {:.0} bytes/particle",
        w.particles().len(),
        w.neighbour_list().len(),
        w.contact_count(),
        w.memory_bytes() as f64 / w.particles().len() as f64
    );
    Some(w)
}

fn bench(c: &mut Criterion) {
    for e_mod in [6e10, 1e7] {
        let Some(base) = world(e_mod) else { return };
        let n = base.particles().len() as u64;
        let mut g = c.benchmark_group(format!("bed24500_E{e_mod:e}"));
        g.throughput(Throughput::Elements(n));
        g.sample_size(10);
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let mut w = base.clone();
            g.bench_function(format!("step_{threads}t"), |b| {
                b.iter(|| pool.install(|| w.step().expect("step")))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

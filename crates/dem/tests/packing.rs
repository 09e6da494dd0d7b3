//! Pour-and-settle packing of equal spheres: the interior solid fraction of a bed poured
//! from a random loose insertion lands in the random-packing range and the bed comes to
//! rest. The full 10,000-sphere version is the `dem/packing` xtask case.
//!
//! Softened glass, E = 1e7 Pa (ν = 0.23, ρ = 2526 kg/m³): at E = 6e10 the stable step of a
//! 2.5 mm bead is about 1e-7 s and settling a bed would take 10⁷ steps; at 1e7 Pa it is
//! about 1e-5 s. The packing of a gravity-poured bed is set by friction and restitution,
//! not by E, as long as the overlap under the bed's own weight is small (here about
//! 2·10⁻³ d at the floor). Restitution 0.5 (to settle quickly) and friction μ = 0.3.

use rand::{Rng, SeedableRng};
use sluice_dem::insert::{Region, SizeDistribution, Target, add_placed, insert_random, settle};
use sluice_dem::measure::solid_fraction_in_box;
use sluice_dem::*;

const D: f64 = 2.5e-3;

/// Pours `n` beads into an `l` × `l` box from a random loose insertion at φ = 0.3 and
/// settles: returns (interior fraction, largest speed, steps, settled).
fn pour(n: usize, l: f64, seed: u64) -> (f64, f64, usize, bool) {
    let law = ContactLaw::hertz_mindlin();
    let bead = Material {
        youngs_modulus: 1e7,
        poisson_ratio: 0.23,
        density: 2526.0,
        restitution: 0.5,
        sliding_friction: 0.3,
        rolling_friction: 0.0,
    };
    let table = MaterialTable::new(vec![bead], law.damping).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    let vol = n as f64 * std::f64::consts::PI / 6.0 * D.powi(3);
    let h_ins = vol / (0.3 * l * l);
    for wall in Wall::box_inside(Vec3::zeros(), Vec3::new(l, l, 1.2 * h_ins), 0).unwrap() {
        w.add_wall(wall).unwrap();
    }
    let region = Region::Box {
        min: Vec3::zeros(),
        max: Vec3::new(l, l, h_ins),
    };
    let placed = insert_random(
        &region,
        &SizeDistribution::Constant(D),
        Target::Count(n),
        &[],
        seed,
        100_000_000,
    )
    .unwrap();
    add_placed(&mut w, &placed, 0).unwrap();
    // A small random velocity so that the pour is not a crystal-like drop.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for v in w.particles_mut().velocities_mut() {
        *v = Vec3::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5, 0.0) * 0.1;
    }
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    // 1e-14 J a particle is an r.m.s. speed of 3e-5 m/s for a 2.5 mm glass bead.
    let rep = settle(&mut w, 1e-14, 200, 200_000).unwrap();
    let p = w.particles();
    let v_max = p.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    let top = p.positions().iter().map(|x| x.z).fold(0.0, f64::max);
    let lo = Vec3::new(2.0 * D, 2.0 * D, 2.0 * D);
    let hi = Vec3::new(l - 2.0 * D, l - 2.0 * D, top - 2.0 * D);
    let phi = solid_fraction_in_box(p.positions(), p.radii(), &lo, &hi);
    eprintln!(
        "n = {n}: phi = {phi:.4}, v_max = {v_max:.2e} m/s, {} steps of {dt:.2e} s, top {top:.4} m",
        rep.steps
    );
    (phi, v_max, rep.steps, rep.settled)
}

#[test]
fn poured_bed_packs_between_058_and_064_and_comes_to_rest() {
    let (phi, v_max, _, settled) = pour(2000, 10.0 * D, 1);
    assert!(settled);
    assert!(v_max < 1e-3, "{v_max}");
    assert!((0.58..=0.64).contains(&phi), "{phi}");
}

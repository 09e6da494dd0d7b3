//! Time-step limits and the refusal of an unstable step.

mod common;
use common::*;
use sluice_dem::timestep::{hertz_contact_time, rayleigh_time};
use sluice_dem::*;

#[test]
fn rayleigh_time_of_a_2p5mm_glass_bead_is_1p4_microseconds() {
    // DESIGN.md: E = 6e10 Pa, ν = 0.23, ρ = 2526 kg/m³, d = 2.5 mm → T_R ≈ 1.4 µs.
    // π·1.25e-3·√(2526/2.439e10)/(0.1631·0.23 + 0.8766) = 1.3826 µs.
    let t = rayleigh_time(1.25e-3, 2526.0, 6e10, 0.23);
    assert!((t - 1.3826e-6).abs() < 1e-9, "T_R = {t:e}");
}

#[test]
fn hertz_contact_time_of_two_glass_beads_is_8_microseconds() {
    let m = 2526.0 * 4.0 / 3.0 * std::f64::consts::PI * 1.25e-3f64.powi(3);
    let e_star = 6e10 / (2.0 * (1.0 - 0.23f64.powi(2)));
    let t = hertz_contact_time(0.5 * m, 0.625e-3, e_star, 1.0);
    assert!((t - 8.0e-6).abs() < 0.1e-6, "t_c = {t:e}");
}

fn glass_world() -> World {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), 1.25e-3, 0))
        .unwrap();
    w
}

#[test]
fn stable_step_is_the_documented_fraction_of_the_smaller_limit() {
    let w = glass_world();
    let l = w.step_limits();
    assert!((l.rayleigh - 1.3826e-6).abs() < 1e-9);
    assert_eq!(l.stable, (0.2 * l.rayleigh).min(0.04 * l.contact));
}

#[test]
fn too_large_a_step_is_refused_with_both_numbers() {
    let mut w = glass_world();
    let err = w.set_time_step(1e-5, SubCycling::Refuse).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("Rayleigh time 1.38"), "{msg}");
    assert!(
        msg.contains("Hertz contact time 7.9") || msg.contains("Hertz contact time 8.0"),
        "{msg}"
    );
    let sub = w.set_time_step(1e-5, SubCycling::Allow).unwrap();
    assert!(sub <= w.step_limits().stable && w.substeps() >= 2);
    assert!((sub * w.substeps() as f64 - 1e-5).abs() < 1e-18);
    w.step().unwrap();
    assert!((w.time() - 1e-5).abs() < 1e-15);
    assert_eq!(w.steps(), w.substeps() as u64);
}

#[test]
fn a_smaller_particle_added_later_revalidates_the_step() {
    let mut w = glass_world();
    let stable = w.step_limits().stable;
    w.set_time_step(stable, SubCycling::Refuse).unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::new(0.01, 0.0, 0.0), 0.3e-3, 0))
        .unwrap();
    assert!(matches!(w.step(), Err(DemError::TimeStepTooLarge { .. })));
    let _ = mat(1.0, 0.2, 1.0, 1.0, 0.0);
}

#[test]
fn an_empty_world_says_its_step_limits_wait_for_particles() {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::for_law(vec![Material::glass()], &law).unwrap();
    let mut w = World::new(table, law, WorldParams::default()).unwrap();
    // No particle: no Rayleigh time and no contact time to bound the step.
    let lim = w.step_limits();
    assert!(lim.stable.is_infinite() && lim.rayleigh.is_infinite() && lim.contact.is_infinite());
    let err = w.set_time_step(lim.stable, SubCycling::Refuse).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("no particles yet"), "{text}");
    assert!(matches!(
        err,
        DemError::InvalidParameter {
            name: "time step",
            ..
        }
    ));
    // Once a bead is in, the same call gives a finite stable step and is accepted.
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), 1.25e-3, 0))
        .unwrap();
    let dt = w.step_limits().stable;
    assert!(dt.is_finite() && dt > 0.0);
    assert_eq!(w.set_time_step(dt, SubCycling::Refuse).unwrap(), dt);
}

#[test]
fn a_table_solved_for_another_damping_is_refused_naming_the_fix() {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![Material::glass()], DampingModel::None).unwrap();
    let err = World::new(table, law, WorldParams::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("MaterialTable::for_law"), "{err}");
}

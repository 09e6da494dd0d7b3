//! Wet collisions (Legendre et al. 2006, Chem. Eng. Sci. 61:3543): a sphere meeting a
//! wall, or another sphere, in a fluid of viscosity μ rebounds with
//! e = e_dry exp(−35/St), St = (ρ_p + ½ρ_f) U d/(9μ) (the pair's reduced mass and
//! radius for two spheres), not at all below St_c = 10, and dry as St → ∞. No fluid
//! forces act here: the rebound is the contact's alone.

mod common;
use common::*;
use sluice_dem::contact::damping::tsuji_restitution;
use sluice_dem::contact::wet::{CoefficientTable, NO_REBOUND_RESTITUTION, WetCollisions};
use sluice_dem::*;

const R: f64 = 1.5e-3;
const RHO: f64 = 2500.0;
const RHO_F: f64 = 1000.0;
const E_DRY: f64 = 0.9;
/// The accuracy of the DEM's restitution at t_c/1000 (tests/normal_impact.rs holds the
/// dry Hertz–Tsuji rebound to 0.005 over e = 0.3–0.97); the coefficient table adds
/// under 10⁻⁵ (checked below).
const TOL: f64 = 0.005;

/// The viscosity that gives a sphere–wall impact at `speed` the Stokes number `st`:
/// μ = (ρ_p + ½ρ_f) U d/(9 St).
fn viscosity_for(st: f64, speed: f64) -> f64 {
    (RHO + 0.5 * RHO_F) * speed * 2.0 * R / (9.0 * st)
}

/// The rebound ratio of a head-on impact at relative speed `v` in a fluid of viscosity
/// `mu` (a sphere on a rigid plane, or two equal spheres), at a step of t_c/1000. With
/// `change`, the viscosity becomes `change` after the first step of contact; with
/// `added`, each sphere carries the added mass ½ρ_f V of a coupling (`fluid_terms_mut`).
fn rebound(v: f64, mu: f64, wall: bool, change: Option<f64>, added: bool) -> f64 {
    let glass = mat(1e7, 0.23, RHO, E_DRY, 0.0);
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..glass
    };
    let mut w = world(vec![glass, rigid], hertz_frictionless());
    w.set_wet_collisions(Some(WetCollisions::legendre_2006()))
        .unwrap();
    place_head_on(&mut w, R, v, wall);
    let set = |w: &mut World, mu: f64| {
        let f = w.wet_fluid_mut();
        f.viscosity.iter_mut().for_each(|x| *x = mu);
        f.density.iter_mut().for_each(|x| *x = RHO_F);
    };
    set(&mut w, mu);
    let volume = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let m = RHO * volume;
    if added {
        let t = w.fluid_terms_mut();
        t.added_mass
            .iter_mut()
            .for_each(|x| *x = 0.5 * RHO_F * volume);
    }
    let (m_star, r_star, e_star) = if wall {
        (m, R, 1e7 / (1.0 - 0.23f64.powi(2)))
    } else {
        (0.5 * m, 0.5 * R, 1e7 / (2.0 * (1.0 - 0.23f64.powi(2))))
    };
    let tc = timestep::hertz_contact_time(m_star, r_star, e_star, v);
    w.set_time_step(tc / 1000.0, SubCycling::Refuse).unwrap();
    let mut touched = false;
    for _ in 0..50_000 {
        w.step().unwrap();
        let overlap = head_on_state(&w, R, wall).0;
        if overlap > 0.0 && !touched {
            touched = true;
            if let Some(mu2) = change {
                set(&mut w, mu2);
            }
        }
        if touched && overlap <= 0.0 {
            break;
        }
    }
    assert!(touched, "the spheres never touched");
    w.run(10).unwrap();
    head_on_state(&w, R, wall).1 / v
}

/// e_dry exp(−35/St) of Legendre et al. (2006).
fn legendre(st: f64) -> f64 {
    E_DRY * (-35.0 / st).exp()
}

#[test]
fn sphere_wall_rebound_follows_the_legendre_correlation() {
    for v in [0.1, 1.0] {
        for st in [12.0, 20.0, 50.0, 100.0, 300.0, 2000.0] {
            let got = rebound(v, viscosity_for(st, v), true, None, false);
            let want = legendre(st);
            eprintln!("FIG wet wall v={v} St={st} e={got:.5} legendre={want:.5}");
            assert!(
                (got - want).abs() <= TOL,
                "v = {v}, St = {st}: e = {got}, Legendre {want}"
            );
        }
    }
}

#[test]
fn added_mass_of_a_coupling_leaves_the_rebound_on_the_correlation() {
    // The DEM accelerates m + m_a; the dashpot is scaled for that inertia, so a sphere
    // (or a pair) carrying the added mass ½ρ_f V still rebounds at e_dry exp(−35/St),
    // not at the higher e of a dashpot sized for m alone (≈ +0.02 at St = 100).
    let v = 0.5;
    for st in [20.0, 100.0] {
        for wall in [true, false] {
            let mu = viscosity_for(st, v) * if wall { 1.0 } else { 2.0 };
            let got = rebound(v, mu, wall, None, true);
            assert!(
                (got - legendre(st)).abs() <= TOL,
                "St = {st}, wall = {wall}: e = {got}, Legendre {}",
                legendre(st)
            );
        }
    }
}

#[test]
fn pair_rebound_uses_the_reduced_mass_and_radius() {
    // Two equal spheres: m* = m_eff/2, R* = R/2, so St = m* U/(6πμR*²) is twice the
    // single sphere's (ρ_p + ½ρ_f) U d/(9μ) at the relative speed U.
    let v = 0.5;
    for st in [15.0, 40.0, 200.0] {
        let mu = 2.0 * viscosity_for(st, v);
        let got = rebound(v, mu, false, None, false);
        let want = legendre(st);
        eprintln!("FIG wet pair St={st} e={got:.5} legendre={want:.5}");
        assert!(
            (got - want).abs() <= TOL,
            "St = {st}: e = {got}, Legendre {want}"
        );
    }
}

#[test]
fn no_rebound_below_the_critical_stokes_number() {
    // Below St_c = 10 the model has no rebound; the dashpot's finite coefficient leaves
    // NO_REBOUND_RESTITUTION (1 %) of the impact speed.
    for st in [2.0, 5.0, 9.5] {
        for wall in [true, false] {
            let mu = viscosity_for(st, 0.5) * if wall { 1.0 } else { 2.0 };
            let got = rebound(0.5, mu, wall, None, false);
            eprintln!("FIG wet no-rebound St={st} wall={wall} e={got:.5}");
            assert!(
                got.abs() <= NO_REBOUND_RESTITUTION + TOL,
                "St = {st}, wall = {wall}: e = {got}"
            );
        }
    }
}

#[test]
fn restitution_tends_to_the_dry_one_as_stokes_grows() {
    let v = 0.5;
    let dry = rebound(v, 0.0, true, None, false);
    assert!((dry - E_DRY).abs() <= TOL, "inviscid: e = {dry}");
    let mut last = 0.0;
    for st in [1e2, 1e3, 1e4, 1e5] {
        let got = rebound(v, viscosity_for(st, v), true, None, false);
        // e_dry − e = e_dry (1 − exp(−35/St)) ≈ 35 e_dry/St: monotone, and within the
        // DEM's accuracy of the dry rebound once 35/St ≪ 0.005.
        assert!(got > last, "St = {st}: e = {got} not above {last}");
        last = got;
    }
    assert!(
        (last - dry).abs() <= 35.0 * E_DRY / 1e5 + 1e-4,
        "e(1e5) = {last}, dry {dry}"
    );
}

#[test]
fn the_restitution_is_fixed_when_the_contact_starts() {
    // A viscosity changed to that of St = 12 after the first step of contact leaves the
    // rebound of the St = 300 it started with.
    let v = 0.5;
    let got = rebound(
        v,
        viscosity_for(300.0, v),
        true,
        Some(viscosity_for(12.0, v)),
        false,
    );
    assert!(
        (got - legendre(300.0)).abs() <= TOL,
        "e = {got}, Legendre at the starting St {}",
        legendre(300.0)
    );
}

#[test]
fn coefficient_table_inverts_the_tsuji_restitution() {
    // The table's cubic interpolation in ln e against the clipped oscillator's e(α).
    let table = CoefficientTable::new(DampingModel::Tsuji).unwrap();
    for e in [0.01, 0.02, 0.05, 0.1, 0.3, 0.5, 0.8, 0.9, 0.97, 0.999] {
        let got = tsuji_restitution(table.coefficient(e));
        assert!((got - e).abs() < 1e-5, "e = {e}: table gives {got}");
    }
    assert_eq!(table.coefficient(1.0), 0.0);
    assert!(CoefficientTable::new(DampingModel::None).is_err());
}

#[test]
fn stokes_number_of_a_sphere_is_the_legendre_definition() {
    let w = WetCollisions::legendre_2006();
    let (d, u, mu): (f64, f64, f64) = (3e-3, 0.2, 1e-3);
    let m = RHO * std::f64::consts::PI / 6.0 * d.powi(3);
    let st = WetCollisions::stokes(w.effective_mass(m, 0.5 * d, RHO_F), 0.5 * d, u, mu);
    let want = (RHO + 0.5 * RHO_F) * u * d / (9.0 * mu);
    assert!((st / want - 1.0).abs() < 1e-12, "St = {st}, want {want}");
    assert_eq!(WetCollisions::stokes(m, 0.5 * d, u, 0.0), f64::INFINITY);
    assert_eq!(w.restitution_ratio(9.99), 0.0);
    assert!((w.restitution_ratio(35.0) - (-1.0f64).exp()).abs() < 1e-15);
}

#[test]
fn bad_wet_input_is_refused() {
    let glass = mat(1e7, 0.23, RHO, E_DRY, 0.0);
    let mut w = world(vec![glass], hertz_frictionless());
    let bad = WetCollisions {
        beta: -1.0,
        ..WetCollisions::legendre_2006()
    };
    assert!(w.set_wet_collisions(Some(bad)).is_err());
    w.set_wet_collisions(Some(WetCollisions::legendre_2006()))
        .unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::zeros(), R, 0))
        .unwrap();
    w.wet_fluid_mut().viscosity[0] = -1e-3;
    w.set_time_step(1e-6, SubCycling::Allow).unwrap();
    let err = w.run(1).unwrap_err().to_string();
    assert!(err.contains("fluid viscosity"), "{err}");
    let undamped = ContactLaw::new(
        NormalModel::Hertz,
        DampingModel::None,
        TangentialModel::None,
        RollingModel::None,
    )
    .unwrap();
    let mut w = world(vec![glass], undamped);
    assert!(
        w.set_wet_collisions(Some(WetCollisions::legendre_2006()))
            .is_err()
    );
}

#[test]
fn inviscid_wet_world_is_the_dry_one_bit_for_bit_even_switched_on_mid_run() {
    // μ = 0 gives St = ∞, where a contact keeps the pair's dry coefficient (times
    // √1 without added mass): a bead bouncing on the floor under gravity follows the dry
    // trajectory exactly, also when the model is switched on in the middle of its first
    // contact (about 210 steps long), which then takes its slot at the next step.
    let glass = mat(1e7, 0.23, RHO, E_DRY, 0.0);
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..glass
    };
    let run = |switch_at: Option<usize>| {
        let table = MaterialTable::new(vec![glass, rigid], DampingModel::Tsuji).unwrap();
        let mut w = World::new(table, hertz_frictionless(), WorldParams::default()).unwrap();
        place_head_on(&mut w, R, 0.3, true);
        w.set_time_step(2e-6, SubCycling::Refuse).unwrap();
        for k in 0..20_000 {
            if switch_at == Some(k) {
                w.set_wet_collisions(Some(WetCollisions::legendre_2006()))
                    .unwrap();
            }
            w.step().unwrap();
        }
        (w.particles().positions()[0], w.particles().velocities()[0])
    };
    let dry = run(None);
    assert_eq!(run(Some(0)), dry);
    assert_eq!(run(Some(100)), dry);
}

//! α(e) of the Tsuji dashpot and ζ(e) of the linear dashpot against the reference table
//! `tests/data/dem_damping_vs_restitution.csv` (copied from refdata with its header).

mod common;
use sluice_dem::contact::damping::{linear_zeta, tsuji_alpha, tsuji_restitution};

const TABLE: &str = include_str!("data/dem_damping_vs_restitution.csv");

#[test]
fn tsuji_alpha_matches_reference_table() {
    // The table gives 5 significant digits from an independent RK4 integration; our RK4
    // with h = 5e-5 and interpolated end point agrees to rounding, so 1e-3 relative
    // (5e-5 absolute near e → 1) is a strict window.
    for row in common::csv_rows(TABLE) {
        let e: f64 = row[0].parse().unwrap();
        let reference: f64 = row[3].parse().unwrap();
        let alpha = tsuji_alpha(e);
        let err = (alpha - reference).abs();
        assert!(
            err <= 1e-3 * reference + 5e-5,
            "e = {e}: α = {alpha:.6}, table {reference}, err {err:.2e}"
        );
        // And the ODE really gives e back.
        assert!((tsuji_restitution(alpha) - e).abs() < 1e-9);
    }
}

#[test]
fn linear_zeta_matches_reference_table() {
    for row in common::csv_rows(TABLE) {
        let e: f64 = row[0].parse().unwrap();
        let reference: f64 = row[1].parse().unwrap();
        assert!((linear_zeta(e) - reference).abs() < 6e-6, "e = {e}");
    }
}

#[test]
fn tsuji_alpha_is_not_the_liggghts_approximation() {
    // The LIGGGHTS/EDEM form √5 |ln e|/√(π² + ln² e) differs by 10 % at e = 0.5: the
    // exact value must not collapse onto it.
    let e: f64 = 0.5;
    let approx = 5f64.sqrt() * linear_zeta(e);
    assert!((tsuji_alpha(e) - approx).abs() / approx > 0.1);
    assert_eq!(tsuji_alpha(1.0), 0.0);
}

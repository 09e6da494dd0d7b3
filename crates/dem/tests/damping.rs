//! α(e) of the Tsuji dashpot and ζ(e) of the linear dashpot against the reference table
//! `tests/data/dem_damping_vs_restitution.csv` (copied from refdata with its header).

mod common;
use sluice_dem::contact::damping::{
    linear_restitution, linear_zeta, linear_zeta_noattr, tsuji_alpha, tsuji_restitution,
};
use sluice_dem::{DampingModel, Material, MaterialTable, PairOverride};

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

/// The plain bisection the solver's result is defined by: bracket [2^(k−1), 2^k] (or
/// [0, 1]) by doubling, then 40 halvings, each integrating the oscillator at the midpoint.
fn plain_bisection(e: f64, restitution: fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while restitution(hi) > e && hi < 1e3 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_accelerated_solve_makes_the_bisections_decisions_bit_for_bit() {
    // The regula falsi only decides midpoints that fall outside a bracket it has
    // integrated both ends of, and e(α), e(ζ) decrease: every decision, hence every bit
    // of the result, must be the plain bisection's (a changed decision would move the
    // result by at least 2⁻⁴¹ of the bracket).
    let rows = common::csv_rows(TABLE);
    for row in rows.iter().step_by(3) {
        let e: f64 = row[0].parse().unwrap();
        assert_eq!(
            tsuji_alpha(e).to_bits(),
            plain_bisection(e, tsuji_restitution).to_bits(),
            "α at e = {e}"
        );
        assert_eq!(
            linear_zeta_noattr(e).to_bits(),
            plain_bisection(e, linear_restitution).to_bits(),
            "ζ at e = {e}"
        );
    }
}

#[test]
fn set_pair_solves_the_damping_of_the_pair_restitution() {
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..Material::glass()
    };
    let mut table =
        MaterialTable::new(vec![Material::glass(), rigid], DampingModel::Tsuji).unwrap();
    // The geometric mean √(0.97 · 0.97) is 0.97 to rounding, solved once for all pairs.
    assert_eq!(table.pair(0, 1).damping, table.pair(0, 0).damping);
    let pair = PairOverride {
        restitution: 0.98,
        sliding_friction: 0.092,
        rolling_friction: 0.0,
    };
    table.set_pair(0, 1, pair).unwrap();
    for (a, b) in [(0, 1), (1, 0)] {
        let p = table.pair(a, b);
        assert_eq!(p.damping.to_bits(), tsuji_alpha(0.98).to_bits());
        assert_eq!((p.restitution, p.sliding_friction), (0.98, 0.092));
    }
    // The glass pair keeps its own; a restitution solved before is reused bit for bit.
    let glass = table.pair(0, 0).damping;
    assert_eq!(glass.to_bits(), tsuji_alpha(0.97).to_bits());
    let mut copy = table.clone();
    copy.set_pair(
        1,
        1,
        PairOverride {
            restitution: 0.97,
            ..pair
        },
    )
    .unwrap();
    assert_eq!(copy.pair(1, 1).damping.to_bits(), glass.to_bits());
    // Out-of-range values are refused by name.
    let bad = PairOverride {
        restitution: 1.5,
        ..pair
    };
    assert!(
        table
            .set_pair(0, 1, bad)
            .unwrap_err()
            .to_string()
            .contains("restitution")
    );
    assert!(table.set_pair(0, 2, pair).is_err());
}

//! Drag laws against published and computed reference figures.

use sluice_coupling::drag::{
    DragInput, DragLaw, DuPlessisMasliyah, SchillerNaumann, terminal_velocity,
};

const G: f64 = 9.81;

/// Rows of tests/data/single_particle_terminal_velocity_and_umf.csv (copied from
/// shared/refdata with its header: Schiller–Naumann terminal velocities, COMPUTED).
fn reference_rows() -> Vec<(String, [f64; 5])> {
    let text = include_str!("data/single_particle_terminal_velocity_and_umf.csv");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("case"))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |i: usize| f[i].parse::<f64>().unwrap();
            // d, rho_p, rho_f, mu_f, u_t
            (f[0].to_string(), [num(1), num(2), num(3), num(4), num(6)])
        })
        .collect()
}

fn single(d: f64, rho_f: f64, mu: f64) -> DragInput {
    DragInput {
        void_fraction: 1.0,
        density: rho_f,
        viscosity: mu,
        diameter: d,
        slip: 0.0,
    }
}

#[test]
fn schiller_naumann_terminal_velocities_match_the_reference_table() {
    let rows = reference_rows();
    assert_eq!(rows.len(), 6);
    for (name, [d, rho_p, rho_f, mu, u_t]) in rows {
        let u = terminal_velocity(&SchillerNaumann, rho_p, G, single(d, rho_f, mu));
        // The table is printed to 5 significant figures; C_d has a jump at Re = 1000
        // (the air cases sit above it), so agreement must be to the printed digits.
        assert!((u - u_t).abs() / u_t < 2e-4, "{name}: {u} vs {u_t}");
    }
}

#[test]
fn du_plessis_masliyah_settles_a_lone_bead_too_slowly() {
    // As ε → 1 the law's force is V_p ρ |u|u / d (C_d = 4/3), so the settling speed is
    // sqrt((ρ_p/ρ − 1) g d): 0.172 m/s for a 2 mm glass bead in water, against the
    // 0.268 m/s of Schiller–Naumann. The weakness DESIGN.md says to pin, not hide.
    let (d, rho_p, rho_f, mu) = (0.002, 2500.0, 998.2, 1.002e-3);
    let u = terminal_velocity(&DuPlessisMasliyah, rho_p, G, single(d, rho_f, mu));
    let limit = ((rho_p / rho_f - 1.0) * G * d).sqrt();
    assert!((u - limit).abs() / limit < 1e-9, "{u} vs {limit}");
    assert!((u - 0.1718).abs() < 5e-4, "{u}");
    let sn = terminal_velocity(&SchillerNaumann, rho_p, G, single(d, rho_f, mu));
    assert!((sn / u - 1.558).abs() < 0.01, "ratio {}", sn / u);
}

#[test]
fn dilute_limit_is_continuous_and_about_2_37_times_schiller_naumann_at_re_500() {
    let mu = 1.0e-3;
    let (d, rho) = (0.002, 1000.0);
    let slip = 500.0 * mu / (rho * d);
    let at = |eps: f64| DragInput {
        void_fraction: eps,
        density: rho,
        viscosity: mu,
        diameter: d,
        slip,
    };
    let dpm1 = DuPlessisMasliyah.coefficient(&at(1.0));
    let dpm = DuPlessisMasliyah.coefficient(&at(1.0 - 1e-9));
    assert!(dpm1.is_finite());
    assert!((dpm - dpm1).abs() / dpm1 < 1e-2, "{dpm} vs {dpm1}");
    let ratio = dpm1 / SchillerNaumann.coefficient(&at(1.0));
    // C_d(DPM, ε→1) = 4/3; C_d(SN, Re=500) = 24/500 (1 + 0.15·500^0.687) = 0.5563.
    let expected = (4.0 / 3.0) / (24.0 / 500.0 * (1.0 + 0.15 * 500f64.powf(0.687)));
    assert!((ratio - expected).abs() < 1e-9, "{ratio} vs {expected}");
    assert!((ratio - 2.3697).abs() < 1e-3, "{ratio}");
}

#[test]
fn du_plessis_masliyah_coefficients_follow_equations_13_and_14() {
    // At ε = 0.4: s = 0.6, s^(1/3) = 0.843433, s^(2/3) = 0.711379.
    let (a, b) = DuPlessisMasliyah::coefficients(0.4);
    let s13 = 0.6f64.cbrt();
    let s23 = s13 * s13;
    let a_ref = 26.8 * 0.064 / (s23 * (1.0 - s13) * (1.0 - s23).powi(2));
    let b_ref = 0.16 / (1.0 - s23).powi(2);
    assert!((a - a_ref).abs() < 1e-12 * a_ref);
    assert!((b - b_ref).abs() < 1e-12 * b_ref);
    // Figures computed independently (Python, double precision): A = 184.8655, B = 1.920716.
    assert!((a - 184.8655).abs() < 1e-3, "A = {a}");
    assert!((b - 1.920716).abs() < 1e-5, "B = {b}");
}

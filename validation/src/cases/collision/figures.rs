//! The collision's figures: the conservation checks, the approach against the drag laws,
//! the rebound against Legendre's wet restitution, and the trajectory charts.

use super::*;

/// B's height at its rebound's apex, or at the contact if it does not rise (m).
pub(super) fn apex_z(c: &Collision) -> f64 {
    c.apex.map_or(c.b_contact.z, |s| s.b.z)
}

/// At most about 400 points of a series, for the charts.
pub(super) fn thin(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let every = (points.len() / 400).max(1);
    points.iter().step_by(every).copied().collect()
}

/// The particle count and the liquid volume.
pub(super) fn conservation(out: &mut Outcome, label: &str, r: &Run) {
    out.metrics.push(
        Metric::new(
            Kind::Conservation,
            format!("{label}: particle count change"),
            r.count_change as f64,
            "1",
            "no bead is inserted or removed: the count is exact",
        )
        .upper(0.0),
    );
    out.metrics.push(
        Metric::new(
            Kind::Conservation,
            format!("{label}: liquid volume drift"),
            r.liquid_drift,
            "1",
            "Σ εγV with the beads' displacement, conserved by the transport: the window of the dam break without particles (fluid/dam-break-2d, 1e-6)",
        )
        .upper(1e-6),
    );
}

/// B's speed before the contact against the single-bead equation of motion and the
/// terminal velocities; returns about 30 points (t, z of B in mm) of the equation's
/// fall, for the chart.
pub(super) fn approach(
    out: &mut Outcome,
    set: &Setup,
    law: &dyn DragLaw,
    c: &Collision,
) -> Vec<(f64, f64)> {
    let label = &set.label;
    let rho_p = Material::glass().density;
    let speed = c.before.vb.norm();
    let fall = (c.before.b - Vec3::new(B0[0], PLANE, B0[1])).norm();
    let ode = single_bead_fall(law, 1.0, fall);
    let predicted = ode.last().map_or(0.0, |p| p.2);
    // The void fraction of a cell holding both beads, the least B's cell reaches.
    let (_, vp) = bead_mass_volume(&Material::glass());
    let crowded =
        (1.0 - 2.0 * vp / set.cell.powi(3)).max(params(law_box(set.law)).min_void_fraction);
    let slowest = single_bead_fall(law, crowded, fall)
        .last()
        .map_or(0.0, |p| p.2);
    out.metrics.push(Metric::info(
        format!("{label}: B's fall before contact"),
        fall,
        "m",
        "from its release to the last fluid step before the contact",
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's speed before contact"),
        speed,
        "m/s",
        "|v_B| at the last fluid step before the contact",
    ));
    // The window: the coupled bead sees its law at its cell's ε, between 1 and that of a
    // cell holding both beads (ε = 1 − 2V_p/h³, 0.93 on 5 mm cells), so the lower bound
    // is the same equation at that ε over the one at ε = 1, less 2 %; the upper bound is
    // 1 + 2 %. The 2 % is the two-way coupling's own departure from a lone bead: the
    // reaction drags the cell's water along and lowers the slip (0.25 % of the speed at
    // the terminal state, crates/coupling/tests/coupled.rs), the flow B sets up in A's
    // cell, and the sampling of the speed 2·10⁻⁵ s before the contact (0.07 %).
    let lower = slowest / predicted - 0.02;
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            format!("{label}: B's speed before contact over the single-bead equation's"),
            speed / predicted,
            "1",
            format!(
                "(m + ½ρV) dv/dt = V(ρ_p − ρ)g − c(ε, v) v with {} over the same fall: {predicted:.4} m/s at ε = 1, {slowest:.4} m/s at ε = {crowded:.3} (both beads in one cell); window [that ratio − 2 %, 1 + 2 %] for the cell's ε and the two-way self-induced slip",
                law.name()
            ),
        )
        .reference(1.0)
        .lower(lower)
        .upper(1.02),
    );
    let sn = terminal_velocity(&SchillerNaumann, rho_p, G, in_water(1.0, 0.0));
    let own = terminal_velocity(law, rho_p, G, in_water(1.0, 0.0));
    out.metrics.push(
        Metric::info(
            format!("{label}: B's speed before contact over the Schiller–Naumann terminal velocity"),
            speed / sn,
            "1",
            format!("information: a 6 mm fall does not reach u_t = {sn:.4} m/s, c(u_t) u_t = V(ρ_p − ρ)g with Schiller–Naumann at ρ_p = 2526 kg/m³, μ = 1e-3 Pa s (validation/single_particle_terminal_velocity_and_umf.csv has 0.2677 m/s at 2500 kg/m³, 1.002e-3 Pa s)"),
        )
        .reference(1.0),
    );
    out.metrics.push(
        Metric::info(
            format!(
                "{label}: B's speed before contact over {}'s own terminal velocity at ε → 1",
                law.name()
            ),
            speed / own,
            "1",
            format!("information: u_t = {own:.4} m/s, c(u_t) u_t = V(ρ_p − ρ)g at ε = 1"),
        )
        .reference(1.0),
    );
    ode.iter()
        .step_by((ode.len() / 30).max(1))
        .map(|&(t, s, _)| (t, (B0[1] - s) * 1e3))
        .collect()
}

/// The contact and the rebound: when and where, the effective restitution against
/// Legendre et al. (2006).
pub(super) fn rebound(
    out: &mut Outcome,
    set: &Setup,
    c: &Collision,
    e_eff: f64,
    pure: Option<f64>,
) {
    let label = &set.label;
    let glass = Material {
        youngs_modulus: set.youngs,
        ..Material::glass()
    };
    let place = "the gap closed at the last fluid step's normal speed";
    out.metrics.push(Metric::info(
        format!("{label}: time of first contact"),
        c.t_contact,
        "s",
        place,
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's x at first contact"),
        c.b_contact.x,
        "m",
        place,
    ));
    out.metrics.push(Metric::info(
        format!("{label}: B's z at first contact"),
        c.b_contact.z,
        "m",
        place,
    ));
    let (apex_t, apex_x, apex_z) = c
        .apex
        .map_or((c.t_contact, c.b_contact.x, c.b_contact.z), |s| {
            (s.t, s.b.x, s.b.z)
        });
    let apex_source = if c.apex.is_some() {
        "B's first fluid step with v_z ≤ 0 after it rose"
    } else {
        "B does not rise: the contact point"
    };
    for (what, v, unit) in [
        ("time", apex_t, "s"),
        ("x", apex_x, "m"),
        ("z", apex_z, "m"),
    ] {
        out.metrics.push(Metric::info(
            format!("{label}: rebound apex {what}"),
            v,
            unit,
            apex_source,
        ));
    }
    let st = pair_stokes(&glass, c.approach);
    out.metrics.push(Metric::info(
        format!("{label}: impact Stokes number"),
        st,
        "1",
        format!(
            "m* U/(6π μ R*²), m* and R* of the pair with added masses (Yang & Hunt 2006), U = {:.4} m/s",
            c.approach
        ),
    ));
    let e_dry = glass.restitution;
    let expected = e_dry * (-LEGENDRE_BETA / st).exp();
    let wet = if set.wet { "on" } else { "off" };
    // Information, not a check: Legendre et al.'s correlation is for a free sphere
    // meeting a wall or another free sphere. Here A rests on the floor, and the floor
    // pushes A back into B while the two are still in contact (the A–floor contact
    // starts as A is driven down along the line of centres, 30° off the vertical, and
    // lasts as long as B's), so the three-body collision rebounds below the two-body
    // restitution whatever the liquid; the wet model also damps A's contact with the
    // floor (its own, lower Stokes number), which changes that interplay.
    out.metrics.push(
        Metric::info(
            format!("{label}: effective restitution"),
            e_eff,
            "1",
            format!(
                "information (wet-collision model {wet}): rebound over approach normal relative speed; the two-body e_dry exp(−35/St) = {expected:.3} (Legendre et al. 2006, validation/wet_restitution_legendre_correlation.csv) does not hold for a bead backed by the floor"
            ),
        )
        .reference(expected),
    );
    let Some(pure) = pure else {
        out.metrics.push(Metric::info(
            format!("{label}: the beads did not part"),
            0.0,
            "1",
            "no rebound to compare with the DEM alone",
        ));
        return;
    };
    // ±1 %: the fluid's share of the collision. Over the ≈ 0.3 ms from the last step
    // before the contact to the parting (two overlapping Hertz contacts at E = 1e8 Pa,
    // 13 times shorter at 6e10), drag changes a bead's speed by Δt/τ ≈ 0.6 % of its
    // slip (relaxation time τ ≈ 0.05 s) and the buoyant weight by g' Δt ≈ 1.5·10⁻³ m/s,
    // both held in the pure-particle run at their values before the contact, of which
    // only their change over the contact (a fraction of them) differs.
    out.metrics.push(
        Metric::new(
            Kind::Reference,
            format!("{label}: effective restitution over the DEM alone's"),
            e_eff / pure,
            "1",
            format!(
                "the same collision in the DEM alone from the state before the contact, fluid terms held (pure-particle limit): e = {pure:.4}"
            ),
        )
        .reference(1.0)
        .lower(0.99)
        .upper(1.01),
    );
}

/// x and z of both beads against time, and z against x (the paper's figure 3(b)).
pub(super) fn trajectory_charts(out: &mut Outcome, samples: &[Sample]) {
    // (chart, title, x label, y label, the point of a bead's centre c at time t in mm).
    type Axes = fn(f64, Vec3) -> (f64, f64);
    let charts: [(&str, &str, &str, &str, Axes); 3] = [
        (
            "trajectory-x",
            "bead centres: x against time",
            "t [s]",
            "x [mm]",
            |t, c| (t, c.x * 1e3),
        ),
        (
            "trajectory-z",
            "bead centres: z against time",
            "t [s]",
            "z [mm]",
            |t, c| (t, c.z * 1e3),
        ),
        (
            "trajectory-xz",
            "bead centres in the plane y = 0.05 m (Li & Li 2017, figure 3(b))",
            "x [mm]",
            "z [mm]",
            |_, c| (c.x * 1e3, c.z * 1e3),
        ),
    ];
    for (name, title, x_label, y_label, axes) in charts {
        let bead = |label: &str, centre: fn(&Sample) -> Vec3| Series {
            label: label.into(),
            points: thin(
                &samples
                    .iter()
                    .map(|s| axes(s.t, centre(s)))
                    .collect::<Vec<_>>(),
            ),
            line: true,
        };
        out.charts.push(Chart {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log: false,
            series: vec![
                bead("bead A (resting)", |s| s.a),
                bead("bead B (released)", |s| s.b),
            ],
        });
    }
}

//! A 2 mm glass bead dropped from air into water, two-way, with both interface schemes:
//! it slows at the surface; the liquid volume and the bounds of γ.

use super::*;

pub(super) fn free_surface_crossing(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let (d, rho_p) = (2e-3, 2500.0);
    let h = if mode == Mode::Quick { 2.5e-3 } else { 1.25e-3 };
    let (w, height, surface) = (0.02, 0.12, 0.09);
    let n = [(w / h) as usize, (w / h) as usize, (height / h) as usize];
    let g = Grid::from_extent([0.0; 3], [w, w, height], n).map_err(e)?;
    let end: f64 = 0.3;
    let dt = 2e-4;
    let mut series = Vec::new();
    for geometric in [false, true] {
        let scheme = if geometric { "geometric" } else { "algebraic" };
        let mut vof = water_tank(&g, geometric, surface, SolveParams::default().rel_tolerance)?;
        let mut beads = world(rho_p, Vec3::new(0.0, 0.0, -9.81))?;
        // Released 1.5 cm above the surface: it meets it at sqrt(2 g 0.015) ≈ 0.54 m/s.
        let start = Vec3::new(0.5 * w + 0.1 * h, 0.5 * w - 0.1 * h, surface + 0.015);
        beads
            .add_particle(ParticleSpec::at_rest(start, 0.5 * d, 0))
            .map_err(e)?;
        let view = FluidView {
            flow: vof.flow(),
            liquid_fraction: Some(vof.liquid_fraction()),
        };
        let mut coupler =
            UnresolvedCoupler::new(params(Box::new(DuPlessisMasliyahWenYu)), view).map_err(e)?;
        // The void fraction as the bead starts, for the liquid volume Σ εγV.
        coupler.to_fluid(&beads, view, dt).map_err(e)?;
        vof.set_void_fraction(coupler.void_fraction().expect("two-way"))
            .map_err(e)?;
        let v0 = vof.liquid_volume();
        let (mut gmin, mut gmax) = (0.0f64, 1.0f64);
        let mut points = Vec::new();
        let mut speed_at_surface = 0.0;
        let steps = (end / dt).round() as usize;
        for s in 1..=steps {
            step_two_phase(&mut coupler, &mut vof, &mut beads, dt).map_err(e)?;
            vof.liquid_fraction().for_each_interior(|_, v| {
                gmin = gmin.min(v);
                gmax = gmax.max(v);
            });
            let p = beads.particles();
            let (z, v) = (p.positions()[0].z, -p.velocities()[0].z);
            if z > surface {
                speed_at_surface = v;
            }
            if s % 5 == 0 {
                points.push((s as f64 * dt, v));
            }
        }
        let p = beads.particles();
        let (z_end, v_end) = (p.positions()[0].z, -p.velocities()[0].z);
        let drift = ((vof.liquid_volume() - v0) / v0).abs();
        out.metrics.push(
            Metric::new(
                Kind::Conservation,
                format!("{scheme}: liquid volume drift"),
                drift,
                "1",
                "Σ εγV with the bead's displacement, conserved by the transport: the window of the dam break without particles (fluid/dam-break-2d, 1e-6)",
            )
            .upper(1e-6),
        );
        out.metrics.push(
            Metric::new(
                Kind::Conservation,
                format!("{scheme}: γ below 0 or above 1"),
                (-gmin).max(gmax - 1.0),
                "1",
                "boundedness of the transport, to the pressure solve's tolerance",
            )
            .upper(1e-6),
        );
        out.metrics.push(Metric::info(
            format!("{scheme}: speed at the surface"),
            speed_at_surface,
            "m/s",
            "free fall from 1.5 cm: 0.54 m/s",
        ));
        // In water the bead slows towards its settling speed (0.268 m/s, Schiller–Naumann;
        // the blend is that law at ε → 1): it must end below its speed at the surface and
        // within 15 % of the settling speed (its 0.245 s in water are 4.5 relaxation times
        // of 0.055 s, leaving 1 % of the excess; the rest of the window is the unresolved
        // model's error on cells of 1.25 (quick) and 0.6 bead sizes).
        out.metrics.push(
            Metric::new(
                Kind::Reference,
                format!("{scheme}: speed at t = {end} s over its settling speed"),
                v_end / 0.26765,
                "1",
                "validation/single_particle_terminal_velocity_and_umf.csv (2 mm glass in water)",
            )
            .lower(0.85)
            .upper(1.15),
        );
        out.metrics.push(Metric::info(
            format!("{scheme}: depth below the surface at t = {end} s"),
            surface - z_end,
            "m",
            "for the chart",
        ));
        series.push(Series {
            label: scheme.into(),
            points,
            line: true,
        });
    }
    out.charts.push(Chart {
        name: "speed".into(),
        title: "a 2 mm glass bead dropped into water: falling speed".into(),
        x_label: "t [s]".into(),
        y_label: "−v_z [m/s]".into(),
        log: false,
        series,
    });
    Ok(out)
}

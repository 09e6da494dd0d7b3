//! Beads moving through a periodic gravity-free box of liquid, two-way: the total
//! momentum of fluid, beads and the pending exchange conserved.

use super::*;

pub(super) fn momentum(mode: Mode) -> Result<Outcome, String> {
    let mut out = Outcome::default();
    let (n, h) = (10, 4e-3);
    let g = Grid::from_extent([0.0; 3], [n as f64 * h; 3], [n; 3]).map_err(e)?;
    let b =
        Boundaries::new(&g, std::array::from_fn(|_| PatchKind::Periodic), Vec::new()).map_err(e)?;
    // Inviscid: the viscous term ε∇·τ has a particle share V_p∇·τ that is not modelled,
    // so a viscous fluid would exchange momentum outside the coupling's books.
    let liquid = Fluid {
        density: 998.2,
        viscosity: 0.0,
    };
    let fp = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-13,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, liquid, fp).map_err(e)?;
    let mut beads = world(2500.0, Vec3::zeros())?;
    let mut seed = 11;
    // 27 beads on a jittered lattice in the middle of the box, random velocities.
    for k in 0..27 {
        let at = |q: usize| 0.014 + 0.006 * q as f64;
        let c = Vec3::new(at(k % 3), at((k / 3) % 3), at(k / 9));
        let mut s = ParticleSpec::at_rest(c, 1.0e-3, 0);
        s.velocity = Vec3::new(
            uniform(&mut seed) - 0.5,
            uniform(&mut seed) - 0.5,
            uniform(&mut seed) - 0.5,
        ) * 0.02;
        beads.add_particle(s).map_err(e)?;
    }
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler =
        UnresolvedCoupler::new(params(Box::new(DuPlessisMasliyah)), view).map_err(e)?;
    let dt = 1e-3;
    let steps = if mode == Mode::Quick { 200 } else { 1000 };
    let total = |flow: &FlowModel, c: &dyn Coupler, w: &World| -> Result<Vec3, String> {
        total_momentum(flow, c, w).map(Vec3::from).map_err(e)
    };
    step_flow(&mut coupler, &mut flow, &mut beads, dt).map_err(e)?;
    let p0 = total(&flow, &coupler, &beads)?;
    let scale: f64 = beads
        .particles()
        .masses()
        .iter()
        .zip(beads.particles().velocities())
        .map(|(m, v)| m * v.norm())
        .sum();
    let mut points = Vec::new();
    for s in 1..=steps {
        step_flow(&mut coupler, &mut flow, &mut beads, dt).map_err(e)?;
        if s % 10 == 0 {
            let drift = (total(&flow, &coupler, &beads)? - p0).norm() / scale;
            points.push((s as f64 * dt, drift.max(1e-18)));
        }
    }
    let drift = (total(&flow, &coupler, &beads)? - p0).norm() / scale;
    out.metrics.push(
        Metric::new(
            Kind::Conservation,
            "total momentum drift",
            drift,
            "Σ m|v| of the beads",
            "conservation: the coupling exchanges momentum by one map and its transpose; round-off of O(10⁴) sums a step",
        )
        .upper(1e-10),
    );
    let p = beads.particles();
    let solid: Vec3 = p
        .masses()
        .iter()
        .zip(p.velocities())
        .map(|(m, v)| *m * v)
        .sum();
    out.metrics.push(Metric::info(
        "momentum the beads passed to the fluid",
        (p0 - solid).norm() / scale,
        "Σ m|v| of the beads",
        "how much the exchange moved: the conservation figure is not trivial",
    ));
    out.charts.push(Chart {
        name: "drift".into(),
        title: "total momentum drift, periodic box of liquid and 27 beads".into(),
        x_label: "t [s]".into(),
        y_label: "|P(t) − P(0)| / Σ m|v|".into(),
        log: true,
        series: vec![Series {
            label: "fluid + beads + pending".into(),
            points,
            line: true,
        }],
    });
    Ok(out)
}

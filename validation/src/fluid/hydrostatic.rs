//! Water under air at rest at a density ratio of 1000, in a closed box and under a
//! pressure outlet: the largest spurious speed and the hydrostatic pressure.

use super::*;

/// Water (ρ = 1000) under air (ρ = 1) for the two-phase cases with density ratio 1000.
pub(super) const WATER_AIR_1000: Mixture = Mixture {
    liquid: Fluid {
        density: 1000.0,
        viscosity: 1e-3,
    },
    gas: Fluid {
        density: 1.0,
        viscosity: 1.8e-5,
    },
};

/// Water below z = 0.05 m (on a cell face) under air in a 0.1 m box, closed and with a
/// pressure outlet on top, 1000 steps of 1 ms each: the largest speed and the error
/// against the discrete hydrostatic pressure `p_k − p_{k−1} = −ρ_f g h` (ρ_f the face
/// mean), relative to `ρ_l g H`.
pub(super) fn hydrostatic(_mode: Mode) -> Result<Outcome, String> {
    let n = 16;
    let g = Grid::from_extent([0.0; 3], [0.1, 0.1 / n as f64, 0.1], [n, 1, n])
        .map_err(|e| e.to_string())?;
    let mut metrics = Vec::new();
    for open in [true, false] {
        let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
        if open {
            d[Side::ZMax as usize] = PatchKind::PressureOutlet {
                pressure: 0.0,
                backflow_liquid_fraction: 0.0,
            };
        }
        let b = Boundaries::new(&g, d, Vec::new()).map_err(|e| e.to_string())?;
        let tag = if open { "open" } else { "closed" };
        metrics.extend(hydrostatic_run(&g, b, tag)?);
    }
    Ok(Outcome {
        metrics,
        charts: Vec::new(),
    })
}

pub(super) fn hydrostatic_run(g: &Grid, b: Boundaries, tag: &str) -> Result<Vec<Metric>, String> {
    let n = g.cells()[0];
    let gamma = CellField::from_fn(g, |x| if x.z < 0.05 { 1.0 } else { 0.0 });
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m = TwoPhaseModel::algebraic(
        g,
        b,
        WATER_AIR_1000,
        params,
        AlgebraicParams::default(),
        &gamma,
    )
    .map_err(|e| e.to_string())?;
    let v0 = m.liquid_volume();
    let start = Instant::now();
    let mut max_speed: f64 = 0.0;
    for _ in 0..1000 {
        let info = m
            .step(1e-3, &Forcing::default())
            .map_err(|e| format!("{tag}: {e}"))?;
        max_speed = max_speed.max(info.flow.max_speed);
    }
    let seconds = start.elapsed().as_secs_f64();
    let h = 0.1 / n as f64;
    let rho = |k: usize| WATER_AIR_1000.density(gamma.get(0, 0, k as isize));
    let mut exact = vec![0.0; n];
    for k in 1..n {
        exact[k] = exact[k - 1] - 0.5 * (rho(k - 1) + rho(k)) * 9.81 * h;
    }
    let scale = 1000.0 * 9.81 * 0.05;
    let p = m.flow().pressure();
    let mut err: f64 = 0.0;
    for i in 0..n as isize {
        let off = p.get(i, 0, 0) - exact[0];
        for (k, e) in exact.iter().enumerate() {
            err = err.max((p.get(i, 0, k as isize) - off - e).abs() / scale);
        }
    }
    let drift = ((m.liquid_volume() - v0) / v0).abs();
    let src = "balanced force: ρ_f g and ∇p on the same faces, ρ_f as in β; PCG to 1e-12";
    Ok(vec![
        Metric::new(
            Kind::Reference,
            format!("{tag}-max-speed"),
            max_speed,
            "m/s",
            src,
        )
        .reference(0.0)
        .upper(1e-10),
        Metric::new(
            Kind::Reference,
            format!("{tag}-pressure-rel-error"),
            err,
            "1",
            "discrete hydrostatic p, relative to ρ_l g H",
        )
        .reference(0.0)
        .upper(1e-8),
        Metric::new(
            Kind::Conservation,
            format!("{tag}-liquid-volume-drift"),
            drift,
            "1",
            "Σ γV conserved (no liquid at the boundary)",
        )
        .reference(0.0)
        .upper(1e-12),
        Metric::info(
            format!("{tag}-seconds"),
            seconds,
            "s",
            "1000 steps, 16² cells",
        ),
    ])
}

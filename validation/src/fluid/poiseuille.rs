//! Plane Poiseuille flow driven by a body force: the observed order of the L2 velocity
//! error against the parabolic profile.

use super::*;

/// Steady plane Poiseuille flow on `nz` cells across the channel: relative L2 error.
pub(super) fn poiseuille_error(nz: usize) -> Result<f64, String> {
    let h = 0.01;
    let g = Grid::from_extent([0.0; 3], [4.0 * h / nz as f64, 1e-3, h], [4, 1, nz])
        .map_err(|e| e.to_string())?;
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::Periodic;
    d[Side::XMax as usize] = PatchKind::Periodic;
    let b = Boundaries::new(&g, d, Vec::new()).map_err(|e| e.to_string())?;
    let accel = 1e-3;
    let params = FlowParams {
        gravity: [accel, 0.0, 0.0],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, params).map_err(|e| e.to_string())?;
    let nu = WATER.viscosity / WATER.density;
    let exact = |z: f64| accel / (2.0 * nu) * z * (h - z);
    let umax = exact(h / 2.0);
    let u0 = FaceVelocity::from_fn(&g, |x| Vec3::new(0.5 * exact(x.z), 0.0, 0.0));
    flow.set_velocity(&u0).map_err(|e| e.to_string())?;
    let mut steady = false;
    for _ in 0..2_000_000 {
        let dt = flow.max_dt().min();
        let info = flow
            .step(dt, &Forcing::default())
            .map_err(|e| e.to_string())?;
        // Steady when the acceleration over a viscous time is below 1e-7 of the speed.
        if info.max_acceleration * (h * h / nu) < 1e-7 * umax {
            steady = true;
            break;
        }
    }
    if !steady {
        return Err(format!(
            "Poiseuille flow on {nz} cells did not reach steady state"
        ));
    }
    let mut sum = 0.0;
    for k in 0..nz {
        let z = g.centre_coordinate(Axis::Z, k);
        let e = flow.velocity().x.get(0, 0, k as isize) - exact(z);
        sum += e * e;
    }
    Ok((sum / nz as f64).sqrt() / umax)
}

pub(super) fn poiseuille(mode: Mode) -> Result<Outcome, String> {
    let sizes: &[usize] = match mode {
        Mode::Quick => &[8, 16, 32],
        Mode::Full => &[8, 16, 32, 64],
    };
    let mut errors = Vec::new();
    for &n in sizes {
        errors.push((n as f64, poiseuille_error(n)?));
    }
    let mut metrics = Vec::new();
    let mut lowest = f64::INFINITY;
    for w in errors.windows(2) {
        let order = (w[0].1 / w[1].1).ln() / (w[1].0 / w[0].0).ln();
        lowest = lowest.min(order);
        metrics.push(Metric::info(
            format!("order-{}-{}", w[0].0, w[1].0),
            order,
            "1",
            "log(e_coarse/e_fine)/log 2",
        ));
    }
    for &(n, e) in &errors {
        metrics.push(Metric::info(
            format!("l2-error-{n}"),
            e,
            "1",
            "‖u − u_exact‖₂/u_max, u_exact = g z (H − z)/(2ν)",
        ));
    }
    metrics.insert(
        0,
        Metric::new(
            Kind::Order,
            "observed-order-min",
            lowest,
            "1",
            "second-order MAC discretisation; exact profile g z (H − z)/(2ν)",
        )
        .reference(2.0)
        .lower(1.8),
    );
    let chart = Chart {
        name: "poiseuille-error".into(),
        title: "plane Poiseuille flow: L2 error of u".into(),
        x_label: "cells across the channel".into(),
        y_label: "relative L2 error".into(),
        log: true,
        series: vec![
            Series {
                label: "sluice-vof".into(),
                points: errors.clone(),
                line: true,
            },
            Series {
                label: "slope 2".into(),
                points: errors
                    .iter()
                    .map(|&(n, _)| (n, errors[0].1 * (errors[0].0 / n).powi(2)))
                    .collect(),
                line: true,
            },
        ],
    };
    Ok(Outcome {
        metrics,
        charts: vec![chart],
    })
}

//! Flow model: projection, Poiseuille order, time-step limits, failures, parity.

use sluice_mesh::{
    Axis, Boundaries, CellField, FaceVelocity, Grid, PatchKind, Side, StaggeredVector,
    TimeFunction, Vec3, divergence,
};
use sluice_vof::{
    FlowError, FlowModel, FlowParams, Fluid, Forcing, PreconditionerKind, SolveError, SolveParams,
    TimeStepControl,
};

const WATER: Fluid = Fluid {
    density: 1000.0,
    viscosity: 1e-3,
};

/// Plane channel, periodic in x, walls at z = 0 and z = H, driven by a body force.
/// Returns the L2 error of u against g z (H − z) / (2ν).
fn poiseuille_error(nz: usize) -> f64 {
    let h = 0.01;
    let g = Grid::from_extent([0.0; 3], [4.0 * h / nz as f64, 1e-3, h], [4, 1, nz]).unwrap();
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::Periodic;
    d[Side::XMax as usize] = PatchKind::Periodic;
    let b = Boundaries::new(&g, d, Vec::new()).unwrap();
    let accel = 1e-3;
    let params = FlowParams {
        gravity: [accel, 0.0, 0.0],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, params).unwrap();
    let nu = WATER.viscosity / WATER.density;
    // Start from the exact profile's half to shorten the transient.
    let exact = |z: f64| accel / (2.0 * nu) * z * (h - z);
    let u0 = FaceVelocity::from_fn(&g, |x| Vec3::new(0.5 * exact(x.z), 0.0, 0.0));
    flow.set_velocity(&u0).unwrap();
    let umax = exact(h / 2.0);
    for _ in 0..200_000 {
        let dt = flow.max_dt().min();
        let info = flow.step(dt, &Forcing::default()).unwrap();
        if info.max_acceleration * (h * h / nu) < 1e-5 * umax {
            break;
        }
    }
    let mut sum = 0.0;
    let mut count = 0.0;
    for k in 0..nz as isize {
        let z = g.centre_coordinate(Axis::Z, k as usize);
        let e = flow.velocity().x.get(0, 0, k) - exact(z);
        sum += e * e;
        count += 1.0;
    }
    (sum / count).sqrt() / umax
}

#[test]
fn poiseuille_converges_at_second_order() {
    let errs: Vec<f64> = [6, 12, 24].iter().map(|&n| poiseuille_error(n)).collect();
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(order >= 1.8, "errors {errs:?}: order {order}");
    }
}

/// A 2-D box with an inlet pulse at the bottom-left and a pressure outlet on the right,
/// started with a random velocity field.
fn inlet_outlet(n: usize) -> (FlowModel, Grid) {
    let g = Grid::from_extent([0.0; 3], [1.0, 0.1, 1.0], [n, 1, n]).unwrap();
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let inlet = sluice_mesh::Patch {
        name: "jet".into(),
        side: Side::ZMin,
        lo: [n / 4, 0],
        hi: [n / 2, 1],
        kind: PatchKind::VelocityInlet {
            speed: TimeFunction::Pulse {
                t0: 0.0,
                t1: 0.05,
                on: 0.5,
                off: 0.1,
            },
            liquid_fraction: 1.0,
        },
    };
    let b = Boundaries::new(&g, d, vec![inlet]).unwrap();
    let params = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-10,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, params).unwrap();
    let u0 = FaceVelocity::from_fn(&g, |x| {
        Vec3::new(
            (7.0 * x.x).sin() * (3.0 * x.z).cos(),
            0.0,
            (5.0 * x.z + 1.0).cos() * x.x,
        )
    });
    flow.set_velocity(&u0).unwrap();
    (flow, g)
}

#[test]
fn projection_is_divergence_free_with_inlet_pulse_and_outlet() {
    let (mut flow, g) = inlet_outlet(32);
    let mut div = CellField::zeros(&g);
    for step in 0..20 {
        let dt = flow.max_dt().min().min(5e-3);
        let info = flow.step(dt, &Forcing::default()).unwrap();
        divergence(flow.velocity(), &mut div).unwrap();
        let max = div.interior_max_abs();
        assert!(max <= 1e-7, "step {step}: max |div u| = {max:e}");
        assert!((info.max_divergence - max).abs() <= 1e-12);
        // The inlet carries the pulse speed of the time the step ends at.
        let t = flow.time();
        let expect = if t < 0.05 { 0.5 } else { 0.1 };
        assert_eq!(flow.velocity().z.get(10, 0, 0), expect);
        assert_eq!(flow.velocity().z.get(20, 0, 0), 0.0);
    }
    // The outlet passes what the inlet brings (continuity in a box with one outlet).
    let inflow: f64 = (8..16).map(|i| flow.velocity().z.get(i, 0, 0)).sum::<f64>();
    let outflow: f64 = (0..32)
        .map(|k| flow.velocity().x.get(32, 0, k))
        .sum::<f64>();
    assert!((inflow - outflow).abs() < 1e-6, "in {inflow} out {outflow}");
}

#[test]
fn time_step_honours_cfl_and_growth() {
    let (mut flow, g) = inlet_outlet(16);
    let mut control = TimeStepControl::new(1.0, 1.1);
    let h = g.spacing();
    let mut previous: Option<f64> = None;
    for _ in 0..10 {
        let limits = flow.max_dt();
        let dt = control.next(&limits.all());
        assert!(dt <= limits.advective.dt && dt <= limits.viscous.dt);
        if let Some(p) = previous {
            assert!(dt <= 1.1 * p * (1.0 + 1e-12));
        }
        // The Courant number of the state the step starts from.
        let u = flow.velocity();
        let courant = dt * (u.x.interior_max_abs() / h[0] + u.z.interior_max_abs() / h[2]);
        assert!(
            courant <= flow.params().cfl * (1.0 + 1e-12),
            "courant {courant}"
        );
        flow.step(dt, &Forcing::default()).unwrap();
        previous = Some(dt);
    }
    assert_eq!(limits_name(&flow), "advective");
}

fn limits_name(flow: &FlowModel) -> &'static str {
    flow.max_dt().binding().name
}

#[test]
fn non_converging_pressure_solve_is_a_typed_error_with_history() {
    let g = Grid::from_extent([0.0; 3], [1.0, 0.1, 1.0], [32, 1, 32]).unwrap();
    let b = Boundaries::walls(&g);
    let params = FlowParams {
        gravity: [0.3, 0.0, -9.81],
        pressure: SolveParams {
            max_iters: 2,
            rel_tolerance: 1e-14,
            preconditioner: PreconditionerKind::Jacobi,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, params).unwrap();
    match flow.step(1e-3, &Forcing::default()) {
        Err(FlowError::Pressure {
            step: 0,
            source:
                SolveError::NoConvergence {
                    iterations,
                    residual,
                    history,
                },
        }) => {
            assert_eq!(iterations, 2);
            assert!(residual > 1e-14);
            assert!(history.len() >= 2 && history[0] > 0.0, "{history:?}");
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

#[test]
fn non_finite_value_is_reported_with_field_cell_and_step() {
    let (mut flow, g) = inlet_outlet(16);
    flow.step(1e-3, &Forcing::default()).unwrap();
    let mut source = StaggeredVector::zeros(&g);
    source.x.set(5, 0, 7, f64::NAN);
    let forcing = Forcing {
        source: Some(&source),
        ..Forcing::default()
    };
    match flow.step(1e-3, &forcing) {
        Err(FlowError::NonFinite {
            step,
            field,
            sample,
            value,
        }) => {
            assert_eq!(step, 1);
            assert_eq!(field, "predicted velocity.x");
            assert_eq!(sample, [5, 0, 7]);
            assert!(value.is_nan());
        }
        other => panic!("expected a non-finite report, got {other:?}"),
    }
}

#[test]
fn implicit_drag_and_void_fraction_keep_the_projection_consistent() {
    let (mut flow, g) = inlet_outlet(16);
    let eps_old = CellField::from_fn(&g, |x| 0.6 + 0.3 * (3.0 * x.x).sin() * x.z);
    let eps_new = CellField::from_fn(&g, |x| 0.6 + 0.3 * (3.0 * x.x + 0.01).sin() * x.z);
    let drag = StaggeredVector::filled(&g, 50.0);
    let forcing = Forcing {
        implicit: Some(&drag),
        void_fraction: Some(sluice_vof::VoidFraction {
            old: &eps_old,
            new: &eps_new,
        }),
        ..Forcing::default()
    };
    let info = flow.step(2e-3, &forcing).unwrap();
    // ∇·(ε_f u) = −∂ε/∂t to the solver tolerance (relative to the source size).
    assert!(info.max_divergence < 1e-6, "{info:?}");
}

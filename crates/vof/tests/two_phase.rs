//! Two-phase flow: hydrostatic balance at a density ratio of 1000, and a coarse dam
//! break (front advances, volume conserved).

mod common;

use common::WATER_AIR;
use sluice_mesh::{Axis, Boundaries, CellField, Grid, PatchKind, Side};
use sluice_vof::{
    AlgebraicParams, FlowParams, Fluid, Forcing, Mixture, SolveParams, TimeStepControl,
    TwoPhaseModel,
};

fn params() -> FlowParams {
    FlowParams {
        gravity: [0.0, 0.0, -9.81],
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    }
}

/// Walls, and a pressure outlet (gas backflow) on top.
fn open_top(g: &Grid) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    Boundaries::new(g, d, Vec::new()).unwrap()
}

/// Water below z = 0.05 m (on a cell face) under air in a 0.1 m box open on top and
/// closed, 16 × 16, 200 steps of 1 ms.
#[test]
fn hydrostatic_water_under_air_stays_at_rest() {
    let n = 16;
    let g = Grid::from_extent([0.0; 3], [0.1, 0.1 / n as f64, 0.1], [n, 1, n]).unwrap();
    hydrostatic_case(&g, open_top(&g));
    hydrostatic_case(&g, Boundaries::walls(&g));
}

fn hydrostatic_case(g: &Grid, b: Boundaries) {
    let g = g.clone();
    let n = g.cells()[0];
    let gamma = CellField::from_fn(&g, |x| if x.z < 0.05 { 1.0 } else { 0.0 });
    let mut m = TwoPhaseModel::algebraic(
        &g,
        b,
        WATER_AIR,
        params(),
        AlgebraicParams::default(),
        &gamma,
    )
    .unwrap();
    let v0 = m.liquid_volume();
    let mut max_speed: f64 = 0.0;
    for _ in 0..200 {
        let info = m.step(1e-3, &Forcing::default()).unwrap();
        max_speed = max_speed.max(info.flow.max_speed);
    }
    // The pressure solve at 1e-12 leaves ≈1e-13 m/s after 200 steps (2e-12 open and
    // 1.5e-11 closed after 1000); 1e-10 is the specification.
    assert!(max_speed <= 1e-10, "largest speed {max_speed:e} m/s");
    assert!(((m.liquid_volume() - v0) / v0).abs() < 1e-12);
    // Discrete hydrostatic pressure: p_k − p_{k−1} = −ρ_f g h with ρ_f the face mean.
    let h = 0.1 / n as f64;
    let rho = |k: isize| WATER_AIR.density(gamma.get(0, 0, k));
    let mut exact = vec![0.0; n];
    for k in 1..n {
        exact[k] = exact[k - 1] - 0.5 * (rho(k as isize - 1) + rho(k as isize)) * 9.81 * h;
    }
    let scale = 1000.0 * 9.81 * 0.05;
    let p = m.flow().pressure();
    for i in 0..n as isize {
        let off = p.get(i, 0, 0) - exact[0];
        for (k, e) in exact.iter().enumerate() {
            let err = (p.get(i, 0, k as isize) - off - e).abs() / scale;
            assert!(err < 1e-8, "cell ({i}, {k}): relative error {err:e}");
        }
    }
}

/// Martin & Moyce dam break on a coarse grid (a/5): the front moves only forward and
/// the liquid volume is conserved.
#[test]
fn coarse_dam_break_front_advances_and_conserves_volume() {
    let a = 0.05715;
    let (nx, nz) = (40, 13);
    let h = a / 5.0;
    let g = Grid::from_extent([0.0; 3], [nx as f64 * h, h, nz as f64 * h], [nx, 1, nz]).unwrap();
    let gamma = CellField::from_fn(&g, |x| if x.x < a && x.z < 2.0 * a { 1.0 } else { 0.0 });
    let b = open_top(&g);
    let p = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        cfl: 0.3,
        ..FlowParams::default()
    };
    let mut m =
        TwoPhaseModel::algebraic(&g, b, WATER_AIR, p, AlgebraicParams::default(), &gamma).unwrap();
    let v0 = m.liquid_volume();
    let mut control = TimeStepControl::new(1e-3, 1.2);
    let mut front = a;
    while m.time() < 0.15 {
        let dt = control.next(&m.max_dt().all());
        let info = m.step(dt, &Forcing::default()).unwrap();
        assert!(info.interface.min >= -1e-9 && info.interface.max <= 1.0 + 1e-9);
        let gm = m.liquid_fraction();
        let mut x = 0.0;
        for i in 0..nx as isize {
            if gm.get(i, 0, 0) > 0.5 {
                x = g.face_coordinate(Axis::X, i as usize + 1);
            }
        }
        // The floor-row front may stall for a step but never retreats by a cell.
        assert!(
            x >= front - 1e-12,
            "front went back from {front} to {x} at t = {}",
            m.time()
        );
        front = front.max(x);
    }
    assert!(front > 2.0 * a, "front only at x/a = {}", front / a);
    let dv = ((m.liquid_volume() - v0) / v0).abs();
    assert!(dv < 1e-6, "relative volume change {dv:e}");
}

/// The mass-consistent momentum: a water disc carried by a uniform stream of air
/// (density ratio 1000, no gravity, inviscid, periodic in x, free-slip in z) keeps the
/// velocity uniform: the conservative predictor `(M^n u − Δt ∇·(m u))/M*` returns `u`
/// only because `M* = M^n − Δt ∇·m_cv` is built from the same mass flux `m` as the
/// momentum flux (a mismatch of the two would kick the velocity at the interface).
#[test]
fn uniform_stream_carries_a_dense_disc_without_disturbance() {
    let n = 32;
    let g = Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap();
    let gamma = CellField::from_fn(&g, |x| {
        if (x.x - 0.5).powi(2) + (x.z - 0.5).powi(2) < 0.04 {
            1.0
        } else {
            0.0
        }
    });
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
    d[Side::XMin as usize] = PatchKind::Periodic;
    d[Side::XMax as usize] = PatchKind::Periodic;
    let b = Boundaries::new(&g, d, Vec::new()).unwrap();
    let inviscid = Mixture {
        liquid: Fluid {
            density: 1000.0,
            viscosity: 0.0,
        },
        gas: Fluid {
            density: 1.0,
            viscosity: 0.0,
        },
    };
    let p = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut m =
        TwoPhaseModel::algebraic(&g, b, inviscid, p, AlgebraicParams::default(), &gamma).unwrap();
    let mut u = sluice_mesh::FaceVelocity::zeros(&g);
    u.x.fill(1.0);
    m.set_velocity(&u).unwrap();
    let v0 = m.liquid_volume();
    for _ in 0..64 {
        let dt = m.max_dt().min();
        m.step(dt, &Forcing::default()).unwrap();
    }
    let v = m.flow().velocity();
    let dev = (v.x.interior_max_abs() - 1.0)
        .abs()
        .max(v.z.interior_max_abs());
    let mut min_u: f64 = f64::INFINITY;
    v.x.for_each_interior(|_, x| min_u = min_u.min(x));
    // Round-off of 64 steps of a projection at 1e-12: 1e-9 is far below any kick.
    assert!(
        dev < 1e-9 && (min_u - 1.0).abs() < 1e-9,
        "velocity deviates by {dev:e}, min u {min_u}"
    );
    assert!(((m.liquid_volume() - v0) / v0).abs() < 1e-12);
}

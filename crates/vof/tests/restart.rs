//! A run restored from [`TwoPhaseModel::state`] continues bit for bit: a collapsing
//! column with surface tension, 2 × 40 steps uninterrupted against 40 steps, a
//! restore into a fresh model and 40 more.

mod common;

use common::WATER_AIR;
use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side};
use sluice_vof::{
    AlgebraicParams, CurvatureMethod, FlowParams, Forcing, GeometricParams, NormalMethod,
    SurfaceTension, TimeStepControl, TwoPhaseModel,
};

#[derive(Clone, Copy, Debug)]
enum Scheme {
    Algebraic,
    Geometric,
}

fn model(scheme: Scheme) -> TwoPhaseModel {
    let n = 24;
    let g = Grid::from_extent([0.0; 3], [0.1, 0.1 / n as f64, 0.1], [n, 1, n]).unwrap();
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(&g, d, Vec::new()).unwrap();
    let mixture = WATER_AIR;
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        ..FlowParams::default()
    };
    let gamma = CellField::from_fn(&g, |c| if c.x < 0.04 && c.z < 0.06 { 1.0 } else { 0.0 });
    let mut m = match scheme {
        Scheme::Algebraic => {
            TwoPhaseModel::algebraic(&g, b, mixture, params, AlgebraicParams::default(), &gamma)
        }
        Scheme::Geometric => TwoPhaseModel::geometric(
            &g,
            b,
            mixture,
            params,
            GeometricParams {
                normal: NormalMethod::Elvira,
                ..GeometricParams::default()
            },
            &gamma,
        ),
    }
    .unwrap();
    m.set_surface_tension(SurfaceTension {
        coefficient: 0.07,
        curvature: CurvatureMethod::HeightFunction,
        ..SurfaceTension::default()
    })
    .unwrap();
    m
}

/// `steps` adaptive steps, the controller's last step carried in `last`.
fn advance(m: &mut TwoPhaseModel, control: &mut TimeStepControl, steps: usize) {
    for _ in 0..steps {
        let dt = control.next(&m.max_dt().all());
        m.step(dt, &Forcing::default()).unwrap();
    }
}

fn bits(f: &CellField) -> Vec<u64> {
    let mut v = Vec::new();
    f.for_each_interior(|_, x| v.push(x.to_bits()));
    v
}

#[test]
fn a_restored_run_continues_bit_for_bit() {
    for scheme in [Scheme::Algebraic, Scheme::Geometric] {
        let mut whole = model(scheme);
        let mut control = TimeStepControl::new(1e-3, 1.2);
        advance(&mut whole, &mut control, 40);
        let saved = whole.state();
        let saved_control = control;
        advance(&mut whole, &mut control, 40);

        let mut resumed = model(scheme);
        resumed.restore(&saved).unwrap();
        let mut control = saved_control;
        assert_eq!(resumed.time(), saved.time);
        advance(&mut resumed, &mut control, 40);

        assert_eq!(resumed.flow().steps(), 80);
        assert_eq!(
            resumed.time().to_bits(),
            whole.time().to_bits(),
            "{scheme:?}: time"
        );
        assert_eq!(
            bits(resumed.liquid_fraction()),
            bits(whole.liquid_fraction()),
            "{scheme:?}: liquid fraction"
        );
        assert_eq!(
            bits(resumed.flow().pressure()),
            bits(whole.flow().pressure()),
            "{scheme:?}: pressure"
        );
        let (a, b) = (resumed.flow().velocity(), whole.flow().velocity());
        let mut same = true;
        a.z.for_each_interior(|[i, j, k], v| same &= v.to_bits() == b.z.get(i, j, k).to_bits());
        a.x.for_each_interior(|[i, j, k], v| same &= v.to_bits() == b.x.get(i, j, k).to_bits());
        assert!(same, "{scheme:?}: velocity");
        // The column moved: the test compares a flow, not a fluid at rest.
        assert!(whole.flow().velocity().z.interior_max_abs() > 1e-3);
    }
}

#[test]
fn a_state_from_another_grid_or_out_of_range_is_refused() {
    let mut m = model(Scheme::Algebraic);
    let mut bad = m.state();
    bad.liquid_fraction.set(3, 0, 4, 1.5);
    let e = m.restore(&bad).unwrap_err().to_string();
    assert!(
        e.contains("restored liquid fraction 1.5 at cell [3, 0, 4]"),
        "{e}"
    );
    let g = Grid::from_extent([0.0; 3], [0.1, 0.01, 0.1], [10, 1, 10]).unwrap();
    let mut other = m.state();
    other.liquid_fraction = CellField::zeros(&g);
    assert!(m.restore(&other).is_err());
    // Unchanged by the refused restores.
    assert_eq!(m.time(), 0.0);
}

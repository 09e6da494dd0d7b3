//! A pressure outlet under backflow: the total-pressure condition
//! `p_b = p₀ − ½ρ_b u_n²` on inflow faces (OpenFOAM's `totalPressure` with
//! `pressureInletOutletVelocity`).

use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side, TimeFunction};
use sluice_vof::{
    AlgebraicParams, FlowModel, FlowParams, Fluid, Forcing, Mixture, SolveParams, SurfaceTension,
    TimeStepControl, TwoPhaseModel,
};

/// Water and air as in the program's built-in dam break.
const WATER_AIR: Mixture = Mixture {
    liquid: Fluid {
        density: 998.2,
        viscosity: 1.0e-3,
    },
    gas: Fluid {
        density: 1.2,
        viscosity: 1.85e-5,
    },
};

/// The program's built-in dam break without its beads: a tank 0.2 × 0.1 × 0.3 m of
/// 10 mm cells, walls but a pressure outlet (gas backflow) on top, a water column
/// 0.05 m long, 0.1 m wide and 0.1 m high at the x = 0 wall under air, with the scene's
/// surface tension, Courant number 0.3 and steps of at most 1 ms. Its surge runs up the
/// far wall and splashes against the top from about 0.5 s, where the outlet draws gas
/// back in.
fn splash() -> TwoPhaseModel {
    let g = Grid::from_extent([0.0; 3], [0.2, 0.1, 0.3], [20, 10, 30]).unwrap();
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(&g, sides, Vec::new()).unwrap();
    let gamma = CellField::from_fn(&g, |x| if x.x < 0.05 && x.z < 0.1 { 1.0 } else { 0.0 });
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        cfl: 0.3,
        ..FlowParams::default()
    };
    let mut m =
        TwoPhaseModel::algebraic(&g, b, WATER_AIR, params, AlgebraicParams::default(), &gamma)
            .unwrap();
    m.set_surface_tension(SurfaceTension::csf(0.0728)).unwrap();
    m
}

/// With a fixed static pressure and zero-gradient velocity on inflow faces, the gas
/// that the splash draws in next to the y = 0.1 m wall sped up 1.5× every 4 ms, past
/// 7.3 m/s at t = 0.633 s (and to 50 m/s by 0.64 s in the program). With the total
/// pressure the run passes t = 0.8 s, well after that, with its speeds bounded, and the
/// liquid volume changes only by what the splash throws out through the top.
#[test]
fn splash_against_an_open_top_stays_stable() {
    // Free fall over the tank's height gives √(2gH) = 2.43 m/s; the surge and its
    // splash move at about that speed, and gas squeezed between the splash and the top
    // at a few times it. The program stops a run as unstable at ten times its speed
    // bound (≈ 5 m/s with the capillary speed); 3√(2gH) = 7.3 m/s separates a bounded
    // splash from the growth to 50 m/s without the total pressure.
    let bound = 3.0 * (2.0 * 9.81 * 0.3f64).sqrt();
    let mut m = splash();
    let v0 = m.liquid_volume();
    let mut control = TimeStepControl::new(1e-3, 1.2);
    let (mut max_speed, mut entered, mut steps) = (0.0f64, 0.0, 0);
    let mut late_speed = 0.0f64;
    while m.time() < 0.8 {
        let dt = control.next(&m.max_dt().all());
        let info = m.step(dt, &Forcing::default()).unwrap();
        max_speed = max_speed.max(info.flow.max_speed);
        assert!(
            info.flow.max_speed < bound,
            "t = {:.4} s: largest speed {} m/s",
            m.time(),
            info.flow.max_speed
        );
        if m.time() > 0.5 {
            late_speed = late_speed.max(info.flow.max_speed);
        }
        entered += info.interface.boundary_inflow;
        steps += 1;
    }
    let drift = (m.liquid_volume() - v0 - entered) / v0;
    println!(
        "{steps} steps to t = {:.3} s: largest speed {max_speed:.3} m/s ({late_speed:.3} after 0.5 s), liquid through the outlet {:e} of the volume, drift {drift:e}",
        m.time(),
        entered / v0,
    );
    // Σ εγV changes only by the boundary flux the scheme reports (10⁻¹⁵ per step of
    // round-off in the interface tests); over ~900 steps 1e-12.
    assert!(drift.abs() < 1e-12, "liquid volume drift {drift:e}");
    // Only gas flows back in (backflow γ = 0): the outlet's liquid flux may take
    // liquid out of the splash but never brings any in.
    assert!(
        entered / v0 < 1e-12,
        "liquid entered through the outlet: {entered:e} m³"
    );
}

/// A column drained from below: a velocity inlet of speed −U at the bottom pulls the
/// fluid out, so it enters through the pressure outlet that spans the top. By continuity
/// the outlet face carries the inflow U, and fluid drawn from rest at p₀ outside reaches
/// it at the static pressure p₀ − ½ρU² (Bernoulli along the inflow streamline). The
/// column (one cell across, free-slip walls, no gravity) flows uniformly, so nothing
/// accelerates or shears it inside and the pressure of every cell, which the solve
/// returns from the outlet's Dirichlet value, is that face pressure.
#[test]
fn inflow_face_pressure_is_the_total_pressure_minus_the_dynamic_pressure() {
    for &(n, speed) in &[(8usize, 0.5f64), (16, 0.5), (16, 2.0)] {
        let g = Grid::from_extent([0.0; 3], [0.1, 0.1, 1.0], [1, 1, n]).unwrap();
        let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
        sides[Side::ZMin as usize] = PatchKind::VelocityInlet {
            speed: TimeFunction::Constant(-speed),
            liquid_fraction: 1.0,
        };
        let p0 = 250.0;
        sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
            pressure: p0,
            backflow_liquid_fraction: 1.0,
        };
        let b = Boundaries::new(&g, sides, Vec::new()).unwrap();
        let rho = 1000.0;
        let params = FlowParams {
            pressure: SolveParams {
                rel_tolerance: 1e-12,
                ..SolveParams::default()
            },
            ..FlowParams::default()
        };
        let fluid = Fluid {
            density: rho,
            viscosity: 1e-3,
        };
        let mut flow = FlowModel::new(&g, b, fluid, params).unwrap();
        let mut control = TimeStepControl::new(1e-2, 1.2);
        for _ in 0..200 {
            let dt = control.next(&flow.max_dt().all());
            flow.step(dt, &Forcing::default()).unwrap();
        }
        let top = n as isize;
        let w = flow.velocity().z.get(0, 0, top);
        // The boundary face's static pressure is the mean of the last cell and its
        // ghost (the Dirichlet value of the face).
        let p = flow.pressure();
        let face = 0.5 * (p.get(0, 0, top - 1) + p.get(0, 0, top));
        let expected = p0 - 0.5 * rho * speed * speed;
        println!("n = {n}, U = {speed}: w = {w}, face pressure {face} Pa, expected {expected} Pa");
        // The outlet face carries the inlet's flux to the solver tolerance (1e-12).
        assert!((w + speed).abs() < 1e-9 * speed, "outlet face speed {w}");
        // Uniform flow: the face pressure is the Dirichlet value exactly and the
        // column's pressure is uniform at it (no acceleration, no shear on free-slip
        // walls); 1e-9 of ½ρU² is the solver tolerance.
        let dynamic = 0.5 * rho * speed * speed;
        assert!(
            (face - expected).abs() < 1e-9 * dynamic,
            "face pressure {face} Pa, expected {expected} Pa"
        );
        let bottom = p.get(0, 0, 0);
        assert!(
            (bottom - expected).abs() < 1e-9 * dynamic,
            "bottom cell {bottom} Pa, expected {expected} Pa"
        );
    }
}

//! A fluid at rest in a fixed porous layer: the volume-averaged formulation
//! ([`Formulation`]) decides the pressure gradient there. Model A must keep the
//! hydrostatic `∇p = ρg` inside the layer (the paper's equation (3) taken literally gives
//! `ρg/ε`); model B without the particles' buoyancy reaction gives `ερg`.

use sluice_mesh::{Boundaries, CellField, Grid};
use sluice_vof::{
    AlgebraicParams, FlowModel, FlowParams, Fluid, Forcing, Formulation, GeometricParams, Mixture,
    SolveParams, TwoPhaseModel, VoidFraction,
};

const WATER: Fluid = Fluid {
    density: 998.2,
    viscosity: 1.0e-3,
};
const AIR: Fluid = Fluid {
    density: 1.2,
    viscosity: 1.85e-5,
};
const G: f64 = 9.81;
/// Height of the box (m); the porous layer fills its lower 30 %.
const H: f64 = 0.1;

fn grid() -> Grid {
    Grid::from_extent([0.0; 3], [0.05, 0.005, H], [10, 1, 20]).unwrap()
}

/// ε = 0.4 in the layer z < 0.3 H, 1 above, with a one-cell ramp at its top (a void
/// fraction that varies across faces, as a bed's does).
fn layer(g: &Grid) -> CellField {
    CellField::from_fn(g, |x| {
        let top = 0.3 * H;
        if x.z < top - 0.0025 {
            0.4
        } else if x.z < top + 0.0025 {
            0.7
        } else {
            1.0
        }
    })
}

fn params(formulation: Formulation) -> FlowParams {
    FlowParams {
        gravity: [0.0, 0.0, -G],
        formulation,
        // At rest the right-hand side is round-off; the absolute floor (a divergence of
        // 1e-8 s⁻² × Δt = 1e-3 s, a velocity error of 5e-14 m/s across a 5 mm cell)
        // stops CG before it iterates on noise.
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            abs_tolerance: 1e-8,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    }
}

/// The largest relative deviation of the vertical pressure difference between
/// neighbouring cells of the column `i` from `ρ g Δz`, over the rows `k0..k1`.
fn gradient_error(p: &CellField, i: isize, k0: isize, k1: isize, rho_g: f64, dz: f64) -> f64 {
    (k0..k1)
        .map(|k| {
            let dp = p.get(i, 0, k) - p.get(i, 0, k + 1);
            (dp / (rho_g * dz) - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// Relative tolerance of the hydrostatic balance: the projection's cancellation is exact
/// in exact arithmetic, so what remains is the solver tolerance (1e-12 relative to the
/// right-hand side) amplified by the ~20 cells of the column and the absolute floor
/// below: 1e-10 holds with two orders to spare in the measured runs.
const BALANCE: f64 = 1e-10;

#[test]
fn model_a_keeps_a_fluid_in_a_porous_layer_hydrostatic() {
    let g = grid();
    let eps = layer(&g);
    let mut flow =
        FlowModel::new(&g, Boundaries::walls(&g), WATER, params(Formulation::A)).unwrap();
    let forcing = Forcing {
        void_fraction: Some(VoidFraction {
            old: &eps,
            new: &eps,
        }),
        ..Forcing::default()
    };
    let mut speed: f64 = 0.0;
    for _ in 0..50 {
        speed = speed.max(flow.step(1e-3, &forcing).unwrap().max_speed);
    }
    // At rest to the solver's round-off: the pressure balances ε ρ g on every face.
    assert!(speed < 1e-12, "largest speed {speed} m/s");
    let dz = H / 20.0;
    // Inside the layer (rows 0..5), across its ramp (5..7) and above it (7..19).
    let err = gradient_error(flow.pressure(), 4, 0, 19, WATER.density * G, dz);
    assert!(err < BALANCE, "∇p deviates from ρg by {err:e}");
}

#[test]
fn model_b_without_the_buoyancy_reaction_gives_eps_rho_g_in_the_layer() {
    // Model B puts the particles' buoyancy reaction (1 − ε)ρg on the fluid through the
    // coupling; the fluid alone balances ∇p = ερg, which pins that the fluid side of the
    // set is what Zhou et al. (2010) write.
    let g = grid();
    let eps = layer(&g);
    let mut flow =
        FlowModel::new(&g, Boundaries::walls(&g), WATER, params(Formulation::B)).unwrap();
    let forcing = Forcing {
        void_fraction: Some(VoidFraction {
            old: &eps,
            new: &eps,
        }),
        ..Forcing::default()
    };
    for _ in 0..20 {
        let info = flow.step(1e-3, &forcing).unwrap();
        assert!(info.max_speed < 1e-12, "{info:?}");
    }
    let dz = H / 20.0;
    let err = gradient_error(flow.pressure(), 4, 0, 4, 0.4 * WATER.density * G, dz);
    assert!(err < BALANCE, "∇p deviates from ερg by {err:e}");
    let err = gradient_error(flow.pressure(), 4, 8, 19, WATER.density * G, dz);
    assert!(
        err < BALANCE,
        "∇p deviates from ρg above the layer by {err:e}"
    );
}

/// Water to 0.7 H over the layer, air above, closed box with an outlet on top.
fn two_phase_at_rest(geometric: bool) {
    let g = grid();
    let eps = layer(&g);
    let gamma = CellField::from_fn(&g, |x| if x.z < 0.7 * H { 1.0 } else { 0.0 });
    let mixture = Mixture {
        liquid: WATER,
        gas: AIR,
    };
    let b = Boundaries::walls(&g);
    let p = params(Formulation::A);
    let mut vof = if geometric {
        TwoPhaseModel::geometric(&g, b, mixture, p, GeometricParams::default(), &gamma).unwrap()
    } else {
        TwoPhaseModel::algebraic(&g, b, mixture, p, AlgebraicParams::default(), &gamma).unwrap()
    };
    let forcing = Forcing {
        void_fraction: Some(VoidFraction {
            old: &eps,
            new: &eps,
        }),
        ..Forcing::default()
    };
    // The first step hands the model its void fraction; the liquid volume Σ εγV is
    // counted from there.
    vof.step(1e-3, &forcing).unwrap();
    let v0 = vof.liquid_volume();
    for _ in 0..50 {
        let info = vof.step(1e-3, &forcing).unwrap();
        assert!(info.flow.max_speed < 1e-12, "{info:?}");
    }
    // The interface lies on a cell face, so the liquid below it is exactly hydrostatic.
    let dz = H / 20.0;
    let err = gradient_error(vof.flow().pressure(), 4, 0, 12, WATER.density * G, dz);
    assert!(
        err < BALANCE,
        "∇p deviates from ρg under the free surface by {err:e}"
    );
    assert!(((vof.liquid_volume() - v0) / v0).abs() < 1e-14);
}

#[test]
fn a_porous_layer_under_a_free_surface_stays_at_rest_algebraic() {
    two_phase_at_rest(false);
}

#[test]
fn a_porous_layer_under_a_free_surface_stays_at_rest_geometric() {
    two_phase_at_rest(true);
}

/// A porous blob (ε = 1 − 0.3 e^{−r²/R²}) moves through a closed tank full of liquid at
/// 2 cm/s; the flow keeps its continuity ∂ε/∂t + ∇·(εu) = 0. γ must stay 1: the
/// transport uses the void-fraction pair its flux was projected for.
fn blob_in_a_full_tank(geometric: bool) -> (f64, f64) {
    let g = Grid::from_extent([0.0; 3], [0.04, 0.004, 0.04], [20, 1, 20]).unwrap();
    // The Gaussian's amplitude is scaled so that its sampled solid volume stays that
    // of the first step exactly: Σ εV is then constant to round-off as it moves.
    let shape = |t: f64| {
        let xc = 0.012 + 0.02 * t;
        CellField::from_fn(&g, move |x| {
            let r2 = (x.x - xc).powi(2) + (x.z - 0.02).powi(2);
            (-r2 / (0.005f64 * 0.005)).exp()
        })
    };
    let total0 = shape(0.0).interior_sum();
    let blob = |t: f64| {
        let s = shape(t);
        let a = 0.3 * total0 / s.interior_sum();
        CellField::from_fn(&g, |x| {
            let c = g.locate(x).unwrap();
            1.0 - a * s.get(c[0] as isize, c[1] as isize, c[2] as isize)
        })
    };
    let gamma = CellField::filled(&g, 1.0);
    let mixture = Mixture {
        liquid: WATER,
        gas: AIR,
    };
    let b = Boundaries::walls(&g);
    let p = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-12,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut vof = if geometric {
        TwoPhaseModel::geometric(&g, b, mixture, p, GeometricParams::default(), &gamma).unwrap()
    } else {
        TwoPhaseModel::algebraic(&g, b, mixture, p, AlgebraicParams::default(), &gamma).unwrap()
    };
    let dt = 2e-3;
    let mut old = blob(0.0);
    vof.set_void_fraction(&old).unwrap();
    let v0 = vof.liquid_volume();
    let mut worst: f64 = 0.0;
    // Steps of 2 ms and 3 ms alternate, so the flux's pair and the step's differ.
    for n in 1..=60 {
        let step = if n % 2 == 0 { dt } else { 1.5 * dt };
        let new = blob(vof.time() + step);
        let forcing = Forcing {
            void_fraction: Some(VoidFraction {
                old: &old,
                new: &new,
            }),
            ..Forcing::default()
        };
        vof.step(step, &forcing).unwrap();
        vof.liquid_fraction()
            .for_each_interior(|_, v| worst = worst.max((v - 1.0).abs()));
        old = new;
    }
    // With γ = 1 everywhere the liquid volume is Σ εV, the tank less the blob's solid.
    let drift = ((vof.liquid_volume() - v0) / v0).abs();
    (worst, drift)
}

#[test]
fn a_porous_blob_moving_through_a_full_tank_keeps_gamma_one() {
    for geometric in [false, true] {
        let (worst, drift) = blob_in_a_full_tank(geometric);
        // Round-off of the transport's flux sums, relative to γ = 1.
        assert!(
            worst < 1e-12,
            "geometric {geometric}: |γ − 1| reaches {worst:e}"
        );
        // Σ εγV = Σ εV, constant by construction: round-off of 400-cell sums.
        assert!(
            drift < 1e-13,
            "geometric {geometric}: liquid volume drift {drift:e}"
        );
    }
}

/// In a box sealed by walls the mixture cannot change its volume: a void fraction whose
/// particles' volume shrinks by 1 % over the step (a bead leaving the fluid's grid) is
/// refused with the change, where removing the pressure equation's mean would hide it.
#[test]
fn a_sealed_box_refuses_a_void_fraction_that_changes_its_volume() {
    let g = grid();
    let old = layer(&g);
    let shrunk = CellField::from_fn(&g, |x| {
        let e = old.get((x.x / 0.005) as isize, 0, (x.z / (H / 20.0)) as isize);
        1.0 - 0.99 * (1.0 - e)
    });
    let forcing = Forcing {
        void_fraction: Some(VoidFraction {
            old: &old,
            new: &shrunk,
        }),
        ..Forcing::default()
    };
    let mut sealed =
        FlowModel::new(&g, Boundaries::walls(&g), WATER, params(Formulation::A)).unwrap();
    match sealed.step(1e-3, &forcing) {
        Err(sluice_vof::FlowError::VolumeSource { relative, .. }) => {
            // 1 % of the particles' volume, to round-off.
            assert!(
                (relative - 0.01 / 0.99).abs() < 1e-12,
                "relative {relative}"
            );
        }
        other => panic!("expected a volume-source refusal, got {other:?}"),
    }
    // Conserving its volume, the same void fraction passes.
    let kept = Forcing {
        void_fraction: Some(VoidFraction {
            old: &old,
            new: &old,
        }),
        ..Forcing::default()
    };
    sealed.step(1e-3, &kept).unwrap();
}

/// A velocity inlet's speed is superficial: under a porous layer that covers the inlet
/// (ε = 0.4), the volume flux ε u per area is the inlet speed on every face of the
/// column, so the gas leaves the top (ε = 1) at that speed and moves through the layer
/// at the interstitial speed / ε. Continuity ∂ε/∂t + ∇·(ε u) = 0 with a fixed ε makes
/// ε u uniform along a column whose ε varies along it only; the solver's tolerance
/// (1e-12 relative) bounds the departure.
#[test]
fn an_inlet_under_a_porous_layer_prescribes_the_superficial_speed() {
    use sluice_mesh::{PatchKind, Side, TimeFunction};
    let g = grid();
    let eps = layer(&g);
    let speed = 0.01;
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
    sides[Side::ZMin as usize] = PatchKind::VelocityInlet {
        speed: TimeFunction::Constant(speed),
        liquid_fraction: 0.0,
    };
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(&g, sides, Vec::new()).unwrap();
    let mut flow = FlowModel::new(&g, b, AIR, params(Formulation::A)).unwrap();
    let forcing = Forcing {
        void_fraction: Some(VoidFraction {
            old: &eps,
            new: &eps,
        }),
        ..Forcing::default()
    };
    for _ in 0..5 {
        flow.step(1e-3, &forcing).unwrap();
    }
    let w = flow.velocity().z.clone();
    // Faces k = 1 and 2 lie in the layer, 10 above it, 20 is the outlet.
    for (k, e) in [(1, 0.4), (2, 0.4), (10, 1.0), (20, 1.0)] {
        let flux = e * w.get(4, 0, k);
        assert!(
            (flux / speed - 1.0).abs() < 1e-9,
            "face {k}: ε u = {flux} m/s against {speed}"
        );
    }
}

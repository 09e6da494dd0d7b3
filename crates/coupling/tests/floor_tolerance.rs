//! The void fraction's floor under a tolerance: a step fails, naming the share, when the
//! floor ε_min moves more of the particles' volume than allowed.

use sluice_coupling::drag::DuPlessisMasliyah;
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    Coupler, CouplingError, CouplingParams, Direction, DragTreatment, FluidView, Forces,
    UnresolvedCoupler,
};
use sluice_dem::{ContactLaw, Material, MaterialTable, ParticleSpec, Vec3, World, WorldParams};
use sluice_mesh::{Boundaries, Grid};
use sluice_vof::{FlowModel, FlowParams, Fluid};

fn coupler(flow: &FlowModel) -> UnresolvedCoupler {
    let params = CouplingParams {
        drag: Box::new(DuPlessisMasliyah),
        // The centroid method puts a whole bead into the cell of its centre.
        void_fraction: VoidFractionMethod::Centroid,
        min_void_fraction: 0.3,
        forces: Forces::default(),
        direction: Direction::TwoWay,
        wet_collisions: None,
        drag_treatment: DragTreatment::SemiImplicit,
    };
    let view = FluidView {
        flow,
        liquid_fraction: None,
    };
    UnresolvedCoupler::new(params, view).unwrap()
}

#[test]
fn a_bead_larger_than_its_cell_fails_a_tight_floor_tolerance_and_passes_a_loose_one() {
    // 2 mm cells and one bead of 2.4 mm at a cell centre: V_p = 7.24e-9 m³ against a cell
    // capacity (1 − 0.3) 8e-9 = 5.6e-9 m³, so the floor moves V_p − 5.6e-9 = 1.64e-9 m³,
    // 22.63 % of the bead, to the neighbours (worked by hand from π d³/6).
    let h = 2e-3;
    let grid = Grid::from_extent([0.0; 3], [5.0 * h; 3], [5, 5, 5]).unwrap();
    let water = Fluid {
        density: 998.2,
        viscosity: 1e-3,
    };
    let flow = FlowModel::new(
        &grid,
        Boundaries::walls(&grid),
        water,
        FlowParams::default(),
    )
    .unwrap();
    let law = ContactLaw::hertz_mindlin();
    let materials = MaterialTable::new(vec![Material::glass()], law.damping).unwrap();
    let mut world = World::new(materials, law, WorldParams::default()).unwrap();
    let d = 2.4e-3;
    world
        .add_particle(ParticleSpec::at_rest(
            Vec3::new(2.5 * h, 2.5 * h, 2.5 * h),
            0.5 * d,
            0,
        ))
        .unwrap();
    let share = 1.0 - 0.7 * h * h * h / (std::f64::consts::PI / 6.0 * d * d * d);
    assert!((share - 0.2263).abs() < 1e-4, "hand value {share}");
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };

    // Without a tolerance the share is reported, to round-off of the volumes.
    let mut open = coupler(&flow);
    open.to_fluid(&world, view, 1e-4).unwrap();
    let vf = open.info().void_fraction;
    assert!((vf.moved_volume / vf.solid_volume - share).abs() < 1e-12);

    // A tolerance below the share fails the step and names it.
    let mut tight = coupler(&flow).with_floor_tolerance(0.2).unwrap();
    match tight.to_fluid(&world, view, 1e-4) {
        Err(e @ CouplingError::FloorOverflow { .. }) => {
            let text = e.to_string();
            assert!(text.contains("22.63 %"), "{text}");
            assert!(text.contains("max_floor_moved_fraction"), "{text}");
        }
        other => panic!("expected FloorOverflow, got {other:?}"),
    }
    // One above it passes.
    let mut loose = coupler(&flow).with_floor_tolerance(0.25).unwrap();
    loose.to_fluid(&world, view, 1e-4).unwrap();

    // A tolerance outside [0, 1] is refused with the key.
    let e = coupler(&flow).with_floor_tolerance(1.5).unwrap_err();
    assert!(
        e.to_string().contains("max_floor_moved_fraction = 1.5"),
        "{e}"
    );
}

//! The Saffman–Mei lift through the coupler: a bead held at rest in a linear shear flow
//! feels the lift of `sluice_coupling::lift` at its cell's slip and vorticity, towards the
//! faster fluid, and nothing with the force off.

use sluice_coupling::drag::SchillerNaumann;
use sluice_coupling::lift::saffman_mei_lift;
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    Coupler, CouplingParams, Direction, DragTreatment, FluidView, Forces, UnresolvedCoupler,
};
use sluice_dem::{ContactLaw, Material, MaterialTable, ParticleSpec, Vec3, World, WorldParams};
use sluice_mesh::{Boundaries, Grid, StaggeredVector};
use sluice_vof::{FlowModel, FlowParams, Fluid};

/// The external force the coupler hands the bead with the lift on or off.
fn external_force(lift: bool) -> (Vec3, Vec3, Vec3) {
    let h = 1e-3;
    let grid = Grid::from_extent([0.0; 3], [8.0 * h; 3], [8, 8, 8]).unwrap();
    let water = Fluid {
        density: 998.2,
        viscosity: 1e-3,
    };
    let params = FlowParams {
        gravity: [0.0; 3],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&grid, Boundaries::walls(&grid), water, params).unwrap();
    // u = (G z, 0, 0): vorticity (0, G, 0) everywhere.
    let shear = 50.0;
    let u = StaggeredVector::from_fn(&grid, |x| Vec3::new(shear * x.z, 0.0, 0.0));
    flow.set_velocity(&u).unwrap();
    let law = ContactLaw::hertz_mindlin();
    let materials = MaterialTable::for_law(vec![Material::glass()], &law).unwrap();
    let gravity_free = WorldParams {
        gravity: Vec3::zeros(),
        ..WorldParams::default()
    };
    let mut world = World::new(materials, law, gravity_free).unwrap();
    // At the centre of cell (3, 3, 5): the centroid kernel reads that cell alone.
    let centre = Vec3::new(3.5 * h, 3.5 * h, 5.5 * h);
    let d = 0.2e-3;
    world
        .add_particle(ParticleSpec::at_rest(centre, 0.5 * d, 0))
        .unwrap();
    let coupling = CouplingParams {
        drag: Box::new(SchillerNaumann),
        void_fraction: VoidFractionMethod::Centroid,
        min_void_fraction: 0.3,
        forces: Forces {
            pressure_gradient: false,
            added_mass: None,
            capillary: None,
            lift,
        },
        direction: Direction::OneWay,
        wet_collisions: None,
        drag_treatment: DragTreatment::SemiImplicit,
    };
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let mut coupler = UnresolvedCoupler::new(coupling, view).unwrap();
    coupler.to_fluid(&world, view, 1e-4).unwrap();
    coupler.to_particles(view, &mut world, 1e-4).unwrap();
    let f = world.particles().external_forces()[0];
    // The cell-centred velocity is the mean of the cell's two x-faces, both at the
    // cell's z: G z_c exactly, and the central differences of a linear field are exact.
    let slip = Vec3::new(shear * centre.z, 0.0, 0.0);
    let omega = Vec3::new(0.0, shear, 0.0);
    (
        f,
        saffman_mei_lift(slip, omega, d, water.density, water.viscosity),
        slip,
    )
}

#[test]
fn a_bead_at_rest_in_a_shear_flow_is_lifted_towards_the_faster_fluid() {
    let (with, expected, slip) = external_force(true);
    let (without, _, _) = external_force(false);
    // Off: the drag is the DEM's implicit term, so no external force at all.
    assert_eq!(without, Vec3::zeros());
    // On: the lift of the formula at the cell's slip and vorticity, to round-off.
    assert!(
        expected.z > 0.0,
        "towards larger z, where the fluid is faster"
    );
    assert!(
        (with - expected).norm() <= 1e-12 * expected.norm(),
        "{with:?} against {expected:?} (slip {slip:?})"
    );
}

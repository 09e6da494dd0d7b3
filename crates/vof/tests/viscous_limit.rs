//! The explicit viscous time-step limit ([`sluice_vof::timestep`]): the classical bound
//! for uniform fluid, and a stable step where a viscous liquid meets a light gas.

use sluice_mesh::{Boundaries, CellField, FaceVelocity, Grid, PatchKind, Side};
use sluice_vof::{FlowModel, FlowParams, Fluid, Forcing};

/// Periodic along x, walls at z (and y in 3-D).
fn boundaries(g: &Grid) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::Periodic;
    d[Side::XMax as usize] = PatchKind::Periodic;
    Boundaries::new(g, d, Vec::new()).unwrap()
}

/// For one fluid the bound is `S / (2ν Σ_a h_a⁻²)` (S = ½): h²/(8ν) in 2-D and
/// h²/(12ν) in 3-D on a cubic grid.
#[test]
fn uniform_fluid_gets_the_classical_bound() {
    let fluid = Fluid {
        density: 1000.0,
        viscosity: 1e-3,
    };
    let nu = fluid.viscosity / fluid.density;
    for (cells, dims) in [([16, 1, 16], 2.0), ([8, 8, 8], 3.0)] {
        let h = 0.01;
        let ext = [
            cells[0] as f64 * h,
            cells[1] as f64 * h,
            cells[2] as f64 * h,
        ];
        let g = Grid::from_extent([0.0; 3], ext, cells).unwrap();
        let m = FlowModel::new(&g, boundaries(&g), fluid, FlowParams::default()).unwrap();
        let dt = m.max_dt().viscous.dt;
        let classical = 0.5 / (2.0 * nu * dims / (h * h));
        assert!(
            ((dt - classical) / classical).abs() < 1e-12,
            "{dims}-D: {dt} s against {classical} s"
        );
    }
}

/// Glycerol (1260 kg/m³, 1.4 Pa s) under air (1.2 kg/m³, 18.5 µPa s), the interface on
/// a cell face, and a shear flow `u_x(z)` of random rows: divergence free and without
/// advection (u_x does not vary along x), so each step is pure viscous diffusion, which
/// must never raise the kinetic energy `Σ ρ_f u² V / 2`. At the step the flow reports
/// the energy falls every step. The cell-wise bound `h²/(8 ν_max)` with
/// ν_max = μ_l/ρ_l (0.44 s) is 68 times longer than the reported one (6.5 ms), set by
/// the gas control volumes next to the glycerol, whose edge viscosity is half the
/// glycerol's: at the cell-wise step five steps multiply the energy.
#[test]
fn viscous_liquid_under_light_gas_decays_at_the_reported_step() {
    let n = 16;
    let h = 1.0 / n as f64;
    let g = Grid::from_extent([0.0; 3], [1.0, h, 1.0], [n, 1, n]).unwrap();
    let (glycerol, air) = (
        Fluid {
            density: 1260.0,
            viscosity: 1.4,
        },
        Fluid {
            density: 1.2,
            viscosity: 1.85e-5,
        },
    );
    let liquid = |z: f64| z < 0.5;
    let rho = CellField::from_fn(&g, |c| {
        if liquid(c.z) {
            glycerol.density
        } else {
            air.density
        }
    });
    let mu = CellField::from_fn(&g, |c| {
        if liquid(c.z) {
            glycerol.viscosity
        } else {
            air.viscosity
        }
    });
    let mut m = FlowModel::new(&g, boundaries(&g), air, FlowParams::default()).unwrap();
    m.set_properties(&rho, &mu).unwrap();
    // Rows of a fixed pseudo-random sequence in [-1, 1] m/s.
    let row = |z: f64| {
        let k = (z / h) as u64;
        let x = (k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407)
            >> 33) as f64
            / (1u64 << 31) as f64;
        2.0 * x - 1.0
    };
    let mut u = FaceVelocity::zeros(&g);
    u.x.par_set_interior(|[_, _, k]| row((k as f64 + 0.5) * h));
    m.set_velocity(&u).unwrap();
    let energy = |m: &FlowModel| {
        let (u, rho) = (m.velocity(), m.density());
        let mut e = 0.0;
        u.x.for_each_interior(|[i, j, k], v| {
            let r = 0.5 * (rho.get(i - 1, j, k) + rho.get(i, j, k));
            e += 0.5 * r * v * v * h * h * h;
        });
        e
    };
    let nu_max = glycerol.viscosity / glycerol.density;
    let cellwise = 0.5 / (2.0 * nu_max * 2.0 / (h * h));
    let dt = m.max_dt().viscous.dt;
    println!("viscous bound {dt:e} s, cell-wise {cellwise:e} s");
    assert!(
        dt < cellwise / 50.0,
        "the bound {dt} s should be far below the cell-wise {cellwise} s"
    );
    // The cell-wise step is unstable here: a few steps multiply the energy.
    let mut blown = FlowModel::new(&g, boundaries(&g), air, FlowParams::default()).unwrap();
    blown.set_properties(&rho, &mu).unwrap();
    blown.set_velocity(&u).unwrap();
    for _ in 0..5 {
        blown.step(cellwise, &Forcing::default()).unwrap();
    }
    assert!(
        energy(&blown) > 10.0 * energy(&m),
        "the cell-wise step should be unstable: {:e} J from {:e} J",
        energy(&blown),
        energy(&m)
    );
    let mut e = energy(&m);
    let e0 = e;
    for step in 0..200 {
        let dt = m.max_dt().viscous.dt;
        m.step(dt, &Forcing::default()).unwrap();
        let next = energy(&m);
        assert!(
            next <= e * (1.0 + 1e-12),
            "step {step}: kinetic energy rose from {e:e} to {next:e} J"
        );
        e = next;
    }
    assert!(e < 0.5 * e0, "the shear should decay: {e:e} of {e0:e} J");
}

//! The coupler between a `sluice-vof` flow and a `sluice-dem` world, stepped in the
//! order of ARCHITECTURE.md: momentum conservation between the phases, Newton's third
//! law of the exchange, the settling speed of a bead, and thread independence.

use sluice_coupling::drag::{
    DragInput, DragLaw, DuPlessisMasliyah, DuPlessisMasliyahWenYu, SchillerNaumann,
    terminal_velocity,
};
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    Coupler, CouplingParams, Direction, FluidView, Forces, UnresolvedCoupler, step_flow,
    total_momentum,
};
use sluice_dem::{ContactLaw, Material, MaterialTable, ParticleSpec, Vec3, World, WorldParams};
use sluice_mesh::{Boundaries, Grid, PatchKind, Side};
use sluice_vof::{FlowModel, FlowParams, Fluid, SolveParams};

const WATER: Fluid = Fluid {
    density: 998.2,
    viscosity: 1.002e-3,
};

fn world(gravity: Vec3, youngs: f64) -> World {
    let law = ContactLaw::from_keywords("hertz", "tsuji", "mindlin", "none", 0.0).unwrap();
    let glass = Material {
        youngs_modulus: youngs,
        density: 2500.0,
        ..Material::glass()
    };
    let materials = MaterialTable::new(vec![glass], law.damping).unwrap();
    let params = WorldParams {
        gravity,
        ..WorldParams::default()
    };
    World::new(materials, law, params).unwrap()
}

fn params(drag: Box<dyn DragLaw>, direction: Direction) -> CouplingParams {
    CouplingParams {
        drag,
        void_fraction: VoidFractionMethod::ExactOverlap,
        min_void_fraction: 0.3,
        forces: Forces::default(),
        direction,
        wet_collisions: None,
        drag_treatment: sluice_coupling::DragTreatment::SemiImplicit,
    }
}

/// One coupled step of `dt` in the facade's order.
fn step(coupler: &mut dyn Coupler, flow: &mut FlowModel, world: &mut World, dt: f64) {
    step_flow(coupler, flow, world, dt).unwrap();
}

/// The conserved total: fluid, particles and the pending exchange.
fn total(flow: &FlowModel, coupler: &dyn Coupler, world: &World) -> Vec3 {
    Vec3::from(total_momentum(flow, coupler, world).unwrap())
}

#[test]
fn momentum_is_conserved_between_fluid_and_particles_in_a_periodic_box() {
    // Gravity-free, periodic on every side, an inviscid liquid (the viscous stress
    // divergence ε∇·τ would need its particle share V_p∇·τ, not modelled, to cancel) and
    // 12 beads moving through it and colliding: the total momentum (fluid, particles
    // and the impulse still owed to the fluid) can change only by round-off.
    let n = 8;
    let h = 5e-3;
    let g = Grid::from_extent([0.0; 3], [n as f64 * h; 3], [n; 3]).unwrap();
    let b = Boundaries::new(&g, std::array::from_fn(|_| PatchKind::Periodic), Vec::new()).unwrap();
    let fluid = Fluid {
        density: 998.2,
        viscosity: 0.0,
    };
    let fp = FlowParams {
        pressure: SolveParams {
            rel_tolerance: 1e-13,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, fluid, fp).unwrap();
    let mut w = world(Vec3::zeros(), 1e7);
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..12 {
        let c = Vec3::new(
            0.012 + 0.004 * (k % 3) as f64,
            0.014 + 0.004 * ((k / 3) % 2) as f64,
            0.012 + 0.006 * (k / 6) as f64,
        );
        let mut s = ParticleSpec::at_rest(c, 1.2e-3, 0);
        s.velocity = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.02;
        w.add_particle(s).unwrap();
    }
    let mut coupler = UnresolvedCoupler::new(
        params(Box::new(DuPlessisMasliyah), Direction::TwoWay),
        FluidView {
            flow: &flow,
            liquid_fraction: None,
        },
    )
    .unwrap();
    let dt = 1e-3;
    // The first step builds ε; momentum is measured from there on.
    step(&mut coupler, &mut flow, &mut w, dt);
    let p0 = total(&flow, &coupler, &w);
    let scale: f64 = w
        .particles()
        .masses()
        .iter()
        .zip(w.particles().velocities())
        .map(|(m, v)| m * v.norm())
        .sum();
    for _ in 0..300 {
        step(&mut coupler, &mut flow, &mut w, dt);
    }
    let p1 = total(&flow, &coupler, &w);
    let drift = (p1 - p0).norm() / scale;
    // Round-off of O(10^4) sums of O(1) terms over 300 steps, and the pressure solve's
    // residual (1e-13 relative), whose momentum the periodic pressure gradient telescopes
    // away exactly: 1e-10 of the particles' momentum scale.
    assert!(
        drift < 1e-10,
        "momentum drift {drift:e} of Σ m|v| = {scale:e}; p0 {p0:?} p1 {p1:?}"
    );
    // The fluid really took momentum from the particles.
    let fluid_share = (p1
        - w.particles()
            .masses()
            .iter()
            .zip(w.particles().velocities())
            .map(|(m, v)| *m * v)
            .sum::<Vec3>())
    .norm();
    assert!(
        fluid_share > 1e-3 * scale,
        "the fluid holds {fluid_share:e}"
    );
}

/// A bead released from rest in a tall column of water settles; its speed after many
/// relaxation times, with the drag of `law`, one-way.
fn settle(law: Box<dyn DragLaw>, direction: Direction, d: f64, cell: f64) -> f64 {
    let (nx, nz) = (6, 40);
    let g = Grid::from_extent(
        [0.0; 3],
        [nx as f64 * cell, nx as f64 * cell, nz as f64 * cell],
        [nx, nx, nz],
    )
    .unwrap();
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 1.0,
    };
    let b = Boundaries::new(&g, sides, Vec::new()).unwrap();
    let fp = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        ..FlowParams::default()
    };
    let mut flow = FlowModel::new(&g, b, WATER, fp).unwrap();
    let mut w = world(Vec3::new(0.0, 0.0, -9.81), 1e7);
    let top = nz as f64 * cell;
    w.add_particle(ParticleSpec::at_rest(
        Vec3::new(
            0.5 * nx as f64 * cell + 1e-4,
            0.5 * nx as f64 * cell - 1e-4,
            top - 4.0 * cell,
        ),
        0.5 * d,
        0,
    ))
    .unwrap();
    let mut coupler = UnresolvedCoupler::new(
        params(law, direction),
        FluidView {
            flow: &flow,
            liquid_fraction: None,
        },
    )
    .unwrap();
    let dt = 2e-3;
    let mut speed = 0.0;
    for _ in 0..250 {
        step(&mut coupler, &mut flow, &mut w, dt);
        speed = -w.particles().velocities()[0].z;
        if w.particles().positions()[0].z < 6.0 * cell {
            break;
        }
    }
    speed
}

#[test]
fn a_bead_settles_at_the_schiller_naumann_speed_one_way() {
    // 2 mm glass (ρ_p = 2500) in water: 0.268 m/s (tests/data table; Schiller–Naumann).
    let d = 2e-3;
    let single = DragInput {
        void_fraction: 1.0,
        density: WATER.density,
        viscosity: WATER.viscosity,
        diameter: d,
        slip: 0.0,
    };
    let expected = terminal_velocity(&SchillerNaumann, 2500.0, 9.81, single);
    let u = settle(Box::new(SchillerNaumann), Direction::OneWay, d, 3.0 * d);
    // One-way: the fluid stays at rest, so the bead reaches the analytic balance of
    // drag, buoyancy (−V_p∇p of the hydrostatic pressure) and weight; the implicit
    // half kicks converge to it, so 0.5 % covers the residual approach after ≈ 10
    // relaxation times.
    assert!(
        (u / expected - 1.0).abs() < 5e-3,
        "settled at {u} m/s, Schiller–Naumann {expected} m/s"
    );
}

#[test]
fn a_bead_settles_at_the_schiller_naumann_speed_two_way_in_cells_two_to_five_times_its_size() {
    // Two-way, the bead drags the fluid of its cells along: the unresolved model's
    // self-induced slip. Crossing a cell of size h at v_t takes h/v_t, in which the
    // drag F = (m − ρV_p)g accelerates the cell's fluid by about F h/(v_t ρ V_cell):
    // 0.01 m/s (3.6 % of v_t) at h = 2d, less on coarser cells, and the pressure's
    // return flow takes part of it: 1 % for Schiller–Naumann holds with a margin of 5
    // (0.1–0.24 % measured at h = 2, 3, 5 d). The blend of Du Plessis–Masliyah and
    // Wen–Yu is Schiller–Naumann at ε = 1, but a lone bead makes its own cell's ε
    // 1 − V_p/V_cell (0.935 at h = 2d), where Wen–Yu's ε^−2.65 adds 20 % drag and the
    // speed falls ≈ 1.5 % (measured): 3 %, twice that, bounds it.
    let d = 2e-3;
    let single = DragInput {
        void_fraction: 1.0,
        density: WATER.density,
        viscosity: WATER.viscosity,
        diameter: d,
        slip: 0.0,
    };
    let expected = terminal_velocity(&SchillerNaumann, 2500.0, 9.81, single);
    for cell in [2.0, 3.0, 5.0] {
        for law in [
            Box::new(SchillerNaumann) as Box<dyn DragLaw>,
            Box::new(DuPlessisMasliyahWenYu),
        ] {
            let name = law.name();
            let window = if name == "SchillerNaumann" {
                1e-2
            } else {
                3e-2
            };
            let u = settle(law, Direction::TwoWay, d, cell * d);
            assert!(
                (u / expected - 1.0).abs() < window,
                "{name}, cells {cell} d: {u} m/s, Schiller–Naumann {expected} m/s"
            );
        }
    }
}

#[test]
fn a_coupled_run_is_bitwise_the_same_on_one_and_two_threads() {
    // Twelve beads settling through water two-way, each on its own pool: the void
    // fraction, the exchange and the DEM are written to be independent of the thread
    // count, so the runs must agree to the last bit.
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let n = 8;
            let h = 3e-3;
            let g = Grid::from_extent(
                [0.0; 3],
                [n as f64 * h, n as f64 * h, 2.0 * n as f64 * h],
                [n, n, 2 * n],
            )
            .unwrap();
            let b = Boundaries::walls(&g);
            let fp = FlowParams {
                gravity: [0.0, 0.0, -9.81],
                ..FlowParams::default()
            };
            let mut flow = FlowModel::new(&g, b, WATER, fp).unwrap();
            let mut w = world(Vec3::new(0.0, 0.0, -9.81), 1e7);
            for k in 0..12 {
                let c = Vec3::new(
                    0.005 + 0.0035 * (k % 4) as f64,
                    0.008 + 0.004 * ((k / 4) % 2) as f64,
                    0.03 + 0.004 * (k / 8) as f64,
                );
                w.add_particle(ParticleSpec::at_rest(c, 1e-3, 0)).unwrap();
            }
            let mut coupler = UnresolvedCoupler::new(
                params(Box::new(DuPlessisMasliyahWenYu), Direction::TwoWay),
                FluidView {
                    flow: &flow,
                    liquid_fraction: None,
                },
            )
            .unwrap();
            for _ in 0..40 {
                step(&mut coupler, &mut flow, &mut w, 1e-3);
            }
            let p = w.particles();
            let mut bits: Vec<u64> = p
                .positions()
                .iter()
                .chain(p.velocities())
                .flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                .collect();
            bits.extend(flow.velocity().z.data().iter().map(|x| x.to_bits()));
            bits.extend(flow.pressure().data().iter().map(|x| x.to_bits()));
            bits
        })
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), two.len());
    let differ = one.iter().zip(&two).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} of {} values differ", one.len());
}

#[test]
fn air_through_a_lattice_of_beads_follows_ergun_exactly() {
    // A simple cubic lattice, one 2.5 mm bead in the centre of every 3 mm cell (ε =
    // 0.697 in every cell), held in a periodic column of air fed at 0.5 m/s from a
    // plenum: each cell carries the Gidaspow law's Ergun drag at its own ε, so the
    // steady pressure gradient of model A, ε∇p = −βu, is Ergun's to the solver's
    // tolerance. (A random bed sits below Ergun on cells of two beads, where the flow
    // finds the looser cells: coupling/ergun.)
    use sluice_coupling::drag::GidaspowErgunWenYu;
    use sluice_mesh::TimeFunction;
    let h = 3e-3;
    let d = 2.5e-3;
    let (nx, nz) = (4usize, 40usize);
    let g = Grid::from_extent(
        [0.0; 3],
        [nx as f64 * h, nx as f64 * h, nz as f64 * h],
        [nx, nx, nz],
    )
    .unwrap();
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::Periodic);
    sides[Side::ZMin as usize] = PatchKind::VelocityInlet {
        speed: TimeFunction::Constant(0.5),
        liquid_fraction: 0.0,
    };
    sides[Side::ZMax as usize] = PatchKind::PressureOutlet {
        pressure: 0.0,
        backflow_liquid_fraction: 0.0,
    };
    let b = Boundaries::new(&g, sides, Vec::new()).unwrap();
    let air = Fluid {
        density: 1.205,
        viscosity: 1.81e-5,
    };
    let mut flow = FlowModel::new(&g, b, air, FlowParams::default()).unwrap();
    let mut w = world(Vec3::zeros(), 1e7);
    for k in 8..32 {
        for j in 0..nx {
            for i in 0..nx {
                w.add_particle(ParticleSpec::at_rest(
                    Vec3::new(
                        (i as f64 + 0.5) * h,
                        (j as f64 + 0.5) * h,
                        (k as f64 + 0.5) * h,
                    ),
                    0.5 * d,
                    0,
                ))
                .unwrap();
            }
        }
    }
    let mut coupler = UnresolvedCoupler::new(
        CouplingParams {
            forces: Forces {
                pressure_gradient: true,
                added_mass: None,
                capillary: None,
                lift: false,
            },
            ..params(Box::new(GidaspowErgunWenYu), Direction::TwoWay)
        },
        FluidView {
            flow: &flow,
            liquid_fraction: None,
        },
    )
    .unwrap();
    for _ in 0..2000 {
        let dt = flow.max_dt().min().min(1e-3);
        coupler
            .to_fluid(
                &w,
                FluidView {
                    flow: &flow,
                    liquid_fraction: None,
                },
                dt,
            )
            .unwrap();
        flow.step(dt, &coupler.forcing()).unwrap();
    }
    let eps = coupler.void_fraction().unwrap().get(1, 1, 20);
    let p = flow.pressure();
    let grad = (p.get(1, 1, 12) - p.get(1, 1, 28)) / (16.0 * h);
    let s = 1.0 - eps;
    let u = 0.5;
    let ergun = 150.0 * 1.81e-5 * u * s * s / (eps.powi(3) * d * d)
        + 1.75 * 1.205 * u * u * s / (eps.powi(3) * d);
    // 2000 steps are ~50 drag relaxation times ρε/β: steady to round-off (5e-12 measured).
    assert!(
        (grad / ergun - 1.0).abs() < 1e-9,
        "ε = {eps}: {grad} Pa/m vs Ergun {ergun} Pa/m"
    );
}

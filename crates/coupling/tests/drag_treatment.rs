//! The explicit drag treatment against forward Euler's theory: a bead relaxing in a
//! uniform stream reaches the stream's speed with a first-order error in the step,
//! conserves momentum exactly two-way, and diverges past the stability bound
//! `Δt = 2τ_p`, `τ_p = m/c` (`|1 − Δt/τ_p| < 1`), where the semi-implicit treatment
//! stays stable.

use sluice_coupling::drag::{DragInput, DragLaw, DuPlessisMasliyah, SchillerNaumann};
use sluice_coupling::void_fraction::VoidFractionMethod;
use sluice_coupling::{
    CouplingParams, Direction, DragTreatment, FluidView, Forces, UnresolvedCoupler, step_flow,
    total_momentum,
};
use sluice_dem::{ContactLaw, Material, MaterialTable, ParticleSpec, Vec3, World, WorldParams};
use sluice_mesh::{Boundaries, FaceVelocity, Grid, PatchKind};
use sluice_vof::{FlowModel, FlowParams, Fluid, SolveParams};

const WATER: Fluid = Fluid {
    density: 998.2,
    viscosity: 1.002e-3,
};
/// A 1 mm glass bead: m = 1.31e-6 kg, Stokes relaxation time m/(3πμd) = 0.139 s.
const D: f64 = 1e-3;
const RHO_P: f64 = 2500.0;
/// The stream's speed along x (bead Reynolds number 10 at the start).
const U: f64 = 0.01;

fn mass() -> f64 {
    RHO_P * std::f64::consts::PI / 6.0 * D.powi(3)
}

/// The Schiller–Naumann drag force `c(s) s` on the bead at slip `s` in water.
fn drag_force(s: f64) -> f64 {
    let input = DragInput {
        void_fraction: 1.0,
        density: WATER.density,
        viscosity: WATER.viscosity,
        diameter: D,
        slip: s.abs(),
    };
    SchillerNaumann.coefficient(&input) * s
}

/// The relaxation time `m/(dF/ds)` of the linearised drag at slip `s` (`dF/ds ≥ c`
/// since c grows with the slip, so this is the shortest time scale at that slip).
fn relaxation_time(s: f64) -> f64 {
    let h = 1e-6 * U;
    mass() / ((drag_force(s + h) - drag_force(s - h)) / (2.0 * h))
}

/// The relaxation time at zero slip, m/c_0 with Stokes's c_0 = 3πμd, the limit of
/// Schiller–Naumann (whose c(s) = c_0 (1 + 0.15 Re^0.687) ≥ c_0): the longest of the run.
fn stokes_time() -> f64 {
    mass() / (3.0 * std::f64::consts::PI * WATER.viscosity * D)
}

/// The bead's speed at time `t` from rest in the stream U, the ODE m dv/dt = F(U − v)
/// integrated by RK4 at 10⁻⁵ s (error ~ (10⁻⁵/τ)⁴, far below the figures compared).
fn exact_speed(t: f64) -> f64 {
    let f = |v: f64| drag_force(U - v) / mass();
    let n = (t / 1e-5).ceil() as usize;
    let h = t / n as f64;
    let mut v = 0.0;
    for _ in 0..n {
        let k1 = f(v);
        let k2 = f(v + 0.5 * h * k1);
        let k3 = f(v + 0.5 * h * k2);
        let k4 = f(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    v
}

fn world() -> World {
    let law = ContactLaw::hertz_mindlin();
    let glass = Material {
        youngs_modulus: 1e7,
        density: RHO_P,
        ..Material::glass()
    };
    let materials = MaterialTable::new(vec![glass], law.damping).unwrap();
    World::new(
        materials,
        law,
        WorldParams {
            gravity: Vec3::zeros(),
            ..WorldParams::default()
        },
    )
    .unwrap()
}

/// A periodic box of 12 × 4 × 4 cells of 2.5 mm, gravity off.
fn periodic_flow(fluid: Fluid) -> FlowModel {
    let h = 2.5e-3;
    let g = Grid::from_extent([0.0; 3], [12.0 * h, 4.0 * h, 4.0 * h], [12, 4, 4]).unwrap();
    let b = Boundaries::new(&g, std::array::from_fn(|_| PatchKind::Periodic), Vec::new()).unwrap();
    let fp = FlowParams {
        gravity: [0.0; 3],
        pressure: SolveParams {
            rel_tolerance: 1e-13,
            ..SolveParams::default()
        },
        ..FlowParams::default()
    };
    FlowModel::new(&g, b, fluid, fp).unwrap()
}

fn params(
    drag: Box<dyn DragLaw>,
    direction: Direction,
    treatment: DragTreatment,
) -> CouplingParams {
    CouplingParams {
        drag,
        void_fraction: VoidFractionMethod::ExactOverlap,
        min_void_fraction: 0.3,
        // Drag alone: no added mass (τ_p = m/c exactly), and no pressure gradient in a
        // uniform stream.
        forces: Forces {
            pressure_gradient: false,
            added_mass: None,
            capillary: None,
            lift: false,
        },
        direction,
        wet_collisions: None,
        drag_treatment: treatment,
    }
}

/// One-way, a bead launched at `v0` along x into the uniform stream `stream` of a
/// periodic box: its velocity along x after each of `steps` fluid steps of `dt` (the
/// run stops early, with what it had, when a step fails).
fn relax(treatment: DragTreatment, dt: f64, steps: usize, stream: f64, v0: f64) -> Vec<f64> {
    let mut flow = periodic_flow(WATER);
    let u = FaceVelocity::from_fn(flow.grid(), |_| Vec3::new(stream, 0.0, 0.0));
    flow.set_velocity(&u).unwrap();
    let mut w = world();
    let mut bead = ParticleSpec::at_rest(Vec3::new(5e-3, 5.1e-3, 4.9e-3), 0.5 * D, 0);
    bead.velocity = Vec3::new(v0, 0.0, 0.0);
    w.add_particle(bead).unwrap();
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    let p = params(Box::new(SchillerNaumann), Direction::OneWay, treatment);
    let mut coupler = UnresolvedCoupler::new(p, view).unwrap();
    let mut out = Vec::new();
    for _ in 0..steps {
        if step_flow(&mut coupler, &mut flow, &mut w, dt).is_err() {
            break;
        }
        out.push(w.particles().velocities()[0].x);
    }
    out
}

#[test]
fn explicit_drag_relaxes_to_the_stream_with_a_first_order_error() {
    // The shortest relaxation time of the run is at its largest slip U (Re = 10).
    let tau_min = relaxation_time(U);
    let tau_0 = stokes_time();
    // Two steps well inside the stable range, dt < τ/2 everywhere, and a time T = τ_0
    // that is a whole number of both.
    let dt = 0.1 * tau_min;
    let steps = (tau_0 / dt).round() as usize;
    let t = steps as f64 * dt;
    let coarse = relax(DragTreatment::Explicit, dt, steps, U, 0.0);
    let fine = relax(DragTreatment::Explicit, 0.5 * dt, 2 * steps, U, 0.0);
    assert_eq!((coarse.len(), fine.len()), (steps, 2 * steps));
    let exact = exact_speed(t);
    let e1 = (coarse[steps - 1] - exact).abs();
    let e2 = (fine[2 * steps - 1] - exact).abs();
    // Forward Euler's global error is C Δt + O(Δt²): halving the step halves it, up to
    // the O(Δt/τ) relative weight of the second-order term (≤ 0.1 here), so the ratio
    // lies within 2 ± 0.25. The error itself is first order in Δt/τ: below the slip
    // U times Δt/τ_min = 0.1.
    let ratio = e1 / e2;
    assert!(
        (1.75..2.25).contains(&ratio),
        "errors {e1:e} at Δt = {dt:e} s, {e2:e} at Δt/2: ratio {ratio}; exact {exact} m/s"
    );
    assert!(e1 < 0.1 * U, "error {e1:e} m/s at Δt = 0.1 τ");
    // The fixed point of the explicit map is the force balance itself (u_f = U), and
    // the slip decays by (1 − Δt/τ_0)^n < exp(−t/τ_0) near it: after 12 τ_0 the bead
    // is within e^−12 = 6.1e-6 of U; 1e-5 U bounds it.
    let n = (12.0 * tau_0 / dt).ceil() as usize;
    let long = relax(DragTreatment::Explicit, dt, n, U, 0.0);
    let last = long[n - 1];
    assert!(
        (last / U - 1.0).abs() < 1e-5,
        "terminal {last} m/s against the stream {U} m/s"
    );
}

#[test]
fn explicit_drag_diverges_past_twice_the_relaxation_time_where_semi_implicit_does_not() {
    // Δt = 2.5 τ_0, with τ_0 = m/c_0 the longest relaxation time (c grows with the
    // slip). Galilean invariance lets the stream be at rest and the bead carry the slip.
    // One explicit step maps the slip s to s (1 − Δt c(s)/m), and c(s) ≥ c_0 makes the
    // factor ≤ 1 − 2.5 = −1.5 at every slip: the slip alternates in sign and grows by
    // at least 1.5 a step (the forward-Euler bound |1 − Δt/τ| < 1 broken). Started at
    // 10⁻⁴ U it stays at a bead Reynolds number below 5 over 20 steps, inside the box.
    let tau_0 = stokes_time();
    let dt = 2.5 * tau_0;
    let s0 = 1e-4 * U;
    let explicit = relax(DragTreatment::Explicit, dt, 20, 0.0, s0);
    assert_eq!(explicit.len(), 20);
    let mut prev = s0;
    for v in &explicit {
        let factor = v / prev;
        // Round-off of the constant-force sub-steps: 1e-9 of the factor.
        assert!(
            factor <= -1.5 * (1.0 - 1e-9),
            "explicit at Δt = 2.5 τ_0 = {dt:e} s: slip {prev:e} → {v:e} (factor {factor})"
        );
        prev = *v;
    }
    assert!(prev.abs() > 1e3 * s0, "slip only grew to {prev:e} m/s");
    // The DEM's implicit half kicks contract the slip by 1/(1 + h c/2m) each: monotone,
    // never past the stream, at any step. From the slip U the bead ends within 1e-6 U
    // of the stream: 20 steps of 2.5 τ_0 are 50 τ_0, the slip decays at least as
    // exp(−t/τ_0) with τ ≤ τ_0 at the small slips of its end.
    let semi = relax(DragTreatment::SemiImplicit, dt, 20, 0.0, U);
    assert_eq!(semi.len(), 20);
    let mut prev = U;
    for v in &semi {
        assert!(
            *v >= 0.0 && *v < prev,
            "semi-implicit: slip {prev:e} → {v:e} m/s"
        );
        prev = *v;
    }
    assert!(prev < 1e-6 * U, "semi-implicit ended at slip {prev:e} m/s");
}

#[test]
fn explicit_drag_conserves_momentum_two_way_and_owes_nothing() {
    // Two beads moving through an inviscid liquid in a periodic box, gravity off (the
    // viscous stress ε∇·τ would need its particle share V_p∇·τ to cancel): with the
    // explicit drag the particles receive Δt F_p and the fluid −spread(Δt F_p) in the
    // same step, so the total momentum (fluid, particles, pending) is constant to
    // round-off and the pending exchange itself stays at round-off.
    let inviscid = Fluid {
        density: 998.2,
        viscosity: 0.0,
    };
    let mut flow = periodic_flow(inviscid);
    let mut w = world();
    for (x, vx) in [(8e-3, 0.02), (20e-3, -0.01)] {
        let mut s = ParticleSpec::at_rest(Vec3::new(x, 5.1e-3, 4.9e-3), 1e-3, 0);
        s.velocity = Vec3::new(vx, 0.005, -0.003);
        w.add_particle(s).unwrap();
    }
    let view = FluidView {
        flow: &flow,
        liquid_fraction: None,
    };
    // The pressure gradient on: model A's −ε∇p on the fluid and −V_p∇p on the beads
    // telescope to zero over the periodic box only together.
    let p = CouplingParams {
        forces: Forces {
            pressure_gradient: true,
            added_mass: None,
            capillary: None,
            lift: false,
        },
        ..params(
            Box::new(DuPlessisMasliyah),
            Direction::TwoWay,
            DragTreatment::Explicit,
        )
    };
    let mut coupler = UnresolvedCoupler::new(p, view).unwrap();
    let dt = 1e-3;
    let total = |flow: &FlowModel, c: &UnresolvedCoupler, w: &World| {
        Vec3::from(total_momentum(flow, c, w).unwrap())
    };
    step_flow(&mut coupler, &mut flow, &mut w, dt).unwrap();
    let p0 = total(&flow, &coupler, &w);
    let scale: f64 = w
        .particles()
        .masses()
        .iter()
        .zip(w.particles().velocities())
        .map(|(m, v)| m * v.norm())
        .sum();
    let v0 = w.particles().velocities()[0];
    for _ in 0..200 {
        step_flow(&mut coupler, &mut flow, &mut w, dt).unwrap();
        // Round-off of the spread and face sums: 1e-12 of the momentum scale.
        let pending = Vec3::from(sluice_coupling::Coupler::pending_momentum(&coupler));
        assert!(pending.norm() < 1e-12 * scale, "pending {pending:?}");
    }
    let p1 = total(&flow, &coupler, &w);
    // As the semi-implicit check (tests/coupled.rs): round-off of O(10³) sums over 200
    // steps and the pressure residual, 1e-10 of the particles' momentum scale.
    let drift = (p1 - p0).norm() / scale;
    assert!(drift < 1e-10, "drift {drift:e}: p0 {p0:?} p1 {p1:?}");
    // The drag really acted: the first bead lost part of its speed to the liquid.
    let v1 = w.particles().velocities()[0];
    assert!(v1.norm() < 0.99 * v0.norm(), "bead 0 kept {v1:?} of {v0:?}");
}

//! The algebraic interface scheme: boundedness and conservation on a translated and a
//! rotated disc, with ε = 1 and with a fixed fluid fraction ε < 1 (a porous hole).

mod common;

use common::{disc, stream_flux};
use std::f64::consts::PI;

use sluice_mesh::{Boundaries, CellField, Grid, PatchKind, Side, StaggeredVector};
use sluice_vof::interface::liquid_volume;
use sluice_vof::{
    AlgebraicParams, AlgebraicScheme, FlowError, InterfaceScheme, TransportInput, VoidFraction,
};

const N: usize = 64;

fn grid() -> Grid {
    Grid::from_extent([0.0; 3], [1.0, 1.0 / N as f64, 1.0], [N, 1, N]).unwrap()
}

struct Run {
    min: f64,
    max: f64,
    worst_step_drift: f64,
    total_drift: f64,
}

impl Run {
    /// 0 ≤ γ ≤ 1 to 1e-12, volume drift ≤ 1e-12 per step and 1e-10 in total (round-off
    /// of a few hundred conservative flux updates on a 64² grid).
    fn assert_bounded_and_conserved(&self) {
        assert!(
            self.min >= -1e-12 && self.max <= 1.0 + 1e-12,
            "γ in [{}, {}]",
            self.min,
            self.max
        );
        assert!(
            self.worst_step_drift < 1e-12,
            "per-step drift {:e}",
            self.worst_step_drift
        );
        assert!(
            self.total_drift < 1e-10,
            "total drift {:e}",
            self.total_drift
        );
    }
}

fn run(
    gamma: &mut CellField,
    boundaries: &Boundaries,
    flux: &StaggeredVector,
    eps: Option<&CellField>,
    steps: usize,
) -> Result<Run, FlowError> {
    let g = gamma.grid().clone();
    let mut scheme = AlgebraicScheme::new(&g, AlgebraicParams::default())?;
    let dt = 0.5 * scheme.max_dt(flux, eps).dt;
    let mut lflux = StaggeredVector::zeros(&g);
    let v0 = liquid_volume(gamma, eps);
    let mut prev = v0;
    let mut out = Run {
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        worst_step_drift: 0.0,
        total_drift: 0.0,
    };
    for step in 0..steps {
        let input = TransportInput {
            flux,
            void_fraction: eps.map(|e| VoidFraction { old: e, new: e }),
            boundaries,
            time: step as f64 * dt,
            step: step as u64,
        };
        let info = scheme.advance(gamma, &input, dt, &mut lflux)?;
        out.min = out.min.min(info.min);
        out.max = out.max.max(info.max);
        out.worst_step_drift = out
            .worst_step_drift
            .max(((info.liquid_volume - prev) / v0).abs());
        prev = info.liquid_volume;
    }
    out.total_drift = ((prev - v0) / v0).abs();
    println!(
        "steps {steps}: γ in [{:e}, 1 + {:e}], worst step drift {:e}, total {:e}",
        out.min,
        out.max - 1.0,
        out.worst_step_drift,
        out.total_drift
    );
    Ok(out)
}

fn periodic_xz(g: &Grid) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::Periodic);
    d[Side::YMin as usize] = PatchKind::NoSlipWall;
    d[Side::YMax as usize] = PatchKind::NoSlipWall;
    Boundaries::new(g, d, Vec::new()).unwrap()
}

/// Translation in a periodic box along (1, 0, 0.5): bounded to round-off, the liquid
/// volume conserved to round-off per step, and the disc arrives where it should.
#[test]
fn translated_disc_is_bounded_and_conserved() {
    let g = grid();
    let b = periodic_xz(&g);
    let mut gamma = disc(&g, [0.3, 0.3], 0.15);
    let mut flux = StaggeredVector::zeros(&g);
    flux.x.fill(1.0);
    flux.z.fill(0.5);
    let r = run(&mut gamma, &b, &flux, None, 256).unwrap();
    r.assert_bounded_and_conserved();
    // 256 steps of Courant 0.25·(2/3) move the disc by 256·dt·(1, 0.5); its centroid
    // must follow to within a cell (diffusion does not move a centroid).
    let h = 1.0 / N as f64;
    let dt = 0.5 * 0.5 / (1.5 / h);
    let (mut sx, mut sz, mut s) = (0.0, 0.0, 0.0);
    let shift = [256.0 * dt, 256.0 * dt * 0.5];
    gamma.for_each_interior(|[i, _, k], v| {
        // Unwrap around the expected centre.
        let mut x = (i as f64 + 0.5) * h;
        let mut z = (k as f64 + 0.5) * h;
        let cx = 0.3 + shift[0];
        let cz = 0.3 + shift[1];
        x += ((cx - x) / 1.0).round();
        z += ((cz - z) / 1.0).round();
        sx += v * x;
        sz += v * z;
        s += v;
    });
    let (cx, cz) = (sx / s, sz / s);
    assert!((cx - 0.3 - shift[0]).abs() < h, "centroid x {cx}");
    assert!((cz - 0.3 - shift[1]).abs() < h, "centroid z {cz}");
    // Compression keeps the interface sharp: few cells of intermediate γ.
    let mut mixed = 0;
    gamma.for_each_interior(|_, v| {
        if v > 0.01 && v < 0.99 {
            mixed += 1;
        }
    });
    // A disc of radius 0.15 has a perimeter of ≈ 60 cells; ≤ 3 cells across.
    assert!(mixed < 180, "{mixed} mixed cells");
}

/// Rotation by a vortex in a closed box (ψ = sin²(πx) sin²(πz)/π vanishes on the walls).
#[test]
fn rotated_disc_is_bounded_and_conserved() {
    let g = grid();
    let b = Boundaries::walls(&g);
    let mut gamma = disc(&g, [0.5, 0.72], 0.15);
    let flux = stream_flux(&g, |x, z| {
        (PI * x).sin().powi(2) * (PI * z).sin().powi(2) / PI
    });
    let r = run(&mut gamma, &b, &flux, None, 300).unwrap();
    r.assert_bounded_and_conserved();
}

/// A fixed fluid fraction with a hole (ε = 0.4 in a square the disc passes through):
/// the flux `φ = ε_f u` is divergence-free, Σ εγV is conserved and γ stays bounded.
#[test]
fn porous_hole_keeps_liquid_volume_and_bounds() {
    let g = grid();
    let b = Boundaries::walls(&g);
    let eps = CellField::from_fn(&g, |x| {
        if (0.15..0.45).contains(&x.x) && (0.35..0.65).contains(&x.z) {
            0.4
        } else {
            1.0
        }
    });
    let mut gamma = disc(&g, [0.5, 0.72], 0.15);
    let flux = stream_flux(&g, |x, z| {
        (PI * x).sin().powi(2) * (PI * z).sin().powi(2) / PI
    });
    let r = run(&mut gamma, &b, &flux, Some(&eps), 300).unwrap();
    r.assert_bounded_and_conserved();
    // Liquid reached the hole.
    let mut inside = 0.0;
    gamma.for_each_interior(|[i, _, k], v| {
        if eps.get(i, 0, k) < 1.0 {
            inside += v;
        }
    });
    assert!(inside > 1.0, "liquid in the hole: {inside} cells");
}

#[test]
fn bad_input_is_an_error() {
    let g = grid();
    assert!(
        AlgebraicScheme::new(
            &g,
            AlgebraicParams {
                c_gamma: f64::NAN,
                ..AlgebraicParams::default()
            }
        )
        .is_err()
    );
    let mut s = AlgebraicScheme::new(&g, AlgebraicParams::default()).unwrap();
    let b = Boundaries::walls(&g);
    let flux = StaggeredVector::zeros(&g);
    let mut gamma = CellField::zeros(&g);
    gamma.set(3, 0, 4, f64::NAN);
    let mut lf = StaggeredVector::zeros(&g);
    let input = TransportInput {
        flux: &flux,
        void_fraction: None,
        boundaries: &b,
        time: 0.0,
        step: 7,
    };
    assert!(s.advance(&mut gamma, &input, -1.0, &mut lf).is_err());
    match s.advance(&mut gamma, &input, 1e-3, &mut lf) {
        Err(FlowError::NonFinite {
            field,
            sample,
            step,
            ..
        }) => {
            assert_eq!(field, "liquid fraction");
            assert_eq!(sample, [3, 0, 4]);
            assert_eq!(step, 7);
        }
        other => panic!("expected a non-finite error, got {other:?}"),
    }
}

/// Inflow γ from the patches: liquid through a velocity inlet, and backflow at an
/// outlet with its `backflow_liquid_fraction`; the volume change equals the reported
/// boundary inflow.
#[test]
fn inlet_and_backflow_bring_their_liquid_fraction() {
    use sluice_mesh::TimeFunction;
    let g = grid();
    for (speed, expect) in [(1.0, 1.0), (-1.0, 0.25)] {
        let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
        d[Side::XMin as usize] = PatchKind::VelocityInlet {
            speed: TimeFunction::Constant(speed),
            liquid_fraction: 1.0,
        };
        d[Side::XMax as usize] = PatchKind::PressureOutlet {
            pressure: 0.0,
            backflow_liquid_fraction: 0.25,
        };
        let b = Boundaries::new(&g, d, Vec::new()).unwrap();
        let mut flux = StaggeredVector::zeros(&g);
        flux.x.fill(speed);
        let mut gamma = CellField::zeros(&g);
        let mut s = AlgebraicScheme::new(&g, AlgebraicParams::default()).unwrap();
        let dt = 0.5 * s.max_dt(&flux, None).dt;
        let mut lf = StaggeredVector::zeros(&g);
        let mut inflow = 0.0;
        for step in 0..200 {
            let input = TransportInput {
                flux: &flux,
                void_fraction: None,
                boundaries: &b,
                time: step as f64 * dt,
                step,
            };
            let info = s.advance(&mut gamma, &input, dt, &mut lf).unwrap();
            assert!(info.min >= 0.0 && info.max <= 1.0);
            inflow += info.boundary_inflow;
        }
        let v = liquid_volume(&gamma, None);
        assert!((v - inflow).abs() < 1e-12 * v.max(1.0), "{v} vs {inflow}");
        // 200 steps at Courant 0.25 fill 50 cells from the entry side.
        let entry = if speed > 0.0 { 0 } else { N as isize - 1 };
        let got = gamma.get(entry, 0, N as isize / 2);
        assert!(
            (got - expect).abs() < 1e-12,
            "γ at the entry {got}, expected {expect}"
        );
    }
}

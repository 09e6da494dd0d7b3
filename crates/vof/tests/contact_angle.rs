//! Static contact angle through the height functions (Afkhami & Bussmann 2008, Int. J.
//! Numer. Meth. Fluids 57:453, § 4): a half-disc drop resting on the floor, without
//! gravity, relaxes to the circular cap of the same area whose contact angle is the
//! wall's. The test reads the angle back from the drop's area `A` and its height `H` at
//! the centre: for a cap of radius `R` and angle θ, `H = R (1 − cos θ)` and
//! `A = R² (θ − sin θ cos θ)`, so `A / H² = (θ − sin θ cos θ) / (1 − cos θ)²`, a
//! decreasing function of θ that bisection inverts.

mod common;

use std::f64::consts::PI;

use common::disc;
use sluice_mesh::{Boundaries, Grid, Patch, PatchKind, Side};
use sluice_vof::{
    ContactAngles, CurvatureMethod, FlowParams, Fluid, Forcing, GeometricParams, Mixture,
    NormalMethod, SurfaceTension, TwoPhaseModel,
};

/// θ from `A / H²` by bisection on (0, π).
fn cap_angle(ratio: f64) -> f64 {
    let f = |t: f64| (t - t.sin() * t.cos()) / (1.0 - t.cos()).powi(2);
    let (mut lo, mut hi) = (1e-3, PI - 1e-3);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The floor of the drop's box: free-slip, with an optional wall patch `(name, from, to)`
/// over the cells `from..to` along x.
type FloorPatch = Option<(&'static str, usize, usize)>;

/// The drop of radius 0.25 on the floor of a 1 × 0.5 box of 48 × 24 cells (R/h = 12),
/// contact angles `angles`, run for 2 time units (16 capillary times √(ρR³/σ), 1.6
/// viscous times R²/ν); returns the angle read from the final shape (rad) and the
/// liquid area error.
fn sessile_drop(angles: ContactAngles, patch: FloorPatch) -> (f64, f64) {
    let n = 48;
    let h = 1.0 / n as f64;
    let g = Grid::from_extent([0.0; 3], [1.0, h, 0.5], [n, 1, n / 2]).unwrap();
    let mut sides: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    sides[Side::ZMin as usize] = PatchKind::FreeSlipWall;
    let patches = patch
        .map(|(name, from, to)| Patch {
            name: name.into(),
            side: Side::ZMin,
            lo: [from, 0],
            hi: [to, 1],
            kind: PatchKind::FreeSlipWall,
        })
        .into_iter()
        .collect();
    let b = Boundaries::new(&g, sides, patches).unwrap();
    let gamma = disc(&g, [0.5, 0.0], 0.25);
    let fluid = Fluid {
        density: 1.0,
        viscosity: 0.05,
    };
    let mix = Mixture {
        liquid: fluid,
        gas: fluid,
    };
    let mut m = TwoPhaseModel::geometric(
        &g,
        b,
        mix,
        FlowParams::default(),
        GeometricParams {
            normal: NormalMethod::Elvira,
            ..GeometricParams::default()
        },
        &gamma,
    )
    .unwrap();
    m.set_surface_tension(SurfaceTension {
        coefficient: 1.0,
        curvature: CurvatureMethod::HeightFunction,
        contact_angles: angles,
    })
    .unwrap();
    let area0 = m.liquid_volume() / h;
    while m.time() < 2.0 {
        let dt = m.max_dt().min().min(2.0 - m.time());
        m.step(dt, &Forcing::default()).unwrap();
    }
    let gm = m.liquid_fraction();
    let area = m.liquid_volume() / h;
    // The centre line x = 0.5 is the face between columns n/2 − 1 and n/2.
    let column = |i: isize| (0..(n / 2) as isize).map(|k| gm.get(i, 0, k)).sum::<f64>() * h;
    let height = 0.5 * (column(n as isize / 2 - 1) + column(n as isize / 2));
    (
        cap_angle(area / (height * height)),
        ((area - area0) / area0).abs(),
    )
}

/// The bisection inverts the cap relation (a check of the measuring device itself).
#[test]
fn cap_relation_inverts() {
    for deg in [30.0_f64, 60.0, 90.0, 120.0, 150.0] {
        let t = deg.to_radians();
        let ratio = (t - t.sin() * t.cos()) / (1.0 - t.cos()).powi(2);
        assert!((cap_angle(ratio) - t).abs() < 1e-9, "{deg}°");
    }
}

/// 60° and 120° floors (the half disc starts at 90°): the relaxed drop's angle within
/// 3° of the wall's (Afkhami & Bussmann 2008 report 1–2° at similar resolution), the
/// area kept to 1e-12. Measured: 59.95° and 119.61° (a 90° floor keeps 89.83°); with
/// the wall ignored the drop would stay at 90°.
#[test]
fn sessile_drop_takes_the_wall_angle() {
    for deg in [60.0_f64, 120.0] {
        let angles = ContactAngles::neutral().with_side(Side::ZMin, deg.to_radians());
        let (theta, area_err) = sessile_drop(angles, None);
        println!(
            "contact angle {deg}°: measured {:.2}°, area error {area_err:.1e}",
            theta.to_degrees()
        );
        assert!(
            (theta.to_degrees() - deg).abs() < 3.0,
            "wall {deg}°, drop {:.2}°",
            theta.to_degrees()
        );
        assert!(area_err < 1e-12, "area error {area_err:e}");
    }
}

/// A wall patch's own angle overrides its side's: the floor is 120° except for a
/// patch of 60° under the drop (x from 0.125 to 0.875, the drop spans 0.25–0.75 and
/// spreads), and the drop takes the patch's 60°; with the patch's angle ignored it
/// would take the side's 120°. Measured: the same 59.95° as a 60° side.
#[test]
fn a_wall_patch_angle_overrides_its_side() {
    let angles = ContactAngles::neutral()
        .with_side(Side::ZMin, 120f64.to_radians())
        .with_patch("wetting strip", 60f64.to_radians());
    let (theta, area_err) = sessile_drop(angles, Some(("wetting strip", 6, 42)));
    println!(
        "patch 60° on a 120° floor: measured {:.2}°, area error {area_err:.1e}",
        theta.to_degrees()
    );
    assert!(
        (theta.to_degrees() - 60.0).abs() < 3.0,
        "drop {:.2}°",
        theta.to_degrees()
    );
    assert!(area_err < 1e-12, "area error {area_err:e}");
}

/// Angles out of (0, π) and angles other than 90° with CSF curvature are refused,
/// naming the side or patch; so is an angle for a patch the boundaries lack.
#[test]
fn bad_contact_angles_are_refused() {
    let mut s = SurfaceTension {
        coefficient: 1.0,
        curvature: CurvatureMethod::HeightFunction,
        ..SurfaceTension::default()
    };
    s.contact_angles = ContactAngles::neutral().with_side(Side::XMax, PI);
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("XMax") && e.contains("0 < θ < π"), "{e}");
    s.contact_angles = ContactAngles::neutral().with_side(Side::XMax, 1.0);
    s.curvature = CurvatureMethod::default();
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("needs height-function curvature"), "{e}");
    s.curvature = CurvatureMethod::HeightFunction;
    s.contact_angles = ContactAngles::neutral().with_patch("strip", 0.0);
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("patch 'strip'") && e.contains("0 < θ < π"),
        "{e}"
    );
    // A patch the boundaries do not have.
    let g = Grid::from_extent([0.0; 3], [1.0, 0.1, 1.0], [10, 1, 10]).unwrap();
    s.contact_angles = ContactAngles::neutral().with_patch("strip", 1.0);
    let e = s
        .check_patches(&Boundaries::walls(&g))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("patch 'strip', which the boundaries do not have"),
        "{e}"
    );
}

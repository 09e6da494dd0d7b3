//! The geometric interface scheme: the Scardovelli–Zaleski plane relations against
//! closed forms and an independent quadrature, and the Weymouth–Yue split advection:
//! bounds and conservation over a translation and a rotation (2-D and 3-D), exact
//! transport of a straight interface, a time-varying fluid fraction ε < 1, inflow and
//! bad input.

mod common;

use common::{disc, stream_flux};
use std::f64::consts::PI;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Boundaries, CellField, Grid, PatchKind, Side, StaggeredVector, TimeFunction, Vec3, divergence,
};
use sluice_vof::interface::geometric::plane::{
    line_alpha, line_area, plane_alpha, plane_volume, slab_volume,
};
use sluice_vof::interface::liquid_volume;
use sluice_vof::{
    FlowError, GeometricParams, GeometricScheme, InterfaceScheme, NormalMethod, TransportInput,
    VoidFraction,
};

// ---------------------------------------------------------------- plane relations

/// Independent reference: the fraction of `[0,1]³` with `m·ξ ≤ α` by the midpoint rule
/// over the two axes of the smaller components (`k × k` points) and the exact length
/// along the axis of the largest. The integrand is Lipschitz (slope ≤ 1) with kinks on
/// two lines, so the error is ≤ about 2/k².
fn brute_volume(m: [f64; 3], alpha: f64, k: usize) -> f64 {
    let big = (0..3)
        .max_by(|&a, &b| m[a].abs().total_cmp(&m[b].abs()))
        .unwrap();
    let (p, q) = match big {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let mut sum = 0.0;
    for i in 0..k {
        for j in 0..k {
            let (x, y) = ((i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64);
            let rest = alpha - m[p] * x - m[q] * y;
            let len = if m[big] > 0.0 {
                rest / m[big]
            } else {
                1.0 - rest / m[big]
            };
            sum += len.clamp(0.0, 1.0);
        }
    }
    sum / (k * k) as f64
}

/// The 2-D reference: midpoint rule along the smaller component, exact length along
/// the larger; error ≤ about 2/k².
fn brute_area(m: [f64; 2], alpha: f64, k: usize) -> f64 {
    let (p, big) = if m[0].abs() > m[1].abs() {
        (1, 0)
    } else {
        (0, 1)
    };
    let mut sum = 0.0;
    for i in 0..k {
        let x = (i as f64 + 0.5) / k as f64;
        let rest = alpha - m[p] * x;
        let len = if m[big] > 0.0 {
            rest / m[big]
        } else {
            1.0 - rest / m[big]
        };
        sum += len.clamp(0.0, 1.0);
    }
    sum / k as f64
}

/// Random normals of every orientation, with the special ones: along an axis, in a
/// coordinate plane, with tiny components.
fn normals(rng: &mut ChaCha8Rng, count: usize) -> Vec<[f64; 3]> {
    let mut out = vec![
        [1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 2.0],
        [1.0, 1.0, 0.0],
        [-1.0, 0.0, 3.0],
        [1.0, 1.0, 1.0],
        [1e-14, 0.3, -0.7],
        [1e-9, 1e-9, 1.0],
        [0.2, -1e-12, 0.5],
        [0.5, 0.5, 1e-10],
        [0.3, 0.3, 0.4],
        [0.2, 0.4, 0.4],
    ];
    for _ in 0..count {
        let mut m: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        // A quarter of them 2-D (a zero component).
        if rng.random_bool(0.25) {
            m[rng.random_range(0..3)] = 0.0;
        }
        out.push(m);
    }
    out
}

/// A plane through the centre of the cell halves it, in every orientation.
#[test]
fn plane_through_centre_gives_half() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for m in normals(&mut rng, 200) {
        let alpha = 0.5 * (m[0] + m[1] + m[2]);
        let v = plane_volume(m, alpha);
        assert!((v - 0.5).abs() < 1e-15, "m {m:?}: V {v}");
    }
}

/// A corner cut is the simplex `α³/(6 m₁m₂m₃)` (3-D) or the triangle `α²/(2 m₁m₂)`
/// (2-D); from the opposite corner (all signs negative) the same volume.
#[test]
fn corner_cuts_are_simplices() {
    for m in [[1.0, 2.0, 3.0], [0.3, 0.5, 0.2], [1.0, 1.0, 1.0]] {
        let mn = m.iter().cloned().fold(f64::INFINITY, f64::min);
        for t in [0.01, 0.3, 0.99] {
            let alpha = t * mn;
            let exact = alpha.powi(3) / (6.0 * m[0] * m[1] * m[2]);
            let v = plane_volume(m, alpha);
            assert!(
                (v - exact).abs() < 1e-15 * exact.max(1e-300) + 1e-17,
                "{v} vs {exact}"
            );
            let neg = m.map(|x| -x);
            let from_far = plane_volume(neg, alpha - (m[0] + m[1] + m[2]));
            assert!((from_far - exact).abs() < 1e-15, "{from_far} vs {exact}");
        }
    }
    for m in [[1.0_f64, 2.0], [0.4, 0.1]] {
        let alpha = 0.5 * m[0].min(m[1]);
        let exact = alpha * alpha / (2.0 * m[0] * m[1]);
        assert!((line_area(m, alpha) - exact).abs() < 1e-16);
    }
}

/// Volume → plane constant → volume to 10⁻¹⁴ for every orientation, 2-D and 3-D, and
/// volumes at and near 0, ½ and 1.
#[test]
fn plane_round_trip_to_round_off() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut worst: f64 = 0.0;
    let mut volumes = vec![0.0, 1e-300, 1e-15, 1e-9, 0.5, 1.0 - 1e-9, 1.0 - 1e-15, 1.0];
    for _ in 0..60 {
        volumes.push(rng.random_range(0.0..1.0));
    }
    for m in normals(&mut rng, 400) {
        for &v in &volumes {
            let alpha = plane_alpha(m, v).unwrap();
            let back = plane_volume(m, alpha);
            worst = worst.max((back - v).abs());
            assert!(
                (back - v).abs() <= 1e-14,
                "m {m:?}, V {v}: α {alpha} gives {back}"
            );
        }
        let m2 = [m[0], m[2]];
        if m2 != [0.0, 0.0] {
            for &v in &volumes {
                let back = line_area(m2, line_alpha(m2, v).unwrap());
                assert!((back - v).abs() <= 1e-14, "2-D m {m2:?}, V {v}: {back}");
            }
        }
    }
    println!("worst round trip {worst:e}");
    assert!(plane_alpha([0.0; 3], 0.5).is_none());
    assert!(plane_alpha([f64::NAN, 1.0, 0.0], 0.5).is_none());
}

/// The closed-form volumes against the independent quadrature (3-D: 400² points,
/// error ≤ 2/400² ≈ 1.3·10⁻⁵; 2-D: 10⁵ points, ≤ 2·10⁻¹⁰), and the slab volume against
/// the quadrature of the slab.
#[test]
fn plane_volume_matches_quadrature() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for m in normals(&mut rng, 40) {
        let s = m[0].abs() + m[1].abs() + m[2].abs();
        let lowest: f64 = m.iter().filter(|x| **x < 0.0).sum();
        for _ in 0..3 {
            let alpha = lowest + rng.random_range(0.0..1.0) * s;
            let v = plane_volume(m, alpha);
            let q = brute_volume(m, alpha, 400);
            assert!((v - q).abs() < 2e-5, "m {m:?}, α {alpha}: {v} vs {q}");
            let m2 = [m[0], m[2]];
            if m2 != [0.0, 0.0] {
                let alpha2 = m2.iter().filter(|x| **x < 0.0).sum::<f64>()
                    + rng.random_range(0.0..1.0) * (m2[0].abs() + m2[1].abs());
                let (a, b) = (line_area(m2, alpha2), brute_area(m2, alpha2, 100_000));
                assert!((a - b).abs() < 1e-9, "2-D m {m2:?}, α {alpha2}: {a} vs {b}");
            }
            // The slab [lo, lo + w] along a random axis: the same quadrature on the
            // slab mapped to the unit cube.
            let axis = rng.random_range(0..3);
            let (lo, w) = (rng.random_range(0.0..0.6), rng.random_range(0.05..0.4));
            let mut ms = m;
            ms[axis] *= w;
            let q = brute_volume(ms, alpha - m[axis] * lo, 400);
            let sv = slab_volume(m, alpha, axis, lo, w);
            assert!(
                (sv - q).abs() < 2e-5,
                "slab {axis} [{lo}, +{w}]: {sv} vs {q}"
            );
        }
    }
}

// ---------------------------------------------------------------- advection

const N: usize = 64;

fn grid_2d(n: usize) -> Grid {
    Grid::from_extent([0.0; 3], [1.0, 1.0 / n as f64, 1.0], [n, 1, n]).unwrap()
}

fn periodic(g: &Grid) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::Periodic);
    if !g.is_active(sluice_mesh::Axis::Y) {
        d[Side::YMin as usize] = PatchKind::NoSlipWall;
        d[Side::YMax as usize] = PatchKind::NoSlipWall;
    }
    Boundaries::new(g, d, Vec::new()).unwrap()
}

struct Run {
    min: f64,
    max: f64,
    worst_step_drift: f64,
    total_drift: f64,
}

impl Run {
    /// 0 ≤ γ ≤ 1 to 10⁻¹², the liquid volume to 10⁻¹² relative in total.
    fn assert_bounded_and_conserved(&self) {
        assert!(
            self.min >= -1e-12 && self.max <= 1.0 + 1e-12,
            "γ in [{:e}, 1 + {:e}]",
            self.min,
            self.max - 1.0
        );
        assert!(
            self.total_drift < 1e-12,
            "total drift {:e}",
            self.total_drift
        );
    }
}

/// Steps of `scheme` with a constant flux and fluid fraction `eps(step)` (old, new).
fn run(
    scheme: &mut GeometricScheme,
    gamma: &mut CellField,
    boundaries: &Boundaries,
    flux: &StaggeredVector,
    dt: f64,
    steps: usize,
) -> Run {
    let g = gamma.grid().clone();
    let mut lflux = StaggeredVector::zeros(&g);
    let v0 = liquid_volume(gamma, None);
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
            void_fraction: None,
            boundaries,
            time: step as f64 * dt,
            step: step as u64,
        };
        let info = scheme.advance(gamma, &input, dt, &mut lflux).unwrap();
        out.min = out.min.min(info.min);
        out.max = out.max.max(info.max);
        out.worst_step_drift = out
            .worst_step_drift
            .max(((info.liquid_volume - prev) / v0).abs());
        prev = info.liquid_volume;
    }
    out.total_drift = ((prev - v0) / v0).abs();
    println!(
        "{:?}, {steps} steps: γ in [{:e}, 1 + {:e}], worst step drift {:e}, total {:e}",
        scheme.params().normal,
        out.min,
        out.max - 1.0,
        out.worst_step_drift,
        out.total_drift
    );
    out
}

fn scheme(g: &Grid, normal: NormalMethod) -> GeometricScheme {
    GeometricScheme::new(
        g,
        GeometricParams {
            normal,
            ..GeometricParams::default()
        },
    )
    .unwrap()
}

const METHODS_2D: [NormalMethod; 5] = [
    NormalMethod::Youngs,
    NormalMethod::CentredColumns,
    NormalMethod::Mixed,
    NormalMethod::Elvira,
    NormalMethod::Lvira,
];

/// Translation in a periodic box along (1, 0, 0.5) for one period in x: bounded and
/// conserved to round-off, the disc back where it started up to the shape error.
#[test]
fn translated_disc_is_bounded_and_conserved() {
    let g = grid_2d(N);
    let b = periodic(&g);
    let mut flux = StaggeredVector::zeros(&g);
    flux.x.fill(1.0);
    flux.z.fill(0.5);
    let mut e1s = Vec::new();
    for method in METHODS_2D {
        let mut gamma = disc(&g, [0.3, 0.3], 0.15);
        let g0 = gamma.clone();
        let mut s = scheme(&g, method);
        // Δt = 0.5 h: 128 steps move the disc by (1, 0.5); twice that returns it.
        let dt = 0.5 / N as f64;
        assert!(dt <= s.max_dt(&flux, None).dt * (1.0 + 1e-12));
        let r = run(&mut s, &mut gamma, &b, &flux, dt, 256);
        r.assert_bounded_and_conserved();
        let mut e1 = 0.0;
        gamma.for_each_interior(|[i, j, k], v| e1 += (v - g0.get(i, j, k)).abs());
        let e1 = e1 / (N * N) as f64;
        println!("{method:?}: translation E1 = {e1:e}");
        e1s.push(e1);
    }
    // A disc of 9.6 cells' radius keeps its shape: E1 (Σ|γ − γ₀|h²) after 256 steps
    // below 4 % of its area π·0.15² ≈ 0.071 with every normal; ELVIRA and the mixed
    // normal are the sharper ones.
    assert!(e1s.iter().all(|&e| e < 3e-3), "E1 {e1s:?}");
    assert!(
        e1s[3] < e1s[0],
        "ELVIRA {} not below Youngs {}",
        e1s[3],
        e1s[0]
    );
}

/// Rotation by a vortex in a closed box (ψ = sin²(πx) sin²(πz)/π vanishes on the walls).
#[test]
fn rotated_disc_is_bounded_and_conserved() {
    let g = grid_2d(N);
    let b = Boundaries::walls(&g);
    let flux = stream_flux(&g, |x, z| {
        (PI * x).sin().powi(2) * (PI * z).sin().powi(2) / PI
    });
    for method in METHODS_2D {
        let mut gamma = disc(&g, [0.5, 0.72], 0.15);
        let mut s = scheme(&g, method);
        let dt = s.max_dt(&flux, None).dt;
        let r = run(&mut s, &mut gamma, &b, &flux, dt, 300);
        r.assert_bounded_and_conserved();
    }
}

/// A band between two parallel lines of slope 2 in a periodic box (z − 2x ∈ (c₁, c₂)
/// mod 1) translated along (1, 0, 0.5): methods that reconstruct a line exactly
/// (centred columns, ELVIRA, LVIRA) and exact split fluxes carry it without error, to
/// round-off over 100 steps.
#[test]
fn straight_interface_translates_exactly() {
    let n = 32;
    let g = grid_2d(n);
    let h = 1.0 / n as f64;
    let b = periodic(&g);
    let band = |c1: f64, c2: f64| {
        CellField::from_fn(&g, |x: Vec3| {
            let (x0, z0) = (x.x - 0.5 * h, x.z - 0.5 * h);
            // s = z − 2x over the cell: ξ, ζ in the unit square, m = (−2, 1)h.
            let below = |c: f64| line_area([-2.0, 1.0], (c - z0 + 2.0 * x0) / h);
            (-4..=4)
                .map(|q| below(c2 + q as f64) - below(c1 + q as f64))
                .sum()
        })
    };
    let mut flux = StaggeredVector::zeros(&g);
    flux.x.fill(1.0);
    flux.z.fill(0.5);
    let dt = 0.37 * h;
    let steps = 100;
    let t = dt * steps as f64;
    // z − 2x moves by (0.5 − 2)t.
    let exact = band(0.1 - 1.5 * t, 0.5 - 1.5 * t);
    for method in [
        NormalMethod::CentredColumns,
        NormalMethod::Elvira,
        NormalMethod::Lvira,
    ] {
        let mut gamma = band(0.1, 0.5);
        let mut s = scheme(&g, method);
        let r = run(&mut s, &mut gamma, &b, &flux, dt, steps);
        r.assert_bounded_and_conserved();
        let mut worst: f64 = 0.0;
        gamma.for_each_interior(|[i, j, k], v| worst = worst.max((v - exact.get(i, j, k)).abs()));
        println!("{method:?}: straight band, largest error {worst:e}");
        assert!(worst < 1e-12, "{method:?}: largest error {worst:e}");
    }
}

/// LVIRA against ELVIRA on a circle of radius 5.3 cells (area fractions by 200²
/// midpoints per cell): LVIRA minimises Pilliod & Puckett's (2004) 3 × 3 volume error
/// `Σ_o (V(m, α − m·o) − γ_o)²` (α from the centre cell's γ) over the normal's angle,
/// ELVIRA over six candidates, so LVIRA's error is never larger, and on a curved
/// interface it is smaller in most cells — a search that did not move would fail here.
#[test]
fn lvira_lowers_the_block_error_of_elvira_around_a_circle() {
    use sluice_vof::interface::geometric::normal::{Block, elvira, lvira};
    let (r, c) = (5.3, [0.37, 0.21]);
    let m = 200;
    let span = 8isize;
    let side = (2 * span + 1) as usize;
    let mut table = vec![0.0; side * side];
    for i in -span..=span {
        for k in -span..=span {
            let mut inside = 0usize;
            for a in 0..m {
                for b in 0..m {
                    let x = i as f64 + (a as f64 + 0.5) / m as f64 - c[0];
                    let z = k as f64 + (b as f64 + 0.5) / m as f64 - c[1];
                    inside += usize::from(x * x + z * z < r * r);
                }
            }
            table[(i + span) as usize * side + (k + span) as usize] =
                inside as f64 / (m * m) as f64;
        }
    }
    let frac = |i: isize, k: isize| table[(i + span) as usize * side + (k + span) as usize];
    let block_error = |n: [f64; 3], i: isize, k: isize| {
        let alpha = plane_alpha(n, frac(i, k)).unwrap();
        let mut e = 0.0;
        for a in -1..=1isize {
            for d in -1..=1isize {
                let shift = n[0] * a as f64 + n[2] * d as f64;
                e += (plane_volume(n, alpha - shift) - frac(i + a, k + d)).powi(2);
            }
        }
        e
    };
    let (mut cells, mut lower, mut sum_e, mut sum_l) = (0, 0, 0.0, 0.0);
    for i in 1 - span..span {
        for k in 1 - span..span {
            if !(0.05..=0.95).contains(&frac(i, k)) {
                continue;
            }
            // v[a][b][d]: offsets along x, y (flat: copied), z.
            let v = std::array::from_fn(|a| {
                std::array::from_fn(|_| {
                    std::array::from_fn(|d| frac(i + a as isize - 1, k + d as isize - 1))
                })
            });
            let block = Block {
                v,
                active: [true, false, true],
            };
            let (ee, el) = (
                block_error(elvira(&block), i, k),
                block_error(lvira(&block), i, k),
            );
            assert!(
                el <= ee * (1.0 + 1e-12),
                "cell ({i}, {k}): LVIRA {el:e} > ELVIRA {ee:e}"
            );
            cells += 1;
            lower += usize::from(el < 0.99 * ee);
            sum_e += ee;
            sum_l += el;
        }
    }
    println!(
        "{cells} cells, LVIRA lower in {lower}; mean block error ELVIRA {:e}, LVIRA {:e}",
        sum_e / cells as f64,
        sum_l / cells as f64
    );
    assert!(cells > 30, "{cells} interface cells");
    // Measured: 19 of 31 cells lower by more than 1 %, the mean 2.8 % lower — ELVIRA's
    // candidates are already close to the optimum, LVIRA refines them.
    assert!(
        lower * 2 >= cells,
        "LVIRA lower by 1 % in only {lower} of {cells} cells"
    );
    assert!(
        sum_l < 0.98 * sum_e,
        "mean {sum_l} against ELVIRA's {sum_e}"
    );
}

/// 3-D: a sphere translated obliquely in a periodic 16³ box, and the mixed and Youngs
/// normals: bounded and conserved to round-off.
#[test]
fn translated_sphere_3d_is_bounded_and_conserved() {
    let n = 16;
    let g = Grid::from_extent([0.0; 3], [1.0; 3], [n, n, n]).unwrap();
    let b = periodic(&g);
    let mut flux = StaggeredVector::zeros(&g);
    flux.x.fill(1.0);
    flux.y.fill(-0.7);
    flux.z.fill(0.4);
    for method in [NormalMethod::Mixed, NormalMethod::Youngs] {
        let mut gamma = sphere(&g, [0.4, 0.5, 0.6], 0.25);
        let mut s = scheme(&g, method);
        let dt = s.max_dt(&flux, None).dt;
        let r = run(&mut s, &mut gamma, &b, &flux, dt, 60);
        r.assert_bounded_and_conserved();
    }
}

/// The cell fractions of the sphere of radius `r` about `c` by a 6³ midpoint rule.
fn sphere(g: &Grid, c: [f64; 3], r: f64) -> CellField {
    let h = g.h(sluice_mesh::Axis::X);
    CellField::from_fn(g, |x: Vec3| {
        let mut inside = 0;
        for a in 0..6 {
            for bb in 0..6 {
                for cc in 0..6 {
                    let p = [a, bb, cc].map(|s| (s as f64 + 0.5) / 6.0 * h - 0.5 * h);
                    let d = (x.x + p[0] - c[0]).powi(2)
                        + (x.y + p[1] - c[1]).powi(2)
                        + (x.z + p[2] - c[2]).powi(2);
                    if d < r * r {
                        inside += 1;
                    }
                }
            }
        }
        inside as f64 / 216.0
    })
}

/// 3-D rotation: a sphere of radius 0.15 whose centre is 0.2 from the axis, carried one
/// revolution by the solid-body rotation ω × (x − ½) about the oblique axis
/// ω ∝ (1, 2, 3) (each face flux is independent of the face's own coordinate, so the
/// field is discretely divergence-free and periodic). Every sweep direction and all
/// three normal components are exercised. Bounded and conserved to round-off; the
/// shape error `E1 = Σ|γ − γ₀|h³`, relative to the sphere's volume, falls at least
/// at first order from 16³ to 32³ with the mixed normals, and the mixed normals are no
/// worse than Youngs' at 32³ (Aulisa et al. 2007). Measured: mixed 0.177 (16³, R/h =
/// 2.4) and 0.0382 (32³), order 2.2; Youngs 0.0400 at 32³.
#[test]
fn rotated_sphere_3d_is_bounded_and_conserved() {
    let axis = {
        let w = [1.0, 2.0, 3.0];
        let norm: f64 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
        w.map(|c: f64| c / norm.sqrt())
    };
    // Unit angular speed: one revolution in 2π.
    let omega = axis;
    // A centre 0.2 from the axis through (½, ½, ½): ½ + 0.2 e with e ⟂ ω.
    let e = {
        let t = [axis[1], -axis[0], 0.0];
        let n = (t[0] * t[0] + t[1] * t[1]).sqrt();
        [t[0] / n, t[1] / n, 0.0]
    };
    let centre = [0.5 + 0.2 * e[0], 0.5 + 0.2 * e[1], 0.5 + 0.2 * e[2]];
    let r = 0.15;
    let volume = 4.0 / 3.0 * PI * r * r * r;
    let mut e1 = Vec::new();
    for (n, methods) in [
        (16, &[NormalMethod::Mixed][..]),
        (32, &[NormalMethod::Mixed, NormalMethod::Youngs][..]),
    ] {
        let g = Grid::from_extent([0.0; 3], [1.0; 3], [n, n, n]).unwrap();
        let b = periodic(&g);
        let h = 1.0 / n as f64;
        // u = ω × (x − ½) at the face centres (the flux per unit area).
        let mut flux = StaggeredVector::zeros(&g);
        flux.x.par_set_interior(|[_, j, k]| {
            let (y, z) = ((j as f64 + 0.5) * h - 0.5, (k as f64 + 0.5) * h - 0.5);
            omega[1] * z - omega[2] * y
        });
        flux.y.par_set_interior(|[i, _, k]| {
            let (x, z) = ((i as f64 + 0.5) * h - 0.5, (k as f64 + 0.5) * h - 0.5);
            omega[2] * x - omega[0] * z
        });
        flux.z.par_set_interior(|[i, j, _]| {
            let (x, y) = ((i as f64 + 0.5) * h - 0.5, (j as f64 + 0.5) * h - 0.5);
            omega[0] * y - omega[1] * x
        });
        let gamma0 = sphere(&g, centre, r);
        for &method in methods {
            let mut gamma = gamma0.clone();
            let mut s = scheme(&g, method);
            let dt_max = s.max_dt(&flux, None).dt;
            let steps = (2.0 * PI / dt_max).ceil() as usize;
            let dt = 2.0 * PI / steps as f64;
            let run = run(&mut s, &mut gamma, &b, &flux, dt, steps);
            run.assert_bounded_and_conserved();
            let err =
                gamma.par_sum(|[i, j, k], v| (v - gamma0.get(i, j, k)).abs()) * h.powi(3) / volume;
            println!("{method:?} {n}³: E1/V = {err:.3e} after one revolution ({steps} steps)");
            e1.push((n, method, err));
        }
    }
    let (coarse, fine, youngs) = (e1[0].2, e1[1].2, e1[2].2);
    let order = (coarse / fine).log2();
    println!("mixed normals: observed order {order:.2}");
    assert!(order >= 1.0, "order {order}");
    assert!(fine <= youngs, "mixed {fine:e} vs Youngs {youngs:e}");
}

/// A time-varying fluid fraction ε < 1 (a porous blob that breathes) with a
/// discretely consistent flux: a vortex plus a potential part `φ = ∇χ` with
/// `ε^{n+1} = εⁿ − Δt ∇·φ` exactly as the flux implies. Σ εγV conserved to 10⁻¹²,
/// 0 ≤ γ ≤ 1 to 10⁻¹², and liquid reaches the blob.
#[test]
fn varying_fluid_fraction_keeps_liquid_volume_and_bounds() {
    let g = grid_2d(N);
    let b = Boundaries::walls(&g);
    let h = 1.0 / N as f64;
    let vortex = stream_flux(&g, |x, z| {
        (PI * x).sin().powi(2) * (PI * z).sin().powi(2) / PI
    });
    // χ at cell centres with zero normal derivative at the walls (cos modes), so the
    // potential flux vanishes on the boundary faces.
    let chi = |x: f64, z: f64| (PI * x).cos() * (2.0 * PI * z).cos() * 0.02;
    let potential = |amp: f64| {
        let mut f = StaggeredVector::zeros(&g);
        f.x.par_set_interior(|[i, _, k]| {
            if i == 0 || i == N as isize {
                return 0.0;
            }
            let (x, z) = (i as f64 * h, (k as f64 + 0.5) * h);
            amp * (chi(x + 0.5 * h, z) - chi(x - 0.5 * h, z)) / h
        });
        f.z.par_set_interior(|[i, _, k]| {
            if k == 0 || k == N as isize {
                return 0.0;
            }
            let (x, z) = ((i as f64 + 0.5) * h, k as f64 * h);
            amp * (chi(x, z + 0.5 * h) - chi(x, z - 0.5 * h)) / h
        });
        f
    };
    let mut eps = CellField::from_fn(&g, |x| {
        let r2 = (x.x - 0.3).powi(2) + (x.z - 0.5).powi(2);
        1.0 - 0.5 * (-r2 / 0.01).exp()
    });
    let mut gamma = disc(&g, [0.5, 0.72], 0.15);
    let mut s = scheme(&g, NormalMethod::Mixed);
    let mut lflux = StaggeredVector::zeros(&g);
    let mut div = CellField::zeros(&g);
    let v0 = liquid_volume(&gamma, Some(&eps));
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut min_eps = f64::INFINITY;
    let mut volume = v0;
    for step in 0..300 {
        let amp = (step as f64 * 0.05).sin();
        let mut flux = potential(amp);
        flux.x
            .par_for_each_interior_mut(|[i, j, k], v| *v += vortex.x.get(i, j, k));
        flux.z
            .par_for_each_interior_mut(|[i, j, k], v| *v += vortex.z.get(i, j, k));
        let dt = s.max_dt(&flux, Some(&eps)).dt;
        divergence(&flux, &mut div).unwrap();
        let mut eps_new = eps.clone();
        eps_new.par_for_each_interior_mut(|[i, j, k], v| *v -= dt * div.get(i, j, k));
        let input = TransportInput {
            flux: &flux,
            void_fraction: Some(VoidFraction {
                old: &eps,
                new: &eps_new,
            }),
            boundaries: &b,
            time: 0.0,
            step,
        };
        let info = s.advance(&mut gamma, &input, dt, &mut lflux).unwrap();
        lo = lo.min(info.min);
        hi = hi.max(info.max);
        volume = info.liquid_volume;
        eps = eps_new;
        eps.for_each_interior(|_, e| min_eps = min_eps.min(e));
    }
    let drift = ((volume - v0) / v0).abs();
    println!(
        "ε ≥ {min_eps}, γ in [{lo:e}, 1 + {:e}], drift {drift:e}",
        hi - 1.0
    );
    assert!(min_eps < 0.6, "the blob was porous: min ε {min_eps}");
    assert!(lo >= -1e-12 && hi <= 1.0 + 1e-12, "γ in [{lo}, {hi}]");
    assert!(drift < 1e-12, "drift {drift:e}");
    let mut inside = 0.0;
    gamma.for_each_interior(|[i, j, k], v| {
        if eps.get(i, j, k) < 0.9 {
            inside += v;
        }
    });
    assert!(inside > 1.0, "liquid in the blob: {inside} cells");
}

/// Liquid through a velocity inlet, and through an outlet as backflow: the volume
/// change equals the reported boundary inflow, and the entry cells fill with liquid
/// (the inflow γ of the patch that the flow enters through; the other patch's is 0).
/// A mixed inflow γ (0 < γ < 1) would be reconstructed into a sharp front inside: PLIC
/// has no notion of a mixture.
#[test]
fn inlet_and_backflow_bring_their_liquid_fraction() {
    let g = grid_2d(N);
    for (speed, expect) in [(1.0, 1.0), (-1.0, 1.0)] {
        let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::FreeSlipWall);
        d[Side::XMin as usize] = PatchKind::VelocityInlet {
            speed: TimeFunction::Constant(speed),
            liquid_fraction: if speed > 0.0 { 1.0 } else { 0.0 },
        };
        d[Side::XMax as usize] = PatchKind::PressureOutlet {
            pressure: 0.0,
            backflow_liquid_fraction: if speed > 0.0 { 0.0 } else { 1.0 },
        };
        let b = Boundaries::new(&g, d, Vec::new()).unwrap();
        let mut flux = StaggeredVector::zeros(&g);
        flux.x.fill(speed);
        let mut gamma = CellField::zeros(&g);
        let mut s = scheme(&g, NormalMethod::Mixed);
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
            assert!(info.min >= -1e-15 && info.max <= 1.0 + 1e-15);
            inflow += info.boundary_inflow;
        }
        let v = liquid_volume(&gamma, None);
        assert!((v - inflow).abs() < 1e-12 * v.max(1.0), "{v} vs {inflow}");
        let entry = if speed > 0.0 { 0 } else { N as isize - 1 };
        let got = gamma.get(entry, 0, N as isize / 2);
        assert!(
            (got - expect).abs() < 1e-12,
            "γ at the entry {got}, expected {expect}"
        );
    }
}

#[test]
fn bad_input_is_an_error() {
    let g = grid_2d(N);
    let bad = GeometricParams {
        courant: 0.7,
        ..GeometricParams::default()
    };
    assert!(GeometricScheme::new(&g, bad).is_err());
    let g3 = Grid::from_extent([0.0; 3], [1.0; 3], [4, 4, 4]).unwrap();
    assert!(
        GeometricScheme::new(
            &g3,
            GeometricParams {
                normal: NormalMethod::Elvira,
                ..GeometricParams::default()
            }
        )
        .is_err()
    );
    let mut s = scheme(&g, NormalMethod::Mixed);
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
    assert!(s.advance(&mut gamma, &input, f64::NAN, &mut lf).is_err());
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
    let other = grid_2d(8);
    let mut wrong = CellField::zeros(&other);
    assert!(s.advance(&mut wrong, &input, 1e-3, &mut lf).is_err());
}

/// The two-phase model with the geometric scheme: water under air in a closed box
/// stays put; the liquid volume is conserved to 10⁻¹² and γ bounded up to Δt × the
/// projection's divergence residual (≈ 10⁻¹², as for the algebraic scheme).
#[test]
fn two_phase_model_runs_with_the_geometric_scheme() {
    use sluice_vof::{FlowParams, Forcing, TimeStepControl, TwoPhaseModel};
    let m = common::WATER_AIR;
    let grid = Grid::from_extent([0.0; 3], [0.1, 0.01, 0.1], [16, 1, 16]).unwrap();
    let gamma = CellField::from_fn(&grid, |x| if x.z < 0.05 + 0.02 * x.x { 1.0 } else { 0.0 });
    let params = FlowParams {
        gravity: [0.0, 0.0, -9.81],
        ..FlowParams::default()
    };
    let mut vof = TwoPhaseModel::geometric(
        &grid,
        Boundaries::walls(&grid),
        m,
        params,
        GeometricParams::default(),
        &gamma,
    )
    .unwrap();
    assert_eq!(vof.scheme().name(), "geometric");
    let v0 = vof.liquid_volume();
    let mut control = TimeStepControl::new(1e-3, 1.2);
    for _ in 0..20 {
        let dt = control.next(&vof.max_dt().all());
        let info = vof.step(dt, &Forcing::default()).unwrap();
        assert!(info.interface.min >= -1e-9 && info.interface.max <= 1.0 + 1e-9);
    }
    assert!(((vof.liquid_volume() - v0) / v0).abs() < 1e-12);
}

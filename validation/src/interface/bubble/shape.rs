//! What is measured of the bubble from γ: its circularity 2√(πA)/P (the perimeter from
//! the γ = 0.5 contour or the PLIC segments), its centroid and its rise velocity.

use super::*;

/// One sample of the benchmark quantities.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sample {
    pub(super) t: f64,
    pub(super) centroid: f64,
    pub(super) rise_velocity: f64,
    pub(super) circularity: f64,
    /// Circularity from the geometric scheme's PLIC segments (NaN for the algebraic).
    pub(super) circularity_plic: f64,
}

/// Cell fractions of the liquid outside the disc of radius `r` at `c` (x–z).
pub(super) fn outside_disc(g: &Grid, c: [f64; 2], r: f64) -> CellField {
    let h = g.h(Axis::X);
    let mut f = CellField::zeros(g);
    f.par_set_interior(|[i, _, k]| {
        let (x0, z0) = (i as f64 * h, k as f64 * h);
        let q = 64;
        let mut sum = 0.0;
        for s in 0..q {
            let x = x0 + (s as f64 + 0.5) / q as f64 * h;
            let w2 = r * r - (x - c[0]).powi(2);
            if w2 > 0.0 {
                let w = w2.sqrt();
                sum += ((c[1] + w).min(z0 + h) - (c[1] - w).max(z0)).max(0.0);
            }
        }
        1.0 - sum / (q as f64 * h)
    });
    f
}

/// Length of the γ = ½ contour of the cell-centre values (marching squares on the
/// dual grid), and the crossing points.
pub(super) fn contour(gamma: &CellField, n: [usize; 2], h: f64) -> (f64, Vec<(f64, f64)>) {
    let mut length = 0.0;
    let mut points = Vec::new();
    for i in 0..n[0] - 1 {
        for k in 0..n[1] - 1 {
            // Corners counter-clockwise from the lower left: (i, k), (i+1, k),
            // (i+1, k+1), (i, k+1).
            let c = [(0, 0), (1, 0), (1, 1), (0, 1)];
            let v: [f64; 4] =
                c.map(|(di, dk)| gamma.get((i + di) as isize, 0, (k + dk) as isize) - 0.5);
            let inside = v.map(|x| x > 0.0);
            if inside.iter().all(|&s| s) || inside.iter().all(|&s| !s) {
                continue;
            }
            // Edge e joins corners e and e + 1.
            let mut cross: [Option<(f64, f64)>; 4] = [None; 4];
            for (a, slot) in cross.iter_mut().enumerate() {
                let b = (a + 1) % 4;
                if inside[a] != inside[b] {
                    let s = v[a] / (v[a] - v[b]);
                    let (xa, za) = (c[a].0 as f64, c[a].1 as f64);
                    let (xb, zb) = (c[b].0 as f64, c[b].1 as f64);
                    let x = (i as f64 + 0.5 + xa + s * (xb - xa)) * h;
                    let z = (k as f64 + 0.5 + za + s * (zb - za)) * h;
                    *slot = Some((x, z));
                    points.push((x, z));
                }
            }
            let dist = |p: Option<(f64, f64)>, q: Option<(f64, f64)>| match (p, q) {
                (Some(p), Some(q)) => ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt(),
                _ => 0.0,
            };
            let found: Vec<usize> = (0..4).filter(|&e| cross[e].is_some()).collect();
            if found.len() == 2 {
                length += dist(cross[found[0]], cross[found[1]]);
            } else {
                // A saddle: corners 0 and 2 on one side. If the centre is on their side
                // they are joined, and the segments cut off corners 1 (edges 0, 1) and 3
                // (edges 2, 3); else corners 0 (edges 3, 0) and 2 (edges 1, 2).
                let centre = v.iter().sum::<f64>() > 0.0;
                if centre == inside[0] {
                    length += dist(cross[0], cross[1]) + dist(cross[2], cross[3]);
                } else {
                    length += dist(cross[3], cross[0]) + dist(cross[1], cross[2]);
                }
            }
        }
    }
    (length, points)
}

/// Total length of the PLIC segments (ELVIRA normals) of the cells with
/// `tol < γ < 1 − tol`.
pub(super) fn plic_length(gamma: &CellField, n: [usize; 2], h: f64) -> f64 {
    let tol = 1e-8;
    let active = [true, false, true];
    let mut length = 0.0;
    for i in 0..n[0] as isize {
        for k in 0..n[1] as isize {
            let f = gamma.get(i, 0, k);
            if !(f > tol && f < 1.0 - tol) {
                continue;
            }
            let block = Block::gather(active, |o| gamma.get(i + o[0], 0, k + o[2]));
            let m = normal(&block, NormalMethod::Elvira);
            let Some(alpha) = plane_alpha(m, f) else {
                continue;
            };
            length += h * segment_in_unit_square([m[0], m[2]], alpha);
        }
    }
    length
}

/// Length of the part of the line `m₀ξ + m₁ζ = α` inside the unit square.
pub(super) fn segment_in_unit_square(m: [f64; 2], alpha: f64) -> f64 {
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(4);
    let eps = 1e-12;
    for side in [0.0, 1.0] {
        if m[1].abs() > eps {
            let z = (alpha - m[0] * side) / m[1];
            if (-eps..=1.0 + eps).contains(&z) {
                pts.push((side, z.clamp(0.0, 1.0)));
            }
        }
        if m[0].abs() > eps {
            let x = (alpha - m[1] * side) / m[0];
            if (-eps..=1.0 + eps).contains(&x) {
                pts.push((x.clamp(0.0, 1.0), side));
            }
        }
    }
    let mut best: f64 = 0.0;
    for a in &pts {
        for b in &pts {
            best = best.max(((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt());
        }
    }
    best
}

/// The benchmark quantities of the current state.
pub(super) fn sample(
    m: &TwoPhaseModel,
    n: [usize; 2],
    h: f64,
    plic: bool,
) -> (Sample, Vec<(f64, f64)>) {
    let gamma = m.liquid_fraction();
    let w = &m.flow().velocity().z;
    let (mut area, mut zc, mut uc) = (0.0, 0.0, 0.0);
    for i in 0..n[0] as isize {
        for k in 0..n[1] as isize {
            let b = 1.0 - gamma.get(i, 0, k);
            if b <= 0.0 {
                continue;
            }
            let z = (k as f64 + 0.5) * h;
            area += b;
            zc += b * z;
            uc += b * 0.5 * (w.get(i, 0, k) + w.get(i, 0, k + 1));
        }
    }
    let (perimeter, shape) = contour(gamma, n, h);
    let equivalent = 2.0 * (PI * area * h * h).sqrt();
    let circularity_plic = if plic {
        equivalent / plic_length(gamma, n, h)
    } else {
        f64::NAN
    };
    (
        Sample {
            t: m.time(),
            centroid: zc / area,
            rise_velocity: uc / area,
            circularity: equivalent / perimeter,
            circularity_plic,
        },
        shape,
    )
}

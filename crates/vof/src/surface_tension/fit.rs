//! Curvature from surfaces fitted to the PLIC interface fragments around a cell: the
//! last fallback of the height functions before CSF, for cells where no axis gives
//! consistent heights and no neighbour has heights (under-resolved drops, bubbles and
//! threads, `R ≲ 2h`).
//!
//! In every interface cell `q` of the 3×3(×3) block around the cell `c`, the interface
//! is reconstructed as the plane `m_q·ξ = α_q` of the cell's mixed Youngs–centred normal
//! `m_q` ([`mixed`]) and its liquid fraction (the exact plane constant of Scardovelli &
//! Zaleski 2000, [`plane_alpha`]). The centroid `x_q` of the fragment (the polygon where
//! the plane cuts the cell; in 2-D a segment) is a point of the interface, weighted by
//! the fragment's area `A_q`. Two surfaces are fitted to the points by weighted least
//! squares:
//!
//! * Popinet's (2009, J. Comput. Phys. 228:5838, § 3.3) paraboloid, the graph over the
//!   plane normal to `c`'s normal `n` (pointing into the gas), tangents `t₁`, `t₂` and
//!   `(x', y', z') = (t₁·x, t₂·x, n·x)`: 2-D `z' = a₀ + a₁x' + a₂x'²`,
//!   `κ = −2a₂ / (1 + a₁²)^{3/2}`; 3-D `z' = a₀ + a₁x' + a₂y' + a₃x'² + a₄y'² + a₅x'y'`,
//!   `κ = −2[a₃(1 + a₂²) + a₄(1 + a₁²) − a₁a₂a₅] / (1 + a₁² + a₂²)^{3/2}`;
//! * a circle or sphere `|x − x₀|² = R²` (Kåsa's linear fit), `κ = (d − 1)/R`.
//!
//! The curvature is that of the fit with the smaller residual variance per degree of
//! freedom (each needs more fragments than unknowns). Why both: on an under-resolved
//! sphere the fragments of the block span more than a hemisphere, which no graph over
//! one plane fits (the paraboloid alone gave 0.93 and 0.51 r.m.s. relative error at
//! R/h = 1 and 1.5, worse than CSF's 0.36 and 0.35), while the sphere fails on a thread
//! (0.84 at R/h = 1.5, CSF 0.32), whose curvature the paraboloid gets (0.24). Picking by
//! residual gives 0.32, 0.092 and 0.047 on spheres of R/h = 1, 1.5 and 2 (CSF 0.36,
//! 0.35, 0.24) and 0.61, 0.24 and 0.17 on threads of R/h = 1, 1.5 and 2 (CSF 0.70,
//! 0.32, 0.26); `tests/surface_tension.rs` holds it to that. Where some neighbour has
//! heights, their mean is kept instead: in the corner cells of a sphere at R/h = 8 the
//! fits' largest error is 0.2, the neighbour mean's 0.02.

use sluice_mesh::{Axis, CellField};

use crate::interface::geometric::normal::{Block, mixed};
use crate::interface::geometric::plane::plane_alpha;

use super::height::{gamma_at, is_interface};

/// The centroid (in the unit cube, `ξ ∈ [0, 1]³`) and the area (in units of the cube's
/// face) of the polygon where the plane `m·ξ = α` cuts the unit cube; `None` where it
/// misses the cube or touches it in a point or an edge only.
pub(crate) fn fragment(m: [f64; 3], alpha: f64) -> Option<([f64; 3], f64)> {
    let f = |p: [f64; 3]| m[0] * p[0] + m[1] * p[1] + m[2] * p[2] - alpha;
    let mut pts: Vec<[f64; 3]> = Vec::with_capacity(6);
    for a in 0..3 {
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        for (sb, sc) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let mut p = [0.0; 3];
            p[b] = sb;
            p[c] = sc;
            let mut q = p;
            q[a] = 1.0;
            let (fp, fq) = (f(p), f(q));
            if (fp <= 0.0 && fq >= 0.0 || fp >= 0.0 && fq <= 0.0) && fp != fq {
                let t = fp / (fp - fq);
                let mut x = p;
                x[a] = t;
                if !pts
                    .iter()
                    .any(|y| (0..3).all(|i| (y[i] - x[i]).abs() < 1e-12))
                {
                    pts.push(x);
                }
            }
        }
    }
    if pts.len() < 3 {
        return None;
    }
    // Order the points around their mean in the plane, then sum a triangle fan.
    let norm = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
    let n = m.map(|v| v / norm);
    let (u, v) = tangents(n);
    let mean = (0..3).map(|i| pts.iter().map(|p| p[i]).sum::<f64>() / pts.len() as f64);
    let mean: Vec<f64> = mean.collect();
    let angle = |p: &[f64; 3]| {
        let d = [p[0] - mean[0], p[1] - mean[1], p[2] - mean[2]];
        dot(d, v).atan2(dot(d, u))
    };
    pts.sort_by(|p, q| angle(p).total_cmp(&angle(q)));
    let (mut area, mut c) = (0.0, [0.0; 3]);
    for t in 1..pts.len() - 1 {
        let (p0, p1, p2) = (pts[0], pts[t], pts[t + 1]);
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let a = 0.5 * norm3(cross(e1, e2));
        area += a;
        for i in 0..3 {
            c[i] += a * (p0[i] + p1[i] + p2[i]) / 3.0;
        }
    }
    (area > 1e-14).then(|| (c.map(|x| x / area), area))
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm3(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Two unit vectors orthogonal to the unit vector `n` and to each other.
fn tangents(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    // The axis least aligned with n.
    let k = (0..3)
        .min_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let u = cross(n, e);
    let u = u.map(|x| x / norm3(u));
    (u, cross(n, u))
}

/// The mixed normal (index space, pointing into the gas) of cell `c` of `g`, γ read
/// with indices clamped to the storage.
fn cell_normal(g: &CellField, active: [bool; 3], c: [isize; 3]) -> [f64; 3] {
    let block = Block::gather(active, |o| {
        gamma_at(g, [c[0] + o[0], c[1] + o[1], c[2] + o[2]])
    });
    mixed(&block)
}

/// The fitted curvature (m⁻¹) of interface cell `c` of `g` (ghosts filled; interface
/// cells by `tolerance`): of the paraboloid and the sphere fitted to the fragments, the
/// one with the smaller residual variance; `None` where neither is defined (too few
/// fragments, or an ill-conditioned system).
pub(crate) fn curvature(g: &CellField, c: [isize; 3], tolerance: f64) -> Option<f64> {
    let grid = g.grid();
    let active = Axis::ALL.map(|a| grid.is_active(a));
    let h = grid.spacing();
    let dims = active.iter().filter(|a| **a).count();
    if dims < 2 {
        return None;
    }
    // Lengths in units of the mean active spacing, for the conditioning of the fits.
    let scale = (0..3).filter(|&a| active[a]).map(|a| h[a]).sum::<f64>() / dims as f64;
    // The centre cell's normal in physical space (m_a/h_a), unit length.
    let m = cell_normal(g, active, c);
    let p = [0, 1, 2].map(|a| if active[a] { m[a] / h[a] } else { 0.0 });
    let l = norm3(p);
    if l.is_nan() || l <= 0.0 {
        return None;
    }
    let n = p.map(|x| x / l);
    let mut pts: Vec<([f64; 3], f64)> = Vec::with_capacity(27);
    let span = |a: usize| if active[a] { -1..=1 } else { 0..=0 };
    for oi in span(0) {
        for oj in span(1) {
            for ok in span(2) {
                let o = [oi, oj, ok];
                let q = [c[0] + oi, c[1] + oj, c[2] + ok];
                let gq = gamma_at(g, q);
                if !is_interface(gq, tolerance) {
                    continue;
                }
                let mq = cell_normal(g, active, q);
                let Some(alpha) = plane_alpha(mq, gq) else {
                    continue;
                };
                let Some((xi, area)) = fragment(mq, alpha) else {
                    continue;
                };
                let x = [0, 1, 2].map(|a| {
                    if active[a] {
                        (o[a] as f64 + xi[a] - 0.5) * h[a] / scale
                    } else {
                        0.0
                    }
                });
                pts.push((x, area));
            }
        }
    }
    let fits = [paraboloid_fit(&pts, n, active), sphere_fit(&pts, n, dims)];
    let best = fits
        .into_iter()
        .flatten()
        .min_by(|a, b| a.residual.total_cmp(&b.residual))?;
    let k = best.kappa / scale;
    k.is_finite().then_some(k)
}

/// A fit's curvature (in the fit's length units) and its residual variance per degree
/// of freedom, `Σ w r² / Σ w · N/(N − p)` for `N` points and `p` unknowns.
struct Fit {
    kappa: f64,
    residual: f64,
}

/// Weighted residual variance per degree of freedom (`None` without spare points).
fn residual_variance(
    pts: &[([f64; 3], f64)],
    unknowns: usize,
    r: impl Fn([f64; 3]) -> f64,
) -> Option<f64> {
    if pts.len() <= unknowns {
        return None;
    }
    let (mut sum, mut w) = (0.0, 0.0);
    for &(x, a) in pts {
        let e = r(x);
        sum += a * e * e;
        w += a;
    }
    let n = pts.len() as f64;
    (w > 0.0).then(|| sum / w * n / (n - unknowns as f64))
}

/// Popinet's paraboloid: the graph `z' = a₀ + a₁x' (+ a₂y') + a₃x'² (+ a₄y'² + a₅x'y')`
/// over the plane normal to `n`, by weighted least squares.
fn paraboloid_fit(pts: &[([f64; 3], f64)], n: [f64; 3], active: [bool; 3]) -> Option<Fit> {
    let dims = active.iter().filter(|a| **a).count();
    let (t1, t2) = if dims == 2 {
        // In the plane of the active axes: n rotated by 90°.
        let (a, b) = match active {
            [false, _, _] => (1, 2),
            [_, false, _] => (0, 2),
            _ => (0, 1),
        };
        let mut t = [0.0; 3];
        t[a] = n[b];
        t[b] = -n[a];
        (t, [0.0; 3])
    } else {
        tangents(n)
    };
    let unknowns = if dims == 2 { 3 } else { 6 };
    let terms = |x: [f64; 3]| -> ([f64; 6], f64) {
        let (xp, yp, zp) = (dot(x, t1), dot(x, t2), dot(x, n));
        let row = if dims == 2 {
            [1.0, xp, xp * xp, 0.0, 0.0, 0.0]
        } else {
            [1.0, xp, yp, xp * xp, yp * yp, xp * yp]
        };
        (row, zp)
    };
    let mut ata = [[0.0; 6]; 6];
    let mut atb = [0.0; 6];
    for &(x, w) in pts {
        let (row, z) = terms(x);
        for r in 0..unknowns {
            for s in 0..unknowns {
                ata[r][s] += w * row[r] * row[s];
            }
            atb[r] += w * row[r] * z;
        }
    }
    let a = solve(&mut ata, &mut atb, unknowns)?;
    let kappa = if dims == 2 {
        -2.0 * a[2] / (1.0 + a[1] * a[1]).powf(1.5)
    } else {
        -2.0 * (a[3] * (1.0 + a[2] * a[2]) + a[4] * (1.0 + a[1] * a[1]) - a[1] * a[2] * a[5])
            / (1.0 + a[1] * a[1] + a[2] * a[2]).powf(1.5)
    };
    let residual = residual_variance(pts, unknowns, |x| {
        let (row, z) = terms(x);
        z - (0..unknowns).map(|i| a[i] * row[i]).sum::<f64>()
    })?;
    Some(Fit { kappa, residual })
}

/// A circle (2-D) or sphere (3-D) `|x − x₀|² = R²` by weighted least squares, linear in
/// `x₀` and `R² − |x₀|²` (Kåsa's fit); `κ = ±(d − 1)/R`, positive when the centre lies
/// on the liquid side (against `n`).
fn sphere_fit(pts: &[([f64; 3], f64)], n: [f64; 3], dims: usize) -> Option<Fit> {
    let mut a = [[0.0; 6]; 6];
    let mut b = [0.0; 6];
    for &(x, w) in pts {
        let row = [2.0 * x[0], 2.0 * x[1], 2.0 * x[2], 1.0];
        let t = dot(x, x);
        for r in 0..4 {
            for s in 0..4 {
                a[r][s] += w * row[r] * row[s];
            }
            b[r] += w * row[r] * t;
        }
    }
    // A flat axis has all its coordinates 0: pin its centre coordinate to 0.
    for (r, row) in a.iter_mut().enumerate().take(3) {
        if row[r] == 0.0 {
            row[r] = 1.0;
        }
    }
    let x = solve(&mut a, &mut b, 4)?;
    let centre = [x[0], x[1], x[2]];
    let r2 = x[3] + dot(centre, centre);
    if r2.is_nan() || r2 <= 0.0 {
        return None;
    }
    let radius = r2.sqrt();
    let sign = if dot(n, centre) < 0.0 { 1.0 } else { -1.0 };
    let residual = residual_variance(pts, dims + 1, |p| {
        let d = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
        norm3(d) - radius
    })?;
    Some(Fit {
        kappa: sign * (dims as f64 - 1.0) / radius,
        residual,
    })
}

/// Solves the leading `n × n` system by Gaussian elimination with partial pivoting;
/// `None` when a pivot is below 1e-10 of the largest diagonal entry (the fragments do
/// not determine the fit).
fn solve(a: &mut [[f64; 6]; 6], b: &mut [f64; 6], n: usize) -> Option<[f64; 6]> {
    let big = (0..n).map(|i| a[i][i].abs()).fold(0.0, f64::max);
    if big.is_nan() || big <= 0.0 {
        return None;
    }
    for col in 0..n {
        let p = (col..n).max_by(|&r, &s| a[r][col].abs().total_cmp(&a[s][col].abs()))?;
        if a[p][col].abs() < 1e-10 * big {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let (top, rest) = a.split_at_mut(col + 1);
        let pivot = &top[col];
        for (k, row) in rest[..n - col - 1].iter_mut().enumerate() {
            let f = row[col] / pivot[col];
            for (x, &p) in row[col..n].iter_mut().zip(&pivot[col..n]) {
                *x -= f * p;
            }
            b[col + 1 + k] -= f * b[col];
        }
    }
    let mut x = [0.0; 6];
    for r in (0..n).rev() {
        let mut v = b[r];
        for s in r + 1..n {
            v -= a[r][s] * x[s];
        }
        x[r] = v / a[r][r];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane through the cube's centre normal to an axis cuts a unit square at the
    /// face-parallel mid-plane; a diagonal plane through three vertices' neighbours
    /// cuts a triangle with the centroid of its corners.
    #[test]
    fn fragments_of_simple_planes() {
        let (c, a) = fragment([0.0, 0.0, 1.0], 0.5).unwrap();
        assert!((a - 1.0).abs() < 1e-14 && c.iter().all(|x| (x - 0.5).abs() < 1e-14));
        // x + y + z = 0.5: the triangle (0.5,0,0), (0,0.5,0), (0,0,0.5).
        let (c, a) = fragment([1.0, 1.0, 1.0], 0.5).unwrap();
        assert!(c.iter().all(|x| (x - 0.5 / 3.0).abs() < 1e-14), "{c:?}");
        let want = 0.5 * (0.5f64 * 0.5 * 3.0f64.sqrt());
        assert!((a - want).abs() < 1e-14, "{a} against {want}");
        assert!(fragment([1.0, 0.0, 0.0], 1.5).is_none());
    }
}

//! The cell–plane volume relations of Scardovelli & Zaleski (2000), "Analytical
//! relations connecting linear interfaces and volume fractions in rectangular grids",
//! J. Comput. Phys. 164:228–237, doi 10.1006/jcph.2000.6567.
//!
//! A cell is mapped to the unit cube `ξ ∈ [0, 1]³` (each axis scaled by its spacing, so a
//! normal given in index space — differences of γ per cell — is the normal in `ξ`). The
//! liquid is the half-space `m·ξ ≤ α` (so `m` points from the liquid into the gas). With
//! the signs reflected away (`ξ_i → 1 − ξ_i` where `m_i < 0`, which shifts `α` by
//! `|m_i|`) and the components scaled so that `b₁ + b₂ + b₃ = 1`, `b₁ ≤ b₂ ≤ b₃`, the
//! volume is the inclusion–exclusion sum of SZ (2000), eq. (2.7),
//!
//! `V(a) = [a³ − Σᵢ (a − bᵢ)³₊ + Σ_{i<j} (a − bᵢ − bⱼ)³₊] / (6 b₁b₂b₃)`,
//!
//! evaluated for `a ≤ ½` (and `V(1 − a) = 1 − V(a)`, their eq. (2.8)) range by range as
//! in their eqs. (2.9)–(2.13). The factor `b₁` is divided out analytically in each
//! range (`a³ − (a − b₁)³ = b₁(3a² − 3ab₁ + b₁²)`, and the remaining cubes are of
//! lengths below `b₁`), so nothing divides by a small component: the formulas stay exact
//! to round-off for normals along an axis or in a coordinate plane. A normal with
//! `m_y = 0` is the 2-D relation of SZ (2000), section 2 (the line `m_x ξ + m_z ζ = α`
//! in the unit square): `V = a²/(2b₂b₃)` below `b₂` and `(a − b₂/2)/b₃` above — the
//! same code path, no separate 2-D formula.
//!
//! The inverse (the plane constant for a volume, SZ eqs. (2.14)–(2.18)) is closed-form
//! in the ranges where `V` is a cube, a quadratic or linear in `a`; in the two ranges
//! where it is a full cubic, the root is found by Newton's method on the exact cubic
//! within the range's bracket (monotone there, so it converges to round-off in a few
//! steps). Every root is then polished by one Newton step on the exact volume, so
//! `V(α(V)) = V` to round-off (the tests: 10⁻¹⁴ over all orientations).

/// Fraction of the unit cube `[0, 1]³` where `m·ξ ≤ α` (SZ 2000, eq. (2.7)), in
/// `[0, 1]`. `m` need not be normalised and may have any signs; a zero `m` gives 1 for
/// `α ≥ 0` and 0 otherwise. For a 2-D cell (unit square in the active axes) pass the
/// inactive component as 0.
pub fn plane_volume(m: [f64; 3], alpha: f64) -> f64 {
    let Some((b, s, shift)) = canonical(m) else {
        return if alpha >= 0.0 { 1.0 } else { 0.0 };
    };
    let a = (alpha + shift) / s;
    if a <= 0.0 {
        return 0.0;
    }
    if a >= 1.0 {
        return 1.0;
    }
    if a <= 0.5 {
        unit_volume(b, a).clamp(0.0, 1.0)
    } else {
        (1.0 - unit_volume(b, 1.0 - a)).clamp(0.0, 1.0)
    }
}

/// The plane constant `α` with `plane_volume(m, α) = volume` (SZ 2000, eqs.
/// (2.14)–(2.18)); `volume` is clamped to `[0, 1]`. `None` for a zero or non-finite
/// normal (no plane is defined).
pub fn plane_alpha(m: [f64; 3], volume: f64) -> Option<f64> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    let (b, s, shift) = canonical(m)?;
    let v = volume.clamp(0.0, 1.0);
    let (v0, flip) = if v <= 0.5 {
        (v, false)
    } else {
        (1.0 - v, true)
    };
    let a = unit_alpha(b, v0);
    let a = if flip { 1.0 - a } else { a };
    Some(a * s - shift)
}

/// Liquid fraction of the slab `lo ≤ ξ_axis ≤ lo + width` of the unit cube, relative
/// to the slab's volume: the slab is mapped onto the unit cube (`ξ_axis = lo + width·η`),
/// which scales `m_axis` by `width` and shifts `α` by `m_axis·lo`. This is the volume a
/// face flux carries in a split sweep (Weymouth & Yue 2010, eq. (9)).
pub fn slab_volume(m: [f64; 3], alpha: f64, axis: usize, lo: f64, width: f64) -> f64 {
    let mut ms = m;
    ms[axis] = m[axis] * width;
    plane_volume(ms, alpha - m[axis] * lo)
}

/// 2-D convenience: the fraction of the unit square where `m₀ξ + m₁ζ ≤ α`
/// (`plane_volume([m₀, 0, m₁], α)`).
pub fn line_area(m: [f64; 2], alpha: f64) -> f64 {
    plane_volume([m[0], 0.0, m[1]], alpha)
}

/// 2-D convenience: the inverse of [`line_area`].
pub fn line_alpha(m: [f64; 2], area: f64) -> Option<f64> {
    plane_alpha([m[0], 0.0, m[1]], area)
}

/// Sorted normalised magnitudes `b₁ ≤ b₂ ≤ b₃` (sum 1), the 1-norm `s` and the shift
/// `Σ_{m_i<0} |m_i|` that moves `α` to the reflected frame; `None` for a zero normal.
fn canonical(m: [f64; 3]) -> Option<([f64; 3], f64, f64)> {
    let mut b = m.map(f64::abs);
    let s = b[0] + b[1] + b[2];
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let shift: f64 = m.iter().filter(|x| **x < 0.0).map(|x| -x).sum();
    for x in &mut b {
        *x /= s;
    }
    b.sort_by(f64::total_cmp);
    // Force the exact sum 1 onto the largest (b₃ ≥ 1/3): the range formulas use it.
    b[2] = 1.0 - b[0] - b[1];
    Some((b, s, shift))
}

/// `V(a)` for `0 ≤ a ≤ ½`, sorted `b` summing to 1 (SZ 2000, eqs. (2.9)–(2.13)).
fn unit_volume(b: [f64; 3], a: f64) -> f64 {
    let [b1, b2, b3] = b;
    if a < b1 {
        // a³/(6b₁b₂b₃): a corner tetrahedron.
        (a / b1) * (a / b2) * a / (6.0 * b3)
    } else if a < b2 {
        (3.0 * a * a - 3.0 * a * b1 + b1 * b1) / (6.0 * b2 * b3)
    } else if a < (b1 + b2).min(b3) {
        let d = a - b2;
        (3.0 * a * a - 3.0 * a * b1 + b1 * b1 - d * d * (d / b1)) / (6.0 * b2 * b3)
    } else if b3 >= b1 + b2 {
        (a - 0.5 * (b1 + b2)) / b3
    } else {
        let (d2, d3) = (a - b2, a - b3);
        (3.0 * a * a - 3.0 * a * b1 + b1 * b1 - (d2 * d2 * (d2 / b1) + d3 * d3 * (d3 / b1)))
            / (6.0 * b2 * b3)
    }
}

/// `dV/da` (the cross-section area) for `0 ≤ a ≤ ½`, the derivative of [`unit_volume`]
/// range by range.
fn unit_area(b: [f64; 3], a: f64) -> f64 {
    let [b1, b2, b3] = b;
    if a < b1 {
        (a / b1) * (a / b2) / (2.0 * b3)
    } else if a < b2 {
        (2.0 * a - b1) / (2.0 * b2 * b3)
    } else if a < (b1 + b2).min(b3) {
        let d = a - b2;
        (2.0 * a - b1 - d * (d / b1)) / (2.0 * b2 * b3)
    } else if b3 >= b1 + b2 {
        1.0 / b3
    } else {
        let (d2, d3) = (a - b2, a - b3);
        (2.0 * a - b1 - d2 * (d2 / b1) - d3 * (d3 / b1)) / (2.0 * b2 * b3)
    }
}

/// The `a ∈ [0, ½]` with `V(a) = v`, `0 ≤ v ≤ ½` (SZ 2000, eqs. (2.14)–(2.18)).
fn unit_alpha(b: [f64; 3], v: f64) -> f64 {
    let [b1, b2, b3] = b;
    if v <= 0.0 {
        return 0.0;
    }
    let v1 = unit_volume(b, b1);
    let v2 = unit_volume(b, b2);
    let top = (b1 + b2).min(b3).min(0.5);
    let v3 = unit_volume(b, top);
    let (guess, lo, hi) = if v < v1 {
        ((6.0 * b1 * b2 * b3 * v).cbrt(), 0.0, b1)
    } else if v < v2 {
        let disc = (72.0 * b2 * b3 * v - 3.0 * b1 * b1).max(0.0);
        (0.5 * b1 + disc.sqrt() / 6.0, b1, b2)
    } else if v < v3 {
        (cubic_root(b, v, b2, top, v2, v3), b2, top)
    } else if b3 >= b1 + b2 {
        (b3 * v + 0.5 * (b1 + b2), top, 0.5)
    } else {
        (cubic_root(b, v, top, 0.5, v3, 0.5), top, 0.5)
    };
    polish(b, v, guess.clamp(lo, hi), lo, hi)
}

/// The root of the cubic `V(a) = v` on `[lo, hi]` (`V(lo) = vlo ≤ v < V(hi) = vhi`):
/// Newton's method safeguarded by bisection, to round-off.
fn cubic_root(b: [f64; 3], v: f64, lo: f64, hi: f64, vlo: f64, vhi: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut a = if vhi > vlo {
        lo + (hi - lo) * (v - vlo) / (vhi - vlo)
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..60 {
        let r = unit_volume(b, a) - v;
        if r == 0.0 {
            return a;
        }
        if r > 0.0 {
            hi = a;
        } else {
            lo = a;
        }
        let d = unit_area(b, a);
        let mut next = if d > 0.0 { a - r / d } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - a).abs() <= 2.0 * f64::EPSILON * a.abs().max(f64::MIN_POSITIVE) {
            return next;
        }
        a = next;
    }
    a
}

/// One or two Newton steps on the exact volume, kept only while they reduce the
/// residual and stay in `[lo, hi]`.
fn polish(b: [f64; 3], v: f64, mut a: f64, lo: f64, hi: f64) -> f64 {
    let mut r = unit_volume(b, a) - v;
    for _ in 0..2 {
        let d = unit_area(b, a);
        if r == 0.0 || d <= 0.0 {
            break;
        }
        let next = (a - r / d).clamp(lo, hi);
        let rn = unit_volume(b, next) - v;
        if rn.abs() < r.abs() {
            a = next;
            r = rn;
        } else {
            break;
        }
    }
    a
}

//! Bed measurements: the exact volume of a sphere inside an axis-aligned box, and the
//! solid volume fraction of a packing in a box.
//!
//! V(sphere ∩ box) = ∫ A(z) dz, where A(z) is the area of the disk of radius
//! ρ(z) = √(R² − (z − z_c)²) inside the box's rectangle. A(z) is exact: the disk–rectangle
//! area is ∫ [min(y₁, s(x)) − max(y₀, −s(x))]⁺ dx with s(x) = √(ρ² − x²), integrated piece
//! by piece with the antiderivative ½ (x s + ρ² asin(x/ρ)) between the points where s
//! meets y₀ or y₁. The z integral is split where ρ(z) equals the distance from the centre
//! to an edge line or corner of the rectangle (the only points where A is not smooth) and
//! each piece is integrated by 3 × 8-point Gauss–Legendre in the variable θ with
//! z = z_c + R sin θ (smooth at the poles), mapped by a smoothstep that removes the
//! |θ − θ_k|^{3/2} behaviour of A at the kinks: the relative error is
//! below 1e-9 (checked against the exact half, quarter and eighth spheres and spherical caps
//! in the tests). Spheres wholly inside the box count (4/3) π R³ without integration.

use crate::Vec3;
use std::f64::consts::PI;

/// Area of the disk of radius `rho` centred at the origin inside [x0, x1] × [y0, y1] (m²).
pub fn disk_rectangle_area(rho: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    if rho <= 0.0 || x1 <= x0 || y1 <= y0 {
        return 0.0;
    }
    let (a, b) = (x0.max(-rho), x1.min(rho));
    if b <= a {
        return 0.0;
    }
    let s = |x: f64| (rho * rho - x * x).max(0.0).sqrt();
    // ∫ s dx.
    let prim = |x: f64| {
        let x = x.clamp(-rho, rho);
        0.5 * (x * s(x) + rho * rho * (x / rho).clamp(-1.0, 1.0).asin())
    };
    let mut cuts = vec![a, b];
    for y in [y0, y1] {
        if y.abs() < rho {
            let x = (rho * rho - y * y).sqrt();
            for c in [-x, x] {
                if c > a && c < b {
                    cuts.push(c);
                }
            }
        }
    }
    cuts.sort_by(|p, q| p.total_cmp(q));
    let mut area = 0.0;
    for w in cuts.windows(2) {
        let (l, r) = (w[0], w[1]);
        if r <= l {
            continue;
        }
        let m = 0.5 * (l + r);
        let sm = s(m);
        // Upper bound min(y1, s) and lower bound max(y0, −s), fixed on the piece.
        let upper_is_s = sm < y1;
        let lower_is_s = -sm > y0;
        let hi = if upper_is_s { sm } else { y1 };
        let lo = if lower_is_s { -sm } else { y0 };
        if hi <= lo {
            continue;
        }
        let int_s = prim(r) - prim(l);
        let len = r - l;
        let top = if upper_is_s { int_s } else { y1 * len };
        let bottom = if lower_is_s { -int_s } else { y0 * len };
        area += top - bottom;
    }
    area.max(0.0)
}

#[allow(clippy::excessive_precision)] // tabulated to 19 digits
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362_0),
    (0.525_532_409_916_329_0, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Volume of the sphere (centre `c`, radius `r`) inside the box [lo, hi] (m³).
pub fn sphere_box_volume(c: &Vec3, r: f64, lo: &Vec3, hi: &Vec3) -> f64 {
    if (0..3).any(|k| c[k] + r <= lo[k] || c[k] - r >= hi[k]) {
        return 0.0;
    }
    if (0..3).all(|k| c[k] - r >= lo[k] && c[k] + r <= hi[k]) {
        return 4.0 / 3.0 * PI * r * r * r;
    }
    let (x0, x1, y0, y1) = (lo.x - c.x, hi.x - c.x, lo.y - c.y, hi.y - c.y);
    // In θ: z − z_c = r sin θ, dz = r cos θ dθ, ρ = r cos θ.
    let t_lo = ((lo.z - c.z) / r).clamp(-1.0, 1.0).asin();
    let t_hi = ((hi.z - c.z) / r).clamp(-1.0, 1.0).asin();
    // Kinks: ρ equal to |x0|, |x1|, |y0|, |y1| and the corner distances.
    let mut cuts = vec![t_lo, t_hi];
    let mut kink = |d: f64| {
        if d < r {
            let t = (d / r).acos();
            for t in [-t, t] {
                if t > t_lo && t < t_hi {
                    cuts.push(t);
                }
            }
        }
    };
    for x in [x0, x1] {
        kink(x.abs());
        for y in [y0, y1] {
            kink((x * x + y * y).sqrt());
        }
    }
    for y in [y0, y1] {
        kink(y.abs());
    }
    cuts.sort_by(|p, q| p.total_cmp(q));
    let mut v = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        // Across a kink A(θ) behaves as |θ − θ_k|^{3/2}; the smoothstep map
        // θ = a + (b − a)(3t² − 2t³) makes the integrand smooth at both ends.
        for p in 0..3 {
            let (ta, tb) = (p as f64 / 3.0, (p + 1) as f64 / 3.0);
            let (mid, half) = (0.5 * (ta + tb), 0.5 * (tb - ta));
            for &(x, wgt) in &GL8 {
                let s = mid + half * x;
                let t = a + (b - a) * s * s * (3.0 - 2.0 * s);
                let jac = (b - a) * 6.0 * s * (1.0 - s);
                let rho = r * t.cos();
                v += wgt * half * jac * disk_rectangle_area(rho, x0, x1, y0, y1) * rho;
            }
        }
    }
    v
}

/// Solid volume fraction of spheres (centres, radii) inside the box [lo, hi] (1).
pub fn solid_fraction_in_box(centres: &[Vec3], radii: &[f64], lo: &Vec3, hi: &Vec3) -> f64 {
    let vol: f64 = (hi - lo).iter().product();
    if !(vol.is_finite() && vol > 0.0) {
        return 0.0;
    }
    let solid: f64 = centres
        .iter()
        .zip(radii)
        .map(|(c, &r)| sphere_box_volume(c, r, lo, hi))
        .sum();
    solid / vol
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cap(r: f64, h: f64) -> f64 {
        PI * h * h * (3.0 * r - h) / 3.0
    }

    #[test]
    fn disk_rectangle_area_matches_exact_pieces() {
        let r: f64 = 0.7;
        let full = PI * r * r;
        let big = 10.0;
        assert!((disk_rectangle_area(r, -big, big, -big, big) - full).abs() < 1e-14);
        assert!((disk_rectangle_area(r, 0.0, big, -big, big) - 0.5 * full).abs() < 1e-14);
        assert!((disk_rectangle_area(r, 0.0, big, 0.0, big) - 0.25 * full).abs() < 1e-14);
        // Circular segment beyond x = a: r² acos(a/r) − a √(r² − a²).
        let a = 0.3;
        let seg = r * r * (a / r).acos() - a * (r * r - a * a).sqrt();
        assert!((disk_rectangle_area(r, a, big, -big, big) - seg).abs() < 1e-14);
        // A square inscribed in the disk is wholly covered.
        let s = r / 2f64.sqrt() * 0.999;
        assert!((disk_rectangle_area(r, -s, s, -s, s) - 4.0 * s * s).abs() < 1e-14);
        assert_eq!(disk_rectangle_area(r, 1.0, 2.0, -big, big), 0.0);
    }

    #[test]
    fn sphere_box_volume_matches_halves_quarters_eighths_and_caps() {
        let r = 1.25e-3;
        let full = 4.0 / 3.0 * PI * r * r * r;
        let c = Vec3::new(0.01, 0.02, 0.03);
        let big = Vec3::repeat(1.0);
        let check = |lo: Vec3, hi: Vec3, want: f64| {
            let v = sphere_box_volume(&c, r, &lo, &hi);
            assert!((v - want).abs() <= 1e-9 * full, "{v} vs {want}");
        };
        check(-big, big, full);
        check(Vec3::new(c.x, -1.0, -1.0), big, 0.5 * full);
        check(Vec3::new(c.x, c.y, -1.0), big, 0.25 * full);
        check(c, big, 0.125 * full);
        check(
            Vec3::new(-1.0, -1.0, c.z),
            Vec3::new(c.x, c.y, 1.0),
            0.125 * full,
        );
        for h in [0.1 * r, 0.5 * r, 1.3 * r] {
            check(Vec3::new(-1.0, -1.0, c.z + r - h), big, cap(r, h));
            check(Vec3::new(c.x + r - h, -1.0, -1.0), big, cap(r, h));
            check(Vec3::new(-1.0, c.y + r - h, -1.0), big, cap(r, h));
        }
        // A box cutting every face: the eight octant pieces of a box centred on the
        // sphere add up to the whole.
        let mut sum = 0.0;
        for k in 0..8 {
            let lo = Vec3::new(
                if k & 1 == 0 { c.x - 0.3 * r } else { -1.0 },
                if k & 2 == 0 { c.y - 0.6 * r } else { -1.0 },
                if k & 4 == 0 { c.z + 0.2 * r } else { -1.0 },
            );
            let hi = Vec3::new(
                if k & 1 == 0 { 1.0 } else { c.x - 0.3 * r },
                if k & 2 == 0 { 1.0 } else { c.y - 0.6 * r },
                if k & 4 == 0 { 1.0 } else { c.z + 0.2 * r },
            );
            sum += sphere_box_volume(&c, r, &lo, &hi);
        }
        assert!((sum - full).abs() < 1e-9 * full, "{sum} vs {full}");
        assert_eq!(sphere_box_volume(&c, r, &(c + big * 0.5), &(c + big)), 0.0);
    }

    #[test]
    fn simple_cubic_lattice_fraction_is_pi_over_six() {
        // Spheres of diameter 1 at integer points; any box of whole cells holds π/6.
        let mut c = Vec::new();
        for i in -2..8 {
            for j in -2..8 {
                for k in -2..8 {
                    c.push(Vec3::new(i as f64, j as f64, k as f64));
                }
            }
        }
        let r = vec![0.5; c.len()];
        let phi = solid_fraction_in_box(&c, &r, &Vec3::repeat(0.5), &Vec3::repeat(4.5));
        assert!((phi - PI / 6.0).abs() < 1e-9, "{phi}");
        // A box cut through sphere centres holds the same fraction.
        let phi = solid_fraction_in_box(&c, &r, &Vec3::zeros(), &Vec3::new(3.0, 4.0, 5.0));
        assert!((phi - PI / 6.0).abs() < 1e-9, "{phi}");
    }
}

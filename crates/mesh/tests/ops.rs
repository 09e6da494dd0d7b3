//! Operators: exact on polynomials they must reproduce, second order on smooth fields.

mod common;

use common::{box_grid, max_error, observed_order, rms_error, set_everywhere};
use sluice_mesh::{
    Bc, CellField, CellVectorField, Field, StaggeredVector, Vec3, XFace, YFace, ZFace,
    cell_to_face, divergence, face_gradient, face_to_cell, fill_ghosts, laplacian, laplacian_const,
};

/// Round-off bound for O(1) values after dividing differences by h ~ 0.1: the values
/// are ~10, differences lose ~1 digit, so 1e-12 leaves a margin of ~100 ulps.
const EXACT: f64 = 1e-12;

fn linear(three_d: bool) -> impl Fn(Vec3) -> f64 + Sync {
    let cy = if three_d { -3.0 } else { 0.0 };
    move |p: Vec3| 1.0 + 2.0 * p.x + cy * p.y + 0.5 * p.z
}

#[test]
fn gradient_of_linear_is_exact_on_every_face_including_boundary_faces() {
    for three_d in [false, true] {
        let grid = box_grid(7, three_d);
        let f = linear(three_d);
        let mut phi = CellField::from_fn(&grid, &f);
        let bc = sluice_mesh::Boundaries::walls(&grid);
        fill_ghosts(&mut phi, &bc, 0.0, |_, _, _| Bc::Extrapolate).unwrap();
        let mut g = StaggeredVector::zeros(&grid);
        face_gradient(&phi, &mut g).unwrap();
        assert!(max_error(&g.x, |_| 2.0) < EXACT);
        let gy = if three_d { -3.0 } else { 0.0 };
        assert!(
            max_error(&g.y, |_| gy) < EXACT,
            "flat axis gradient must be 0"
        );
        assert!(max_error(&g.z, |_| 0.5) < EXACT);
    }
}

#[test]
fn divergence_of_linear_velocity_is_exact() {
    for three_d in [false, true] {
        let grid = box_grid(6, three_d);
        let vy = if three_d { 0.7 } else { 0.0 };
        let u = StaggeredVector::from_fn(&grid, |p| {
            Vec3::new(
                1.0 + 3.0 * p.x - p.z,
                2.0 + vy * p.y + p.x,
                -0.5 * p.z + 4.0 * p.y,
            )
        });
        let mut d = CellField::zeros(&grid);
        divergence(&u, &mut d).unwrap();
        // 3 + (0.7 in 3-D; the flat y axis contributes nothing) − 0.5
        assert!(max_error(&d, |_| 2.5 + vy) < EXACT);
    }
}

#[test]
fn laplacian_of_quadratic_is_exact_with_constant_and_linear_coefficients() {
    for three_d in [false, true] {
        let grid = box_grid(6, three_d);
        let sy = if three_d { 1.0 } else { 0.0 };
        let phi_f = |p: Vec3| 3.0 + p.x * p.x + sy * 2.0 * p.y * p.y - p.z * p.z + p.x * p.z;
        let mut phi = CellField::zeros(&grid);
        set_everywhere(&mut phi, phi_f);
        let mut lap = CellField::zeros(&grid);
        laplacian_const(&phi, 1.5, &mut lap).unwrap();
        let exact = 1.5 * (2.0 + sy * 4.0 - 2.0);
        assert!(
            max_error(&lap, |_| exact) < 1e-10,
            "{}",
            max_error(&lap, |_| exact)
        );
        // β linear, φ quadratic: β_f (φ' at f) is quadratic, its difference is exact.
        let beta_f = |p: Vec3| 2.0 + 0.3 * p.x - 0.2 * p.z + sy * 0.1 * p.y;
        let beta = StaggeredVector::from_fn(&grid, |p| Vec3::repeat(beta_f(p)));
        laplacian(&phi, &beta, &mut lap).unwrap();
        let exact = |p: Vec3| {
            let (px, py, pz) = (2.0 * p.x + p.z, sy * 4.0 * p.y, -2.0 * p.z + p.x);
            beta_f(p) * (2.0 + sy * 4.0 - 2.0) + 0.3 * px + sy * 0.1 * py - 0.2 * pz
        };
        assert!(max_error(&lap, exact) < 1e-10, "{}", max_error(&lap, exact));
    }
}

#[test]
fn cell_face_interpolations_of_linear_are_exact() {
    for three_d in [false, true] {
        let grid = box_grid(5, three_d);
        let f = linear(three_d);
        let mut phi = CellField::from_fn(&grid, &f);
        fill_ghosts(
            &mut phi,
            &sluice_mesh::Boundaries::walls(&grid),
            0.0,
            |_, _, _| Bc::Extrapolate,
        )
        .unwrap();
        let mut faces = StaggeredVector::zeros(&grid);
        cell_to_face(&phi, &mut faces).unwrap();
        assert!(max_error(&faces.x, &f) < EXACT);
        assert!(max_error(&faces.z, &f) < EXACT);
        assert!(max_error(&faces.y, &f) < EXACT);
        let u = StaggeredVector::from_fn(&grid, |p| Vec3::new(f(p), 2.0 * f(p), -f(p)));
        let mut c = CellVectorField::zeros(&grid);
        face_to_cell(&u, &mut c).unwrap();
        assert!(max_error(&c.x, &f) < EXACT);
        assert!(max_error(&c.z, |p| -f(p)) < EXACT);
    }
}

/// φ = X(x) Y(y) Z(z) and β = 1 + ½ P(x) Q(y) R(z); in 2-D Y = Q = 1.
struct Smooth {
    three_d: bool,
}

impl Smooth {
    fn parts(&self, p: Vec3) -> [[f64; 3]; 3] {
        // [value, first, second derivative] of X, Y, Z
        let a = 2.0 * p.x + 0.3;
        let x = [a.sin(), 2.0 * a.cos(), -4.0 * a.sin()];
        let b = 1.7 * p.y + 0.2;
        let y = if self.three_d {
            [b.cos(), -1.7 * b.sin(), -2.89 * b.cos()]
        } else {
            [1.0, 0.0, 0.0]
        };
        let c = 1.5 * p.z;
        let z = [c.cos(), -1.5 * c.sin(), -2.25 * c.cos()];
        [x, y, z]
    }
    fn beta_parts(&self, p: Vec3) -> [[f64; 2]; 3] {
        let q = if self.three_d {
            [p.y.cos(), -p.y.sin()]
        } else {
            [1.0, 0.0]
        };
        [[p.x.sin(), p.x.cos()], q, [p.z.cos(), -p.z.sin()]]
    }
    fn phi(&self, p: Vec3) -> f64 {
        let [x, y, z] = self.parts(p);
        x[0] * y[0] * z[0]
    }
    fn grad(&self, p: Vec3) -> Vec3 {
        let [x, y, z] = self.parts(p);
        Vec3::new(x[1] * y[0] * z[0], x[0] * y[1] * z[0], x[0] * y[0] * z[1])
    }
    fn beta(&self, p: Vec3) -> f64 {
        let [a, b, c] = self.beta_parts(p);
        1.0 + 0.5 * a[0] * b[0] * c[0]
    }
    fn div_beta_grad(&self, p: Vec3) -> f64 {
        let [x, y, z] = self.parts(p);
        let [a, b, c] = self.beta_parts(p);
        let lap = x[2] * y[0] * z[0] + x[0] * y[2] * z[0] + x[0] * y[0] * z[2];
        let gb = 0.5 * Vec3::new(a[1] * b[0] * c[0], a[0] * b[1] * c[0], a[0] * b[0] * c[1]);
        self.beta(p) * lap + gb.dot(&self.grad(p))
    }
}

fn resolutions(three_d: bool) -> [usize; 3] {
    if three_d { [10, 20, 40] } else { [16, 32, 64] }
}

#[test]
fn variable_coefficient_laplacian_converges_at_second_order() {
    for three_d in [false, true] {
        let s = Smooth { three_d };
        let (mut hs, mut es) = (vec![], vec![]);
        for n in resolutions(three_d) {
            let grid = box_grid(n, three_d);
            let mut phi = CellField::zeros(&grid);
            set_everywhere(&mut phi, |p| s.phi(p));
            let beta = StaggeredVector::from_fn(&grid, |p| Vec3::repeat(s.beta(p)));
            let mut lap = CellField::zeros(&grid);
            laplacian(&phi, &beta, &mut lap).unwrap();
            hs.push(grid.h(sluice_mesh::Axis::X));
            es.push(rms_error(&lap, |p| s.div_beta_grad(p)));
        }
        let order = observed_order(&hs, &es);
        assert!(
            (order - 2.0).abs() < 0.1,
            "3-D {three_d}: order {order}, errors {es:?}"
        );
    }
}

#[test]
fn face_gradient_converges_at_second_order() {
    for three_d in [false, true] {
        let s = Smooth { three_d };
        let (mut hs, mut es) = (vec![], vec![]);
        for n in resolutions(three_d) {
            let grid = box_grid(n, three_d);
            let mut phi = CellField::zeros(&grid);
            set_everywhere(&mut phi, |p| s.phi(p));
            let mut g = StaggeredVector::zeros(&grid);
            face_gradient(&phi, &mut g).unwrap();
            let e = rms_error::<XFace>(&g.x, |p| s.grad(p).x)
                .max(rms_error::<ZFace>(&g.z, |p| s.grad(p).z))
                .max(if three_d {
                    rms_error::<YFace>(&g.y, |p| s.grad(p).y)
                } else {
                    0.0
                });
            hs.push(grid.h(sluice_mesh::Axis::X));
            es.push(e);
        }
        let order = observed_order(&hs, &es);
        assert!(
            (order - 2.0).abs() < 0.1,
            "3-D {three_d}: order {order}, errors {es:?}"
        );
    }
}

#[test]
fn operators_reject_fields_of_another_grid() {
    let a = box_grid(4, true);
    let b = box_grid(5, true);
    let phi: Field<sluice_mesh::Cell> = CellField::zeros(&a);
    let mut out = CellField::zeros(&b);
    assert!(laplacian_const(&phi, 1.0, &mut out).is_err());
}

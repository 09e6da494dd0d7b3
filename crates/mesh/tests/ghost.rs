//! Ghost values of every boundary kind match their definition, for centred and
//! normal-staggered fields, on every side, in 2-D and 3-D, and periodic axes.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sluice_mesh::{
    Axis, Bc, Boundaries, CellField, Field, Grid, Location, Patch, PatchKind, Side, TimeFunction,
    XFace, YFace, ZFace, fill_ghosts, liquid_fraction_bc, pressure_bc, velocity_bc,
};

/// Round-off of a few operations on O(1) values.
const TOL: f64 = 1e-13;

fn mixed_boundaries(grid: &Grid) -> Boundaries {
    let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
    d[Side::XMin as usize] = PatchKind::VelocityInlet {
        speed: TimeFunction::Pulse {
            t0: 0.0,
            t1: 1.0,
            on: 3.0,
            off: 1.0,
        },
        liquid_fraction: 0.25,
    };
    d[Side::XMax as usize] = PatchKind::PressureOutlet {
        pressure: 7.0,
        backflow_liquid_fraction: 0.0,
    };
    d[Side::ZMax as usize] = PatchKind::FreeSlipWall;
    let [a, b] = Side::ZMin.axis().others();
    let jet = Patch {
        name: "jet".into(),
        side: Side::ZMin,
        lo: [1, 0],
        hi: [3, grid.n(b)],
        kind: PatchKind::VelocityInlet {
            speed: TimeFunction::Constant(20.0),
            liquid_fraction: 1.0,
        },
    };
    assert_eq!(a, Axis::X);
    Boundaries::new(grid, d, vec![jet]).unwrap()
}

fn random_field<L: Location>(grid: &Grid, seed: u64) -> Field<L> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut f = Field::<L>::zeros(grid);
    f.data_mut()
        .iter_mut()
        .for_each(|v| *v = rng.random_range(-1.0..1.0));
    f
}

/// Checks every ghost (and boundary face) on lines with interior tangential indices.
fn check<L: Location>(
    before: &Field<L>,
    after: &Field<L>,
    b: &Boundaries,
    t: f64,
    rule: &dyn Fn(&PatchKind, Side, f64) -> Bc,
) -> usize {
    let mut checked = 0;
    let grid = before.grid().clone();
    for side in Side::ALL {
        let axis = side.axis();
        let a = axis.index();
        if !grid.is_active(axis) {
            continue;
        }
        let [ua, va] = axis.others();
        let normal = L::STAGGERED == Some(axis);
        let n = before.dims()[a] as isize;
        let h = grid.h(axis);
        for v in before.interior(va) {
            for u in before.interior(ua) {
                let at = |m: isize| {
                    // m-th sample from the boundary inwards (negative: ghosts)
                    let s = if side.is_max() { n - 1 - m } else { m };
                    let mut ijk = [0isize; 3];
                    ijk[a] = s;
                    ijk[ua.index()] = u;
                    ijk[va.index()] = v;
                    ijk
                };
                let get = |f: &Field<L>, m: isize| {
                    let [i, j, k] = at(m);
                    f.get(i, j, k)
                };
                // A boundary face of the staggered axis, filled by a later pass, takes
                // that side's condition along the whole edge: not this side's.
                let later_face = |w: Axis, x: isize| {
                    L::STAGGERED == Some(w)
                        && w.index() > a
                        && grid.is_active(w)
                        && (x == 0 || x == grid.n(w) as isize)
                };
                if later_face(ua, u) || later_face(va, v) {
                    continue;
                }
                let tu = [
                    u.min(grid.n(ua) as isize - 1) as usize,
                    v.min(grid.n(va) as isize - 1) as usize,
                ];
                if b.is_periodic(side) {
                    // ghost m ≡ interior sample one period away
                    let period = if normal { n - 1 } else { n };
                    for m in 1..=2 {
                        let want = get(after, period - m);
                        assert!((get(after, -m) - want).abs() < TOL, "{side:?} periodic");
                        checked += 1;
                    }
                    continue;
                }
                let bc = rule(b.kind_at(side, tu), side, t);
                if normal {
                    let boundary = get(after, 0);
                    match bc {
                        Bc::Dirichlet(val) => {
                            assert!((boundary - val).abs() < TOL, "{side:?} face")
                        }
                        Bc::Neumann(g) => assert!((boundary - get(after, 1) - g * h).abs() < TOL),
                        Bc::Extrapolate => assert_eq!(boundary, get(before, 0)),
                    }
                    for m in 1..=2isize {
                        let want = match bc {
                            Bc::Dirichlet(val) => 2.0 * val - get(after, m),
                            Bc::Neumann(g) => get(after, m) + 2.0 * m as f64 * h * g,
                            Bc::Extrapolate => boundary + m as f64 * (boundary - get(after, 1)),
                        };
                        assert!(
                            (get(after, -m) - want).abs() < TOL,
                            "{side:?} normal ghost {m} {bc:?}"
                        );
                        checked += 1;
                    }
                } else {
                    for m in 0..2isize {
                        // ghost at distance (m + ½) h outside, mirror at (m + ½) h inside;
                        // interior samples are read after the fill: an earlier pass may
                        // have set them as boundary faces of another axis.
                        let mirror = get(after, m);
                        let want = match bc {
                            Bc::Dirichlet(val) => 2.0 * val - mirror,
                            Bc::Neumann(g) => mirror + g * (2 * m + 1) as f64 * h,
                            Bc::Extrapolate => {
                                get(after, 0) + (m + 1) as f64 * (get(after, 0) - get(after, 1))
                            }
                        };
                        assert!(
                            (get(after, -1 - m) - want).abs() < TOL,
                            "{side:?} centred ghost {m} {bc:?}"
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    checked
}

fn check_all(grid: &Grid, b: &Boundaries, t: f64) {
    let cell = random_field::<sluice_mesh::Cell>(grid, 1);
    for (name, rule) in [
        (
            "pressure",
            &pressure_bc as &dyn Fn(&PatchKind, Side, f64) -> Bc,
        ),
        ("liquid fraction", &liquid_fraction_bc),
    ] {
        let mut f = cell.clone();
        fill_ghosts(&mut f, b, t, rule).unwrap();
        assert!(check(&cell, &f, b, t, rule) > 0, "{name}");
    }
    fn comp<L: Location>(grid: &Grid, b: &Boundaries, t: f64, axis: Axis) {
        let f0 = random_field::<L>(grid, 2 + axis.index() as u64);
        let mut f = f0.clone();
        let rule = velocity_bc(axis);
        fill_ghosts(&mut f, b, t, rule).unwrap();
        assert!(check(&f0, &f, b, t, &rule) > 0);
        let ex = |_: &PatchKind, _: Side, _: f64| Bc::Extrapolate;
        let mut f = f0.clone();
        fill_ghosts(&mut f, b, t, ex).unwrap();
        check(&f0, &f, b, t, &ex);
    }
    comp::<XFace>(grid, b, t, Axis::X);
    comp::<YFace>(grid, b, t, Axis::Y);
    comp::<ZFace>(grid, b, t, Axis::Z);
}

#[test]
fn every_kind_matches_its_definition_on_every_side_2d_and_3d() {
    for ny in [1, 4] {
        let grid = Grid::new([0.0, 0.0, 0.0], [5, ny, 6], [0.1, 0.2, 0.15]).unwrap();
        let b = mixed_boundaries(&grid);
        for t in [0.5, 2.0] {
            check_all(&grid, &b, t);
        }
    }
}

#[test]
fn inlet_normal_velocity_points_into_the_domain_at_time_t() {
    let grid = Grid::new([0.0; 3], [5, 1, 6], [0.1, 0.2, 0.15]).unwrap();
    let b = mixed_boundaries(&grid);
    let mut u = Field::<XFace>::zeros(&grid);
    fill_ghosts(&mut u, &b, 0.5, velocity_bc(Axis::X)).unwrap();
    assert_eq!(
        u.get(0, 0, 2),
        3.0,
        "pulse on: +3 m/s into the domain through XMin"
    );
    fill_ghosts(&mut u, &b, 1.5, velocity_bc(Axis::X)).unwrap();
    assert_eq!(u.get(0, 0, 2), 1.0, "pulse off");
    let mut w = Field::<ZFace>::zeros(&grid);
    fill_ghosts(&mut w, &b, 0.0, velocity_bc(Axis::Z)).unwrap();
    assert_eq!(w.get(1, 0, 0), 20.0, "jet patch");
    assert_eq!(w.get(0, 0, 0), 0.0, "wall beside the jet");
    assert_eq!(w.get(3, 0, 0), 0.0, "wall beside the jet");
    assert_eq!(w.get(2, 0, 6), 0.0, "free-slip top");
}

#[test]
fn periodic_axes_copy_from_the_opposite_side() {
    for ny in [1, 3] {
        let grid = Grid::new([0.0; 3], [4, ny, 5], [0.1, 0.2, 0.15]).unwrap();
        let mut d: [PatchKind; 6] = std::array::from_fn(|_| PatchKind::NoSlipWall);
        d[Side::XMin as usize] = PatchKind::Periodic;
        d[Side::XMax as usize] = PatchKind::Periodic;
        let b = Boundaries::new(&grid, d, vec![]).unwrap();
        check_all(&grid, &b, 0.0);
        // the duplicate face n equals face 0 after the fill
        let mut u = random_field::<XFace>(&grid, 9);
        fill_ghosts(&mut u, &b, 0.0, velocity_bc(Axis::X)).unwrap();
        assert_eq!(u.get(4, 0, 2), u.get(0, 0, 2));
    }
}

#[test]
fn corners_of_linear_fields_stay_linear() {
    // Neumann with the outward gradient of a linear field, on every side: every ghost,
    // edges and corners included, equals the linear function.
    let grid = Grid::new([0.1, 0.2, 0.3], [4, 3, 5], [0.1, 0.2, 0.15]).unwrap();
    let gradient = [1.5, -2.0, 0.5];
    let f = |p: sluice_mesh::Vec3| 1.0 + gradient[0] * p.x + gradient[1] * p.y + gradient[2] * p.z;
    let mut phi = CellField::from_fn(&grid, f);
    let b = Boundaries::walls(&grid);
    fill_ghosts(&mut phi, &b, 0.0, |_, side, _| {
        Bc::Neumann(side.outward_sign() * gradient[side.axis().index()])
    })
    .unwrap();
    let mut worst: f64 = 0.0;
    for k in phi.extended(Axis::Z) {
        for j in phi.extended(Axis::Y) {
            for i in phi.extended(Axis::X) {
                worst = worst.max((phi.get(i, j, k) - f(phi.position([i, j, k]))).abs());
            }
        }
    }
    assert!(worst < 1e-13, "{worst}");
}

#[test]
fn boundaries_of_another_grid_are_rejected() {
    let a = Grid::new([0.0; 3], [4, 1, 5], [0.1; 3]).unwrap();
    let b = Grid::new([0.0; 3], [5, 1, 5], [0.1; 3]).unwrap();
    let mut phi = CellField::zeros(&a);
    assert!(fill_ghosts(&mut phi, &Boundaries::walls(&b), 0.0, pressure_bc).is_err());
}

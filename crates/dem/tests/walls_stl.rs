//! Walls: the plane fast path against parry's half-space query, cylinders, STL meshes,
//! moving walls; the STL reader on good and bad files.

mod common;
use common::*;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{Ball, HalfSpace};
use sluice_dem::stl::{StlMesh, parse_stl, write_binary_stl};
use sluice_dem::*;

#[test]
fn plane_fast_path_agrees_with_parry_half_space() {
    let n = Vec3::new(0.3, -0.2, 0.9).normalize();
    let p0 = Vec3::new(0.1, 0.2, -0.05);
    let wall = Wall::plane(p0, n, 0).unwrap();
    let r = 1e-3;
    for k in 0..50 {
        let c = p0
            + Vec3::new(0.01 * (k as f64).sin(), 0.02 * (k as f64).cos(), 0.0)
            + n * (r * (0.2 + 0.03 * k as f64));
        let (gap, normal) = wall
            .gap(&c, r)
            .map_or((f64::INFINITY, Vec3::zeros()), |g| g);
        // parry: the HalfSpace must be the first shape of `contact` (its normal is then the
        // one reported); it points out of the solid, i.e. into our domain.
        let hs = HalfSpace::new(Vector::new(n.x, n.y, n.z));
        let contact = parry3d_f64::query::contact(
            &Pose::from_translation(Vector::new(p0.x, p0.y, p0.z)),
            &hs,
            &Pose::from_translation(Vector::new(c.x, c.y, c.z)),
            &Ball::new(r),
            0.0,
        )
        .unwrap();
        match contact {
            Some(ct) => {
                assert!(
                    (ct.dist - (gap - r)).abs() < 1e-12,
                    "k={k}: parry {} vs {}",
                    ct.dist,
                    gap - r
                );
                let pn = Vec3::new(ct.normal1.x, ct.normal1.y, ct.normal1.z);
                assert!((pn - normal).norm() < 1e-12);
            }
            None => assert!(gap >= r),
        }
    }
}

#[test]
fn cylinder_inside_gap_and_normal() {
    let wall = Wall::cylinder_inside(Vec3::zeros(), Vec3::z(), 0.05, 0).unwrap();
    let (g, n) = wall.gap(&Vec3::new(0.0, 0.049, 0.3), 0.01).unwrap();
    assert!((g - 0.001).abs() < 1e-15);
    assert!((n - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    assert!(wall.contains(&Vec3::new(0.03, 0.03, 1.0)));
    assert!(!wall.contains(&Vec3::new(0.04, 0.04, 1.0)));
}

fn cube(h: f64) -> StlMesh {
    let v = |x: f64, y: f64, z: f64| [x * h, y * h, z * h];
    let vertices = vec![
        v(0., 0., 0.),
        v(1., 0., 0.),
        v(1., 1., 0.),
        v(0., 1., 0.),
        v(0., 0., 1.),
        v(1., 0., 1.),
        v(1., 1., 1.),
        v(0., 1., 1.),
    ];
    let triangles = vec![
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [2, 3, 7],
        [2, 7, 6],
        [1, 2, 6],
        [1, 6, 5],
        [0, 4, 7],
        [0, 7, 3],
    ];
    StlMesh {
        vertices,
        triangles,
    }
}

#[test]
fn binary_and_ascii_stl_round_trip() {
    let mesh = cube(1.0);
    let bin = write_binary_stl(&mesh);
    assert_eq!(bin.len(), 84 + 50 * 12);
    let back = parse_stl(&bin, "cube.stl").unwrap();
    assert_eq!(back.triangles.len(), 12);
    assert_eq!(back.vertices.len(), 8, "shared vertices merged");
    let mut ascii = String::from("solid cube\n");
    for t in &mesh.triangles {
        ascii.push_str("  facet normal 0 0 0\n    outer loop\n");
        for &i in t {
            let p = mesh.vertices[i as usize];
            ascii.push_str(&format!("      vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        ascii.push_str("    endloop\n  endfacet\n");
    }
    ascii.push_str("endsolid cube\n");
    let a = parse_stl(ascii.as_bytes(), "cube_ascii.stl").unwrap();
    assert_eq!(a.vertices.len(), 8);
    assert_eq!(a.triangles, back.triangles);
}

#[test]
fn bad_stl_files_are_errors() {
    let bin = write_binary_stl(&cube(1.0));
    for (bytes, what) in [
        (bin[..bin.len() - 7].to_vec(), "truncated binary"),
        (b"solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n endloop\n endfacet\nendsolid\n".to_vec(), "2-vertex loop"),
        (b"solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 zz\n".to_vec(), "bad number"),
        (b"solid x\nendsolid x\n".to_vec(), "empty"),
        (b"hello".to_vec(), "garbage"),
        (vec![0u8; 84], "zero triangles"),
    ] {
        assert!(matches!(parse_stl(&bytes, what), Err(DemError::Stl { .. })), "{what}");
    }
    assert!(matches!(
        sluice_dem::stl::read_stl("/nonexistent/x.stl"),
        Err(DemError::Io { .. })
    ));
}

#[test]
fn sphere_rests_on_an_stl_floor_like_on_a_plane() {
    // A bead dropped on the top face of an STL cube and on a plane at the same height
    // must follow the same trajectory (the mesh query finds the same gap and normal).
    let run = |mesh: bool| {
        let glass = Material::glass();
        let law = ContactLaw::hertz_mindlin();
        let table = MaterialTable::new(
            vec![Material {
                youngs_modulus: 1e7,
                restitution: 0.3,
                ..glass
            }],
            law.damping,
        )
        .unwrap();
        let mut w = World::new(table, law, WorldParams::default()).unwrap();
        if mesh {
            w.add_wall(Wall::mesh(&cube(0.1), 0).unwrap()).unwrap();
        } else {
            w.add_wall(Wall::plane(Vec3::new(0.0, 0.0, 0.1), Vec3::z(), 0).unwrap())
                .unwrap();
        }
        w.add_particle(ParticleSpec::at_rest(
            Vec3::new(0.03, 0.04, 0.1 + 2e-3),
            1e-3,
            0,
        ))
        .unwrap();
        let dt = w.step_limits().stable;
        w.set_time_step(dt, SubCycling::Refuse).unwrap();
        w.run(3000).unwrap();
        w.particles().positions()[0]
    };
    let (a, b) = (run(true), run(false));
    assert!((a - b).norm() < 1e-12, "mesh {a:?} vs plane {b:?}");
    assert!((a.z - 0.101).abs() < 1e-5, "on the floor: z = {}", a.z);
}

#[test]
fn a_moving_wall_pushes_a_bead() {
    let law = ContactLaw::hertz_mindlin();
    let table = MaterialTable::new(vec![mat(1e7, 0.3, 2500.0, 0.5, 0.3)], law.damping).unwrap();
    let mut w = World::new(
        table,
        law,
        WorldParams {
            gravity: Vec3::zeros(),
            ..Default::default()
        },
    )
    .unwrap();
    let piston = w
        .add_wall(
            Wall::plane(Vec3::zeros(), Vec3::x(), 0)
                .unwrap()
                .with_velocity(Vec3::new(0.1, 0.0, 0.0)),
        )
        .unwrap();
    w.add_particle(ParticleSpec::at_rest(Vec3::new(2e-3, 0.0, 0.0), 1e-3, 0))
        .unwrap();
    let dt = w.step_limits().stable;
    w.set_time_step(dt, SubCycling::Refuse).unwrap();
    w.run(20_000).unwrap();
    let v = w.particles().velocities()[0].x;
    assert!(v > 0.1, "bead pushed ahead of the piston: {v}");
    assert!((w.walls()[piston].displacement().x - 0.1 * w.time()).abs() < 1e-12);
}

//! Every example scene loads and builds its grid and boundaries; every bad scene fails
//! with the expected key path, line:column and expectation.

use std::path::PathBuf;

use sluice_io::{SceneError, load_scene, parse_scene};
use sluice_mesh::{PatchKind, Side};

fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn every_example_scene_is_valid_and_builds() {
    let mut n = 0;
    for entry in std::fs::read_dir(examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ron") {
            continue;
        }
        let scene = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        let grid = scene
            .grid()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        scene
            .boundaries(&grid)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        n += 1;
    }
    assert!(n >= 6, "expected the six example scenes, found {n}");
}

#[test]
fn paper_cases_have_the_paper_numbers() {
    let bubble = load_scene(examples_dir().join("single-bubble.ron")).unwrap();
    assert_eq!(bubble.particle_count_estimate(), 52_000);
    assert!(bubble.has_gas() && !bubble.has_liquid() && !bubble.has_interface());
    let grid = bubble.grid().unwrap();
    assert_eq!(grid.cells(), [60, 3, 120]);
    let b = bubble.boundaries(&grid).unwrap();
    let jet = &b.patches()[0];
    assert_eq!((jet.side, jet.lo, jet.hi), (Side::ZMin, [28, 0], [31, 3]));
    let PatchKind::VelocityInlet { speed, .. } = &jet.kind else {
        panic!("jet is not an inlet")
    };
    assert_eq!((speed.eval(0.1), speed.eval(0.2)), (20.0, 1.25));
    assert!((jet.area(&grid) - 0.015 * 0.015).abs() < 1e-12);

    let spout = load_scene(examples_dir().join("spout-fluid-bed.ron")).unwrap();
    assert_eq!(spout.particle_count_estimate(), 24_500);
    assert!(
        spout
            .resolve_path("beds/bed_E6e10.csv.gz")
            .ends_with("examples/beds/bed_E6e10.csv.gz")
    );

    let collision = load_scene(examples_dir().join("oblique-collision.ron")).unwrap();
    assert_eq!(collision.particle_count_estimate(), 2);
    assert!(collision.has_surface_tension());

    let dam = load_scene(examples_dir().join("dam-break-2d.ron")).unwrap();
    assert!(dam.is_2d() && !dam.has_particles() && dam.has_interface());

    let bed = load_scene(examples_dir().join("settling-bed.ron")).unwrap();
    assert!(!bed.has_fluid() && bed.has_particles());
}

/// `(key path, line, column, expected text)` of one problem.
type Expected = (&'static str, usize, usize, &'static str);

/// Each bad scene and its problems, in file order.
const BAD: &[(&str, &[Expected])] = &[
    (
        "01-typo-key.ron",
        &[(
            "fluids.surface_tensoin",
            7,
            9,
            "unknown key `surface_tensoin`; expected one of the valid keys here: liquid, gas, surface_tension",
        )],
    ),
    (
        "02-negative-density.ron",
        &[(
            "fluids.liquid.density",
            5,
            18,
            "-998.2 is not allowed; expected a positive density in kg/m³",
        )],
    ),
    (
        "03-zero-viscosity.ron",
        &[(
            "fluids.gas.viscosity",
            5,
            29,
            "expected a positive dynamic viscosity in Pa s",
        )],
    ),
    (
        "04-negative-surface-tension.ron",
        &[(
            "fluids.surface_tension",
            7,
            9,
            "-0.07 is not allowed; expected a surface tension in N/m of zero or more",
        )],
    ),
    (
        "05-float-cell-count.ron",
        &[("domain.cells", 5, 23, "expected a whole number")],
    ),
    (
        "06-zero-cells.ron",
        &[(
            "domain.cells[0]",
            3,
            45,
            "0 cells along x is not allowed; expected at least 1",
        )],
    ),
    (
        "07-end-time-zero.ron",
        &[("end_time", 4, 5, "expected a positive end time in s")],
    ),
    (
        "08-cfl-zero.ron",
        &[("numerics.cfl", 4, 16, "expected a Courant number in (0, 1]")],
    ),
    (
        "09-unknown-material.ron",
        &[(
            "particles[0].material",
            10,
            13,
            "unknown material 'steel'; expected one of: glass",
        )],
    ),
    (
        "10-restitution-above-one.ron",
        &[(
            "materials[0].restitution",
            10,
            13,
            "1.2 is not allowed; expected a coefficient of restitution in (0, 1]",
        )],
    ),
    (
        "11-poisson-ratio-half.ron",
        &[(
            "materials[0].poisson_ratio",
            8,
            13,
            "expected a Poisson ratio in (-1, 0.5)",
        )],
    ),
    (
        "12-patch-outside-domain.ron",
        &[(
            "boundaries.patches[0].x",
            8,
            39,
            "reaches outside the domain; expected a range within (0, 0.1) m",
        )],
    ),
    (
        "13-patches-overlap.ron",
        &[(
            "boundaries.patches[1]",
            9,
            13,
            "patch 'right' overlaps patch 'left' (patches[0]) on side ZMin; expected disjoint patches",
        )],
    ),
    (
        "14-patch-off-faces.ron",
        &[(
            "boundaries.patches[0].x",
            8,
            39,
            "0.045 m does not fall on a cell face (cell size 0.01 m; nearest faces 0.04 m and 0.05 m)",
        )],
    ),
    (
        "15-inlet-on-periodic.ron",
        &[(
            "boundaries.patches[0].side",
            10,
            29,
            "XMin is periodic, so patch 'inlet' (VelocityInlet) cannot lie on it",
        )],
    ),
    (
        "16-too-many-particles.ron",
        &[(
            "particles[0].amount",
            11,
            13,
            "holds at most 6.400e-4 m³ at a packing fraction of 0.64; expected fewer particles or a larger region",
        )],
    ),
    (
        "17-region-outside-domain.ron",
        &[(
            "liquid_regions[0]",
            9,
            9,
            "expected an initial region inside the domain",
        )],
    ),
    (
        "18-output-interval-negative.ron",
        &[(
            "output.interval",
            4,
            32,
            "-0.01 is not allowed; expected a positive output interval in s",
        )],
    ),
    (
        "19-missing-key.ron",
        &[("domain.size", 3, 33, "missing key `size`")],
    ),
    (
        "20-unknown-drag-law.ron",
        &[(
            "coupling.drag",
            4,
            22,
            "unknown choice `Stokes`; expected one of: DuPlessisMasliyah, SchillerNaumann, WenYu, GidaspowErgunWenYu, DiFelice, Beetstra, DuPlessisMasliyahWenYu",
        )],
    ),
    (
        "21-zero-diameter.ron",
        &[(
            "particles[0].diameter",
            12,
            13,
            "0 is not allowed; expected a positive diameter in m",
        )],
    ),
    (
        "22-several-errors.ron",
        &[
            (
                "fluids.liquid.viscosity",
                5,
                34,
                "expected a positive dynamic viscosity",
            ),
            ("fluids.gas.density", 6, 15, "expected a positive density"),
            (
                "numerics.cfl",
                8,
                16,
                "2 is not allowed; expected a Courant number in (0, 1]",
            ),
            ("end_time", 9, 5, "-1 s is not allowed"),
        ],
    ),
    (
        "23-inlet-without-fluid-fraction.ron",
        &[(
            "boundaries.z_min.liquid_fraction",
            6,
            52,
            "1 but the scene has no liquid; expected 0",
        )],
    ),
    (
        "24-contact-angle.ron",
        &[
            (
                "boundaries.contact_angle.x_min",
                11,
                25,
                "200°; expected 0 < θ < 180",
            ),
            (
                "boundaries.contact_angle.z_max",
                11,
                39,
                "60° on side ZMax, which is PressureOutlet; expected a wall",
            ),
            (
                "numerics.curvature",
                13,
                16,
                "Csf with a contact angle other than 90°",
            ),
        ],
    ),
    (
        "25-patch-contact-angle.ron",
        &[
            (
                "boundaries.patches",
                10,
                9,
                "a contact angle other than 90° but no surface tension",
            ),
            (
                "boundaries.patches[0].contact_angle",
                11,
                80,
                "60° on patch 'vent', which is PressureOutlet; expected a wall",
            ),
            (
                "boundaries.patches[1].contact_angle",
                12,
                75,
                "0°; expected 0 < θ < 180",
            ),
        ],
    ),
    (
        "26-gas-before-liquid.ron",
        &[
            (
                "liquid_regions[0]",
                10,
                9,
                "a Gas region before any liquid region carves nothing",
            ),
            (
                "liquid_regions[2].centre",
                12,
                20,
                "expected an initial region inside the domain",
            ),
        ],
    ),
    (
        "27-probe-names.ron",
        &[
            (
                "output.probes[1].name",
                9,
                14,
                "\"top, centre\" holds ',', which would split or break its columns in probes.csv",
            ),
            (
                "output.probes[2].name",
                10,
                14,
                "\"inlet\" is also the name of probes[0]; expected unique probe names",
            ),
        ],
    ),
    (
        "28-listed-particles.ron",
        &[
            (
                "particles[0].particles[0].velocity[1]",
                10,
                77,
                "NaN is not allowed; expected a finite velocity in m/s",
            ),
            (
                "particles[0].particles[2].position",
                12,
                14,
                "this particle overlaps particles[1] (centre distance 3.0000e-3 m < 4.0000e-3 m",
            ),
        ],
    ),
];

#[test]
fn bad_scenes_fail_with_key_line_and_expectation() {
    let dir = examples_dir().join("bad");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron"))
        .collect();
    on_disk.sort();
    let listed: Vec<String> = BAD.iter().map(|b| b.0.to_string()).collect();
    assert_eq!(
        on_disk, listed,
        "every examples/bad file must be listed here"
    );
    assert!(BAD.len() >= 15);
    for (file, expected) in BAD {
        let path = dir.join(file);
        let err = match load_scene(&path) {
            Ok(_) => panic!("{file} loaded but must fail"),
            Err(e) => e,
        };
        let SceneError::Invalid { problems, .. } = &err else {
            panic!("{file}: {err}")
        };
        assert_eq!(problems.len(), expected.len(), "{file}: {err}");
        for (p, &(key, line, col, text)) in problems.iter().zip(expected.iter()) {
            assert_eq!(p.path, key, "{file}: {err}");
            assert_eq!((p.line, p.column), (line, col), "{file}: {err}");
            assert!(
                p.message.contains(text),
                "{file}: '{}' does not contain '{text}'",
                p.message
            );
        }
        // Display: one problem per line, each `file:line:col: key: message`.
        let shown = err.to_string();
        assert_eq!(shown.lines().count(), expected.len(), "{shown}");
        for (l, &(key, line, col, _)) in shown.lines().zip(expected.iter()) {
            assert!(
                l.starts_with(&format!("{}:{line}:{col}: {key}: ", path.display())),
                "{l}"
            );
        }
    }
}

#[test]
fn small_scene_in_code_uses_defaults() {
    let scene = parse_scene(
        "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0)",
        "inline",
    )
    .unwrap();
    assert!(!scene.has_fluid() && !scene.has_particles());
    assert_eq!(scene.numerics.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(scene.coupling.min_void_fraction, 0.3);
    let b = scene.boundaries(&scene.grid().unwrap()).unwrap();
    assert_eq!(b.default_kind(Side::ZMax), &PatchKind::NoSlipWall);
}

#[test]
fn implicit_some_and_syntax_errors() {
    let ok = "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), coupling: (capillary: 0.5), end_time: 1.0)";
    assert_eq!(parse_scene(ok, "a").unwrap().coupling.capillary, Some(0.5));
    let err = parse_scene(
        "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0",
        "b",
    )
    .unwrap_err();
    assert!(err.to_string().starts_with("b:1:"), "{err}");
    let err = parse_scene(
        "(domain: (size: (1.0, 1.0), cells: (4, 4, 4)), end_time: 1.0)",
        "c",
    )
    .unwrap_err();
    assert!(err.to_string().contains("domain.size"), "{err}");
}

#[test]
fn gas_regions_carve_bubbles_out_of_the_liquid_in_order() {
    use sluice_io::scene::{LiquidRegion, is_liquid_at};
    let scene = load_scene(examples_dir().join("rising-bubble-2d.ron")).unwrap();
    let r = &scene.liquid_regions;
    assert_eq!(r.len(), 2);
    assert!(!r[0].is_gas() && r[1].is_gas());
    // Hysing's bubble: gas inside the circle of radius 0.25 about (0.5, 0.5), liquid
    // elsewhere in the column.
    let y = 0.00625;
    assert!(!is_liquid_at(r, [0.5, y, 0.5]));
    assert!(!is_liquid_at(r, [0.5 + 0.249, y, 0.5]));
    assert!(is_liquid_at(r, [0.5 + 0.251, y, 0.5]));
    assert!(is_liquid_at(r, [0.5, y, 1.5]));
    // Order matters: a drop placed after the bubble fills part of it again.
    let drop = LiquidRegion::Sphere {
        centre: [0.5, y, 0.5],
        radius: 0.1,
    };
    let mut later = r.clone();
    later.push(drop.clone());
    assert!(is_liquid_at(&later, [0.5, y, 0.5]));
    assert!(!is_liquid_at(&later, [0.5 + 0.2, y, 0.5]));
    let mut earlier = vec![drop];
    earlier.extend(r.iter().cloned());
    assert!(!is_liquid_at(&earlier, [0.5, y, 0.5]));
    // A shape nested twice in Gas is refused by name.
    let err = parse_scene(
        "(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)),
          fluids: (liquid: (density: 1000.0, viscosity: 1e-3), gas: (density: 1.0, viscosity: 1e-5)),
          liquid_regions: [Below(height: 1.0), Gas(Gas(Below(height: 0.5)))],
          end_time: 1.0)",
        "gas.ron",
    )
    .unwrap_err();
    assert_eq!(err.problems().len(), 1, "{err}");
    assert_eq!(err.problems()[0].path, "liquid_regions[1]");
    assert!(
        err.to_string()
            .contains("Gas(Gas(..)); expected one shape inside Gas")
    );
}

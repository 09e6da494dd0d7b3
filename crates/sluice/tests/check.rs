//! `sluice check`: every example scene is accepted, every bad scene rejected with the
//! messages that sluice-io's own test asserts (key path, line:column, expectation), and
//! the plan switches on only the physics a scene needs.

use std::path::PathBuf;
use std::process::Command;

fn examples() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn ron_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    v
}

#[test]
fn accepts_every_example_scene() {
    let files = ron_files(&examples());
    assert!(
        files.len() >= 6,
        "the paper's four cases and the demos: {files:?}"
    );
    for f in files {
        let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .arg("check")
            .arg(&f)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{}: {}",
            f.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            stdout.contains(": valid") && stdout.contains("solvers"),
            "{stdout}"
        );
    }
}

#[test]
fn rejects_every_bad_scene_with_the_scene_error() {
    let files = ron_files(&examples().join("bad"));
    assert!(files.len() >= 15);
    for f in files {
        let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .arg("check")
            .arg(&f)
            .output()
            .unwrap();
        // A scene error is a usage error: exit code 2, as `sluice --help` documents.
        assert_eq!(
            out.status.code(),
            Some(2),
            "{} must be rejected",
            f.display()
        );
        let expected = sluice::io::load_scene(&f).unwrap_err().to_string();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end(), expected, "{}", f.display());
        // Each line names the file, the line and column, the key and what was expected.
        for line in stderr.lines() {
            let rest = line
                .strip_prefix(&format!("{}:", f.display()))
                .unwrap_or_else(|| panic!("{line}"));
            let mut parts = rest.splitn(3, ':');
            let l: usize = parts
                .next()
                .unwrap()
                .parse()
                .unwrap_or_else(|_| panic!("{line}"));
            let c: usize = parts
                .next()
                .unwrap()
                .parse()
                .unwrap_or_else(|_| panic!("{line}"));
            assert!(l >= 1 && c >= 1, "{line}");
            assert!(line.contains("expected"), "{line}");
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .arg("check")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .arg("frobnicate")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unrecognized subcommand 'frobnicate'"));
}

fn plan(text: &str) -> sluice::Plan {
    let scene = sluice::io::parse_scene(text, "t.ron").unwrap();
    sluice::Plan::new(&scene, "t.ron").unwrap()
}

const GLASS: &str = "materials: [(name: \"glass\", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
     particles: [Insert(material: \"glass\", amount: Count(100), diameter: Fixed(0.002), region: Box(min: (0.0, 0.0, 0.0), max: (0.1, 0.1, 0.05)))],";

#[test]
fn models_no_more_than_the_scene_needs() {
    let dem_only = plan(&format!(
        "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)), {GLASS} end_time: 1.0)"
    ));
    assert_eq!(dem_only.solvers(), ["DEM"]);
    assert!(dem_only.coupling.is_none());
    assert_eq!(dem_only.fluid, sluice::FluidModel::None);
    assert_eq!(dem_only.dem.as_ref().unwrap().particles, 100);
    // Memory: the program and the particles only.
    assert!(
        (dem_only.memory_bytes - sluice::BYTES_BASE - 100.0 * sluice::BYTES_PER_PARTICLE).abs()
            < 1e-6
    );

    let gas_bed = plan(&format!(
        "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)), fluids: (gas: (density: 1.2, viscosity: 1.8e-5)), {GLASS} end_time: 1.0)"
    ));
    assert_eq!(
        gas_bed.solvers(),
        [
            "void fraction",
            "incompressible flow",
            "fluid-particle coupling",
            "DEM"
        ]
    );
    // Every cell field holds a ghost layer on each side: 12³ cells.
    let expected = sluice::BYTES_BASE
        + 12.0_f64.powi(3) * (sluice::BYTES_PER_CELL_FLOW + sluice::BYTES_PER_CELL_COUPLING)
        + 100.0 * sluice::BYTES_PER_PARTICLE;
    assert!((gas_bed.memory_bytes - expected).abs() < 1e-6);

    let no_tension = plan(
        "(domain: (size: (0.1, 0.01, 0.1), cells: (10, 1, 10)),
          fluids: (liquid: (density: 1000.0, viscosity: 1e-3), gas: (density: 1.0, viscosity: 1e-5)),
          end_time: 1.0)",
    );
    assert_eq!(
        no_tension.solvers(),
        ["interface transport", "incompressible flow"]
    );
    assert_eq!(no_tension.dimension, 2);
    assert!(no_tension.dem.is_none());
}

#[test]
fn a_missing_packed_bed_is_caught_at_check_time() {
    let dir = std::env::temp_dir().join(format!("sluice-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("bed.ron");
    std::fs::write(
        &scene,
        "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)),
          materials: [(name: \"glass\", youngs_modulus: 6e10, poisson_ratio: 0.23, density: 2526.0, restitution: 0.97, sliding_friction: 0.09)],
          particles: [Packed(material: \"glass\", file: \"nowhere.csv.gz\")],
          end_time: 1.0)",
    )
    .unwrap();
    let err = sluice::check(&scene).unwrap_err().to_string();
    assert!(
        err.starts_with("particles[0].file: ") && err.contains("nowhere.csv.gz"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The free terminal speed of 2 mm glass in air gives Re ≈ 1,490: past Beetstra et al.
/// (2007)'s fitted range of 1,000, inside Di Felice (1994)'s 1e4; Du Plessis & Masliyah
/// state no bound.
#[test]
fn warns_when_the_drag_law_is_outside_its_reynolds_range() {
    let with = |law: &str| {
        plan(&format!(
            "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)), fluids: (gas: (density: 1.2, viscosity: 1.8e-5)), {GLASS} coupling: (drag: {law}), end_time: 1.0)"
        ))
        .coupling
        .unwrap()
        .warnings
    };
    let beetstra = with("Beetstra");
    assert_eq!(beetstra.len(), 1, "{beetstra:?}");
    assert!(
        beetstra[0].starts_with("coupling.drag: Beetstra"),
        "{}",
        beetstra[0]
    );
    let re: f64 = beetstra[0]
        .split("reach Re = ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    // Past Re = 1,000 Schiller–Naumann's C_d is Newton's 0.44, so the terminal speed is
    // u_t = √(4 g d (ρ_p − ρ)/(3 · 0.44 ρ)) and Re = ρ u_t d/μ; the message rounds to 1.
    let u_t = (4.0f64 * 9.81 * 0.002 * (2526.0 - 1.2) / (3.0 * 0.44 * 1.2)).sqrt();
    let expected = 1.2 * u_t * 0.002 / 1.8e-5;
    assert!(
        (re - expected).abs() <= 1.0,
        "Re = {re}, expected {expected}"
    );
    assert!(with("DiFelice").is_empty());
    assert!(with("DuPlessisMasliyah").is_empty());
}

/// A coupling key on a scene without both a fluid and particles would be read and
/// ignored: the plan refuses it, naming the section.
#[test]
fn refuses_coupling_keys_without_a_fluid_and_particles() {
    let scene = sluice::io::parse_scene(
        &format!(
            "(domain: (size: (0.1, 0.1, 0.1), cells: (10, 10, 10)), {GLASS} coupling: (wet_collisions: true), end_time: 1.0)"
        ),
        "t.ron",
    )
    .unwrap();
    let err = sluice::Plan::new(&scene, "t.ron").unwrap_err().to_string();
    assert!(
        err.contains("coupling") && err.contains("particles but no fluid"),
        "{err}"
    );
}

/// The void-fraction kernels that `cargo xtask validate --case coupling/stability` finds
/// more than 10 % off a lone bead's terminal speed (centroid past half a cell, exact
/// overlap from a cell on, a narrow smoothing kernel) are warned of, naming the key, the
/// bead-to-cell ratio and the remedy; a kernel of 3 diameters, and cells five bead sizes
/// wide, are not.
#[test]
fn warns_of_void_fraction_kernels_the_stability_chart_finds_inaccurate() {
    let warnings = |cells: usize, kernel: &str| -> Vec<String> {
        plan(&format!(
            "(domain: (size: (0.1, 0.1, 0.1), cells: ({cells}, {cells}, {cells})), fluids: (liquid: (density: 998.2, viscosity: 1.002e-3)), {GLASS} coupling: (void_fraction: {kernel}), end_time: 1.0)"
        ))
        .coupling
        .unwrap()
        .warnings
        .into_iter()
        .filter(|w| w.starts_with("coupling.void_fraction"))
        .collect()
    };
    // 2 mm beads in cells of 10 mm (d/Δx = 0.2): every kernel settles within 10 %.
    for kernel in ["Centroid", "ExactOverlap", "Smoothed(bandwidth: 0.001)"] {
        assert!(warnings(10, kernel).is_empty(), "{kernel}");
    }
    // Cells of 2.5 mm (d/Δx = 0.8): the centroid puts the whole bead in one cell, whose
    // ε is then 1 − (π/6)(d/Δx)³; the message rounds to 6 decimals.
    let centroid = warnings(40, "Centroid");
    assert_eq!(centroid.len(), 1, "{centroid:?}");
    let eps: f64 = centroid[0]
        .split("ε = ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    let expected = 1.0 - std::f64::consts::PI / 6.0 * 0.8f64.powi(3);
    assert!(
        centroid[0].contains("d/Δx = 0.8") && (eps - expected).abs() <= 5e-7,
        "ε = {eps}, expected {expected}: {}",
        centroid[0]
    );
    assert!(warnings(40, "ExactOverlap").is_empty());
    // Cells of 2 mm (d/Δx = 1): exact overlap and a one-diameter-narrow kernel are
    // warned of, with the 3 d = 0.006 m kernel as the remedy; that kernel is not.
    for kernel in ["ExactOverlap", "Smoothed(bandwidth: 0.001)"] {
        let w = warnings(50, kernel);
        assert_eq!(w.len(), 1, "{kernel}: {w:?}");
        assert!(
            w[0].contains("Smoothed(bandwidth: 0.006)"),
            "{kernel}: {}",
            w[0]
        );
    }
    assert!(warnings(50, "Smoothed(bandwidth: 0.006)").is_empty());
}

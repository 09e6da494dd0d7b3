//! Faults on output: a write that fails as a full disk (`ENOSPC`), a refused permission
//! (`EACCES`) or a short write would — injected through `Simulation::set_output_hook`,
//! the first write of one kind of file once the run holds a checkpoint — stops the run
//! with an error that names the file, leaves every file written before whole and
//! readable (no temporary left, the `.pvd` lists only complete VTK files, the CSV series
//! hold only complete rows), and the checkpoint before it continues the run
//! (`Simulation::restart`) to the same diagnostics as a run that never failed, for
//! every kind of output (fields `.vti`, particles `.vtp`, `.pvd`, diagnostics and probe
//! CSV, checkpoint) on every kind of scene (particles alone, one fluid, two fluids,
//! particles in a fluid). The comparison is exact: a restart repeats the same operations
//! in the same order (`tests/restart.rs`). An output directory that cannot be created
//! stops the run before its first step with the directory named.

use sluice::io::Scene;
use sluice::io::output::{OutputHook, WriteHook, read_csv};
use sluice::{RunError, Simulation, flow_checkpoint_path};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn scene_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sluice-faults-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// How the injected write fails.
#[derive(Clone, Copy, Debug)]
enum Fault {
    /// `ENOSPC`.
    DiskFull,
    /// `EACCES`.
    Permission,
    /// Half the bytes of the write go through, then nothing.
    Short,
}

impl Fault {
    /// What the error message carries (the OS's text, or the short write's).
    fn text(self) -> &'static str {
        match self {
            Fault::DiskFull => "No space left on device",
            Fault::Permission => "Permission denied",
            Fault::Short => "short write",
        }
    }
}

/// Fails every write to a file whose name matches `kind` once the output directory
/// holds a checkpoint (for the checkpoint itself: once a first one exists), as a disk
/// that fills up stays full.
#[derive(Debug)]
struct FailAfterCheckpoint {
    checkpoint: PathBuf,
    kind: fn(&str) -> bool,
    fault: Fault,
    failed: AtomicBool,
}

impl OutputHook for FailAfterCheckpoint {
    fn admit(&self, path: &Path, len: usize) -> io::Result<usize> {
        let name = path.file_name().unwrap().to_string_lossy();
        if !(self.kind)(&name) || !self.checkpoint.is_file() {
            return Ok(len);
        }
        let first = !self.failed.swap(true, Ordering::Relaxed);
        match self.fault {
            Fault::DiskFull => Err(io::Error::from_raw_os_error(28)),
            Fault::Permission => Err(io::Error::from_raw_os_error(13)),
            Fault::Short if first => Ok(len / 2),
            Fault::Short => Ok(0),
        }
    }
}

/// A kind of output file, by name.
struct Kind {
    what: &'static str,
    matches: fn(&str) -> bool,
}

const FIELDS: Kind = Kind {
    what: "fields_",
    matches: |n| n.starts_with("fields_") && n.ends_with(".vti"),
};
const PARTICLES: Kind = Kind {
    what: "particles_",
    matches: |n| n.starts_with("particles_") && n.ends_with(".vtp"),
};
const FIELDS_PVD: Kind = Kind {
    what: "fields.pvd",
    matches: |n| n == "fields.pvd",
};
const PARTICLES_PVD: Kind = Kind {
    what: "particles.pvd",
    matches: |n| n == "particles.pvd",
};
const DIAGNOSTICS: Kind = Kind {
    what: "diagnostics.csv",
    matches: |n| n == "diagnostics.csv",
};
const PROBES: Kind = Kind {
    what: "probes.csv",
    matches: |n| n == "probes.csv",
};
const CHECKPOINT: Kind = Kind {
    what: "flow.ckpt",
    matches: |n| n == "flow.ckpt",
};

/// The scene of `kind` in `dir`: output every 0.01 s, checkpoints every 0.02 s, to
/// 0.05 s.
fn scene(dir: &Path, kind: &str) -> Scene {
    let output = r#"output: (directory: "out", interval: 0.01, checkpoint_interval: 0.02,
                     fields: [LiquidFraction, Velocity, Pressure],
                     probes: [(name: "mid", point: (0.01, 0.005, 0.01))])"#;
    let glass = r#"materials: [(name: "glass", youngs_modulus: 1e7, poisson_ratio: 0.23, density: 2500.0, restitution: 0.9, sliding_friction: 0.3)],
            particles: [Insert(material: "glass", amount: Count(12), diameter: Fixed(1.5e-3),
                               region: Box(min: (0.002, 0.001, 0.022), max: (0.018, 0.009, 0.036)), seed: 2)],"#;
    let body = match kind {
        "dem" => format!(
            r#"{glass}
            output: (directory: "out", interval: 0.01, checkpoint_interval: 0.02)"#
        ),
        "one-fluid" => format!(
            r#"fluids: (liquid: (density: 998.2, viscosity: 1e-3)),
            boundaries: (x_min: VelocityInlet(speed: Constant(0.05), liquid_fraction: 1.0), x_max: PressureOutlet(pressure: 0.0, backflow_liquid_fraction: 1.0)),
            {output}"#
        ),
        "two-fluid" => format!(
            r#"fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Box(min: (0.0, 0.0, 0.0), max: (0.008, 0.01, 0.03))],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            {output}"#
        ),
        _ => format!(
            r#"fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Below(height: 0.02)],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            numerics: (max_dt: 2.5e-4),
            {glass}
            {output}"#
        ),
    };
    let text = format!(
        r#"(domain: (size: (0.02, 0.01, 0.04), cells: (8, 4, 16)),
            {body},
            end_time: 0.05)"#
    );
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    sluice::io::load_scene(&path).unwrap()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every file in `out` is whole: no temporary file, every `.pvd` lists files that exist
/// and end their XML, every CSV parses into rows of the header's width.
fn assert_whole(out: &Path) {
    for entry in std::fs::read_dir(out).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp-"), "temporary file left: {name}");
        if name.ends_with(".pvd") {
            let pvd = read(&path);
            assert!(pvd.ends_with("</VTKFile>\n"), "{name}: {pvd}");
            for listed in pvd.split("file=\"").skip(1) {
                let file = &listed[..listed.find('"').unwrap()];
                let vtk = read(&out.join(file));
                assert!(
                    vtk.starts_with("<VTKFile") && vtk.trim_end().ends_with("</VTKFile>"),
                    "{file} listed in {name} is not a whole VTK file"
                );
            }
        }
        if name.ends_with(".csv") {
            let (header, rows) = read_csv(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                rows.iter().all(|r| r.len() == header.len()),
                "{name}: a row of another width than the header"
            );
        }
    }
}

/// The scene of `scene_kind` runs into `fault` at the first write of `kind` after its
/// first checkpoint; checks the error, the files, and the restart against `reference`
/// (the diagnostics of an unbroken run).
fn fails_and_restarts(scene_kind: &str, kind: &Kind, fault: Fault, reference: &str) {
    let label = format!("{scene_kind} {} {fault:?}", kind.what);
    let dir = scene_dir(&format!("{scene_kind}-{}", kind.what.replace('.', "-")));
    let out = dir.join("out");
    let mut sim = Simulation::new(scene(&dir, scene_kind), "scene.ron").unwrap();
    sim.set_output_hook(WriteHook::new(Arc::new(FailAfterCheckpoint {
        checkpoint: flow_checkpoint_path(&out),
        kind: kind.matches,
        fault,
        failed: AtomicBool::new(false),
    })));
    let err = sim.run(|_| {}).expect_err(&label);
    let msg = err.to_string();
    let before = match &err {
        RunError::OutputFailed {
            last_checkpoint, ..
        }
        | RunError::CheckpointFailed {
            last_checkpoint, ..
        } => *last_checkpoint,
        _ => None,
    };
    // The checkpoint of the output at 0.02 s: a DEM-only run's clock stops within half
    // a DEM step of the output time, and a step of these beads is below 1e-4 s.
    let near_002 = |t: Option<f64>| t.is_some_and(|t| (t - 0.02).abs() < 1e-4);
    assert!(
        near_002(before) && msg.contains(kind.what) && msg.contains(fault.text()),
        "{label}: {msg}"
    );
    assert!(
        !err.is_input(),
        "{label}: a failed write is the run's, not the scene's"
    );
    assert_whole(&out);
    // The checkpoint of t = 0.02 s continues the run to the end, as if it never failed.
    let mut resumed = Simulation::restart(scene(&dir, scene_kind), "scene.ron").unwrap();
    assert!(near_002(resumed.last_checkpoint()), "{label}");
    resumed.run(|_| {}).unwrap();
    assert_whole(&out);
    assert_eq!(read(&out.join("diagnostics.csv")), reference, "{label}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every kind of output `scene_kind` writes fails in turn (the faults taking turns).
fn every_output_of(scene_kind: &str, kinds: &[Kind]) {
    let dir = scene_dir(&format!("{scene_kind}-whole"));
    Simulation::new(scene(&dir, scene_kind), "scene.ron")
        .unwrap()
        .run(|_| {})
        .unwrap();
    let reference = read(&dir.join("out/diagnostics.csv"));
    assert_eq!(reference.lines().count(), 1 + 6, "header, t = 0 … 0.05 s");
    let faults = [Fault::DiskFull, Fault::Permission, Fault::Short];
    for (n, kind) in kinds.iter().enumerate() {
        fails_and_restarts(scene_kind, kind, faults[n % 3], &reference);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_dem_run_stops_at_a_failed_write_and_restarts_from_the_checkpoint_before() {
    every_output_of("dem", &[PARTICLES, PARTICLES_PVD, DIAGNOSTICS, CHECKPOINT]);
}

#[test]
fn a_one_fluid_run_stops_at_a_failed_write_and_restarts_from_the_checkpoint_before() {
    every_output_of(
        "one-fluid",
        &[FIELDS, FIELDS_PVD, DIAGNOSTICS, PROBES, CHECKPOINT],
    );
}

#[test]
fn a_two_fluid_run_stops_at_a_failed_write_and_restarts_from_the_checkpoint_before() {
    every_output_of(
        "two-fluid",
        &[FIELDS, FIELDS_PVD, DIAGNOSTICS, PROBES, CHECKPOINT],
    );
}

#[test]
fn a_coupled_run_stops_at_a_failed_write_and_restarts_from_the_checkpoint_before() {
    every_output_of(
        "coupled",
        &[
            FIELDS,
            PARTICLES,
            PARTICLES_PVD,
            DIAGNOSTICS,
            PROBES,
            CHECKPOINT,
        ],
    );
}

/// Whether this process can write into a directory whose mode forbids it (root can).
fn permissions_bind(dir: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    let locked = dir.join("locked");
    std::fs::create_dir_all(&locked).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o500)).unwrap();
    let probe = locked.join("probe");
    let binds = std::fs::write(&probe, b"x").is_err();
    let _ = std::fs::remove_file(&probe);
    binds
}

#[test]
fn an_output_directory_that_cannot_be_created_stops_the_run_naming_it() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scene_dir("no-dir");
    // A regular file where the output directory's parent should be: no user, root
    // included, can create the directory below it.
    std::fs::write(dir.join("blocked"), b"a file").unwrap();
    let mut s = scene(&dir, "two-fluid");
    s.output.directory = "blocked/out".into();
    let err = Simulation::new(s, "scene.ron")
        .err()
        .expect("not a directory");
    let msg = err.to_string();
    assert!(msg.contains("blocked/out") && !err.is_input(), "{msg}");

    if permissions_bind(&dir) {
        // A directory of mode r-x: the output directory below it cannot be made.
        let mut s = scene(&dir, "two-fluid");
        s.output.directory = "locked/out".into();
        let err = Simulation::new(s, "scene.ron").err().expect("read-only");
        let msg = err.to_string();
        assert!(
            msg.contains("locked/out") && msg.contains("Permission denied"),
            "{msg}"
        );
    } else {
        println!(
            "skipped the read-only directory: this process (root?) writes through mode 0500, so chmod cannot refuse it"
        );
    }
    let locked = dir.join("locked");
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o700)).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

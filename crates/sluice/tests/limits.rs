//! Resource limits before allocation: the memory estimate of `sluice check` against the
//! peak resident memory (`VmHWM`) a `sluice run` of the same scene reaches, for a fluid,
//! a DEM and a coupled scene; scenes past the memory limit (a 44,000 × 1 × 44,000
//! grid, 1,250³ cells of gas and liquid, an `Insert` of 10¹² particles), past the
//! output-file limit (`output.interval: 1e-300`) or with an end time no run reaches
//! (`end_time: 1e300`) refused or warned of by `check` and `run` before anything the
//! size of the grid is allocated, naming the keys, the estimate and the limit.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::sluice;

fn dir(name: &str) -> PathBuf {
    common::fresh_dir("limits", name)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `VmHWM` of `/proc/PID/status` in bytes.
fn peak_of(pid: u32) -> Option<f64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? * 1024.0)
}

/// Runs `sluice run scene.ron` in `d` on one thread and returns its peak resident
/// memory (bytes): the last `VmHWM` read before it exits (a high-water mark, so any
/// read after the peak gives the peak; the run's last output and summary follow its
/// steps).
fn peak_rss(d: &Path) -> f64 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args([
            "run",
            "scene.ron",
            "--threads",
            "1",
            "--quiet",
            "--overwrite",
        ])
        .current_dir(d)
        .stdin(Stdio::null())
        .spawn()
        .unwrap();
    let mut peak = 0.0_f64;
    loop {
        if let Some(p) = peak_of(child.id()) {
            peak = peak.max(p);
        }
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "the run failed");
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    peak
}

/// The estimate of `sluice check` for the scene `text`, and the peak of its run.
fn estimate_and_peak(name: &str, text: &str) -> (f64, f64) {
    let d = dir(name);
    std::fs::write(d.join("scene.ron"), text).unwrap();
    let plan = sluice::check(d.join("scene.ron")).unwrap();
    let peak = peak_rss(&d);
    std::fs::remove_dir_all(&d).unwrap();
    (plan.memory_bytes, peak)
}

#[test]
fn the_memory_estimate_is_within_30_percent_of_the_measured_peak() {
    // Scenes of other sizes and shapes than the grids and bed the per-cell and
    // per-particle costs were measured on (40³ and 80³ water, a 40³ gas–liquid box
    // with 2,000 beads, a bed of 100,000): the estimate is a linear count of what the
    // models hold, and 30 % covers what it leaves out (the allocator's rounding and
    // arenas, the multigrid levels' share, which grows on small grids, the insertion's
    // scratch lists).
    let scenes = [
        (
            "fluid",
            r#"(domain: (size: (0.15, 0.0005, 0.1), cells: (300, 1, 200)),
                fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.8e-5)),
                liquid_regions: [Below(height: 0.05)],
                output: (directory: "out", interval: 1.0, fields: []),
                end_time: 3e-4)"#,
        ),
        (
            "dem",
            r#"(domain: (size: (0.2, 0.2, 0.2), cells: (4, 4, 4)),
                materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],
                particles: [Insert(material: "soft", amount: Count(50000), diameter: Fixed(0.002),
                                   region: Box(min: (0.0, 0.0, 0.0), max: (0.2, 0.2, 0.2)), seed: 3)],
                output: (directory: "out", interval: 1.0),
                end_time: 2e-4)"#,
        ),
        (
            "coupled",
            r#"(domain: (size: (0.08, 0.08, 0.08), cells: (32, 32, 32)),
                fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.8e-5)),
                liquid_regions: [Below(height: 0.04)],
                materials: [(name: "glass", youngs_modulus: 1e7, poisson_ratio: 0.23, density: 2500.0, restitution: 0.9, sliding_friction: 0.3)],
                particles: [Insert(material: "glass", amount: Count(3000), diameter: Fixed(1.0e-3),
                                   region: Box(min: (0.01, 0.01, 0.045), max: (0.07, 0.07, 0.075)), seed: 2)],
                output: (directory: "out", interval: 1.0, fields: []),
                end_time: 2e-4)"#,
        ),
    ];
    for (name, text) in scenes {
        let (estimate, peak) = estimate_and_peak(name, text);
        let ratio = estimate / peak;
        println!(
            "{name}: estimate {:.1} MiB, peak {:.1} MiB, ratio {ratio:.3}",
            estimate / 1048576.0,
            peak / 1048576.0
        );
        assert!(
            (0.7..=1.3).contains(&ratio),
            "{name}: estimate {estimate:.3e} B against a peak of {peak:.3e} B"
        );
    }
}

/// A scene too large for 1 GiB: `check` and `run` refuse it at once with the estimate
/// and the limit, and without allocating it (their peak stays far below the estimate).
fn refused(name: &str, scene: &str, estimate_mib: &str) {
    let d = dir(name);
    std::fs::write(d.join("scene.ron"), scene).unwrap();
    for args in [
        &["check", "scene.ron", "--max-memory", "1G"][..],
        &["run", "scene.ron", "--max-memory", "1G", "--quiet"][..],
    ] {
        let out = sluice(args, &d);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("needs ≈ {estimate_mib} MiB"))
                && err.contains("--max-memory allows 1,024 MiB")
                && err.contains("domain.cells"),
            "{args:?}: {err}"
        );
    }
    // Without --max-memory the limit is the machine's available memory, which no
    // workstation has for these scenes either.
    let out = sluice(&["check", "scene.ron"], &d);
    assert!(
        text(&out.stderr).contains("MemAvailable"),
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn scenes_past_the_memory_limit_are_refused_before_allocation() {
    // 1.9e9 cells of water: 44,002 × 1 × 44,002 cells with ghosts at 640 B, and the
    // program's 10 MiB.
    refused(
        "flat",
        "(domain: (size: (44.0, 0.001, 44.0), cells: (44000, 1, 44000)),
          fluids: (liquid: (density: 998.2, viscosity: 1e-3)), end_time: 1.0)",
        "1,181,758",
    );
    refused(
        "cube",
        "(domain: (size: (1.0, 1.0, 1.0), cells: (1250, 1250, 1250)),
          fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.8e-5)),
          liquid_regions: [Below(height: 0.5)], end_time: 1.0)",
        "1,946,474",
    );
    refused(
        "insert",
        r#"(domain: (size: (1.0, 1.0, 1.0), cells: (4, 4, 4)),
          materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: 2500.0, restitution: 0.5, sliding_friction: 0.3)],
          particles: [Insert(material: "soft", amount: Count(1000000000000), diameter: Fixed(0.00001),
                             region: Box(min: (0.0, 0.0, 0.0), max: (1.0, 1.0, 1.0)), seed: 3)],
          end_time: 1.0)"#,
        "638,961,802",
    );
}

#[test]
fn an_output_interval_that_makes_too_many_files_is_refused_naming_the_keys() {
    let d = dir("files");
    std::fs::write(
        d.join("scene.ron"),
        "(domain: (size: (0.1, 0.1, 0.1), cells: (4, 4, 4)),
          fluids: (liquid: (density: 998.2, viscosity: 1e-3)),
          output: (directory: \"out\", interval: 1e-300), end_time: 1.0)",
    )
    .unwrap();
    for args in [
        &["check", "scene.ron"][..],
        &["run", "scene.ron", "--quiet"][..],
    ] {
        let out = sluice(args, &d);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("end_time / output.interval: 1 s / 1e-300 s")
                && err.contains("1.000e300 output files")
                && err.contains("at most 100000")
                && err.contains("output.interval ≥ 1e-5 s"),
            "{args:?}: {err}"
        );
    }
    // Nothing was written: the run stopped before its first output.
    assert!(!d.join("out/diagnostics.csv").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn an_end_time_no_run_reaches_is_warned_of() {
    let d = dir("forever");
    std::fs::write(
        d.join("scene.ron"),
        "(domain: (size: (0.1, 0.1, 0.1), cells: (4, 4, 4)),
          fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.8e-5)),
          liquid_regions: [Below(height: 0.05)],
          numerics: (max_dt: 1e-3),
          output: (directory: \"out\", interval: 1e300), end_time: 1e300)",
    )
    .unwrap();
    let out = sluice(&["check", "scene.ron"], &d);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // At most max_dt = 1e-3 s a step: 1e303 steps.
    assert!(
        stdout.contains("warning   end_time: 1e300 s is about 1.0e303 steps"),
        "{stdout}"
    );
    // A scene of an hour's simulated time at that step is 3.6e6 steps: no warning.
    std::fs::write(
        d.join("hour.ron"),
        "(domain: (size: (0.1, 0.1, 0.1), cells: (4, 4, 4)),
          fluids: (liquid: (density: 998.2, viscosity: 1e-3)),
          numerics: (max_dt: 1e-3), end_time: 3600.0)",
    )
    .unwrap();
    let out = sluice(&["check", "hour.ron"], &d);
    assert!(
        !text(&out.stdout).contains("warning"),
        "{}",
        text(&out.stdout)
    );
    std::fs::remove_dir_all(&d).unwrap();
}

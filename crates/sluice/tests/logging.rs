//! The `sluice` program's log: a warning the library emits through `tracing` — here a
//! pressure solve that needed all but one of the iterations the scene allows — is
//! printed on standard error at `-v` (and with `RUST_LOG=warn`), and not without them
//! or with `--quiet`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use sluice::io::output::read_csv;

fn dir(name: &str) -> PathBuf {
    common::fresh_dir("log", name)
}

/// `sluice run scene.ron --overwrite --threads 1 ARGS` in `cwd`, `RUST_LOG` as given.
fn sluice(args: &[&str], rust_log: Option<&str>, cwd: &Path) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sluice"));
    c.args([
        "run",
        "scene.ron",
        "--overwrite",
        "--threads",
        "1",
        "--progress",
        "off",
    ])
    .args(args)
    .current_dir(cwd)
    .stdin(Stdio::null())
    .env_remove("RUST_LOG");
    if let Some(l) = rust_log {
        c.env("RUST_LOG", l);
    }
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A 2-D water column under air, its pressure solved to 1e-10 with Jacobi and at most
/// `max_iterations` iterations, a diagnostics row after every step (the output
/// interval is the initial and the largest step) of the first 4 ms.
fn dam(d: &Path, max_iterations: usize) {
    let text = format!(
        r#"(domain: (size: (0.1, 0.005, 0.05), cells: (24, 1, 12)),
            fluids: (liquid: (density: 998.2, viscosity: 1.0e-3),
                     gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Box(min: (0.0, 0.0, 0.0), max: (0.025, 0.005, 0.04))],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            numerics: (initial_dt: 1e-4, max_dt: 1e-4, pressure: (preconditioner: Jacobi, tolerance: 1e-10,
                                                max_iterations: {max_iterations})),
            output: (directory: "out", interval: 1e-4, fields: [LiquidFraction]),
            end_time: 0.004)"#
    );
    std::fs::write(d.join("scene.ron"), text).unwrap();
}

#[test]
fn a_warning_is_printed_at_v_and_not_without() {
    let d = dir("pressure");
    // The most iterations a step of the scene needs (every step is a row).
    dam(&d, 10_000);
    sluice(&[], None, &d);
    let (header, rows) = read_csv(d.join("out/diagnostics.csv")).unwrap();
    let col = header
        .iter()
        .position(|h| h.starts_with("pressure_iterations"))
        .unwrap();
    let most = rows.iter().map(|r| r[col] as usize).max().unwrap();
    assert!(most > 4, "the solve takes iterations: {most}");
    // Allowed one more than it needs: the run converges as before, and that step's
    // solve used more than half of what it was allowed.
    dam(&d, most + 1);
    let warning = "the pressure solve needed";
    let quiet = sluice(&[], None, &d);
    let stderr = String::from_utf8_lossy(&quiet.stderr);
    assert!(!stderr.contains(warning), "without -v: {stderr}");
    let verbose = sluice(&["-v"], None, &d);
    let stderr = String::from_utf8_lossy(&verbose.stderr);
    assert!(
        stderr.contains(warning)
            && stderr.contains("WARN")
            && stderr.contains(&format!("{most} of the {}", most + 1)),
        "with -v: {stderr}"
    );
    let env = sluice(&[], Some("warn"), &d);
    assert!(String::from_utf8_lossy(&env.stderr).contains(warning));
    let silenced = sluice(&["--quiet"], Some("warn"), &d);
    assert!(!String::from_utf8_lossy(&silenced.stderr).contains(warning));
    std::fs::remove_dir_all(&d).unwrap();
}

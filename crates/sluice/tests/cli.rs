//! The `sluice` program as a user drives it: every option of `sluice run` parsed and
//! doing what it says, every exit code, progress in a pipe and as a bar, `sluice check`
//! and `sluice info`, the guards of the output directory and of restarts, a run stopped
//! by SIGTERM that continues bit for bit, and runs killed with SIGKILL at twenty moments
//! that leave whole files and continue bit for bit.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use sluice::io::output::read_csv;

use common::sluice;

fn dir(name: &str) -> PathBuf {
    common::fresh_dir("cli", name)
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Asserts the exit code, showing both streams when it differs.
fn exits(out: &Output, code: i32) {
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout:\n{}\nstderr:\n{}",
        text(&out.stdout),
        text(&out.stderr)
    );
}

/// Soft beads (E = 10⁷ Pa keeps the DEM step near 10⁻⁵ s, so a run takes well under a
/// second) dropped in a small closed box: a DEM-only scene.
fn beads(count: usize, end: f64, density: f64) -> String {
    format!(
        r#"(domain: (size: (0.02, 0.02, 0.04), cells: (4, 4, 8)),
           materials: [(name: "soft", youngs_modulus: 1e7, poisson_ratio: 0.3, density: {density:?}, restitution: 0.5, sliding_friction: 0.3)],
           particles: [Insert(material: "soft", amount: Count({count}), diameter: Fixed(0.003),
                              region: Box(min: (0.0, 0.0, 0.01), max: (0.02, 0.02, 0.04)), seed: 3)],
           output: (directory: "out", interval: 0.05, checkpoint_interval: 0.1),
           end_time: {end:?})"#
    )
}

/// Writes `scene` to `d/scene.ron`.
fn scene_in(d: &Path, scene: &str) -> PathBuf {
    let p = d.join("scene.ron");
    std::fs::write(&p, scene).unwrap();
    p
}

/// The last time of the diagnostics series of `out`.
fn last_time(out: &Path) -> f64 {
    let (_, rows) = read_csv(out.join("diagnostics.csv")).unwrap();
    rows.last().unwrap()[0]
}

#[test]
fn version_and_help_document_every_option_with_its_unit_and_the_exit_codes() {
    let d = dir("help");
    let out = sluice(&["--version"], &d);
    exits(&out, 0);
    assert_eq!(
        text(&out.stdout).trim(),
        format!("sluice {}", env!("CARGO_PKG_VERSION"))
    );
    let out = sluice(&["run", "--help"], &d);
    exits(&out, 0);
    let help = text(&out.stdout);
    for option in [
        "--out <DIR>",
        "--threads <N>",
        "--until <T>",
        "--restart [<CKPT>]",
        "--quiet",
        "--progress <MODE>",
        "--overwrite",
        "seconds",
        "Exit codes",
        "130",
        "143",
    ] {
        assert!(help.contains(option), "{option} missing from:\n{help}");
    }
    for sub in ["check", "info"] {
        let out = sluice(&[sub, "--help"], &d);
        exits(&out, 0);
        assert!(text(&out.stdout).contains("Exit codes"), "{sub}");
    }
}

#[test]
fn misuse_exits_2_with_one_line_naming_the_option() {
    let d = dir("misuse");
    for (args, names) in [
        (&["run", "--threads", "0"][..], "--threads"),
        (&["run", "--until", "-1"][..], "--until"),
        (&["run", "--until", "soon"][..], "--until"),
        (&["run", "--progress", "fancy"][..], "--progress"),
        (&["run", "--frobnicate"][..], "--frobnicate"),
        (&["check"][..], "SCENE.ron"),
        (&["info"][..], "CKPT"),
        (&["frobnicate"][..], "frobnicate"),
    ] {
        let out = sluice(args, &d);
        exits(&out, 2);
        let err = text(&out.stderr);
        assert!(
            err.lines().next().unwrap_or("").contains("error") && err.contains(names),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn a_run_exits_0_writes_into_out_and_quiet_prints_nothing() {
    let d = dir("out");
    scene_in(&d, &beads(20, 0.1, 2500.0));
    let out = sluice(&["run", "scene.ron", "--out", "elsewhere", "--quiet"], &d);
    exits(&out, 0);
    assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    assert!(d.join("elsewhere/particles.pvd").exists());
    assert!(d.join("elsewhere/checkpoint/flow.ckpt").exists());
    assert!(!d.join("out").exists(), "--out replaces output.directory");
    // The run ends at end_time to within half a DEM step (the DEM-only loop's rule).
    assert!((last_time(&d.join("elsewhere")) - 0.1).abs() < 1e-4);
}

#[test]
fn until_ends_the_run_at_its_time_and_threads_sets_the_pool() {
    let d = dir("until");
    scene_in(&d, &beads(20, 0.4, 2500.0));
    let out = sluice(
        &[
            "run",
            "scene.ron",
            "--until",
            "0.1",
            "--threads",
            "1",
            "--progress",
            "off",
        ],
        &d,
    );
    exits(&out, 0);
    let stdout = text(&out.stdout);
    assert!(stdout.contains("threads   1"), "{stdout}");
    // The DEM-only loop stops within half a DEM step (≈ 10⁻⁵ s) of the time asked for.
    assert!((last_time(&d.join("out")) - 0.1).abs() < 1e-4);
    assert!(
        stdout.contains("summary") && stdout.contains("DEM steps"),
        "{stdout}"
    );
    // With two threads the same scene gives the same bits: the DEM's parallel loops are
    // deterministic.
    let out = sluice(
        &[
            "run",
            "scene.ron",
            "--until",
            "0.1",
            "--threads",
            "2",
            "--out",
            "two",
            "-q",
        ],
        &d,
    );
    exits(&out, 0);
    assert_eq!(
        std::fs::read(d.join("out/diagnostics.csv")).unwrap(),
        std::fs::read(d.join("two/diagnostics.csv")).unwrap()
    );
}

#[test]
fn another_runs_files_are_refused_unless_overwrite() {
    let d = dir("overwrite");
    scene_in(&d, &beads(10, 0.1, 2500.0));
    exits(&sluice(&["run", "scene.ron", "-q"], &d), 0);
    let out = sluice(&["run", "scene.ron", "-q"], &d);
    exits(&out, 2);
    let err = text(&out.stderr);
    assert!(
        err.contains("--overwrite") && err.contains("diagnostics.csv"),
        "{err}"
    );
    // A leftover of a killed run's atomic write is removed at the start.
    let leftover = d.join("out/checkpoint/.flow.ckpt.tmp-99999-0");
    std::fs::write(&leftover, "torn").unwrap();
    exits(&sluice(&["run", "scene.ron", "-q", "--overwrite"], &d), 0);
    assert!(!leftover.exists());
    let out = sluice(&["run", "scene.ron", "--overwrite", "--restart"], &d);
    exits(&out, 2);
}

#[test]
fn restarts_are_guarded_with_one_line_saying_what_to_do() {
    let d = dir("guards");
    scene_in(&d, &beads(10, 0.2, 2500.0));
    let out = sluice(&["run", "scene.ron", "--restart"], &d);
    exits(&out, 2);
    let err = text(&out.stderr);
    assert!(
        err.contains("no checkpoint at") && err.contains("run without --restart"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    exits(&sluice(&["run", "scene.ron", "-q"], &d), 0);
    // Before the checkpoint's time.
    let out = sluice(&["run", "scene.ron", "--restart", "--until", "0.1"], &d);
    exits(&out, 2);
    let err = text(&out.stderr);
    assert!(
        err.contains("--until 0.1 s is before the checkpoint's time 0.2"),
        "{err}"
    );
    scene_in(&d, &beads(10, 0.1, 2500.0));
    let out = sluice(&["run", "scene.ron", "--restart"], &d);
    exits(&out, 2);
    assert!(text(&out.stderr).contains("end_time 0.1 s is before the checkpoint's time 0.2"));
    // Another density: a restart may not change the physics.
    scene_in(&d, &beads(10, 0.3, 2600.0));
    let out = sluice(&["run", "scene.ron", "--restart"], &d);
    exits(&out, 2);
    let err = text(&out.stderr);
    assert!(err.contains("materials[0].density changed"), "{err}");
    // A longer end time is a change a restart may make: it goes on to 0.3 s.
    scene_in(&d, &beads(10, 0.3, 2500.0));
    exits(&sluice(&["run", "scene.ron", "--restart", "-q"], &d), 0);
    assert!((last_time(&d.join("out")) - 0.3).abs() < 1e-4);
    // At its end time already: nothing to run, and it says so.
    let out = sluice(&["run", "scene.ron", "--restart"], &d);
    exits(&out, 0);
    assert!(text(&out.stdout).contains("nothing to run"));
    // An explicit checkpoint file, and one that is torn.
    let ckpt = d.join("out/checkpoint/flow.ckpt");
    let copy = d.join("copy.ckpt");
    std::fs::copy(&ckpt, &copy).unwrap();
    exits(
        &sluice(&["run", "scene.ron", "--restart", "copy.ckpt", "-q"], &d),
        0,
    );
    let bytes = std::fs::read(&copy).unwrap();
    std::fs::write(&copy, &bytes[..bytes.len() / 2]).unwrap();
    let out = sluice(&["run", "scene.ron", "--restart", "copy.ckpt"], &d);
    exits(&out, 2);
    assert!(text(&out.stderr).contains("copy.ckpt"));
}

#[test]
fn a_failed_run_exits_1_and_a_bad_scene_2() {
    let d = dir("fail");
    // Two CG iterations cannot reach 1e-14 on a collapsing column: the first step fails.
    scene_in(
        &d,
        r#"(domain: (size: (0.1, 0.01, 0.1), cells: (16, 1, 16)),
            fluids: (liquid: (density: 998.2, viscosity: 1e-3), gas: (density: 1.2, viscosity: 1.85e-5)),
            liquid_regions: [Box(min: (0.0, 0.0, 0.0), max: (0.03, 0.01, 0.06))],
            boundaries: (z_max: PressureOutlet(pressure: 0.0)),
            numerics: (pressure: (tolerance: 1e-14, max_iterations: 2)),
            output: (directory: "out", interval: 0.01),
            end_time: 0.05)"#,
    );
    let out = sluice(&["run", "scene.ron", "-q"], &d);
    exits(&out, 1);
    assert!(text(&out.stderr).contains("did not converge"));
    std::fs::write(
        d.join("bad.ron"),
        "(domain: (size: (0.1, 0.1, 0.1)), end_time: 1.0)",
    )
    .unwrap();
    let out = sluice(&["run", "bad.ron", "--out", "b"], &d);
    exits(&out, 2);
    assert!(text(&out.stderr).contains("cells"));
}

#[test]
fn check_refuses_what_run_refuses() {
    let d = dir("check");
    // A scene with neither a fluid nor particles parses, but there is nothing to run.
    std::fs::write(
        d.join("empty.ron"),
        "(domain: (size: (0.1, 0.01, 0.1), cells: (10, 1, 10)), end_time: 1.0)",
    )
    .unwrap();
    let out = sluice(&["check", "empty.ron"], &d);
    exits(&out, 2);
    assert!(text(&out.stderr).contains("nothing to simulate"));
    let out = sluice(&["run", "empty.ron"], &d);
    exits(&out, 2);
    scene_in(&d, &beads(10, 0.1, 2500.0));
    let out = sluice(&["check", "scene.ron"], &d);
    exits(&out, 0);
    assert!(text(&out.stdout).contains("scene.ron: valid"));
    assert!(!d.join("out").exists(), "check writes no output");
}

#[test]
fn info_tells_what_a_checkpoint_holds() {
    let d = dir("info");
    scene_in(&d, &beads(12, 0.1, 2500.0));
    exits(&sluice(&["run", "scene.ron", "-q"], &d), 0);
    let out = sluice(&["info", "out/checkpoint/flow.ckpt"], &d);
    exits(&out, 0);
    let s = text(&out.stdout);
    for part in [
        "a DEM run without a fluid",
        "particles  12,",
        "end_time 0.1 s",
        &format!("written by sluice {}", env!("CARGO_PKG_VERSION")),
    ] {
        assert!(s.contains(part), "{part} missing from:\n{s}");
    }
    let out = sluice(&["info", "nothing.ckpt"], &d);
    exits(&out, 2);
    assert!(text(&out.stderr).contains("nothing.ckpt"));
}

#[test]
fn progress_is_plain_lines_in_a_pipe_and_a_bar_with_the_eta_when_asked() {
    let d = dir("progress");
    scene_in(&d, &beads(20, 0.2, 2500.0));
    // In a pipe, `auto` is lines: one an output interval at least, no escape codes.
    let out = sluice(&["run", "scene.ron", "--out", "a"], &d);
    exits(&out, 0);
    let s = text(&out.stdout);
    let lines: Vec<&str> = s.lines().filter(|l| l.starts_with("t = ")).collect();
    assert!(
        lines.len() >= 4,
        "one line per interval of 0.05 s to 0.2 s:\n{s}"
    );
    assert!(
        lines
            .iter()
            .all(|l| l.contains("ETA") && l.contains("particles 20"))
    );
    assert!(!s.contains('\u{1b}'), "{s}");
    let out = sluice(&["run", "scene.ron", "--out", "b", "--progress", "bar"], &d);
    exits(&out, 0);
    let err = text(&out.stderr);
    assert!(err.contains("ETA") && err.contains("dt "), "{err}");
    assert!(!text(&out.stdout).contains("t = "));
    let out = sluice(&["run", "scene.ron", "--out", "c", "--progress", "off"], &d);
    exits(&out, 0);
    let s = text(&out.stdout);
    assert!(!s.contains("t = ") && s.contains("summary"), "{s}");
}

/// Every file under `root`, by its path relative to it, with its bytes.
fn files(root: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                v.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    v.sort();
    v
}

/// Asserts that two file sets (from [`files`]) hold the same files with the same bytes.
fn assert_same_files(a: &[(PathBuf, Vec<u8>)], b: &[(PathBuf, Vec<u8>)], context: &str) {
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>(),
        "{context}"
    );
    for ((name, x), (_, y)) in a.iter().zip(b) {
        assert!(
            x == y,
            "{context}: {} differs after the restart",
            name.display()
        );
    }
}

/// Sends `signal` (`-TERM`, `-INT`) to `child` once `ready` holds, and waits for it.
fn signal_when(child: Child, signal: &str, ready: impl Fn() -> bool) -> Output {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(60), "not ready");
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    child.wait_with_output().unwrap()
}

#[test]
fn sigterm_checkpoints_the_step_and_the_restart_ends_bit_for_bit_as_an_unbroken_run() {
    let scene = beads(60, 1.2, 2500.0);
    let whole = dir("sig-whole");
    scene_in(&whole, &scene);
    exits(&sluice(&["run", "scene.ron", "-q"], &whole), 0);

    let broken = dir("sig-broken");
    scene_in(&broken, &scene);
    let child = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .args(["run", "scene.ron", "-q"])
        .current_dir(&broken)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Signalled once the loop has written output past t = 0, so the handlers are in.
    let csv = broken.join("out/diagnostics.csv");
    let out = signal_when(child, "-TERM", || {
        std::fs::read_to_string(&csv).map_or(0, |s| s.lines().count()) >= 3
    });
    exits(&out, 143);
    let err = text(&out.stderr);
    assert!(
        err.contains("stopped by SIGTERM") && err.contains("sluice run scene.ron --restart"),
        "{err}"
    );
    let out = sluice(&["info", "out/checkpoint/flow.ckpt"], &broken);
    exits(&out, 0);
    let resumed = sluice(&["run", "scene.ron", "--restart", "-q"], &broken);
    exits(&resumed, 0);
    assert_same_files(
        &files(&whole.join("out")),
        &files(&broken.join("out")),
        "SIGTERM",
    );
}

#[test]
fn sluice_alone_runs_the_built_in_dam_break_into_sluice_output_and_sigint_stops_it() {
    let d = dir("default");
    let child = Command::new(env!("CARGO_BIN_EXE_sluice"))
        .current_dir(&d)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The t = 0 output of the loop: the signal handlers are in.
    let first = d.join("sluice-output/fields_000000.vti");
    let out = signal_when(child, "-INT", || first.exists());
    exits(&out, 130);
    let stdout = text(&out.stdout);
    // The plan of the built-in scene: gas, liquid and beads, two-way coupled.
    for part in [
        "<built-in dam break>: valid",
        "gas + liquid",
        "1500 particles",
        "fluid-particle coupling",
    ] {
        assert!(stdout.contains(part), "{part} missing from:\n{stdout}");
    }
    let err = text(&out.stderr);
    assert!(
        err.contains("stopped by SIGINT") && err.contains("continue with: sluice run --restart"),
        "{err}"
    );
    assert!(d.join("sluice-output/particles.pvd").exists());
    // It continues from that checkpoint (a few steps of 10 µs growing by 1.2 at most
    // each) to the first output time.
    let out = sluice(&["run", "--restart", "--until", "0.02", "-q"], &d);
    exits(&out, 0);
    assert_eq!(last_time(&d.join("sluice-output")), 0.02);
}

/// Whether every file under `out` is whole: each XML file (VTK, pvd) ends with its root's
/// closing tag, each CSV row has the header's column count, and no `.tmp` file is left
/// beside them unless a run is to clear it.
fn whole_files(out: &Path) -> Result<(), String> {
    for (name, bytes) in files(out) {
        let s = String::from_utf8_lossy(&bytes);
        let ext = name.extension().and_then(|e| e.to_str()).unwrap_or("");
        match ext {
            "pvd" | "vtu" | "vtp" | "vti" if !s.trim_end().ends_with("</VTKFile>") => {
                return Err(format!("{} is cut short", name.display()));
            }
            "csv" => {
                let mut lines = s.lines().filter(|l| !l.starts_with('#'));
                let width = lines.next().map_or(0, |h| h.split(',').count());
                if let Some(bad) = lines.find(|l| l.split(',').count() != width) {
                    return Err(format!("{} has a partial row: {bad}", name.display()));
                }
                if !s.is_empty() && !s.ends_with('\n') {
                    return Err(format!("{} ends inside a row", name.display()));
                }
            }
            _ => {}
        }
    }
    Ok(())
}

#[test]
fn kill_9_at_twenty_moments_leaves_whole_files_and_a_restart_that_ends_bit_for_bit() {
    let scene = beads(60, 0.6, 2500.0);
    let whole = dir("kill-whole");
    scene_in(&whole, &scene);
    let start = Instant::now();
    exits(&sluice(&["run", "scene.ron", "-q"], &whole), 0);
    let span = start.elapsed();
    let reference = files(&whole.join("out"));
    for i in 0..20 {
        let d = dir(&format!("kill-{i}"));
        scene_in(&d, &scene);
        let mut child = Command::new(env!("CARGO_BIN_EXE_sluice"))
            .args(["run", "scene.ron", "-q"])
            .current_dir(&d)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Twenty moments spread over the unbroken run's wall time, so that kills land
        // before the first output, between outputs, and inside output and checkpoint
        // writes.
        std::thread::sleep(span.mul_f64((i as f64 + 0.5) / 20.0));
        child.kill().unwrap();
        child.wait().unwrap();
        let out = d.join("out");
        if out.exists() {
            whole_files(&out).unwrap_or_else(|e| panic!("kill {i}: {e}"));
        }
        let checkpoint = out.join("checkpoint/flow.ckpt");
        let resumed = if checkpoint.exists() {
            exits(&sluice(&["info", "out/checkpoint/flow.ckpt"], &d), 0);
            sluice(&["run", "scene.ron", "--restart", "-q"], &d)
        } else {
            sluice(&["run", "scene.ron", "--overwrite", "-q"], &d)
        };
        exits(&resumed, 0);
        assert_same_files(&reference, &files(&out), &format!("kill {i}"));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
